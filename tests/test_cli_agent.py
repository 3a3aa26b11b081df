"""`mvc train | transfer | eval | demo` end to end, and every user mistake as exit code 2."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch
from typer.testing import CliRunner

from mvc_agent.checkpoint import read_manifest
from mvc_cli import app

runner = CliRunner()
torch.set_num_threads(1)
ENV = {"COLUMNS": "200", "OMP_NUM_THREADS": "1"}

def mvc(*args):
    return runner.invoke(app, [str(a) for a in args], env=ENV)


@pytest.fixture(scope="module")
def source(tmp_path_factory, tiny) -> Path:
    out = tmp_path_factory.mktemp("runs") / "source"
    result = mvc("train", "--env", "PendulumXi-v0", "--steps", 220, "--seed", 1, "--config", tiny,
                 "--out", out, "--eval-every", 200, "--eval-episodes", 1, "--save-buffer")
    assert result.exit_code == 0, result.output
    return out


def test_train_writes_a_checkpoint_with_metrics(source):
    manifest = read_manifest(source)
    assert manifest["env_id"] == "PendulumXi-v0" and manifest["counters"]["steps"] == 220
    assert manifest["has_replay"] and manifest["config"]["planner_starts"] == 8
    lines = (source / "metrics.csv").read_text().splitlines()
    kinds = [line.split(",")[0] + ":" + line.split(",")[2] for line in lines[1:]]
    assert kinds == ["eval:0", "episode:200", "eval:200", "eval:220"]


def test_train_progress_keeps_steps_rate_and_eta_at_80_columns(tiny, tmp_path):
    import re

    result = runner.invoke(app, ["train", "--env", "PendulumXi-v0", "--steps", 30, "--config", str(tiny),
                                 "--out", str(tmp_path / "run"), "--eval-every", -1,
                                 "--eval-episodes", 1], env={**ENV, "COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert max(len(line) for line in lines) <= 80 and "…" not in result.output
    assert any(re.search(r" 30/30 [\d,.]+ steps/s ETA 0:00:00$", line) for line in lines), lines
    assert any(line.startswith("train PendulumXi-v0  return last") for line in lines), lines


def test_transfer_to_a_variant_then_eval_as_json(source, tmp_path):
    out = tmp_path / "harder"
    result = mvc("transfer", source, "--variant", "harder", "--steps", 50, "--out", out,
                 "--eval-every", 25, "--eval-episodes", 1)
    assert result.exit_code == 0, result.output
    manifest = read_manifest(out)
    assert manifest["env_id"] == "PendulumXi-Harder-v0"
    assert manifest["source_env_id"] == "PendulumXi-v0"
    assert manifest["counters"] == {"phase": "transfer", "steps": 50, "total_steps": 270,
                                    "episodes": 0}
    assert manifest["xi"]["length"] == {"rod": 2.0}
    lines = (out / "metrics.csv").read_text().splitlines()[1:]
    assert [line.split(",")[2] for line in lines] == ["0", "25", "50"]  # zero-shot included

    result = mvc("eval", out, "--eval-episodes", 2, "--json")
    assert result.exit_code == 0, result.output
    report = json.loads(result.output)
    assert report["env_id"] == "PendulumXi-Harder-v0" and len(report["returns"]) == 2
    assert report["mean"] == pytest.approx(sum(report["returns"]) / 2)
    # The same protocol as learn's evaluations: the run's seed and one episode give the return
    # the run recorded after its last step.
    result = mvc("eval", out, "--eval-episodes", 1, "--seed", 1, "--json")
    last = float(lines[-1].split(",")[7])
    assert json.loads(result.output)["returns"] == [pytest.approx(last, rel=1e-12)]
    # The variant is relative to the env the run started from.
    result = mvc("eval", out, "--variant", "hard", "--eval-episodes", 1, "--json")
    assert json.loads(result.output)["env_id"] == "PendulumXi-Hard-v0"


@pytest.mark.parametrize("keep", [False, True], ids=["empty", "kept"])
def test_transfer_keeps_the_source_buffer_only_with_keep_buffer(source, tmp_path, keep):
    from mvc_agent import MVC

    out = tmp_path / "hard"
    result = mvc("transfer", source, "--variant", "hard", "--steps", 30, "--out", out,
                 "--eval-every", -1, "--eval-episodes", 1, "--save-buffer",
                 *(["--keep-buffer"] if keep else []))
    assert result.exit_code == 0, result.output
    assert len(MVC.load(out).agent.replay) == (220 + 30 if keep else 30)


def test_keep_buffer_from_a_checkpoint_saved_without_one_is_refused(tiny, tmp_path):
    result = mvc("train", "--env", "PendulumXi-v0", "--steps", 10, "--config", tiny, "--out",
                 tmp_path / "bare", "--eval-every", -1, "--eval-episodes", 1)
    assert result.exit_code == 0, result.output
    result = mvc("transfer", tmp_path / "bare", "--variant", "hard", "--steps", 10, "--out",
                 tmp_path / "t", "--keep-buffer")
    assert result.exit_code == 2 and "saved without its replay buffer" in result.output
    assert "Traceback" not in result.output and not (tmp_path / "t").exists()


def test_transfer_by_env_id_and_xi(source, tmp_path):
    result = mvc("transfer", source, "--env", "PendulumXi-v0", "--xi", "mass=1.5", "--steps", 10,
                 "--out", tmp_path / "xi", "--eval-every", -1, "--eval-episodes", 1)
    assert result.exit_code == 0, result.output
    assert read_manifest(tmp_path / "xi")["xi"]["mass"] == {"rod": 1.5}


def test_demo_prints_what_the_library_pipeline_measures(tmp_path, tiny):
    from mvc_agent.demo import run_demo

    result = mvc("demo", "--steps", 40, "--target-steps", 20, "--eval-episodes", 1,
                 "--config", tiny, "--out", tmp_path / "cli")
    assert result.exit_code == 0, result.output
    assert read_manifest(tmp_path / "cli" / "transfer")["env_id"] == "PendulumXi-Harder-v0"
    demo = run_demo(tmp_path / "lib", steps=40, transfer_steps=20, episodes=1, config=str(tiny))
    assert read_manifest(demo.target_dir)["counters"]["steps"] == 20
    lines = result.output.splitlines()
    for name, env_id, steps, value in demo.rows():
        row = next(line for line in lines if f" {name} " in line)
        assert [c.strip() for c in row.split("│")[1:5]] == [name, env_id, str(steps), f"{value:.1f}"]
    # And each number is the evaluation its run recorded: the source's at steps 0 and 40 on
    # the source env, the target's at steps 0 (zero-shot) and 20 on the Harder variant.
    recorded = []
    for phase, env_id, last in (("source", "PendulumXi-v0", "40"),
                                ("transfer", "PendulumXi-Harder-v0", "20")):
        rows = [line.split(",") for line in (tmp_path / "cli" / phase / "metrics.csv")
                .read_text().splitlines()[1:] if line.startswith("eval,")]
        assert [(r[2], r[9]) for r in rows] == [("0", env_id), (last, env_id)]
        recorded += [float(r[7]) for r in rows]
    assert [f"{v:.1f}" for v in recorded] == [f"{row[3]:.1f}" for row in demo.rows()]


def test_help_shows_every_option_with_its_whole_text_and_default_at_80_columns():
    import re

    import click
    import typer.main

    group = typer.main.get_command(app)
    for name, command in group.commands.items():
        raw = runner.invoke(app, [name, "--help"], env={**ENV, "COLUMNS": "80"}).output
        assert max(len(line) for line in raw.splitlines()) <= 80, name
        assert "…" not in raw, name  # nothing cut
        text = _help(name)
        for param in command.params:
            if not isinstance(param, click.Option) or param.hidden:
                continue
            option = max(param.opts, key=len)
            assert option in text, (name, option)
            assert " ".join(param.help.split()) in text, (name, option)  # the whole help text
            if param.default not in (None, False, []) and param.show_default is not False:
                assert f"[default: {param.default}]" in text, (name, option, param.default)
            # The help column is wide enough to read: its first line holds 28 characters or more.
            line = next(line for line in raw.splitlines() if re.search(rf"\s{option}\s", line))
            first = line.split(param.help.split()[0], 1)
            assert len(first) == 2, (name, option, line)
            shown = (param.help.split()[0] + first[1]).rstrip("│ ")
            assert len(shown) >= min(28, len(param.help)), (name, option, line)


def bad_inputs(source, tiny, tmp_path):
    garbage = tmp_path / "garbage"
    garbage.mkdir()
    (garbage / "checkpoint.json").write_text("{oops")
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    a_file = tmp_path / "a_file"
    a_file.write_text("kept")
    numbered = tmp_path / "numbered.yaml"
    numbered.write_text("3: foo\ntrue: 1\n")
    train = ["train", "--env", "PendulumXi-v0", "--steps", 5, "--config", tiny]
    resume = ["train", "--env", "PendulumXi-v0", "--steps", 300, "--out", source, "--resume"]
    return [
        ([*train, "--out", a_file / "run"], "a_file is a file, so"),
        ([*train, "--xi", "render_mode=1", "--out", tmp_path / "n"],
         "unknown physics parameter 'render_mode'"),
        ([*resume, "--xi", "mass=3"], "runs with other physics: mass.rod is 1, not 3"),
        ([*resume, "--variant", "harder"], "runs on PendulumXi-v0, not on PendulumXi-Harder-v0"),
        ([*resume, "--seed", 7], "runs with seed 1, not 7; drop --seed"),
        ([*resume, "--config", "pendulum"], "runs with another config: transition_hidden is [16]"),
        (["demo", "--out", a_file / "demo", "--steps", 6000], "a_file is a file, so"),
        (["train", "--env", "Nope-v0", "--steps", 5, "--out", tmp_path / "a"],
         "unknown env id 'Nope-v0' (`mvc envs` lists the Xi ids"),
        (["train", "--env", "Pendulumxi-v0", "--steps", 5, "--out", tmp_path / "a"],
         "unknown env id 'Pendulumxi-v0'; did you mean PendulumXi-v0"),
        ([*train, "--variant", "hardest", "--out", tmp_path / "b"],
         "PendulumXi-v0 has no variant 'hardest'; valid: hard, harder"),
        ([*train, "--xi", "mass", "--out", tmp_path / "c"], "bad xi assignment"),
        ([*train, "--xi", "mass=-1", "--out", tmp_path / "d"], "mass must be > 0 (kg), got -1.0"),
        (["train", "--env", "PendulumXi-v0", "--steps", 0, "--out", tmp_path / "e"],
         "--steps must be a positive number, got 0"),
        ([*train, "--config", "nope", "--out", tmp_path / "f"], "unknown config preset"),
        ([*train, "--out", source], "already holds a run"),
        ([*train, "--out", tmp_path / "g", "--resume"], "no checkpoint to resume"),
        (["transfer", tmp_path / "missing", "--variant", "hard", "--steps", 5, "--out",
          tmp_path / "h"], "does not exist"),
        (["transfer", garbage, "--variant", "hard", "--steps", 5, "--out", tmp_path / "i"],
         "corrupt"),
        (["transfer", foreign, "--variant", "hard", "--steps", 5, "--out", tmp_path / "j"],
         "not an MVC checkpoint"),
        (["transfer", source, "--env", "InvertedPendulumXi-v0", "--steps", 5, "--out", tmp_path / "k"],
         "observations of shape"),
        (["transfer", source, "--steps", 5, "--out", tmp_path / "l"], "give the target"),
        (["transfer", source, "--variant", "hard", "--steps", -3, "--out", tmp_path / "m"],
         "--steps must be a positive number, got -3"),
        (["eval", source, "--env", "InvertedPendulumXi-v0"], "observations of shape"),
        (["eval", foreign], "not an MVC checkpoint"),
        (["eval", source, "--eval-episodes", 0], "--eval-episodes must be a positive number, got 0"),
        (["train", "--env", "PendulumXi-v0", "--steps", 5, "--out", tmp_path / "n", "--update-threads", 3],
         "--update-threads must be 1 or 2, got 3"),
        (["demo", "--steps", 5, "--config", tiny, "--update-threads", 0],
         "--update-threads must be 1 or 2, got 0"),
        (["transfer", source, "--variant", "hard", "--steps", 5, "--out", tmp_path / "o",
          "--seed", -1], "Invalid value for '--seed'"),
        (["eval", source, "--seed", -1], "Invalid value for '--seed'"),
        (["demo", "--steps", 5, "--config", tiny, "--seed", -1], "Invalid value for '--seed'"),
        (["train", "--env", "PendulumXi-v0", "--steps", 5, "--out", tmp_path / "p", "--config", numbered],
         "unknown config field(s) 3, True"),
        (["train", "--env", "PendulumXi-v0", "--steps", 5, "--out", tmp_path / "q", "--config", tmp_path],
         "is a directory"),
    ]


def test_every_bad_input_is_one_red_line_and_exit_code_2(source, tiny, tmp_path):
    for args, message in bad_inputs(source, tiny, tmp_path):
        result = mvc(*args)
        assert result.exit_code == 2, (args, result.output)
        assert "Traceback" not in result.output, args
        assert message in result.output.replace("\n", " "), (args, result.output)
    assert read_manifest(source)["counters"]["steps"] == 220  # nothing was replaced
    assert (tmp_path / "a_file").read_text() == "kept"


def test_resume_goes_on_with_the_runs_own_seed_config_and_target(source, tiny, tmp_path):
    # The command that printed "Resume with" names them all again: the same ones are taken.
    out = tmp_path / "target"
    result = mvc("transfer", source, "--variant", "harder", "--steps", 3, "--out", out,
                 "--eval-every", 0, "--eval-episodes", 1)
    assert result.exit_code == 0, result.output
    refused = mvc("transfer", source, "--variant", "hard", "--steps", 5, "--out", out, "--resume")
    assert refused.exit_code == 2
    assert "runs on PendulumXi-Harder-v0, not on PendulumXi-Hard-v0" in " ".join(refused.output.split())
    result = mvc("transfer", source, "--variant", "harder", "--steps", 5, "--out", out, "--resume",
                 "--seed", 1, "--eval-every", 0, "--eval-episodes", 1)
    assert result.exit_code == 0, result.output
    manifest = read_manifest(out)
    assert manifest["env_id"] == "PendulumXi-Harder-v0" and manifest["counters"]["steps"] == 5
    # --eval-every 0: the zero-shot evaluation and one at the end of each call, no others.
    rows = [line.split(",") for line in (out / "metrics.csv").read_text().splitlines()[1:]]
    assert [int(r[2]) for r in rows if r[0] == "eval"] == [0, 3, 5]
    train = ["train", "--env", "PendulumXi-v0", "--config", tiny, "--seed", 4, "--out", tmp_path / "run",
             "--eval-every", 0, "--eval-episodes", 1]
    assert mvc(*train, "--steps", 3).exit_code == 0
    result = mvc(*train, "--steps", 4, "--resume")
    assert result.exit_code == 0, result.output
    assert read_manifest(tmp_path / "run")["counters"]["steps"] == 4
    # Saved without --save-buffer: it goes on, and says it will not repeat an uninterrupted run.
    assert "saved without its replay buffer" in " ".join(result.output.split())


def test_ctrl_c_saves_at_an_episode_end_and_resume_goes_on(tmp_path, tiny):
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "mvc_cli", "train", "--env", "PendulumXi-v0", "--steps", "100000",
           "--config", str(tiny), "--out", str(out), "--eval-every", "-1", "--eval-episodes", "1"]
    env = dict(os.environ, **{**ENV, "COLUMNS": "80"})
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env, cwd=Path(__file__).parents[1])
    assert "Ctrl-C" in proc.stdout.readline()  # the loop is about to start
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "Resume with:" in stderr
    # The command to paste is one line, not wrapped at 80 columns into two broken ones.
    assert "  mvc " + " ".join(["train", *cmd[4:], "--resume"]) in stderr.splitlines()
    manifest = read_manifest(out)
    steps = manifest["counters"]["steps"]
    assert manifest["has_replay"]  # needed to resume exactly
    assert steps > 0 and steps % 200 == 0  # the episode in progress was finished first
    result = mvc("train", "--env", "PendulumXi-v0", "--steps", steps + 30, "--config", tiny, "--out", out,
                 "--resume", "--eval-every", "-1", "--eval-episodes", "1")
    assert result.exit_code == 0, result.output
    assert read_manifest(out)["counters"]["steps"] == steps + 30


def test_ctrl_c_in_the_demo_saves_nothing_of_the_unfinished_phase(tmp_path, tiny):
    out = tmp_path / "demo"
    cmd = [sys.executable, "-m", "mvc_cli", "demo", "--steps", "100000", "--config", str(tiny),
           "--out", str(out), "--eval-episodes", "1", "--update-threads", "1"]
    env = dict(os.environ, **{**ENV, "COLUMNS": "80"})
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env, cwd=Path(__file__).parents[1])
    assert "Ctrl-C" in proc.stdout.readline()  # the source's loop is about to start
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "interrupted: the unfinished phase was not saved" in " ".join(stderr.split())
    assert "Traceback" not in stderr
    assert not (out / "source").exists() and not (out / "transfer").exists()


class _SettingsApplied(Exception):
    pass


def test_every_command_applies_the_run_settings_before_a_network_runs(source, tiny, tmp_path,
                                                                       monkeypatch):
    import mvc_bench.runtime

    seen = []

    def record(threads=1):
        seen.append(threads)
        raise _SettingsApplied

    monkeypatch.setattr(mvc_bench.runtime, "apply_run_settings", record)
    commands = [
        ["train", "--env", "PendulumXi-v0", "--steps", 5, "--out", tmp_path / "a", "--threads", 2],
        ["transfer", source, "--variant", "hard", "--steps", 5, "--out", tmp_path / "b",
         "--threads", 2],
        ["eval", source, "--threads", 2],
        ["demo", "--steps", 5, "--config", tiny, "--out", tmp_path / "c", "--threads", 2],
        ["bench", "--agent", "sb3:TD3", "--env", "PendulumXi-v0", "--out", tmp_path / "d",
         "--threads", 2],
    ]
    for args in commands:
        result = mvc(*args)
        assert isinstance(result.exception, _SettingsApplied), (args, result.output)
    assert seen == [2] * len(commands)


def test_each_bench_phase_applies_the_run_settings_itself(monkeypatch, tmp_path):
    """The Ray backend runs `execute_run` on its workers: the settings travel with the run."""
    import mvc_bench.runtime
    import mvc_envs
    from mvc_bench import parse_agent_spec
    from mvc_bench.protocol import ProtocolConfig, execute_run, plan_runs

    seen = []

    def record(threads=1):
        seen.append(threads)
        raise _SettingsApplied

    monkeypatch.setattr(mvc_bench.runtime, "apply_run_settings", record)
    task = mvc_envs.suites.load("table2").task("PendulumXi-v0")
    config = ProtocolConfig(source_steps=10, target_steps=10, eval_every=10, eval_episodes=1,
                            torch_threads=3)
    run = plan_runs([task], [parse_agent_spec("sb3:TD3")], [0], config)[0]
    with pytest.raises(_SettingsApplied):
        execute_run(run, tmp_path / "run")
    assert seen == [3]


def _help(*command: str, columns: int = 80) -> str:
    """A command's --help as rendered at ``columns``, box drawing removed, whitespace collapsed."""
    import re

    result = runner.invoke(app, [*command, "--help"], env={**ENV, "COLUMNS": str(columns)})
    assert result.exit_code == 0, result.output
    return " ".join(re.sub("[│╭╮╰╯─]", " ", result.output).split())


