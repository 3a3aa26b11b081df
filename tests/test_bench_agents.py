"""Agent specs, the duck type, and the tiny custom agent (``tests/tiny_agents.py``) that the
bench tests run by import path (``tiny_agents:make_tiny_agent``)."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import sb3_contrib
import stable_baselines3
import torch
from stable_baselines3.common.evaluation import evaluate_policy
from tiny_agents import TinyAgent, make_tiny_agent  # noqa: F401

import mvc_envs  # noqa: F401  (registers the Xi ids)
from mvc_bench.agents import (
    Agent,
    check_agent_fits,
    load_agent,
    make_agent,
    parse_agent_spec,
)

torch.set_num_threads(1)
ENV_ID = "PendulumXi-v0"
def test_specs_resolve_to_their_classes():
    assert parse_agent_spec("sb3:TD3").factory is stable_baselines3.TD3
    assert parse_agent_spec("sb3:PPO").factory is stable_baselines3.PPO
    assert parse_agent_spec("sb3-contrib:TRPO").factory is sb3_contrib.TRPO
    spec = parse_agent_spec("tiny_agents:make_tiny_agent", {"x": 1})
    assert spec.factory is make_tiny_agent
    assert (spec.kind, spec.slug) == ("module", "tiny_agents-make_tiny_agent")
    assert spec.to_record() == {"spec": "tiny_agents:make_tiny_agent", "kind": "module",
                                "kwargs": {"x": 1}}
    assert parse_agent_spec("sb3-contrib:TRPO").slug == "sb3-contrib-TRPO"


@pytest.mark.parametrize(("text", "message"), [
    ("td3", "valid forms: mvc, sb3:<Algorithm>"),
    ("sb3:TD4", "sb3 has no algorithm 'TD4'; valid: A2C, DDPG, DQN, PPO, SAC, TD3"),
    ("sb3-contrib:PPO", "sb3-contrib has no algorithm 'PPO'"),
    ("no_such_module_xyz:make", "cannot import module 'no_such_module_xyz'"),
    ("tiny_agents:missing", "module 'tiny_agents' has no callable 'missing'"),
])
def test_unknown_specs_say_what_is_valid(text, message):
    with pytest.raises(ValueError, match="unknown agent spec") as info:
        parse_agent_spec(text)
    assert message in str(info.value)


def test_agents_whose_spaces_do_not_fit_are_refused():
    env = gym.make(ENV_ID)
    with pytest.raises(ValueError, match=r"agent 'sb3:DQN' does not fit PendulumXi-v0: .*Box"):
        check_agent_fits(parse_agent_spec("sb3:DQN"), env)
    with pytest.raises(ValueError, match="its action_space is Discrete"):
        check_agent_fits(parse_agent_spec("tiny_agents:make_discrete_agent"), env)
    check_agent_fits(parse_agent_spec("tiny_agents:make_tiny_agent"), env)


def test_a_policy_with_memory_is_refused():
    # RecurrentPPO's predict returns its LSTM state; the bench would reset it at every step.
    spec = parse_agent_spec("sb3-contrib:RecurrentPPO", {"policy": "MlpLstmPolicy", "n_steps": 64})
    with pytest.raises(ValueError, match="'sb3-contrib:RecurrentPPO' returned a recurrent state"):
        check_agent_fits(spec, gym.make(ENV_ID))


def test_tiny_agent_has_the_duck_type_and_round_trips(tmp_path: Path):
    env = gym.make(ENV_ID)
    spec = parse_agent_spec("tiny_agents:make_tiny_agent")
    agent = make_agent(spec, env, seed=0)
    assert isinstance(agent, Agent)
    agent.learn(200)
    assert agent.num_timesteps == 200 and np.any(agent.weights != 0)
    mean, _ = evaluate_policy(agent, env, n_eval_episodes=2, warn=False)
    agent.save(str(tmp_path / "model.zip"))
    loaded = load_agent(spec, str(tmp_path / "model.zip"), gym.make(ENV_ID, mass=2.0), seed=0)
    np.testing.assert_array_equal(loaded.weights, agent.weights)
    assert loaded.env.unwrapped.xi["mass"] == {"rod": 2.0}
    env.reset(seed=5)
    again, _ = evaluate_policy(loaded, env, n_eval_episodes=2, warn=False)
    env.reset(seed=5)
    assert evaluate_policy(agent, env, n_eval_episodes=2, warn=False)[0] == again
    assert np.isfinite(mean)


def test_a_factory_in_the_working_directory_is_found_as_python_m_would(tmp_path: Path):
    """The `mvc` console script puts its own folder first on sys.path, not the working directory."""
    import os
    import subprocess
    import sys

    (tmp_path / "my_cwd_agents.py").write_text(
        "from tiny_agents import make_tiny_agent\n\n\n"
        "def make(env, seed, **kwargs):\n    return make_tiny_agent(env, seed)\n")
    script = Path(sys.executable).parent / "mvc"
    if not script.exists():
        pytest.skip("the mvc console script is not installed")
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).parent), "COLUMNS": "200"}
    args = [str(script), "bench", "--agent", "my_cwd_agents:make", "--env", "PendulumXi-v0",
            "--variant", "hard", "--seeds", "1", "--source-steps", "50", "--target-steps", "50",
            "--eval-every", "50", "--eval-episodes", "1", "--out", "results"]
    result = subprocess.run(args, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "results" / "PendulumXi-v0" / "my_cwd_agents-make" / "seed_0" / "hard" /
            "metrics.json").is_file()
    # Not found anywhere: the error says where it looked.
    args[3] = "no_such_cwd_module:make"
    result = subprocess.run(args, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    said = " ".join(result.stderr.split())
    assert f"looked in the working directory {tmp_path} and on sys.path" in said


def test_an_agent_without_the_whole_duck_type_is_refused_before_it_trains():
    from mvc_bench.agents import check_agent_fits

    env = gym.make("PendulumXi-v0")
    with pytest.raises(ValueError, match="has no load: a benchmarked agent needs learn, predict, "
                                         "save, load, set_env"):
        check_agent_fits(parse_agent_spec("tiny_agents:make_agent_without_load"), env)


@pytest.mark.parametrize(("text", "kwargs", "message", "valid"), [
    ("sb3:TD3", {"train_freq": 4}, "collects train_freq=4 env steps per update, so the "
     "evaluation interval (50) must be a multiple of it; set train_freq", 100),
    ("sb3:TD3", {"train_freq": [1, "episode"]}, "counts episodes", None),
    ("mvc", {"preset": "pendulum-short", "n_envs": 4}, "steps 4 envs per round (n_envs=4), so "
     "the evaluation interval (50)", 100),
    ("sb3:PPO", {}, "collects n_steps=2048", 2048),
])
def test_agents_that_step_in_chunks_need_budgets_that_are_multiples(text, kwargs, message, valid):
    import re

    from mvc_bench.agents import validate_schedule

    spec = parse_agent_spec(text, kwargs)
    with pytest.raises(ValueError, match=re.escape(message)):
        validate_schedule(spec, 50, 100, 100)
    if valid is not None:
        validate_schedule(spec, valid, 2 * valid, 4 * valid)  # multiples: accepted


def test_an_sb3_agent_is_loaded_with_its_specs_hyper_parameters(tmp_path: Path):
    # --source-from fine-tunes a given source with the spec's settings, as it does MVC's.
    import torch

    from mvc_bench.agents import load_agent, make_agent

    env = gym.make("PendulumXi-v0")
    small = {"policy_kwargs": {"net_arch": [16, 16]}}
    source = make_agent(parse_agent_spec("sb3:TD3", small), env, 0)
    source.save(str(tmp_path / "model.zip"))
    spec = parse_agent_spec("sb3:TD3", {**small, "train_freq": 4, "learning_rate": 3e-4})
    loaded = load_agent(spec, str(tmp_path / "model.zip"), env, 0)
    assert (loaded.train_freq.frequency, loaded.learning_rate) == (4, 3e-4)
    for a, b in zip(source.policy.parameters(), loaded.policy.parameters(), strict=True):
        assert torch.equal(a, b)
