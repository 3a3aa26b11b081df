"""`mvc sweep`: each context's figure is `mvc eval`'s, the batched and sequential paths, resuming
only the missing contexts, the robustness metrics against hand computations, and every bad
input as exit code 2 with nothing written."""

from __future__ import annotations

import json
import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
from typer.testing import CliRunner

import mvc_envs  # noqa: F401
from mvc_bench import sweep as sweeps
from mvc_bench.agents import identify_checkpoint, load_checkpoint
from mvc_bench.protocol import evaluate
from mvc_bench.robustness import cvar, iqm, robustness
from mvc_cli import app
from mvc_envs import splits
from mvc_envs.evaluation import evaluate_policy, evaluate_slots, evaluation_envs, random_policy

runner = CliRunner()
torch.set_num_threads(1)
ENV = {"COLUMNS": "200", "OMP_NUM_THREADS": "1"}


def mvc(*args):
    return runner.invoke(app, [str(a) for a in args], env=ENV)


def _td3(env_id: str, path: Path) -> Path:
    from stable_baselines3 import TD3

    model = TD3("MlpPolicy", gym.make(env_id), learning_starts=60, seed=0,
                policy_kwargs={"net_arch": [32, 32]})
    model.learn(80)
    model.save(path)
    return path


@pytest.fixture(scope="module")
def policies(tmp_path_factory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("policies")
    return {"hopper": _td3("HopperXi-v0", root / "hopper.zip"),
            "pendulum": _td3("PendulumXi-v0", root / "pendulum.zip")}


def _eval(policy: Path, env_id: str, xi: dict, episodes: int, seed: int) -> list[float]:
    """What `mvc eval POLICY --env ID --xi ... --eval-episodes N --seed S` computes."""
    env = gym.make(env_id, **xi)
    model = load_checkpoint(identify_checkpoint(policy, "sb3:TD3", env_id), env, seed)
    return evaluate(model, evaluation_envs(env, episodes), episodes, seed)


@pytest.mark.parametrize("env_id, grid", [
    ("HopperXi-v0", ["gravity=-15:-5:2", "damping=0.5:2:2:log:relative"]),  # batched; episodes end apart
    ("PendulumXi-v0", ["mass=0.5:2:2", "length=0.5:1.5:2"]),                    # a list of envs
])
def test_every_contexts_returns_are_mvc_evals(policies, tmp_path, env_id, grid):
    policy = policies["hopper" if env_id.startswith("Hopper") else "pendulum"]
    args = ["sweep", policy, "--agent", "sb3:TD3", "--env", env_id, "--episodes", 2, "--seed", 3,
            "--out", tmp_path / "sweep"]
    for g in grid:
        args += ["--grid", g]
    result = mvc(*args)
    assert result.exit_code == 0, result.output
    data = json.loads((tmp_path / "sweep" / "sweep.json").read_text())
    assert [c["set"] for c in data["contexts"]] == ["test"] * 4 + ["train"]
    for context in data["contexts"]:
        xi = {k: v for k, v in context["xi"].items() if v is not None}
        assert context["returns"] == _eval(policy, env_id, xi, 2, 3), context["context"]
    assert data["split"]["id"] == splits.grid_split(env_id, grid, gym.make(env_id).unwrapped.default_xi).id
    rows = (tmp_path / "sweep" / "sweep.csv").read_text().splitlines()
    assert len(rows) == 6 and rows[0].startswith("set,")
    assert (tmp_path / "sweep" / "sweep.png").stat().st_size > 10_000
    # The normalised score needs a reference score, which the pendulum has and Hopper does not.
    normalised = {"normalised"} if env_id == "PendulumXi-v0" else set()
    assert set(data["metrics"]) == {"mean", "IQM", "worst", "CVaR10", "gap"} | normalised


def test_a_rerun_computes_only_the_missing_contexts(policies, tmp_path):
    split = splits.get("extrapolation", "PendulumXi-v0")
    contexts = sweeps.plan_contexts(split, "PendulumXi-v0", train_draws=2)[::6]
    found = identify_checkpoint(policies["pendulum"], "sb3:TD3", "PendulumXi-v0")
    settings = sweeps.settings_of("PendulumXi-v0", split, {"path": "p", "agent": "sb3:TD3"}, 1, 0)
    calls = []

    def factory():
        from mvc_bench.agents import policy_of

        model = load_checkpoint(found, gym.make("PendulumXi-v0"), 0)
        policy = policy_of(model, 0)
        return lambda obs: calls.append(len(obs)) or policy(obs)

    whole = sweeps.run_sweep(factory, "PendulumXi-v0", split, contexts, 1, 0, tmp_path / "a", settings)
    partial = dict(whole, contexts=whole["contexts"][:3])
    del partial["metrics"]
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / sweeps.SWEEP_FILE).write_text(json.dumps(partial))
    calls.clear()
    again = sweeps.run_sweep(factory, "PendulumXi-v0", split, contexts, 1, 0, tmp_path / "b", settings)
    assert again == whole
    # Only the missing contexts ran: one policy call a step per context, 200 steps each.
    assert len(calls) == 200 * (len(contexts) - 3) and set(calls) == {1}
    calls.clear()
    rerun = sweeps.run_sweep(factory, "PendulumXi-v0", split, contexts, 1, 0, tmp_path / "b", settings)
    assert rerun == whole
    assert calls == []
    other = dict(settings, episodes=2)
    with pytest.raises(ValueError, match=r"other settings \(episodes\)"):
        sweeps.run_sweep(factory, "PendulumXi-v0", split, contexts, 2, 0, tmp_path / "b", other)


