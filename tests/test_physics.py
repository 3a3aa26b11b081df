"""Physics edits really reach the compiled model; bad input is refused with a clear message."""

from pathlib import Path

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

    env = gym.make("ReacherXi-v0", damping=3.0, density=500.0).unwrapped
    xi = json.loads(json.dumps(env.xi))
    assert xi["damping"] == {"joint0": 3.0, "joint1": 3.0}
    assert xi["density"] == pytest.approx({"body0": 500.0, "body1": 500.0, "fingertip": 500.0})
    # The target's slide joints are not robot joints: untouched.
    assert env.model.joint("target_x").damping[0] == 0.0


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"mass": -1.0}, "mass must be > 0"),
        ({"length": 0.0}, "length must be > 0"),
        ({"damping": -0.1}, "damping must be >= 0"),
        ({"density": {"body1": -5.0}}, "density['body1'] must be > 0"),
        ({"mass": float("inf")}, "mass must be finite"),
        ({"mass": float("nan")}, "mass must be finite"),
        ({"mass": "2"}, "mass must be a number"),
        ({"damping": True}, "damping must be a number"),
        ({"gravity": -9.81}, "gravity cannot change the physics of ReacherXi-v0: the arm moves "
         "in a horizontal plane"),
        ({"friction": 0.5}, "friction cannot change the physics of ReacherXi-v0: no geom"),
        ({"spin": 1.0}, "unknown keyword 'spin'"),
        ({"viscosity": {"x": 1.0}}, "viscosity takes one number (Pa*s"),
        ({"solref": 0.02}, "solref cannot change the physics of ReacherXi-v0: no geom"),
        ({"actuator_strength": {"hip": 1.0}}, "unknown actuator 'hip' in actuator_strength"),
        ({"timestep": 0.003}, "does not divide ReacherXi-v0's step of 0.02 s"),
        ({"damping": {"target_x": 1.0}},
         "unknown joint 'target_x' in damping for ReacherXi-v0; valid: joint0, joint1"),
        ({"density": {"body9": 1.0}}, "unknown body 'body9'"),
        ({"density": {"target": 1.0}}, "unknown body 'target'"),
        ({"mass": 1.0, "density": 1.0}, "pass one of them"),
    ],
)
def test_bad_physics_raise_value_error_naming_the_input(kwargs, message):
    with pytest.raises(ValueError, match=None) as err:
        gym.make("ReacherXi-v0", **kwargs)
    assert message in str(err.value)


def test_numbers_of_every_numeric_type_give_the_same_physics_as_floats():
    plain = gym.make("ReacherXi-v0", damping=3.0, density={"body1": 500.0}).unwrapped
    for number in (3, np.float32(3.0), np.int64(3), np.float64(3.0)):
        env = gym.make("ReacherXi-v0", damping=number, density={"body1": np.float32(500.0)}).unwrapped
        assert env.xi == plain.xi
        assert type(env.xi["damping"]["joint0"]) is float
        np.testing.assert_array_equal(env.model.dof_damping, plain.model.dof_damping)
        np.testing.assert_array_equal(env.model.body_mass, plain.model.body_mass)


def test_bad_forms_of_the_vector_parameters():
    for kwargs, message in [({"solref": [0.02]}, "solref must be a number or a 2-vector"),
                            ({"solref": {"ffoot": [0.02, 1, 3]}},
                             "solref['ffoot'] must be a number or a 2-vector"),
                            ({"solref": -0.01}, "solref must be > 0"),
                            ({"friction": [0.4, 0.1]}, "friction must be a number or a 3-vector"),
                            ({"friction": {"ffoot": [0.4, -0.1, 0.1]}}, "friction['ffoot'][1] must be >= 0"),
                            ({"wind": {"x": 1}}, "wind must be a number (x-component of the wind"),
                            ({"actuator_strength": -0.5}, "actuator_strength must be >= 0")]:
        with pytest.raises(ValueError) as err:
            gym.make("HalfCheetahXi-v0", **kwargs)
        assert message in str(err.value), (kwargs, str(err.value))


