"""Per-reset randomisation, xi in the observation, and one xi per sub-env."""

import gymnasium as gym
import numpy as np
import pytest

from mvc_envs import (
    Choice,
    LogUniform,
    RandomizedXi,
    Schedule,
    ScheduledXi,
    Uniform,
    XiObservation,
    make_vec,
)
from mvc_envs.wrappers import XI_STREAM


def test_same_seed_same_draws_and_the_draw_reaches_the_model():
    dists = {"mass": Uniform(0.5, 2.0), "damping.hinge": LogUniform(0.01, 1.0),
             "gravity": Choice([-9.81, -15.0])}
    a = RandomizedXi(gym.make("PendulumXi-v0"), dists)
    b = RandomizedXi(gym.make("PendulumXi-v0"), dists)
    draws_a = [a.reset(seed=s)[1]["xi"] for s in (1, 2, 1)]
    draws_b = [b.reset(seed=s)[1]["xi"] for s in (1, 2, 1)]
    assert draws_a == draws_b
    assert draws_a[0] == draws_a[2] != draws_a[1]
    a.reset(seed=5)
    obs_a = a.reset(seed=5)
    obs_b = b.reset(seed=5)
    np.testing.assert_array_equal(obs_a[0], obs_b[0])
    draw = obs_a[1]["xi"]
    model = a.unwrapped.model
    assert model.body("rod").mass[0] == pytest.approx(draw["mass"], rel=1e-12)
    assert model.dof_damping[0] == pytest.approx(draw["damping.hinge"], rel=1e-12)
    assert model.opt.gravity[2] == draw["gravity"]
    assert 0.5 <= draw["mass"] <= 2.0 and 0.01 <= draw["damping.hinge"] <= 1.0


def test_unseeded_resets_keep_drawing_and_base_keywords_stay():
    env = RandomizedXi(gym.make("HalfCheetahXi-v0", gravity=-20), {"damping.bthigh": Uniform(5, 15)})
    env.reset(seed=0)
    first = env.unwrapped.xi["damping"]["bthigh"]
    env.reset()
    assert env.unwrapped.xi["damping"]["bthigh"] != first
    assert env.unwrapped.xi["gravity"] == -20.0
    obs, *_ = env.step(env.action_space.sample())
    assert obs.shape == (17,)


def test_randomizer_rejects_bad_keys_at_construction():
    with pytest.raises(ValueError, match="unknown joint 'rootx'"):
        RandomizedXi(gym.make("HalfCheetahXi-v0"), {"damping.rootx": Uniform(0, 1)})
    with pytest.raises(ValueError, match="not an mvc_envs Xi env"):
        RandomizedXi(gym.make("Pendulum-v1"), {"mass": Uniform(1, 2)})
    with pytest.raises(ValueError, match="low > 0"):
        LogUniform(0.0, 1.0)


def test_xi_observation_is_ones_at_default_and_tracks_changes():
    env = XiObservation(gym.make("PendulumXi-v0"), keys=["mass", "length"])
    assert env.keys == ["mass.rod", "length.rod"]
    assert env.observation_space.shape == (5,)
    obs, _ = env.reset(seed=0)
    np.testing.assert_array_equal(obs[3:], [1.0, 1.0])
    rand = XiObservation(RandomizedXi(gym.make("PendulumXi-v0"), {"mass": Choice([3.0])}), keys=["mass"])
    obs, _ = rand.reset(seed=0)
    assert obs[3] == 3.0
    obs, *_ = rand.step(np.zeros(1, dtype=np.float32))
    assert obs[3] == 3.0 and rand.observation_space.contains(obs)
    with pytest.raises(ValueError, match="unknown xi keys"):
        XiObservation(gym.make("PendulumXi-v0"), keys=["density"])
    # The columns follow the order asked for, and are named.
    env = XiObservation(gym.make("PendulumXi-v0", mass=2.0, length=0.5), keys=["length", "mass"])
    assert env.columns == ["length.rod", "mass.rod"]
    obs, _ = env.reset(seed=0)
    np.testing.assert_allclose(obs[3:], [0.5, 2.0])


def test_make_vec_one_xi_per_sub_env():
    vec = make_vec("InvertedPendulumXi-v0", xis=[{}, {"gravity": -15.0}, {"gravity": -20.0, "damping": 2.0}])
    assert vec.num_envs == 3
    gravities = [e.unwrapped.xi["gravity"] for e in vec.envs]
    assert gravities == [-9.81, -15.0, -20.0]
    obs, _ = vec.reset(seed=0)
    assert obs.shape == (3, 4)
    with pytest.raises(ValueError, match="mass must be > 0"):
        make_vec("PendulumXi-v0", xis=[{"mass": -1.0}])


