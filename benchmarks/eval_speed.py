"""Wall time of an MVC evaluation: episodes side by side (one planner call per step for all)
against one after the other, measured in the same run, with the returns of both.

    .venv/bin/python benchmarks/eval_speed.py [--env HalfCheetahXi-v0] [--episodes 10]
        [--k 0 3 10] [--max-steps 100] [--rounds 3] [--checkpoint DIR] [--no-bf16]

The agent is an untrained one of the paper's sizes, or a checkpoint's. Episodes are cut at
``--max-steps`` so that a round takes seconds; the ratio, not the absolute time, is the figure.
Side by side and sequential alternate within each round, so load on a shared machine hits both
alike; the medians over rounds are printed. Threads: 1. The planner runs in bf16 where
`planner_bf16: auto` picks it (a CPU with AMX), in fp32 elsewhere or with ``--no-bf16``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import numpy as np
import torch

import mvc_envs  # noqa: F401  (registers the ids)
from mvc_agent import MVC, MVCConfig
from mvc_agent.config import resolve_bf16
from mvc_agent.loop import evaluate
from mvc_envs.evaluation import side_by_side


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="HalfCheetahXi-v0")
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--k", type=int, nargs="+", default=[0, 3, 10])
    parser.add_argument("--max-steps", type=int, default=100)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--checkpoint", default=None)
    parser.add_argument("--no-bf16", action="store_true")
    args = parser.parse_args()
    torch.set_num_threads(1)
    torch.set_flush_denormal(True)
    make = lambda: gym.make(args.env, max_episode_steps=args.max_steps)  # noqa: E731
    if args.checkpoint:
        agent = MVC.load(args.checkpoint).agent
    else:
        agent = MVC(make(), seed=0, config=MVCConfig()).agent
    agent.config.planner_bf16 = agent.planner.bf16 = resolve_bf16("auto") and not args.no_bf16
    agent.phase = "transfer"  # k is then config.transfer_k, set per row below
    alone, together = make(), side_by_side(make(), args.episodes)
    print(f"{args.env}, {args.episodes} episodes of {args.max_steps} steps, "
          f"{agent.config.planner_starts} starts, bf16 {agent.planner.bf16}, 1 thread")
    print(f"{'k':>3} {'sequential s':>13} {'side by side s':>15} {'ratio':>6} {'max |return diff|':>18}")
    for k in args.k:
        agent.config.transfer_k = k
        times: dict[str, list[float]] = {"seq": [], "batch": []}
        for _ in range(args.rounds):
            tic = time.perf_counter()
            seq = evaluate(agent, alone, args.episodes, 0)
            times["seq"].append(time.perf_counter() - tic)
            tic = time.perf_counter()
            batch = evaluate(agent, together, args.episodes, 0)
            times["batch"].append(time.perf_counter() - tic)
        s, b = statistics.median(times["seq"]), statistics.median(times["batch"])
        diff = float(np.max(np.abs(np.subtract(seq, batch))))
        print(f"{k:>3} {s:>13.2f} {b:>15.2f} {b / s:>6.2f} {diff:>18.3g}", flush=True)


if __name__ == "__main__":
    main()
