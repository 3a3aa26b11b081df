"""How an agent recovers from a change of physics at step ``t``: the steps until its return
recovers to a stated fraction of its level before the change, and its regret over a window.

Both work on any curve ``(x, y)``: a bench's target phase (``x`` the evaluation steps, ``y`` the
mean returns, the change at step 0 and the level before it the source's final score), or one
episode whose physics changes within it (``ScheduledXi(..., every_steps=N)``, a live
``update_xi``), where ``episode_adaptation`` smooths the per-step rewards first.

    recovery_steps(x, y, change_at, level, 0.9)   # steps after the change, or None
    regret(x, y, change_at, level, window)        # mean shortfall below the level, per step
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def threshold(level: float, fraction: float) -> float:
    """The return that counts as recovered: ``fraction`` of ``level`` (for a negative level,
    ``level - (1 - fraction) |level|``, so that a fraction below 1 is always below the level)."""
    return level - (1.0 - fraction) * abs(level)


def recovery_steps(x: Sequence[float], y: Sequence[float], change_at: float, level: float,
                   fraction: float) -> float | None:
    """The steps from ``change_at`` to the first point at or after it whose ``y`` is at least
    ``threshold(level, fraction)``; None where none is."""
    goal = threshold(level, fraction)
    for xi, yi in zip(x, y, strict=True):
        if xi >= change_at and yi >= goal:
            return float(xi - change_at)
    return None


def regret(x: Sequence[float], y: Sequence[float], change_at: float, level: float,
           window: float) -> float:
    """The mean shortfall ``level - y`` over ``[change_at, change_at + window]``: the trapezoid
    integral of the curve's shortfall (negative where it is above the level) divided by
    ``window``. The curve is linearly interpolated at the window's ends; it must cover them."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    end = change_at + window
    if window <= 0:
        raise ValueError(f"the regret window must be positive, got {window}")
    if x[0] > change_at or x[-1] < end:
        raise ValueError(f"the curve covers [{x[0]}, {x[-1]}], not the window [{change_at}, {end}]")
    inside = (x > change_at) & (x < end)
    xs = np.concatenate([[change_at], x[inside], [end]])
    ys = np.interp(xs, x, y)
    return float(np.trapezoid(level - ys, xs) / window)


def episode_adaptation(rewards: Sequence[float], change_at: int, fraction: float, window: int,
                       smooth: int = 10) -> dict[str, float | None]:
    """The adaptation within one episode whose physics changed before step ``change_at`` (0-based
    index of the first reward under the new physics): the level is the mean reward of the
    ``window`` steps before the change, the curve the trailing mean of ``smooth`` rewards; returns
    ``recovery_steps``, ``regret`` (over ``window`` steps after the change) and the ``level``."""
    r = np.asarray(rewards, dtype=float)
    if not 0 < change_at < len(r):
        raise ValueError(f"change_at must be inside the episode (1 .. {len(r) - 1}), got {change_at}")
    if smooth < 1 or window < 1:
        raise ValueError(f"smooth and window must be >= 1, got {smooth} and {window}")
    level = float(r[max(0, change_at - window):change_at].mean())
    smoothed = np.convolve(r, np.ones(smooth) / smooth, mode="full")[:len(r)]
    smoothed[:smooth - 1] = np.cumsum(r[:smooth - 1]) / np.arange(1, smooth)
    steps = np.arange(len(r), dtype=float)
    # The trailing mean at a step after the change holds only rewards after it.
    after = steps >= change_at + smooth - 1
    recovered = recovery_steps(steps[after], smoothed[after], change_at, level, fraction)
    end = min(len(r) - 1, change_at + window)
    return {"level": level, "recovery_steps": recovered,
            "regret": regret(steps, r, change_at, level, end - change_at)}
