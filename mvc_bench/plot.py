"""Fig. 3-style curves (one panel per phase: source, then each target; mean ± std over seeds), and
rliable's interval-estimate and performance-profile figures of the normalised target scores."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

PANEL_INCHES = (4.5, 3.5)
DPI = 100
"""Each panel is 450 x 350 pixels; a figure of n phases is (450 n) x 350."""


def _phases(records: list[dict[str, Any]]) -> list[str]:
    targets = sorted({p for rec in records for p in rec["phases"] if p != "source"})
    return ["source", *targets]


def curve_bands(records: list[dict[str, Any]], phase: str
                ) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray, int]]:
    """What a phase's panel draws per agent: (steps, mean, std over seeds, seeds) of the
    evaluation curves of the records that ran it."""
    bands = {}
    for agent in sorted({rec["agent"]["spec"] for rec in records}):
        curves = [rec["phases"][phase]["curve"] for rec in records
                  if rec["agent"]["spec"] == agent and phase in rec["phases"]]
        if not curves:
            continue
        # Seeds share the schedule; cut to the shortest in case a schedule changed.
        length = min(len(c) for c in curves)
        steps = np.array([p["step"] for p in curves[0][:length]])
        values = np.array([[p["mean"] for p in c[:length]] for c in curves])
        bands[agent] = (steps, values.mean(axis=0), values.std(axis=0), len(curves))
    return bands


def plot_env(records: list[dict[str, Any]], path: Path) -> Path:
    """Draw the curves of one env's run records to the PNG ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    phases = _phases(records)
    fig, axes = plt.subplots(1, len(phases), figsize=(PANEL_INCHES[0] * len(phases),
                                                       PANEL_INCHES[1]), dpi=DPI, squeeze=False)
    agents = sorted({rec["agent"]["spec"] for rec in records})
    for ax, phase in zip(axes[0], phases, strict=True):
        bands = curve_bands(records, phase)
        for index, agent in enumerate(agents):
            if agent not in bands:
                continue
            steps, mean, std, n = bands[agent]
            color = f"C{index}"
            ax.plot(steps, mean, color=color, label=f"{agent} (n={n})")
            ax.fill_between(steps, mean - std, mean + std, color=color, alpha=0.2)
        ax.set_title(phase)
        ax.set_xlabel("env steps")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("return (deterministic evaluation)")
    axes[0][-1].legend(fontsize="small")
    fig.suptitle(records[0]["env_id"])
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def plot_results(records: list[dict[str, Any]], directory: Path) -> list[Path]:
    """One PNG per env, ``<directory>/<env_id>.png``; return the paths."""
    by_env: dict[str, list[dict[str, Any]]] = {}
    for rec in records:
        by_env.setdefault(rec["env_id"], []).append(rec)
    return [plot_env(recs, Path(directory) / f"{env_id}.png") for env_id, recs in by_env.items()]


def _aggregate_matrices(records: list[dict[str, Any]], metric: str) -> dict[str, np.ndarray]:
    """Each agent's normalised ``(runs, tasks)`` matrix over all target tasks it ran."""
    from mvc_bench import stats

    scores = stats.task_scores(records, metric)
    return {agent: stats.score_matrix(tasks, sorted(tasks)) for agent, tasks in sorted(
        scores.items())}


def plot_statistics(records: list[dict[str, Any]], directory: Path, metric: str = "final",
                    reps: int = 2000, seed: int = 0) -> list[Path]:
    """rliable's two figures of the normalised target scores, over all targets of each agent:
    ``interval_estimates.png`` (IQM and mean with 95 % bootstrap intervals) and
    ``performance_profile.png`` (fraction of runs above each score, with intervals). Nothing
    when no target has stated random and reference scores."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from rliable import plot_utils

    from mvc_bench import stats

    matrices = {k: m for k, m in _aggregate_matrices(records, metric).items() if m.size}
    if not matrices:
        return []
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    what = {"final": "final return", "auc": "AUC", "zero_shot": "zero-shot return"}[metric]
    estimates = stats.interval_estimates(matrices, reps, seed)
    agents = list(matrices)
    points = {a: np.array([estimates[a]["IQM"].point, estimates[a]["mean"].point]) for a in agents}
    intervals = {a: np.array([[estimates[a]["IQM"].low, estimates[a]["mean"].low],
                              [estimates[a]["IQM"].high, estimates[a]["mean"].high]])
                 for a in agents}
    fig, _ = plot_utils.plot_interval_estimates(
        points, intervals, metric_names=["IQM", "mean"], algorithms=agents,
        xlabel=f"normalised {what} (random 0, reference 100), 95 % CI", subfigure_width=4.0,
        row_height=0.5)
    first = directory / "interval_estimates.png"
    fig.savefig(first, dpi=DPI, bbox_inches="tight")
    plt.close(fig)

    values = np.concatenate([m.ravel() for m in matrices.values()])
    taus = np.linspace(min(0.0, values.min()), max(100.0, values.max()), 101)
    profiles, cis = stats.performance_profiles(matrices, taus, reps, seed)
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=DPI)
    plot_utils.plot_performance_profiles(
        profiles, taus, performance_profile_cis=cis, ax=ax,
        xlabel=rf"normalised {what} ($\tau$)", ylabel=r"fraction of runs with score $> \tau$",
        labelsize="medium", ticklabelsize="medium")
    ax.legend(fontsize="small", loc="upper right")
    second = directory / "performance_profile.png"
    fig.savefig(second, dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    return [first, second]
