"""Schedules of changing physics, and live edits of the compiled model that equal a recompile."""

import copy
import itertools

import gymnasium as gym
import mujoco
import numpy as np
import pytest

from mvc_envs import RandomizedXi, Schedule, ScheduledXi, Uniform, flatten_xi
from mvc_envs.physics import CLOSED_FORM_MIN_DOFS, ScaledMassConstants, model_facts


def run(schedule: Schedule, n: int, seed: int = 0) -> list[float]:
    rng = np.random.default_rng(seed)
    value, direction = schedule.first(rng)
    out = [value]
    for _ in range(n):
        value, direction = schedule.advance(value, direction, rng)
        out.append(value)
    return out


def test_schedule_kinds():
    assert run(Schedule("constant", 1.0, 0.0, 2.0, std=0.5), 5) == [1.0] * 6
    walk = run(Schedule("random_walk", 1.0, 0.0, 2.0, std=0.3), 50)
    assert min(walk) >= 0.0 and max(walk) <= 2.0 and len(set(walk)) > 10
    steps = np.diff(walk)  # a walk: small steps of both signs, not fresh uniform draws
    assert np.abs(steps).max() < 4 * 0.3 and (steps > 0).sum() > 10 and (steps < 0).sum() > 10
    up = run(Schedule("drift_pos", 0.0, -1.0, 1.0, std=0.2), 40)
    assert all(b >= a for a, b in itertools.pairwise(up)) and up[-1] == 1.0
    down = run(Schedule("drift_neg", 0.0, -1.0, 1.0, std=0.2), 40)
    assert all(b <= a for a, b in itertools.pairwise(down)) and down[-1] == -1.0
    cyc = run(Schedule("cyclic_pos", 0.0, -1.0, 1.0, std=0.3), 60)
    drops = [i for i, (a, b) in enumerate(itertools.pairwise(cyc)) if b < a]
    assert drops and all(cyc[i + 1] == 0.0 for i in drops)  # back to start, never below it
    cneg = run(Schedule("cyclic_neg", 0.0, -1.0, 1.0, std=0.3), 60)
    rises = [i for i, (a, b) in enumerate(itertools.pairwise(cneg)) if b > a]
    assert len(rises) >= 3 and all(cneg[i + 1] == 0.0 for i in rises)  # back to start, never above
    assert max(cneg) == 0.0 and -1.0 <= min(cneg) < -0.5
    uni = run(Schedule("uniform", 0.0, -1.0, 1.0), 50)
    assert -1.0 <= min(uni[1:]) and max(uni[1:]) <= 1.0 and len(set(uni)) == 51
    # Same generator state, same values.
    assert run(Schedule("random_walk", 1.0, 0.0, 2.0, std=0.3), 20, seed=4) == run(
        Schedule("random_walk", 1.0, 0.0, 2.0, std=0.3), 20, seed=4)


def test_saw_wave_drifts_up_to_max_then_down_to_min_and_back():
    saw = run(Schedule("saw_wave", 0.0, -1.0, 1.0, std=0.2), 200)
    steps = np.sign(np.diff(saw))
    # Up until max, then down until min, then up again: runs of one sign, turning at the bounds.
    turns = [i + 1 for i in range(len(steps) - 1) if steps[i] * steps[i + 1] < 0]
    assert len(turns) >= 3
    assert steps[0] > 0 and saw[turns[0]] == 1.0 and saw[turns[1]] == -1.0 and saw[turns[2]] == 1.0
    assert all(saw[t] in (-1.0, 1.0) for t in turns)


@pytest.mark.parametrize(("args", "message"), [
    (("sine", 0.0, -1.0, 1.0), "unknown schedule 'sine'; valid: constant, random_walk"),
    (("uniform", 2.0, -1.0, 1.0), "min <= start <= max"),
    (("uniform", 0.0, -1.0, 1.0, -0.1), "std must be >= 0"),
    (("uniform", float("nan"), -1.0, 1.0), "finite numbers"),
])
def test_bad_schedules(args, message):
    with pytest.raises(ValueError, match=message):
        Schedule(*args)