def test_slots_in_groups_give_each_group_evaluate_policys_batches():
    seen = []

    def policy(obs):
        seen.append(len(obs))
        return np.tanh(obs[:, :1])

    envs = [gym.make("PendulumXi-v0", mass=m) for m in (1.0, 1.0, 2.0, 2.0)]
    grouped = evaluate_slots(policy, envs, [0, 1, 0, 1], seed=7, groups=[0, 0, 1, 1])
    assert set(seen) == {2} and len(seen) == 400
    for m, got in ((1.0, grouped[:2]), (2.0, grouped[2:])):
        env = gym.make("PendulumXi-v0", mass=m)
        assert evaluate_policy(policy, evaluation_envs(env, 2), 2, 7) == got
    assert evaluate_slots(policy, envs, [0, 1, 0, 1], seed=7) == grouped  # rows alone: the same


def test_the_random_baseline_is_a_function_of_each_row():
    space = gym.spaces.Box(-2.0, 2.0, (3,), np.float32)
    policy = random_policy(space, seed=1)
    obs = np.random.default_rng(0).normal(size=(5, 4))
    together = policy(obs)
    alone = np.concatenate([policy(obs[i:i + 1]) for i in range(5)])
    assert np.array_equal(together, alone) and np.all(np.abs(together) <= 2)
    assert not np.array_equal(together, random_policy(space, seed=2)(obs))
    assert len({tuple(r) for r in together}) == 5


def test_robustness_metrics_by_hand():
    # 2 runs x 10 contexts; the per-context means are 1..10.
    means = np.arange(1.0, 11.0)
    test = np.stack([means - 0.5, means + 0.5])
    train = np.full((2, 3), 20.0)
    random = np.zeros(10)
    got = robustness(test, train, random=random, reference=10.0, reps=200)
    assert got["mean"].point == 5.5 and got["worst"].point == 1.0
    assert got["CVaR10"].point == 1.0  # the lowest 10 % of 10 contexts: one
    assert got["IQM"].point == pytest.approx(np.mean([3, 4, 5, 6, 7, 8]), abs=1e-12)
    assert got["normalised"].point == pytest.approx(55.0, abs=1e-12)
    assert got["gap"].point == 20.0 - 5.5
    assert got["worst"].low <= 1.0 <= got["worst"].high and got["mean"].low < 5.5 < got["mean"].high
    assert cvar(np.arange(20.0), 0.1) == 0.5 and iqm(np.arange(8.0)) == 3.5
    one = robustness(test[:1])
    assert math.isnan(one["mean"].low) and one["mean"].point == 5.0


