"""Statistics for few-seed RL results, by rliable (Agarwal et al. 2021): interval estimates, not
mean ± std.

Scores are normalised per env: ``100 · (return − random) / (reference − random)``, so a uniform
random policy scores 0 and the stated reference 100 (``references.json``: the random score of
each id, measured by ``benchmarks/random_scores.py``; the reference of each base env, the best
source score of the paper's Table 3; a target uses its own random score and its env's reference).

- per task (an env's source or one of its targets) and per agent: IQM and mean with 95 %
  stratified-bootstrap confidence intervals over runs (seeds);
- aggregated over the normalised tasks an agent ran, on the seeds it ran on all of them: the
  same, bootstrapping runs within each task (rliable's stratified bootstrap); a task without
  stated scores (or of other physics than its id's) stays in raw returns, outside the aggregate;
- probability of improvement P(X > Y) between two agents over the tasks both ran, with its
  interval;
- performance profiles: the fraction of runs above each normalised score τ, with intervals.

Every bootstrap is seeded (``seed``, default 0), so a report is reproducible and its numbers can
be pinned. With one run there is nothing to resample: the point comes without an interval, and
P(X > Y) gives no verdict. IQM is the mean of the middle 50 % of runs; with 3 runs per task
nothing is trimmed within one task, so per task it equals the mean.
"""

from __future__ import annotations

import json
import math
import warnings
from dataclasses import dataclass
from functools import cache
from importlib import resources
from typing import Any

import numpy as np

from mvc_bench.store import SOURCE

METRICS = ("final", "auc", "zero_shot")
"""What a run's score on a task is: its last evaluation, the average over the phase (AUC), or
the evaluation at step 0 (targets only)."""
CONFIDENCE = 0.95


@dataclass(frozen=True)
class Interval:
    """A point estimate with its 95 % stratified-bootstrap confidence interval."""

    point: float
    low: float
    high: float

    def __str__(self) -> str:
        return self.format(1)

    def format(self, digits: int = 1) -> str:
        """``point [low, high]`` with ``digits`` decimals; ``point [no CI: 1 run]`` where there
        was nothing to resample."""
        if math.isnan(self.low):
            return f"{self.point:.{digits}f} [no CI: 1 run]"
        return f"{self.point:.{digits}f} [{self.low:.{digits}f}, {self.high:.{digits}f}]"


@cache
def references() -> dict[str, Any]:
    """The shipped random and reference scores (``mvc_bench/references.json``)."""
    return json.loads((resources.files("mvc_bench") / "references.json").read_text())


def normaliser(env_id: str, base_id: str) -> tuple[float, float] | None:
    """``(random, reference)`` of a task's env (``base_id``: the env it is a target of), or
    ``None`` where either is not stated."""
    refs = references()
    random, reference = refs["random"].get(env_id), refs["reference"].get(base_id)
    return None if random is None or reference is None else (random, reference)


def registered_physics(env_id: str, xi: dict[str, Any] | None) -> bool:
    """Whether a phase ran ``env_id`` with the physics it is registered with
    (``mvc_envs.same_physics``), which its random score was measured on; a phase of another
    physics (a custom suite's target) is not normalised by it."""
    import mvc_envs

    return mvc_envs.same_physics(xi, _registered_xi(env_id))


@cache
def _registered_xi(env_id: str) -> dict[str, Any] | None:
    """The physics ``env_id`` is registered with (``mvc_envs.registered_xi``), once per id."""
    import mvc_envs

    return mvc_envs.registered_xi(env_id)


def normalise(score: float, env_id: str, base_id: str | None = None) -> float:
    """``score`` on ``env_id`` on the 0 (random) .. 100 (reference) scale; ``ValueError`` if the
    env has no stated scores."""
    scale = normaliser(env_id, base_id or env_id)
    if scale is None:
        raise ValueError(f"no random and reference scores for {env_id}; normalised scores exist "
                         f"for {', '.join(sorted(references()['random']))}")
    random, reference = scale
    return 100.0 * (score - random) / (reference - random)


def area_under_curve(curve: list[dict[str, Any]]) -> float:
    """Average return over the curve: trapezoidal area over env steps, divided by the span."""
    steps = np.array([p["step"] for p in curve], dtype=float)
    means = np.array([p["mean"] for p in curve], dtype=float)
    if len(curve) == 1 or steps[-1] == steps[0]:
        return float(means[0])
    area = float(np.sum((means[1:] + means[:-1]) / 2.0 * np.diff(steps)))
    return area / float(steps[-1] - steps[0])


def _run_score(phase: dict[str, Any], metric: str) -> float:
    if metric == "final":
        return float(phase["final_return"])
    if metric == "auc":
        return area_under_curve(phase["curve"])
    if metric == "zero_shot":
        return float(phase["zero_shot_return"])
    raise ValueError(f"unknown metric {metric!r}; valid: {', '.join(METRICS)}")


