"""rliable statistics: normalised scores, seeded interval estimates, probability of improvement,
performance profiles; and `mvc report` / `mvc plot` with them, at 80 columns."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from bench_records import record
from rliable import metrics
from typer.testing import CliRunner

from mvc_bench import stats, store
from mvc_cli import app

runner = CliRunner()
AGENTS = ("myagents:make_fast_agent_variant", "myagents:make_fast_agent_baseline")


@pytest.fixture
def results(tmp_path: Path) -> Path:
    """Two agents, three seeds; the first is 100 points better on every task and seed."""
    for agent, better in zip(AGENTS, (100.0, 0.0), strict=True):
        for seed in range(3):
            rec = record(agent, seed, better + 10.0 * seed)
            slug = agent.replace(":", "-")
            store.write_json(store.run_dir(tmp_path, "PendulumXi-v0", slug, seed) / "results.json", rec)
    return tmp_path


def test_normalised_scores_put_random_at_0_and_the_reference_at_100():
    refs = stats.references()
    random, reference = refs["random"]["PendulumXi-Harder-v0"], refs["reference"]["PendulumXi-v0"]
    assert stats.normalise(random, "PendulumXi-Harder-v0", "PendulumXi-v0") == 0.0
    assert stats.normalise(reference, "PendulumXi-Harder-v0", "PendulumXi-v0") == pytest.approx(100)
    assert stats.normalise(refs["random"]["HalfCheetahXi-v0"], "HalfCheetahXi-v0") == 0.0
    with pytest.raises(ValueError, match="no random and reference scores for CartPole-v1"):
        stats.normalise(1.0, "CartPole-v1")
    # The best source score of MVC, DDPG and TRPO per env in the paper's Table 3, typed in.
    assert refs["reference"] == {"PendulumXi-v0": -110.9, "ReacherXi-v0": -14.1,
                                 "InvertedPendulumXi-v0": 1000.0,
                                 "InvertedDoublePendulumXi-v0": 9354.3, "HalfCheetahXi-v0": 4273.4}
    assert len(refs["random"]) == 15


def test_probability_of_improvement_is_rliables():
    rng = np.random.default_rng(0)
    for _ in range(20):
        x, y = rng.integers(0, 4, (3, 4)).astype(float), rng.integers(0, 4, (5, 4)).astype(float)
        assert stats.improvement_probability(x, y) == pytest.approx(
            metrics.probability_of_improvement(x, y))


def test_interval_estimates_are_seeded_and_pinned():
    m = np.array([[10.0, 20.0], [30.0, 50.0], [40.0, 45.0], [90.0, 60.0]])
    est = stats.interval_estimates({"a": m}, reps=200, seed=3)["a"]
    assert est["IQM"].point == metrics.aggregate_iqm(m) == 41.25
    assert est["mean"].point == 43.125
    assert (est["IQM"].low, est["IQM"].high) == pytest.approx((22.5, 56.28125))
    assert (est["mean"].low, est["mean"].high) == pytest.approx((27.484375, 56.875))
    assert stats.interval_estimates({"a": m}, reps=200, seed=3)["a"] == est
    assert stats.interval_estimates({"a": m}, reps=200, seed=4)["a"] != est
    single = stats.interval_estimates({"a": m[:1]}, reps=200)["a"]["mean"]
    assert single.point == 15.0 and np.isnan(single.low) and np.isnan(single.high)
    assert str(single) == "15.0 [no CI: 1 run]"
    one = stats.probability_of_improvement(m[:1], m[1:], reps=200)
    assert one.point == 0.0 and stats.verdict(one) == "inconclusive"


def test_probability_of_improvement_and_profiles_are_pinned():
    x = np.array([[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]])
    y = np.array([[2.0, 2.0], [0.0, 7.0], [4.0, 1.0]])
    poi = stats.probability_of_improvement(x, y, reps=200, seed=3)
    assert (poi.point, poi.low, poi.high) == pytest.approx((23 / 36, 10 / 36, 0.9458333333))
    assert stats.verdict(poi) == "inconclusive"
    assert stats.verdict(stats.Interval(0.9, 0.6, 1.0)) == "better"
    assert stats.verdict(stats.Interval(0.1, 0.0, 0.4)) == "worse"
    m = np.array([[10.0, 20.0], [30.0, 50.0], [40.0, 45.0], [90.0, 60.0]])
    profiles, cis = stats.performance_profiles({"a": m}, np.array([0.0, 25.0, 50.0]), reps=200,
                                               seed=3)
    np.testing.assert_array_equal(profiles["a"], [1.0, 0.75, 0.25])
    np.testing.assert_allclose(cis["a"], [[1.0, 0.375, 0.0], [1.0, 1.0, 0.5]])


def test_summary_of_records_normalises_per_task_and_aggregates(results: Path):
    records = store.load_records(results)
    summary = stats.summarize(records, "final", reps=100, seed=0)
    assert summary.normalised
    by = {(r.task, r.agent): r for r in summary.tasks}
    assert sorted({task for task, _ in by}) == ["PendulumXi-v0 → hard", "PendulumXi-v0 → harder"]
    finals = [-500.0 + 100.0 + 10.0 * s for s in range(3)]
    expected = np.mean([stats.normalise(f, "PendulumXi-Hard-v0", "PendulumXi-v0") for f in finals])
    assert by[("PendulumXi-v0 → hard", AGENTS[0])].mean.point == pytest.approx(expected)
    assert [a.agent for a in summary.aggregates] == sorted(AGENTS)
    assert all(a.runs == 3 and len(a.tasks) == 2 for a in summary.aggregates)
    (pair,) = summary.improvements
    assert (pair.x, pair.y) == (AGENTS[1], AGENTS[0])  # sorted: baseline first
    # 3 x 3 runs on 2 tasks: the baseline beats the variant in no pair, except seed 2 vs 0 ties.
    assert stats.verdict(pair.probability) == "worse"
    sources = stats.summarize(records, "final", targets=False, reps=100)
    assert [r.task for r in sources.tasks] == ["PendulumXi-v0", "PendulumXi-v0"]


def test_a_task_without_stated_scores_stays_raw_and_leaves_the_others_normalised(results: Path):
    records = store.load_records(results)
    for rec in records:  # "harder" ran other physics than its id's: no random score for it
        rec["phases"]["harder"]["xi"] = {"mass": {"rod": 3.7}}
    summary = stats.summarize(records, "final", reps=100, seed=0)
    assert not summary.normalised
    by = {(r.task, r.agent): r for r in summary.tasks}
    variant = AGENTS[0]
    hard, harder = by[("PendulumXi-v0 → hard", variant)], by[("PendulumXi-v0 → harder", variant)]
    assert hard.normalised and not harder.normalised
    finals = [-500.0 + 100.0 + 10.0 * s for s in range(3)]
    assert hard.mean.point == pytest.approx(
        np.mean([stats.normalise(f, "PendulumXi-Hard-v0", "PendulumXi-v0") for f in finals]))
    assert harder.mean.point == pytest.approx(np.mean([-700.0 + 100.0 + 10.0 * s for s in range(3)]))
    assert summary.aggregates == []  # one normalised task each: nothing to aggregate
    titles = [title for title, _, _ in __import__("mvc_bench.report").report.stats_sections(
        summary, "transfer")]
    assert titles[:2] == [  # (the aggregate's title is checked below)
        "PendulumXi-v0 → hard: transfer, final return, normalised score (random 0, reference 100);"
        " IQM and mean [95 % CI]",
        "PendulumXi-v0 → harder: transfer, final return, return (not normalised: no stated scores for "
        "this env and physics);"
        " IQM and mean [95 % CI]"]
    for rec in records:  # a second normalised task: each agent is aggregated over the two
        rec["phases"]["hard_again"] = {**rec["phases"]["hard"], "xi": None}
    summary = stats.summarize(records, "final", reps=100, seed=0)
    assert [(a.agent, a.tasks, a.runs) for a in summary.aggregates] == [
        (agent, ["PendulumXi-v0 → hard", "PendulumXi-v0 → hard_again"], 3) for agent in sorted(AGENTS)]
    (variant_all,) = [a for a in summary.aggregates if a.agent == variant]
    assert variant_all.mean.point == pytest.approx(hard.mean.point)  # the same scores twice
    titles = [title for title, _, _ in __import__("mvc_bench.report").report.stats_sections(
        summary, "transfer")]
    assert "All normalised tasks of each agent: transfer, final return, normalised score (random 0, " \
           "reference 100); IQM and mean [95 % CI]" in titles


def test_two_benches_under_one_directory_are_refused_not_mixed(results: Path, tmp_path: Path):
    import shutil

    parent = tmp_path / "benches"
    for name in ("first", "second"):
        shutil.copytree(results, parent / name, ignore=shutil.ignore_patterns("benches"))
    with pytest.raises(ValueError) as caught:
        store.load_records(parent)
    message = str(caught.value)
    assert f"{parent} holds two runs of {AGENTS[1]} on PendulumXi-v0, seed 0 (" in message
    assert str(parent / "first") in message and str(parent / "second") in message
    assert message.endswith("report one bench directory at a time")
    result = runner.invoke(app, ["report", str(parent), "--reps", "10"])
    assert result.exit_code == 2 and "report one bench directory at a time" in result.output
    assert len(store.load_records(parent / "first")) == 6


def test_a_profile_of_one_run_has_no_interval():
    profiles, cis = stats.performance_profiles({"a": np.array([[10.0, 30.0]])},
                                               np.array([0.0, 20.0]), reps=50)
    np.testing.assert_array_equal(profiles["a"], [1.0, 0.5])
    assert cis["a"].shape == (2, 2) and np.isnan(cis["a"]).all()


def _lines(output: str) -> list[str]:
    return output.splitlines()


def test_report_fits_80_columns_and_names_every_agent_whole(results: Path, tmp_path: Path):
    md = tmp_path / "report.md"
    result = runner.invoke(app, ["report", str(results), "--reps", "100", "--out", str(md)],
                           env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    # All but the path written, which stays whole on its line to be pasted, however long.
    assert max(len(line) for line in _lines(result.output) if not line.startswith("wrote ")) <= 80
    assert "…" not in result.output  # rich cuts with an ellipsis: nothing was cut
    for agent in AGENTS:  # each name whole on one line, so the two tell apart
        assert any(agent in line for line in _lines(result.output)), agent
    text = md.read_text()
    assert "## PendulumXi-v0 → hard: transfer, final return, normalised score" in text
    assert "100 resamples, seed 0" in text
    row = next(line for line in text.splitlines() if line.startswith(f"| {AGENTS[1]} | {AGENTS[0]} "))
    assert row.endswith("| X worse |")
    # Seeded: the same command writes the same file.
    again = tmp_path / "again.md"
    runner.invoke(app, ["report", str(results), "--reps", "100", "--out", str(again)])
    assert again.read_text() == text
    bad = runner.invoke(app, ["report", str(results), "--metric", "median"])
    assert bad.exit_code == 2 and "--metric must be one of final, auc, zero_shot" in bad.stderr


def test_plot_draws_interval_estimates_and_performance_profiles(results: Path, tmp_path: Path):
    result = runner.invoke(app, ["plot", str(results), "--out", str(tmp_path / "png"), "--reps",
                                 "50"], env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    names = sorted(p.name for p in (tmp_path / "png").iterdir())
    assert names == ["PendulumXi-v0.png", "interval_estimates.png", "performance_profile.png"]
    for name in names:
        assert (tmp_path / "png" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert re.findall(r"wrote \S+", result.output) == [
        f"wrote {tmp_path / 'png' / n}" for n in ("PendulumXi-v0.png", "interval_estimates.png",
                                                  "performance_profile.png")]