@pytest.mark.parametrize("extra, message", [
    (["--grid", "spin=0:1:3"], "unknown parameter 'spin'"),
    (["--grid", "gravity=-5:-20:3"], "low < high"),
    (["--grid", "mass=-1:2:3"], "mass must be > 0"),
    (["--grid", "gravity=-20:-5:0"], "N must be >= 1"),
    (["--grid", "gravity=-20:-5:40", "--grid", "damping=0.5:2:30:relative"], "more than --max-contexts 1000"),
    (["--grid", "friction=0.5:2:3"], "friction"),  # the pendulum has no friction: the env says so
    (["--split", "extrapolation", "--grid", "mass=1:2:2"], "one of them"),
    ([], "one of them"),
])
def test_bad_input_exits_2_and_writes_nothing(policies, tmp_path, extra, message):
    out = tmp_path / "never"
    result = mvc("sweep", policies["pendulum"], "--agent", "sb3:TD3", "--env", "PendulumXi-v0",
                 "--out", out, *extra)
    assert result.exit_code == 2, result.output
    assert message in " ".join(result.output.split())
    assert not out.exists()


def test_a_policy_of_other_spaces_and_a_broken_split_file_are_refused(policies, tmp_path):
    out = tmp_path / "never"
    result = mvc("sweep", policies["pendulum"], "--agent", "sb3:TD3", "--env", "HalfCheetahXi-v0",
                 "--split", "grid", "--out", out)
    assert result.exit_code == 2 and "does not fit HalfCheetahXi-v0" in " ".join(result.output.split())
    broken = tmp_path / "broken.yaml"
    broken.write_text("task: [\n")
    result = mvc("sweep", policies["pendulum"], "--agent", "sb3:TD3", "--env", "PendulumXi-v0",
                 "--split", f"{broken}:grid", "--out", out)
    assert result.exit_code == 2 and "is not valid YAML" in result.output
    assert not out.exists()


def test_a_split_bench_trains_on_the_split_and_sweeps_its_checkpoint(tmp_path):
    from mvc_bench.protocol import ProtocolConfig, plan_split_bench, run_bench
    from mvc_bench.report import build_report

    config = ProtocolConfig(source_steps=120, target_steps=1, eval_every=60, eval_episodes=1)
    agents = {"sb3:TD3": {"learning_starts": 60, "policy_kwargs": {"net_arch": [16, 16]}}}
    runs = plan_split_bench("extrapolation", ["PendulumXi-v0"], ["sb3:TD3"], [0], config, agents)
    results = run_bench(runs, tmp_path)
    record = results.records[0]
    sweep = record["sweep"]
    assert sweep["split"]["id"] == splits.get("extrapolation", "PendulumXi-v0").id
    assert [c["set"] for c in sweep["contexts"]] == ["test"] * 32 + ["train"] * 20
    assert set(sweep["metrics"]) == {"mean", "IQM", "worst", "CVaR10", "normalised", "gap"}
    # Each context's figure is the protocol's evaluation of the source checkpoint there.
    ckpt = tmp_path / "PendulumXi-v0" / "sb3-TD3" / "seed_0" / "source" / "model.zip"
    first = sweep["contexts"][0]
    xi = {k: v for k, v in sweeps.plan_contexts(runs[0].task.split, "PendulumXi-v0")[0].request.items()
          if v is not None}
    env = gym.make("PendulumXi-v0", **xi)
    model = load_checkpoint(identify_checkpoint(ckpt, "sb3:TD3", "PendulumXi-v0"), env, 0)
    assert evaluate(model, evaluation_envs(env, 1), 1, 0) == [first["mean"]]
    # The source curve is evaluated at default physics, and recorded so.
    assert record["phases"]["source"]["xi"] == gym.make("PendulumXi-v0").unwrapped.xi
    again = run_bench(runs, tmp_path)
    assert again.computed == [] and again.records == results.records
    tables, text = build_report(results.records, ["final"], 0.9, reps=100, seed=0)
    assert "split pendulum:extrapolation (86a91f532325): robustness over 32 test contexts" in text
    assert "| sb3:TD3 | 1 |" in text


def test_a_report_table_shows_that_one_run_has_no_interval():
    from rich.console import Console

    from mvc_bench.report import _table

    console = Console(width=200, record=True)
    console.print(_table("t", ["agent", "mean"], [["sb3:TD3", "-1364.2 [no CI: 1 run]"]]))
    assert "-1364.2 [no CI: 1 run]" in console.export_text()
