"""Robustness over contexts: how a policy's return holds up across a split's or a grid's physics.

The scores are a ``(runs, contexts)`` matrix: the episodes of one policy's sweep (``mvc
sweep``), or the seeds of a bench's agent (each seed's mean return per context). Over the
contexts' mean returns:

- ``mean`` and ``IQM`` (the mean of the middle 50 % of contexts);
- ``worst``: the lowest context;
- ``CVaR10``: the mean of the lowest 10 % of contexts (at least one), the conditional value at
  risk of Rockafellar and Uryasev, as RRLS reports the worst case;
- ``normalised``: the mean over contexts of ``100 (R - random) / (reference - random)``, with each
  context's own random return (a uniform random policy swept on the same contexts) and the env's
  reference return (``references.json``);
- ``gap``: the generalisation gap, the mean over training contexts less the mean over test
  contexts.

Each comes with its 95 % stratified-bootstrap interval (rliable, seeded): runs are resampled
within each context, the training and the test matrices independently for the gap. With one run
there is nothing to resample, and the point comes without an interval.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from mvc_bench.stats import CONFIDENCE, Interval, _bootstrap

CVAR_LEVEL = 0.10
METRICS = ("mean", "IQM", "worst", "CVaR10")
"""The metrics of one matrix of test scores."""


def _per_context(matrix: np.ndarray) -> np.ndarray:
    return np.asarray(matrix, dtype=float).mean(axis=0)


def iqm(values: np.ndarray) -> float:
    """The interquartile mean: the mean of the middle 50 % (scipy's 25 % trimmed mean, as
    rliable's ``aggregate_iqm``)."""
    from scipy import stats

    return float(stats.trim_mean(values, proportiontocut=0.25, axis=None))


def cvar(values: np.ndarray, level: float = CVAR_LEVEL) -> float:
    """The mean of the lowest ``level`` fraction of values (at least one)."""
    ordered = np.sort(np.asarray(values, dtype=float))
    k = max(1, int(math.ceil(level * len(ordered) - 1e-9)))
    return float(ordered[:k].mean())


def _metrics(matrix: np.ndarray) -> np.ndarray:
    means = _per_context(matrix)
    return np.array([means.mean(), iqm(means), means.min(), cvar(means)])


def normalised_scores(matrix: np.ndarray, random: np.ndarray, reference: float) -> np.ndarray:
    """Each context's normalised score: ``100 (R - random) / (reference - random)``."""
    random = np.asarray(random, dtype=float)
    return 100.0 * (_per_context(matrix) - random) / (reference - random)


def _interval(matrices: list[np.ndarray], function: Any, reps: int, seed: int, size: int
              ) -> list[Interval]:
    points = np.atleast_1d(function(*matrices))
    if any(m.shape[0] < 2 for m in matrices):
        return [Interval(float(p), math.nan, math.nan) for p in points]
    _, intervals = _bootstrap({"x": matrices if len(matrices) > 1 else matrices[0]},
                              lambda *ms: np.atleast_1d(function(*ms)), reps=reps,
                              confidence_interval_size=CONFIDENCE, seed=seed)
    low, high = intervals["x"]
    return [Interval(float(points[i]), float(low[i]), float(high[i])) for i in range(size)]


def robustness(test: np.ndarray, train: np.ndarray | None = None, random: np.ndarray | None = None,
               reference: float | None = None, reps: int = 2000, seed: int = 0
               ) -> dict[str, Interval]:
    """The robustness metrics of ``(runs, contexts)`` test scores, with intervals; ``gap`` where
    ``train`` scores are given, ``normalised`` where the contexts' random returns and the
    reference are."""
    test = np.asarray(test, dtype=float)
    out = dict(zip(METRICS, _interval([test], _metrics, reps, seed, len(METRICS)), strict=True))
    if random is not None and reference is not None:
        random = np.asarray(random, dtype=float)
        out["normalised"] = _interval(
            [test], lambda m: np.array([normalised_scores(m, random, reference).mean()]), reps, seed, 1)[0]
    if train is not None:
        train = np.asarray(train, dtype=float)
        out["gap"] = _interval([train, test], lambda a, b: np.array(
            [_per_context(a).mean() - _per_context(b).mean()]), reps, seed, 1)[0]
    return out


def as_record(metrics: dict[str, Interval]) -> dict[str, dict[str, float | None]]:
    """The metrics as JSON data: ``{name: {point, low, high}}`` (no interval: null)."""
    def number(x: float) -> float | None:
        return None if math.isnan(x) else x

    return {name: {"point": i.point, "low": number(i.low), "high": number(i.high)}
            for name, i in metrics.items()}
