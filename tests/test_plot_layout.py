"""The layout of `mvc plot`'s rliable figures (mvc_bench.plot.plot_statistics), read off the
figures it saves: interval estimates tall enough for one or two agents with no text on other
text, and a performance profile whose y-axis (a fraction of runs) spans exactly 0 to 1."""

from __future__ import annotations

import itertools
import struct
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import pytest  # noqa: E402
from bench_records import record  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.text import Text  # noqa: E402
from matplotlib.transforms import Bbox  # noqa: E402

from mvc_bench.plot import DPI, plot_statistics  # noqa: E402

AGENTS = ("myagents:make_fast_agent_variant", "myagents:make_fast_agent_baseline", "mvc", "ddpg",
          "myagents:a_much_longer_agent_name")
XLABEL = "normalised final return (random 0, reference 100), 95 % CI"
MIN_HEIGHT_INCHES = 2.0
"""The least height of a saved interval-estimates PNG (rliable's own: 0.5 inch per agent)."""


@pytest.fixture(scope="module")
def saved(tmp_path_factory: pytest.TempPathFactory) -> dict[int, dict[str, tuple[Figure, Path]]]:
    """``{agents: {png name: (figure, path)}}`` of plot_statistics for 1, 2 and 5 agents (three
    seeds each), the figures caught as they are saved."""
    caught: list[tuple[Figure, Path]] = []
    original = Figure.savefig

    def spy(self: Figure, fname: Path, *args, **kwargs):
        caught.append((self, Path(fname)))
        return original(self, fname, *args, **kwargs)

    out: dict[int, dict[str, tuple[Figure, Path]]] = {}
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(Figure, "savefig", spy)
        for n in (1, 2, 5):
            records = [record(agent, seed, 60.0 * i + 10.0 * seed)
                       for i, agent in enumerate(AGENTS[:n]) for seed in range(3)]
            caught.clear()
            paths = plot_statistics(records, tmp_path_factory.mktemp(f"agents{n}"), reps=20)
            assert [p.name for p in paths] == ["interval_estimates.png", "performance_profile.png"]
            out[n] = {path.name: (fig, path) for fig, path in caught}
            assert set(out[n]) == {p.name for p in paths}
    return out


def _png_inches(path: Path) -> tuple[float, float]:
    """A PNG's (width, height) in inches at the figures' DPI, from its IHDR chunk."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", data[16:24])
    return width / DPI, height / DPI


def _draw(fig: Figure):
    """Draw a figure plot_statistics saved and closed (pyplot's close leaves it no Agg canvas);
    return the renderer."""
    canvas = fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
    canvas.draw()
    return canvas.get_renderer()


def _texts(fig: Figure) -> list[tuple[str, Bbox]]:
    """Every visible, non-empty text the figure draws (its own, the titles, the axis labels, the
    tick labels within the view, the legend's) with its box in display pixels, after a draw."""
    renderer = _draw(fig)
    texts: list[Text] = list(fig.texts)
    for label in (getattr(fig, "_suptitle", None), getattr(fig, "_supxlabel", None),
                  getattr(fig, "_supylabel", None)):
        if label is not None:
            texts.append(label)
    for ax in fig.axes:
        texts += [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label]
        for axis, ticklabels in ((ax.xaxis, ax.get_xticklabels()), (ax.yaxis, ax.get_yticklabels())):
            low, high = sorted(axis.get_view_interval())
            texts += [t for t, loc in zip(ticklabels, axis.get_majorticklocs(), strict=True)
                      if low - 1e-9 <= loc <= high + 1e-9]
        if ax.get_legend() is not None:
            texts += ax.get_legend().get_texts()
    unique = {id(t): t for t in texts if t.get_visible() and t.get_text().strip()}
    return [(t.get_text(), t.get_window_extent(renderer)) for t in unique.values()]


def _overlaps(fig: Figure) -> list[tuple[str, str]]:
    """The pairs of the figure's texts whose boxes overlap."""
    return [(a, b) for (a, box_a), (b, box_b) in itertools.combinations(_texts(fig), 2)
            if box_a.overlaps(box_b)]


@pytest.mark.parametrize("agents", [1, 2, 5])
def test_interval_estimates_are_tall_enough_to_read(saved, agents: int):
    fig, path = saved[agents]["interval_estimates.png"]
    width, height = _png_inches(path)
    assert height >= MIN_HEIGHT_INCHES, f"{agents} agent(s): the PNG is {height:.2f} inch tall"
    assert width > height
    assert fig.get_size_inches()[1] >= MIN_HEIGHT_INCHES


def test_interval_estimates_grow_with_the_number_of_agents(saved):
    heights = [_png_inches(saved[n]["interval_estimates.png"][1])[1] for n in (1, 2, 5)]
    assert heights == sorted(heights) and heights[-1] >= heights[0] + 1.5, heights


@pytest.mark.parametrize("agents", [1, 2, 5])
def test_interval_estimates_xlabel_is_below_the_tick_labels_and_no_text_overlaps(saved, agents: int):
    fig, _ = saved[agents]["interval_estimates.png"]
    texts = _texts(fig)
    (xlabel,) = [box for text, box in texts if text == XLABEL]
    ticks = [box for ax in fig.axes for t, box in texts if t in {x.get_text() for x in
                                                               ax.get_xticklabels()}]
    assert ticks, "no x tick labels found"
    for box in ticks:
        assert not xlabel.overlaps(box)
        assert xlabel.y1 < box.y0, "the x-label is not below the tick labels"
    names = [text for text, _ in texts if text in AGENTS]
    assert sorted(names) == sorted(AGENTS[:agents])
    assert _overlaps(fig) == []


@pytest.mark.parametrize("agents", [1, 2, 5])
def test_performance_profile_spans_0_to_1_and_its_legend_is_off_the_curves(saved, agents: int):
    fig, path = saved[agents]["performance_profile.png"]
    (ax,) = fig.axes
    assert ax.get_ylim() == pytest.approx((0.0, 1.0))
    legend = ax.get_legend().get_window_extent(_draw(fig))
    assert not legend.overlaps(ax.get_window_extent()), "the legend covers the curves"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == sorted(AGENTS[:agents])
    assert _overlaps(fig) == []
    assert _png_inches(path)[1] >= 4.0