def test_bad_gravity_forms():
    for gravity, message in [([0, -9.81], "needs 3 components"), ({"z": 1}, "or a 3-vector")]:
        with pytest.raises(ValueError, match=message):
            gym.make("InvertedPendulumXi-v0", gravity=gravity)
    with pytest.raises(ValueError, match="unknown geom 'nope' in friction for HalfCheetahXi-v0"):
        gym.make("HalfCheetahXi-v0", friction={"nope": 1.0})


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
                         ("=2", "expected NAME=VALUE"),
                         ("render_mode=1", "unknown physics parameter 'render_mode'.*gravity, mass"),
                         ("max_episode_steps=5", "unknown physics parameter")]:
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
    # Every env (12 Gymnasium MuJoCo, 30 dm_control); the Table 2 variants of five and the dmc
    # suite's of 30; the shift suite's four variants of six Gymnasium and 13 dm_control
    # envs, its two (gravity) of three Gymnasium and seven dm_control envs, and its two
    # (friction) of the three finger tasks.
    assert len(mvc_envs.ENVS) == 12 + 30
    assert len(mvc_envs.ENV_IDS) == 42 + 5 * 2 + 30 * 2 + (6 + 13) * 4 + (3 + 7) * 2 + 3 * 2
    assert mvc_envs.variant_id("HalfCheetahXi-v0", "harder") == "HalfCheetahXi-Harder-v0"
    with pytest.raises(ValueError, match="valid: hard, harder"):
        mvc_envs.variant_id("HalfCheetahXi-v0", "hardest")
    with pytest.raises(ValueError, match="no task for 'Hopper-v5'"):
        mvc_envs.variant_id("Hopper-v5", "hard")


def test_per_geom_friction_below_the_floor_takes_effect():
    def run(**xi):
        env = gym.make("HalfCheetahXi-v0", **xi)
        env.reset(seed=0)
        a = np.full(6, 0.5, dtype=np.float32)
        return np.array([env.step(a)[0] for _ in range(60)])

    feet = {"ffoot": 0.05, "bfoot": 0.05}
    assert not np.array_equal(run(friction=feet), run())
    m = model("HalfCheetahXi-v0", friction=feet)
    assert (m.geom("ffoot").priority[0], m.geom("floor").priority[0]) == (1, 0)
    assert m.geom("ffoot").friction[0] == 0.05 and m.geom("floor").friction[0] == 0.4
    # The scalar form sets every geom alike: no priority needed.
    assert set(model("HalfCheetahXi-v0", friction=0.05).geom_priority) == {0}


def test_set_length_keeps_children_at_their_fraction_along_the_link():
    import mujoco

    from mvc_envs.physics import set_length

    spec = mujoco.MjSpec.from_string("""
    <mujoco><worldbody><body name="link">
      <joint name="j" type="hinge" axis="0 1 0"/>
      <geom name="g" type="capsule" fromto="0 0 0 0 0 1" size="0.05"/>
      <site name="quarter" pos="0 0 0.25"/>
      <body name="middle" pos="0.1 0 0.5"><geom type="sphere" size="0.01"/></body>
      <body name="beyond" pos="0 0 1.2"><geom type="sphere" size="0.01"/></body>
    </body></worldbody></mujoco>""")
    set_length(spec, {"link": 2.0}, {"link": "g"})
    m = spec.compile()
    np.testing.assert_allclose(m.site("quarter").pos, [0, 0, 0.5])
    np.testing.assert_allclose(m.body("middle").pos, [0.1, 0, 1.0])  # the offset across stays
    np.testing.assert_allclose(m.body("beyond").pos, [0, 0, 2.2])  # past the end: with the end
    assert m.geom("g").size[1] == pytest.approx(1.0)


def test_double_pendulum_length_keeps_the_termination_height_meaningful():
    env = gym.make("InvertedDoublePendulumXi-v0", length=0.45)
    env.reset(seed=0)
    _, _, terminated, _, _ = env.step(np.zeros(1, dtype=np.float32))
    assert not terminated  # v5's y <= 1 would end it at once: the upright tip is at 0.9 + lift
    m = env.unwrapped.model
    assert m.body("cart").pos[2] == pytest.approx(0.3)
    data = __import__("mujoco").MjData(m)
    __import__("mujoco").mj_kinematics(m, data)
    assert data.site("tip").xpos[2] == pytest.approx(1.2)
    np.testing.assert_array_equal(model("InvertedDoublePendulumXi-v0").body("cart").pos, [0, 0, 0])


def test_reacher_target_disc_follows_the_arm():
    default = gym.make("ReacherXi-v0").unwrapped
    long = gym.make("ReacherXi-v0", length=0.2).unwrapped
    scale = 0.41 / 0.21
    for seed in range(5):
        default.reset(seed=seed)
        long.reset(seed=seed)
        np.testing.assert_allclose(long.goal, default.goal * scale, rtol=1e-12)
        np.testing.assert_allclose(long.data.qpos[-2:], long.goal)
    assert long.model.joint("target_x").range[1] == pytest.approx(0.27 * scale)
    assert default.model.joint("target_x").range[1] == 0.27


