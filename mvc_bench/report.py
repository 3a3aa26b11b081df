"""Bench tables: training from scratch on the source, and transfer to each target (zero-shot
return, final return, area under the curve, steps to a threshold).

Every number is computed per seed from the stored curves and then reported as mean ± std over
seeds (population std, ``numpy.std``):

- zero-shot: the evaluation at target step 0, before any fine-tuning;
- final: the evaluation after the last fine-tuning step;
- AUC: the trapezoidal area under the evaluation curve divided by the steps it spans, i.e. the
  average return over fine-tuning, in return units;
- steps to threshold: the first evaluation step whose return reaches the threshold, where the
  threshold is ``fraction`` of the run's own source score, read as "within (1 - fraction) of it"
  so that it also means something for negative returns:
  ``source - (1 - fraction) * |source|``. Seeds that never reach it are counted, not averaged.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

SOURCE = "source"


def threshold(source_score: float, fraction: float) -> float:
    """The return a run must reach on a target: ``fraction`` of its source score."""
    return source_score - (1.0 - fraction) * abs(source_score)


def area_under_curve(curve: list[dict[str, Any]]) -> float:
    """Average return over the curve: trapezoidal area over env steps, divided by the span."""
    steps = np.array([p["step"] for p in curve], dtype=float)
    means = np.array([p["mean"] for p in curve], dtype=float)
    if len(curve) == 1 or steps[-1] == steps[0]:
        return float(means[0])
    area = float(np.sum((means[1:] + means[:-1]) / 2.0 * np.diff(steps)))
    return area / float(steps[-1] - steps[0])


def steps_to_threshold(curve: list[dict[str, Any]], level: float) -> int | None:
    """The first evaluation step whose mean return is at least ``level``; ``None`` if never."""
    for point in curve:
        if point["mean"] >= level:
            return int(point["step"])
    return None


@dataclass
class Row:
    """One agent on one target of one env, aggregated over seeds."""

    env_id: str
    phase: str
    agent: str
    seeds: list[int]
    source: tuple[float, float]
    zero_shot: tuple[float, float]
    final: tuple[float, float]
    auc: tuple[float, float]
    steps: tuple[float, float] | None
    reached: int


def _mean_std(values: list[float]) -> tuple[float, float]:
    return float(np.mean(values)), float(np.std(values))


def summarize(records: list[dict[str, Any]], fraction: float = 0.9) -> list[Row]:
    """One ``Row`` per (env, target, agent) of the run records."""
    groups: dict[tuple[str, str, str], list[dict[str, Any]]] = {}
    for rec in records:
        for phase in rec["phases"]:
            if phase != SOURCE:
                groups.setdefault((rec["env_id"], phase, rec["agent"]["spec"]), []).append(rec)
    rows = []
    for (env_id, phase, agent), recs in sorted(groups.items()):
        curves = [r["phases"][phase]["curve"] for r in recs]
        sources = [r["source_score"] for r in recs]
        hits = [steps_to_threshold(c, threshold(s, fraction)) for c, s in zip(curves, sources, strict=True)]
        reached = [h for h in hits if h is not None]
        rows.append(Row(
            env_id=env_id, phase=phase, agent=agent, seeds=[r["seed"] for r in recs],
            source=_mean_std(sources),
            zero_shot=_mean_std([c[0]["mean"] for c in curves]),
            final=_mean_std([c[-1]["mean"] for c in curves]),
            auc=_mean_std([area_under_curve(c) for c in curves]),
            steps=_mean_std(reached) if reached else None,
            reached=len(reached),
        ))
    return rows


@dataclass
class SourceRow:
    """One agent trained from scratch on one env's source, aggregated over seeds."""

    env_id: str
    agent: str
    steps: int
    finals: dict[int, float]
    final: tuple[float, float]
    auc: tuple[float, float]


