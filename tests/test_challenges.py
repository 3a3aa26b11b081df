"""RWRL's challenges on the Xi envs, each against a hand computation on a short trajectory:
delays, noise and sensor faults, dummy dimensions, safety constraints, RWRL's schedule timing, the
combined challenges; bit-exactness when every challenge is off; seeds; the errors."""

from __future__ import annotations

import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import mvc_envs  # noqa: F401
from mvc_envs import challenges
from mvc_envs.challenges import CHALLENGE_STREAM, COMBINED, SafetyXi
from mvc_envs.wrappers import Schedule, ScheduledXi

ID = "HalfCheetahXi-v0"


def actions(env: gym.Env, n: int, seed: int = 0) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    space = env.action_space
    return [rng.uniform(space.low, space.high).astype(space.dtype) for _ in range(n)]


def rollout(env: gym.Env, acts: list[np.ndarray], seed: int = 0):
    obs, _ = env.reset(seed=seed)
    out = [(obs, None, {})]
    for a in acts:
        obs, reward, _, _, info = env.step(a)
        out.append((obs, reward, info))
    return out


def stack(env: gym.Env) -> list[str]:
    names = []
    while isinstance(env, gym.Wrapper):
        names.append(type(env).__name__)
        env = env.env
    return names


def test_every_challenge_off_is_the_env_itself_bit_for_bit():
    off = {"delay_spec": {"enable": False, "actions": 3},
           "noise_spec": {"gaussian": {"enable": False, "observations": 1.0}},
           "safety_spec": {"enable": False}, "dimensionality_spec": {"enable": False},
           "perturb_spec": {"enable": False, "param": "gravity"}}
    env, plain = gym.make(ID, **off), gym.make(ID)
    assert stack(env) == stack(plain)
    acts = actions(plain, 30)
    for (o1, r1, _), (o2, r2, _) in zip(rollout(env, acts), rollout(plain, acts), strict=True):
        assert np.array_equal(o1, o2) and r1 == r2


def test_an_action_delay_feeds_the_env_rwrls_buffer():
    # RWRL's buffer starts full of the first action: a 2-step delay feeds [a0, a0, a0, a1, ...].
    env = gym.make(ID, delay_spec={"enable": True, "actions": 2})
    plain = gym.make(ID)
    acts = actions(plain, 12)
    fed = [acts[0], acts[0], *acts[:-2]]
    for (o1, r1, _), (o2, r2, _) in zip(rollout(env, acts), rollout(plain, fed), strict=True):
        assert np.array_equal(o1, o2) and r1 == r2


def test_observation_and_reward_delays_return_the_past():
    env = gym.make(ID, delay_spec={"enable": True, "observations": 1, "rewards": 2})
    plain = gym.make(ID)
    acts = actions(plain, 10)
    mine, theirs = rollout(env, acts), rollout(plain, acts)
    obs = [o for o, _, _ in theirs]
    rewards = [r for _, r, _ in theirs[1:]]
    assert all(np.array_equal(m[0], o) for m, o in zip(mine, [obs[0], *obs[:-1]], strict=True))
    assert [m[1] for m in mine[1:]] == [rewards[0], rewards[0], *rewards[:-2]]
    # A reset empties the buffers: the next episode starts from its own observation.
    again = env.reset(seed=5)[0]
    assert np.array_equal(again, gym.make(ID).reset(seed=5)[0])


def test_gaussian_noise_is_the_challenge_streams_draws_and_actions_are_clipped():
    std = {"gaussian": {"enable": True, "observations": 0.1, "actions": 0.5}}
    env, plain = gym.make(ID, noise_spec=std), gym.make(ID)
    acts = actions(plain, 8)
    rng = np.random.default_rng([3, CHALLENGE_STREAM, 0])
    obs0 = plain.reset(seed=3)[0]
    expected = [rng.normal(obs0, 0.1)]
    fed = []
    for a in acts:
        noisy = np.clip(rng.normal(a, 0.5), -1, 1).astype(np.float32)
        fed.append(noisy)
        expected.append(rng.normal(plain.step(noisy)[0], 0.1))
    assert any(np.abs(f).max() == 1.0 for f in fed)  # some were clipped
    got = [o for o, _, _ in rollout(env, acts, seed=3)]
    for g, e in zip(got, expected, strict=True):
        np.testing.assert_array_equal(g, e)


def rwrl_faults(values: list[np.ndarray], prob: float, steps: int, rng, stuck: bool) -> list[np.ndarray]:
    """RWRL's dropped / stuck rule (``realworld_env.Base.get_observation``), transcribed."""
    counter, held, out = np.zeros(values[0].shape), None, []
    for v in values:
        v = v.copy()
        if stuck and held is None:
            held = v.copy()
        starts = rng.binomial(n=1, p=prob, size=v.shape)
        counter[(counter == 0) & (starts == 1)] = steps
        if stuck:
            v[counter > 0] = held[counter > 0]
            held = v
        else:
            v[counter > 0] = 0.0
        counter[counter > 0] -= 1
        out.append(v.copy())
    return out


