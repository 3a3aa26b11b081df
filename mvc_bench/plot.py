"""Fig. 3-style curves (one panel per phase: source, then each target; mean ± std over seeds), with
each target's adaptation marked (the source level, the recovery threshold, the mean steps to it
and the regret: ``mvc report``'s numbers), and rliable's interval-estimate and
performance-profile figures of the normalised target scores."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from mvc_bench.store import SOURCE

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


def adaptation_marks(records: list[dict[str, Any]], phase: str, fraction: float = 0.9
                     ) -> dict[str, dict[str, Any]]:
    """What a target's panel marks per agent, from ``mvc report``'s rows (``report.summarize``):
    ``level`` (the mean source score, the level before the change), ``threshold`` (the return
    that counts as recovered, ``adaptation.threshold(level, fraction)``), ``steps`` (the mean
    steps to it over the seeds that reached it, or None), ``reached`` of ``runs``, and
    ``regret`` (the mean shortfall below the source score over the phase)."""
    from mvc_bench.adaptation import threshold
    from mvc_bench.report import summarize

    out = {}
    for row in summarize([r for r in records if phase in r["phases"]], fraction):
        if row.phase == phase:
            level = row.source[0]
            out[row.agent] = {"level": level, "threshold": threshold(level, fraction),
                              "steps": row.steps[0] if row.steps else None,
                              "reached": row.reached, "runs": len(row.seeds), "regret": row.regret[0]}
    return out


def plot_env(records: list[dict[str, Any]], path: Path, fraction: float = 0.9) -> Path:
    """Draw the curves of one env's run records to the PNG ``path``; each target's panel marks
    ``adaptation_marks`` at ``fraction``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    phases = _phases(records)
    fig, axes = _panels(plt, len(phases))
    agents = sorted({rec["agent"]["spec"] for rec in records})
    for ax, phase in zip(axes[0], phases, strict=True):
        bands = curve_bands(records, phase)
        marks = adaptation_marks(records, phase, fraction) if phase != SOURCE else {}
        for index, agent in enumerate(agents):
            if agent not in bands:
                continue
            steps, mean, std, n = bands[agent]
            color = f"C{index}"
            mark = marks.get(agent)
            label = f"{agent} (n={n})"
            if mark is not None:
                label += f", regret {mark['regret']:.1f}, recovered {mark['reached']}/{mark['runs']}"
            ax.plot(steps, mean, color=color, label=label)
            ax.fill_between(steps, mean - std, mean + std, color=color, alpha=0.2)
            if mark is not None:
                _mark_recovery(ax, color, mark["level"], mark["threshold"], mark["steps"])
        ax.set_title(phase if phase == SOURCE else
                     f"{phase} (--: source, ..: {fraction:g} of it, v: steps to it)", fontsize="small")
        ax.set_xlabel("env steps")
        ax.grid(alpha=0.3)
    return _save(plt, fig, axes, "return (deterministic evaluation)", records[0]["env_id"], path)


def _mark_recovery(ax: Any, color: str, level: float, goal: float, at: float | None) -> None:
    """The level before a change (dashed), the recovery threshold (dotted) and, where it was
    reached, the mean step it was reached at (a triangle on the threshold)."""
    ax.axhline(level, color=color, linestyle="--", linewidth=1)
    ax.axhline(goal, color=color, linestyle=":", linewidth=1)
    if at is not None:
        ax.plot([at], [goal], marker="v", color=color, markersize=8, linestyle="none")


def _panels(plt: Any, n: int) -> tuple[Any, Any]:
    """A figure of ``n`` panels side by side, ``PANEL_INCHES`` each."""
    return plt.subplots(1, n, figsize=(PANEL_INCHES[0] * n, PANEL_INCHES[1]), dpi=DPI, squeeze=False)


