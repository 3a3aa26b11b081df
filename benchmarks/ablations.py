"""The ablation tables of docs/RESULTS.md (paper Sec. 6.3), from the exported result files.

Reads the bench results that `bash benchmarks/paper_results.sh ablation-planner ablation-value
export` writes under docs/data/ and prints two Markdown tables:

- planner starts x Adam steps, fine-tuning MVC's PendulumXi-v0 sources on Harder (the 200 x 10
  row is the `pendulum` stage's own Harder phase: the same sources and protocol);
- value TD on the current transition (paper Eq. 5) against replay minibatches, from scratch and
  on Harder (the replay row is again the `pendulum` stage's MVC).

    .venv/bin/python benchmarks/ablations.py [--data docs/data]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from mvc_agent.bench.report import summarize, summarize_source
from mvc_agent.bench.store import load_records

ENV, TARGET = "PendulumXi-v0", "harder"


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
        path = data / directory
        records = _mvc(load_records(path)) if path.is_dir() else []
        if records:
            rows.append([f"{starts} × {k}", *_transfer_cells(records)])
    head = ["starts × Adam steps", "seeds", "zero-shot", "final", "AUC", "steps to 90 %",
            "ms per fine-tuning step"]
    return _markdown(head, rows)


def value_table(data: Path) -> str:
    rows = []
    for name, directory in [("replay minibatches of 256 (`pendulum-short`)", "table3_pendulum"),
                            ("current transition only (paper Eq. 5)", "ablation_value")]:
        path = data / directory
        records = _mvc(load_records(path)) if path.is_dir() else []
        if not records:
            continue
        (source,) = [s for s in summarize_source(records) if s.env_id == ENV]
        rows.append([name, _fmt(source.final), _fmt(source.auc), *_transfer_cells(records)[1:5]])
    head = ["value TD on", "from scratch: final", "from scratch: AUC", "Harder: zero-shot",
            "Harder: final", "Harder: AUC", "Harder: steps to 90 %"]
    return _markdown(head, rows)


def _markdown(head: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    return "\n".join(lines + ["| " + " | ".join(row) + " |" for row in rows])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=Path("docs/data"))
    args = parser.parse_args()
    print(f"Planner starts x Adam steps, {ENV} -> {TARGET} (mean ± std over seeds):\n")
    print(planner_table(args.data))
    print(f"\nValue learning, {ENV} from scratch and -> {TARGET}:\n")
    print(value_table(args.data))


if __name__ == "__main__":
    main()
