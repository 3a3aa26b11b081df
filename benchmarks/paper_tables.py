"""The tables of the paper's reproduction (docs/experiments/paper-benches.md), from the result files.

Reads the bench results that `bash benchmarks/paper_results.sh ... export` writes under
docs/data/ and prints Markdown tables:

- Table 3: the final evaluation after training from scratch, per agent, beside the paper's;
- Fig. 3 in numbers: zero-shot, final, AUC and steps to 90 % of the source score per target;
- planner starts x Adam steps, fine-tuning MVC's PendulumXi-v0 sources on Harder (the 200 x 10
  row is the `pendulum` stage's own Harder phase: the same sources and protocol);
- value TD on the current transition (paper Eq. 5) against replay minibatches, from scratch and
  on Harder (the replay row is again the `pendulum` stage's MVC).

    .venv/bin/python benchmarks/paper_tables.py [--data docs/data] [--write docs/experiments/paper-benches.md]

- the paper's claims in rliable's terms (`mvc_bench.stats`): normalised scores with 95 %
  stratified-bootstrap intervals, and P(MVC > X) per task with its interval; a claim holds
  against an agent when the interval says so (`REPS` resamples, seed 0, so reproducible).

With `--write`, each block of the file between `<!-- table:NAME -->` and `<!-- /table -->` is
replaced by the table NAME (table3, transfer-<env id>, planner, value, intervals, claims), so the
file's tables are regenerated in place.
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import numpy as np

from mvc_bench import stats
from mvc_bench.report import summarize, summarize_source
from mvc_bench.store import load_records

REPS = 2000
"""Bootstrap resamples per interval (seed 0)."""

ENV, TARGET = "PendulumXi-v0", "harder"
BENCHES = {"table3_pendulum": "", "pendulum_onpolicy": " (100k source steps)",
           "table3_invpend": " (6k source steps)", "table3_invpend10k": "", "table3_reacher": "",
           "table3_idp": "", "cheetah": ""}
"""Bench directories under the data directory, and what their agent names get appended."""
PAPER_TABLE3 = {  # paper Table 3: scores of the source agents, mean of 10 evaluations
    "PendulumXi-v0": {"mvc": -163.1, "sb3:DDPG": -124.7, "sb3-contrib:TRPO": -110.9},
    "ReacherXi-v0": {"mvc": -14.4, "sb3:DDPG": -14.1, "sb3-contrib:TRPO": -14.4},
    "InvertedPendulumXi-v0": {"mvc": 1000.0, "sb3:DDPG": 1000.0, "sb3-contrib:TRPO": 1000.0},
    "InvertedDoublePendulumXi-v0": {"mvc": 9354.3, "sb3:DDPG": 9267.1, "sb3-contrib:TRPO": 9112.4},
    "HalfCheetahXi-v0": {"mvc": 3276.3, "sb3:DDPG": 3391.6, "sb3-contrib:TRPO": 4273.4},
}


def _records(data: Path, directory: str) -> list[dict]:
    path = data / directory
    return load_records(path) if path.is_dir() else []


def _minutes(records: list[dict], env_id: str, agent: str, phase: str) -> str:
    """Median wall time of a phase over seeds, in minutes: learning (evaluations apart)."""
    times = [r["phases"][phase]["timing"]["learn_time_s"] for r in records
             if r["env_id"] == env_id and r["agent"]["spec"] == agent and phase in r["phases"]
             and "timing" in r["phases"][phase]]
    return f"{float(np.median(times)) / 60:.1f}" if times else ""


def table3(data: Path) -> str:
    rows = []
    for directory, label in BENCHES.items():
        records = _records(data, directory)
        for row in summarize_source(records):
            paper = PAPER_TABLE3.get(row.env_id, {}).get(row.agent)
            rows.append([row.env_id, row.agent + label, str(len(row.finals)), str(row.steps),
                         _minutes(records, row.env_id, row.agent, "source"),
                         _fmt(row.final), ", ".join(f"{v:.1f}" for v in row.finals.values()),
                         "" if paper is None else f"{paper:.1f}"])
    head = ["env", "agent", "seeds", "steps", "learning min", "final (ours)", "per seed",
            "paper Table 3"]
    return _markdown(head, rows)


def transfer(data: Path, env_id: str | None = None) -> str:
    rows = []
    for directory, label in BENCHES.items():
        records = _records(data, directory)
        for row in summarize(records):
            if env_id is not None and row.env_id != env_id:
                continue
            steps = "—" if row.steps is None else f"{row.steps[0]:.0f}"
            rows.append([f"{row.env_id} → {row.phase}", row.agent + label, str(len(row.seeds)),
                         _fmt(row.source), _fmt(row.zero_shot), _fmt(row.final), _fmt(row.auc),
                         f"{steps} ({row.reached}/{len(row.seeds)})",
                         _minutes(records, row.env_id, row.agent, row.phase)])
    head = ["target", "agent", "seeds", "source", "zero-shot", "final", "AUC", "steps to 90 %",
            "learning min"]
    return _markdown(head, rows)


def _mvc(records: list[dict]) -> list[dict]:
    return [r for r in records if r["env_id"] == ENV and r["agent"]["spec"] == "mvc"
            and TARGET in r["phases"]]


def _fmt(pair: tuple[float, float]) -> str:
    return f"{pair[0]:.1f} ± {pair[1]:.1f}"


def _seconds_per_step(records: list[dict]) -> str:
    per_step = [r["phases"][TARGET]["timing"]["learn_time_s"] / r["phases"][TARGET]["steps"]
                for r in records]
    return f"{1e3 * float(np.median(per_step)):.0f}"


def _transfer_cells(records: list[dict]) -> list[str]:
    (row,) = [r for r in summarize(records) if r.phase == TARGET]
    steps = "not reached" if row.steps is None else f"{row.steps[0]:.0f}"
    return [str(len(row.seeds)), _fmt(row.zero_shot), _fmt(row.final), _fmt(row.auc),
            f"{steps} ({row.reached}/{len(row.seeds)})", _seconds_per_step(records)]


def planner_table(data: Path) -> str:
    rows = []
    for starts, k, directory in [(1000, 0, "ablation_planner/starts1000_k0"),
                                 (200, 0, "ablation_planner/starts200_k0"),
                                 (200, 4, "ablation_planner/starts200_k4"),
                                 (200, 10, "table3_pendulum")]:
        records = _mvc(_records(data, directory))
        if records:
            rows.append([f"{starts} × {k}", *_transfer_cells(records)])
    head = ["starts × Adam steps", "seeds", "zero-shot", "final", "AUC", "steps to 90 %",
            "ms per fine-tuning step"]
    return _markdown(head, rows)


def value_table(data: Path) -> str:
    rows = []
    for name, directory in [("replay minibatches of 256 (`pendulum-short`)", "table3_pendulum"),
                            ("current transition only (paper Eq. 5)", "ablation_value")]:
        records = _mvc(_records(data, directory))
        if not records:
            continue
        (source,) = [s for s in summarize_source(records) if s.env_id == ENV]
        rows.append([name, _fmt(source.final), _fmt(source.auc), *_transfer_cells(records)[1:5]])
    head = ["value TD on", "from scratch: final", "from scratch: AUC", "Harder: zero-shot",
            "Harder: final", "Harder: AUC", "Harder: steps to 90 %"]
    return _markdown(head, rows)


def _labelled(data: Path, directory: str, label: str, agent: str | None = None) -> list[dict]:
    """Records of a bench with ``label`` appended to their agent names (one name per setting)."""
    out = []
    for rec in _records(data, directory):
        if agent is None or rec["agent"]["spec"] == agent:
            rec = {**rec, "agent": {**rec["agent"], "spec": rec["agent"]["spec"] + label}}
            out.append(rec)
    return out


def _all_records(data: Path) -> list[dict]:
    return [r for directory, label in BENCHES.items() for r in _labelled(data, directory, label)]


OFF_POLICY = ("sb3:DDPG", "sb3:SAC", "sb3:TD3")


def intervals_table(data: Path) -> str:
    """Normalised final score and AUC per task and agent: IQM [95 % CI] over seeds, and each
    agent aggregated over the targets it ran."""
    records = _all_records(data)
    rows = []
    for targets in (False, True):
        final = stats.summarize(records, "final", targets=targets, reps=REPS)
        auc = {(r.task, r.agent): r for r in stats.summarize(records, "auc", targets=targets,
                                                             reps=REPS).tasks}
        for r in final.tasks:
            rows.append([r.task, r.agent, str(r.runs), str(r.iqm), str(auc[(r.task, r.agent)].iqm)])
        auc_all = {r.agent: r for r in stats.summarize(records, "auc", targets=targets,
                                                       reps=REPS).aggregates}
        what = "targets" if targets else "sources"
        for r in final.aggregates:
            rows.append([f"all {len(r.tasks)} {what} it ran", r.agent, str(r.runs), str(r.iqm),
                         str(auc_all[r.agent].iqm)])
    return _markdown(["task", "agent", "seeds", "final: IQM [95 % CI]", "AUC: IQM [95 % CI]"],
                     rows)


def _versus(records: list[dict], task: str, metric: str, targets: bool, x: str,
            others: list[str]) -> tuple[list[str], dict[str, stats.Interval]]:
    scores = stats.task_scores(records, metric, targets=targets, normalised=False)
    found = {}
    for y in others:
        if task in scores.get(x, {}) and task in scores.get(y, {}):
            found[y] = stats.probability_of_improvement(
                stats.score_matrix(scores[x], [task]), stats.score_matrix(scores[y], [task]),
                reps=REPS)
    return list(found), found


def _claim_row(claim: str, records: list[dict], task: str, metric: str, targets: bool, x: str,
               others: list[str], holds_if: str) -> list[str] | None:
    """One claim on one task: P(x > y) per other agent, and whether the intervals support it:
    ``holds_if`` "better" (every interval above 0.5) or "not worse" (none below). None where
    the data hold no such comparison."""
    names, found = _versus(records, task, metric, targets, x, others)
    if not names:
        return None
    verdicts = {y: stats.verdict(found[y]) for y in names}
    cells = "; ".join(f"{y} {found[y].format(2)}" for y in names)
    if any(np.isnan(found[y].low) for y in names):
        holds = "no interval (1 seed)"
    elif holds_if == "better":
        better = [y for y in names if verdicts[y] == "better"]
        holds = ("yes" if len(better) == len(names) else
                 f"against {', '.join(better)} only" if better else "no")
    else:
        worse = [y for y in names if verdicts[y] == "worse"]
        holds = "yes" if not worse else f"no: worse than {', '.join(worse)}"
    label = {"final": "final", "auc": "AUC"}[metric]
    return [claim, task, label, x, cells, holds]


def claims_table(data: Path) -> str:
    """The paper's claims, each per task: P(MVC > X) [95 % CI] and whether the intervals say so."""
    records = _all_records(data)
    rows = []
    for task in ("PendulumXi-v0", "InvertedPendulumXi-v0", "ReacherXi-v0",
                 "InvertedDoublePendulumXi-v0", "HalfCheetahXi-v0"):
        rows.append(_claim_row("comparable with the baselines from scratch (Table 3)", records, task,
                               "final", False, "mvc", list(OFF_POLICY), "not worse"))
    on_policy = ["sb3-contrib:TRPO (100k source steps)", "sb3:PPO (100k source steps)"]
    for task in ("PendulumXi-v0 → hard", "PendulumXi-v0 → harder", "InvertedPendulumXi-v0 → hard",
                 "InvertedPendulumXi-v0 → harder", "ReacherXi-v0 → hard", "ReacherXi-v0 → harder",
                 "InvertedDoublePendulumXi-v0 → hard", "InvertedDoublePendulumXi-v0 → harder",
                 "HalfCheetahXi-v0 → harder"):
        others = [*OFF_POLICY, *(on_policy if task.startswith("PendulumXi") else
                                 ["sb3-contrib:TRPO", "sb3:PPO"])]
        for metric in ("auc", "final"):
            rows.append(_claim_row("transfers better than the baselines (Fig. 3)", records, task,
                                   metric, True, "mvc", others, "better"))
    planner = [*_labelled(data, "ablation_planner/starts1000_k0", " 1000×0"),
               *_labelled(data, "ablation_planner/starts200_k4", " 200×4")]
    for metric in ("auc", "final"):
        rows.append(_claim_row("planner: 200 starts × 4 Adam steps beat 1000 × 0 (Sec. 6.3)", planner,
                               "PendulumXi-v0 → harder", metric, True, "mvc 200×4",
                               ["mvc 1000×0"], "better"))
    value = [*_labelled(data, "table3_pendulum", " replay TD", "mvc"),
             *_labelled(data, "ablation_value", " Eq. 5 TD")]
    rows.append(_claim_row("value: TD on replay minibatches (ours) beats Eq. 5", value, "PendulumXi-v0",
                           "final", False, "mvc replay TD", ["mvc Eq. 5 TD"], "better"))
    rows.append(_claim_row("value: TD on replay minibatches (ours) beats Eq. 5", value,
                           "PendulumXi-v0 → harder", "final", True, "mvc replay TD",
                           ["mvc Eq. 5 TD"], "better"))
    return _markdown(["claim", "task", "score", "A", "X: P(A > X) [95 % CI]", "holds?"],
                     [row for row in rows if row is not None])


