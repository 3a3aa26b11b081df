"""MVC from scratch on PendulumXi-v0: mean evaluation return against env steps, per seed.

    python benchmarks/learning_check.py [--steps 16000] [--seeds 3] [--every 2000] [--config pendulum-short]

Every ``--every`` steps the greedy policy (no noise) is evaluated on 10 episodes of a separate env
(the loop's own evaluation seeds); the table prints each seed's mean and the mean over seeds.
The paper's Table 3 score for MVC on Pendulum is -163.1; the target here is >= -200.
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import torch

import mvc_envs  # noqa: F401  (registers the ids)
from mvc_agent import MVC, load_config
from mvc_agent.loop import evaluate


def run(seed: int, steps: int, every: int, config: str) -> list[float]:
    model = MVC(gym.make("PendulumXi-v0"), seed=seed, config=load_config(config))
    eval_env = gym.make("PendulumXi-v0")
    curve = []
    while model.agent.steps < steps:
        model.learn(every, reset_num_timesteps=False)
        curve.append(statistics.mean(evaluate(model.agent, eval_env, 10, 0)))
    return curve


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=16000)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--every", type=int, default=2000)
    parser.add_argument("--config", default="pendulum-short")
    args = parser.parse_args()
    torch.set_num_threads(1)
    torch.set_flush_denormal(True)
    start = time.perf_counter()
    curves = [run(seed, args.steps, args.every, args.config) for seed in range(args.seeds)]
    points = range(args.every, args.steps + 1, args.every)
    print(f"MVC ({args.config}) from scratch on PendulumXi-v0, 10 evaluation episodes per point, "
          f"{time.perf_counter() - start:.0f} s")
    print(f"{'steps':>6}" + "".join(f"{f'seed {s}':>10}" for s in range(args.seeds)) + f"{'mean':>10}")
    for i, step in enumerate(points):
        values = [c[i] for c in curves]
        print(f"{step:>6}" + "".join(f"{v:>10.1f}" for v in values) + f"{statistics.mean(values):>10.1f}")
    final = [c[-1] for c in curves]
    print(f"final >= -200: {sum(v >= -200 for v in final)}/{args.seeds} seeds")


if __name__ == "__main__":
    main()
