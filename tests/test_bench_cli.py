"""`mvc bench`, `mvc plot` and `mvc report`: bad input, the PNG, and the table's numbers."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest
import torch
from typer.testing import CliRunner

from mvc_bench import store
from mvc_bench.report import summarize, summarize_source
from mvc_cli import app

runner = CliRunner()
TINY = "tiny_agents:make_tiny_agent"
SMALL_RUN = ["--env", "PendulumXi-v0", "--source-steps", "100", "--target-steps", "100",
             "--eval-every", "50", "--eval-episodes", "1"]


@pytest.mark.parametrize(("args", "message"), [
    (["--agent", "sb3:TD4"], "unknown agent spec 'sb3:TD4'"),
    (["--agent", "nope"], "unknown agent spec 'nope'; valid forms"),
    (["--agent", "sb3:DQN"], "agent 'sb3:DQN' does not fit PendulumXi-v0"),
    (["--agent", "tiny_agents:make_discrete_agent"], "its action_space is Discrete(3)"),
    (["--agent", TINY, "--suite", "table9"], "unknown suite 'table9'"),
    (["--agent", TINY, "--env", "CartPoleXi-v0"], "suite 'table2' has no task for 'CartPoleXi-v0'"),
    (["--agent", TINY, "--variant", "hardest"], "PendulumXi-v0 has no target 'hardest'"),
    (["--agent", "sb3:PPO"], "n_steps=2048"),
    (["--agent", "sb3:PPO", "--eval-every", "2048", "--source-steps", "2048", "--target-steps",
      "3000"], "the target budget (3000) must be a multiple of it"),
    (["--agent", TINY, "--backend", "spark"], "--backend must be local or ray"),
    (["--agent", TINY, "--target-steps", "0"], "--target-steps must be a positive number, got 0"),
    (["--agent", TINY, "--eval-every", "0"], "--eval-every must be a positive number, got 0"),
    (["--agent", TINY, "--eval-episodes", "0"], "--eval-episodes must be a positive number"),
    (["--agent", TINY, "--source-from", "nowhere"], "--source-from: no checkpoint in nowhere"),
])
def test_bad_input_is_one_clear_line_exit_2_and_nothing_written(tmp_path: Path, args, message):
    out = tmp_path / "results"
    result = runner.invoke(app, ["bench", *SMALL_RUN, *args, "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert result.stderr.count("error:") == 1 and "Traceback" not in result.stderr
    assert message in " ".join(result.stderr.split())
    assert not out.exists()


def _png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


@pytest.fixture(scope="module")
def results_dir(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("bench") / "pendulum"
    result = runner.invoke(app, ["bench", "--agent", TINY, "--seeds", "2", *SMALL_RUN,
                                 "--out", str(out)])
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert "2 runs in" in text and "6 phases computed, 0 reused" in text
    return out


def test_plot_writes_one_panel_per_phase(results_dir: Path, tmp_path: Path):
    result = runner.invoke(app, ["plot", str(results_dir), "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    # Three panels (source, hard, harder) of 450 x 350 pixels each.
    assert _png_size(tmp_path / "PendulumXi-v0.png") == (1350, 350)
    # What each panel draws: the mean and std over both seeds of each evaluation, by hand.
    from mvc_bench.plot import curve_bands
    from mvc_bench.store import load_records

    records = load_records(results_dir)
    for phase in ("source", "hard", "harder"):
        steps, mean, std, n = curve_bands(records, phase)[TINY]
        curves = [store.read_json(results_dir / "PendulumXi-v0" / "tiny_agents-make_tiny_agent"
                                  / f"seed_{seed}" / phase / "metrics.json")["curve"]
                  for seed in (0, 1)]
        values = np.array([[p["mean"] for p in c] for c in curves])
        assert n == 2 and list(steps) == [p["step"] for p in curves[0]]
        np.testing.assert_array_equal(mean, values.mean(axis=0))
        np.testing.assert_array_equal(std, values.std(axis=0))



def test_plot_marks_each_targets_adaptation_as_the_report_computes_it(results_dir: Path,
                                                                      tmp_path: Path):
    from mvc_bench.plot import adaptation_marks
    from mvc_bench.store import load_records

    result = runner.invoke(app, ["plot", str(results_dir), "--out", str(tmp_path),
                                 "--threshold", "0.8"])
    assert result.exit_code == 0, result.output
    records = load_records(results_dir)
    for variant in ("hard", "harder"):
        mark = adaptation_marks(records, variant, 0.8)[TINY]
        cells = _by_hand(results_dir, variant, 0.8)
        sources = [store.read_json(results_dir / "PendulumXi-v0" / "tiny_agents-make_tiny_agent"
                                   / f"seed_{seed}" / "source" / "metrics.json")["curve"][-1]["mean"]
                   for seed in (0, 1)]
        level = float(np.mean(sources))
        assert mark["level"] == pytest.approx(level)
        assert mark["threshold"] == pytest.approx(level - 0.2 * abs(level))
        assert f"{mark['regret']:.1f}" == cells[4].split(" ± ")[0]
        steps = cells[3].split(" ± ")[0]
        assert (mark["steps"] is None) == (steps == "not reached (0/2)")
        if mark["steps"] is not None:
            assert f"{mark['steps']:.0f}" == steps
        assert f"({mark['reached']}/{mark['runs']})" in cells[3]
    assert adaptation_marks(records, "source") == {}
    bad = runner.invoke(app, ["plot", str(results_dir), "--out", str(tmp_path), "--threshold", "0"])
    assert bad.exit_code == 2 and "--threshold must be in (0, 1], got 0.0" in bad.stderr


def _by_hand(results_dir: Path, variant: str, fraction: float) -> list[str]:
    zero, final, auc, steps, regret = [], [], [], [], []
    for seed in (0, 1):
        run = results_dir / "PendulumXi-v0" / "tiny_agents-make_tiny_agent" / f"seed_{seed}"
        source = store.read_json(run / "source" / "metrics.json")["curve"][-1]["mean"]
        curve = store.read_json(run / variant / "metrics.json")["curve"]
        x = np.array([p["step"] for p in curve], dtype=float)
        y = np.array([p["mean"] for p in curve])
        zero.append(y[0])
        final.append(y[-1])
        auc.append(np.trapezoid(y, x) / (x[-1] - x[0]))
        level = source - (1 - fraction) * abs(source)
        steps += [int(x[i]) for i in range(len(y)) if y[i] >= level][:1]
        regret.append(np.trapezoid(source - y, x) / (x[-1] - x[0]))
    cells = [f"{np.mean(v):.1f} ± {np.std(v):.1f}" for v in (zero, final, auc)]
    reached = (f"{np.mean(steps):.0f} ± {np.std(steps):.0f}" if steps else "not reached")
    return cells + [f"{reached} ({len(steps)}/2)", f"{np.mean(regret):.1f} ± {np.std(regret):.1f}"]


def test_report_numbers_equal_those_computed_by_hand(results_dir: Path, tmp_path: Path):
    md = tmp_path / "report.md"
    result = runner.invoke(app, ["report", str(results_dir), "--threshold", "0.8",
                                 "--out", str(md)])
    assert result.exit_code == 0, result.output
    text = md.read_text()
    for variant in ("hard", "harder"):
        section = text.split(f"## PendulumXi-v0 → {variant}\n")[1]
        row = [c.strip() for c in section.splitlines()[3].strip("|").split("|")]
        assert row[0] == TINY and row[1] == "2"
        assert row[3:] == _by_hand(results_dir, variant, 0.8)
    rows = summarize(store.load_records(results_dir), 0.8)
    assert [(r.phase, r.seeds) for r in rows] == [("hard", [0, 1]), ("harder", [0, 1])]
    # The from-scratch table: the source curve's last point and its trapezoidal average.
    section = text.split("## PendulumXi-v0\n")[1]
    row = [c.strip() for c in section.splitlines()[3].strip("|").split("|")]
    finals, aucs = [], []
    for seed in (0, 1):
        run = results_dir / "PendulumXi-v0" / "tiny_agents-make_tiny_agent" / f"seed_{seed}"
        curve = store.read_json(run / "source" / "metrics.json")["curve"]
        x, y = np.array([p["step"] for p in curve], dtype=float), np.array([p["mean"] for p in curve])
        finals.append(y[-1])
        aucs.append(np.trapezoid(y, x) / (x[-1] - x[0]))
    assert row == [TINY, "2", "100", f"{np.mean(finals):.1f} ± {np.std(finals):.1f}",
                   f"{np.mean(aucs):.1f} ± {np.std(aucs):.1f}", ", ".join(f"{v:.1f}" for v in finals)]


@pytest.fixture(scope="module")
def change_dir(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("bench") / "change"
    result = runner.invoke(app, ["bench", "--agent", TINY, "--seeds", "2", *SMALL_RUN,
                                 "--change-at", "150", "--out", str(out)])
    assert result.exit_code == 0, result.output
    return out


def test_change_at_records_the_source_policy_through_the_live_change_and_leaves_the_rest(
        results_dir: Path, change_dir: Path, tmp_path: Path):
    import gymnasium as gym

    from mvc_bench.adaptation import change_within_episode, episode_adaptation
    from mvc_bench.agents import load_agent, parse_agent_spec, policy_of

    spec = parse_agent_spec(TINY)
    for seed in (0, 1):
        run = Path("PendulumXi-v0") / "tiny_agents-make_tiny_agent" / f"seed_{seed}"
        for phase in ("source", "hard", "harder"):
            mine = store.read_json(change_dir / run / phase / "metrics.json")
            theirs = store.read_json(results_dir / run / phase / "metrics.json")
            assert mine["curve"] == theirs["curve"]  # fine-tuning is the bench's without it
        # hard (mass 2) changes live: the source checkpoint's policy through the change.
        within = store.read_json(change_dir / run / "hard" / "metrics.json")["within_episode"]
        env = gym.make("PendulumXi-v0")
        agent = load_agent(spec, str(change_dir / run / "source" / store.CHECKPOINT), env, seed)
        assert within == change_within_episode(policy_of(agent, seed), env, {"mass": 2.0}, 150,
                                               1, seed)
        # harder also changes the length, which the live model cannot take.
        harder = store.read_json(change_dir / run / "harder" / "metrics.json")["within_episode"]
        assert harder == {"change_at": 150, "skipped": "length, mass of PendulumXi-v0 cannot "
                          "change within an episode (the model would be recompiled)"}
    # mvc report: the level and regret over the runs, the recovery over those that recovered.
    md = tmp_path / "report.md"
    assert runner.invoke(app, ["report", str(change_dir), "--out", str(md)]).exit_code == 0
    section = md.read_text().split("## PendulumXi-v0, hard arriving within an episode, after "
                                   "step 150 of the source")[1]
    row = [c.strip() for c in section.splitlines()[4].strip("|").split("|")]
    measured = [episode_adaptation(store.read_json(
        change_dir / "PendulumXi-v0" / "tiny_agents-make_tiny_agent" / f"seed_{seed}" / "hard"
        / "metrics.json")["within_episode"]["rewards"], 150, 0.9, 50) for seed in (0, 1)]
    assert row[:3] == [TINY, "2 of 2", "2/2"]  # one episode per run, each past the change
    assert row[3].startswith(f"{np.mean([m['level'] for m in measured]):.3f} [")
    assert row[5].startswith(f"{np.mean([m['regret'] for m in measured]):.3f} [")
    recovered = [m["recovery_steps"] for m in measured if m["recovery_steps"] is not None]
    assert row[4] == (f"{np.mean(recovered):.0f} ({len(recovered)}/2)" if recovered
                      else "not recovered (0/2)")
    assert "harder arriving within an episode" in md.read_text()
    # mvc plot: a within-episode figure of the one target measured.
    result = runner.invoke(app, ["plot", str(change_dir), "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert _png_size(tmp_path / "PendulumXi-v0-within-episode.png") == (450, 350)
    assert "wrote " + str(tmp_path / "PendulumXi-v0-within-episode.png") in " ".join(
        result.output.split())


@pytest.mark.parametrize(("args", "message"), [
    (["--change-at", "0"], "--change-at must be a positive number, got 0"),
    (["--change-at", "200"], "--change-at 200 leaves no step of PendulumXi-v0's 200-step episodes "
                             "after the change; give 1 .. 199"),
    (["--change-at", "50", "--split", "mass"], "--split has no targets to change to within an "
                                               "episode: it takes no --change-at"),
])
def test_bad_change_at_is_one_clear_line(tmp_path: Path, args, message):
    out = tmp_path / "results"
    result = runner.invoke(app, ["bench", "--agent", TINY, *SMALL_RUN, *args, "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert message in " ".join(result.stderr.split()) and "Traceback" not in result.stderr
    assert not out.exists()


def test_a_default_target_that_cannot_be_written_is_refused_before_any_table(results_dir: Path,
                                                                            tmp_path: Path):
    import shutil

    results = tmp_path / "results"
    shutil.copytree(results_dir, results)
    (results / "report.md").mkdir()  # where the report would go
    result = runner.invoke(app, ["report", str(results)])
    assert result.exit_code == 2, result.output
    assert "RESULTS" in result.stderr and "report.md is a directory, not a file" in " ".join(
        result.stderr.split())
    assert result.stdout == "" and "Traceback" not in result.stderr


def test_a_corrupt_record_is_named_not_a_traceback(results_dir: Path, tmp_path: Path):
    import shutil

    results = tmp_path / "results"
    shutil.copytree(results_dir, results)
    source = next(results.rglob("source"))
    (source / "metrics.json").write_text("{oops")
    (source.parent / "results.json").write_text("{oops")
    for args, name in ((["eval", str(source)], "metrics.json"), (["report", str(results)], "results.json")):
        result = runner.invoke(app, args)
        assert result.exit_code == 2, (args, result.output)
        assert f"{name} is not valid JSON" in " ".join(result.stderr.split()), result.stderr
        assert "Traceback" not in result.stderr


def test_an_out_that_cannot_be_written_is_refused_before_any_work(results_dir: Path,
                                                                  tmp_path: Path):
    a_file = tmp_path / "a_file"
    a_file.write_text("kept")
    for args, message in [
        (["bench", "--agent", TINY, *SMALL_RUN, "--out", str(a_file)], "is a file, not a directory"),
        (["bench", "--agent", TINY, *SMALL_RUN, "--out", str(a_file / "x")], "a_file is a file, so"),
        (["plot", str(results_dir), "--out", str(a_file)], "is a file, not a directory"),
        (["report", str(results_dir), "--out", str(tmp_path)], "is a directory, not a file"),
        (["report", str(results_dir), "--out", str(a_file / "r.md")], "a_file is a file, so"),
    ]:
        result = runner.invoke(app, args)
        assert result.exit_code == 2, (args, result.output)
        assert result.stderr.count("error:") == 1 and "Traceback" not in result.stderr
        assert message in " ".join(result.stderr.split()), (args, result.stderr)
        assert result.stdout == ""  # refused before any table or progress was drawn
    assert a_file.read_text() == "kept"
    # A report into a directory that does not exist yet is made there.
    result = runner.invoke(app, ["report", str(results_dir), "--out", str(tmp_path / "new" / "r.md")])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "new" / "r.md").read_text().startswith("#")


def test_plot_and_report_refuse_a_missing_directory(tmp_path: Path):
    for command in ("plot", "report"):
        result = runner.invoke(app, [command, str(tmp_path / "none")])
        assert result.exit_code == 2 and "no results directory" in result.stderr


def test_agent_config_may_name_other_agents_but_not_misspelt_ones(tmp_path: Path):
    config = tmp_path / "agents.yaml"
    config.write_text("sb3:TD3: {learning_starts: 10}\nsb3:TD4: {learning_starts: 10}\n")
    out = tmp_path / "results"
    result = runner.invoke(app, ["bench", *SMALL_RUN, "--agent", TINY, "--agent-config", str(config),
                                 "--out", str(out)])
    assert result.exit_code == 2 and "unknown agent spec 'sb3:TD4'" in " ".join(result.stderr.split())
    assert not out.exists()
    config.write_text("sb3:TD3: {learning_starts: 10}\n")  # an agent of another bench: allowed
    result = runner.invoke(app, ["bench", *SMALL_RUN, "--agent", TINY, "--agent-config", str(config),
                                 "--out", str(out), "--variant", "hard", "--seeds", "1"])
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert "1 run in" in text and "2 phases computed, 0 reused" in text


MVC_TINY = ("{transition_hidden: [16], reward_hidden: [16], termination_hidden: [16], "
            "value_hidden: [16], planner_starts: 8, model_batch_size: 16, value_batch_size: 16, "
            "buffer_size: 500, value_td: replay, model_train_every: 10, transfer_k: 2")


def _fine_tune_from_a_tiny_mvc_bench(tmp_path: Path, settings: str):
    """Run a tiny MVC bench, then a second one from its sources with ``settings`` (YAML)."""
    first, second = tmp_path / "first", tmp_path / "second"
    config = tmp_path / "agents.yaml"
    config.write_text(f"mvc: {MVC_TINY}}}\n")
    small = [*SMALL_RUN, "--variant", "harder", "--seeds", "1", "--agent", "mvc",
             "--agent-config", str(config)]
    assert runner.invoke(app, ["bench", *small, "--out", str(first)]).exit_code == 0
    config.write_text(f"mvc: {settings}\n")
    result = runner.invoke(app, ["bench", *small, "--source-from", str(first), "--out", str(second)])
    return first, second, result


def test_source_from_fine_tunes_the_given_sources_with_the_specs_planner_settings(tmp_path: Path):
    # Only the fields set explicitly apply: the paper preset's 512-wide networks do not.
    first, second, result = _fine_tune_from_a_tiny_mvc_bench(
        tmp_path, "{preset: paper, planner_starts: 5, transfer_k: 3}")
    assert result.exit_code == 0, result.output
    from mvc_agent import MVC

    run = second / "PendulumXi-v0" / "mvc" / "seed_0"
    record = store.read_json(run / "results.json")
    assert record["phases"]["source"]["steps"] == 0
    assert record["phases"]["source"]["source_from"].startswith(str(first))
    tuned = MVC.load(run / "harder" / "model").agent
    assert (tuned.config.planner_starts, tuned.config.transfer_k, tuned.k) == (5, 3, 3)
    original = MVC.load(first / "PendulumXi-v0" / "mvc" / "seed_0" / "source" / "model").agent
    copied = MVC.load(run / "source" / "model").agent
    for name, value in original.nets.state_dict().items():
        assert torch.equal(value, copied.nets.state_dict()[name]), name
    # The from-scratch table counts only sources trained in the bench.
    assert summarize_source(store.load_records(second)) == []
    assert [r.agent for r in summarize_source(store.load_records(first))] == ["mvc"]


def test_source_from_refuses_settings_a_trained_agent_cannot_take(tmp_path: Path):
    _, _, result = _fine_tune_from_a_tiny_mvc_bench(
        tmp_path, f"{MVC_TINY.replace('value_hidden: [16]', 'value_hidden: [32]')}}}")
    assert result.exit_code == 2 and "Traceback" not in result.stderr
    assert "cannot change value_hidden (agent: [16], asked: [32])" in " ".join(result.stderr.split())


def test_eval_takes_any_bench_checkpoint_by_its_recorded_agent_spec(results_dir: Path,
                                                                      tmp_path: Path):
    import json

    run = results_dir / "PendulumXi-v0" / "tiny_agents-make_tiny_agent" / "seed_1"
    curve = store.read_json(run / "hard" / "metrics.json")["curve"]
    # The bench's last evaluation, repeated: the same spec, env, seed and protocol.
    for path in (run / "hard", run / "hard" / "model"):
        result = runner.invoke(app, ["eval", str(path), "--eval-episodes", "1", "--seed", "1", "--json"])
        assert result.exit_code == 0, result.output
        report = json.loads(result.output)
        assert (report["agent"], report["env_id"]) == (TINY, "PendulumXi-Hard-v0")
        assert report["returns"] == curve[-1]["returns"]
    # The target rule: --variant applies to the env the run started from.
    result = runner.invoke(app, ["eval", str(run / "hard"), "--variant", "harder", "--eval-episodes",
                                 "1", "--json"])
    assert json.loads(result.output)["env_id"] == "PendulumXi-Harder-v0"
    # A model file without its record needs the spec and the env.
    alone = tmp_path / "alone" / "model"
    alone.parent.mkdir()
    alone.write_bytes((run / "hard" / "model").read_bytes())
    result = runner.invoke(app, ["eval", str(alone), "--agent", TINY, "--eval-episodes", "1"])
    assert result.exit_code == 2 and "give its env with --env" in " ".join(result.stderr.split())
    result = runner.invoke(app, ["eval", str(alone), "--agent", TINY, "--env", "PendulumXi-Hard-v0",
                                 "--eval-episodes", "1", "--seed", "1", "--json"])
    assert json.loads(result.output)["returns"] == curve[-1]["returns"]


def test_bench_shows_progress_and_fits_80_columns(tmp_path: Path):
    import re

    out = tmp_path / "results"
    result = runner.invoke(app, ["bench", "--agent", TINY, "--seeds", "1", *SMALL_RUN,
                                 "--variant", "hard", "--out", str(out)], env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert max(len(line) for line in lines) <= 80 and "…" not in result.output
    # The whole bench's bar at its end: steps done of all, rate and ETA, not cut.
    assert any(re.search(r" 200/200 [\d,.]+ steps/s ETA 0:00:00$", line) for line in lines), lines
    text = " ".join(result.output.split())
    assert f"done: PendulumXi-v0 · {TINY} · seed 0: final source" in text
    assert "(computed: source, hard)" in text


def test_progress_lines_keep_counts_rate_and_eta_at_80_columns():
    from rich.console import Console

    from mvc_bench.progress import LiveProgress

    console = Console(width=80, record=True, file=open("/dev/null", "w"))  # noqa: SIM115
    live = LiveProgress(console)
    task = live.add("InvertedDoublePendulumXi-v0 · myagents:make_fast_agent_variant · seed 2 · "
                    "harder (3/3)", total=20000, done=0)
    live.tasks[task].started -= 10.0  # 12000 steps in 10 s
    live.update(task, done=12000, note="learning")
    console.print(live._render())
    lines = console.export_text().splitlines()
    assert max(len(line) for line in lines) <= 80
    assert lines[-1].endswith(" 12000/20000 1,200 steps/s ETA 0:00:07")
    assert "myagents:make_fast_agent_variant" in " ".join(lines)


def test_ctrl_c_says_what_was_kept_and_the_command_that_resumes(tmp_path: Path, monkeypatch):
    import sys

    import tiny_agents

    out = tmp_path / "results"
    args = ["bench", "--agent", TINY, "--seeds", "1", *SMALL_RUN, "--variant", "hard",
            "--out", str(out)]
    monkeypatch.setattr(sys, "argv", ["mvc", *args])
    monkeypatch.setitem(tiny_agents.INTERRUPT, "learn_calls", 0)
    monkeypatch.setitem(tiny_agents.INTERRUPT, "stop_at", 3)  # the first chunk on "hard"
    result = runner.invoke(app, args, env={"COLUMNS": "80"})
    assert result.exit_code == 130, result.output
    assert "Traceback" not in result.stderr
    said = " ".join(result.stderr.split())
    assert f"1 finished phase in {out} kept" in said
    assert "the phase that was running goes on from its last evaluation. Resume with:" in said
    command = "  mvc bench " + " ".join(args[1:])
    assert command in result.stderr.splitlines()  # one line to paste, whatever the width
    monkeypatch.setitem(tiny_agents.INTERRUPT, "stop_at", None)
    resumed = runner.invoke(app, args)
    assert resumed.exit_code == 0 and "1 phase computed, 1 reused" in " ".join(resumed.output.split())


def test_bench_writes_each_phases_evaluations_to_tensorboard(results_dir: Path, scalars):
    pytest.importorskip("tensorboard")

    run = results_dir / "PendulumXi-v0" / "tiny_agents-make_tiny_agent" / "seed_0"
    for phase in ("source", "hard", "harder"):
        curve = store.read_json(run / phase / "metrics.json")["curve"]
        assert scalars(run / phase / "tensorboard") == {
            "eval/mean_return": [(p["step"], pytest.approx(p["mean"])) for p in curve]}