def _markdown(head: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    return "\n".join(lines + ["| " + " | ".join(row) + " |" for row in rows])


def tables(data: Path) -> dict[str, str]:
    """Every table by name."""
    named = {"table3": table3(data), "planner": planner_table(data), "value": value_table(data),
             "intervals": intervals_table(data), "claims": claims_table(data)}
    for env_id in PAPER_TABLE3:
        named[f"transfer-{env_id}"] = transfer(data, env_id)
    return named


def write(path: Path, named: dict[str, str]) -> None:
    """Replace the marked table blocks of ``path``; ``ValueError`` for an unknown name."""
    def replace(match: re.Match) -> str:
        name = match.group(1)
        if name not in named:
            raise ValueError(f"{path}: unknown table {name!r}; tables: {', '.join(named)}")
        return f"<!-- table:{name} -->\n{named[name]}\n<!-- /table -->"

    text = path.read_text()
    path.write_text(re.sub(r"<!-- table:(\S+) -->\n.*?<!-- /table -->", replace, text, flags=re.S))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=Path("docs/data"))
    parser.add_argument("--write", type=Path, help="Markdown file whose marked tables to refresh.")
    args = parser.parse_args()
    named = tables(args.data)
    if args.write:
        write(args.write, named)
        print(f"refreshed the tables of {args.write}")
        return
    print("Training from scratch (paper Table 3), mean ± std over seeds:\n")
    print(named["table3"])
    print("\nTransfer (paper Fig. 3), mean ± std over seeds; steps to 90 %: mean over the seeds "
          "that reach it (reached/seeds):\n")
    print(transfer(args.data))
    print(f"\nPlanner starts x Adam steps, {ENV} -> {TARGET} (mean ± std over seeds):\n")
    print(named["planner"])
    print(f"\nValue learning, {ENV} from scratch and -> {TARGET}:\n")
    print(named["value"])
    print("\nNormalised scores (random 0, reference 100), IQM [95 % CI] over seeds:\n")
    print(named["intervals"])
    print("\nThe paper's claims: P(MVC > X) [95 % CI] per task:\n")
    print(named["claims"])


if __name__ == "__main__":
    main()
