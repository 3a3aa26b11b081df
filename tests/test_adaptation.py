"""Adaptation after a change of physics: recovery steps and regret, by hand."""

from __future__ import annotations

import numpy as np
import pytest

from mvc_bench.adaptation import episode_adaptation, recovery_steps, regret, threshold


def test_recovery_is_the_first_point_at_the_fraction_of_the_level():
    x, y = [0, 100, 200, 300], [-900.0, -400.0, -160.0, -140.0]
    # level -150, fraction 0.9: recovered at -165 or above, first at step 200.
    assert threshold(-150.0, 0.9) == pytest.approx(-165.0)
    assert recovery_steps(x, y, 0, -150.0, 0.9) == 200
    assert recovery_steps(x, y, 0, -150.0, 1.0) == 300
    assert recovery_steps(x, y, 0, -100.0, 1.0) is None
    assert threshold(200.0, 0.5) == 100.0 and recovery_steps([0, 10], [50.0, 120.0], 0, 200.0, 0.5) == 10


def test_regret_is_the_mean_shortfall_by_trapezoids_with_the_ends_interpolated():
    x, y = [0, 100, 200], [0.0, 50.0, 100.0]
    # Shortfall 100 - y: a line from 100 to 0; its mean over [0, 200] is 50, over [0, 100] is 75.
    assert regret(x, y, 0, 100.0, 200) == pytest.approx(50.0)
    assert regret(x, y, 0, 100.0, 100) == pytest.approx(75.0)
    # From 50 to 150: y goes 25 .. 75, shortfall 75 .. 25, mean 50.
    assert regret(x, y, 50, 100.0, 100) == pytest.approx(50.0)
    with pytest.raises(ValueError, match="covers"):
        regret(x, y, 0, 100.0, 300)


def test_an_episode_whose_reward_drops_at_the_change_and_climbs_back():
    rewards = np.concatenate([np.full(50, 1.0), np.linspace(0.0, 1.0, 51)[:-1], np.full(50, 1.0)])
    out = episode_adaptation(rewards, change_at=50, fraction=0.9, window=50, smooth=1)
    assert out["level"] == 1.0
    # Rewards after the change are i / 50 for i = 0 .. 49: 0.9 first at i = 45.
    assert out["recovery_steps"] == 45
    # Shortfall 1 - i/50 over 50 steps by trapezoids, and its mean.
    xs = np.arange(51)
    ys = np.concatenate([np.linspace(0.0, 1.0, 51)[:-1], [1.0]])
    assert out["regret"] == pytest.approx(np.trapezoid(1 - ys, xs) / 50)
    smoothed = episode_adaptation(rewards, change_at=50, fraction=0.9, window=50, smooth=5)
    # The trailing mean of 5 reaches 0.9 four steps later than the rewards do.
    assert smoothed["recovery_steps"] == 47
    with pytest.raises(ValueError, match="change_at must be inside"):
        episode_adaptation(rewards, change_at=0, fraction=0.9, window=5)


def _by_hand(env_id, change, change_at, steps, episodes, seed, action):
    """Each episode on its own env, reset by the evaluation protocol, the change applied live
    after ``change_at`` steps; 0 after a termination."""
    import gymnasium as gym

    from mvc_envs.evaluation import episode_seed

    rows = []
    for i in range(episodes):
        env = gym.make(env_id)
        env.reset(seed=episode_seed(seed, i))
        row = []
        for t in range(steps):
            if t == change_at:
                env.unwrapped.update_xi(change)
            _, reward, terminated, truncated, _ = env.step(action(t, env))
            row.append(float(reward))
            if terminated or truncated:
                break
        rows.append(row + [0.0] * (steps - len(row)))
    return np.mean(rows, axis=0)


def test_a_change_within_an_episode_is_the_envs_own_live_edit_side_by_side():
    import gymnasium as gym

    import mvc_envs  # noqa: F401
    from mvc_bench.adaptation import change_within_episode

    env = gym.make("PendulumXi-v0")  # 200 steps: change at 150 leaves a window of 50
    push = np.array([[1.5]], np.float32)
    got = change_within_episode(lambda obs: np.repeat(push, len(obs), axis=0), env, {"mass": 2.0},
                                150, 3, seed=4)
    assert got["change_at"] == 150 and got["window"] == 50 and len(got["rewards"]) == 200
    assert got["episodes"] == got["reached"] == 3  # the pendulum never ends early
    expected = _by_hand("PendulumXi-v0", {"mass": 2.0}, 150, 200, 3, 4, lambda t, e: push[0])
    np.testing.assert_array_equal(got["rewards"], expected)
    plain = _by_hand("PendulumXi-v0", {}, 10**9, 200, 3, 4, lambda t, e: push[0])
    assert np.array_equal(expected[:150], plain[:150]) and not np.array_equal(expected[150:], plain[150:])
    # It measures with episode_adaptation: the level is the mean reward of the 50 steps before.
    measured = episode_adaptation(got["rewards"], 150, 0.9, got["window"])
    assert measured["level"] == pytest.approx(float(np.mean(expected[100:150])))


def test_an_episode_that_ends_counts_zero_and_a_change_that_needs_a_recompile_is_refused():
    import gymnasium as gym

    import mvc_envs  # noqa: F401
    from mvc_bench.adaptation import NotLive, change_within_episode

    # InvertedPendulum left alone falls within a few dozen steps: the mean reward is the share of
    # episodes still up, 0 once all have ended; one of the four ends before the change at 20.
    env = gym.make("InvertedPendulumXi-v0")
    still, push = np.zeros(1, np.float32), np.ones(1, np.float32)
    got = change_within_episode(lambda obs: np.tile(still, (len(obs), 1)), env, {"gravity": -15.0},
                                20, 4, seed=0)
    expected = _by_hand("InvertedPendulumXi-v0", {"gravity": -15.0}, 20, 40, 4, 0, lambda t, e: still)
    assert got["window"] == 20 and got["episodes"] == 4 and got["reached"] == 3
    np.testing.assert_array_equal(got["rewards"], expected)
    assert expected[19] == 0.75 and expected[-1] == 0.0
    # A constant push topples it within 3 steps: no episode meets a change at 400.
    long = change_within_episode(lambda obs: np.tile(push, (len(obs), 1)), env, {"gravity": -15.0},
                                 400, 2, seed=0)
    assert long["reached"] == 0 and len(long["rewards"]) == 800 and long["rewards"][0] == 1.0
    assert not any(long["rewards"][3:])
    with pytest.raises(NotLive, match="length, mass of PendulumXi-v0 cannot change within an episode"):
        change_within_episode(lambda obs: obs[:, :1], gym.make("PendulumXi-v0"),
                              {"mass": 2.0, "length": 2.0}, 50, 2, seed=0)
    with pytest.raises(ValueError, match=r"change_at must be in 1 .. 199"):
        change_within_episode(lambda obs: obs[:, :1], gym.make("PendulumXi-v0"), {"mass": 2.0},
                              200, 2, seed=0)