def task_name(env_id: str, phase: str) -> str:
    """A task as tables show it: ``PendulumXi-v0 → harder`` (``PendulumXi-v0`` for the source)."""
    return env_id if phase == SOURCE else f"{env_id} → {phase}"


def task_scores(records: list[dict[str, Any]], metric: str = "final", targets: bool = True,
                normalised: bool = True) -> dict[str, dict[str, dict[int, float]]]:
    """``{agent: {task: {seed: score}}}`` of the records: target phases (or, with
    ``targets=False``, sources trained in the bench), normalised where the env has stated scores
    (``normalised=True``: tasks without are left out)."""
    found: dict[str, dict[str, dict[int, float]]] = {}
    for rec in records:
        for phase, data in rec["phases"].items():
            if (phase == SOURCE) == targets or (phase == SOURCE and data.get("steps", 0) == 0):
                continue
            score = _run_score(data, metric)
            if normalised:
                if normaliser(data["env_id"], rec["env_id"]) is None or not registered_physics(
                        data["env_id"], data.get("xi")):
                    continue
                score = normalise(score, data["env_id"], rec["env_id"])
            agent, task = rec["agent"]["spec"], task_name(rec["env_id"], phase)
            found.setdefault(agent, {}).setdefault(task, {})[int(rec["seed"])] = score
    return found


def score_matrix(scores: dict[str, dict[int, float]], tasks: list[str]) -> np.ndarray:
    """One agent's ``(runs, tasks)`` matrix over ``tasks``, the runs being the seeds all of them
    share (rliable's layout)."""
    seeds = sorted(set.intersection(*(set(scores[t]) for t in tasks)))
    return np.array([[scores[t][s] for t in tasks] for s in seeds], dtype=float)


def _bootstrap(*args: Any, seed: int, **kwargs: Any) -> Any:
    """rliable's ``get_interval_estimates``, seeded.

    rliable 1.2 draws its resampling indices from numpy's global generator (``np.random.choice``
    in ``StratifiedBootstrap.update_indices``), whatever ``random_state`` says; so the global
    state is seeded for the call and restored after it. arch's notice that it will one day
    prefer a numpy ``Generator`` to the ``RandomState`` it is handed is silenced.
    """
    from rliable import library

    saved = np.random.get_state()
    np.random.seed(seed)
    try:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message="random_state is deprecated",
                                    category=FutureWarning)
            return library.get_interval_estimates(
                *args, random_state=np.random.RandomState(seed), **kwargs)
    finally:
        np.random.set_state(saved)


def _iqm_and_mean(matrix: np.ndarray) -> np.ndarray:
    from rliable import metrics

    return np.array([metrics.aggregate_iqm(matrix), metrics.aggregate_mean(matrix)])


def interval_estimates(matrices: dict[str, np.ndarray], reps: int = 2000, seed: int = 0
                       ) -> dict[str, dict[str, Interval]]:
    """``{key: {"IQM": Interval, "mean": Interval}}`` of ``(runs, tasks)`` matrices, by rliable's
    stratified bootstrap over runs within each task."""
    out = {}
    for key, matrix in matrices.items():
        if matrix.shape[0] < 2:  # one run: nothing to resample, no interval
            points = _iqm_and_mean(matrix)
            out[key] = {name: Interval(float(p), math.nan, math.nan)
                        for name, p in zip(("IQM", "mean"), points, strict=True)}
            continue
        points, intervals = _bootstrap(
            {key: matrix}, _iqm_and_mean, reps=reps, confidence_interval_size=CONFIDENCE, seed=seed)
        out[key] = {name: Interval(float(points[key][i]), float(intervals[key][0][i]),
                                   float(intervals[key][1][i]))
                    for i, name in enumerate(("IQM", "mean"))}
    return out


def improvement_probability(x: np.ndarray, y: np.ndarray) -> float:
    """P(X > Y) averaged over tasks (ties count one half): rliable's
    ``metrics.probability_of_improvement``, in numpy (the bootstrap calls it thousands of times)."""
    greater = (x[:, None, :] > y[None, :, :]).mean(axis=(0, 1))
    ties = (x[:, None, :] == y[None, :, :]).mean(axis=(0, 1))
    return float(np.mean(greater + 0.5 * ties))


def probability_of_improvement(x: np.ndarray, y: np.ndarray, reps: int = 2000, seed: int = 0
                               ) -> Interval:
    """P(X > Y) of two ``(runs, tasks)`` matrices over the same tasks, with its interval
    (rliable's stratified bootstrap, resampling the runs of X and of Y independently)."""
    point = improvement_probability(x, y)
    if x.shape[0] < 2 or y.shape[0] < 2:  # one run of either: no interval
        return Interval(point, math.nan, math.nan)
    _, intervals = _bootstrap(
        {"x,y": [x, y]}, lambda a, b: np.array([improvement_probability(a, b)]), reps=reps,
        confidence_interval_size=CONFIDENCE, seed=seed)
    return Interval(point, float(intervals["x,y"][0][0]), float(intervals["x,y"][1][0]))


