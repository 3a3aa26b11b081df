"""`benchmarks/learning_check.py --resume`: a resumed run repeats the uninterrupted one, and a
checkpoint it cannot go on with exactly is refused before any seed trains."""

import importlib.util
from pathlib import Path

import pytest
from tiny_agents import TINY_MVC

from mvc_agent import MVCConfig

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "learning_check.py"
spec = importlib.util.spec_from_file_location("learning_check", SCRIPT)
learning_check = importlib.util.module_from_spec(spec)
spec.loader.exec_module(learning_check)

ENV = "PendulumXi-v0"  # episodes of 200 steps: 200 and 400 are episode ends
TINY = MVCConfig(**TINY_MVC, model_train_every=10, random_steps=50)


def saved(tmp_path: Path, seed: int, steps: int, buffer: bool = True) -> Path:
    learning_check.run(ENV, seed, steps, 200, 2, TINY, save=str(tmp_path), save_buffer=buffer)
    return tmp_path


def test_a_resumed_run_repeats_the_uninterrupted_one(tmp_path):
    points, straight, _ = learning_check.run(ENV, 3, 400, 200, 2, TINY)
    models = learning_check.resumed(str(saved(tmp_path, 3, 200)), [3], ENV, TINY, 400, 1)
    resumed_points, curve, _ = learning_check.run(ENV, 3, 400, 200, 2, TINY, model=models[3])
    assert points == [200, 400] and resumed_points == [400]
    assert curve == straight[1:]  # the same floats


def test_evaluations_fall_on_multiples_of_every_and_at_steps(tmp_path):
    assert learning_check.run(ENV, 0, 500, 200, 1, TINY)[0] == [200, 400, 500]


@pytest.mark.parametrize("case, message", [
    ("config", "runs with another config: planner_starts is 8, not 9"),
    ("seed", "seed_1 does not exist"),
    ("steps", "has 200 steps already; --steps is the total to reach"),
    ("buffer", "was saved without its replay buffer"),
    ("env", "runs on PendulumXi-v0, not on PendulumXi-Harder-v0"),
])
def test_a_run_that_cannot_go_on_exactly_is_refused_naming_why(tmp_path, case, message):
    directory = str(saved(tmp_path, 0, 200, buffer=case != "buffer"))
    config = MVCConfig.from_dict({"planner_starts": 9}, TINY) if case == "config" else TINY
    seeds = [0, 1] if case == "seed" else [0]
    env = "PendulumXi-Harder-v0" if case == "env" else ENV
    steps = 200 if case == "steps" else 400
    with pytest.raises(SystemExit, match="--resume: ") as refused:
        learning_check.resumed(directory, seeds, env, config, steps, 1)
    assert message in str(refused.value)


def test_runs_stopped_at_different_steps_are_refused(tmp_path):
    saved(tmp_path, 0, 200)
    saved(tmp_path, 1, 400)
    with pytest.raises(SystemExit, match="stopped at different steps.*: seed 0 at 200, seed 1 at 400"):
        learning_check.resumed(str(tmp_path), [0, 1], ENV, TINY, 600, 1)
