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

from mvc_bench.adaptation import regret, threshold
from mvc_bench.stats import area_under_curve, verdict
from mvc_bench.store import SOURCE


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
    regret: tuple[float, float] = (0.0, 0.0)
    """The mean shortfall below the source score over the target phase (``adaptation.regret``)."""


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
            regret=_mean_std([_regret(c, s) for c, s in zip(curves, sources, strict=True)]),
        ))
    return rows


def _regret(curve: list[dict[str, Any]], source_score: float) -> float:
    x = [p["step"] for p in curve]
    if x[-1] <= x[0]:  # a single evaluation: the zero-shot shortfall
        return source_score - curve[0]["mean"]
    return regret(x, [p["mean"] for p in curve], x[0], source_score, x[-1] - x[0])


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


HEADERS = ["agent", "seeds", "source", "zero-shot", "final", "AUC", "steps to threshold", "regret"]


def _cells(row: Row) -> list[str]:
    fmt = _fmt
    steps = "not reached" if row.steps is None else f"{row.steps[0]:.0f} ± {row.steps[1]:.0f}"
    return [row.agent, str(len(row.seeds)), fmt(row.source), fmt(row.zero_shot), fmt(row.final),
            fmt(row.auc), f"{steps} ({row.reached}/{len(row.seeds)})", fmt(row.regret)]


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
             "(source - (1 - fraction)·|source|); AUC: average return over fine-tuning; regret: "
             "the mean shortfall below the source score over fine-tuning."), ""]
    for (env_id, phase), group in _tables(rows).items():
        lines += [f"## {env_id} → {phase}", "", "| " + " | ".join(HEADERS) + " |",
                  "|" + "---|" * len(HEADERS)]
        lines += ["| " + " | ".join(_cells(row)) + " |" for row in group]
        lines.append("")
    return "\n".join(lines)


LABELS = ("agent", "X", "Y")
"""Columns of names: kept whole on one line up to 20 characters (longer ones fold, never cut);
the numbers wrap around them."""


def _table(title: str, headers: list[str], rows: list[list[str]]) -> Any:
    """A rich table whose cells wrap rather than cut: at 80 columns nothing is lost."""
    from rich.markup import escape
    from rich.table import Table

    table = Table(title=title, title_justify="left")
    for i, header in enumerate(headers):
        if header in LABELS:
            width = min(20, max([len(header), *(len(row[i]) for row in rows)]))
            table.add_column(header, justify="left", overflow="fold", min_width=width)
        else:
            table.add_column(header, justify="right", overflow="fold")
    for row in rows:
        table.add_row(*(escape(cell) for cell in row))  # "[no CI: 1 run]" is not markup
    return table


def _long_table(title: str, groups: list[tuple[str, list[tuple[str, str]]]]) -> Any:
    """A rich table of ``(agent, [(quantity, value), ...])`` groups, one row per quantity: the
    wide Markdown tables' content in three columns, so that it fits 80 columns."""
    from rich.table import Table

    width = min(34, max([5, *(len(agent) for agent, _ in groups)]))
    table = Table(title=title, title_justify="left")
    table.add_column("agent", min_width=width, overflow="fold")
    table.add_column("quantity")
    table.add_column("value", justify="right", overflow="fold")
    for agent, items in groups:
        for i, (quantity, value) in enumerate(items):
            table.add_row(agent if i == 0 else "", quantity, value, end_section=i == len(items) - 1)
    return table


def rich_tables(rows: list[Row], sources: list[SourceRow] = ()) -> list[Any]:
    """The tables as rich ``Table`` objects: from scratch per env, then one per (env, target);
    mean ± std over seeds in return units, one row per quantity."""
    tables = []
    for env_id in dict.fromkeys(row.env_id for row in sources):
        groups = []
        for row in (r for r in sources if r.env_id == env_id):
            cells = dict(zip(SOURCE_HEADERS, _source_cells(row), strict=True))
            groups.append((row.agent, [(h, cells[h]) for h in SOURCE_HEADERS[1:]]))
        tables.append(_long_table(f"{env_id} from scratch (returns, mean ± std over seeds)",
                                  groups))
    for (env_id, phase), group in _tables(rows).items():
        groups = []
        for row in group:
            cells = dict(zip(HEADERS, _cells(row), strict=True))
            groups.append((row.agent, [(h, cells[h]) for h in HEADERS[1:]]))
        tables.append(_long_table(f"{env_id} → {phase} (returns, mean ± std over seeds)", groups))
    return tables