def _save(plt: Any, fig: Any, axes: Any, ylabel: str, title: str, path: Path) -> Path:
    """Label a row of panels (the y-axis on the first, the legend on the last), save it to the
    PNG ``path`` and close it."""
    axes[0][0].set_ylabel(ylabel)
    axes[0][-1].legend(fontsize="x-small")
    fig.suptitle(title)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def within_episode_bands(records: list[dict[str, Any]], phase: str, fraction: float = 0.9
                         ) -> dict[str, dict[str, Any]]:
    """What a target's panel of the within-episode figure draws per agent: the trailing mean of
    10 rewards per step through the live change (the smoothing ``episode_adaptation`` measures
    on), mean over the runs that met the change (an episode still running at it), and their mean
    level, threshold, recovery (over the runs that recovered) and count."""
    from mvc_bench.adaptation import threshold, trailing_mean
    from mvc_bench.report import within_episode

    out: dict[str, dict[str, Any]] = {}
    for agent in sorted({rec["agent"]["spec"] for rec in records}):
        measured = [(run, within_episode(run, fraction)) for run in (
            rec["phases"][phase].get("within_episode", {}) for rec in records
            if rec["agent"]["spec"] == agent and phase in rec["phases"])]
        runs = [run for run, m in measured if m is not None]
        metrics = [m for _, m in measured if m is not None]
        if not runs:
            continue
        traces = [trailing_mean(run["rewards"]) for run in runs]
        length = min(len(t) for t in traces)
        level = float(np.mean([m["level"] for m in metrics]))
        recovered = [m["recovery_steps"] for m in metrics if m["recovery_steps"] is not None]
        out[agent] = {"steps": np.arange(length), "mean": np.mean([t[:length] for t in traces], axis=0),
                      "change_at": runs[0]["change_at"], "level": level,
                      "threshold": threshold(level, fraction),
                      "recovery": float(np.mean(recovered)) if recovered else None,
                      "recovered": len(recovered), "runs": len(runs)}
    return out


def plot_within_episode(records: list[dict[str, Any]], path: Path, fraction: float = 0.9) -> Path | None:
    """One env's targets arriving within an episode (``mvc bench --change-at``), one panel per
    target, to the PNG ``path``; None where no target was measured so."""
    by_phase = {p: within_episode_bands(records, p, fraction) for p in _phases(records)[1:]}
    phases = [p for p, bands in by_phase.items() if bands]
    if not phases:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = _panels(plt, len(phases))
    agents = sorted({rec["agent"]["spec"] for rec in records})
    for ax, phase in zip(axes[0], phases, strict=True):
        bands = by_phase[phase]
        for index, agent in enumerate(agents):
            if agent not in bands:
                continue
            band, color = bands[agent], f"C{index}"
            ax.plot(band["steps"], band["mean"], color=color,
                    label=f"{agent} (n={band['runs']}), recovered {band['recovered']}/{band['runs']}")
            _mark_recovery(ax, color, band["level"], band["threshold"], None
                           if band["recovery"] is None else band["change_at"] + band["recovery"])
            ax.axvline(band["change_at"], color="black", linewidth=1)
        ax.set_title(f"{phase} from step {bands[next(iter(bands))]['change_at']} (--: before, "
                     f"..: {fraction:g} of it, v: recovered)", fontsize="small")
        ax.set_xlabel("step of the episode")
        ax.grid(alpha=0.3)
    return _save(plt, fig, axes, "reward per step (trailing mean of 10)",
                 f"{records[0]['env_id']}, within an episode", path)


def plot_results(records: list[dict[str, Any]], directory: Path, fraction: float = 0.9) -> list[Path]:
    """One PNG per env, ``<directory>/<env_id>.png``, and ``<env_id>-within-episode.png`` where
    the bench ran with ``--change-at``; return the paths."""
    by_env: dict[str, list[dict[str, Any]]] = {}
    for rec in records:
        by_env.setdefault(rec["env_id"], []).append(rec)
    paths = []
    for env_id, recs in by_env.items():
        paths.append(plot_env(recs, Path(directory) / f"{env_id}.png", fraction))
        within = plot_within_episode(recs, Path(directory) / f"{env_id}-within-episode.png", fraction)
        if within is not None:
            paths.append(within)
    return paths


def _aggregate_matrices(records: list[dict[str, Any]], metric: str) -> dict[str, np.ndarray]:
    """Each agent's normalised ``(runs, tasks)`` matrix over all target tasks it ran."""
    from mvc_bench import stats

    scores = stats.task_scores(records, metric)
    return {agent: stats.score_matrix(tasks, sorted(tasks)) for agent, tasks in sorted(
        scores.items())}


INTERVAL_PANEL_INCHES = 4.0
"""Width of each panel (IQM, mean) of ``interval_estimates.png``."""
INTERVAL_ROW_INCHES = 0.6
"""Height per agent of ``interval_estimates.png``, on top of ``INTERVAL_FRAME_INCHES``."""
INTERVAL_FRAME_INCHES = 1.6
"""Height of the panel titles, the tick labels and the x-label of ``interval_estimates.png``."""
INTERVAL_MIN_INCHES = 2.5
"""The least height of ``interval_estimates.png`` (one agent)."""
PROFILE_INCHES = (7.0, 4.5)
"""The axes and labels of ``performance_profile.png``; its legend, right of the axes, widens it."""
LEGEND_ROW_INCHES = 0.25
"""Height per legend entry: a profile of many agents grows taller than ``PROFILE_INCHES``."""


def interval_figure_height(agents: int) -> float:
    """The height in inches of ``interval_estimates.png`` for ``agents`` rows."""
    return max(INTERVAL_MIN_INCHES, INTERVAL_FRAME_INCHES + INTERVAL_ROW_INCHES * agents)


