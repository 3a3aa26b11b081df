"""Splits as data: the shipped files, their kinds' checks, content ids, contexts as physics, the
training wrapper (draws, sets, selectors, seeds), and the errors for bad files."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import yaml

import mvc_envs  # noqa: F401
from mvc_envs import splits
from mvc_envs.wrappers import ContextXi

SHIPPED_TASKS = {"pendulum": "PendulumXi-v0", "reacher": "ReacherXi-v0",
                 "inverted_pendulum": "InvertedPendulumXi-v0",
                 "inverted_double_pendulum": "InvertedDoublePendulumXi-v0",
                 "halfcheetah": "HalfCheetahXi-v0", "hopper": "HopperXi-v0",
                 "walker2d": "Walker2dXi-v0", "ant": "AntXi-v0"}

PENDULUM = {
    "task": "PendulumXi-v0",
    "space": {"mass": {"low": 0.5, "high": 1.5, "default": 1.0},
              "length": {"low": 0.5, "high": 1.5, "default": 1.0}},
    "splits": {},
}


def split_of(entry: dict, space: dict | None = None, name: str = "s") -> splits.Split:
    data = {**PENDULUM, "splits": {name: entry}}
    if space is not None:
        data["space"] = space
    return splits.parse(data)[name]


def test_every_shipped_file_has_the_five_kinds_for_its_task():
    assert splits.available() == sorted(SHIPPED_TASKS)
    for name, task in SHIPPED_TASKS.items():
        loaded = splits.load_file(name)
        assert sorted(loaded) == sorted(splits.KINDS)
        assert {s.task for s in loaded.values()} == {task}
        assert splits.for_task(task) == name


def test_shipped_absolute_defaults_are_the_envs_defaults():
    for name, task in SHIPPED_TASKS.items():
        split = splits.load_file(name)["grid"]
        env = gym.make(task)
        request = split.space.request({}, env.unwrapped.default_xi)
        env.unwrapped.update_xi(request, rebuild=True)
        assert env.unwrapped.xi == env.unwrapped.default_xi, name


def test_pendulum_extrapolation_is_packers_random_to_extreme():
    split = splits.get("extrapolation", "PendulumXi-v0")
    assert split.distribution.box() == {"mass": (0.75, 1.25), "length": (0.75, 1.25)}
    values = [0.5, 0.7, 0.9, 1.1, 1.3, 1.5]
    expected = [{"mass": m, "length": ln} for m in values for ln in values
                if not (m in (0.9, 1.1) and ln in (0.9, 1.1))]
    assert len(split.test) == 32
    np.testing.assert_allclose([[c["mass"], c["length"]] for c in split.test],
                               [[c["mass"], c["length"]] for c in expected], rtol=0, atol=1e-12)


def test_content_ids_are_pinned_and_change_with_the_contexts():
    # The canonical form's hash: a change to a shipped split, or to how it is expanded, shows.
    assert splits.get("extrapolation", "PendulumXi-v0").id == "86a91f532325"
    assert splits.get("grid", "HalfCheetahXi-v0").id == "2806ad00aba5"
    a = split_of({"kind": "grid", "test": {"grid": {"mass": 3}}})
    b = split_of({"kind": "grid", "test": {"grid": {"mass": 4}}})
    assert a.id != b.id and a.id == split_of({"kind": "grid", "test": {"grid": {"mass": 3}}}).id


def test_relative_axis_multiplies_every_elements_default():
    split = splits.get("grid", "HalfCheetahXi-v0")
    env = gym.make("HalfCheetahXi-v0")
    default = env.unwrapped.default_xi
    request = split.space.request({"damping": 2.0, "gravity": 0.5}, default)
    assert request["damping"] == {j: 2.0 * d for j, d in default["damping"].items()}
    assert request["gravity"] == pytest.approx(0.5 * -9.81, rel=0, abs=1e-15)
    # Axes at their defaults are None: the default physics, bit for bit.
    assert request["friction"] is None and request["density"] is None


def test_interpolation_tests_lie_inside_and_are_held_out():
    split = splits.get("interpolation", "HopperXi-v0")
    box = split.training_box()
    assert box == {"density": (0.75, 1.25), "friction": (0.625, 1.375)}
    train = {(c["density"], c["friction"]) for c in split.contexts}
    assert len(train) == 25 and len(split.test) == 16
    for c in split.test:
        assert 0.75 < c["density"] < 1.25 and 0.625 < c["friction"] < 1.375
        assert (c["density"], c["friction"]) not in train


def test_combinatorial_trains_on_one_factor_and_tests_on_joint_changes():
    split = splits.get("combinatorial", "PendulumXi-v0")
    assert all(split.space.changed(c) <= 1 for c in split.contexts)
    assert all(split.space.changed(c) == 2 for c in split.test)
    assert len(split.contexts) == 10 and len(split.test) == 16


def test_kinds_are_checked():
    uniform = {"uniform": {"mass": [0.75, 1.25]}}
    with pytest.raises(ValueError, match="lies inside the training range"):
        split_of({"kind": "extrapolation", "train": uniform, "test": {"list": [{"mass": 1.0}]}})
    with pytest.raises(ValueError, match="is a training context"):
        split_of({"kind": "interpolation", "train": {"grid": {"mass": [0.75, 1.25, 3]}},
                  "test": {"list": [{"mass": 1.0}]}})
    with pytest.raises(ValueError, match="outside the training range"):
        split_of({"kind": "interpolation", "train": {"grid": {"mass": [0.75, 1.25, 3]}},
                  "test": {"list": [{"mass": 1.4}]}})
    with pytest.raises(ValueError, match="at least two axes"):
        split_of({"kind": "combinatorial", "train": {"one_factor": {"mass": 3}},
                  "test": {"list": [{"mass": 1.4}]}})
    with pytest.raises(ValueError, match="iid split trains on a distribution"):
        split_of({"kind": "iid", "test": {"list": [{"mass": 1.4}]}})


@pytest.mark.parametrize("entry, space, message", [
    ({"kind": "grid", "test": {"grid": {"spin": 3}}}, None, "unknown axis 'spin'"),
    ({"kind": "grid", "test": {"grid": {"mass": [1.2, 0.8, 3]}}}, None, "low < high"),
    ({"kind": "grid", "test": {"grid": {"mass": [0.5, 2.0, 3]}}}, None, "outside the space's range"),
    ({"kind": "grid", "test": {"grid": {"mass": 0}}}, None, "whole number of points >= 1"),
    ({"kind": "grid", "test": {"grid": {"mass": 3}}},
     {"spin": {"low": 0, "high": 1, "default": 0}}, "unknown parameter 'spin'"),
    ({"kind": "grid", "test": {"grid": {"mass": 3}}},
     {"mass": {"low": 0.0, "high": 1, "default": 1}}, "mass must be > 0"),
    ({"kind": "grid", "test": {"grid": {"mass": 3}}},
     {"mass": {"low": 0.5, "high": 1.5}}, "needs its value at default physics"),
    ({"kind": "sideways", "test": {"grid": {"mass": 3}}}, None, "unknown kind 'sideways'"),
    ({"train": {"uniform": {"mass": [1, 2]}}, "kind": "iid", "test": {"draws": 3}}, None,
     "outside the space's range"),
    ({"train": {"gamma": {"mass": [1, 2]}}, "kind": "iid", "test": {"draws": 3}}, None,
     "unknown distribution 'gamma'"),
])
def test_bad_split_definitions_name_the_problem(entry, space, message):
    with pytest.raises(ValueError, match=message):
        split_of(entry, space)


def test_a_file_that_is_not_yaml_is_refused(tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text("task: PendulumXi-v0\nspace: {mass: [\n")
    with pytest.raises(ValueError, match="is not valid YAML"):
        splits.load_file(path)
    with pytest.raises(ValueError, match="unknown split 'nope'; shipped splits: ant"):
        splits.get("nope:grid")
    with pytest.raises(ValueError, match="has no split 'sideways'; valid: iid"):
        splits.get("sideways", "PendulumXi-v0")
    with pytest.raises(ValueError, match="is for PendulumXi-v0, not HopperXi-v0"):
        splits.get("pendulum:grid", "HopperXi-v0")


def test_a_users_file_works_as_a_shipped_one(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text(yaml.safe_dump({**PENDULUM, "splits": {"wide": {
        "kind": "grid", "test": {"grid": {"mass": 3, "length": 2}}}}}))
    split = splits.get(f"{path}:wide", "PendulumXi-v0")
    assert split.file == str(path) and split.record()["id"] == split.id
    # The grid's product runs in the file's order of axes (safe_dump sorted them: length first).
    assert [(c["mass"], c["length"]) for c in split.test] == [
        (0.5, 0.5), (1.0, 0.5), (1.5, 0.5), (0.5, 1.5), (1.0, 1.5), (1.5, 1.5)]


def test_joint_distributions_draw_seeded_within_the_space():
    split = split_of({"kind": "iid", "test": {"draws": 200, "seed": 3}, "train": {"joint": [
        {"axes": ["mass", "length"], "normal": {"mean": [1.0, 1.0], "cov": [[0.04, 0.03], [0.03, 0.04]]}}]}})
    draws = np.array([[c["mass"], c["length"]] for c in split.test])
    assert draws.min() >= 0.5 and draws.max() <= 1.5
    assert np.corrcoef(draws.T)[0, 1] > 0.6  # jointly drawn: correlated as the covariance says
    again = split_of({"kind": "iid", "test": {"draws": 200, "seed": 3}, "train": {"joint": [
        {"axes": ["mass", "length"], "normal": {"mean": [1.0, 1.0], "cov": [[0.04, 0.03], [0.03, 0.04]]}}]}})
    assert again.test == split.test and again.id == split.id
    pairs = split_of({"kind": "iid", "test": {"draws": 300}, "train": {"joint": [
        {"axes": ["mass", "length"],
         "categorical": {"values": [[0.6, 1.4], [1.4, 0.6]], "p": [0.25, 0.75]}}]}})
    seen = [(c["mass"], c["length"]) for c in pairs.test]
    assert set(seen) == {(0.6, 1.4), (1.4, 0.6)}
    assert 0.65 < seen.count((1.4, 0.6)) / 300 < 0.85


def pick_last(rng, episode, contexts):
    """A user's selector: always the last training context."""
    return len(contexts) - 1


