"""The evaluation protocol every command and the benchmark share: which episodes, seeded how.

An evaluation of ``episodes`` episodes with seed ``seed`` resets episode ``i`` with
``episode_seed(seed, i)``, acts with a deterministic policy until the episode terminates or is
truncated, and returns the undiscounted return of each episode, in episode order. The seeds come
from ``numpy.random.SeedSequence([seed, EVAL_STREAM, i])``: the same start states at every
evaluation of a run, none shared with training episodes (another stream), and independent
across seeds. `mvc train`, `mvc transfer`, `mvc eval`, `MVC.learn`'s evaluations and every phase
of `mvc bench` evaluate through `evaluate_policy`, so their curves can be compared.

The policy maps a batch of observations ``(n, *obs_shape)`` to a batch of actions. Given several
envs, ``evaluate_policy`` runs that many episodes side by side, one policy call per step for all
of them; each episode's start state depends on its index only, so a policy that acts on each row
alone gives the same returns as the episodes run one after the other. `side_by_side(env, n)`
makes the envs for that from one env. numpy only: any agent of any framework can be evaluated
this way.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np

EVAL_STREAM = 1
"""The random stream of evaluation episodes (training episodes use stream 0)."""

Policy = Callable[[np.ndarray], Any]
"""A deterministic policy: observations ``(n, *obs_shape)`` -> actions ``(n, *action_shape)``."""


def episode_seed(seed: int, index: int) -> int:
    """The reset seed of evaluation episode ``index`` of an evaluation seeded with ``seed``."""
    return int(np.random.SeedSequence([int(seed), EVAL_STREAM, int(index)]).generate_state(1)[0])


def evaluate_policy(policy: Policy, env: gym.Env | Sequence[gym.Env], episodes: int,
                    seed: int) -> list[float]:
    """Returns of ``episodes`` episodes of ``policy``, episode ``i`` reset with
    ``episode_seed(seed, i)``; with a sequence of envs, ``len(env)`` episodes run side by side.

    Raises ``ValueError`` for fewer than one episode or env, and for a policy whose batch of
    actions does not have one row per observation.
    """
    envs = list(env) if isinstance(env, (list, tuple)) else [env]
    if episodes < 1:
        raise ValueError(f"an evaluation needs at least one episode, got {episodes}")
    if not envs:
        raise ValueError("an evaluation needs at least one env")
    returns = [0.0] * episodes
    running: dict[int, list[Any]] = {}  # env slot -> [episode index, observation]
    started = 0

    def start(slot: int) -> None:
        nonlocal started
        if started < episodes:
            obs, _ = envs[slot].reset(seed=episode_seed(seed, started))
            running[slot] = [started, obs]
            started += 1

    for slot in range(len(envs)):
        start(slot)
    while running:
        slots = sorted(running)
        actions = np.asarray(policy(np.stack([running[s][1] for s in slots])))
        if actions.ndim == 0 or len(actions) != len(slots):
            raise ValueError(f"the policy returned actions of shape {actions.shape} for "
                             f"{len(slots)} observations; expected one row per observation")
        for slot, action in zip(slots, actions, strict=True):
            episode = running[slot][0]
            obs, reward, terminated, truncated, _ = envs[slot].step(action)
            returns[episode] += float(reward)
            if terminated or truncated:
                del running[slot]
                start(slot)
            else:
                running[slot][1] = obs
    return returns


def side_by_side(env: gym.Env, n: int) -> list[gym.Env]:
    """`env` and up to ``n - 1`` more made from its spec, with the same physics, for
    `evaluate_policy` to run ``n`` episodes at once.

    Each copy is made afresh by ``gym.make(env.spec)`` (the same id, keywords and recordable
    wrappers), so it starts from the env's construction state. Where that cannot reproduce
    `env` (no spec, a wrapper Gymnasium cannot recreate, or physics edited after construction,
    so that ``xi`` differs), the result is ``[env]`` and the episodes run one after the other.
    """
    envs = [env]
    if n <= 1 or env.spec is None:
        return envs
    try:
        envs += [gym.make(env.spec) for _ in range(n - 1)]
    except (gym.error.Error, ValueError, TypeError):
        return [env]
    xi = getattr(env.unwrapped, "xi", None)
    if any(getattr(e.unwrapped, "xi", None) != xi or type(e.unwrapped) is not type(env.unwrapped)
           for e in envs[1:]):
        for e in envs[1:]:
            e.close()
        return [env]
    return envs
