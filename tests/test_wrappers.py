"""Per-reset randomisation, xi in the observation, and one xi per sub-env."""

import gymnasium as gym
import numpy as np
import pytest

from mvc_envs import Choice, LogUniform, RandomizedXi, Uniform, XiObservation, make_vec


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