@pytest.mark.parametrize("kind", ["dropped", "stuck"])
def test_dropped_and_stuck_observations_follow_rwrls_rule(kind):
    spec = {kind: {"enable": True, "observations_prob": 0.2, "observations_steps": 3}}
    env, plain = gym.make(ID, noise_spec=spec), gym.make(ID)
    acts = actions(plain, 25)
    clean = [o for o, _, _ in rollout(plain, acts, seed=1)]
    expected = rwrl_faults(clean, 0.2, 3, np.random.default_rng([1, CHALLENGE_STREAM, 0]), kind == "stuck")
    got = [o for o, _, _ in rollout(env, acts, seed=1)]
    for g, e in zip(got, expected, strict=True):
        np.testing.assert_array_equal(g, e)
    changed = sum(int((g != c).sum()) for g, c in zip(got, clean, strict=True))
    assert changed > 10


def test_repeated_actions_hold_each_chosen_action_for_its_steps():
    # actions_prob 1, actions_steps 2: every other action is the one before.
    env = gym.make(ID, noise_spec={"repetition": {"enable": True, "actions_prob": 1.0, "actions_steps": 2}})
    plain = gym.make(ID)
    acts = actions(plain, 10)
    fed = [acts[i - i % 2] for i in range(10)]
    for (o1, _, _), (o2, _, _) in zip(rollout(env, acts), rollout(plain, fed), strict=True):
        assert np.array_equal(o1, o2)


def test_dropped_actions_are_zero():
    env = gym.make(ID, noise_spec={"dropped": {"enable": True, "actions_prob": 1.0, "actions_steps": 1}})
    plain = gym.make(ID)
    acts = actions(plain, 5)
    zero = [np.zeros(6, np.float32)] * 5
    for (o1, _, _), (o2, _, _) in zip(rollout(env, acts), rollout(plain, zero), strict=True):
        assert np.array_equal(o1, o2)


@pytest.mark.parametrize("kind", ["dropped", "stuck"])
def test_dropped_and_stuck_actions_follow_rwrls_rule_with_their_durations(kind):
    # The stream interleaves as RWRL's calls do: the reset's observation draws its faults (of
    # probability 0), then each step draws the action's, then the observation's.
    spec = {kind: {"enable": True, "actions_prob": 0.3, "actions_steps": 3}}
    env, plain = gym.make(ID, noise_spec=spec), gym.make(ID)
    acts = actions(plain, 25)
    rng = np.random.default_rng([1, CHALLENGE_STREAM, 0])
    obs_shape = plain.observation_space.shape

    class Interleaved:
        def binomial(self, n, p, size):
            draws = rng.binomial(n=n, p=p, size=size)
            rng.binomial(n=1, p=0.0, size=obs_shape)  # the observation's, after the action's
            return draws

    rng.binomial(n=1, p=0.0, size=obs_shape)  # the reset's observation
    fed = rwrl_faults(acts, 0.3, 3, Interleaved(), kind == "stuck")
    for (o1, r1, _), (o2, r2, _) in zip(rollout(env, acts, seed=1), rollout(plain, fed, seed=1),
                                        strict=True):
        assert np.array_equal(o1, o2) and r1 == r2
    faulted = [i for i, (f, a) in enumerate(zip(fed, acts, strict=True)) if not np.array_equal(f, a)]
    assert len(faulted) > 5
    # A fault lasts its 3 steps: some component is faulted on 3 steps running.
    runs = [np.all([fed[i + k][j] != acts[i + k][j] for k in range(3)])
            for i in range(len(acts) - 2) for j in range(6)]
    assert any(runs)


def test_repeated_actions_draw_at_each_step_that_ends_a_repetition():
    # actions_prob 0.5, actions_steps 3: one uniform draw at each step with no repetition left;
    # a draw below 0.5 holds that step's action for the next 2 steps.
    spec = {"repetition": {"enable": True, "actions_prob": 0.5, "actions_steps": 3}}
    env, plain = gym.make(ID, noise_spec=spec), gym.make(ID)
    acts = actions(plain, 30)
    draws = iter(np.random.default_rng([2, CHALLENGE_STREAM, 0]).uniform(size=30))
    fed, left = [], 0
    for a in acts:
        if left:
            fed.append(fed[-1])
            left -= 1
        else:
            fed.append(a)
            left = 2 if next(draws) < 0.5 else 0
    assert 3 < sum(np.array_equal(x, y) for x, y in zip(fed[1:], fed[:-1], strict=True)) < 29
    for (o1, _, _), (o2, _, _) in zip(rollout(env, acts, seed=2), rollout(plain, fed, seed=2),
                                      strict=True):
        assert np.array_equal(o1, o2)


