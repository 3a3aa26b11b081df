"""The batched env (``mvc_envs.batched``): sub-env i equals its single env to the last bit, and
the vector-env contract, the SB3 view, the evaluation protocol and the refusals around it."""

from __future__ import annotations

import os
import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv

import mvc_envs
from mvc_envs import RandomizedXi, Schedule, ScheduledXi, Uniform
from mvc_envs.batched import BatchedXiEnv, batched_ids
from mvc_envs.evaluation import episode_seed, evaluate_policy, evaluation_envs

MUJOCO_IDS = [i for i in mvc_envs.ENVS if not i.startswith("dmc/")]


def varied(env_id: str) -> list[dict]:
    """Three requests: the default, a field edit (gravity, or else damping) and a structural one
    (length, else density, else mass), each 20-50 % off its default."""
    env = gym.make(env_id).unwrapped
    params, default = env.physics.params, env.default_xi

    def scaled(param, factor):
        value = default[param]
        return {k: v * factor for k, v in value.items()} if isinstance(value, dict) else value * factor

    if "gravity" in params:
        field = {"gravity": -12.0}
    else:
        field = {"damping": {k: v * 1.5 + 0.2 for k, v in default["damping"].items()}}
    structural = next(p for p in ("length", "density", "mass") if p in params)
    return [{}, field, {structural: scaled(structural, 1.2)}]


def assert_same_infos(mine: dict, theirs: dict, where: str) -> None:
    assert set(mine) == set(theirs), f"{where}: info keys {set(mine) ^ set(theirs)}"
    for key, value in theirs.items():
        if isinstance(value, dict):
            assert_same_infos(mine[key], value, f"{where}, {key}")
        elif value.dtype == object:
            for a, b in zip(mine[key], value, strict=True):
                np.testing.assert_array_equal(a, b, err_msg=f"{where}: info {key}")
        else:
            assert mine[key].dtype == value.dtype, f"{where}: info {key} dtype"
            np.testing.assert_array_equal(mine[key], value, err_msg=f"{where}: info {key}")


def assert_same_run(env_id: str, xis: list[dict], steps: int, threads: int, wrap=None,
                    seed: int | list = 3, mode: str | None = None, **kwargs) -> tuple[BatchedXiEnv, int]:
    """Step the batched env and a SyncVectorEnv of the single envs with the same random actions;
    every output equal. Returns the batched env and how many episodes ended."""
    extra = {"autoreset_mode": AutoresetMode(mode)} if mode else {}
    batched = BatchedXiEnv(env_id, len(xis), xis=xis, num_threads=threads, **(wrap or {}), **kwargs,
                           **extra)
    make = _wrapper(wrap)
    sync = SyncVectorEnv([lambda xi=xi: make(gym.make(env_id, **{**kwargs, **xi})) for xi in xis],
                         **extra)
    obs, info = batched.reset(seed=seed)
    ref_obs, ref_info = sync.reset(seed=seed)
    np.testing.assert_array_equal(obs, ref_obs)
    assert_same_infos(info, ref_info, "reset")
    space = sync.single_action_space
    rng = np.random.default_rng(seed)
    ended = 0
    for t in range(steps):
        actions = rng.uniform(space.low, space.high, (len(xis), *space.shape)).astype(space.dtype)
        mine, theirs = batched.step(actions), sync.step(actions)
        for name, a, b in zip(("obs", "reward", "terminated", "truncated"), mine, theirs, strict=False):
            assert a.dtype == b.dtype, f"{env_id} step {t}: {name} dtype"
            np.testing.assert_array_equal(a, b, err_msg=f"{env_id} step {t}: {name}")
        assert_same_infos(mine[4], theirs[4], f"{env_id} step {t}")
        ended += int(theirs[2].sum() + theirs[3].sum())
    return batched, ended


def _wrapper(wrap):
    def make(env):
        if wrap and wrap.get("randomize"):
            env = RandomizedXi(env, wrap["randomize"])
        if wrap and wrap.get("schedules"):
            env = ScheduledXi(env, wrap["schedules"], period=wrap.get("period", 1),
                              every_steps=wrap.get("every_steps"))
        return env
    return make