def test_context_wrapper_cycles_a_set_and_never_leaks_an_axis():
    env = ContextXi(gym.make("PendulumXi-v0"), "combinatorial")
    seen = []
    for i in range(11):
        _, info = env.reset(seed=5 if i == 0 else None)
        xi = env.unwrapped.xi
        seen.append((info["context_id"], xi["mass"]["rod"], xi["length"]["rod"]))
    masses = [0.5, 0.75, 1.0, 1.25, 1.5]
    expected = [(i, m, 1.0) for i, m in enumerate(masses)] + [
        (5 + i, 1.0, ln) for i, ln in enumerate(masses)] + [(0, 0.5, 1.0)]
    assert seen == expected  # a length context puts the mass back to its default
    _, info = env.reset(seed=5)  # the seed restarts the round robin
    assert info["context_id"] == 0 and info["xi"] == {"mass": 0.5}


def test_context_wrapper_draws_reproducibly_from_the_reset_seed():
    def draws(seed):
        env = ContextXi(gym.make("HopperXi-v0"), "iid")
        out = [env.reset(seed=seed)[1]["xi"]]
        out += [env.reset()[1]["xi"] for _ in range(3)]
        return out, env

    a, env = draws(4)
    b, _ = draws(4)
    c, _ = draws(5)
    assert a == b and a != c
    assert 0.75 <= a[-1]["density"] <= 1.25 and 0.625 <= a[-1]["friction"] <= 1.375
    # The drawn friction factor reaches every geom: the floor's default is 1.
    assert env.unwrapped.xi["friction"]["floor"] == pytest.approx(a[-1]["friction"], rel=1e-12)


