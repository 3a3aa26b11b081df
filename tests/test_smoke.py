"""The smoke subset CI runs against a fresh install from the declared ranges (the newest
releases they allow; `scripts/smoke_latest.sh`): each env family makes and steps, `mvc train`
trains, and a tiny `mvc bench` runs and writes its results."""

from __future__ import annotations

import json
import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest

import mvc_envs  # noqa: F401 - registers the ids

pytestmark = pytest.mark.smoke


@pytest.mark.parametrize("env_id, shape", [
    ("PendulumXi-Harder-v0", (3,)),            # this package's MJCF, Pendulum-v1's task
    ("HalfCheetahXi-Harder-v0", (17,)),        # a Gymnasium v5 task
    ("dmc/CheetahRunXi-Hard-v0", (17,)),       # a dm_control suite task
])
def test_every_family_makes_and_steps(env_id, shape):
    env = gym.make(env_id)
    obs, _ = env.reset(seed=0)
    assert obs.shape == shape
    before = env.unwrapped.xi
    for _ in range(20):
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
    assert np.isfinite(obs).all() and np.isfinite(reward)
    assert before != env.unwrapped.default_xi  # the variant's physics is applied


def test_the_batched_env_steps_each_sub_envs_physics():
    vec = gym.make_vec("HopperXi-v0", num_envs=3, xis=[{}, {"gravity": -12.0}, {"length": 0.6}])
    single = gym.make("HopperXi-v0", length=0.6)
    obs, _ = vec.reset(seed=0)
    ref, _ = single.reset(seed=2)
    actions = np.random.default_rng(0).uniform(-1, 1, (10, 3, 3)).astype(np.float32)
    for a in actions:
        obs, *_ = vec.step(a)
        ref, *_ = single.step(a[2])
    np.testing.assert_array_equal(obs[2], ref)


def mvc(*args: str, cwd) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "mvc_cli", *map(str, args)], capture_output=True,
                          text=True, cwd=cwd, env={"COLUMNS": "200", "PATH": "/usr/bin:/bin"})


def test_mvc_train_trains_and_saves(tmp_path, tiny):
    result = mvc("train", "--env", "PendulumXi-v0", "--steps", 200, "--config", tiny,
                 "--eval-every", 100, "--eval-episodes", 1, "--out", tmp_path / "run", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    manifest = json.loads((tmp_path / "run" / "checkpoint.json").read_text())
    assert manifest["counters"]["steps"] == 200


def test_a_tiny_bench_runs_and_writes_its_results(tmp_path):
    result = mvc("bench", "--agent", "sb3:TD3", "--env", "PendulumXi-v0", "--variant", "hard",
                 "--seeds", 1, "--source-steps", 100, "--target-steps", 100, "--eval-every", 50,
                 "--eval-episodes", 1, "--out", tmp_path / "bench", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "1 run in" in " ".join(result.stdout.split())
    assert list((tmp_path / "bench").rglob("results.json"))