def _text_width(texts: list[Any], fig: Any) -> float:
    """The widest of ``texts`` in inches (0 without any)."""
    renderer = fig.canvas.get_renderer()
    return max((t.get_window_extent(renderer).width for t in texts if t.get_text()),
               default=0.0) / fig.dpi


def _interval_figure(points: dict[str, np.ndarray], intervals: dict[str, np.ndarray],
                     xlabel: str) -> Any:
    """rliable's interval estimates (IQM and mean), one row per agent in the order given, top
    down; laid out by matplotlib's constrained layout so that nothing overlaps or is cut off.

    rliable makes the figure ``row_height`` per agent tall, with no room for the titles and tick
    labels (at 0.5, one agent got half an inch), and puts the x-label a fixed fraction of that
    height below it, onto the tick labels; here the height has a frame and a minimum, the x-label
    is the figure's ``supxlabel`` (placed below the tick labels by the layout), and the figure is
    widened by the agents' names so that the panels keep ``INTERVAL_PANEL_INCHES`` each."""
    from rliable import plot_utils

    agents = list(points)
    height = interval_figure_height(len(agents))
    fig, axes = plot_utils.plot_interval_estimates(
        points, intervals, metric_names=["IQM", "mean"], algorithms=agents, xlabel=xlabel,
        subfigure_width=INTERVAL_PANEL_INCHES, row_height=height / len(agents))
    for text in list(fig.texts):  # rliable's x-label, at a fixed fraction of the height
        text.remove()
    for ax in axes:
        ax.invert_yaxis()  # the first agent on top, as the profile's legend lists them
    label = fig.supxlabel(xlabel, fontsize="xx-large")
    fig.set_dpi(DPI)
    names = _text_width(axes[0].get_yticklabels(), fig)
    fig.set_size_inches(len(axes) * INTERVAL_PANEL_INCHES + names + 0.5, height)
    fig.set_layout_engine("constrained", w_pad=0.1, h_pad=0.1, wspace=0.05)
    fig.draw_without_rendering()
    label.set_x((axes[0].get_position().x0 + axes[-1].get_position().x1) / 2)  # under the panels
    return fig


def _profile_figure(profiles: dict[str, np.ndarray], cis: dict[str, np.ndarray], taus: np.ndarray,
                    xlabel: str) -> Any:
    """rliable's performance profiles, the y-axis (a fraction of runs) from 0 to 1 and the x-axis
    over ``taus``, the legend right of the axes (off the curves)."""
    import matplotlib.pyplot as plt
    from rliable import plot_utils

    height = max(PROFILE_INCHES[1], 1.5 + LEGEND_ROW_INCHES * len(profiles))
    fig, ax = plt.subplots(figsize=(PROFILE_INCHES[0], height), dpi=DPI, layout="constrained")
    plot_utils.plot_performance_profiles(
        profiles, taus, performance_profile_cis=cis, ax=ax,
        xlabel=xlabel, ylabel=r"fraction of runs with score $> \tau$",
        labelsize="medium", ticklabelsize="medium")
    ax.set_ylim(0.0, 1.0)
    ax.set_xlim(taus[0], taus[-1])
    for artist in [*ax.lines, *ax.collections]:  # a profile at 0 or 1 drawn whole on the limit
        artist.set_clip_on(False)
    legend = ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.02, 1.0),
                       borderaxespad=0.0)
    fig.set_size_inches(PROFILE_INCHES[0] + _text_width(legend.get_texts(), fig) + 0.6, height)
    return fig


def plot_statistics(records: list[dict[str, Any]], directory: Path, metric: str = "final",
                    reps: int = 2000, seed: int = 0) -> list[Path]:
    """rliable's two figures of the normalised target scores, over all targets of each agent:
    ``interval_estimates.png`` (IQM and mean with 95 % bootstrap intervals) and
    ``performance_profile.png`` (fraction of runs above each score, with intervals). Nothing
    when no target has stated random and reference scores."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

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
    fig = _interval_figure(points, intervals,
                           f"normalised {what} (random 0, reference 100), 95 % CI")
    first = directory / "interval_estimates.png"
    fig.savefig(first, dpi=DPI, bbox_inches="tight")
    plt.close(fig)

    values = np.concatenate([m.ravel() for m in matrices.values()])
    taus = np.linspace(min(0.0, values.min()), max(100.0, values.max()), 101)
    profiles, cis = stats.performance_profiles(matrices, taus, reps, seed)
    fig = _profile_figure(profiles, cis, taus, rf"normalised {what} ($\tau$)")
    second = directory / "performance_profile.png"
    fig.savefig(second, dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    return [first, second]


def _axis_label(split: Any, key: str) -> str:
    axis = split.space.axes[key]
    return f"{key} (x default)" if axis.relative else key


def _position(values: list[float], value: float, log: bool) -> float:
    """Where ``value`` falls among a grid's sorted ``values``, in cell units (index space)."""
    xs = np.log(values) if log else np.asarray(values)
    v = math.log(value) if log else value
    return float(np.interp(v, xs, np.arange(len(values)), left=-0.5, right=len(values) - 0.5))