@pytest.mark.parametrize("env_id", MUJOCO_IDS)
def test_every_id_equals_its_single_envs_default_varied_and_randomised(env_id):
    # 400 steps each, with episodes ending (a 60-step limit, and the tasks' own terminations).
    _, ended = assert_same_run(env_id, [{}, {}], 400, threads=1, max_episode_steps=60)
    assert ended >= 12
    # A different xi per sub-env, one structural, and damping drawn at every reset.
    vec, _ = assert_same_run(env_id, varied(env_id), 400, threads=2, max_episode_steps=60,
                             wrap={"randomize": {"damping": Uniform(0.02, 1.5)}})
    assert vec.physics_mode == "models"  # a structural edit: each sub-env runs on its own model
    assert len({repr(xi["damping"]) for xi in vec.xis}) == 3  # each sub-env drew its own


@pytest.mark.parametrize("threads", [1, 2])
def test_halfcheetah_at_both_thread_counts_with_field_edits_by_expand(threads):
    xis = [{}, {"gravity": -15.0}, {"damping": {"bthigh": 12.0}}, {"friction": 0.8}]
    vec, _ = assert_same_run("HalfCheetahXi-v0", xis, 500, threads, max_episode_steps=150)
    assert vec.physics_mode == "expand"
    assert [xi["gravity"] for xi in vec.xis] == [-9.81, -15.0, -9.81, -9.81]
    assert vec._batch.expanded("opt.gravity")[:, 2].tolist() == [-9.81, -15.0, -9.81, -9.81]
    vec, _ = assert_same_run("HalfCheetahXi-v0", [{}, {}], 500, threads, max_episode_steps=150,
                             wrap={"randomize": {"gravity": Uniform(-20, -5)}})
    assert vec.physics_mode == "expand"
    vec, _ = assert_same_run("HalfCheetahXi-v0", xis[:2], 500, threads, max_episode_steps=150,
                             wrap={"randomize": {"mass": Uniform(10, 20)}})
    assert vec.physics_mode == "models"


def test_schedules_within_episodes_follow_scheduledxi():
    wrap = {"schedules": {"gravity": Schedule("random_walk", -9.81, -15, -5, std=0.5),
                          "damping": Schedule("drift_pos", 1.0, 1.0, 3.0, std=0.2)},
            "period": 2, "every_steps": 25}
    vec, ended = assert_same_run("InvertedPendulumXi-v0", [{}, {"mass": 6.0}], 600, 2, wrap=wrap,
                                 max_episode_steps=100)
    assert ended > 5
    gravities = {round(xi["gravity"], 9) for xi in vec.xis}
    assert len(gravities) == 2 and -9.81 not in gravities


def test_same_step_and_disabled_autoreset_modes():
    assert_same_run("HopperXi-v0", [{}, {"mass": 4.0}], 300, 2, mode="SameStep", max_episode_steps=40)
    # Disabled: the caller resets what ended (reset_mask), as SyncVectorEnv requires.
    mode = AutoresetMode.DISABLED
    vec = BatchedXiEnv("HopperXi-v0", 2, autoreset_mode=mode, max_episode_steps=30)
    sync = SyncVectorEnv([lambda: gym.make("HopperXi-v0", max_episode_steps=30)] * 2, autoreset_mode=mode)
    assert vec.metadata["autoreset_mode"] == mode
    np.testing.assert_array_equal(vec.reset(seed=1)[0], sync.reset(seed=1)[0])
    rng, resets = np.random.default_rng(0), 0
    for _ in range(200):
        actions = rng.uniform(-1, 1, (2, 3)).astype(np.float32)
        mine, theirs = vec.step(actions), sync.step(actions)
        for a, b in zip(mine[:4], theirs[:4], strict=True):
            np.testing.assert_array_equal(a, b)
        ended = theirs[2] | theirs[3]
        if ended.any():
            resets += 1
            again = vec.reset(options={"reset_mask": ended})[0], sync.reset(options={"reset_mask": ended})[0]
            np.testing.assert_array_equal(again[0][ended], again[1][ended])
    assert resets >= 6