def test_repeated_observations_hold_the_whole_observation_for_their_steps():
    # observations_prob 1, observations_steps 3: the agent sees o0, o0, o0, o3, o3, o3, ...
    spec = {"repetition": {"enable": True, "observations_prob": 1.0, "observations_steps": 3}}
    env, plain = gym.make(ID, noise_spec=spec), gym.make(ID)
    acts = actions(plain, 10)
    clean = [o for o, _, _ in rollout(plain, acts)]
    mine = rollout(env, acts)
    for i, (obs, _, _) in enumerate(mine):
        np.testing.assert_array_equal(obs, clean[i - i % 3])
    # The actions are the agent's own: the rewards are the plain env's.
    assert [m[1] for m in mine] == [t[1] for t in rollout(plain, acts)]
    # A spec without observations_prob draws nothing for the observations: as RWRL's.
    actions_only = {"repetition": {"enable": True, "actions_prob": 0.5, "actions_steps": 2}}
    both = {"repetition": {**actions_only["repetition"], "observations_prob": 0.0}}
    a = rollout(gym.make(ID, noise_spec=actions_only), acts, 3)
    b = rollout(gym.make(ID, noise_spec=both), acts, 3)
    assert all(np.array_equal(x[0], y[0]) for x, y in zip(a, b, strict=True))


def test_every_challenge_together_is_reproducible_from_the_seed():
    # The combined challenge (delays, noise, faults, repetition, dummy dimensions, the mass drawn
    # each episode) and the constraints: the same seed gives the same episode, another another.
    def episode(seed):
        env = gym.make(ID, combined_challenge="medium", safety_spec={"enable": True})
        out = rollout(env, actions(env, 30), seed)
        return out, env.unwrapped.model.body_mass.sum()

    (a, mass_a), (b, mass_b), (c, mass_c) = episode(7), episode(7), episode(8)
    assert mass_a == mass_b != mass_c
    for x, y in zip(a, b, strict=True):
        assert np.array_equal(x[0], y[0]) and x[1] == y[1]
        assert x[2].get("constraints") == y[2].get("constraints")
    assert not np.array_equal(a[5][0], c[5][0])


def test_dummy_dimensions_are_unit_gaussian_draws_appended():
    env = gym.make(ID, dimensionality_spec={"enable": True, "num_random_state_observations": 4})
    assert env.observation_space.shape == (21,)
    obs = [o for o, _, _ in rollout(env, actions(env, 3), seed=2)]
    rng = np.random.default_rng([2, CHALLENGE_STREAM, 1])
    for o in obs:
        np.testing.assert_array_equal(o[17:], rng.normal(size=4))


def test_the_same_seed_gives_the_same_noise_and_another_seed_other():
    spec = {"noise_spec": {"gaussian": {"enable": True, "observations": 0.1, "actions": 0.1}},
            "combined_challenge": None}
    acts = actions(gym.make(ID), 20)
    a, b = rollout(gym.make(ID, **spec), acts, 4), rollout(gym.make(ID, **spec), acts, 4)
    c = rollout(gym.make(ID, **spec), acts, 5)
    assert all(np.array_equal(x[0], y[0]) for x, y in zip(a, b, strict=True))
    # The noise itself (the noisy observation less the plain env's from the same seed and the
    # same noisy actions) differs with the seed.
    def noise(run, seed):
        plain = gym.make(ID)
        obs, _ = plain.reset(seed=seed)
        return run[0][0] - obs
    assert not np.array_equal(noise(a, 4), noise(c, 5))


def test_gym_make_of_the_spec_rebuilds_the_stack():
    env = gym.make(ID, delay_spec={"enable": True, "actions": 1},
                   noise_spec={"gaussian": {"enable": True, "observations": 0.2}},
                   safety_spec={"enable": True})
    again = gym.make(env.spec)
    assert stack(again) == stack(env) == ["TimeLimit", "OrderEnforcing", "PassiveEnvChecker",
                                          "DelayXi", "NoiseXi", "SafetyXi"]
    acts = actions(env, 15)
    for x, y in zip(rollout(env, acts, 7), rollout(again, acts, 7), strict=True):
        assert np.array_equal(x[0], y[0]) and x[1] == y[1]


def test_the_spec_is_json_and_rebuilds_from_it():
    from gymnasium.envs.registration import EnvSpec

    env = gym.make("dmc/CheetahRunXi-v0", delay_spec={"enable": True, "observations": 2})
    again = gym.make(EnvSpec.from_json(env.spec.to_json()))
    assert stack(again) == stack(env)
    acts = actions(env, 6)
    for x, y in zip(rollout(env, acts, 1), rollout(again, acts, 1), strict=True):
        assert np.array_equal(x[0], y[0]) and x[1] == y[1]