def test_context_wrapper_takes_a_users_selector_and_a_random_one(tmp_path):
    data = {**PENDULUM, "splits": {"mine": {"kind": "interpolation", "train": {
        "grid": {"mass": [0.5, 1.5, 3]}, "selector": "test_splits:pick_last"},
        "test": {"list": [{"mass": 0.75}]}}}}
    path = tmp_path / "sel.yaml"
    path.write_text(yaml.safe_dump(data))
    env = ContextXi(gym.make("PendulumXi-v0"), f"{path}:mine")
    ids = [env.reset(seed=0)[1]["context_id"]] + [env.reset()[1]["context_id"] for _ in range(3)]
    assert ids == [2, 2, 2, 2] and env.unwrapped.xi["mass"]["rod"] == 1.5
    data["splits"]["mine"]["train"]["selector"] = "random"
    path.write_text(yaml.safe_dump(data))

    def chosen(seed):
        env = ContextXi(gym.make("PendulumXi-v0"), f"{path}:mine")
        return [env.reset(seed=seed)[1]["context_id"]] + [env.reset()[1]["context_id"] for _ in range(7)]

    assert chosen(1) == chosen(1) and set(chosen(1)) <= {0, 1, 2} and len(set(chosen(1))) > 1


def test_grid_texts_of_the_command_line():
    split = splits.grid_split("HalfCheetahXi-v0", ["gravity=-20:-5:3", "damping=0.5:2:3:log:relative"],
                              {"gravity": -9.81})
    assert split.kind == "grid" and len(split.test) == 9
    assert split.space.axes["gravity"].default == -9.81
    np.testing.assert_allclose(sorted({c["damping"] for c in split.test}), [0.5, 1.0, 2.0], rtol=1e-15)
    for texts, message in [(["gravity=-5:-20:3"], "low < high"), (["gravity=-20:-5:0"], "N must be >= 1"),
                           (["spin=0:1:3"], "unknown parameter 'spin'"), (["mass=0:1:3"], "mass must be > 0"),
                           (["gravity=-20:-5"], "expected P=LO:HI:N"),
                           (["gravity=a:-5:3"], "must be numbers")]:
        with pytest.raises(ValueError, match=message):
            splits.grid_split("HalfCheetahXi-v0", texts)
