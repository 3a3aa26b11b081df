"""An interrupted bench resumes: only the missing phases run, finished files stay untouched."""

from __future__ import annotations

from pathlib import Path

import pytest
import tiny_agents

import mvc_envs
from mvc_bench import run_transfer, store

TASK = mvc_envs.suites.load("table2").task("PendulumXi-v0")
SPEC = "tiny_agents:make_tiny_agent"


def _bench(out: Path):
    return run_transfer(SPEC, TASK, seeds=2, source_steps=100, target_steps=100, eval_every=50,
                        eval_episodes=1, out=out)


def _snapshot(out: Path) -> dict[str, bytes]:
    return {str(p.relative_to(out)): p.read_bytes() for p in out.rglob("*") if p.is_file()}


def test_interrupted_bench_completes_only_the_missing_runs(tmp_path: Path, monkeypatch):
    # Each phase calls learn twice (100 steps, evaluated every 50): seed 0 takes calls 1-6,
    # seed 1's source 7-8, so call 9 is the first fine-tuning chunk of seed 1 on "hard".
    monkeypatch.setitem(tiny_agents.INTERRUPT, "learn_calls", 0)
    monkeypatch.setitem(tiny_agents.INTERRUPT, "stop_at", 9)
    with pytest.raises(KeyboardInterrupt):
        _bench(tmp_path / "a")
    seed_dir = tmp_path / "a" / "PendulumXi-v0" / "tiny_agents-make_tiny_agent"
    finished = sorted(str(p.parent.relative_to(seed_dir)) for p in seed_dir.glob("*/*/metrics.json"))
    assert finished == ["seed_0/hard", "seed_0/harder", "seed_0/source", "seed_1/source"]
    assert not (seed_dir / "seed_1" / "results.json").exists()
    before = _snapshot(tmp_path / "a")

    tiny_agents.INTERRUPT["stop_at"] = None
    resumed = _bench(tmp_path / "a")
    assert resumed.computed == [("PendulumXi-v0", SPEC, 1, "hard"), ("PendulumXi-v0", SPEC, 1, "harder")]
    assert len(resumed.reused) == 4
    after = _snapshot(tmp_path / "a")
    for name, data in before.items():
        if "/seed_0/" in name or "/seed_1/source/" in name:
            assert after[name] == data, name

    again = _bench(tmp_path / "a")
    assert again.computed == [] and len(again.reused) == 6
    assert _snapshot(tmp_path / "a") == after

    # The resumed results equal those of a bench that was never interrupted.
    whole = _bench(tmp_path / "b")
    assert [store.strip_timing(r) for r in resumed.records] == [
        store.strip_timing(r) for r in whole.records
    ]


def test_a_results_directory_refuses_other_settings(tmp_path: Path):
    _bench(tmp_path)
    with pytest.raises(ValueError, match="target_steps 100 != 200"):
        run_transfer(SPEC, TASK, seeds=1, source_steps=100, target_steps=200, eval_every=50,
                     eval_episodes=1, out=tmp_path)


def test_unpacking_a_run_replaces_its_record_but_never_a_finished_phase(tmp_path: Path):
    # A later bench that adds a target computes that phase and rewrites results.json; the
    # driver must take the new record, as the local backend writes it, and keep finished phases.
    run = tmp_path / "run"
    store.write_json(run / "source" / "metrics.json", {"final_return": 1.0})
    store.write_json(run / "results.json", {"phases": ["source"]})
    source = (run / "source" / "metrics.json").read_bytes()
    store.unpack_dir(run, {"source/metrics.json": b"{}", "hard/metrics.json": b"{}\n",
                           "results.json": b'{"phases": ["source", "hard"]}\n'})
    assert (run / "source" / "metrics.json").read_bytes() == source
    assert (run / "hard" / "metrics.json").read_bytes() == b"{}\n"
    assert store.read_json(run / "results.json") == {"phases": ["source", "hard"]}