def test_legged_length_edit_keeps_the_robot_on_the_floor():
    import mujoco

    from mvc_envs.physics import lift_reference_height

    hopper = gym.make("HopperXi-v0", length={"leg": 0.7}).unwrapped
    assert hopper.init_qpos[1] == pytest.approx(1.45)  # rootz reads the torso's height
    assert hopper.model.body("torso").pos[2] == pytest.approx(1.45)
    default = gym.make("HopperXi-v0").unwrapped
    rule = ("torso", "")
    assert lift_reference_height(hopper.model, rule) == pytest.approx(
        lift_reference_height(default.model, rule), abs=1e-12)
    human = gym.make("HumanoidXi-v0", length=0.4).unwrapped  # both shins 0.3 -> 0.4
    # The shin stretches about the knee, 0.02 above the capsule's start: the foot, 0.32 below
    # the knee along the shin (past its end), moves by 0.32 x (0.4 / 0.3 - 1), and so does the
    # whole humanoid, up.
    drop = 0.32 * (0.4 / 0.3 - 1)
    assert human.model.body("right_foot").pos[2] == pytest.approx(-0.45 - drop)
    # Up by that drop in the world, less the cosine of the waist's slight tilt.
    assert human.init_qpos[2] == pytest.approx(1.4 + drop, abs=1e-5)
    assert mujoco.MjData(human.model).qpos[2] == human.init_qpos[2]
    assert lift_reference_height(human.model, rule) == pytest.approx(
        lift_reference_height(gym.make("HumanoidXi-v0").unwrapped.model, rule), abs=1e-12)


def test_density_is_read_per_body_as_mass_over_volume(tmp_path):
    import pathlib

    import gymnasium.envs.mujoco as gm

    xml = (pathlib.Path(gm.__file__).parent / "assets" / "inverted_pendulum.xml").read_text()
    # Give the cart a second geom of another density: the body holds their volume-weighted mean.
    xml = xml.replace('<geom name="cart"', '<geom name="cart2" type="sphere" size="0.1" '
                      'density="3000"/>\n<geom name="cart"')
    path = tmp_path / "ip.xml"
    path.write_text(xml)
    env = gym.make("InvertedPendulumXi-v0", xml_file=str(path)).unwrapped
    m = env.model
    sphere = 4 * np.pi * 0.1**3 / 3
    cart_mass = m.body("cart").mass[0]
    box = (cart_mass - 3000 * sphere) / 1000
    assert env.xi["density"]["cart"] == pytest.approx(cart_mass / (box + sphere), rel=1e-12)
    assert 1000 < env.xi["density"]["cart"] < 3000


def test_inputs_mujoco_cannot_build_are_value_errors_that_name_them():
    for env_id, kwargs, message in [
        ("HalfCheetahXi-v0", {"density": 1e-12}, "HalfCheetahXi-v0 with density=1e-12 does not "
         "compile in MuJoCo: mass and inertia of moving bodies must be larger than mjMINVAL"),
        ("PendulumXi-v0", {"length": 1e-9}, "PendulumXi-v0 with length=1e-09 does not compile in "
         "MuJoCo: fromto points too close"),
        ("HalfCheetahXi-v0", {"xml_file": "hopper.xml"}, "hopper.xml lacks an element that this "
         "env's physics parameters name (Invalid name 'bthigh'): an xml_file must keep"),
        ("ReacherXi-Hard-v0", {"mass": 0.1}, "pass the other as None"),
    ]:
        with pytest.raises(ValueError) as info:
            gym.make(env_id, **kwargs)
        assert message in str(info.value), str(info.value)
    # A 0-d array is a number, as a float is.
    assert gym.make("PendulumXi-v0", gravity=np.array(-5.0)).unwrapped.model.opt.gravity[2] == -5.0
    assert gym.make("ReacherXi-Hard-v0", mass=0.1, density=None).unwrapped.xi["mass"] == \
        gym.make("ReacherXi-v0", mass=0.1).unwrapped.xi["mass"]


def test_an_xml_file_without_the_lift_site_is_a_value_error_that_names_it(tmp_path):
    import gymnasium.envs.mujoco as gym_mujoco

    xml = (Path(gym_mujoco.__file__).parent / "assets" / "inverted_double_pendulum.xml").read_text()
    path = tmp_path / "no_tip.xml"
    path.write_text(xml.replace('<site name="tip" pos="0 0 .6" size="0.01 0.01"/>', ""))
    with pytest.raises(ValueError) as info:
        gym.make("InvertedDoublePendulumXi-v0", xml_file=str(path))
    assert f"{path} lacks an element that this env's physics parameters name (Invalid name " \
           "'tip')" in str(info.value)