def test_target_env_rule():
    from mvc_cli.common import target_env_id

    trained = {"env_id": "PendulumXi-v0"}
    tuned = {"env_id": "PendulumXi-Harder-v0", "source_env_id": "PendulumXi-v0"}
    assert target_env_id(tuned, "ReacherXi-v0", "hard", ["mass=2"]) == "ReacherXi-v0"
    assert target_env_id(tuned, None, "hard", None) == "PendulumXi-v0"
    assert target_env_id(tuned, None, None, ["mass=2"]) == "PendulumXi-v0"
    assert target_env_id(trained, None, None, ["mass=2"]) == "PendulumXi-v0"
    assert target_env_id(tuned, None, None, None) is None


def test_transfer_and_eval_pick_their_env_by_the_same_rule(source, tmp_path):
    harder = tmp_path / "harder"
    assert mvc("transfer", source, "--variant", "harder", "--steps", 5, "--out", harder,
               "--eval-every", -1, "--eval-episodes", 1).exit_code == 0
    # --xi without ENV_ID perturbs the env the run started from, for both commands.
    again = tmp_path / "again"
    result = mvc("transfer", harder, "--xi", "mass=1.5", "--steps", 5, "--out", again,
                 "--eval-every", -1, "--eval-episodes", 1)
    assert result.exit_code == 0, result.output
    manifest = read_manifest(again)
    assert (manifest["env_id"], manifest["xi"]["mass"], manifest["xi"]["length"]) == (
        "PendulumXi-v0", {"rod": 1.5}, {"rod": 1.0})
    report = json.loads(mvc("eval", harder, "--xi", "mass=1.5", "--eval-episodes", 1, "--json").output)
    assert (report["env_id"], report["xi"]["mass"], report["xi"]["length"]) == (
        "PendulumXi-v0", {"rod": 1.5}, {"rod": 1.0})
    # With neither, eval uses the checkpoint's own env; an explicit env always wins.
    assert json.loads(mvc("eval", harder, "--eval-episodes", 1, "--json").output)["env_id"] == (
        "PendulumXi-Harder-v0")
    report = json.loads(mvc("eval", harder, "--env", "PendulumXi-Hard-v0", "--xi", "length=1.5",
                            "--eval-episodes", 1, "--json").output)
    assert (report["env_id"], report["xi"]["mass"], report["xi"]["length"]) == (
        "PendulumXi-Hard-v0", {"rod": 2.0}, {"rod": 1.5})
    # The table's title names the physics asked for.
    table = mvc("eval", harder, "--xi", "mass=1.5", "--eval-episodes", 1).output
    assert "on PendulumXi-v0 (mass=1.5)" in " ".join(table.split())
    # And --help says so, in full, at 80 columns.
    from mvc_cli.common import _TARGET_RULE

    assert " ".join(_TARGET_RULE.split()) in _help("eval")
    assert "otherwise --variant and --xi apply to the env the run started from" in _help("transfer")


