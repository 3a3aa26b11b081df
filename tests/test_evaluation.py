"""One evaluation protocol: seeded episodes, side by side equal to one after the other, and the
same numbers from `mvc train`'s loop, `MVC.learn` and `mvc bench`."""

from __future__ import annotations

import hashlib
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import torch
from tiny_agents import TINY_MVC

import mvc_envs
from mvc_agent import MVC, MVCConfig
from mvc_agent.loop import PLAN_STREAM, derived_seed, evaluate
from mvc_envs.evaluation import EVAL_STREAM, episode_seed, evaluate_policy, side_by_side

torch.set_num_threads(1)
TINY = TINY_MVC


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
    # The protocol written out: the shared resets; each state's planner starts drawn from a
    # generator keyed by PLAN_STREAM's seed and the state's float32 bytes.
    key = derived_seed(4, PLAN_STREAM, 0).to_bytes(8, "little")
    expected = []
    for i in range(3):
        obs, _ = env.reset(seed=episode_seed(4, i))
        total, done = 0.0, False
        while not done:
            digest = hashlib.blake2b(obs.astype(np.float32).tobytes(), digest_size=8, key=key)
            generator = torch.Generator().manual_seed(int.from_bytes(digest.digest(), "little") >> 1)
            action = agent.to_env_action(agent.plan(obs[None], [generator])[0])
            obs, reward, terminated, truncated, _ = env.step(action)
            total, done = total + float(reward), terminated or truncated
        expected.append(total)
    assert evaluate(agent, env, 3, seed=4) == expected
    assert evaluate(agent, env, 3, seed=4) == expected  # the agent's state is untouched
    assert evaluate(agent, env, 3, seed=5) != expected  # the seed picks the starts


@pytest.mark.parametrize("env_id", ["PendulumXi-v0", "ReacherXi-v0"])
def test_mvc_episodes_side_by_side_match_one_after_the_other(env_id):
    make = lambda: gym.make(env_id, max_episode_steps=40)  # noqa: E731
    model = MVC(make(), seed=0, config=MVCConfig(**TINY, planner_bf16=False))
    model.learn(80)
    sequential = evaluate(model.agent, make(), 5, seed=1)
    batched = evaluate(model.agent, side_by_side(make(), 5), 5, seed=1)
    np.testing.assert_allclose(batched, sequential, rtol=1e-5)
    assert len(set(np.round(sequential, 3))) > 1


def test_a_state_gets_the_same_action_alone_as_in_a_chunked_batch():
    # 25 states of 200 starts span three chunks of CHUNK_ROWS; each row's action must be the one
    # it gets planned alone from the same generator.
    from mvc_agent.loop import state_generators
    from mvc_agent.planner import CHUNK_ROWS

    model = MVC(gym.make("HalfCheetahXi-v0"), seed=0,
                config=MVCConfig(planner_bf16=False, transition_hidden=[64, 64],
                                 reward_hidden=[64, 64], termination_hidden=[64, 64]))
    agent = model.agent
    obs = np.random.default_rng(0).normal(size=(25, 17)).astype(np.float32)
    assert 25 * agent.config.planner_starts > 2 * CHUNK_ROWS
    for k in (0, 2):
        batch, value = agent.planner.plan(torch.as_tensor(obs), k, 0.99, None,
                                          state_generators(7, obs))
        for i in range(len(obs)):
            alone, alone_value = agent.planner.plan(torch.as_tensor(obs[i : i + 1]), k, 0.99, None,
                                                    state_generators(7, obs[i : i + 1]))
            torch.testing.assert_close(batch[i], alone[0], rtol=1e-4, atol=1e-5)
            torch.testing.assert_close(value[i], alone_value[0], rtol=1e-4, atol=1e-5)


def test_side_by_side_copies_the_env_with_its_physics_or_keeps_it_alone():
    env = gym.make("PendulumXi-v0", mass=2.0, length=1.5)
    envs = side_by_side(env, 4)
    assert len(envs) == 4 and envs[0] is env
    assert all(e.unwrapped.xi == env.unwrapped.xi for e in envs)
    assert len({id(e.unwrapped) for e in envs}) == 4
    assert side_by_side(env, 1) == [env]
    from mvc_envs.pendulum import PendulumXiEnv

    hand_made = PendulumXiEnv()  # not made by gym.make: no spec to copy
    assert side_by_side(hand_made, 3) == [hand_made]
    edited = gym.make("HalfCheetahXi-v0")
    edited.unwrapped.update_xi({"gravity": -12.0})  # physics changed after construction
    assert side_by_side(edited, 3) == [edited]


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
    results = run_transfer("tiny_agents:make_tiny_agent", task, seeds=[3], source_steps=50,
                           target_steps=50, eval_every=50, eval_episodes=2, out=tmp_path,
                           variants=["hard"])
    point = results.record("PendulumXi-v0", "tiny_agents:make_tiny_agent", 3)[
        "phases"]["hard"]["curve"][-1]
    phase = tmp_path / "PendulumXi-v0" / "tiny_agents-make_tiny_agent" / "seed_3" / "hard"
    env = task.make("hard")
    agent = load_agent(parse_agent_spec("tiny_agents:make_tiny_agent"), str(phase / "model"),
                       env, 3)
    expected = evaluate_policy(lambda obs: agent.predict(obs, deterministic=True)[0], env, 2, 3)
    assert point["returns"] == expected


def test_evaluating_between_learning_chunks_leaves_the_run_bit_identical():
    # A learning curve's evaluation schedule must not change the run it measures.
    config = MVCConfig(**TINY, random_steps=20, model_train_every=1, model_updates=1,
                       normalise=True)

    def weights(chunks: list[int], evaluate_between: bool) -> dict[str, torch.Tensor]:
        model = MVC(gym.make("InvertedPendulumXi-v0", max_episode_steps=30), seed=4, config=config)
        eval_envs = side_by_side(gym.make("InvertedPendulumXi-v0", max_episode_steps=30), 3)
        for steps in chunks:
            model.learn(steps, reset_num_timesteps=False)
            if evaluate_between:
                evaluate(model.agent, eval_envs, 3, 0)
        assert model.agent.terminations_seen > 0  # the gated planner and f_D were used
        return model.agent.nets.state_dict()

    at_once = weights([120], False)
    for chunked in (weights([40, 40, 40], True), weights([60, 60], False)):
        for name, tensor in at_once.items():
            assert torch.equal(tensor, chunked[name]), name