METRIC_NAMES = {"final": "final return", "auc": "AUC (average return over the phase)",
                "zero_shot": "zero-shot return"}


def _scale(normalised: bool) -> str:
    return ("normalised score (random 0, reference 100)" if normalised
            else "return (not normalised: no stated scores for this env and physics)")


def stats_sections(summary: Any, phase: str) -> list[tuple[str, list[str], list[list[str]]]]:
    """``(title, headers, rows)`` of the tables of one ``stats.Summary``: per task, aggregated
    over tasks, and the probability of improvement of each pair of agents."""
    what = f"{phase}, {METRIC_NAMES[summary.metric]}"
    sections = []
    for task in dict.fromkeys(row.task for row in summary.tasks):
        task_rows = [r for r in summary.tasks if r.task == task]
        rows = [[r.agent, str(r.runs), str(r.iqm), str(r.mean)] for r in task_rows]
        sections.append((f"{task}: {what}, {_scale(task_rows[0].normalised)}; IQM and mean "
                         "[95 % CI]", ["agent", "runs", "IQM", "mean"], rows))
    if summary.aggregates:
        rows = [[r.agent, str(len(r.tasks)), str(r.runs), str(r.iqm), str(r.mean)]
                for r in summary.aggregates]
        which = "All tasks" if summary.normalised else "All normalised tasks"
        sections.append((f"{which} of each agent: {what}, {_scale(True)}; IQM and mean "
                         "[95 % CI]", ["agent", "tasks", "runs", "IQM", "mean"], rows))
    if summary.improvements:
        counts = {len(r.tasks) for r in summary.improvements}
        if len(counts) == 1:
            n = counts.pop()
            over = f"the {n} tasks both ran" if n > 1 else "the one task both ran"
        else:
            over = "the tasks both ran (their number in brackets)"
        rows = [[r.x, r.y, r.probability.format(2) + ("" if len(counts) <= 1 else
                                                      f" ({len(r.tasks)})"),
                 {"better": "X better", "worse": "X worse"}.get(verdict(r.probability), "unclear")]
                for r in summary.improvements]
        sections.append((f"{phase}, {METRIC_NAMES[summary.metric]}: probability that a run of X "
                         f"beats one of Y [95 % CI], averaged over {over}",
                         ["X", "Y", "P(X > Y)", "verdict"], rows))
    return sections


def stats_markdown(summaries: list[tuple[str, Any]], reps: int, seed: int) -> str:
    """The rliable tables of ``(phase label, stats.Summary)`` pairs as Markdown."""
    lines = ["# Interval estimates (rliable)", "",
             f"95 % stratified-bootstrap confidence intervals ({reps} resamples, seed {seed}) "
             "over runs (seeds). Normalised score: 100 · (return − random) / (reference − "
             "random), with the random and reference scores of `mvc_bench/references.json`. "
             "P(X > Y): the probability that a run of X beats a run of Y on a task, averaged "
             "over tasks; the verdict is \"X better\" or \"X worse\" only when the interval "
             "excludes 0.5, \"unclear\" otherwise.", ""]
    for phase, summary in summaries:
        for title, headers, rows in stats_sections(summary, phase):
            lines += [f"## {title}", "", "| " + " | ".join(headers) + " |",
                      "|" + "---|" * len(headers)]
            lines += ["| " + " | ".join(row) + " |" for row in rows]
            lines.append("")
    return "\n".join(lines)


def stats_tables(summaries: list[tuple[str, Any]]) -> list[Any]:
    """The rliable tables of ``(phase label, stats.Summary)`` pairs as rich tables."""
    tables = []
    for phase, summary in summaries:
        for title, headers, rows in stats_sections(summary, phase):
            tables.append(_table(title, headers, rows))
    return tables


ROBUSTNESS_HEADERS = ["agent", "runs", "mean", "IQM", "worst", "CVaR 10 %", "normalised", "gap"]


