"""How an agent recovers from a change of physics at step ``t``: the steps until its return
recovers to a stated fraction of its level before the change, and its regret over a window.

Both work on any curve ``(x, y)``: a bench's target phase (``x`` the evaluation steps, ``y`` the
mean returns, the change at step 0 and the level before it the source's final score), or one
episode whose physics changes within it (``ScheduledXi(..., every_steps=N)``, a live
``update_xi``), where ``episode_adaptation`` smooths the per-step rewards first.

    recovery_steps(x, y, change_at, level, 0.9)   # steps after the change, or None
    regret(x, y, change_at, level, window)        # mean shortfall below the level, per step

``change_within_episode`` runs a policy's episodes through a live change of physics (what
``mvc bench --change-at`` records on every target), and ``episode_adaptation`` measures them.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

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


def trailing_mean(rewards: Sequence[float], smooth: int = 10) -> np.ndarray:
    """The mean of the last ``smooth`` rewards at each step (of all so far, before the
    ``smooth``-th)."""
    r = np.asarray(rewards, dtype=float)
    out = np.convolve(r, np.ones(smooth) / smooth, mode="full")[:len(r)]
    head = min(smooth - 1, len(r))
    out[:head] = np.cumsum(r[:head]) / np.arange(1, head + 1)
    return out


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
    smoothed = trailing_mean(r, smooth)
    steps = np.arange(len(r), dtype=float)
    # The trailing mean at a step after the change holds only rewards after it.
    after = steps >= change_at + smooth - 1
    recovered = recovery_steps(steps[after], smoothed[after], change_at, level, fraction)
    end = min(len(r) - 1, change_at + window)
    return {"level": level, "recovery_steps": recovered,
            "regret": regret(steps, r, change_at, level, end - change_at)}


class NotLive(ValueError):
    """A change of physics that the live model cannot take within an episode (it needs the model
    recompiled: a ``length``, a ``density``, a parameter back to its default)."""


def change_within_episode(policy: Any, env: Any, change: Mapping[str, Any], change_at: int,
                          episodes: int, seed: int) -> dict[str, Any]:
    """The mean reward per step of ``episodes`` episodes of ``policy`` whose physics changes
    live (``update_xi``) to ``change`` after ``change_at`` steps: the reward at index
    ``change_at`` is the first under the new physics.

    The episodes are the evaluation protocol's (episode ``i`` reset with
    ``episode_seed(seed, i)``), run side by side on copies of ``env`` made from its spec, one
    policy call per step for all. Each runs ``change_at + window`` steps, ``window`` being
    ``change_at`` or the steps the time limit leaves after it, whichever is fewer; an episode
    that terminates earlier counts reward 0 from then on (the return it forgoes). Returns
    ``{"change_at", "window", "episodes", "reached", "rewards"}``: ``reached`` of the
    ``episodes`` were still running at the change, ``rewards`` is the mean over all episodes at
    each step, for ``episode_adaptation``. ``NotLive`` where the change needs a recompile; ``ValueError``
    where the time limit leaves no step after ``change_at``, or ``env`` cannot be remade.
    """
    import gymnasium as gym

    from mvc_envs.evaluation import _actions_for, episode_seed

    horizon = env.spec.max_episode_steps if env.spec is not None else None
    if horizon is None or not 0 < change_at < horizon:
        raise ValueError(f"change_at must be in 1 .. {(horizon or 2) - 1} (the steps of an episode "
                         f"of {getattr(env.spec, 'id', env)} less one), got {change_at}")
    window = min(change_at, horizon - change_at)
    probe = gym.make(env.spec)
    try:  # before any episode runs
        probe.reset(seed=episode_seed(seed, 0))
        probe.unwrapped.update_xi(change)
    except ValueError:
        raise NotLive(f"{', '.join(sorted(change))} of {env.spec.id} cannot change within an "
                      "episode (the model would be recompiled)") from None
    finally:
        probe.close()
    envs = [gym.make(env.spec) for _ in range(episodes)]
    xi = getattr(env.unwrapped, "xi", None)
    if any(getattr(e.unwrapped, "xi", None) != xi for e in envs):
        raise ValueError(f"{env.spec.id} cannot be remade from its spec with its physics")
    rewards = np.zeros((episodes, change_at + window))
    obs = [e.reset(seed=episode_seed(seed, i))[0] for i, e in enumerate(envs)]
    running, reached = list(range(episodes)), 0
    try:
        for step in range(change_at + window):
            if step == change_at:
                reached = len(running)
                for i in running:
                    envs[i].unwrapped.update_xi(change)
            actions = _actions_for(policy, np.stack([obs[i] for i in running]))
            still = []
            for i, action in zip(running, actions, strict=True):
                obs[i], reward, terminated, truncated, _ = envs[i].step(action)
                rewards[i, step] = float(reward)
                if not (terminated or truncated):
                    still.append(i)
            running = still
            if not running:
                break
    finally:
        for e in envs:
            e.close()
    return {"change_at": change_at, "window": window, "episodes": episodes, "reached": reached,
            "rewards": rewards.mean(axis=0).tolist()}
