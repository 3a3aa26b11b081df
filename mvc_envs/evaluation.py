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


def evaluate_policy(policy: Policy, env: gym.Env | Sequence[gym.Env] | gym.vector.VectorEnv,
                    episodes: int, seed: int, costs: list[dict[str, float]] | None = None) -> list[float]:
    """Returns of ``episodes`` episodes of ``policy``, episode ``i`` reset with
    ``episode_seed(seed, i)``; with a sequence of envs, or a vector env (``evaluation_envs``),
    that many episodes run side by side.

    ``costs``, where given, receives one entry per episode, in episode order, from the safety
    constraints' ``info["cost"]`` (``mvc_envs.challenges.SafetyXi``): ``steps``, ``violations``
    (the steps with a cost), ``cost`` (their sum) and ``violated`` (for each constraint of
    ``info["constraints"]``, the steps it was not satisfied); an env without constraints counts none.

    Raises ``ValueError`` for fewer than one episode or env, and for a policy whose batch of
    actions does not have one row per observation.
    """
    if episodes < 1:
        raise ValueError(f"an evaluation needs at least one episode, got {episodes}")
    tally: list[dict[str, Any]] = [{"steps": 0, "violations": 0, "cost": 0.0, "violated": {}}
                                   for _ in range(episodes)]
    if isinstance(env, gym.vector.VectorEnv):
        returns = _evaluate_vector(policy, env, episodes, seed, tally)
        if costs is not None:
            costs.extend(tally)
        return returns
    envs = list(env) if isinstance(env, (list, tuple)) else [env]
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
        actions = _actions_for(policy, np.stack([running[s][1] for s in slots]))
        for slot, action in zip(slots, actions, strict=True):
            episode = running[slot][0]
            obs, reward, terminated, truncated, info = envs[slot].step(action)
            returns[episode] += float(reward)
            _count_cost(tally[episode], info.get("cost", 0.0), info.get("constraints", {}))
            if terminated or truncated:
                del running[slot]
                start(slot)
            else:
                running[slot][1] = obs
    if costs is not None:
        costs.extend(tally)
    return returns


def _count_cost(entry: dict[str, Any], cost: float, constraints: Any) -> None:
    entry["steps"] += 1
    entry["violations"] += int(cost > 0)
    entry["cost"] += float(cost)
    for name, satisfied in constraints.items():
        entry["violated"][name] = entry["violated"].get(name, 0) + int(not satisfied)


def _actions_for(policy: Policy, obs: np.ndarray) -> np.ndarray:
    actions = np.asarray(policy(obs))
    if actions.ndim == 0 or len(actions) != len(obs):
        raise ValueError(f"the policy returned actions of shape {actions.shape} for "
                         f"{len(obs)} observations; expected one row per observation")
    return actions


def _evaluate_vector(policy: Policy, vec: gym.vector.VectorEnv, episodes: int, seed: int,
                     tally: list[dict[str, float]]) -> list[float]:
    """``evaluate_policy`` on the sub-envs of a vector env: each slot runs episodes one after
    the other, reset (``reset_mask``) with its episode's seed; the policy sees the running slots'
    observations in slot order, as with a sequence of envs, and idle slots step with zeros."""
    n = vec.num_envs
    returns = [0.0] * episodes
    slot_episode = [-1] * n
    started = 0

    def start(slots: list[int], obs: np.ndarray | None) -> np.ndarray:
        nonlocal started
        seeds: list[int | None] = [None] * n
        mask = np.zeros(n, dtype=bool)
        for slot in slots:
            slot_episode[slot] = -1
            if started < episodes:
                seeds[slot], slot_episode[slot], mask[slot] = episode_seed(seed, started), started, True
                started += 1
        if not mask.any():
            return obs
        fresh, _ = vec.reset(seed=seeds, options={"reset_mask": mask})
        return fresh if obs is None else np.where(mask.reshape(-1, *[1] * (fresh.ndim - 1)), fresh, obs)

    obs = start(list(range(n)), None)
    while any(e >= 0 for e in slot_episode):
        slots = [s for s in range(n) if slot_episode[s] >= 0]
        chosen = _actions_for(policy, obs[slots])
        # The policy's own dtype, as a single env is given it.
        actions = np.zeros((n, *chosen.shape[1:]), dtype=chosen.dtype)
        actions[slots] = chosen
        obs, rewards, terminated, truncated, info = vec.step(actions)
        cost = info.get("cost", np.zeros(n))
        constraints = {k: v for k, v in info.get("constraints", {}).items() if not k.startswith("_")}
        ended = []
        for slot in slots:
            returns[slot_episode[slot]] += float(rewards[slot])
            _count_cost(tally[slot_episode[slot]], cost[slot],
                        {k: v[slot] for k, v in constraints.items()})
            if terminated[slot] or truncated[slot]:
                ended.append(slot)
        if ended:
            obs = start(ended, obs)
    return returns