def plot_sweep(data: dict[str, Any], split: Any, path: Path) -> list[Path]:
    """A sweep's picture: over two axes, a heatmap of the test contexts' mean returns (cells
    without a context left blank) with the training range outlined (a marker where training
    was at one point, the default physics); over one axis, the mean return with its episodes'
    standard deviation and the training range shaded. Other sweeps get no picture ([])."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    test = [c for c in data["contexts"] if c["set"] == "test"]
    moved = [k for k in data["axes"] if len({c["context"][k] for c in test}) > 1]
    if len(moved) not in (1, 2):
        return []
    box = split.training_box()
    where = "--grid" if split.file == "--grid" else f"{split.file}:{split.name}"
    title = (f"{data['env_id']}: {where} ({split.id}), "
             f"{data['episodes']} episodes per context")
    policy = data["policy"]
    subtitle = f"{policy.get('agent')} {Path(str(policy.get('path'))).name}"
    if len(moved) == 1:
        key = moved[0]
        rows = sorted((c["context"][key], np.mean(c["returns"]), np.std(c["returns"])) for c in test)
        x, mean, std = (np.array(v) for v in zip(*rows, strict=True))
        fig, ax = plt.subplots(figsize=(6.5, 4.0), dpi=DPI)
        ax.plot(x, mean, marker="o", color="C0")
        ax.fill_between(x, mean - std, mean + std, color="C0", alpha=0.2)
        low, high = box.get(key, (split.space.default_of(key), split.space.default_of(key)))
        if low < high:
            ax.axvspan(low, high, color="C1", alpha=0.15, label="training range")
        else:  # training at one point: the default physics
            ax.axvline(low, color="C1", linestyle="--", label="training physics")
        if split.space.axes[key].log:
            ax.set_xscale("log")
        ax.set_xlabel(_axis_label(split, key))
        ax.set_ylabel("mean return")
        ax.legend(fontsize="small")
        ax.grid(alpha=0.3)
    else:
        kx, ky = moved
        xs = sorted({c["context"][kx] for c in test})
        ys = sorted({c["context"][ky] for c in test})
        grid = np.full((len(ys), len(xs)), np.nan)
        for c in test:
            grid[ys.index(c["context"][ky]), xs.index(c["context"][kx])] = np.mean(c["returns"])
        fig, ax = plt.subplots(figsize=(7.0, 5.6), dpi=DPI)
        image = ax.imshow(grid, origin="lower", cmap="viridis", aspect="auto")
        fig.colorbar(image, ax=ax, label="mean return")
        for (i, j), value in np.ndenumerate(grid):
            if not np.isnan(value):
                ax.text(j, i, f"{value:.0f}", ha="center", va="center", fontsize=6,
                        color="white" if value < np.nanmean(grid) else "black")
        ax.set_xticks(range(len(xs)), [f"{v:.3g}" for v in xs], rotation=45, fontsize=7)
        ax.set_yticks(range(len(ys)), [f"{v:.3g}" for v in ys], fontsize=7)
        ax.set_xlabel(_axis_label(split, kx))
        ax.set_ylabel(_axis_label(split, ky))
        lx = [_position(xs, v, split.space.axes[kx].log) for v in box.get(kx, (None, None))
              if v is not None]
        ly = [_position(ys, v, split.space.axes[ky].log) for v in box.get(ky, (None, None))
              if v is not None]
        if len(lx) == 2 and len(ly) == 2:
            ax.add_patch(Rectangle((lx[0], ly[0]), lx[1] - lx[0], ly[1] - ly[0], fill=False,
                                   edgecolor="red", linewidth=2))
            subtitle += "; red box: the training range"
        else:
            # Training at one point: where the defaults fall on the grid.
            px = _position(xs, box.get(kx, (split.space.default_of(kx),))[0], split.space.axes[kx].log)
            py = _position(ys, box.get(ky, (split.space.default_of(ky),))[0], split.space.axes[ky].log)
            ax.plot([px], [py], marker="*", markersize=26, markerfacecolor="none",
                    markeredgecolor="red", markeredgewidth=1.5, linestyle="none")
            subtitle += "; red star: the training physics"
    ax.set_title(f"{title}\n{subtitle}", fontsize=9)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return [path]