def test_make_vec_is_the_batched_env_and_takes_the_ids_keywords():
    vec = gym.make_vec("HalfCheetahXi-Harder-v0", num_envs=3, num_threads=1)
    assert isinstance(vec, BatchedXiEnv) and vec.spec.id == "HalfCheetahXi-Harder-v0"
    assert vec.xis == [gym.make("HalfCheetahXi-Harder-v0").unwrapped.xi] * 3
    assert vec.single_observation_space == gym.make("HalfCheetah-v5").observation_space
    assert vec.observation_space.shape == (3, 17) and vec.action_space.shape == (3, 6)
    assert vec.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    # The v5 keywords apply to every sub-env; the limit comes from the spec, or max_episode_steps.
    vec = gym.make_vec("HopperXi-v0", num_envs=2, exclude_current_positions_from_observation=False,
                       max_episode_steps=7)
    assert vec.observation_space.shape == (2, 12) and vec.max_episode_steps == 7
    assert gym.make_vec("HopperXi-v0", num_envs=2).max_episode_steps == 1000
    # mvc_envs.make_vec is the alias with one xi per sub-env; a dm_control id stays synchronous.
    vec = mvc_envs.make_vec("ReacherXi-v0", xis=[{}, {"length": 0.12}])
    assert isinstance(vec, BatchedXiEnv) and vec.num_envs == 2
    assert isinstance(gym.make_vec("dmc/CheetahRunXi-v0", num_envs=2), SyncVectorEnv)
    assert set(batched_ids()) >= {*MUJOCO_IDS, "PendulumXi-Harder-v0", "HopperXi-GravityHalf-v0"}
    assert not any(i.startswith("dmc/") for i in batched_ids())


def test_seeds_masks_and_read_back():
    vec = BatchedXiEnv("PendulumXi-v0", 3, xis=[{}, {"mass": 2.0}, {"length": 0.5}])
    single = [gym.make("PendulumXi-v0", **xi) for xi in ({}, {"mass": 2.0}, {"length": 0.5})]
    obs, _ = vec.reset(seed=[5, 9, 11])
    for i, seed in enumerate([5, 9, 11]):
        np.testing.assert_array_equal(obs[i], single[i].reset(seed=seed)[0])
    assert vec.get_xi(2)["length"] == {"rod": 0.5} and vec.xis[1]["mass"] == {"rod": 2.0}
    # A reset mask resets only those sub-envs; the others keep their state and observation.
    vec.step(np.zeros((3, 1), np.float32))
    moved, *_ = vec.step(np.ones((3, 1), np.float32))
    again, _ = vec.reset(seed=[None, 7, None], options={"reset_mask": np.array([False, True, False])})
    np.testing.assert_array_equal(again[[0, 2]], moved[[0, 2]])
    np.testing.assert_array_equal(again[1], single[1].reset(seed=7)[0])
    with pytest.raises(ValueError, match="reset_mask"):
        vec.reset(options={"reset_mask": np.array([True, False])})
    with pytest.raises(ValueError, match="num_envs=3 entries, got 2"):
        vec.reset(seed=[1, 2])


