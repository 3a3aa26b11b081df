"""Fig. 3-style curves: one panel per phase (source, then each target), mean ± std over seeds."""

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
        for index, agent in enumerate(agents):
            curves = [rec["phases"][phase]["curve"] for rec in records
                      if rec["agent"]["spec"] == agent and phase in rec["phases"]]
            if not curves:
                continue
            # Seeds share the schedule; cut to the shortest in case a schedule changed.
            length = min(len(c) for c in curves)
            steps = np.array([p["step"] for p in curves[0][:length]])
            values = np.array([[p["mean"] for p in c[:length]] for c in curves])
            mean, std = values.mean(axis=0), values.std(axis=0)
            color = f"C{index}"
            ax.plot(steps, mean, color=color, label=f"{agent} (n={len(curves)})")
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
