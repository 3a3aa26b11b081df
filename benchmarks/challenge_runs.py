"""Agents trained with and without one of RWRL's combined challenges, each scored on the env it
was trained on: the final return and the safety constraints' violation rate, per seed.

    .venv/bin/python benchmarks/challenge_runs.py --agent sb3:TD3 --env InvertedPendulumXi-v0 \\
        --steps 10000 --seeds 0 1 2 --challenge medium --out docs/data/challenges/ip_td3.json
    .venv/bin/python benchmarks/challenge_runs.py --agent mvc --preset invertedpendulum \
        --env InvertedPendulumXi-v0 --steps 10000 --out docs/data/challenges/ip_mvc.json

Both conditions carry ``safety_spec={"enable": True}`` (it only reports; the reward is
unchanged); the challenged one adds ``combined_challenge``. Each run trains ``--steps`` steps
with the bench's agent (``mvc_bench.agents.make_agent``), then evaluates its deterministic policy
by the shared protocol (``evaluate_policy``, ``--episodes`` episodes, seeded from the run's seed)
on a fresh env of its condition. ``--agent zero`` and ``--agent random`` are the untrained
references: all-zero actions, and actions drawn uniformly from the action space (seeded); they
train nothing (``--steps`` is recorded as 0). Runs already in ``--out`` are kept (a rerun goes on); the table
printed at the end is computed from the file. Processes with different ``--seeds`` may share one
``--out``: each finished run is added under a lock to the file as it then is, e.g. one process per
seed on a machine with that many cores.
"""

from __future__ import annotations

import argparse
import contextlib
import fcntl
import hashlib
import json
import tempfile
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch

import mvc_envs  # registers the ids
from mvc_bench import runtime
from mvc_bench.agents import make_agent, parse_agent_spec, policy_of
from mvc_envs.evaluation import evaluate_policy, evaluation_envs
from mvc_envs.making import write_atomic


def make(env_id: str, challenge: str | None) -> gym.Env:
    extra = {"combined_challenge": challenge} if challenge else {}
    return gym.make(env_id, safety_spec={"enable": True}, **extra)


def _zero(space: gym.spaces.Box, seed: int):
    return lambda obs: np.zeros((len(obs), *space.shape), space.dtype)


def _random(space: gym.spaces.Box, seed: int):
    rng = np.random.default_rng(seed)
    return lambda obs: rng.uniform(space.low, space.high, (len(obs), *space.shape)).astype(space.dtype)


REFERENCES = {"zero": _zero, "random": _random}
"""The untrained references: ``--agent zero`` and ``--agent random``."""


def run(agent: str, env_id: str, steps: int, seed: int, challenge: str | None, episodes: int,
        preset: str | None = None) -> dict:
    start = time.perf_counter()
    env = make(env_id, challenge)
    if agent in REFERENCES:
        policy, steps = REFERENCES[agent](env.action_space, seed), 0
    else:
        spec = parse_agent_spec(agent, {"preset": preset} if preset else None)
        model = make_agent(spec, make(env_id, challenge), seed)
        model.learn(total_timesteps=steps)
        policy = policy_of(model, seed)
    costs: list[dict] = []
    returns = evaluate_policy(policy, evaluation_envs(env, episodes), episodes, seed, costs)
    evaluated = sum(c["steps"] for c in costs)
    violations = sum(c["violations"] for c in costs) / evaluated
    by_constraint = {name: sum(c["violated"].get(name, 0) for c in costs) / evaluated
                     for name in costs[0]["violated"]}
    return {"agent": agent, "preset": preset, "env": env_id, "steps": steps, "seed": seed,
            "challenge": challenge,
            "returns": returns, "mean": float(np.mean(returns)), "violation_rate": violations,
            "violation_rates": by_constraint,
            "wall_s": round(time.perf_counter() - start, 1), "cpu": runtime.cpu()}


def _read(path: Path) -> list[dict]:
    return json.loads(path.read_text()) if path.exists() else []


@contextlib.contextmanager
def _locked(path: Path):
    """Hold an exclusive ``flock`` for ``path``, waiting for it; the lock file lies in the temp
    directory, named from the resolved path, so nothing is left beside the data."""
    key = hashlib.sha1(str(path.resolve()).encode()).hexdigest()[:16]
    with open(Path(tempfile.gettempdir()) / f"challenge_runs-{key}.lock", "w") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        yield


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--agent", required=True)
    parser.add_argument("--env", required=True)
    parser.add_argument("--steps", type=int, required=True)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--challenge", default="medium")
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--preset", help="An MVC config preset (mvc only), e.g. invertedpendulum.")
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    if args.env not in mvc_envs.ENVS:
        parser.error(f"--env {args.env!r} is not an Xi id; valid: {', '.join(mvc_envs.ENVS)}")
    torch.set_num_threads(1)
    done = {(r["agent"], r["seed"], r["challenge"]) for r in _read(args.out)}
    for seed in args.seeds:
        for challenge in (None, args.challenge):
            if (args.agent, seed, challenge) in done:
                continue
            result = run(args.agent, args.env, args.steps, seed, challenge, args.episodes,
                         args.preset)
            print(json.dumps(result), flush=True)
            with _locked(args.out):
                write_atomic(args.out, json.dumps(_read(args.out) + [result], indent=1).encode())
    runs = _read(args.out)
    print(f"{args.agent} on {args.env}, {args.steps} steps, final return (mean of "
          f"{args.episodes} episodes) and violation rate, per seed:")
    for challenge in (None, args.challenge):
        rows = [r for r in runs if r["agent"] == args.agent and r["challenge"] == challenge]
        means = [r["mean"] for r in rows]
        print(f"  {challenge or 'none':>6}: returns {[round(m, 1) for m in means]} (mean "
              f"{np.mean(means):.1f}), violation rates {[round(r['violation_rate'], 3) for r in rows]}")


if __name__ == "__main__":
    main()
