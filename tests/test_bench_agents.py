"""Agent specs, the duck type, and a tiny custom agent that the other bench tests run by import
path (``test_bench_agents:make_tiny_agent``)."""

from __future__ import annotations

import json
import zipfile
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
import sb3_contrib
import stable_baselines3
import torch
from stable_baselines3.common.evaluation import evaluate_policy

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
INTERRUPT = {"learn_calls": 0, "stop_at": None}
"""Test instrumentation: ``TinyAgent.learn`` raises ``KeyboardInterrupt`` on call ``stop_at``."""


class TinyAgent:
    """A linear policy improved by random search; the smallest agent with the SB3 duck type.

    Exploration is the search's perturbation scale ``sigma``, which shrinks as candidates are
    accepted; ``reset_exploration`` restores it.
    """

    def __init__(self, env: gym.Env, seed: int = 0, sigma: float = 0.5, segment: int = 25):
        self.observation_space = env.observation_space
        self.action_space = env.action_space
        self.env = env
        self.rng = np.random.default_rng(seed)
        self.weights = np.zeros((self.action_space.shape[0], self.observation_space.shape[0]))
        self.sigma0 = self.sigma = sigma
        self.segment = segment
        self.num_timesteps = 0

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = False) -> tuple[np.ndarray, Any]:
        """The linear policy's action, clipped to the action space (SB3 signature)."""
        obs = np.asarray(observation, dtype=np.float64)
        actions = obs.reshape(-1, self.weights.shape[1]) @ self.weights.T
        actions = np.clip(actions, self.action_space.low, self.action_space.high)
        actions = actions.astype(np.float32)
        return (actions if obs.ndim == 2 else actions[0]), state

    def _segment_return(self, weights: np.ndarray, steps: int, seed: int) -> float:
        obs, _ = self.env.reset(seed=seed)
        total = 0.0
        for _ in range(steps):
            action = np.clip(weights @ obs, self.action_space.low, self.action_space.high)
            obs, reward, terminated, truncated, _ = self.env.step(action.astype(np.float32))
            total += float(reward)
            if terminated or truncated:
                obs, _ = self.env.reset()
        return total

    def learn(self, total_timesteps: int, reset_num_timesteps: bool = True) -> TinyAgent:
        """Random search: compare a perturbed policy with the current one on equal segments."""
        INTERRUPT["learn_calls"] += 1
        if INTERRUPT["learn_calls"] == INTERRUPT["stop_at"]:
            raise KeyboardInterrupt
        if reset_num_timesteps:
            self.num_timesteps = 0
        done = 0
        while done < total_timesteps:
            seed = int(self.rng.integers(2**31))
            steps = min(self.segment, (total_timesteps - done) // 2)
            if steps == 0:  # one step left: no room for a comparison
                self._segment_return(self.weights, 1, seed)
                done += 1
                continue
            candidate = self.weights + self.sigma * self.rng.standard_normal(self.weights.shape)
            current = self._segment_return(self.weights, steps, seed)
            if self._segment_return(candidate, steps, seed) > current:
                self.weights, self.sigma = candidate, self.sigma * 0.9
            done += 2 * steps
        self.num_timesteps += done
        return self

    def reset_exploration(self) -> None:
        """Restore the initial perturbation scale."""
        self.sigma = self.sigma0

    def set_env(self, env: gym.Env) -> None:
        """Switch the env; the spaces must match."""
        assert env.observation_space == self.observation_space
        self.env = env

    def save(self, path: str) -> None:
        """A zip with the weights and the search state."""
        with zipfile.ZipFile(path, "w") as archive:
            archive.writestr("state.json", json.dumps({
                "weights": self.weights.tolist(), "sigma": self.sigma, "sigma0": self.sigma0,
                "segment": self.segment, "num_timesteps": self.num_timesteps}))

    @classmethod
    def load(cls, path: str, env: gym.Env) -> TinyAgent:
        """Rebuild an agent saved by ``save`` on ``env``."""
        with zipfile.ZipFile(path) as archive:
            state = json.loads(archive.read("state.json"))
        agent = cls(env, sigma=state["sigma0"], segment=state["segment"])
        agent.weights = np.array(state["weights"])
        agent.sigma, agent.num_timesteps = state["sigma"], state["num_timesteps"]
        return agent


def make_tiny_agent(env: gym.Env, seed: int) -> TinyAgent:
    """The factory the bench calls by import path."""
    return TinyAgent(env, seed)


def make_discrete_agent(env: gym.Env, seed: int) -> TinyAgent:
    """An agent built for another action space than the env's (a user mistake)."""
    agent = TinyAgent(env, seed)
    agent.action_space = gym.spaces.Discrete(3)
    return agent


def test_specs_resolve_to_their_classes():
    assert parse_agent_spec("sb3:TD3").factory is stable_baselines3.TD3
    assert parse_agent_spec("sb3:PPO").factory is stable_baselines3.PPO
    assert parse_agent_spec("sb3-contrib:TRPO").factory is sb3_contrib.TRPO
    spec = parse_agent_spec("test_bench_agents:make_tiny_agent", {"x": 1})
    assert spec.factory is make_tiny_agent
    assert (spec.kind, spec.slug) == ("module", "test_bench_agents-make_tiny_agent")
    assert spec.to_record() == {"spec": "test_bench_agents:make_tiny_agent", "kind": "module",
                                "kwargs": {"x": 1}}
    assert parse_agent_spec("sb3-contrib:TRPO").slug == "sb3-contrib-TRPO"


@pytest.mark.parametrize(("text", "message"), [
    ("td3", "valid forms: mvc, sb3:<Algorithm>"),
    ("sb3:TD4", "sb3 has no algorithm 'TD4'; valid: A2C, DDPG, DQN, PPO, SAC, TD3"),
    ("sb3-contrib:PPO", "sb3-contrib has no algorithm 'PPO'"),
    ("no_such_module_xyz:make", "cannot import module 'no_such_module_xyz'"),
    ("test_bench_agents:missing", "module 'test_bench_agents' has no callable 'missing'"),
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
        check_agent_fits(parse_agent_spec("test_bench_agents:make_discrete_agent"), env)
    check_agent_fits(parse_agent_spec("test_bench_agents:make_tiny_agent"), env)


def test_a_policy_with_memory_is_refused():
    # RecurrentPPO's predict returns its LSTM state; the bench would reset it at every step.
    spec = parse_agent_spec("sb3-contrib:RecurrentPPO", {"policy": "MlpLstmPolicy", "n_steps": 64})
    with pytest.raises(ValueError, match="'sb3-contrib:RecurrentPPO' returned a recurrent state"):
        check_agent_fits(spec, gym.make(ENV_ID))


def test_tiny_agent_has_the_duck_type_and_round_trips(tmp_path: Path):
    env = gym.make(ENV_ID)
    spec = parse_agent_spec("test_bench_agents:make_tiny_agent")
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
        "from test_bench_agents import make_tiny_agent\n\n\n"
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


class NoLoad(TinyAgent):
    load = None


def make_agent_without_load(env: gym.Env, seed: int) -> NoLoad:
    """An agent that cannot be fine-tuned: it has no load."""
    return NoLoad(env, seed)


def test_an_agent_without_the_whole_duck_type_is_refused_before_it_trains():
    from mvc_bench.agents import check_agent_fits

    env = gym.make("PendulumXi-v0")
    with pytest.raises(ValueError, match="has no load: a benchmarked agent needs learn, predict, "
                                         "save, load, set_env"):
        check_agent_fits(parse_agent_spec("test_bench_agents:make_agent_without_load"), env)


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
