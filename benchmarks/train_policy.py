"""Train one agent on one env and save it: the policies that `mvc sweep` studies in RESULTS.

    python benchmarks/train_policy.py --agent sb3:TD3 --env HalfCheetahXi-v0 --steps 50000 \\
        --seed 0 --out results/sweeps/td3_halfcheetah.zip

The agent is built as the bench builds it (``mvc_bench.agents.make_agent``: TD3 with Gaussian
action noise of sigma 0.1, SB3's defaults otherwise), on ``gym.make(env)`` at default physics.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import gymnasium as gym
import torch

import mvc_envs  # noqa: F401  (registers the ids)
from mvc_bench.agents import make_agent, parse_agent_spec


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--agent", required=True)
    parser.add_argument("--env", required=True)
    parser.add_argument("--steps", type=int, required=True)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    torch.set_num_threads(1)
    env = gym.make(args.env)
    agent = make_agent(parse_agent_spec(args.agent), env, args.seed)
    start = time.perf_counter()
    agent.learn(total_timesteps=args.steps)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    agent.save(str(args.out))
    print(f"{args.agent} on {args.env}: {args.steps} steps in {time.perf_counter() - start:.0f} s "
          f"-> {args.out}")


if __name__ == "__main__":
    main()
