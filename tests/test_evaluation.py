"""One evaluation protocol: seeded episodes, side by side equal to one after the other, and the
same numbers from `mvc train`'s loop, `MVC.learn` and `mvc bench`."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch

import mvc_envs
from mvc_agent import MVC, MVCConfig
from mvc_agent.loop import PLAN_STREAM, derived_seed, evaluate
from mvc_envs.evaluation import EVAL_STREAM, episode_seed, evaluate_policy

torch.set_num_threads(1)
TINY = dict(transition_hidden=[16], reward_hidden=[16], termination_hidden=[16],
            value_hidden=[16], planner_starts=8, model_batch_size=16, value_batch_size=16,
            buffer_size=500, value_td="replay")


def linear_policy(obs: np.ndarray) -> np.ndarray:
    """Acts on each row alone: row i's action depends on row i only."""
    return np.clip(obs @ np.linspace(-1.0, 1.0, obs.shape[1])[:, None], -3.0, 3.0)


def test_episode_seeds_come_from_one_seed_sequence_stream():
    assert EVAL_STREAM == 1
    seeds = [episode_seed(7, i) for i in range(5)]
    assert seeds == [int(np.random.SeedSequence([7, 1, i]).generate_state(1)[0]) for i in range(5)]
    assert len(set(seeds)) == 5 and episode_seed(8, 0) != seeds[0]


def test_each_episode_starts_from_its_own_seed():
    env = gym.make("PendulumXi-v0", max_episode_steps=1)
    starts = []
    evaluate_policy(lambda obs: starts.append(obs[0].copy()) or np.zeros((1, 1)), env, 3, seed=5)
    for i, start in enumerate(starts):
        expected, _ = gym.make("PendulumXi-v0").reset(seed=episode_seed(5, i))
        np.testing.assert_array_equal(start, expected)


@pytest.mark.parametrize("env_id", ["PendulumXi-v0", "InvertedPendulumXi-v0"])
def test_episodes_side_by_side_return_what_they_return_one_after_the_other(env_id):
    # InvertedPendulum terminates early and at different steps: slots refill out of step.
    make = lambda: gym.make(env_id, max_episode_steps=60)  # noqa: E731
    sequential = evaluate_policy(linear_policy, make(), 7, seed=3)
    side_by_side = evaluate_policy(linear_policy, [make() for _ in range(3)], 7, seed=3)
    all_at_once = evaluate_policy(linear_policy, [make() for _ in range(7)], 7, seed=3)
    assert side_by_side == sequential == all_at_once
    assert len(set(sequential)) > 1  # the episodes differ: a real test of the ordering


def test_bad_evaluations_are_refused():
    env = gym.make("PendulumXi-v0", max_episode_steps=5)
    with pytest.raises(ValueError, match="at least one episode"):
        evaluate_policy(linear_policy, env, 0, seed=0)
    with pytest.raises(ValueError, match="one row per observation"):
        evaluate_policy(lambda obs: np.zeros((2, 1)), env, 1, seed=0)


def test_the_loop_evaluates_mvc_with_the_protocol_and_its_own_planner_seed():
    env = gym.make("PendulumXi-v0", max_episode_steps=30)
    model = MVC(env, seed=2, config=MVCConfig(**TINY))
    agent = model.agent
    # The protocol written out: the shared resets, the planner starts from PLAN_STREAM.
    generator = torch.Generator().manual_seed(derived_seed(4, PLAN_STREAM, 0))
    expected = []
    for i in range(3):
        obs, _ = env.reset(seed=episode_seed(4, i))
        total, done = 0.0, False
        while not done:
            action = agent.to_env_action(agent.plan(obs[None], generator)[0])
            obs, reward, terminated, truncated, _ = env.step(action)
            total, done = total + float(reward), terminated or truncated
        expected.append(total)
    assert evaluate(agent, env, 3, seed=4) == expected
    assert evaluate(agent, env, 3, seed=4) == expected  # the agent's state is untouched


def test_bench_and_learn_evaluate_mvc_identically(tmp_path: Path):
    """`mvc train` (MVC.learn's evaluations) and `mvc bench` give the same curve for one seed."""
    from mvc_bench import run_transfer

    task = mvc_envs.suites.load("table2").task("PendulumXi-v0")
    results = run_transfer("mvc", task, seeds=[1], source_steps=60, target_steps=30,
                           eval_every=30, eval_episodes=2, out=tmp_path, variants=["hard"],
                           agent_kwargs={"preset": "pendulum-short", **TINY})
    curve = results.record("PendulumXi-v0", "mvc", 1)["phases"]["source"]["curve"]

    torch.manual_seed(1)  # what the bench's phase does before building the agent
    config = MVCConfig.from_dict(TINY, base=__import__("mvc_agent").load_config("pendulum-short"))
    model = MVC(task.make(None), seed=1, config=config)
    model.learn(60, eval_env=task.make(None), eval_every=30, eval_episodes=2)
    evals = [r for r in model.metrics if r["kind"] == "eval"]
    assert [r["step"] for r in evals] == [p["step"] for p in curve] == [0, 30, 60]
    assert [r["eval_mean"] for r in evals] == [p["mean"] for p in curve]


def test_bench_evaluates_other_agents_by_predict_on_the_shared_episodes(tmp_path: Path):
    from mvc_bench import run_transfer
    from mvc_bench.agents import load_agent, parse_agent_spec

    task = mvc_envs.suites.load("table2").task("PendulumXi-v0")
    results = run_transfer("test_bench_agents:make_tiny_agent", task, seeds=[3], source_steps=50,
                           target_steps=50, eval_every=50, eval_episodes=2, out=tmp_path,
                           variants=["hard"])
    point = results.record("PendulumXi-v0", "test_bench_agents:make_tiny_agent", 3)[
        "phases"]["hard"]["curve"][-1]
    phase = tmp_path / "PendulumXi-v0" / "test_bench_agents-make_tiny_agent" / "seed_3" / "hard"
    env = task.make("hard")
    agent = load_agent(parse_agent_spec("test_bench_agents:make_tiny_agent"), str(phase / "model"),
                       env, 3)
    expected = evaluate_policy(lambda obs: agent.predict(obs, deterministic=True)[0], env, 2, 3)
    assert point["returns"] == expected