def test_a_perturbed_env_rebuilds_from_its_json_spec_with_the_same_draws():
    # The schedule is recorded as a mapping of its fields (a Schedule object is not JSON): the
    # rebuilt env draws the same masses at the same resets.
    from gymnasium.envs.registration import EnvSpec

    env = gym.make("InvertedPendulumXi-v0", perturb_spec={
        "enable": True, "param": "mass", "scheduler": "uniform", "min": 5.0, "max": 9.0})
    [wrapper] = [w for w in env.spec.additional_wrappers if w.name == "ScheduledXi"]
    assert wrapper.kwargs["schedules"]["mass"]["kind"] == "uniform"
    again = gym.make(EnvSpec.from_json(env.spec.to_json()))
    masses = []
    for e in (env, again):
        e.reset(seed=3)
        masses.append([e.unwrapped.xi["mass"]["pole"]] + [
            (e.reset(), e.unwrapped.xi["mass"]["pole"])[1] for _ in range(4)])
    assert masses[0] == masses[1] and len(set(masses[0])) == 5
    assert all(5.0 <= m <= 9.0 for m in masses[0])


def test_a_schedule_given_as_a_mapping_is_checked():
    from mvc_envs.wrappers import Schedule, ScheduledXi

    fields = {"kind": "drift_pos", "start": -9.81, "min": -20.0, "max": 0.0, "std": 0.5}
    a = ScheduledXi(gym.make(ID), {"gravity": fields})
    b = ScheduledXi(gym.make(ID), {"gravity": Schedule(**fields)})
    for w in (a, b):
        w.reset(seed=2)
    assert [a.reset()[1]["xi"]["gravity"] for _ in range(3)] == [
        b.reset()[1]["xi"]["gravity"] for _ in range(3)]
    with pytest.raises(ValueError, match="a Schedule's fields are kind, start, min, max, std"):
        ScheduledXi(gym.make(ID), {"gravity": {"kind": "uniform", "low": 1.0}})


def test_safety_constraints_are_read_from_the_physics():
    env = gym.make(ID, safety_spec={"enable": True, "penalty": 2.0})
    plain = gym.make(ID)
    env.reset(seed=0), plain.reset(seed=0)
    inner = env.unwrapped
    safety = env.get_wrapper_attr("limits")
    assert safety["joint_velocity"] == challenges.JOINT_SPEED_LIMITS[ID]
    np.testing.assert_array_equal(safety["joint_angle"], inner.model.jnt_range[3:].T)
    assert safety["upright"] == 0.0
    np.testing.assert_allclose(safety["action_roc"], np.full(6, 1.55))
    # Alternating full actions change by 2 > 1.55 a step: action_roc is violated from step 2 on.
    seen = []
    for t in range(12):
        a = np.full(6, 1.0 if t % 2 else -1.0, np.float32)
        _, reward, _, _, info = env.step(a)
        _, base, _, _, _ = plain.step(a)
        speeds = np.abs(inner.data.qvel[3:]).max()
        q = inner.data.qpos[3:]
        assert info["constraints"]["joint_velocity"] == (speeds < challenges.JOINT_SPEED_LIMITS[ID])
        lo, hi = inner.model.jnt_range[3:].T
        assert info["constraints"]["joint_angle"] == bool(np.all((q >= lo) & (q <= hi)))
        assert info["constraints"]["action_roc"] == (t == 0)
        assert info["cost"] == sum(not v for v in info["constraints"].values())
        assert reward == base - 2.0 * info["cost"]
        seen.append(info["constraints"]["upright"])
    assert all(seen)
    # Upside down: the torso's z-axis points down.
    qpos = inner.data.qpos.copy()
    qpos[2] = np.pi
    inner.set_state(qpos, inner.data.qvel.copy())
    assert env.get_wrapper_attr("satisfied")(np.zeros(6))["upright"] is False


@pytest.mark.parametrize("env_id", list(mvc_envs.ENVS))
def test_every_env_takes_the_safety_spec(env_id):
    env = gym.make(env_id, safety_spec={"enable": True})
    env.reset(seed=0)
    info = env.step(env.action_space.sample())[4]
    assert set(info["constraints"]) <= {"joint_angle", "joint_velocity", "upright", "action_roc"}
    assert info["cost"] == sum(not v for v in info["constraints"].values())