def evaluation_envs(env: gym.Env, n: int) -> gym.vector.VectorEnv | list[gym.Env]:
    """What `evaluate_policy` runs ``n`` episodes of ``env`` on at once: the batched env of
    ``env``'s id (``mvc_envs.batched``, one call of ``mujoco.batch`` a step for all episodes)
    where ``env`` is what ``gym.make`` gave for an id that has one, else `side_by_side`."""
    n = max(1, min(n, 1 << 16))
    spec = env.spec
    if n > 1 and spec is not None and not spec.additional_wrappers:
        from mvc_envs.registration import BatchedEntry

        if isinstance(spec.vector_entry_point, BatchedEntry) and hasattr(env.unwrapped, "xi"):
            from mvc_envs.batched import BatchedXiEnv

            vec = BatchedXiEnv(spec.id, n, autoreset_mode="Disabled",
                               max_episode_steps=spec.max_episode_steps, **spec.kwargs)
            if all(xi == env.unwrapped.xi for xi in vec.xis):
                return vec
            vec.close()
    return side_by_side(env, n)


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


def evaluate_slots(policy: Policy, env: gym.vector.VectorEnv | Sequence[gym.Env],
                   indices: Sequence[int], seed: int, groups: Sequence[int] | None = None
                   ) -> list[float]:
    """One episode per slot, all side by side: slot ``j`` (sub-env ``j`` of a vector env, or
    env ``j`` of a list) runs evaluation episode ``indices[j]``, reset with
    ``episode_seed(seed, indices[j])``; returns each slot's return, in slot order.

    This is how `mvc sweep` runs the episodes of many contexts at once (a sub-env per context
    and episode): each slot's episode is the one `evaluate_policy` runs as episode
    ``indices[j]`` on that slot's env. The policy sees the running slots' observations in slot
    order, in one call a step; with ``groups`` (a group per slot), in one call a step per group,
    on that group's running slots. A group whose slots are one context's episodes then gets
    exactly the batches `evaluate_policy` gives it, so that even a policy whose float rounding
    depends on the batch (a torch network) acts as it does there. A vector env must not
    autoreset (``autoreset_mode="Disabled"``): a finished slot steps on with zeros, its rewards
    ignored.
    """
    vector = isinstance(env, gym.vector.VectorEnv)
    envs = env if vector else list(env)
    n = env.num_envs if vector else len(envs)
    if len(indices) != n or (groups is not None and len(groups) != n):
        raise ValueError(f"{len(indices)} episode indices (and groups) for {n} envs")
    if vector:
        obs, _ = env.reset(seed=[episode_seed(seed, i) for i in indices])
    else:
        obs = np.stack([e.reset(seed=episode_seed(seed, i))[0] for e, i in zip(envs, indices, strict=True)])
    returns = [0.0] * n
    running = list(range(n))
    while running:
        batches = [running] if groups is None else [
            [s for s in running if groups[s] == g] for g in dict.fromkeys(groups[s] for s in running)]
        chosen = {s: a for batch in batches for s, a in zip(batch, _actions_for(policy, obs[batch]),
                                                             strict=True)}
        if vector:
            sample = next(iter(chosen.values()))
            actions = np.zeros((n, *sample.shape), dtype=sample.dtype)
            for s, a in chosen.items():
                actions[s] = a
            obs, rewards, terminated, truncated, _ = env.step(actions)
            for slot in running:
                returns[slot] += float(rewards[slot])
            running = [s for s in running if not (terminated[s] or truncated[s])]
            continue
        still = []
        for slot in running:
            obs[slot], reward, terminated, truncated, _ = envs[slot].step(chosen[slot])
            returns[slot] += float(reward)
            if not (terminated or truncated):
                still.append(slot)
        running = still
    return returns


def random_policy(action_space: gym.spaces.Box, seed: int) -> Policy:
    """A uniform random policy that is a function of the observation: each row's action is
    drawn from a generator seeded by ``seed`` and the row's bytes, so it is the same whether a
    state is acted on alone or in a batch (the baseline of a sweep's normalised scores)."""
    import hashlib

    low, high = action_space.low, action_space.high
    salt = int(seed).to_bytes(8, "little", signed=False)

    def policy(obs: np.ndarray) -> np.ndarray:
        rows = np.ascontiguousarray(obs, dtype=np.float64).reshape(len(obs), -1)
        out = np.empty((len(rows), *action_space.shape), dtype=action_space.dtype)
        for i, row in enumerate(rows):
            digest = hashlib.blake2b(row.tobytes(), digest_size=8, key=salt).digest()
            rng = np.random.default_rng(int.from_bytes(digest, "little"))
            out[i] = rng.uniform(low, high)
        return out

    return policy
