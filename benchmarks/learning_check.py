"""MVC from scratch on one env, or resumed from checkpoints: mean evaluation return against env
steps, per seed.

    python benchmarks/learning_check.py [--env PendulumXi-v0] [--steps 10000] [--seeds 10]
        [--first-seed 0] [--every 2000] [--episodes 10] [--config pendulum-short] [--set field=value ...]
        [--target -200] [--json out.json] [--save DIR [--save-buffer]] [--resume DIR]
        [--update-threads 1]

At every multiple of ``--every`` and at ``--steps`` the greedy policy (no noise) is evaluated on
``--episodes`` episodes of a separate env (the loop's own evaluation seeds: fresh starts, the
same at every point). The table prints each seed's curve, the mean over seeds, the wall time per
seed, and how many seeds end at or above ``--target``. ``--set`` overrides config fields (YAML
values: ``--set k_initial=3``), so one lever can be measured against the preset it changes.
``--save DIR`` keeps each seed's final checkpoint as DIR/seed_N (for `benchmarks/diagnose.py`),
and with ``--save-buffer`` its replay buffer as well (for `mvc transfer --keep-buffer`).
``--resume DIR`` goes on with DIR/seed_N, saved with its buffer, to ``--steps`` in all (its
config must be the one ``--config`` and ``--set`` give, and every seed's run must have stopped
at the same step); its curve holds the points after that step. It repeats the uninterrupted run
exactly when the checkpoint was saved at an episode's end (a fresh episode starts after loading)
and at a multiple of ``--every``. Threads: 1 per process, or with ``--update-threads 2`` a
second one for the model updates (the same numbers, in less time where a second core is free).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

import gymnasium as gym
import torch

import mvc_envs  # noqa: F401  (registers the ids)
from mvc_agent import MVC, MVCConfig, load_config
from mvc_agent.checkpoint import CheckpointError
from mvc_agent.config import with_overrides
from mvc_agent.loop import evaluate
from mvc_bench import runtime
from mvc_envs.evaluation import evaluation_envs


def config_with(name: str, overrides: list[str]) -> MVCConfig:
    """The preset or file `name` with `field=value` overrides (values read as YAML)."""
    return with_overrides(load_config(name), overrides)


def run(env_id: str, seed: int, steps: int, every: int, episodes: int,
        config: MVCConfig, save: str | None = None, update_threads: int = 1,
        save_buffer: bool = False, model: MVC | None = None
        ) -> tuple[list[int], list[float], float]:
    """The evaluation curve of one seed, (steps, mean returns), and its wall time; `model` goes
    on with a loaded run (`resumed`) instead of a new one. Evaluations are at the multiples of
    `every` and at `steps`."""
    start = time.perf_counter()
    if model is None:
        model = MVC(gym.make(env_id), seed=seed, config=config, update_threads=update_threads)
    model.save_replay = save_buffer
    eval_envs = evaluation_envs(gym.make(env_id), episodes)
    points, curve = [], []
    while model.agent.steps < steps:
        upto = min(steps, (model.agent.steps // every + 1) * every)
        model.learn(upto - model.agent.steps, reset_num_timesteps=False)
        points.append(model.agent.steps)
        curve.append(statistics.mean(evaluate(model.agent, eval_envs, episodes, 0)))
        print(f"  seed {seed} step {model.agent.steps}: {curve[-1]:.1f} "
              f"({time.perf_counter() - start:.0f} s)", flush=True)
    if save:
        model.save(f"{save}/seed_{seed}")
    return points, curve, time.perf_counter() - start


def resumed(directory: str, seeds: list[int], env_id: str, config: MVCConfig, steps: int,
            update_threads: int) -> dict[int, MVC]:
    """Each seed's run saved at directory/seed_N, to go on exactly to `steps`, all checked before
    any trains. Refused (SystemExit, naming why) when one is missing or foreign, was saved
    without its replay buffer, is not a training run of `env_id`'s physics, seed and `config`
    (`MVC.resume_mismatch`), has `steps` already, or stopped at another step than the others."""
    models = {}
    for seed in seeds:
        path = f"{directory}/seed_{seed}"
        env = gym.make(env_id)
        try:
            model = MVC.load(path, env=env, update_threads=update_threads)
        except CheckpointError as error:
            raise SystemExit(f"--resume: {error}") from None
        mismatch = model.resume_mismatch(env, "train", seed, config)
        if mismatch is not None:
            raise SystemExit(f"--resume: {path} {mismatch[1]}")
        if not model.save_replay:
            raise SystemExit(f"--resume: {path} was saved without its replay buffer, so the run "
                             f"cannot go on as it was (save it with --save-buffer)")
        if model.agent.steps >= steps:
            raise SystemExit(f"--resume: {path} has {model.agent.steps} steps already; --steps "
                             f"is the total to reach, so give more than that")
        models[seed] = model
    at = {seed: model.agent.steps for seed, model in models.items()}
    if len(set(at.values())) > 1:
        raise SystemExit("--resume: the runs stopped at different steps, so their curves would "
                         "not share points: " + ", ".join(f"seed {s} at {n}" for s, n in at.items()))
    return models


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="PendulumXi-v0")
    parser.add_argument("--steps", type=int, default=10000)
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--every", type=int, default=2000)
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--config", default="pendulum-short")
    parser.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE")
    parser.add_argument("--target", type=float, default=-200.0)
    parser.add_argument("--json", default=None, help="also write the curves to this file")
    parser.add_argument("--save", default=None, help="keep each seed's checkpoint in DIR/seed_N")
    parser.add_argument("--save-buffer", action="store_true",
                        help="with --save, also keep each seed's replay buffer")
    parser.add_argument("--resume", default=None,
                        help="go on with each seed's checkpoint DIR/seed_N (saved with its buffer)")
    parser.add_argument("--update-threads", type=int, choices=[1, 2], default=1)
    args = parser.parse_args()
    if args.save_buffer and not args.save:
        parser.error("--save-buffer keeps the buffer with the checkpoint: give --save DIR as well")
    if args.every <= 0 or args.steps <= 0:
        parser.error("--steps and --every must be positive")
    if args.resume and args.save and Path(args.resume).resolve() == Path(args.save).resolve():
        parser.error("--save DIR would overwrite the checkpoints --resume reads: give another DIR")
    torch.set_num_threads(1)
    torch.set_flush_denormal(True)
    config = config_with(args.config, args.set)
    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    models = (resumed(args.resume, seeds, args.env, config, args.steps, args.update_threads)
              if args.resume else {})
    results = [run(args.env, s, args.steps, args.every, args.episodes, config, args.save,
                   args.update_threads, args.save_buffer, models.get(s)) for s in seeds]
    points = results[0][0]
    curves = [c for _, c, _ in results]
    print(f"MVC ({args.config}{' ' + ' '.join(args.set) if args.set else ''}) "
          f"{'resumed from ' + args.resume if args.resume else 'from scratch'} on "
          f"{args.env}, {args.episodes} evaluation episodes per point")
    print(f"{'steps':>6}" + "".join(f"{f'seed {s}':>9}" for s in seeds) + f"{'mean':>9}")
    for i, step in enumerate(points):
        values = [c[i] for c in curves]
        print(f"{step:>6}" + "".join(f"{v:>9.1f}" for v in values) + f"{statistics.mean(values):>9.1f}")
    walls = [w for _, _, w in results]
    print(f"wall time per seed: median {statistics.median(walls):.0f} s")
    final = [c[-1] for c in curves]
    print(f"final >= {args.target:g}: {sum(v >= args.target for v in final)}/{len(seeds)} seeds")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"env": args.env, "config": args.config, "set": args.set, "seeds": seeds,
                       "steps": points, "curves": curves, "wall_s": walls,
                       "episodes": args.episodes, "resumed_from": args.resume, **machine()},
                      f, indent=1)


def machine() -> dict[str, object]:
    """The CPU fields of a benchmark's JSON: ``cpu`` (the model name, as every file before had
    it) and ``isa`` (`mvc_bench.runtime.ISA_FLAGS` it has)."""
    found = runtime.cpu()
    return {"cpu": found["model"], "isa": found["isa"]}


if __name__ == "__main__":
    main()
