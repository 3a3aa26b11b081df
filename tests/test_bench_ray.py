"""The Ray backend writes the same result files as the local backend for the same seeds."""

from __future__ import annotations

from pathlib import Path

import pytest

import mvc_envs
from mvc_bench import store
from mvc_bench.agents import parse_agent_spec
from mvc_bench.protocol import ProtocolConfig, plan_runs, run_bench

ray = pytest.importorskip("ray")


def _files(out: Path) -> dict[str, object]:
    """Every file under ``out``: JSON without timing, checkpoints by name only."""
    found = {}
    for path in sorted(out.rglob("*")):
        if path.is_file():
            rel = str(path.relative_to(out))
            found[rel] = store.strip_timing(store.read_json(path)) if path.suffix == ".json" else None
    return found


def test_ray_and_local_backends_write_identical_results(tmp_path: Path):
    task = mvc_envs.suites.load("table2").task("PendulumXi-v0")
    spec = parse_agent_spec("sb3:TD3", {"policy_kwargs": {"net_arch": [16, 16]}, "learning_starts": 50})
    config = ProtocolConfig(source_steps=100, target_steps=50, eval_every=50, eval_episodes=1)
    runs = plan_runs([task], [spec], [1], config, variants=["hard"], suite="table2")
    local = run_bench(runs, tmp_path / "local")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        remote = run_bench(runs, tmp_path / "ray", backend="ray")
    finally:
        ray.shutdown()
    assert len(remote.computed) == len(local.computed) == 2
    local_files, ray_files = _files(tmp_path / "local"), _files(tmp_path / "ray")
    assert sorted(local_files) == sorted(ray_files)
    assert "PendulumXi-v0/sb3-TD3/seed_1/hard/model.zip" in ray_files
    assert local_files == ray_files
    record = store.read_json(tmp_path / "ray" / "PendulumXi-v0" / "sb3-TD3" / "seed_1" / "results.json")
    assert record["timing"]["backend"] == "ray"
    assert record["phases"]["hard"]["curve"][-1]["mean"] != record["phases"]["hard"]["curve"][0]["mean"]
