"""Faults lose at most a few minutes, and one directory has one writer: a `kill -9` at a random
moment of `mvc train`, then `--resume`, repeats the uninterrupted run; a second process on the
same --out exits 2 naming the first; a lock left by a dead process is taken over."""

from __future__ import annotations

import csv
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch
from typer.testing import CliRunner

from mvc_agent import MVC
from mvc_agent.checkpoint import is_checkpoint, read_manifest
from mvc_bench.lock import LOCK_NAME, DirectoryLock, LockedError
from mvc_cli import app

ROOT = Path(__file__).parents[1]
ENV = {"COLUMNS": "200", "OMP_NUM_THREADS": "1"}


def train_command(tiny: Path, out: Path, steps: int) -> list[str]:
    return [sys.executable, "-m", "mvc_cli", "train", "--env", "PendulumXi-v0", "--steps", str(steps),
            "--config", str(tiny), "--out", str(out), "--eval-every", "100", "--eval-episodes", "1",
            "--update-threads", "1"]


def rows(run: Path) -> list[dict]:
    """metrics.csv's rows, but their wall time."""
    with open(run / "metrics.csv") as f:
        return [{k: v for k, v in row.items() if k != "wall_time"} for row in csv.DictReader(f)]


def weights(run: Path) -> torch.Tensor:
    return torch.nn.utils.parameters_to_vector(MVC.load(run).agent.nets.parameters()).detach()


@pytest.mark.slow
def test_kill_9_at_a_random_moment_then_resume_repeats_the_uninterrupted_run(tmp_path, tiny):
    steps = 400
    whole, killed = tmp_path / "whole", tmp_path / "killed"
    env = dict(os.environ, **ENV)
    subprocess.run(train_command(tiny, whole, steps), check=True, capture_output=True, env=env, cwd=ROOT)
    proc = subprocess.Popen(train_command(tiny, killed, steps), stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, env=env, cwd=ROOT)
    deadline = time.time() + 120
    while not is_checkpoint(killed) and time.time() < deadline:  # the first checkpoint, at step 200
        time.sleep(0.05)
    assert is_checkpoint(killed), "no checkpoint was saved before the end of the run"
    time.sleep(random.Random().uniform(0.0, 0.5))
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    at = read_manifest(killed)["counters"]["steps"]
    if proc.returncode == 0 or at == steps:
        pytest.skip("the run finished before the kill")
    assert at % 200 == 0 and 0 < at < steps  # saved at an episode end after an evaluation
    resumed = subprocess.run([*train_command(tiny, killed, steps), "--resume"], capture_output=True,
                             text=True, env=env, cwd=ROOT)
    assert resumed.returncode == 0, resumed.stderr
    # Every evaluation and every episode of the uninterrupted run, to the last digit, and its weights.
    assert rows(killed) == rows(whole)
    assert torch.equal(weights(killed), weights(whole))


def test_a_second_writer_is_refused_naming_the_first(tmp_path, tiny):
    out = tmp_path / "run"
    env = dict(os.environ, **ENV)
    first = subprocess.Popen(train_command(tiny, out, 100000), stdout=subprocess.PIPE, text=True,
                             stderr=subprocess.DEVNULL, env=env, cwd=ROOT)
    try:
        for _ in range(3):  # the config line, the start line: the lock is held by then
            if "Ctrl-C" in first.stdout.readline():
                break
        second = CliRunner().invoke(app, train_command(tiny, out, 100)[3:], env=ENV)
        assert second.exit_code == 2, second.output
        message = " ".join(second.output.split())
        assert f"{out} is being written by process {first.pid}" in message
        assert "mvc train --env PendulumXi-v0 --steps 100000" in message
        assert second.exception is None or isinstance(second.exception, SystemExit)
    finally:
        first.send_signal(signal.SIGKILL)
        first.wait(timeout=30)


def test_a_lock_left_by_a_dead_process_is_taken_over_with_a_message(tmp_path, tiny):
    out = tmp_path / "run"
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True, check=True)
    out.mkdir()
    (out / LOCK_NAME).write_text(f'{{"pid": {int(dead.stdout)}, "host": "{os.uname().nodename}", '
                                 '"command": "mvc train --env PendulumXi-v0", "since": "earlier"}')
    result = CliRunner().invoke(app, ["train", "--env", "PendulumXi-v0", "--steps", "5", "--config",
                                      str(tiny), "--out", str(out), "--eval-every", "-1"], env=ENV)
    assert result.exit_code == 0, result.output
    assert f"taking over {out}'s lock from process {int(dead.stdout)}" in " ".join(result.output.split())
    # The lock is released at the end: a library user can take it again at once.
    with DirectoryLock(out, "again") as lock:
        assert lock.taken_over is None
        with pytest.raises(LockedError, match="is being written by process"):
            DirectoryLock(out, "third").__enter__()


def test_a_bench_on_a_directory_another_process_writes_is_refused(tmp_path):
    out = tmp_path / "bench"
    hold = ("import sys, time\nfrom mvc_bench.lock import DirectoryLock\n"
            "DirectoryLock(sys.argv[1], 'mvc bench --out elsewhere').__enter__()\n"
            "print('held', flush=True)\ntime.sleep(120)\n")
    holder = subprocess.Popen([sys.executable, "-c", hold, str(out)], stdout=subprocess.PIPE,
                              text=True, cwd=ROOT)
    try:
        assert holder.stdout.readline().strip() == "held"
        result = CliRunner().invoke(app, [
            "bench", "--agent", "sb3:TD3", "--env", "PendulumXi-v0", "--variant", "hard", "--seeds",
            "1", "--source-steps", "100", "--target-steps", "100", "--eval-every", "50",
            "--eval-episodes", "1", "--out", str(out)], env=ENV)
        assert result.exit_code == 2, result.output
        said = " ".join(result.output.split())
        assert f"is being written by process {holder.pid}" in said and "mvc bench --out elsewhere" in said
        assert [p.name for p in out.iterdir()] == [LOCK_NAME]  # nothing of the bench was written
    finally:
        holder.kill()
        holder.wait(timeout=30)


@pytest.mark.slow
def test_kill_9_within_a_bench_phase_then_the_rerun_goes_on_from_its_last_evaluation(tmp_path):
    out = tmp_path / "bench"
    command = [sys.executable, "-m", "mvc_cli", "bench", "--agent", "sb3:TD3", "--env",
               "PendulumXi-v0", "--variant", "hard", "--seeds", "1", "--source-steps", "200",
               "--target-steps", "100", "--eval-every", "100", "--eval-episodes", "1", "--out", str(out)]
    env = dict(os.environ, **ENV)
    proc = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env, cwd=ROOT)
    source = out / "PendulumXi-v0" / "sb3-TD3" / "seed_0" / "source"
    deadline = time.time() + 120
    while time.time() < deadline and not (
            (source / "partial.json").is_file() and '"done": 100' in (source / "partial.json").read_text()):
        time.sleep(0.05)
    time.sleep(random.Random().uniform(0.0, 0.5))
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    if proc.returncode == 0 or (source / "metrics.json").exists():
        pytest.skip("the phase finished before the kill")
    import json

    kept = json.loads((source / "partial.json").read_text())
    assert kept["done"] == 100
    subprocess.run(command, check=True, capture_output=True, env=env, cwd=ROOT)
    record = json.loads((source / "metrics.json").read_text())
    assert [p["step"] for p in record["curve"]] == [0, 100, 200]
    assert record["curve"][:len(kept["curve"])] == kept["curve"]
    assert [p["agent_steps"] for p in record["curve"]] == [0, 100, 200]
    assert not (source / "partial.json").exists()