def performance_profiles(matrices: dict[str, np.ndarray], taus: np.ndarray, reps: int = 2000,
                         seed: int = 0) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """The fraction of runs (over all tasks) whose score exceeds each ``tau``, and its
    ``(2, len(taus))`` interval per key: rliable's score distributions, seeded."""
    def profile(matrix: np.ndarray) -> np.ndarray:
        return np.array([np.mean(matrix > tau) for tau in taus])

    profiles, intervals = {}, {}
    for key, matrix in matrices.items():
        profiles[key] = profile(matrix)
        if matrix.shape[0] < 2:  # one run: no interval (rliable's plot then draws no band)
            intervals[key] = np.full((2, len(taus)), np.nan)
            continue
        _, ci = _bootstrap(
            {key: matrix}, profile, reps=reps, confidence_interval_size=CONFIDENCE, seed=seed)
        intervals[key] = ci[key]
    return profiles, intervals


@dataclass
class TaskRow:
    """One agent on one task: its runs' scores and their IQM and mean."""

    task: str
    agent: str
    runs: int
    iqm: Interval
    mean: Interval
    normalised: bool = True
    """Whether the scores are normalised (else raw returns: the task has no stated scores)."""


@dataclass
class AggregateRow:
    """One agent over the normalised tasks it ran (raw returns of different envs do not add up)."""

    agent: str
    tasks: list[str]
    runs: int
    iqm: Interval
    mean: Interval


@dataclass
class ImprovementRow:
    """P(X > Y) over the tasks both agents ran, on the seeds each ran on all of them (rliable's
    runs x tasks layout); no interval where either has one such seed."""

    x: str
    y: str
    tasks: list[str]
    probability: Interval


@dataclass
class Summary:
    """What `mvc report` prints in rliable's terms for one metric."""

    metric: str
    normalised: bool
    """Whether every task's scores are normalised (each `TaskRow` says for its own task)."""
    tasks: list[TaskRow]
    aggregates: list[AggregateRow]
    improvements: list[ImprovementRow]


def summarize(records: list[dict[str, Any]], metric: str = "final", targets: bool = True,
              reps: int = 2000, seed: int = 0) -> Summary:
    """Per-task and aggregate interval estimates, and the probability of improvement of every
    pair of agents, from run records.

    A task's scores are normalised where every run of it can be (its env has stated scores,
    and its physics is the registered one's); the other tasks are reported in raw returns, and
    each agent is aggregated over its normalised tasks only (returns of different envs do not
    add up). P(X > Y) compares ranks, so it is computed on raw returns and is the same either way.
    """
    raw = task_scores(records, metric, targets=targets, normalised=False)
    normalised = task_scores(records, metric, targets=targets, normalised=True)
    every_task = {task for tasks in raw.values() for task in tasks}
    normalised_tasks = {task for task in every_task if all(
        set(normalised.get(a, {}).get(task, {})) == set(tasks[task])
        for a, tasks in raw.items() if task in tasks)}
    task_rows = []
    for agent in sorted(raw):
        for task in sorted(raw[agent]):
            scale = normalised if task in normalised_tasks else raw
            matrix = score_matrix(scale[agent], [task])
            est = interval_estimates({agent: matrix}, reps, seed)[agent]
            task_rows.append(TaskRow(task, agent, matrix.shape[0], est["IQM"], est["mean"],
                                     task in normalised_tasks))
    aggregates = []
    for agent in sorted(raw):
        tasks = sorted(set(raw[agent]) & normalised_tasks)
        matrix = score_matrix(normalised[agent], tasks) if len(tasks) > 1 else None
        if matrix is not None and matrix.shape[0] > 0:
            est = interval_estimates({agent: matrix}, reps, seed)[agent]
            aggregates.append(AggregateRow(agent, tasks, matrix.shape[0], est["IQM"], est["mean"]))
    improvements = []
    agents = sorted(raw)
    for i, x in enumerate(agents):
        for y in agents[i + 1:]:
            tasks = sorted(set(raw[x]) & set(raw[y]))
            if not tasks:
                continue
            mx, my = score_matrix(raw[x], tasks), score_matrix(raw[y], tasks)
            if mx.shape[0] and my.shape[0]:
                improvements.append(ImprovementRow(x, y, tasks,
                                                   probability_of_improvement(mx, my, reps, seed)))
    return Summary(metric, bool(every_task) and normalised_tasks == every_task, task_rows,
                   aggregates, improvements)


def verdict(interval: Interval, level: float = 0.5) -> str:
    """Whether an interval estimate of P(X > Y) says X is better (``X > Y``), worse, or cannot
    tell (the interval contains ``level``, or there is no interval)."""
    if math.isnan(interval.low):
        return "inconclusive"
    if interval.low > level:
        return "better"
    if interval.high < level:
        return "worse"
    return "inconclusive"
