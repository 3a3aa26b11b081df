"""Every accepted physics parameter changes the physics, in every env, in both of its forms.

For each env and each parameter it accepts: the scalar form, and one entry of the mapping form,
each give a seeded rollout that differs from the default one, and the compiled model holds the
requested value. Parameters that cannot act are refused, with the reason.
"""

import gymnasium as gym
import numpy as np
import pytest

import mvc_envs
from mvc_envs.physics import colliding_geoms

STEPS = 40


START_SEEDS = {"dmc/FingerSpinXi-v0": 5}
"""The finger touches the spinner from some starts only: from seed 3's, not within 400 random
steps; from seed 5's, at step 6. Friction acts only through such a contact."""


def rollout(env_id: str, **xi) -> tuple[np.ndarray, gym.Env]:
    """A seeded rollout's observations, and the env it ran on (its physics as made)."""
    env = gym.make(env_id, **xi)
    obs, _ = env.reset(seed=START_SEEDS.get(env_id, 3))
    rng = np.random.default_rng(0)
    out = [obs]
    for _ in range(STEPS):
        a = rng.uniform(env.action_space.low, env.action_space.high).astype(np.float32)
        obs, _, term, trunc, _ = env.step(a)
        out.append(obs)
        if term or trunc:
            break
    return np.concatenate(out), env.unwrapped


FRICTION_FACTORS = {"dmc/QuadrupedWalkXi-v0": 2.0, "dmc/QuadrupedRunXi-v0": 2.0}
"""A contact's friction is the larger of its two geoms': the quadruped's toes (1.5) touch the floor
(1), so 1.5 x the floor's friction would leave every contact at 1.5."""


def changed(default: float, factor: float = 1.5) -> float:
    return factor * default if default else 0.5


def first(value):
    """A value's scalar form: a vector's first component (friction's sliding, solref's time
    constant)."""
    return value[0] if isinstance(value, list) else value


def covered_ids() -> list[str]:
    """One id per model and schema: a dm_control domain's tasks (cartpole's balance, swingup and
    their sparse forms) share both, and so what a parameter does to the model; their tasks
    differ in rewards and start states only (``test_a_domains_tasks_share_its_model``)."""
    seen, ids = set(), []
    for env_id in mvc_envs.ENVS:
        env = gym.make(env_id).unwrapped
        key = (id(env.physics), env.fullpath)
        if key not in seen:
            seen.add(key)
            ids.append(env_id)
    return ids


def cases():
    for env_id in covered_ids():
        env = gym.make(env_id).unwrapped
        for param in env.physics.params:
            default = env.default_xi[param]
            if param == "gravity":
                yield env_id, param, "scalar", (-9.81 if default == 0 else changed(default))
                continue
            if param == "wind":  # the x-component, blowing in air
                yield env_id, param, "scalar", 2.0
                yield env_id, param, "vector", [0.0, 1.0, -1.0]
                continue
            if param == "timestep":  # a finer one: the env step keeps its duration
                yield env_id, param, "scalar", default / 2
                continue
            if not isinstance(default, dict):
                yield env_id, param, "scalar", changed(default)
                continue
            # A scalar: the value the scalar form's elements share (or the first one's) x 1.5.
            factor = FRICTION_FACTORS.get(env_id, 1.5) if param == "friction" else 1.5
            yield env_id, param, "scalar", changed(first(next(iter(default.values()))), factor)
            name = next(iter(default))
            yield env_id, param, "entry", {name: changed(first(default[name]), factor)}
            if param in ("friction", "solref"):  # the whole vector of one element
                vector = list(np.asarray(env.model.geom_friction if param == "friction"
                                         else env.model.geom_solref)[env.model.geom(name).id])
                yield env_id, param, "vector", {name: [changed(v, factor) for v in vector]}


CASES = list(cases())
REFERENCE: dict[str, tuple[np.ndarray, gym.Env]] = {}


@pytest.mark.parametrize(("env_id", "param", "form", "value"), CASES,
                         ids=[f"{e}-{p}-{f}" for e, p, f, _ in CASES])