def test_every_period_episodes_reproducible_from_the_seed_and_in_the_model():
    schedules = {"gravity": Schedule("drift_neg", -9.81, -20.0, -5.0, std=1.0),
                 "damping.bthigh": Schedule("uniform", 6.0, 3.0, 12.0)}
    env = ScheduledXi(gym.make("HalfCheetahXi-v0"), schedules, period=2)
    values = [env.reset(seed=7 if i == 0 else None)[1]["xi"] for i in range(6)]
    assert values[0] == {"gravity": -9.81, "damping.bthigh": 6.0}
    # Changes at episodes 2 and 4 only.
    assert values[0] == values[1] != values[2] == values[3] != values[4] == values[5]
    assert values[4]["gravity"] < values[2]["gravity"] < -9.81
    model = env.unwrapped.model
    assert model.opt.gravity[2] == values[5]["gravity"] == env.unwrapped.xi["gravity"]
    assert model.dof_damping[model.joint("bthigh").dofadr[0]] == values[5]["damping.bthigh"]
    again = ScheduledXi(gym.make("HalfCheetahXi-v0"), schedules, period=2)
    assert [again.reset(seed=7 if i == 0 else None)[1]["xi"] for i in range(6)] == values


def test_within_an_episode_changes_edit_the_live_model():
    env = ScheduledXi(gym.make("HopperXi-v0"), {
        "gravity": Schedule("drift_neg", -9.81, -30.0, -9.81, std=0.5),
        "mass.torso": Schedule("drift_pos", 3.0, 3.0, 10.0, std=0.5),
        "friction.floor": Schedule("random_walk", 1.0, 0.1, 2.0, std=0.1),
    }, every_steps=5)
    model = env.unwrapped.model
    env.reset(seed=0)
    a = np.zeros(3, dtype=np.float32)
    seen = [env.step(a)[4]["xi"] for _ in range(12)]
    assert seen[3] == seen[0] != seen[4] == seen[8] != seen[9]  # changes after steps 5 and 10
    assert env.unwrapped.model is model  # edited in place, never recompiled
    assert model.opt.gravity[2] == seen[-1]["gravity"] < -9.81
    assert model.body("torso").mass[0] == pytest.approx(seen[-1]["mass.torso"], rel=1e-12)
    assert model.geom("floor").friction[0] == seen[-1]["friction.floor"]
    with pytest.raises(ValueError, match="length cannot change within an episode.*live-editable: "
                       "gravity, damping, friction, mass"):
        ScheduledXi(gym.make("HopperXi-v0"), {"length": Schedule("constant", 0.5, 0.4, 0.6)},
                    every_steps=5)


def test_the_scalar_mass_index_selects_the_bodies_the_scalar_mass_scales():
    from dataclasses import replace

    from mvc_envs.physics import model_facts

    ant = gym.make("AntXi-v0").unwrapped
    facts = model_facts(ant.fullpath, ant.physics)
    # Every body but the world, the unnamed lower legs included: consecutive ids, a slice.
    assert facts.scalar_mass_ids == tuple(range(1, ant.model.nbody))
    assert facts.scalar_mass_index == slice(1, ant.model.nbody)
    gaps = replace(facts, scalar_mass_ids=(1, 3, 4))
    np.testing.assert_array_equal(gaps.scalar_mass_index, [1, 3, 4])
    np.testing.assert_array_equal(ant.model.body_mass[gaps.scalar_mass_index],
                                  ant.model.body_mass[[1, 3, 4]])


FIELDS_EXACT = ("opt.gravity", "dof_damping", "geom_friction", "geom_priority", "geom_condim")
INVERSE_WEIGHTS = ("body_invweight0", "dof_invweight0", "tendon_invweight0", "actuator_acc0")
"""What M^-1 at qpos0 sets: the closed forms of a scalar mass give them to 1e-12, not 2e-15."""
MASS_CONSTANTS = (*INVERSE_WEIGHTS, "dof_M0", "body_subtreemass", "cam_poscom0", "light_poscom0")