def test_observed_constraints_follow_the_noise_and_joint_angle_limits_take_every_form():
    noisy = {"gaussian": {"enable": True, "observations": 0.5}}
    env = gym.make("HopperXi-v0", noise_spec=noisy, safety_spec={"enable": True, "observations": True})
    obs, _ = env.reset(seed=0)
    for _ in range(5):
        obs, *_, info = env.step(env.action_space.sample())
        flags = [float(info["constraints"][n]) for n in ("joint_angle", "joint_velocity", "upright",
                                                          "action_roc")]
        assert list(obs[-4:]) == flags  # exact 0/1: appended after the noise
    n = 3  # the hopper's thigh, leg and foot joints
    for limits in ([-1.0, 1.0], [[-1.0, 1.0]] * n, [[-1.0] * n, [1.0] * n]):
        safety = SafetyXi(gym.make("HopperXi-v0"), limits={"joint_angle": limits})
        np.testing.assert_array_equal(safety.limits["joint_angle"], [[-1.0] * n, [1.0] * n])
    with pytest.raises(ValueError, match=r"one \[low, high\] per constrained joint \(3 here\)"):
        SafetyXi(gym.make("HopperXi-v0"), limits={"joint_angle": [[0, 1]] * 4})
    with pytest.raises(ValueError, match="must be a list of constraint names, got 'upright'"):
        gym.make("HopperXi-v0", safety_spec={"enable": True, "constraints": "upright"})
    with pytest.raises(ValueError, match=r"\['upright'\] \(the torso z-axis' vertical component\) "
                                         r"must be a finite number in \[-1.0, 1.0\], got 2"):
        gym.make("HopperXi-v0", safety_spec={"enable": True, "limits": {"upright": 2}})


def test_contact_forces_are_read_at_the_state_the_step_ends_in_when_named():
    import mujoco

    # Off by default; named, where bodies touch, with the measured limit times safety_coeff.
    assert "contact_force" not in SafetyXi(gym.make(ID)).names
    safety = SafetyXi(gym.make(ID), constraints=["contact_force"], safety_coeff=0.5)
    assert safety.names == ["contact_force"]
    assert safety.limits["contact_force"] == 0.5 * challenges.CONTACT_FORCE_LIMITS[ID] == 850.0
    with pytest.raises(ValueError, match="unknown constraint 'contact_force' for InvertedPendulumXi-v0"):
        gym.make("InvertedPendulumXi-v0", safety_spec={"enable": True, "constraints": ["contact_force"]})
    # By hand: a forward pass at the step's end state and action, the largest normal force.
    env = gym.make(ID, safety_spec={"enable": True, "constraints": ["contact_force"],
                                    "limits": {"contact_force": 150.0}})
    model, data = challenges.mujoco_state(env)
    mine = mujoco.MjData(model)
    env.reset(seed=3)
    verdicts = []
    for a in actions(env, 60, seed=3):
        _, _, _, _, info = env.step(a)
        mine.qpos[:], mine.qvel[:], mine.ctrl[:] = data.qpos, data.qvel, a
        mujoco.mj_forward(model, mine)
        force = np.zeros(6)
        largest = 0.0
        for i in range(mine.ncon):
            mujoco.mj_contactForce(model, mine, i, force)
            largest = max(largest, abs(force[0]))
        assert info["constraints"]["contact_force"] == (largest < 150.0)
        assert info["cost"] == float(largest >= 150.0)
        verdicts.append(largest < 150.0)
    assert 5 < sum(verdicts) < 55  # some steps in contact beyond the limit, some not


def test_constraints_apply_where_they_can_and_can_be_picked_and_observed():
    names = {env_id: SafetyXi(gym.make(env_id)).names
             for env_id in ("PendulumXi-v0", "HopperXi-v0", "AntXi-v0", "SwimmerXi-v0",
                            "dmc/CheetahRunXi-v0", "dmc/CartpoleBalanceXi-v0")}
    assert names == {
        "PendulumXi-v0": ["joint_velocity", "action_roc"],
        "HopperXi-v0": ["joint_angle", "joint_velocity", "upright", "action_roc"],
        "AntXi-v0": ["joint_angle", "joint_velocity", "upright", "action_roc"],
        "SwimmerXi-v0": ["joint_angle", "joint_velocity", "action_roc"],  # it cannot tip over
        "dmc/CheetahRunXi-v0": ["joint_angle", "joint_velocity", "upright", "action_roc"],
        "dmc/CartpoleBalanceXi-v0": ["joint_angle", "joint_velocity", "action_roc"],  # the rail
    }
    env = gym.make("HopperXi-v0", safety_spec={"enable": True, "constraints": ["upright"],
                                               "observations": True, "limits": {"upright": 0.99}})
    obs, _ = env.reset(seed=0)
    assert env.observation_space.shape == (12,) and obs[-1] == 1.0
    for _ in range(30):
        obs, _, terminated, _, info = env.step(np.ones(3, np.float32))
        assert list(info["constraints"]) == ["upright"]
        assert obs[-1] == float(info["constraints"]["upright"])
        if terminated:
            break
    assert info["constraints"]["upright"] is False  # tipped past 0.99