@pytest.mark.parametrize("env_id, preset", [("HalfCheetahXi-Harder-v0", "halfcheetah"),
                                            ("InvertedPendulumXi-Hard-v0", "invertedpendulum"),
                                            ("ReacherXi-Harder-v0", "reacher"),
                                            ("InvertedDoublePendulumXi-v0", "inverteddoublependulum"),
                                            ("MountainCarContinuous-v0", None)])
def test_train_without_config_takes_the_tasks_preset_and_says_which(tmp_path, env_id, preset):
    from mvc_agent import load_config

    result = mvc("train", "--env", env_id, "--steps", 3, "--eval-every", -1, "--eval-episodes", 1,
                 "--out", tmp_path / "run")
    assert result.exit_code == 0, result.output
    said = f"the {preset} preset for {env_id}" if preset else f"the paper's values (no preset for {env_id})"
    assert said in " ".join(result.output.split())
    assert read_manifest(tmp_path / "run")["config"] == load_config(preset).to_dict()
    # --eval-every -1: no evaluation at all (an episode of HalfCheetah takes a minute to plan).
    assert not any(line.startswith("eval,") for line in
                   (tmp_path / "run" / "metrics.csv").read_text().splitlines())


def test_train_writes_tensorboard_scalars_of_its_metrics(source, scalars):
    pytest.importorskip("tensorboard")
    import csv

    rows = list(csv.DictReader((source / "metrics.csv").open()))
    scalars = scalars(source / "tensorboard")
    assert scalars["train/eval_mean_return"] == [
        (int(r["step"]), pytest.approx(float(r["eval_mean"]))) for r in rows if r["kind"] == "eval"]
    assert [s for s, _ in scalars["train/eval_mean_return"]] == [0, 200, 220]
    assert scalars["train/episode_return"] == [
        (int(r["step"]), pytest.approx(float(r["return"]))) for r in rows if r["kind"] == "episode"]


def test_overwrite_starts_the_tensorboard_log_afresh(tmp_path, tiny, scalars):
    pytest.importorskip("tensorboard")
    out = tmp_path / "run"
    train = ["train", "--env", "PendulumXi-v0", "--config", tiny, "--out", out, "--eval-every", 0,
             "--eval-episodes", 1]
    assert mvc(*train, "--steps", 30, "--seed", 1).exit_code == 0
    assert mvc(*train, "--steps", 20, "--seed", 2, "--overwrite").exit_code == 0
    # Only the second run's evaluations, at its steps 0 and 20, are in the log.
    assert [s for s, _ in scalars(out / "tensorboard")["train/eval_mean_return"]] == [0, 20]