def summarize_source(records: list[dict[str, Any]]) -> list[SourceRow]:
    """One ``SourceRow`` per (env, agent) whose source was trained in the bench (not taken
    from ``--source-from``): its last evaluation and the average return while training."""
    groups: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for rec in records:
        if rec["phases"].get(SOURCE, {}).get("steps", 0) > 0:
            groups.setdefault((rec["env_id"], rec["agent"]["spec"]), []).append(rec)
    rows = []
    for (env_id, agent), recs in sorted(groups.items()):
        curves = {r["seed"]: r["phases"][SOURCE]["curve"] for r in recs}
        rows.append(SourceRow(
            env_id=env_id, agent=agent, steps=recs[0]["phases"][SOURCE]["steps"],
            finals={seed: c[-1]["mean"] for seed, c in sorted(curves.items())},
            final=_mean_std([c[-1]["mean"] for c in curves.values()]),
            auc=_mean_std([area_under_curve(c) for c in curves.values()]),
        ))
    return rows


SOURCE_HEADERS = ["agent", "seeds", "steps", "final", "AUC", "final per seed"]


def _source_cells(row: SourceRow) -> list[str]:
    per_seed = ", ".join(f"{value:.1f}" for value in row.finals.values())
    return [row.agent, str(len(row.finals)), str(row.steps), _fmt(row.final), _fmt(row.auc), per_seed]


def _fmt(pair: tuple[float, float]) -> str:
    return f"{pair[0]:.1f} ± {pair[1]:.1f}"


HEADERS = ["agent", "seeds", "source", "zero-shot", "final", "AUC", "steps to threshold"]


def _cells(row: Row) -> list[str]:
    fmt = _fmt
    steps = "not reached" if row.steps is None else f"{row.steps[0]:.0f} ± {row.steps[1]:.0f}"
    return [row.agent, str(len(row.seeds)), fmt(row.source), fmt(row.zero_shot), fmt(row.final),
            fmt(row.auc), f"{steps} ({row.reached}/{len(row.seeds)})"]


def _tables(rows: list[Row]) -> dict[tuple[str, str], list[Row]]:
    tables: dict[tuple[str, str], list[Row]] = {}
    for row in rows:
        tables.setdefault((row.env_id, row.phase), []).append(row)
    return tables


def markdown(rows: list[Row], fraction: float = 0.9, sources: list[SourceRow] = ()) -> str:
    """The tables as Markdown: from scratch per env, then one transfer table per (env, target)."""
    lines = []
    if sources:
        lines += ["# Training from scratch", "",
                  "Final: the last evaluation on the source; AUC: average return over training. "
                  "Mean ± std over seeds.", ""]
        for env_id in dict.fromkeys(row.env_id for row in sources):
            lines += [f"## {env_id}", "", "| " + " | ".join(SOURCE_HEADERS) + " |",
                      "|" + "---|" * len(SOURCE_HEADERS)]
            lines += ["| " + " | ".join(_source_cells(row)) + " |" for row in sources
                      if row.env_id == env_id]
            lines.append("")
    lines += ["# Transfer results", "",
             (f"Mean ± std over seeds. Threshold: {fraction:g} of each run's own source score "
             "(source - (1 - fraction)·|source|); AUC: average return over fine-tuning."), ""]
    for (env_id, phase), group in _tables(rows).items():
        lines += [f"## {env_id} → {phase}", "", "| " + " | ".join(HEADERS) + " |",
                  "|" + "---|" * len(HEADERS)]
        lines += ["| " + " | ".join(_cells(row)) + " |" for row in group]
        lines.append("")
    return "\n".join(lines)


def rich_tables(rows: list[Row], sources: list[SourceRow] = ()) -> list[Any]:
    """The tables as rich ``Table`` objects: from scratch per env, then one per (env, target)."""
    from rich.table import Table

    tables = []
    for env_id in dict.fromkeys(row.env_id for row in sources):
        table = Table(title=f"{env_id} from scratch")
        for header in SOURCE_HEADERS:
            table.add_column(header, justify="left" if header == "agent" else "right")
        for row in sources:
            if row.env_id == env_id:
                table.add_row(*_source_cells(row))
        tables.append(table)
    for (env_id, phase), group in _tables(rows).items():
        table = Table(title=f"{env_id} → {phase}")
        for header in HEADERS:
            table.add_column(header, justify="left" if header == "agent" else "right")
        for row in group:
            table.add_row(*_cells(row))
        tables.append(table)
    return tables
