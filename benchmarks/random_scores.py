"""The random scores `mvc_bench.stats` normalises by: uniform random actions under the shared
evaluation protocol, on every id of the table2 suite (sources and targets).

    .venv/bin/python benchmarks/random_scores.py [--episodes 100] [--write]

Prints ``env id: mean return`` per id; ``--write`` stores them, with the stated references, in
``mvc_bench/references.json``. Episode ``i`` is reset with ``episode_seed(0, i)``; the actions
come from ``numpy.random.default_rng(0)``, so the numbers are reproducible.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

import mvc_envs
from mvc_envs.evaluation import evaluate_policy

REFERENCES = {  # paper Table 3: the best source score of its three agents (MVC, DDPG, TRPO)
    "PendulumXi-v0": -110.9,
    "ReacherXi-v0": -14.1,
    "InvertedPendulumXi-v0": 1000.0,
    "InvertedDoublePendulumXi-v0": 9354.3,
    "HalfCheetahXi-v0": 4273.4,
}


def random_score(env_id: str, episodes: int) -> float:
    """Mean return of uniform random actions over ``episodes`` protocol episodes."""
    import gymnasium as gym

    env = gym.make(env_id)
    rng = np.random.default_rng(0)
    low, high = env.action_space.low, env.action_space.high
    returns = evaluate_policy(lambda obs: rng.uniform(low, high, (len(obs), *low.shape)), env,
                              episodes, seed=0)
    env.close()
    return float(np.mean(returns))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--write", action="store_true")
    args = parser.parse_args()
    suite = mvc_envs.suites.load("table2")
    random = {}
    for task in suite.tasks.values():
        for env_id in [task.env_id, *(task.variant_id(v) for v in task.targets)]:
            random[env_id] = round(random_score(env_id, args.episodes), 2)
            print(f"{env_id}: {random[env_id]}", flush=True)
    if args.write:
        path = Path(__file__).parents[1] / "mvc_bench" / "references.json"
        path.write_text(json.dumps({
            "random": random, "reference": REFERENCES,
            "random_how": f"uniform random actions, {args.episodes} episodes of the shared "
                          "evaluation protocol (seed 0), benchmarks/random_scores.py",
            "reference_how": "paper Table 3: the best source score of MVC, DDPG and TRPO per env "
                             "(targets use their env's)",
        }, indent=2) + "\n")
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