def robustness_sections(records: list[dict[str, Any]], reps: int, seed: int
                        ) -> list[tuple[str, list[str], list[list[str]]]]:
    """``(title, headers, rows)`` per split of a split bench: each agent's robustness over the
    split's test contexts (``mvc_bench.robustness``), its runs (seeds) resampled within each
    context, and the generalisation gap (training contexts - test contexts)."""
    from mvc_bench.robustness import robustness
    from mvc_bench.stats import normaliser

    groups: dict[tuple[str, str], dict[str, list[dict[str, Any]]]] = {}
    for rec in records:
        if "sweep" in rec:
            split = rec["sweep"]["split"]
            key = (rec["env_id"], f"{split['file']}:{split['name']} ({split['id']})")
            groups.setdefault(key, {}).setdefault(rec["agent"]["spec"], []).append(rec)
    sections = []
    for (env_id, split), agents in groups.items():
        norm = normaliser(env_id, env_id)
        rows = []
        for agent, recs in sorted(agents.items()):
            def matrix(which: str, field: str = "mean", recs: list = recs) -> np.ndarray:
                return np.array([[c[field] for c in r["sweep"]["contexts"] if c["set"] == which]
                                 for r in recs])

            got = robustness(matrix("test"), matrix("train"),
                             random=matrix("test", "random_mean").mean(axis=0),
                             reference=None if norm is None else norm[1], reps=reps, seed=seed)
            rows.append([agent, str(len(recs)), *(str(got[k]) if k in got else "-" for k in
                                                  ("mean", "IQM", "worst", "CVaR10", "normalised", "gap"))])
        tests = sum(1 for c in next(iter(agents.values()))[0]["sweep"]["contexts"] if c["set"] == "test")
        sections.append((f"{env_id}, split {split}: robustness over {tests} test contexts [95 % CI "
                         "over runs]; gap: training contexts - test contexts", ROBUSTNESS_HEADERS, rows))
    return sections


SAFETY_HEADERS = ["agent", "runs", "violation rate, final", "over the curve"]


def safety_sections(records: list[dict[str, Any]], reps: int, seed: int
                    ) -> list[tuple[str, list[str], list[list[str]]]]:
    """``(title, headers, rows)`` per (env, phase) of a bench run with ``--safety``: each agent's
    share of evaluation steps that violate a safety constraint, at its final evaluation and over
    all its evaluations, with a 95 % interval over runs (seeds)."""
    from mvc_bench.robustness import _interval

    groups: dict[tuple[str, str], dict[str, list[list[float]]]] = {}
    for rec in records:
        for phase, data in rec["phases"].items():
            rates = [p["violation_rate"] for p in data["curve"] if "violation_rate" in p]
            if rates:
                key = (rec["env_id"], phase)
                groups.setdefault(key, {}).setdefault(rec["agent"]["spec"], []).append(rates)
    sections = []
    for (env_id, phase), agents in sorted(groups.items()):
        rows = []
        for agent, runs in sorted(agents.items()):
            final = np.array([[r[-1]] for r in runs])
            whole = np.array([[float(np.mean(r))] for r in runs])
            cells = [_interval([m], lambda x: x.mean(axis=0), reps, seed, 1)[0].format(3)
                     for m in (final, whole)]
            rows.append([agent, str(len(runs)), *cells])
        sections.append((f"{env_id}, {phase}: safety constraints violated, share of evaluation steps "
                         "[95 % CI over runs]", SAFETY_HEADERS, rows))
    return sections


WITHIN_HEADERS = ["agent", "runs", "episodes at the change", "reward per step before",
                  "steps to recover", "regret per step"]


def within_episode(data: dict[str, Any], fraction: float) -> dict[str, Any] | None:
    """``adaptation.episode_adaptation`` of a target's ``within_episode`` record (the mean
    reward per step through the live change), or None where it was skipped or where every
    episode ended before the change (the policy never met it)."""
    from mvc_bench.adaptation import episode_adaptation

    if "rewards" not in data or data["reached"] == 0:
        return None
    return episode_adaptation(data["rewards"], data["change_at"], fraction, data["window"])


