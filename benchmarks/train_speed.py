"""Env steps per second of MVC training on PendulumXi-v0 (or `--env`) at k = 0 and k = 10, beside SB3 TD3,
with one env and with `--n-envs` envs side by side.

All three run in this one process on the same env, one after another, so the ratio is fair
even on a busy machine. Every MVC step is planned: a preset's random warm-up is left out.
MVC uses the `pendulum-short` preset (paper network sizes) or the one `--config` names; TD3
uses the RL Zoo's Pendulum settings (on every env) with learning starting at once.

    .venv/bin/python benchmarks/train_speed.py [--steps 1000] [--threads 1] [--n-envs 1 8]
        [--config pendulum-short] [--adam] [--update-threads 1 2] [--env PendulumXi-v0]
        [--ensemble 1 3]

`--ensemble 1 3` also times MVC at k = 3 with each of those numbers of f_T members
(`model_ensemble`, with a disagreement cost where there are two or more) in 3 interleaved
rounds of `--steps` steps, and prints each one's median against the
first's.

`--adam` also times one Adam step of each of the preset's networks with the `foreach`
implementation the agent uses by default and with `fused=True` (`adam_fused`), prints how far
the two drift apart in 50 steps on the same gradients, and MVC's steps/s at k = 0 with each,
in 3 interleaved rounds of `--steps` steps.

With n_envs > 1 each round plans for every env in one planner call and then does one env
step's updates (SB3's semantics), so the rate per env step rises for two reasons: fewer planner
calls and fewer updates per env step. Learning per env step is measured apart
(`benchmarks/learning_check.py --set n_envs=N`). `--update-threads 1 2` times MVC with its
updates one after the other and side by side on two threads (the same numbers; TD3 keeps 1).
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from dataclasses import replace

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3 import TD3
from stable_baselines3.common.noise import NormalActionNoise

import mvc_envs  # noqa: F401 - registers the Xi ids
from mvc_agent import MVC, load_config


def mvc_rate(k: int, steps: int, n_envs: int = 1, preset: str = "pendulum-short",
             update_threads: int = 1, env_id: str = "PendulumXi-v0", **fields) -> float:
    # Planned steps only: a preset's uniform warm-up steps (`random_steps`) would time no planner.
    config = replace(load_config(preset), **{"k_initial": k, "k_max": k, "n_envs": n_envs,
                                             "random_steps": 0, **fields})
    model = MVC(gym.make(env_id), seed=0, config=config, update_threads=update_threads)
    model.learn(50)  # warm-up: first optimiser calls, weight casts
    start = time.perf_counter()
    model.learn(steps)
    return steps / (time.perf_counter() - start)


def td3_rate(steps: int, env_id: str = "PendulumXi-v0") -> float:
    env = gym.make(env_id)
    act_dim = env.action_space.shape[0]
    noise = NormalActionNoise(np.zeros(act_dim), 0.1 * np.ones(act_dim))
    model = TD3("MlpPolicy", env, learning_rate=1e-3, buffer_size=200_000, gamma=0.98,
                learning_starts=0, train_freq=1, gradient_steps=1, action_noise=noise,
                policy_kwargs={"net_arch": [400, 300]}, seed=0, device="cpu")
    model.learn(50)
    start = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    return steps / (time.perf_counter() - start)


def adam_steps(preset: str, repeats: int = 7, calls: int = 200) -> None:
    """Microseconds per Adam step, foreach against fused, on each network of the preset."""
    from mvc_agent.networks import MVCNetworks

    nets = MVCNetworks(3, 1, load_config(preset))
    print(f"Adam step per network ({preset}, PendulumXi-v0 sizes), CPU us, medians of {repeats} "
          f"rounds of {calls} steps; max |foreach - fused| after 50 steps on the same gradients:")
    for name in ("transition", "reward", "value"):
        params = list(getattr(nets, name).parameters())
        grads = [[torch.randn(p.shape, generator=torch.Generator().manual_seed(i))
                  for p in params] for i in range(50)]
        cells, ends = {}, {}
        for kind in ("foreach", "fused"):
            copy = [p.detach().clone().requires_grad_(True) for p in params]
            opt = torch.optim.Adam(copy, lr=1e-3, **{kind: True})
            for step_grads in grads:
                for p, g in zip(copy, step_grads, strict=True):
                    p.grad = g
                opt.step()
            ends[kind] = copy
            times = []
            for _ in range(repeats):
                start = time.thread_time()
                for _ in range(calls):
                    opt.step()
                times.append((time.thread_time() - start) / calls * 1e6)
            cells[kind] = statistics.median(times)
        drift = max((a - b).abs().max().item()
                    for a, b in zip(ends["foreach"], ends["fused"], strict=True))
        size = sum(p.numel() for p in params)
        print(f"  {name:10s} {size:7d} parameters  foreach {cells['foreach']:6.1f}  "
              f"fused {cells['fused']:6.1f}  ({cells['foreach'] / cells['fused']:.2f}x)  "
              f"drift {drift:.1e}")


def ensemble_rates(members: list[int], steps: int, preset: str, env_id: str) -> None:
    """MVC's steps/s at k = 3 with each number of f_T members, 3 interleaved rounds."""
    rates: dict[int, list[float]] = {e: [] for e in members}
    for _ in range(3):
        for e in members:
            rates[e].append(mvc_rate(3, steps, 1, preset, env_id=env_id, model_ensemble=e,
                                     disagreement_cost=1.0 if e > 1 else 0.0))
    first = statistics.median(rates[members[0]])
    print(f"MVC k=3 steps/s on {env_id} ({preset}), {steps} steps, 3 interleaved rounds:")
    for e in members:
        runs = ", ".join(f"{r:.1f}" for r in sorted(rates[e]))
        print(f"  model_ensemble {e}: {runs}; median {statistics.median(rates[e]):.1f}, "
              f"{statistics.median(rates[e]) / first:.2f}x model_ensemble {members[0]}'s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--n-envs", type=int, nargs="+", default=[1, 8])
    parser.add_argument("--config", default="pendulum-short", help="MVC's preset or YAML file")
    parser.add_argument("--adam", action="store_true", help="Also time foreach against fused Adam.")
    parser.add_argument("--env", default="PendulumXi-v0", help="the env of every rate")
    parser.add_argument("--update-threads", type=int, nargs="+", choices=[1, 2], default=[1],
                        help="MVC's update_threads (2: value and model updates side by side)")
    parser.add_argument("--ensemble", type=int, nargs="+", default=None,
                        help="also time these numbers of f_T members (model_ensemble) at k = 3")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    torch.set_flush_denormal(True)
    if args.ensemble:
        ensemble_rates(args.ensemble, args.steps, args.config, args.env)
    if args.adam:
        adam_steps(args.config)
        rates: dict[bool, list[float]] = {False: [], True: []}
        for _ in range(3):
            for fused in rates:
                rates[fused].append(mvc_rate(0, args.steps, 1, args.config, env_id=args.env,
                                              adam_fused=fused))
        runs = {fused: ", ".join(f"{r:.1f}" for r in sorted(rates[fused])) for fused in rates}
        gain = statistics.median(rates[True]) / statistics.median(rates[False])
        print(f"MVC k=0 steps/s, {args.steps} steps, 3 interleaved rounds: foreach {runs[False]}; "
              f"fused {runs[True]}; medians {gain:.2f}x")
    td3 = td3_rate(args.steps, args.env)
    rows = [(f"MVC k={k} n_envs={n}" + (f" u={u}" if args.update_threads != [1] else ""),
             mvc_rate(k, args.steps, n, args.config, u, args.env))
            for n in args.n_envs for k in (0, 10) for u in args.update_threads] + [("SB3 TD3", td3)]
    print(f"training speed on {args.env} (MVC: {args.config}), {args.steps} steps each, "
          f"{args.threads} thread(s), "
          f"load average {os.getloadavg()[0]:.1f}")
    print(f"{'agent':20s} {'steps/s':>9s} {'vs TD3':>8s}")
    for name, rate in rows:
        print(f"{name:20s} {rate:9.1f} {rate / td3:8.2f}")


if __name__ == "__main__":
    main()
