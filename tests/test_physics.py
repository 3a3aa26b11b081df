"""Physics edits really reach the compiled model; bad input is refused with a clear message."""

import gymnasium as gym
import numpy as np
import pytest

import mvc_envs
from mvc_envs import parse_xi


def model(env_id, **xi):
    return gym.make(env_id, **xi).unwrapped.model


def test_cheetah_density_and_mass_edits_hold_despite_settotalmass():
    default = gym.make("HalfCheetahXi-v0").unwrapped
    assert default.default_xi["density"]["torso"] == pytest.approx(1000 * 14 / 21.1837, rel=1e-4)
    # density 1000 is the raw geometry mass: more than the rescaled 14 kg.
    assert model("HalfCheetahXi-v0", density=1000).body_mass.sum() == pytest.approx(21.18372, abs=1e-4)
    heavy = model("HalfCheetahXi-v0", mass=28)
    np.testing.assert_allclose(heavy.body_mass, 2 * default.model.body_mass, rtol=1e-12)
    np.testing.assert_allclose(heavy.body_inertia, 2 * default.model.body_inertia, rtol=1e-12)
    one = model("HalfCheetahXi-v0", mass={"torso": 10.0})
    assert one.body("torso").mass[0] == pytest.approx(10.0, rel=1e-12)
    assert one.body("bthigh").mass[0] == pytest.approx(default.model.body("bthigh").mass[0], rel=1e-12)


def test_length_keeps_the_model_connected():
    env = gym.make("InvertedDoublePendulumXi-v0", length={"pole": 0.9}).unwrapped
    m = env.model
    assert m.body("pole2").pos[2] == pytest.approx(0.9)
    assert m.geom("cpole").size[1] == pytest.approx(0.45)
    assert m.site("tip").pos[2] == pytest.approx(0.6)  # the tip hangs off pole2, which is unchanged
    assert env.xi["length"] == {"pole": pytest.approx(0.9), "pole2": pytest.approx(0.6)}
    # A longer capsule of the same density is heavier by its added volume.
    r, h0 = 0.045, 0.6
    def capsule(h):
        return np.pi * r**2 * h + 4 / 3 * np.pi * r**3
    assert m.body("pole").mass[0] == pytest.approx(1000 * capsule(0.9), rel=1e-9)
    assert env.default_xi["mass"]["pole"] == pytest.approx(1000 * capsule(h0), rel=1e-9)


def test_reacher_link_length_moves_the_fingertip():
    m = model("ReacherXi-v0", length={"body1": 0.2})
    assert m.body("fingertip").pos[0] == pytest.approx(0.21)


def test_pendulum_mass_and_length_set_the_rod_inertia():
    m = model("PendulumXi-v0", mass=2.0, length=2.0)
    assert m.body("rod").mass[0] == 2.0
    # m l^2 / 12 about the centre, which sits at l / 2 below the hinge... above it (upright = 0).
    assert m.body("rod").inertia[0] == pytest.approx(2.0 * 4.0 / 12.0, rel=1e-12)
    assert m.body("rod").ipos[2] == pytest.approx(1.0)


def test_gravity_scalar_keeps_other_components_and_vector_sets_all():
    assert list(model("InvertedDoublePendulumXi-v0", gravity=-20).opt.gravity) == [1e-5, 0.0, -20.0]
    env = gym.make("HalfCheetahXi-v0", gravity=[0.5, 0, -9]).unwrapped
    assert env.xi["gravity"] == [0.5, 0.0, -9.0]


def test_friction_sets_sliding_only():
    m = model("HalfCheetahXi-v0", friction={"floor": 0.9})
    np.testing.assert_array_equal(m.geom("floor").friction, [0.9, 0.1, 0.1])
    assert m.geom("torso").friction[0] == 0.4


