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