@pytest.mark.parametrize(("env_id", "base", "change"), [
    ("HalfCheetahXi-v0", {"gravity": -12.0, "friction": {"ffoot": 0.3}, "damping": 2.0},
     {"gravity": -17.0, "friction": {"ffoot": 0.1}, "damping": 3.5}),
    ("HumanoidXi-v0", {"gravity": [0.5, 0.0, -9.0], "friction": 0.8}, {"gravity": [0.0, 1.0, -11.0],
                                                                     "friction": 1.3}),
    ("HumanoidXi-v0", {"mass": {"right_thigh": 5.0}, "length": 0.35},
     {"mass": {"right_thigh": 8.0}, "length": 0.35}),
    ("AntXi-v0", {"mass": 1.0}, {"mass": 2.5}),
    ("HumanoidXi-v0", {"mass": 30.0}, {"mass": 55.0}),
    ("PendulumXi-v0", {"mass": 1.5}, {"mass": 2.0}),
])
def test_live_edit_equals_a_recompile(env_id, base, change):
    live = gym.make(env_id, **base).unwrapped
    model = live.model
    assert live.update_xi(change)
    assert live.model is model
    fresh = gym.make(env_id, **change).unwrapped
    flat, expected = flatten_xi(live.xi), flatten_xi(fresh.xi)
    assert flat.keys() == expected.keys()
    for key, value in expected.items():
        assert flat[key] == pytest.approx(value, rel=1e-12), key
    closed_form = bool(live._editor.scaled_mass)
    assert closed_form == (isinstance(change.get("mass"), float) and model.nv >= CLOSED_FORM_MIN_DOFS)
    for name in dir(fresh.model):
        value = getattr(fresh.model, name)
        if name == "body_iquat":  # a principal frame, the same rotation at either sign
            value = np.where((value * model.body_iquat).sum(1, keepdims=True) < 0, -value, value)
        if isinstance(value, np.ndarray) and value.dtype == np.float64 and name != "bvh_aabb":
            rtol = 1e-12 if closed_form and name in INVERSE_WEIGHTS else 2e-15
            np.testing.assert_allclose(getattr(model, name), value, rtol=rtol, atol=1e-15,
                                       err_msg=name)
    if "mass" not in change:  # gravity, damping and friction: bit for bit
        np.testing.assert_array_equal(model.opt.gravity, fresh.model.opt.gravity)
        for name in FIELDS_EXACT[1:]:
            np.testing.assert_array_equal(getattr(model, name), getattr(fresh.model, name))
    assert (model.stat.meanmass, model.stat.meaninertia) == pytest.approx(
        (fresh.model.stat.meanmass, fresh.model.stat.meaninertia), rel=1e-14)
    # The same rollout, to rounding.
    live.reset(seed=1)
    fresh.reset(seed=1)
    for _ in range(20):
        a = np.full(live.action_space.shape, 0.2, dtype=np.float32)
        np.testing.assert_allclose(live.step(a)[0], fresh.step(a)[0], rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("env_id", ["HumanoidXi-v0", "Walker2dXi-v0", "InvertedPendulumXi-v0",
                                    "PusherXi-v0", "dmc/CartpoleSwingupXi-v0"])
def test_a_scalar_mass_in_closed_form_equals_mj_setconst(env_id):
    # The Humanoid (what the editor uses them for), and the closed forms' other cases: a 2-D
    # walker, a pole scaled on an unscaled cart (M_s singular), simple bodies left unscaled
    # (Pusher's object and goal), cameras that follow a subtree of scaled and other bodies.
    env = gym.make(env_id).unwrapped
    model = env.model
    constants = ScaledMassConstants.build(model, model_facts(env.fullpath, env.physics).scalar_mass_index)
    before = {name: getattr(model, name).copy() for name in MASS_CONSTANTS}
    constants.apply(constants.base_total)  # F = 1: every field as the compiler left it
    for name in MASS_CONSTANTS:  # (a norm numpy sums in another order than MuJoCo: 1 ulp)
        np.testing.assert_allclose(getattr(model, name), before[name], err_msg=name,
                                   rtol=2.3e-16 if name == "actuator_acc0" else 0, atol=0)
    for factor in (0.3, 1.7, 4.0):
        constants.apply(constants.base_total * factor)
        assert model.body_mass[constants.ids].sum() == pytest.approx(constants.base_total * factor)
        reference = copy.deepcopy(model)
        mujoco.mj_setConst(reference, mujoco.MjData(reference))
        for name in MASS_CONSTANTS:
            np.testing.assert_allclose(getattr(model, name), getattr(reference, name), rtol=1e-12,
                                       atol=1e-15, err_msg=f"{name} at {factor}")
        assert not np.array_equal(model.dof_invweight0, before["dof_invweight0"])


def test_update_xi_merges_a_partial_request_and_never_rebuilds_silently():
    env = gym.make("PendulumXi-v0", mass=2, length=2).unwrapped
    model = env.model
    # Keywords or a mapping, merged over the request: mass and length stay (was: False, and
    # mass and length silently back to 1).
    assert env.update_xi(gravity=-5) is True and env.model is model
    assert (env.xi["mass"], env.xi["length"], env.xi["gravity"]) == ({"rod": 2.0}, {"rod": 2.0}, -5.0)
    assert env.update_xi({"damping": 0.1}, mass=3) is True
    assert env.xi_request == {"mass": 3, "length": 2, "gravity": -5, "damping": 0.1}
    # A change that needs a recompile says so, and changes nothing, unless rebuild=True.
    with pytest.raises(ValueError, match="changing length of PendulumXi-v0 this way needs the model "
                                         "recompiled.*pass rebuild=True"):
        env.update_xi(length=1.5)
    assert env.xi["length"] == {"rod": 2.0} and env.model is model
    assert env.update_xi(length=1.5, gravity=None, rebuild=True) is False and env.model is not model
    assert env.xi["length"] == {"rod": 1.5} and env.xi["gravity"] == -10.0 and env.xi["mass"] == {"rod": 3.0}


def test_update_xi_recompiles_when_the_structure_changes():
    env = gym.make("HalfCheetahXi-v0", gravity=-12.0).unwrapped
    model = env.model
    assert env.update_xi({"damping": {"bthigh": 8.0}})  # a new live parameter: in place
    assert env.model is model and env.xi["damping"]["bthigh"] == 8.0
    assert env.update_xi({"damping": {"bshin": 8.0}})  # another element: merged, in place
    assert env.xi["damping"]["bthigh"] == 8.0 and env.xi["damping"]["bshin"] == 8.0
    fresh = gym.make("HalfCheetahXi-v0", gravity=-12.0, damping={"bthigh": 8.0, "bshin": 8.0}).unwrapped
    assert env.xi == fresh.xi
    assert not env.update_xi({"density": 500.0}, rebuild=True)
    assert env.model is not model
    with pytest.raises(ValueError, match=r"damping\['bshin'\] must be >= 0"):
        env.update_xi({"damping": {"bshin": -1.0}})
    assert env.xi["damping"]["bshin"] == 8.0
    with pytest.raises(ValueError, match="changing friction of HalfCheetahXi-v0 this way needs the model"):
        env.update_xi(friction={"ffoot": 0.2})  # a per-geom friction raises priorities at build
    clone = __import__("pickle").loads(__import__("pickle").dumps(env))
    assert clone.xi == env.xi


def test_randomized_xi_edits_the_live_model_when_it_can():
    env = RandomizedXi(gym.make("InvertedPendulumXi-v0"), {"gravity": Uniform(-15, -5),
                                                          "mass.pole": Uniform(3, 8)})
    env.reset(seed=0)
    model = env.unwrapped.model
    for _ in range(3):
        draw = env.reset()[1]["xi"]
        assert env.unwrapped.model is model
        assert model.opt.gravity[2] == draw["gravity"]
        assert model.body("pole").mass[0] == pytest.approx(draw["mass.pole"], rel=1e-12)
    stretched = RandomizedXi(gym.make("InvertedPendulumXi-v0"), {"length": Uniform(0.4, 0.8)})
    model = stretched.unwrapped.model
    # The model was built with seed 0's draw, which reset(seed=0) would keep as it is.
    for seed in (1, 2):
        draw = stretched.reset(seed=seed)[1]["xi"]["length"]
        assert stretched.unwrapped.model is not model  # a new length needs a recompile
        model = stretched.unwrapped.model
        # The rebuilt pole is the drawn length: a capsule of half-length draw / 2.
        assert stretched.unwrapped.xi["length"]["pole"] == pytest.approx(draw, rel=1e-9)
        assert model.geom("cpole").size[1] == pytest.approx(draw / 2, rel=1e-9)
    assert mujoco.MjData(model).qpos.shape == (2,)


def test_xi_observation_follows_changes_within_an_episode():
    from mvc_envs import XiObservation

    env = XiObservation(ScheduledXi(gym.make("InvertedPendulumXi-v0"), {
        "gravity": Schedule("drift_neg", -9.81, -30.0, -9.81, std=1.0)}, every_steps=2),
        keys=["gravity"])
    obs, _ = env.reset(seed=0)
    assert obs[-1] == 1.0
    a = np.zeros(1, dtype=np.float32)
    first, second = env.step(a)[0][-1], env.step(a)[0][-1]
    assert first == 1.0 and second == pytest.approx(env.unwrapped.model.opt.gravity[2] / -9.81)
    assert second > 1.0