def test_the_draw_is_not_the_start_states_random_number():
    # The env's start state comes from the reset seed's own stream; the draw from another one.
    env = RandomizedXi(gym.make("PendulumXi-v0"), {"mass": Uniform(0.5, 2.0)})
    plain = gym.make("PendulumXi-v0")
    masses, angles = [], []
    for seed in range(100):
        obs, info = env.reset(seed=seed)
        np.testing.assert_array_equal(obs, plain.reset(seed=seed)[0])  # the start state is kept
        assert info["xi"]["mass"] == Uniform(0.5, 2.0).sample(np.random.default_rng([seed, XI_STREAM]))
        masses.append(info["xi"]["mass"])
        angles.append(np.arctan2(obs[1], obs[0]))
    # Before, mass and angle were one uniform number twice: a correlation of 1 - 1e-14.
    assert abs(np.corrcoef(masses, angles)[0, 1]) < 0.3


@pytest.mark.parametrize(("env_id", "kwargs", "key", "check"), [
    # A variant's scalar damping (2 on every joint) stays on the joints the draw does not name.
    ("InvertedPendulumXi-Harder-v0", {}, "damping.hinge",
     lambda xi, d: xi["damping"] == {"slider": 2.0, "hinge": d}),
    # mass=20 is a total: the other bodies keep their share of it, the torso takes the draw.
    ("HalfCheetahXi-v0", {"mass": 20.0}, "mass.torso",
     lambda xi, d: {k: v for k, v in xi["mass"].items() if k != "torso"} == {
         k: v for k, v in gym.make("HalfCheetahXi-v0", mass=20.0).unwrapped.xi["mass"].items()
         if k != "torso"} and xi["mass"]["torso"] == pytest.approx(d, rel=1e-12)),
    # A scalar gravity is the z-component: a vector's x and y stay.
    ("HalfCheetahXi-v0", {"gravity": [2.0, 0.0, -9.81]}, "gravity",
     lambda xi, d: xi["gravity"] == [2.0, 0.0, d]),
])
def test_a_draw_changes_only_what_it_names(env_id, kwargs, key, check):
    env = RandomizedXi(gym.make(env_id, **kwargs), {key: Uniform(3.0, 4.0) if key != "gravity"
                                                    else Uniform(-5.0, -4.0)})
    for seed in (0, 1):
        _, info = env.reset(seed=seed)
        assert check(env.unwrapped.xi, info["xi"][key]), (env.unwrapped.xi, info["xi"])


def test_a_wrapped_env_is_remade_from_its_spec():
    env = XiObservation(ScheduledXi(
        RandomizedXi(gym.make("PendulumXi-v0"), {"mass": Uniform(0.5, 2.0)}),
        {"damping.hinge": Uniform(0.1, 0.2)}, period=2))
    remade = gym.make(env.spec)
    assert [type(w).__name__ for w in (remade, remade.env, remade.env.env)] == [
        "XiObservation", "ScheduledXi", "RandomizedXi"]
    assert remade.env.period == 2
    for seed in (3, 4):
        obs, info = env.reset(seed=seed)
        obs_r, info_r = remade.reset(seed=seed)
        np.testing.assert_array_equal(obs, obs_r)
        assert info["xi"] == info_r["xi"]
        action = env.action_space.sample()
        np.testing.assert_array_equal(env.step(action)[0], remade.step(action)[0])


def test_stacked_wrappers_each_change_their_own_keys_and_report_all():
    inner = RandomizedXi(gym.make("PendulumXi-v0"), {"mass": Uniform(0.5, 2.0)})
    env = ScheduledXi(inner, {"damping.hinge": Uniform(0.1, 0.2)}, every_steps=3)
    model = env.unwrapped.model
    for seed in (3, 4):
        _, info = env.reset(seed=seed)
        assert set(info["xi"]) == {"mass", "damping.hinge"}
        assert info["xi"]["mass"] == inner.values["mass"]
        assert model.body("rod").mass[0] == pytest.approx(info["xi"]["mass"], rel=1e-12)
        assert model.dof_damping[0] == pytest.approx(info["xi"]["damping.hinge"], rel=1e-12)
        assert 0.1 <= info["xi"]["damping.hinge"] <= 0.2
        mass = info["xi"]["mass"]
        for _ in range(3):  # the outer schedule moves within the episode; the inner draw stays
            *_, info = env.step(env.action_space.sample())
        assert info["xi"]["mass"] == mass
        assert model.body("rod").mass[0] == pytest.approx(mass, rel=1e-12)
        assert model.dof_damping[0] == pytest.approx(info["xi"]["damping.hinge"], rel=1e-12)


def test_stacked_wrappers_draw_independently_and_a_single_one_keeps_its_stream():
    # Both see reset(seed); without a stream of its own, the outer one's uniform numbers would
    # be the inner one's, and its damping an affine function of the inner mass.
    inner = RandomizedXi(gym.make("PendulumXi-v0"), {"mass": Uniform(0.5, 1.5)})
    env = RandomizedXi(inner, {"damping.hinge": Uniform(0.0, 1.0)})
    single = RandomizedXi(gym.make("PendulumXi-v0"), {"mass": Uniform(0.5, 1.5)})
    draws = []
    for seed in range(20):
        xi = env.reset(seed=seed)[1]["xi"]
        draws.append((xi["mass"], xi["damping.hinge"]))
        expected = np.random.default_rng([seed, XI_STREAM]).uniform(0.5, 1.5)
        assert xi["mass"] == single.reset(seed=seed)[1]["xi"]["mass"] == expected
        assert xi["damping.hinge"] == np.random.default_rng([seed, XI_STREAM, 1]).uniform(0.0, 1.0)
    mass, damping = np.array(draws).T
    assert np.all(mass != damping) and abs(np.corrcoef(mass, damping)[0, 1]) < 0.5


