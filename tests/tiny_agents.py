"""Tiny agents with the Stable-Baselines3 duck type, which the bench tests run by import path
(``tiny_agents:make_tiny_agent``); a helper module of the tests, not a test file."""

from __future__ import annotations

import json
import zipfile
from typing import Any

import gymnasium as gym
import numpy as np

TINY_MVC = dict(transition_hidden=[16], reward_hidden=[16], termination_hidden=[16],
                value_hidden=[16], planner_starts=8, model_batch_size=16, value_batch_size=16,
                buffer_size=500, value_td="replay")
"""The fields of an MVC config small enough that a few hundred steps take a second or two; the
tests' configs are this with what each one needs on top."""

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


class NoLoad(TinyAgent):
    load = None


def make_agent_without_load(env: gym.Env, seed: int) -> NoLoad:
    """An agent that cannot be fine-tuned: it has no load."""
    return NoLoad(env, seed)
