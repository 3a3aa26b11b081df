"""Env steps per second of MVC training on PendulumXi-v0 at k = 0 and k = 10, beside SB3 TD3,
with one env and with `--n-envs` envs side by side.

All three run in this one process on the same env, one after another, so the ratio is fair
even on a busy machine. MVC uses the `pendulum-short` preset (paper network sizes) or the one
`--config` names; TD3 uses the RL Zoo's Pendulum settings with learning starting at once.

    .venv/bin/python benchmarks/train_speed.py [--steps 1000] [--threads 1] [--n-envs 1 8]
        [--config pendulum-short]

With n_envs > 1 each round plans for every env in one planner call and then does one env
step's updates (SB3's semantics), so the rate per env step rises for two reasons: fewer planner
calls and fewer updates per env step. Learning per env step is measured apart
(`benchmarks/learning_check.py --set n_envs=N`).
"""

from __future__ import annotations

import argparse
import os
import time
from dataclasses import replace

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3 import TD3
from stable_baselines3.common.noise import NormalActionNoise

import mvc_envs  # noqa: F401 - registers the Xi ids
from mvc_agent import MVC, load_config


def mvc_rate(k: int, steps: int, n_envs: int = 1, preset: str = "pendulum-short") -> float:
    config = replace(load_config(preset), k_initial=k, k_max=k, n_envs=n_envs)
    model = MVC(gym.make("PendulumXi-v0"), seed=0, config=config)
    model.learn(50)  # warm-up: first optimiser calls, weight casts
    start = time.perf_counter()
    model.learn(steps)
    return steps / (time.perf_counter() - start)


def td3_rate(steps: int) -> float:
    env = gym.make("PendulumXi-v0")
    noise = NormalActionNoise(np.zeros(1), 0.1 * np.ones(1))
    model = TD3("MlpPolicy", env, learning_rate=1e-3, buffer_size=200_000, gamma=0.98,
                learning_starts=0, train_freq=1, gradient_steps=1, action_noise=noise,
                policy_kwargs={"net_arch": [400, 300]}, seed=0, device="cpu")
    model.learn(50)
    start = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    return steps / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--n-envs", type=int, nargs="+", default=[1, 8])
    parser.add_argument("--config", default="pendulum-short", help="MVC's preset or YAML file")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    torch.set_flush_denormal(True)
    td3 = td3_rate(args.steps)
    rows = [(f"MVC k={k} n_envs={n}", mvc_rate(k, args.steps, n, args.config))
            for n in args.n_envs for k in (0, 10)] + [("SB3 TD3", td3)]
    print(f"training speed on PendulumXi-v0 (MVC: {args.config}), {args.steps} steps each, "
          f"{args.threads} thread(s), "
          f"load average {os.getloadavg()[0]:.1f}")
    print(f"{'agent':20s} {'steps/s':>9s} {'vs TD3':>8s}")
    for name, rate in rows:
        print(f"{name:20s} {rate:9.1f} {rate / td3:8.2f}")


if __name__ == "__main__":
    main()
