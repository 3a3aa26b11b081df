"""Speed of `mvc sweep` against a loop of `evaluate_policy` over the same contexts, side by side.

    python benchmarks/sweep_speed.py --policy results/sweeps/td3_halfcheetah.zip --agent sb3:TD3

Times, on one env id and one grid (default: HalfCheetahXi-v0, 9 x 9 of gravity x a damping
factor, 10 episodes per context, the grid split of ``mvc_envs/splits/halfcheetah.yaml``):

- ``loop``: for each context, ``evaluate_policy(policy, gym.make(id, **xi), episodes, seed)``,
  one env, its episodes one after the other (what a user writes without this package's sweep);
- ``loop side by side``: the same with ``evaluation_envs(env, episodes)``, the context's
  episodes side by side on the batched env (what ``mvc eval`` runs);
- ``sweep per-context`` and ``sweep one``: ``run_sweep`` with either way of calling the policy.

It prints the seconds of each (the median of ``--repeats``), the speed-ups over ``loop``, and
whether each method's returns equal the others' for every context and episode. A torch
network's float rounding differs between a batch of 1 (``loop``) and of several, and a chaotic
task amplifies it; so the same comparison is also made with a policy that acts on each row alone
(``tanh`` of some observation entries), where every method must agree bit for bit. The
policy's random baseline is left out of the sweep's time (``--with-baseline`` puts it in).
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import tempfile
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch

import mvc_envs  # noqa: F401
from mvc_bench import sweep as sweeps
from mvc_bench.agents import identify_checkpoint, load_checkpoint, policy_of
from mvc_envs import splits
from mvc_envs.evaluation import evaluate_policy, evaluation_envs


def cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--policy", type=Path, required=True)
    parser.add_argument("--agent", default="sb3:TD3")
    parser.add_argument("--env", default="HalfCheetahXi-v0")
    parser.add_argument("--split", default="grid")
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--contexts", type=int, default=None, help="Only the first N contexts.")
    parser.add_argument("--threads", type=int, default=None, help="mujoco.batch threads.")
    parser.add_argument("--with-baseline", action="store_true")
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    torch.set_num_threads(1)

    split = splits.get(args.split, args.env)
    contexts = [c for c in sweeps.plan_contexts(split, args.env) if c.set == "test"]
    contexts = contexts[:args.contexts] if args.contexts else contexts
    found = identify_checkpoint(args.policy, args.agent, args.env)
    probe = gym.make(args.env)
    policy = policy_of(load_checkpoint(found, probe, args.seed), args.seed)
    requests = [{k: v for k, v in c.request.items() if v is not None} for c in contexts]
    n, e = len(contexts), args.episodes

    def loop(side_by_side: bool) -> list[list[float]]:
        out = []
        for xi in requests:
            env = gym.make(args.env, **xi)
            target = evaluation_envs(env, e) if side_by_side else env
            out.append(evaluate_policy(policy, target, e, args.seed))
        return out

    def sweep(calls: str) -> list[list[float]]:
        settings = sweeps.settings_of(args.env, split, {"path": str(args.policy), "agent": args.agent},
                                      e, args.seed, calls)
        with tempfile.TemporaryDirectory() as tmp:
            if args.with_baseline:
                data = sweeps.run_sweep(lambda: policy, args.env, split, contexts, e, args.seed,
                                        Path(tmp), settings, num_threads=args.threads)
                return [c["returns"] for c in data["contexts"]]
            out = []
            per_chunk = max(1, sweeps.BATCH // e)
            for i in range(0, n, per_chunk):
                out += sweeps.evaluate_contexts(policy, args.env, requests[i:i + per_chunk], e,
                                                args.seed, args.threads, calls == "per-context")
            return out

    methods = {"loop": lambda: loop(False), "loop side by side": lambda: loop(True),
               "sweep per-context": lambda: sweep("per-context"), "sweep one": lambda: sweep("one")}
    times: dict[str, list[float]] = {m: [] for m in methods}
    returns: dict[str, list[list[float]]] = {}
    for _ in range(args.repeats):
        for name, run in methods.items():  # interleaved, so that noise hits all alike
            start = time.perf_counter()
            returns[name] = run()
            times[name].append(time.perf_counter() - start)
    medians = {m: statistics.median(t) for m, t in times.items()}
    print(f"{args.env}, {args.split} split: {n} contexts x {e} episodes, {args.agent} "
          f"{args.policy.name}, CPU {cpu_name()}, torch threads 1, batch threads "
          f"{args.threads or 'all'}, median of {args.repeats}")
    for name, seconds in medians.items():
        print(f"  {name:18s} {seconds:8.1f} s   x{medians['loop'] / seconds:5.2f} vs loop   "
              f"x{medians['loop side by side'] / seconds:5.2f} vs loop side by side")
    names = list(methods)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            same = sum(ra == rb for ca, cb in zip(returns[a], returns[b], strict=True)
                       for ra, rb in zip(ca, cb, strict=True))
            print(f"  returns equal, {a} vs {b}: {same}/{n * e} episodes")
    if args.json is not None:
        args.json.write_text(json.dumps({"env": args.env, "contexts": n, "episodes": e,
                                         "cpu": cpu_name(), "seconds": times, "median": medians,
                                         "returns": returns}) + "\n")
    rowwise = lambda obs: np.tanh(0.7 * obs[:, :probe.action_space.shape[0]])  # noqa: E731
    policy = rowwise
    m = min(n, 3)
    requests, contexts, n = requests[:m], contexts[:m], m
    checks = {name: run() for name, run in methods.items()}
    agree = all(checks[name] == checks["loop"] for name in methods)
    print(f"  with a row-wise policy on {m} contexts: all four methods' returns equal: {agree}")


if __name__ == "__main__":
    main()
