"""Overhead of the bench harness per agent step, against the agent's own `learn` loop.

For each agent: time `model.learn(N)` on PendulumXi-v0 directly, then the source phase of
`run_transfer` with the same N steps (learned in chunks of `--eval-every`, checkpoint, records).
Evaluation episodes are protocol work, not overhead, so they are timed separately and taken out.

    .venv/bin/python benchmarks/bench_overhead.py --steps 3000 --eval-every 300
"""

from __future__ import annotations

import argparse
import tempfile
import time

import gymnasium as gym
import torch

import mvc_envs
from mvc_bench import store
from mvc_bench.agents import make_agent, parse_agent_spec
from mvc_bench.protocol import ProtocolConfig, execute_run, plan_runs

AGENTS = {
    "sb3:TD3": {"policy_kwargs": {"net_arch": [64, 64]}},
    "sb3:SAC": {"policy_kwargs": {"net_arch": [64, 64]}},
    "sb3:PPO": {"policy_kwargs": {"net_arch": [64, 64]}, "n_steps": 300, "batch_size": 60},
}


def main() -> None:
    """Print one line per agent: plain learn, harness without evaluation, their ratio (best of
    ``--repeats`` each, alternating, because the CPUs are shared)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--eval-every", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=2, help="best of this many (shared CPUs)")
    args = parser.parse_args()
    torch.set_num_threads(1)
    task = mvc_envs.suites.load("table2").task("PendulumXi-v0")
    print(f"{'agent':10s} {'learn µs/step':>14s} {'harness µs/step':>16s} {'ratio':>6s} "
          f"{'eval s':>7s}")
    for text, kwargs in AGENTS.items():
        spec = parse_agent_spec(text, kwargs)
        plain, harness, evals = float("inf"), float("inf"), 0.0
        for _ in range(args.repeats):
            model = make_agent(spec, gym.make("PendulumXi-v0"), seed=0)
            tic = time.perf_counter()
            model.learn(args.steps)
            plain = min(plain, time.perf_counter() - tic)

            config = ProtocolConfig(source_steps=args.steps, target_steps=args.eval_every,
                                    eval_every=args.eval_every, eval_episodes=1)
            run = plan_runs([task], [spec], [0], config, variants=[])[0]
            with tempfile.TemporaryDirectory() as out:
                directory = store.run_dir(out, task.env_id, spec.slug, 0)
                execute_run(run, directory)
                timing = store.read_json(directory / "source" / "metrics.json")["timing"]
            if timing["wall_time_s"] - timing["eval_time_s"] < harness:
                harness = timing["wall_time_s"] - timing["eval_time_s"]
                evals = timing["eval_time_s"]
        print(f"{text:10s} {1e6 * plain / args.steps:14.0f} {1e6 * harness / args.steps:16.0f} "
              f"{harness / plain:6.3f} {evals:7.2f}")


if __name__ == "__main__":
    main()