def test_xi_is_json_serialisable_and_reports_what_was_applied():
    import json

    env = gym.make("ReacherXi-v0", damping=3.0, friction=0.5).unwrapped
    xi = json.loads(json.dumps(env.xi))
    assert xi["damping"] == {"joint0": 3.0, "joint1": 3.0}
    assert set(xi["friction"].values()) == {0.5}
    # The target's slide joints are not robot joints: untouched.
    assert env.model.joint("target_x").damping[0] == 0.0


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"mass": -1.0}, "mass must be > 0"),
        ({"length": 0.0}, "length must be > 0"),
        ({"damping": -0.1}, "damping must be >= 0"),
        ({"density": {"body1": -5.0}}, "density['body1'] must be > 0"),
        ({"friction": float("inf")}, "friction must be finite"),
        ({"mass": float("nan")}, "mass must be finite"),
        ({"mass": "2"}, "mass must be a number"),
        ({"damping": True}, "damping must be a number"),
        ({"gravity": [0, -9.81]}, "needs 3 components"),
        ({"gravity": {"z": 1}}, "gravity has no mapping form"),
        ({"viscosity": 1.0}, "unknown keyword 'viscosity'"),
        ({"damping": {"target_x": 1.0}},
         "unknown joint 'target_x' in damping for ReacherXi-v0; valid: joint0, joint1"),
        ({"density": {"body9": 1.0}}, "unknown body 'body9'"),
        ({"friction": {"nope": 1.0}}, "unknown geom 'nope'"),
        ({"mass": 1.0, "density": 1.0}, "pass one of them"),
    ],
)
def test_bad_physics_raise_value_error_naming_the_input(kwargs, message):
    with pytest.raises(ValueError, match=None) as err:
        gym.make("ReacherXi-v0", **kwargs)
    assert message in str(err.value)


def test_unsupported_parameter_lists_valid_ones():
    with pytest.raises(ValueError, match="unknown physics parameter 'density' for PendulumXi-v0; "
                       "valid: gravity, mass, length, damping"):
        gym.make("PendulumXi-v0", density=1.0)


def test_none_means_default():
    assert gym.make("PendulumXi-v0", mass=None).unwrapped.xi["mass"] == {"rod": 1.0}


def test_parse_xi():
    assert parse_xi(["mass=2", "damping.bthigh=12", "gravity=0,0,-9"]) == {
        "mass": 2.0, "damping": {"bthigh": 12.0}, "gravity": [0.0, 0.0, -9.0]}
    for bad, message in [("mass", "expected NAME=VALUE"), ("mass=x", "'x' is not a number"),
                         ("=2", "expected NAME=VALUE")]:
        with pytest.raises(ValueError, match=message):
            parse_xi([bad])
    with pytest.raises(ValueError, match="both as a scalar and per element"):
        parse_xi(["damping=1", "damping.bthigh=2"])


def test_set_xi_rebuilds_and_bad_request_leaves_env_unchanged():
    env = gym.make("InvertedPendulumXi-v0").unwrapped
    env.set_xi({"gravity": -15.0})
    assert env.model.opt.gravity[2] == -15.0 and env.xi["gravity"] == -15.0
    with pytest.raises(ValueError):
        env.set_xi({"gravity": float("nan")})
    assert env.model.opt.gravity[2] == -15.0 and env.xi_request == {"gravity": -15.0}
    env.reset(seed=0)
    env.step(np.zeros(1, dtype=np.float32))


def test_ids_cover_every_env_and_variant():
    # Each base id with its Hard and Harder ids: 5 Gymnasium MuJoCo tasks, 9 dm_control tasks.
    assert len(mvc_envs.ENV_IDS) == 3 * len(mvc_envs.ENVS) == 42
    assert mvc_envs.variant_id("HalfCheetahXi-v0", "harder") == "HalfCheetahXi-Harder-v0"
    with pytest.raises(ValueError, match="valid: hard, harder"):
        mvc_envs.variant_id("HalfCheetahXi-v0", "hardest")
    with pytest.raises(ValueError, match="no task for 'Hopper-v5'"):
        mvc_envs.variant_id("Hopper-v5", "hard")
