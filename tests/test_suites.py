"""The table2 suite holds exactly Table 2 of the paper, and its variants compile to exactly that."""

import gymnasium as gym
import numpy as np
import pytest

import mvc_envs
from mvc_envs import suites

FIELDS = ("body_mass", "body_inertia", "body_pos", "geom_size", "geom_friction", "dof_damping")


def diff(env_id: str, variant_id: str) -> dict:
    """Model fields of a variant that differ from its source: field -> {index: (source, variant)}."""
    a, b = gym.make(env_id).unwrapped.model, gym.make(variant_id).unwrapped.model
    out = {}
    for field in FIELDS:
        x, y = getattr(a, field), getattr(b, field)
        idx = sorted({i for i, *_ in np.argwhere(x != y)}) if x.ndim > 1 else list(np.flatnonzero(x != y))
        if idx:
            out[field] = {int(i): (x[i].tolist(), y[i].tolist()) for i in idx}
    g0, g1 = a.opt.gravity.tolist(), b.opt.gravity.tolist()
    if g0 != g1:
        out["gravity"] = (g0, g1)
    return out


def dof(env_id, joint):
    m = gym.make(env_id).unwrapped.model
    return m.joint(joint).dofadr[0]


def test_table2_as_data():
    t = suites.load("table2")
    assert t.name == "table2"
    assert list(t.tasks) == ["PendulumXi-v0", "ReacherXi-v0", "InvertedPendulumXi-v0",
                             "InvertedDoublePendulumXi-v0", "HalfCheetahXi-v0"]
    assert t.task("PendulumXi-v0").targets == {"hard": {"mass": 2.0}, "harder": {"mass": 2.0, "length": 2.0}}
    assert t.task("HalfCheetahXi-v0").xi("harder") == {
        "gravity": -20.0, "damping": {"bthigh": 12.0, "bshin": 9.0, "bfoot": 6.0}}
    assert t.task("ReacherXi-v0").variant_id("harder") == "ReacherXi-Harder-v0"
    env = t.task("InvertedPendulumXi-v0").make("hard")
    assert env.unwrapped.xi["gravity"] == -15.0


def test_pendulum_variants():
    hard = gym.make("PendulumXi-Hard-v0").unwrapped
    harder = gym.make("PendulumXi-Harder-v0").unwrapped
    assert (hard.xi["mass"], hard.xi["length"]) == ({"rod": 2.0}, {"rod": 1.0})
    assert (harder.xi["mass"], harder.xi["length"]) == ({"rod": 2.0}, {"rod": 2.0})
    assert harder.model.body("rod").inertia[0] == pytest.approx(2.0 * 2.0**2 / 12)


def test_reacher_variants_double_body1_mass_only():
    d = diff("ReacherXi-v0", "ReacherXi-Hard-v0")
    m = gym.make("ReacherXi-v0").unwrapped.model
    b1 = m.body("body1").id
    assert set(d) == {"body_mass", "body_inertia"}
    assert list(d["body_mass"]) == [b1] and list(d["body_inertia"]) == [b1]
    assert d["body_mass"][b1][1] == 2 * d["body_mass"][b1][0]
    assert d["body_inertia"][b1][1] == [2 * v for v in d["body_inertia"][b1][0]]
    d2 = diff("ReacherXi-v0", "ReacherXi-Harder-v0")
    j1 = dof("ReacherXi-v0", "joint1")
    assert set(d2) == {"body_mass", "body_inertia", "dof_damping"}
    assert d2["dof_damping"] == {j1: (1.0, 2.0)}


@pytest.mark.parametrize(("env_id", "joints", "damping"), [
    ("InvertedPendulumXi-v0", ("slider", "hinge"), (1.0, 2.0)),
    ("InvertedDoublePendulumXi-v0", ("slider", "hinge", "hinge2"), (0.05, 0.1)),
])
def test_pendulum_on_cart_variants(env_id, joints, damping):
    hard = diff(env_id, mvc_envs.variant_id(env_id, "hard"))
    assert set(hard) == {"gravity"} and hard["gravity"][1][2] == -15.0
    assert hard["gravity"][1][:2] == hard["gravity"][0][:2]  # x = 1e-5 of the double pendulum stays
    harder = diff(env_id, mvc_envs.variant_id(env_id, "harder"))
    assert set(harder) == {"gravity", "dof_damping"} and harder["gravity"][1][2] == -20.0
    assert harder["dof_damping"] == {dof(env_id, j): damping for j in joints}