def within_episode_sections(records: list[dict[str, Any]], fraction: float, reps: int, seed: int
                            ) -> list[tuple[str, list[str], list[list[str]]]]:
    """``(title, headers, rows)`` per (env, target) of a bench run with ``--change-at``: how the
    source policy meets the target's physics arriving within an episode. Per run, the level is
    the mean reward per step of the ``window`` steps before the change, the recovery the steps
    after it until the trailing mean of 10 rewards is back to ``fraction`` of that level
    (``adaptation.threshold``), the regret the mean shortfall below the level over ``window``
    steps after it; mean and 95 % interval over the runs with an episode still running at the
    change (the others never met it), recoveries over the runs that recovered. The recovery is
    measured from ``change_at + 9`` on, where the trailing mean holds only rewards after the
    change: 9 is the quickest."""
    from mvc_bench.robustness import _interval

    groups: dict[tuple[str, str], dict[str, list[dict[str, Any]]]] = {}
    skipped: dict[tuple[str, str], str] = {}
    change_at: dict[tuple[str, str], int] = {}
    for rec in records:
        for phase, data in rec["phases"].items():
            if phase == SOURCE or "within_episode" not in data:
                continue
            key, within = (rec["env_id"], phase), data["within_episode"]
            change_at[key] = within["change_at"]
            if "skipped" in within:
                skipped[key] = within["skipped"]
            groups.setdefault(key, {}).setdefault(rec["agent"]["spec"], []).append(within)
    sections = []
    for key, agents in sorted(groups.items()):
        rows = []
        for agent, runs in sorted(agents.items()):
            reached = (f"{sum(r.get('reached', 0) for r in runs)}/"
                       f"{sum(r.get('episodes', 0) for r in runs)}")
            done = [m for m in (within_episode(r, fraction) for r in runs) if m is not None]
            if not done:
                rows.append([agent, str(len(runs)), "-" if "skipped" in runs[0] else reached,
                             "-", "-", "-"])
                continue
            level, regret = (_interval([np.array([[r[k]] for r in done])], lambda x: x.mean(axis=0),
                                       reps, seed, 1)[0].format(3) for k in ("level", "regret"))
            recovered = [r["recovery_steps"] for r in done if r["recovery_steps"] is not None]
            steps = f"{np.mean(recovered):.0f}" if recovered else "not recovered"
            rows.append([agent, f"{len(done)} of {len(runs)}", reached, level,
                         f"{steps} ({len(recovered)}/{len(done)})", regret])
        title = (f"{key[0]}, {key[1]} arriving within an episode, after step {change_at[key]} of "
                 f"the source [95 % CI over runs]; recovery to {fraction:g} of the level before")
        if key in skipped:
            title += f"; not measured where the live model cannot take it ({skipped[key]})"
        sections.append((title, WITHIN_HEADERS, rows))
    return sections


def build_report(records: list[dict[str, Any]], metrics: list[str], threshold: float, reps: int,
                 seed: int) -> tuple[list[Any], str]:
    """`mvc report`'s rich tables and its Markdown: rliable's interval estimates of each metric
    (from scratch, but the zero-shot score, and on the targets), then the per-seed tables."""
    from mvc_bench import stats

    summaries = [("from scratch", stats.summarize(records, m, targets=False, reps=reps, seed=seed))
                 for m in metrics if m != "zero_shot"]
    summaries += [("transfer", stats.summarize(records, m, reps=reps, seed=seed)) for m in metrics]
    summaries = [(phase, s) for phase, s in summaries if s.tasks]
    rows, sources = summarize(records, threshold), summarize_source(records)
    robust = (robustness_sections(records, reps, seed) + safety_sections(records, reps, seed)
              + within_episode_sections(records, threshold, reps, seed))
    tables = [*(_table(*section) for section in robust), *stats_tables(summaries),
              *rich_tables(rows, sources)]
    text = stats_markdown(summaries, reps, seed) + "\n" + markdown(rows, threshold, sources)
    if robust:
        lines = ["# Robustness over split contexts, safety, and changes within an episode", ""]
        for title, headers, body in robust:
            lines += [f"## {title}", "", "| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
            lines += ["| " + " | ".join(row) + " |" for row in body] + [""]
        text = "\n".join(lines) + "\n" + text
    return tables, text
