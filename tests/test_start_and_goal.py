"""Start-state ranges and goal ranges as keywords: the pendulum's x_init / y_init, Reacher's
goal_radius; each is the reference env's at its default, bit for bit."""

from __future__ import annotations

import copy
import pickle

import gymnasium as gym
import numpy as np
import pytest

import mvc_envs  # noqa: F401


def test_the_pendulums_start_bounds_are_keywords_as_pendulum_v1s_options():
    env = gym.make("PendulumXi-v0", x_init=0.3, y_init=0.0)
    by_options = gym.make("PendulumXi-v0")
    for seed in range(5):
        obs, _ = env.reset(seed=seed)
        ref, _ = by_options.reset(seed=seed, options={"x_init": 0.3, "y_init": 0.0})
        np.testing.assert_array_equal(obs, ref)
        assert abs(np.arctan2(obs[1], obs[0])) <= 0.3 and obs[2] == 0.0
    # Options still win for one reset; the defaults are Pendulum-v1's.
    np.testing.assert_array_equal(env.reset(seed=1, options={"x_init": np.pi, "y_init": 1.0})[0],
                                  gym.make("Pendulum-v1").reset(seed=1)[0])
    assert copy.deepcopy(env.unwrapped).x_init == 0.3
    assert pickle.loads(pickle.dumps(env.unwrapped)).y_init == 0.0
    with pytest.raises(ValueError, match=r"x_init must be a finite number >= 0 \(the half-width"):
        gym.make("PendulumXi-v0", x_init=-1)


def test_reachers_goal_radius_scales_v5s_draws():
    v5, half = gym.make("Reacher-v5"), gym.make("ReacherXi-v0", goal_radius=0.1)
    for seed in range(5):
        ref, _ = v5.reset(seed=seed)
        np.testing.assert_array_equal(gym.make("ReacherXi-v0", goal_radius=0.2).reset(seed=seed)[0], ref)
        half.reset(seed=seed)
        np.testing.assert_allclose(half.unwrapped.goal, v5.unwrapped.goal * 0.5, rtol=0, atol=1e-15)
    wide = gym.make("ReacherXi-v0", goal_radius=0.4)
    wide.reset(seed=0)
    goal = wide.unwrapped.goal
    for _ in range(20):  # the target stays where it was put: its slide range grew with the disc
        wide.step(np.zeros(2, np.float32))
    np.testing.assert_allclose(wide.unwrapped.data.qpos[-2:], goal)
    with pytest.raises(ValueError, match="goal_radius must be a finite number > 0"):
        gym.make("ReacherXi-v0", goal_radius=0)


def test_the_point_mass_goal_moves_the_suites_target():
    from dm_control import suite

    env = gym.make("dmc/PointMassEasyXi-v0", goal=(0.1, -0.2))
    ref = suite.load("point_mass", "easy", task_kwargs={"random": 4})
    ref.physics.named.model.geom_pos["target", "x"] = 0.1
    ref.physics.named.model.geom_pos["target", "y"] = -0.2
    ref.reset()
    env.reset(seed=4)
    rng = np.random.default_rng(0)
    rewards = []
    for _ in range(50):
        action = rng.uniform(-1, 1, 2)
        timestep = ref.step(action)
        _, reward, *_ = env.step(action)
        assert reward == timestep.reward
        rewards.append(reward)
    default = gym.make("dmc/PointMassEasyXi-v0")
    default.reset(seed=4)
    assert [default.step(a)[1] for a in np.random.default_rng(0).uniform(-1, 1, (50, 2))] != rewards
    assert pickle.loads(pickle.dumps(env.unwrapped)).goal == (0.1, -0.2)
    with pytest.raises(ValueError, match=r"goal must lie inside the walls \(\|x\|, \|y\| <= 0.29 m\)"):
        gym.make("dmc/PointMassEasyXi-v0", goal=(0.5, 0))
