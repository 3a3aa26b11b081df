"""Env-steps per second of the batched env against the other ways of stepping many simulations.

    python benchmarks/vector_speed.py [--envs HalfCheetah Hopper Ant Humanoid] [--sizes 8 64 256]
        [--rounds 3] [--env-steps 6000] [--skip ROW ...] [--no-extra] [--json FILE]

For each task and num_envs, random actions, one process, the median of ``--rounds`` timed runs
(interleaved, so that the machine's noise falls on every row alike):

- ``batched-1`` / ``batched-2``: ``gym.make_vec(<Task>Xi-v0, num_envs=N, num_threads=1 | 2)``
  (mvc_envs.batched: observations, rewards, info terms, terminations, resets);
- ``sync`` / ``async``: Gymnasium's ``SyncVectorEnv`` / ``AsyncVectorEnv`` of the same Xi id
  (``async`` is left out at 256 envs: 256 processes on a few cores);
- ``envpool-1`` / ``envpool-2``: EnvPool 1.2.5's ``<Task>-v5`` at that many threads, where
  ``pip install envpool==1.2.5`` installed it (a speed reference: it brings its own MuJoCo);
- ``raw-1`` / ``raw-2``: ``mujoco.batch.Batch.step`` of the same model with the controls written
  and the observation concatenated, no task logic and no resets: the floor.

Then, on HalfCheetah at 64 envs and 2 threads: a different physics in every sub-env (gravity, by
``expand``; mass, by a compiled model per sub-env) against one for all, randomisation at every
reset (``randomize={"mass": ...}``, 100-step episodes, against the same without it), and the time
of a step at 256 envs over that at 64. Every ratio is of two rows of this one run.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections.abc import Callable
from pathlib import Path

import gymnasium as gym
import numpy as np
from mujoco import batch as mjbatch

import mvc_envs
from mvc_bench.runtime import cpu

Maker = Callable[[], tuple[Callable[[np.ndarray], object], Callable[[], object], object]]


def actions_for(space: gym.spaces.Box, n: int, steps: int) -> np.ndarray:
    rng = np.random.default_rng(0)
    return rng.uniform(space.low, space.high, (steps, n, *space.shape)).astype(np.float32)


def timed(step: Callable[[np.ndarray], object], actions: np.ndarray) -> float:
    """Env-steps per second of stepping through ``actions`` (steps, n, ...), after 5 warm-up steps."""
    for a in actions[:5]:
        step(a)
    tic = time.perf_counter()
    for a in actions[5:]:
        step(a)
    return (len(actions) - 5) * actions.shape[1] / (time.perf_counter() - tic)


def gym_vec(env_id: str, n: int, **kwargs) -> Callable[[np.ndarray], object]:
    vec = gym.make_vec(env_id, num_envs=n, **kwargs)
    vec.reset(seed=0)
    return vec.step, vec.close


def raw_batch(env_id: str, n: int, threads: int) -> tuple[Callable, Callable]:
    env = gym.make(env_id).unwrapped
    batch = mjbatch.Batch(env.model, n, threads)
    ctrl, qpos, qvel = batch.bind("ctrl"), batch.bind("qpos"), batch.bind("qvel")
    skip = env.frame_skip

    def step(a: np.ndarray) -> None:
        ctrl[:] = a
        batch.step(nstep=skip)
        np.concatenate([qpos[:, 1:], qvel], axis=1)

    return step, lambda: None


def envpool_vec(task: str, n: int, threads: int) -> tuple[Callable, Callable] | None:
    try:
        import envpool
    except ImportError:
        return None
    vec = envpool.make_gymnasium(f"{task}-v5", num_envs=n, batch_size=n, num_threads=threads, seed=0)
    vec.reset()
    return vec.step, vec.close


def rows_for(task: str, n: int) -> dict[str, Callable[[], tuple[Callable, Callable] | None]]:
    env_id = f"{task}Xi-v0"
    rows = {
        "batched-1": lambda: gym_vec(env_id, n, num_threads=1),
        "batched-2": lambda: gym_vec(env_id, n, num_threads=2),
        "sync": lambda: gym_vec(env_id, n, vectorization_mode="sync"),
        "async": lambda: gym_vec(env_id, n, vectorization_mode="async"),
        "envpool-1": lambda: envpool_vec(task, n, 1),
        "envpool-2": lambda: envpool_vec(task, n, 2),
        "raw-1": lambda: raw_batch(env_id, n, 1),
        "raw-2": lambda: raw_batch(env_id, n, 2),
    }
    if n > 64:
        del rows["async"]
    return rows


def extra_rows(n: int) -> dict[str, Callable[[], tuple[Callable, Callable] | None]]:
    env_id = "HalfCheetahXi-v0"
    gravities = [{"gravity": float(g)} for g in np.linspace(-5, -20, n)]
    masses = [{"mass": float(m)} for m in np.linspace(10, 20, n)]
    return {
        "one physics": lambda: gym_vec(env_id, n, num_threads=2),
        "gravity per sub-env (expand)": lambda: gym_vec(env_id, n, num_threads=2, xis=gravities),
        "mass per sub-env (models)": lambda: gym_vec(env_id, n, num_threads=2, xis=masses),
        "100-step episodes": lambda: gym_vec(env_id, n, num_threads=2, max_episode_steps=100),
        "100-step, mass drawn at reset": lambda: gym_vec(
            env_id, n, num_threads=2, max_episode_steps=100,
            randomize={"mass": mvc_envs.Uniform(10.0, 20.0)}),
    }


def measure(rows: dict, space: gym.spaces.Box, n: int, steps: int, rounds: int) -> dict[str, float]:
    actions = actions_for(space, n, steps + 5)
    made = {}
    for name, make in rows.items():
        built = make()
        if built is not None:
            made[name] = built
    rates: dict[str, list[float]] = {name: [] for name in made}
    for _ in range(rounds):
        for name, (step, _close) in made.items():
            rates[name].append(timed(step, actions))
    for _step, close in made.values():
        close()
    return {name: statistics.median(r) for name, r in rates.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--envs", nargs="+", default=["HalfCheetah", "Hopper", "Ant", "Humanoid"])
    parser.add_argument("--sizes", nargs="+", type=int, default=[8, 64, 256])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--env-steps", type=int, default=6000,
                        help="env-steps per timed run (num_envs x steps; at least 20 steps)")
    parser.add_argument("--skip", nargs="+", default=[], metavar="ROW",
                        help="rows to leave out (e.g. async), for a shorter run")
    parser.add_argument("--no-extra", action="store_true",
                        help="leave out the HalfCheetah rows of physics per sub-env and randomisation")
    parser.add_argument("--json", type=Path, help="write every figure here")
    args = parser.parse_args()
    machine = cpu()
    print(f"CPU: {machine['model']} ({', '.join(machine['isa']) or 'no AVX-512/AMX'}), "
          f"{args.rounds} rounds, median env-steps/s")
    results: dict[str, dict] = {"cpu": machine, "rounds": args.rounds, "tasks": {}, "extra": {}}
    for task in args.envs:
        space = gym.make(f"{task}Xi-v0").action_space
        for n in args.sizes:
            steps = max(20, args.env_steps // n)
            rows = {k: v for k, v in rows_for(task, n).items() if k not in args.skip}
            rates = measure(rows, space, n, steps, args.rounds)
            results["tasks"].setdefault(task, {})[str(n)] = rates
            cells = "  ".join(f"{k} {v / 1e3:6.1f}k" for k, v in rates.items())
            b2 = rates["batched-2"]
            ratios = [f"x sync {b2 / rates['sync']:.2f}"] if "sync" in rates else []
            ratios += [f"/ raw-2 {b2 / rates['raw-2']:.2f}",
                       f"/ raw-1 {rates['batched-1'] / rates['raw-1']:.2f} (1 thread)"]
            if "envpool-2" in rates:
                ratios.insert(1, f"x envpool-2 {b2 / rates['envpool-2']:.2f}")
                ratios.insert(2, f"x envpool-1 {rates['batched-1'] / rates['envpool-1']:.2f} (1 thread)")
            print(f"{task:12s} {n:4d}  {cells}\n{'':18s}batched-2: {', '.join(ratios)}", flush=True)
    if "HalfCheetah" in args.envs and not args.no_extra:
        space = gym.make("HalfCheetahXi-v0").action_space
        extra = measure(extra_rows(64), space, 64, max(20, args.env_steps // 64), args.rounds)
        results["extra"] = extra
        one = extra["one physics"]
        print("HalfCheetah, 64 envs, 2 threads:")
        for name, rate in extra.items():
            print(f"  {name:32s} {rate / 1e3:6.1f}k")
        drawn = extra["100-step episodes"] / extra["100-step, mass drawn at reset"] - 1
        print(f"  cost of a gravity per sub-env: {one / extra['gravity per sub-env (expand)'] - 1:+.1%}; "
              f"of a mass per sub-env: {one / extra['mass per sub-env (models)'] - 1:+.1%}; of a mass "
              f"drawn at every reset: {drawn:+.1%}")
        rates = results["tasks"].get("HalfCheetah", {})
        if "64" in rates and "256" in rates:
            ratio = rates["64"]["batched-2"] / rates["256"]["batched-2"] * 4
            print(f"  a step of 256 envs takes {ratio:.2f} x the time of a step of 64 (batched-2)")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(results, indent=1) + "\n")
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
