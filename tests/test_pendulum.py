"""PendulumXi-v0 has the dynamics of classic Pendulum-v1, at default and changed m, l, g."""

import gymnasium as gym
import numpy as np
import pytest

import mvc_envs  # noqa: F401  (registers the ids)


def classic(m: float, length: float, g: float) -> gym.Env:
    env = gym.make("Pendulum-v1")
    env.unwrapped.m, env.unwrapped.l, env.unwrapped.g = m, length, g
    return env


@pytest.mark.parametrize(("m", "length", "g"), [(1.0, 1.0, 10.0), (2.0, 1.0, 10.0), (2.0, 2.0, 10.0),
                                           (0.5, 1.5, 15.0), (1.3, 0.7, 9.81)])
def test_one_step_dynamics_and_reward_match_classic(m, length, g):
    env = gym.make("PendulumXi-v0", mass=m, length=length, gravity=-g)
    ref = classic(m, length, g)
    assert env.observation_space == ref.observation_space
    assert env.action_space == ref.action_space
    assert env.spec.max_episode_steps == ref.spec.max_episode_steps == 200
    for seed in range(10):
        np.testing.assert_array_equal(env.reset(seed=seed)[0], ref.reset(seed=seed)[0])
    rng = np.random.default_rng(1)
    env, ref = env.unwrapped, ref.unwrapped  # one-step checks, no time limit
    clipped = 0
    for _ in range(3000):
        # States past the speed limit and actions past the torque limit are included on purpose.
        theta, theta_dot = rng.uniform(-7, 7), rng.uniform(-9, 9)
        u = rng.uniform(-3, 3, size=1).astype(np.float32)
        env.set_state(np.array([theta]), np.array([theta_dot]))
        ref.state = np.array([theta, theta_dot])
        obs, reward, term, trunc, _ = env.step(u)
        ref_obs, ref_reward, *_ = ref.step(u)
        assert np.abs(obs - ref_obs).max() <= 1e-6
        assert abs(reward - ref_reward) <= 1e-6
        assert not term and not trunc
        clipped += abs(ref_obs[2]) == 8.0
    assert clipped > 100  # the speed limit was exercised


def test_speed_limit_is_applied_before_the_position_update():
    env = gym.make("PendulumXi-v0").unwrapped
    env.reset(seed=0)
    env.set_state(np.array([0.5]), np.array([7.9]))
    env.step(np.array([2.0], dtype=np.float32))
    assert env.data.qvel[0] == 8.0
    assert env.data.qpos[0] == pytest.approx(0.5 + 8.0 * 0.05, abs=1e-12)


def test_damping_slows_the_swing():
    free = gym.make("PendulumXi-v0").unwrapped
    damped = gym.make("PendulumXi-v0", damping=0.5).unwrapped
    for env in (free, damped):
        env.reset(seed=0)
        env.set_state(np.array([np.pi / 2]), np.array([0.0]))
        for _ in range(10):
            env.step(np.zeros(1, dtype=np.float32))
    assert abs(damped.data.qvel[0]) < abs(free.data.qvel[0])
    assert damped.xi["damping"] == {"hinge": 0.5}


def test_time_limit_truncates_at_200():
    env = gym.make("PendulumXi-v0")
    env.reset(seed=0)
    for t in range(200):
        _, _, term, trunc, _ = env.step(np.zeros(1, dtype=np.float32))
        assert not term
        assert trunc == (t == 199)