def test_result_files_respect_the_umask(tmp_path: Path):
    import os

    previous = os.umask(0o022)
    try:
        store.write_json(tmp_path / "a" / "results.json", {"x": 1})
        store.unpack_dir(tmp_path / "b", {"seed_0/source/metrics.json": b"{}"})
        os.umask(0o027)
        store.write_json(tmp_path / "c.json", {"x": 1})
    finally:
        os.umask(previous)
    assert (tmp_path / "a" / "results.json").stat().st_mode & 0o777 == 0o644
    assert (tmp_path / "b" / "seed_0" / "source" / "metrics.json").stat().st_mode & 0o777 == 0o644
    assert (tmp_path / "c.json").stat().st_mode & 0o777 == 0o640
    assert store.read_json(tmp_path / "a" / "results.json") == {"x": 1}
    assert not list(tmp_path.rglob("*.tmp"))


def test_a_bench_under_umask_022_writes_every_result_file_0o644(tmp_path: Path):
    import os

    previous = os.umask(0o022)
    try:
        run_transfer(SPEC, TASK, seeds=1, source_steps=50, target_steps=50, eval_every=50,
                     eval_episodes=1, out=tmp_path, variants=["hard"])
    finally:
        os.umask(previous)
    written = sorted(p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*.json"))
    assert written == ["PendulumXi-v0/tiny_agents-make_tiny_agent/seed_0/hard/metrics.json",
                       "PendulumXi-v0/tiny_agents-make_tiny_agent/seed_0/results.json",
                       "PendulumXi-v0/tiny_agents-make_tiny_agent/seed_0/source/metrics.json",
                       "bench.json"]
    assert {oct(p.stat().st_mode & 0o777) for p in tmp_path.rglob("*.json")} == {"0o644"}


def test_the_record_holds_every_finished_phase_whatever_the_call_named(tmp_path: Path):
    # One call per target into the same directory, then one with both: the record of each run
    # lists every finished phase, so report and plot see them all.
    for variants, phases in ((["harder"], ["source", "harder"]),
                             (["hard"], ["source", "hard", "harder"]),
                             (None, ["source", "hard", "harder"])):
        results = run_transfer(SPEC, TASK, seeds=1, source_steps=100, target_steps=100,
                               eval_every=50, eval_episodes=1, out=tmp_path, variants=variants)
        assert sorted(results.records[0]["phases"]) == sorted(phases)
    assert results.computed == [] and len(results.reused) == 3


def test_a_finished_phase_is_not_reused_for_other_physics(tmp_path: Path):
    _bench(tmp_path)
    heavier = mvc_envs.suites.parse({"name": "heavier", "tasks": {"PendulumXi-v0": {
        "source": {"mass": 1.5}, "targets": {"hard": {"mass": 5.0}}}}})
    with pytest.raises(ValueError, match=r"source was run with xi .*not .*'rod': 1.5"):
        run_transfer(SPEC, heavier.task("PendulumXi-v0"), seeds=2, source_steps=100,
                     target_steps=100, eval_every=50, eval_episodes=1, out=tmp_path)


def test_a_custom_targets_phase_is_recorded_under_its_own_physics(tmp_path: Path):
    heavier = mvc_envs.suites.parse({"name": "heavier", "tasks": {"PendulumXi-v0": {
        "targets": {"hard": {"mass": 5.0}, "harder": {"mass": 2.0, "length": 2.0}}}}})
    record = run_transfer(SPEC, heavier.task("PendulumXi-v0"), seeds=1, source_steps=100,
                          target_steps=100, eval_every=50, eval_episodes=1, out=tmp_path).records[0]
    # "hard" of this suite is not PendulumXi-Hard-v0 (mass 2): it is not recorded as that id,
    # nor normalised by that id's random score; "harder" has Harder's physics and is.
    assert record["phases"]["hard"]["env_id"] == "PendulumXi-v0"
    assert record["phases"]["hard"]["xi"]["mass"] == {"rod": 5.0}
    assert record["phases"]["harder"]["env_id"] == "PendulumXi-Harder-v0"
    from mvc_bench.stats import task_scores

    assert set(task_scores([record])[SPEC]) == {"PendulumXi-v0 → harder"}


def test_a_finished_phase_is_not_reused_for_other_agent_settings_or_another_source(tmp_path):
    _bench(tmp_path / "a")
    with pytest.raises(ValueError, match="was run with agent settings .*'kwargs': {}.*'sigma': 0.5"):
        run_transfer(SPEC, TASK, seeds=2, source_steps=100, target_steps=100, eval_every=50,
                     eval_episodes=1, out=tmp_path / "a", agent_kwargs={"sigma": 0.5})
    run_transfer(SPEC, TASK, seeds=1, source_steps=100, target_steps=100, eval_every=50,
                 eval_episodes=1, out=tmp_path / "b", agent_kwargs=None)
    given = {"seeds": 1, "source_steps": 0, "target_steps": 100, "eval_every": 50,
             "eval_episodes": 1}
    run_transfer(SPEC, TASK, out=tmp_path / "g", source_from=tmp_path / "a", **given)
    with pytest.raises(ValueError, match=r"source was run with source_from .*a/.*not .*b/"):
        run_transfer(SPEC, TASK, out=tmp_path / "g", source_from=tmp_path / "b", **given)


def test_a_bench_with_tuples_in_its_agent_settings_resumes(tmp_path: Path):
    # The record stores JSON, where a tuple is a list: the settings must still compare equal.
    settings = dict(seeds=1, source_steps=100, target_steps=50, eval_every=50, eval_episodes=1,
                    out=tmp_path, variants=["hard"],
                    agent_kwargs={"train_freq": (1, "step"), "learning_starts": 50})
    first = run_transfer("sb3:TD3", TASK, **settings)
    files = _snapshot(tmp_path)
    again = run_transfer("sb3:TD3", TASK, **settings)
    assert again.records == first.records
    assert _snapshot(tmp_path) == files


def test_a_phase_stopped_after_an_evaluation_goes_on_from_it(tmp_path: Path, monkeypatch):
    # Learn call 2 is the source's second chunk (steps 50 -> 100), after the evaluation at 50.
    monkeypatch.setitem(tiny_agents.INTERRUPT, "learn_calls", 0)
    monkeypatch.setitem(tiny_agents.INTERRUPT, "stop_at", 2)
    with pytest.raises(KeyboardInterrupt):
        _bench(tmp_path / "a")
    source = tmp_path / "a" / "PendulumXi-v0" / "tiny_agents-make_tiny_agent" / "seed_0" / "source"
    partial = store.read_json(source / "partial.json")
    assert partial["done"] == 50 and [p["step"] for p in partial["curve"]] == [0, 50]
    assert sorted(p.name for p in source.glob("partial-*")) == ["partial-50"]
    assert not (source / "metrics.json").exists()

    tiny_agents.INTERRUPT["stop_at"] = None
    tiny_agents.INTERRUPT["learn_calls"] = 0
    resumed = _bench(tmp_path / "a")
    # The phase went on from step 50: one learn call for its rest, not two from scratch.
    calls_seed0_source = 1
    assert tiny_agents.INTERRUPT["learn_calls"] == calls_seed0_source + 2 * 2 + 3 * 2
    curve = resumed.record("PendulumXi-v0", SPEC, 0)["phases"]["source"]["curve"]
    assert [p["step"] for p in curve] == [0, 50, 100]
    assert curve[:2] == partial["curve"]  # the evaluations before the stop, as they were
    whole = _bench(tmp_path / "b").record("PendulumXi-v0", SPEC, 0)["phases"]["source"]["curve"]
    assert whole[:2] == curve[:2]
    assert not (source / "partial.json").exists() and not list(source.glob("partial-*"))
