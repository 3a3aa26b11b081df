"""The Ray backend writes the same result files as the local backend for the same seeds."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from typer.testing import CliRunner

import mvc_envs
from mvc_bench import store
from mvc_bench.agents import load_agent, parse_agent_spec
from mvc_bench.protocol import ProtocolConfig, evaluate, plan_runs, run_bench
from mvc_bench.ray_backend import init_ray
from mvc_cli import app

ray = pytest.importorskip("ray")


def _files(out: Path) -> dict[str, object]:
    """Every file under ``out``: JSON without timing, checkpoints by name only, TensorBoard event
    files (named by host, time and process) by their folder."""
    found = {}
    for path in sorted(out.rglob("*")):
        if path.is_file():
            rel = str(path.relative_to(out))
            if path.parent.name == "tensorboard":
                rel = str(path.parent.relative_to(out) / "events")
            found[rel] = store.strip_timing(store.read_json(path)) if path.suffix == ".json" else None
    return found


@pytest.mark.slow
def test_ray_and_local_backends_write_identical_results(tmp_path: Path):
    task = mvc_envs.suites.load("table2").task("PendulumXi-v0")
    spec = parse_agent_spec("sb3:TD3", {"policy_kwargs": {"net_arch": [16, 16]}, "learning_starts": 50})
    config = ProtocolConfig(source_steps=100, target_steps=50, eval_every=50, eval_episodes=1)
    runs = plan_runs([task], [spec], [1], config, variants=["hard"], suite="table2")
    local = run_bench(runs, tmp_path / "local")
    init_ray()  # a local instance, as `mvc bench --backend ray` starts it
    try:
        remote = run_bench(runs, tmp_path / "ray", backend="ray")
        # Its workers run at the driver's priority, not at Ray's default niceness of 15.
        niceness = ray.get(ray.remote(lambda: os.nice(0)).remote())
        # A sweep's chunks as Ray tasks: the checkpoint travels to the workers as bytes.
        phase = tmp_path / "ray" / "PendulumXi-v0" / "sb3-TD3" / "seed_1" / "hard"
        swept = {}
        for backend in ("local", "ray"):
            result = CliRunner().invoke(app, [
                "sweep", str(phase), "--env", "PendulumXi-v0", "--grid", "mass=0.5:2:3",
                "--episodes", "2", "--batch", "2", "--backend", backend,
                "--out", str(tmp_path / f"sweep-{backend}")], env={"COLUMNS": "200"})
            assert result.exit_code == 0, result.output
            swept[backend] = store.read_json(tmp_path / f"sweep-{backend}" / "sweep.json")
    finally:
        ray.shutdown()
    assert niceness == os.nice(0)
    assert swept["ray"] == swept["local"] and len(swept["ray"]["contexts"]) == 4
    assert len(remote.computed) == len(local.computed) == 2
    local_files, ray_files = _files(tmp_path / "local"), _files(tmp_path / "ray")
    assert sorted(local_files) == sorted(ray_files)
    assert "PendulumXi-v0/sb3-TD3/seed_1/hard/model.zip" in ray_files
    assert local_files == ray_files
    run_dir = tmp_path / "ray" / "PendulumXi-v0" / "sb3-TD3" / "seed_1"
    record = store.read_json(run_dir / "results.json")
    assert record["timing"]["backend"] == "ray"
    assert {"PendulumXi-v0/sb3-TD3/seed_1/source/tensorboard/events",
            "PendulumXi-v0/sb3-TD3/seed_1/hard/tensorboard/events"} <= set(ray_files)
    # The worker trained what the schedule says and shipped the checkpoint it evaluated: its
    # last point is that checkpoint, evaluated here by the shared protocol.
    source, hard = record["phases"]["source"], record["phases"]["hard"]
    assert [p["step"] for p in source["curve"]] == [0, 50, 100]
    assert [p["agent_steps"] for p in source["curve"]] == [0, 50, 100]
    assert [p["step"] for p in hard["curve"]] == [0, 50]
    assert hard["transfer"]["learning_starts"] == {"source": 50, "target": 0}
    env = task.make("hard")
    agent = load_agent(spec, str(run_dir / "hard" / "model"), env, 1)
    assert evaluate(agent, env, 1, 1) == hard["curve"][-1]["returns"]
    assert hard["curve"][-1]["returns"] != hard["curve"][0]["returns"]  # it did fine-tune