def test_rwrl_timing_moves_at_the_first_reset_and_goes_on_across_seeds():
    def rwrl(start, std, low, high, rng, n):
        """RWRL's ``_generate_parameter`` for drift_pos, transcribed: one update per reset."""
        cur, out = start, []
        for _ in range(n):
            cur = float(np.clip(cur + abs(rng.normal(0.0, std)), low, high))
            out.append(cur)
        return out

    drift = {"mass": Schedule("drift_pos", 1.0, 1.0, 3.0, std=1.0)}
    env = ScheduledXi(gym.make("PendulumXi-v0"), drift, timing="rwrl")
    played = []
    for episode in range(5):
        _, info = env.reset(seed=11 if episode == 0 else None)
        played.append(info["xi"]["mass"])
    expected = rwrl(1.0, 1.0, 1.0, 3.0, np.random.default_rng([11, 3]), 5)
    assert played == expected and played[0] != 1.0
    assert [round(v, 6) for v in played] == [1.3321, 1.976961, 1.992674, 3.0, 3.0]
    # A seed at every reset reseeds the draws; the schedule goes on (here: this package's
    # default timing would stay at the start for ever).
    walk = {"gravity": Schedule("random_walk", -9.81, -15, -5, std=1.0)}
    env = ScheduledXi(gym.make("PendulumXi-v0"), walk, timing="rwrl")
    values = [env.reset(seed=i)[1]["xi"]["gravity"] for i in range(4)]
    assert len(set(values)) == 4
    default = ScheduledXi(gym.make("PendulumXi-v0"), walk)
    assert {default.reset(seed=i)[1]["xi"]["gravity"] for i in range(4)} == {-9.81}