def test_a_geoms_friction_at_its_own_value_keeps_its_contacts_as_they_were():
    # Hopper's foot has condim 1 and friction 2, the floor condim 3: their contact has condim 3.
    # A per-geom friction raises the foot's priority, so its condim must rise with it; at the
    # foot's own friction the contacts, and so the rollout, are then the default ones exactly.
    def rollout(env):
        env.reset(seed=0)
        rng = np.random.default_rng(0)
        return np.array([env.step(rng.uniform(-1, 1, 3).astype(np.float32))[0] for _ in range(100)])

    default = gym.make("HopperXi-v0")
    edited = gym.make("HopperXi-v0", friction={"foot_geom": 2.0})
    assert default.unwrapped.model.geom("foot_geom").condim[0] == 1
    assert edited.unwrapped.model.geom("foot_geom").condim[0] == 3
    assert edited.unwrapped.model.geom("foot_geom").priority[0] > 0
    np.testing.assert_array_equal(rollout(default), rollout(edited))
    lower = rollout(gym.make("HopperXi-v0", friction={"foot_geom": 0.2}))
    assert not np.array_equal(rollout(default), lower)


def test_same_physics_compares_the_entries_both_hold():
    from mvc_envs import same_physics

    pend = gym.make("PendulumXi-v0").unwrapped.xi
    assert same_physics(pend, {**pend, "mass": {"rod": 1.0 + 1e-12}})
    assert not same_physics(pend, {**pend, "mass": {"rod": 1.0 + 1e-6}})
    assert not same_physics(pend, gym.make("PendulumXi-Hard-v0").unwrapped.xi)
    # An entry one side lacks (a parameter an older version read back) is not a difference.
    assert same_physics({**pend, "friction": {"rod": 1.0}}, pend)
    assert same_physics(None, pend) and same_physics(pend, None)


@pytest.mark.parametrize("request_", [
    {"actuator_strength": 0.5}, {"actuator_strength": {"bthigh": 2.0}}, {"stiffness": 3.0},
    {"stiffness": {"fshin": 7.0}}, {"solref": 0.05}, {"solref": {"ffoot": [0.03, 0.8]}},
    {"wind": [1.0, 2.0, 0.0], "medium_density": 1.2}, {"viscosity": 0.2},
    {"friction": {"ffoot": [0.5, 0.2, 0.2]}}, {"friction": [0.6, 0.01, 0.002]},
])
def test_a_live_edit_of_the_new_parameters_is_the_recompiled_model(request_):
    def scaled(value, f=0.7):
        if isinstance(value, dict):
            return {k: scaled(v, f) for k, v in value.items()}
        return [x * f for x in value] if isinstance(value, list) else value * f

    recompiled = gym.make("HalfCheetahXi-v0", **request_).unwrapped
    env = gym.make("HalfCheetahXi-v0", **scaled(request_)).unwrapped
    assert env.update_xi(request_) is True  # in place
    fields = [f for f in dir(recompiled.model) if not f.startswith("_")
              and isinstance(getattr(recompiled.model, f), np.ndarray) and f != "actuator_acc0"]
    for field in fields:
        np.testing.assert_array_equal(getattr(env.model, field), getattr(recompiled.model, field), field)
    # |M^-1 moment| scales with the gear: to rounding, as the compiler computes it afresh.
    np.testing.assert_allclose(env.model.actuator_acc0, recompiled.model.actuator_acc0, rtol=1e-15)
    for name in ("wind", "viscosity", "density"):
        assert np.array_equal(getattr(env.model.opt, name), getattr(recompiled.model.opt, name))
    assert env.xi == recompiled.xi


def test_timestep_keeps_the_env_step_and_refuses_what_does_not_divide_it():
    fine = gym.make("HopperXi-v0", timestep=0.001).unwrapped
    assert (fine.frame_skip, fine.dt, fine.model.opt.timestep) == (8, 0.008, 0.001)
    coarse = gym.make("HopperXi-v0", timestep=0.004).unwrapped
    assert (coarse.frame_skip, coarse.dt) == (2, 0.008)
    with pytest.raises(ValueError, match="does not divide HopperXi-v0's step of 0.008 s"):
        gym.make("HopperXi-v0", timestep=0.003)
    dmc = gym.make("dmc/CheetahRunXi-v0", timestep=0.005).unwrapped
    assert dmc._env.control_timestep() == 0.01 and dmc._env._n_sub_steps == 2
    with pytest.raises(ValueError, match="timesteps differ"):
        mvc_envs.make_vec("HopperXi-v0", xis=[{}, {"timestep": 0.001}])