def test_cheetah_variants():
    hard = diff("HalfCheetahXi-v0", "HalfCheetahXi-Hard-v0")
    assert hard == {"gravity": ([0.0, 0.0, -9.81], [0.0, 0.0, -15.0])}
    harder = diff("HalfCheetahXi-v0", "HalfCheetahXi-Harder-v0")
    assert harder["gravity"][1] == [0.0, 0.0, -20.0]
    expected = {"bthigh": (6.0, 12.0), "bshin": (4.5, 9.0), "bfoot": (3.0, 6.0)}
    assert harder["dof_damping"] == {dof("HalfCheetahXi-v0", j): v for j, v in expected.items()}
    assert set(harder) == {"gravity", "dof_damping"}


def test_user_suite_file(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text(
        "name: mine\ntasks:\n  HalfCheetahXi-v0:\n    source: {gravity: -5}\n"
        "    targets:\n      heavy: {mass: 20}\n"
    )
    suite = suites.load(path)
    task = suite.task("HalfCheetahXi-v0")
    assert task.make().unwrapped.xi["gravity"] == -5.0
    assert sum(task.make("heavy").unwrapped.xi["mass"].values()) == pytest.approx(20.0)


@pytest.mark.parametrize(("text", "message"), [
    ("- a\n- b\n", "top level must be a mapping"),
    ("name: x\n", "'tasks' must be a non-empty mapping"),
    ("name: x\ntasks:\n  Nope-v0: {targets: {a: {}}}\n", "'Nope-v0' is not a registered env id"),
    ("name: x\ntasks:\n  PendulumXi-v0: {targets: {Hard: {}}}\n", "must be lower_snake_case"),
    ("name: x\ntasks:\n  PendulumXi-v0: {targets: {hard: 3}}\n", "must be a mapping of gym.make keywords"),
    ("name: x\ntasks:\n  PendulumXi-v0: {source: {}, target: {}}\n", "keys 'source' and 'targets'"),
    ("name: [unclosed\n", "is not valid YAML"),
    ("name: x\nextra: 1\ntasks: {}\n", "unknown top-level keys"),
])
def test_malformed_suite_files_are_refused(tmp_path, text, message):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ValueError, match="malformed suite|not valid YAML") as err:
        suites.load(path)
    assert message in str(err.value)


def test_unknown_suite_name():
    with pytest.raises(ValueError, match="unknown suite .table9.; shipped suites: dmc, shift, table2"):
        suites.load("table9")
    with pytest.raises(ValueError, match="does not exist"):
        suites.load("/no/such/suite.yaml")


def test_shift_suite_halves_and_doubles_gravity_and_friction():
    shift = suites.load("shift")
    assert "shift" in suites.available()
    # Every env where gravity or friction acts; the ten where neither does are left out.
    assert set(shift.tasks) == set(mvc_envs.ENVS) - {
        "ReacherXi-v0", "SwimmerXi-v0", "PusherXi-v0", "dmc/ReacherEasyXi-v0", "dmc/ReacherHardXi-v0",
        "dmc/PointMassEasyXi-v0", "dmc/FishUprightXi-v0", "dmc/FishSwimXi-v0",
        "dmc/SwimmerSwimmer6Xi-v0", "dmc/SwimmerSwimmer15Xi-v0"}
    for env_id, task in shift.tasks.items():
        base = gym.make(env_id).unwrapped
        default = base.default_xi
        for variant in task.targets:
            param, which = variant.split("_")
            factor = {"half": 0.5, "double": 2.0}[which]
            env = task.make(variant).unwrapped
            assert set(task.xi(variant)) == {param}
            if param == "gravity":
                assert env.xi["gravity"] == pytest.approx(factor * default["gravity"], rel=1e-12)
            else:
                assert env.xi["friction"] == pytest.approx(
                    {g: factor * v for g, v in default["friction"].items()}, rel=1e-12)
                # Every colliding geom is edited alike: no contact changes its condim.
                np.testing.assert_array_equal(env.model.geom_condim, base.model.geom_condim)
    assert mvc_envs.variant_id("HopperXi-v0", "gravity_half", suite="shift") == "HopperXi-GravityHalf-v0"
    assert gym.make("HopperXi-FrictionDouble-v0").unwrapped.xi["friction"]["foot_geom"] == 4.0
    assert mvc_envs.variant_id("dmc/HopperHopXi-v0", "friction_half", suite="shift") == (
        "dmc/HopperHopXi-FrictionHalf-v0")
    assert gym.make("dmc/CheetahRunXi-FrictionHalf-v0").unwrapped.xi["friction"]["ground"] == 0.5