@pytest.mark.parametrize("call, message", [
    (lambda: BatchedXiEnv("HopperXi-v0", 3, xis=[{}, {}]), "xis has 2 entries for num_envs=3"),
    (lambda: BatchedXiEnv("HopperXi-v0", 2, xis=[{}, {"mass": 2.0, "spring": 1.0}]),
     "sub-env 1 of HopperXi-v0: unknown keyword 'spring'"),
    (lambda: BatchedXiEnv("HopperXi-v0", 2, xis=[{}, {"damping": {"knee": 1.0}}]),
     "sub-env 1 of HopperXi-v0: unknown joint 'knee' in damping"),
    (lambda: BatchedXiEnv("HopperXi-v0", 0), "num_envs must be an int >= 1, got 0"),
    (lambda: BatchedXiEnv("HopperXi-v0", 2, num_threads=-1), "num_threads must be an int >= 0"),
    (lambda: BatchedXiEnv("dmc/CheetahRunXi-v0", 2), "dmc/CheetahRunXi-v0 has no batched form"),
    (lambda: BatchedXiEnv("Hoper-v9", 2), "unknown env id 'Hoper-v9'"),
    (lambda: BatchedXiEnv("HopperXi-v0", 2, autoreset_mode="later"), "unknown autoreset_mode 'later'"),
    (lambda: BatchedXiEnv("HopperXi-v0", 2, xis={"mass": 2.0}), "xis must be a list of mappings"),
    (lambda: BatchedXiEnv("HopperXi-v0", 2).step(np.zeros((3, 3))), r"actions must have shape \(2, 3\)"),
])
def test_bad_input_is_refused_with_the_reason(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_an_unstable_sub_env_is_truncated_as_its_single_env_and_the_others_go_on():
    xis = [{}, {"gravity": -1e6}, {}]
    with pytest.warns(RuntimeWarning, match=r"sub-env\(s\) \[1\]: the simulation went unstable"):
        vec, _ = assert_same_run("HalfCheetahXi-v0", xis, 30, threads=2, seed=[5, 0, 6])
    assert vec._autoreset.tolist() == [False, False, False]  # ended, then reset by NEXT_STEP
    # The single env truncates too, says why, and warns once (XiEnv.step).
    env = gym.make("HalfCheetahXi-v0", gravity=-1e6)
    env.reset(seed=0)
    with pytest.warns(RuntimeWarning, match="HalfCheetahXi-v0: the simulation went unstable") as caught:
        steps = [env.step(np.full(6, 0.5, np.float32)) for _ in range(3)]
    assert len(caught) == 1
    assert steps[0][3] is True and steps[0][4]["physics_unstable"] is True


def test_sb3_agents_train_on_the_view_as_on_dummyvecenv():
    import torch
    from stable_baselines3 import PPO, TD3
    from stable_baselines3.common.vec_env import DummyVecEnv

    from mvc_envs.sb3 import BatchedVecEnv

    torch.set_num_threads(1)
    xis = [{}, {"gravity": -12.0}, {"length": 0.6}]
    for algo, kwargs in ((PPO, {"n_steps": 64, "batch_size": 64, "n_epochs": 1}),
                         (TD3, {"learning_starts": 50, "train_freq": 1})):
        params = []
        for venv in (BatchedVecEnv("HopperXi-v0", 3, xis=xis, max_episode_steps=50),
                     DummyVecEnv([lambda xi=xi: gym.make("HopperXi-v0", max_episode_steps=50, **xi)
                                  for xi in xis])):
            model = algo("MlpPolicy", venv, seed=0, device="cpu", **kwargs).learn(300)
            params.append(torch.nn.utils.parameters_to_vector(model.policy.parameters()).detach())
        assert torch.equal(params[0], params[1]), algo.__name__


def test_an_evaluation_through_the_batched_env_gives_the_sequential_returns():
    env = gym.make("HopperXi-v0", gravity=-12.0, max_episode_steps=120)

    def policy(obs):  # row by row (a matrix product's rounding may depend on the batch size)
        return np.tanh(0.5 * obs[:, 2:5] - 0.3 * obs[:, 6:9])

    together = evaluation_envs(env, 4)
    assert isinstance(together, BatchedXiEnv) and together.num_envs == 4
    assert together.xis[0] == env.unwrapped.xi
    batched = evaluate_policy(policy, together, 7, seed=3)
    sequential = evaluate_policy(policy, env, 7, seed=3)
    assert batched == sequential
    env.reset(seed=episode_seed(3, 0))
    # An env whose physics changed after construction cannot be rebuilt from its spec.
    env.unwrapped.set_xi({"gravity": -5.0})
    assert isinstance(evaluation_envs(env, 4), list)


def test_render_shows_the_chosen_sub_envs_state():
    code = (
        "import numpy as np, gymnasium as gym, mvc_envs\n"
        "from mvc_envs.batched import BatchedXiEnv\n"
        "vec = BatchedXiEnv('HopperXi-v0', 2, render_mode='rgb_array', width=64, height=48,\n"
        "                   render_envs=[1])\n"
        "single = gym.make('HopperXi-v0', render_mode='rgb_array', width=64, height=48)\n"
        "vec.reset(seed=0); single.reset(seed=1)\n"
        "try:\n"
        "    single.render()\n"
        "except Exception as exc:\n"
        "    print('no GL:', exc); raise SystemExit\n"
        "for _ in range(5):\n"
        "    a = np.full((2, 3), 0.5, np.float32); vec.step(a); single.step(a[1])\n"
        "(frame,) = vec.render()\n"
        "print(frame.shape, np.array_equal(frame, single.render()), frame.std() > 5)\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env={**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")})
    assert proc.returncode == 0, proc.stderr
    if proc.stdout.startswith("no GL:"):
        pytest.skip(f"no offscreen OpenGL here: {proc.stdout}")
    assert proc.stdout.split() == ["(48,", "64,", "3)", "True", "True"]
