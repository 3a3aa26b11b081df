"""The paper's fine-tuning claim, tested per seed: does MVC reach a baseline's final return on the
target in at most half of the baseline's fine-tuning steps?

    python benchmarks/transfer_claim.py --baseline results/cheetah_td3 --agent sb3:TD3
        --env HalfCheetahXi-v0 --variant harder --mvc RUN [RUN ...] [--json out.json]

``--baseline`` is an ``mvc bench`` results directory holding the baseline's fine-tuning phase on
the target (``--source-from`` a bench of its source); each ``--mvc RUN`` is an ``mvc transfer``
run directory (``--eval-every`` set) of the same seed's MVC source, or a copy of its
``checkpoint.json`` and ``metrics.csv``. Both evaluate with the shared
protocol (``mvc_envs.evaluation.evaluate_policy``, resets seeded from the run's seed and the
episode index), so seed k of both plays the same start states. Per seed: the baseline's final
return after its T fine-tuning steps, MVC's zero-shot and final returns, the first evaluation at
which MVC's mean return reaches the baseline's final one, and the verdict (that step <= T / 2).
MVC's run must cover at least T / 2 steps for a "no" to mean anything, and be evaluated at
T / 2 itself (an ``--eval-every`` that divides it): a crossing between two evaluations counts at
the later one, so with evaluations only either side of T / 2 a "yes" can read as a "no".
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

from mvc_agent.checkpoint import METRICS, read_manifest
from mvc_bench.agents import AgentSpec
from mvc_bench.store import read_json, run_dir


def baseline_curve(out: Path, env_id: str, agent: str, seed: int, variant: str) -> list[tuple[int, float]]:
    """(agent steps, mean return) of a bench phase: the baseline's fine-tuning on `variant`."""
    slug = AgentSpec(agent).slug
    metrics = read_json(run_dir(out, env_id, slug, seed) / variant / "metrics.json")
    return [(int(p["agent_steps"]), float(p["mean"])) for p in metrics["curve"]]


def mvc_curve(run: Path) -> tuple[int, list[tuple[int, float]]]:
    """The seed and the (step, mean return) evaluations of an `mvc transfer` run, read from its
    manifest and `metrics.csv` (the weights are not needed, so a copy of the two files will do)."""
    seed = int(read_manifest(run)["seed"])
    with open(Path(run) / METRICS, newline="") as handle:
        evals = [(int(r["step"]), float(r["eval_mean"])) for r in csv.DictReader(handle)
                 if r["kind"] == "eval" and r["phase"] == "transfer"]
    if not evals:
        raise SystemExit(f"{run} holds no evaluation of a transfer phase (run mvc transfer "
                         f"with --eval-every)")
    return seed, evals


def verdict(baseline: list[tuple[int, float]], mvc: list[tuple[int, float]]) -> dict:
    """The claim on one seed: MVC reaches the baseline's final return by half its steps."""
    steps, final = baseline[-1]
    reached = next((step for step, mean in mvc if mean >= final), None)
    covered = mvc[-1][0] >= steps / 2
    holds = reached is not None and reached <= steps / 2
    return {"baseline_steps": steps, "baseline_zero_shot": baseline[0][1], "baseline_final": final,
            "mvc_zero_shot": mvc[0][1], "mvc_final": mvc[-1][1], "mvc_steps": mvc[-1][0],
            "mvc_reaches_at": reached,
            "holds": holds if (holds or covered) else None}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", type=Path, required=True)
    parser.add_argument("--agent", default="sb3:TD3")
    parser.add_argument("--env", default="HalfCheetahXi-v0")
    parser.add_argument("--variant", default="harder")
    parser.add_argument("--mvc", type=Path, nargs="+", required=True)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    rows = {}
    for run in args.mvc:
        seed, curve = mvc_curve(run)
        base = baseline_curve(args.baseline, args.env, args.agent, seed, args.variant)
        rows[seed] = {**verdict(base, curve), "mvc_curve": curve, "baseline_curve": base}
    print(f"{args.env} -> {args.variant}: does MVC reach {args.agent}'s final return in at most "
          f"half of its fine-tuning steps?")
    print(f"{'seed':>4} {'base steps':>10} {'base 0':>9} {'base final':>10} {'MVC 0':>9} "
          f"{'MVC final':>9} {'MVC steps':>9} {'reaches at':>10}  holds")
    for seed, r in sorted(rows.items()):
        reached = "-" if r["mvc_reaches_at"] is None else str(r["mvc_reaches_at"])
        holds = {True: "yes", False: "no", None: "unknown (MVC ran < T/2)"}[r["holds"]]
        print(f"{seed:>4} {r['baseline_steps']:>10} {r['baseline_zero_shot']:>9.1f} "
              f"{r['baseline_final']:>10.1f} {r['mvc_zero_shot']:>9.1f} {r['mvc_final']:>9.1f} "
              f"{r['mvc_steps']:>9} {reached:>10}  {holds}")
    decided = [r["holds"] for r in rows.values() if r["holds"] is not None]
    print(f"holds on {sum(decided)} of {len(rows)} seeds")
    if args.json:
        args.json.write_text(json.dumps({str(k): v for k, v in rows.items()}, indent=1) + "\n")


if __name__ == "__main__":
    main()