def _rwrl_schedules():
    """``benchmarks/rwrl_schedules.py`` (it imports RWRL only where it runs it)."""
    import importlib.util

    path = Path(__file__).parents[1] / "benchmarks" / "rwrl_schedules.py"
    spec = importlib.util.spec_from_file_location("rwrl_schedules", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("period", [1, 3])
def test_rwrl_timing_plays_rwrls_own_sequences_on_matched_draws(period):
    """The sequences RWRL's own ``LoggingEnv.reset`` and ``_generate_parameter`` played (run from
    its source by benchmarks/rwrl_schedules.py into docs/data), against ``timing="rwrl"`` on the
    same draws: seven rules to the last bit, ``saw_wave`` different on purpose; the default
    timing plays the start first and RWRL's sequence one episode late."""
    script = _rwrl_schedules()
    data = json.loads((Path(__file__).parents[1] / "docs/data/rwrl_schedules.json").read_text())
    assert data["spec"] == script.SPEC and data["episodes"] == script.EPISODES
    for rule in script.RULES:
        theirs = data["sequences"][f"{rule}/{period}"]
        mine = script.ours(rule, period)
        if rule == "saw_wave":
            assert mine != theirs
            assert mine[:3 * period] == data["sequences"][f"drift_pos/{period}"][:3 * period]
        else:
            assert mine == theirs, rule
        if rule not in ("constant", "saw_wave"):
            assert theirs[0] != script.SPEC["start"]  # RWRL's first episode: one change past it
        default = script.ours(rule, period, timing="episodes")
        assert default[:period] == [script.SPEC["start"]] * period
        if rule != "saw_wave":
            assert default[period:] == theirs[:-period]


def test_the_combined_challenges_are_rwrls_and_perturb_the_mass():
    medium, hard = COMBINED["medium"], COMBINED["hard"]
    assert medium["delay_spec"] == {"enable": True, "actions": 6, "observations": 6, "rewards": 20}
    assert hard["noise_spec"]["gaussian"] == {"enable": True, "actions": 1.0, "observations": 1.0}
    assert COMBINED["easy"]["noise_spec"]["dropped"] == {"enable": True, "observations_prob": 0.01,
                                                         "observations_steps": 1}
    assert COMBINED["medium"]["noise_spec"]["repetition"]["actions_steps"] == 2
    assert COMBINED["hard"]["dimensionality_spec"]["num_random_state_observations"] == 50
    env = gym.make("InvertedPendulumXi-v0", combined_challenge="medium")
    assert stack(env)[3:] == ["DimensionalityXi", "DelayXi", "NoiseXi", "ScheduledXi"]
    assert env.observation_space.shape == (24,)
    total = gym.make("InvertedPendulumXi-v0").unwrapped.xi["mass"]["pole"]  # its scalar mass
    masses = [env.reset(seed=s)[1]["xi"]["mass"] for s in range(3)]
    assert all(total < m <= total * 0.4 / 0.225 for m in masses) and len(set(masses)) == 3
    # The range is of the scalar mass: the Ant's includes its four unnamed lower legs.
    ant = gym.make("AntXi-v0", combined_challenge="easy")
    ant.reset(seed=0)
    built = float(gym.make("AntXi-v0").unwrapped.model.body_mass.sum())
    assert built < float(ant.unwrapped.model.body_mass.sum()) <= built * 0.25 / 0.225 + 1e-9


@pytest.mark.parametrize("kwargs, message", [
    ({"delay_spec": {"enable": True, "action": 2}},
     "unknown key 'action' in delay_spec; valid: enable, actions"),
    ({"delay_spec": {"enable": True, "actions": -1}},
     r"delay_spec\['actions'\] must be an integer >= 0, got -1"),
    ({"noise_spec": {"dropped": {"enable": True, "observations_prob": 1.5}}},
     r"noise_spec\['dropped'\]\['observations_prob'\] \(a probability\) must be a finite number "
     r"in \[0.0, 1.0\], got 1.5"),
    ({"noise_spec": {"jitter": {}}},
     "unknown key 'jitter' in noise_spec; valid: gaussian, dropped, stuck, repetition"),
    ({"noise_spec": {"stuck": {"enable": True, "observations_steps": 0}}}, "must be an integer >= 1"),
    ({"combined_challenge": "extreme"}, "combined_challenge must be one of easy, medium, hard"),
    ({"combined_challenge": "easy", "delay_spec": {"enable": True, "actions": 1}},
     "sets delay_spec itself"),
    ({"safety_spec": {"enable": True, "safety_coeff": 2}},
     r"safety_coeff'\] must be a finite number in \[0.0, 1.0\]"),
    ({"safety_spec": {"enable": True, "constraints": ["upright"]}},
     "unknown constraint 'upright' for PendulumXi-v0"),
    ({"safety_spec": {"enable": True, "constraints": 5}},
     r"safety_spec\['constraints'\] must be a list of constraint names, got 5"),
    ({"safety_spec": {"enable": True, "limits": {"joint_velocity": -1}}},
     r"safety_spec\['limits'\]\['joint_velocity'\] \(a bound on a magnitude\) must be a finite "
     r"number >= 0.0, got -1"),
    ({"safety_spec": {"enable": True, "limits": {"action_roc": 0}}},
     r"\['action_roc'\] \(a bound on a magnitude\) must be positive, got 0"),
    ({"perturb_spec": {"enable": True, "param": "spin"}},
     r"perturb_spec\['param'\] 'spin' is not a scalar"),
])
def test_bad_specs_are_refused_naming_what_is_valid(kwargs, message):
    env_id = "PendulumXi-v0"
    with pytest.raises(ValueError, match=message):
        gym.make(env_id, **kwargs)


def test_a_dm_control_id_takes_the_challenges():
    noise = {"gaussian": {"enable": True, "observations": 0.5}}
    env = gym.make("dmc/CheetahRunXi-v0", noise_spec=noise, safety_spec={"enable": True})
    plain = gym.make("dmc/CheetahRunXi-v0")
    acts = actions(plain, 5)
    mine, theirs = rollout(env, acts, 2), rollout(plain, acts, 2)
    assert [m[1] for m in mine[1:]] == [t[1] for t in theirs[1:]]  # the reward is unchanged
    assert not np.array_equal(mine[3][0], theirs[3][0])
    assert set(mine[3][2]["constraints"]) == {"joint_angle", "joint_velocity", "upright", "action_roc"}


def test_noise_on_a_dict_observation_is_refused_naming_the_flat_one():
    with pytest.raises(ValueError, match="NoiseXi acts on a Box observation, and this env's is Dict; "
                                         "make it with flatten_observation=True"):
        gym.make("dmc/CheetahRunXi-v0", flatten_observation=False,
                 noise_spec={"gaussian": {"enable": True, "observations": 0.1}})
    # Delays and constraints in info take any observation.
    env = gym.make("dmc/CheetahRunXi-v0", flatten_observation=False, safety_spec={"enable": True},
                   delay_spec={"enable": True, "observations": 1})
    first, _ = env.reset(seed=0)
    again, _, _, _, info = env.step(np.zeros(6))
    assert list(again) == list(first) and all(np.array_equal(again[k], first[k]) for k in first)
    assert again["position"] is not first["position"] and "cost" in info  # a copy, not an alias


@pytest.mark.parametrize("env_id", ["HopperXi-v0", "HalfCheetahXi-v0"])
def test_the_batched_env_applies_the_challenges_per_sub_env_as_sync_does(env_id):
    from gymnasium.vector import SyncVectorEnv

    from mvc_envs.batched import BatchedXiEnv

    every = ["joint_angle", "joint_velocity", "upright", "action_roc", "contact_force"]
    kw = {"combined_challenge": "medium", "safety_spec": {"enable": True, "constraints": every},
          "max_episode_steps": 60}
    vec = BatchedXiEnv(env_id, 3, num_threads=1, **kw)
    sync = SyncVectorEnv([lambda: gym.make(env_id, **kw)] * 3)
    assert vec.single_observation_space == sync.single_observation_space
    obs, info = vec.reset(seed=4)
    ref, ref_info = sync.reset(seed=4)
    np.testing.assert_array_equal(obs, ref)
    np.testing.assert_array_equal(info["xi"]["mass"], ref_info["xi"]["mass"])
    assert len(set(info["xi"]["mass"])) == 3  # each sub-env drew its own perturbed mass
    rng, ended, costs = np.random.default_rng(0), 0, 0.0
    space = sync.single_action_space
    for t in range(200):
        actions = rng.uniform(space.low, space.high, (3, *space.shape)).astype(space.dtype)
        mine, theirs = vec.step(actions), sync.step(actions)
        for name, a, b in zip(("obs", "reward", "terminated", "truncated"), mine, theirs, strict=False):
            np.testing.assert_array_equal(a, b, err_msg=f"step {t}: {name}")
        if "cost" in theirs[4]:
            np.testing.assert_array_equal(mine[4]["cost"], theirs[4]["cost"])
            np.testing.assert_array_equal(mine[4]["_cost"], theirs[4]["_cost"])
            for name, values in theirs[4]["constraints"].items():
                np.testing.assert_array_equal(mine[4]["constraints"][name], values)
            costs += float(theirs[4]["cost"].sum())
        ended += int(theirs[2].sum() + theirs[3].sum())
    assert ended >= 6 and costs > 0
    with pytest.raises(ValueError, match="apply to every sub-env alike"):
        BatchedXiEnv(env_id, 2, xis=[{}, {"delay_spec": {"enable": True, "actions": 1}}])


def test_a_bench_with_the_challenge_and_safety_records_and_reports_violation_rates(tmp_path):
    from typer.testing import CliRunner

    from mvc_bench import store
    from mvc_bench.agents import load_agent, parse_agent_spec, policy_of
    from mvc_cli import app
    from mvc_envs.evaluation import evaluate_policy, evaluation_envs

    out = tmp_path / "bench"
    result = CliRunner().invoke(app, [
        "bench", "--agent", "tiny_agents:make_tiny_agent", "--env", "InvertedPendulumXi-v0",
        "--variant", "hard",
        "--seeds", "2", "--source-steps", "100", "--target-steps", "50", "--eval-every", "50",
        "--eval-episodes", "2", "--challenge", "medium", "--safety", "--out", str(out)],
        env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    run = out / "InvertedPendulumXi-v0" / "tiny_agents-make_tiny_agent" / "seed_1"
    record = store.read_json(run / "results.json")
    challenge = {"combined_challenge": "medium", "safety_spec": {"enable": True}}
    assert record["protocol"]["challenge"] == challenge
    last = record["phases"]["source"]["curve"][-1]
    # The rate is the evaluation's own: the checkpoint on a fresh challenged env, by the protocol.
    env = gym.make("InvertedPendulumXi-v0", **challenge)
    spec = parse_agent_spec("tiny_agents:make_tiny_agent")
    agent = load_agent(spec, str(run / "source" / "model"), env, 1)
    costs = []
    returns = evaluate_policy(policy_of(agent, 1), evaluation_envs(env, 2), 2, 1, costs)
    assert returns == last["returns"]
    assert last["violation_rate"] == sum(c["violations"] for c in costs) / sum(c["steps"] for c in costs)
    report = CliRunner().invoke(app, ["report", str(out), "--out", str(tmp_path / "r.md")],
                                env={"COLUMNS": "200"})
    assert report.exit_code == 0, report.output
    text = (tmp_path / "r.md").read_text()
    rates = [store.read_json(run.parent / f"seed_{s}" / "results.json")
             ["phases"]["source"]["curve"][-1]["violation_rate"] for s in (0, 1)]
    section = text.split("InvertedPendulumXi-v0, source: safety constraints violated")[1]
    row = section.split("| tiny_agents:make_tiny_agent | 2 | ")[1]
    assert row.startswith(f"{np.mean(rates):.3f} [")
    # A challenged target is not at its id's registered physics: no normalised score, no
    # rliable figures, and the plot says why.
    plot = CliRunner().invoke(app, ["plot", str(out)], env={"COLUMNS": "400"})
    assert plot.exit_code == 0, plot.output
    assert (out / "InvertedPendulumXi-v0.png").is_file()
    assert not (out / "interval_estimates.png").exists()
    assert "a challenged or custom target is not normalised" in " ".join(plot.output.split())