def test_parameter_changes_the_rollout_and_reaches_the_model(env_id, param, form, value):
    if env_id not in REFERENCE:
        REFERENCE[env_id] = rollout(env_id)
    changed_rollout, env = rollout(env_id, **{param: value})
    reference, default_env = REFERENCE[env_id]
    assert changed_rollout.shape != reference.shape or not np.array_equal(
        changed_rollout, reference), f"{param}={value} changes nothing in {env_id}"
    xi, schema, model = env.xi, env.physics, env.model
    if param == "gravity":
        assert xi["gravity"] == value and model.opt.gravity[2] == value
    elif param == "wind":
        wind = value if isinstance(value, list) else [value, 0.0, 0.0]
        assert xi["wind"] == wind and model.opt.wind.tolist() == wind
        assert xi["medium_density"] == model.opt.density == mvc_envs.xi.AIR_DENSITY
    elif param in ("viscosity", "medium_density", "timestep"):
        field = {"medium_density": "density"}.get(param, param)
        assert xi[param] == getattr(model.opt, field) == value
        if param == "timestep":
            assert env.dt == default_env.dt  # the env step keeps its duration
    elif form in ("entry", "vector"):
        [(name, v)] = value.items()
        got = xi[param][name]
        if isinstance(v, list):
            np.testing.assert_allclose(got, v, rtol=1e-12)
        else:
            assert first(got) == pytest.approx(v, rel=1e-12)
    elif param == "mass":
        bodies = schema.mass_bodies or list(xi["mass"])
        total = sum(xi["mass"][b] for b in bodies) if schema.mass_bodies else model.body_mass.sum()
        assert total == pytest.approx(value, rel=1e-12)
    elif param == "length":
        for link in schema.length_bodies or schema.links:
            assert xi["length"][link] == pytest.approx(value, rel=1e-12)
    elif param == "friction":
        np.testing.assert_array_equal(model.geom_friction[:, 0], value)
    elif param == "damping":
        assert set(xi["damping"].values()) == {value}
    elif param == "density":
        assert xi["density"] == pytest.approx(dict.fromkeys(xi["density"], value), rel=1e-12)
    elif param == "actuator_strength":
        np.testing.assert_allclose(model.actuator_gear[:, 0],
                                   value * default_env.model.actuator_gear[:, 0], rtol=1e-15)
    elif param in ("stiffness", "armature"):
        assert set(xi[param].values()) == {value}
    elif param == "solref":
        np.testing.assert_array_equal(model.geom_solref[:, 0], value)


def test_a_domains_tasks_share_its_model():
    # build_model is a function of the model file, the schema and the request alone: ids that
    # share the first two get the same model from the same keywords.
    covered = {}
    for env_id in {e for e, *_ in CASES}:
        env = gym.make(env_id).unwrapped
        covered[(id(env.physics), env.fullpath)] = env_id
    for env_id in mvc_envs.ENVS:
        env = gym.make(env_id).unwrapped
        if covered[(id(env.physics), env.fullpath)] == env_id:
            continue  # the covered id itself
        twin = gym.make(covered[(id(env.physics), env.fullpath)]).unwrapped
        assert env.physics is twin.physics and env.default_xi == twin.default_xi, env_id
        request = {"gravity": -12.0} if "gravity" in env.physics.params else {"damping": 0.3}
        a, b = (gym.make(e, **request).unwrapped.model for e in (env_id, twin.spec.id))
        assert all(np.array_equal(getattr(a, f), getattr(b, f))
                   for f in ("body_mass", "dof_damping", "geom_friction", "geom_size")), env_id
        assert np.array_equal(a.opt.gravity, b.opt.gravity)


def test_every_env_is_covered_and_refusals_say_why():
    assert {e for e, *_ in CASES} == set(covered_ids())
    for env_id in mvc_envs.ENVS:
        env = gym.make(env_id).unwrapped
        schema = env.physics
        # friction and contact softness are offered exactly where some geom can collide.
        assert ("friction" in schema.params) == bool(colliding_geoms(env.model)), env_id
        assert ("solref" in schema.params) == bool(colliding_geoms(env.model)), env_id
        for param, reason in schema.refused.items():
            with pytest.raises(ValueError, match=f"{param} cannot change the physics of {env_id}: "):
                gym.make(env_id, **{param: 1.0})
            assert reason


def test_refused_parameters():
    refused = {e: set(gym.make(e).unwrapped.physics.refused) for e in mvc_envs.ENVS}
    assert {e: r for e, r in refused.items() if r} == {
        "PendulumXi-v0": {"timestep", "solref"},
        "ReacherXi-v0": {"gravity", "friction", "solref"},
        "InvertedPendulumXi-v0": {"friction", "solref"},
        "InvertedDoublePendulumXi-v0": {"friction", "solref"},
        "SwimmerXi-v0": {"gravity", "friction", "solref"},
        "PusherXi-v0": {"friction", "solref"},
        "dmc/PendulumSwingupXi-v0": {"friction", "density", "solref"},
        "dmc/CartpoleBalanceXi-v0": {"friction", "density", "solref"},
        "dmc/CartpoleSwingupXi-v0": {"friction", "density", "solref"},
        "dmc/AcrobotSwingupXi-v0": {"friction", "density", "solref"},
        "dmc/AcrobotSwingupSparseXi-v0": {"friction", "density", "solref"},
        "dmc/CartpoleBalanceSparseXi-v0": {"friction", "density", "solref"},
        "dmc/CartpoleSwingupSparseXi-v0": {"friction", "density", "solref"},
        "dmc/ReacherEasyXi-v0": {"gravity", "friction", "solref"},
        "dmc/ReacherHardXi-v0": {"gravity", "friction", "solref"},
        "dmc/PointMassEasyXi-v0": {"gravity", "friction", "density", "solref"},
        "dmc/FingerSpinXi-v0": {"gravity"},
        "dmc/FingerTurnEasyXi-v0": {"gravity"},
        "dmc/FingerTurnHardXi-v0": {"gravity"},
        "dmc/FishUprightXi-v0": {"gravity", "friction", "density", "solref"},
        "dmc/FishSwimXi-v0": {"gravity", "friction", "density", "solref"},
        "dmc/SwimmerSwimmer6Xi-v0": {"gravity", "friction", "density", "solref"},
        "dmc/SwimmerSwimmer15Xi-v0": {"gravity", "friction", "density", "solref"},
    }