def test_a_scalar_gravity_schedule_keeps_the_x_and_y_of_a_tuple_or_array_gravity():
    for gravity in ((2.0, 0.5, -9.81), np.array([2.0, 0.5, -9.81])):
        env = ScheduledXi(gym.make("HalfCheetahXi-v0", gravity=gravity), {"gravity": Uniform(-5, -4)})
        env.reset(seed=0)
        z = env.values["gravity"]
        assert -5 <= z <= -4
        np.testing.assert_array_equal(env.unwrapped.model.opt.gravity, [2.0, 0.5, z])


def test_a_body_of_a_scalar_mass_that_also_sets_unnamed_bodies_is_refused():
    # The Ant's four lower legs have no name: mass=2 scales them too, and a per-body mass cannot.
    assert gym.make("AntXi-v0").unwrapped.unnamed_bodies == {"mass": 4, "density": 4}
    assert gym.make("HalfCheetahXi-v0").unwrapped.unnamed_bodies == {"mass": 0, "density": 0}
    with pytest.raises(ValueError, match="mass.<body> cannot change over the scalar mass=2.0 of "
                                         "AntXi-v0: the scalar also sets 4 unnamed bodies"):
        RandomizedXi(gym.make("AntXi-v0", mass=2.0), {"mass.torso": Uniform(1.0, 2.0)})
    with pytest.raises(ValueError, match="density.<body> cannot change over the scalar density"):
        ScheduledXi(gym.make("AntXi-v0", density=10.0), {"density.torso": Uniform(5.0, 6.0)})
    # Over no scalar, or the scalar itself, is fine.
    env = RandomizedXi(gym.make("AntXi-v0", mass=2.0), {"mass": Uniform(1.0, 2.0)})
    assert 1.0 <= env.reset(seed=0)[1]["xi"]["mass"] <= 2.0


def test_a_seed_gives_the_same_model_bits_whatever_came_before():
    # Live mass edits scale the compiled model's masses, not the last edit's, and every instance
    # builds the same model: after reset(seed=0) two envs agree to the bit, whatever their past.
    dists = {"mass.torso": Uniform(5.0, 8.0), "mass.bthigh": Uniform(1.0, 2.0), "gravity": Uniform(-12, -8)}
    a, b = (RandomizedXi(gym.make("HalfCheetahXi-v0", mass=15.0), dists) for _ in range(2))
    for seed in (1, 2, 5, 7):
        a.reset(seed=seed)
    a.reset(seed=0)
    b.reset(seed=0)
    for field in ("body_mass", "body_inertia", "dof_M0", "body_invweight0", "body_subtreemass"):
        np.testing.assert_array_equal(getattr(a.unwrapped.model, field), getattr(b.unwrapped.model, field))
    actions = np.random.default_rng(0).uniform(-1, 1, (300, 6))
    obs_a = [a.step(action)[0] for action in actions]
    obs_b = [b.step(action)[0] for action in actions]
    np.testing.assert_array_equal(obs_a, obs_b)
    # The scalar form too.
    a, b = (RandomizedXi(gym.make("HalfCheetahXi-v0"), {"mass": Uniform(10.0, 20.0)}) for _ in range(2))
    for seed in (1, 2, 5, 7):
        a.reset(seed=seed)
    a.reset(seed=0)
    b.reset(seed=0)
    for field in ("body_mass", "body_inertia", "dof_M0", "body_invweight0"):
        np.testing.assert_array_equal(getattr(a.unwrapped.model, field), getattr(b.unwrapped.model, field))


@pytest.mark.parametrize("build, message", [
    (lambda: Uniform(20, 10), "Uniform needs low < high, got low=20, high=10"),
    (lambda: LogUniform(2, 1), "LogUniform needs low < high"),
    (lambda: Uniform(0, float("nan")), "Uniform needs finite numbers"),
    (lambda: RandomizedXi(gym.make("PendulumXi-v0"), {"mass": Uniform(-5, 2)}),
     r"mass: Uniform\(low=-5, high=2\) reaches -5, and mass must be > 0"),
    (lambda: RandomizedXi(gym.make("HalfCheetahXi-v0"), {"damping.bthigh": Choice([1.0, -2.0])}),
     "damping.bthigh: .* reaches -2.0, and damping must be >= 0"),
    (lambda: ScheduledXi(gym.make("PendulumXi-v0"), {"length": Schedule("drift_neg", 1.0, -1.0, 2.0, 0.1)}),
     "length: .* reaches -1.0, and length must be > 0"),
])
def test_distributions_are_checked_when_built_naming_the_parameter(build, message):
    # Before: Uniform(-5, 2) for mass was taken, and a later reset crashed; Uniform(20, 10) gave
    # numpy's traceback at the first draw.
    with pytest.raises(ValueError, match=message):
        build()
