"""The dm_control suite ids: exact at default physics, edited through the one mechanism, and usable
by everything else (wrappers, vector envs, rendering, the bench)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from typer.testing import CliRunner

import mvc_envs
from mvc_envs import RandomizedXi, Uniform, XiObservation, make_vec
from mvc_envs.registration import DMC_ENVS

suite = pytest.importorskip("dm_control.suite")

ROOT = Path(__file__).resolve().parents[1]


def _domain_task(env_id: str) -> tuple[str, str]:
    """``dmc/CheetahRunXi-v0`` -> ``("cheetah", "run")``, from the Shimmy id it reproduces."""
    return tuple(DMC_ENVS[env_id][1].removeprefix("dm_control/").removesuffix("-v0").split("-"))


def _run(code: str, **env: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                          env={**os.environ, **env}, timeout=120)


def _model_arrays(model) -> dict[str, np.ndarray]:
    return {name: getattr(model, name) for name in dir(model)
            if not name.startswith("_") and isinstance(getattr(model, name), np.ndarray)}


def test_import_is_free_of_torch_and_dm_control_until_a_dmc_id_is_made():
    proc = _run(
        "import sys, gymnasium as gym, mvc_envs\n"
        "print(sorted(m for m in ('torch', 'dm_control', 'shimmy') if m in sys.modules))\n"
        "gym.make('PendulumXi-v0'); gym.make('HalfCheetahXi-Harder-v0')\n"
        "print(sorted(m for m in ('torch', 'dm_control', 'shimmy') if m in sys.modules))\n"
        "gym.make('dmc/CheetahRunXi-v0')\n"
        "print(sorted(m for m in ('torch', 'dm_control', 'shimmy') if m in sys.modules))\n")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines() == ["[]", "[]", "['dm_control', 'shimmy']"]


def test_without_dm_control_the_package_works_and_a_dmc_id_says_what_to_install():
    proc = _run(
        "import sys; sys.modules['dm_control'] = None  # as if it were not installed\n"
        "import gymnasium as gym, mvc_envs\n"
        "gym.make('PendulumXi-v0')\n"
        "try:\n"
        "    gym.make('dmc/WalkerWalkXi-v0')\n"
        "except ImportError as exc:\n"
        "    print(exc)\n")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("the dmc/ ids need dm-control and shimmy")
    assert "pip install 'dm-control>=1.0.20' 'shimmy>=2.0.1'" in proc.stdout


@pytest.mark.parametrize("env_id", list(DMC_ENVS))
def test_default_model_is_the_suite_model_array_for_array(env_id):
    ours = _model_arrays(gym.make(env_id).unwrapped.dm_physics.model.ptr)
    ref = _model_arrays(suite.load(*_domain_task(env_id)).physics.model.ptr)
    assert ours.keys() == ref.keys() and len(ours) > 400
    differ = [k for k in ref if not np.array_equal(ours[k], ref[k], equal_nan=True)]
    assert differ == []


def _flat(observation) -> np.ndarray:
    return np.concatenate([np.ravel(v) for v in observation.values()])


@pytest.mark.parametrize("env_id", list(DMC_ENVS))
def test_steps_exactly_as_suite_load_over_resets(env_id):
    """1300 steps: a reset at step 200, the 1000-step time limit at step 1200, then 100 more; the
    ``Dict`` observation beside the ``Box`` over the first 300 (the reset among them)."""
    seed = 11
    ref = suite.load(*_domain_task(env_id), task_kwargs={"random": seed})
    box, dicts = gym.make(env_id), gym.make(env_id, flatten_observation=False)
    keys = list(ref.observation_spec())
    assert box.unwrapped.observation_keys == tuple(keys) and list(dicts.observation_space) == keys
    timestep = ref.reset()
    obs, _ = box.reset(seed=seed)
    obs_dict, _ = dicts.reset(seed=seed)
    actions = np.random.default_rng(0).uniform(-1, 1, (1300, *box.action_space.shape))
    ends = []
    for i, action in enumerate(actions):
        np.testing.assert_array_equal(obs, _flat(timestep.observation))
        if i < 300:
            np.testing.assert_array_equal(gym.spaces.flatten(dicts.observation_space, obs_dict), obs)
        if i == 200:
            timestep = ref.reset()
            obs, _ = box.reset()
            obs_dict, _ = dicts.reset()
            continue
        timestep = ref.step(action)
        obs, reward, terminated, truncated, info = box.step(action)
        obs_dict, reward_d = dicts.step(action)[:2] if i < 300 else (obs_dict, reward)
        assert reward == reward_d == timestep.reward
        assert info["timestep.discount"] == timestep.discount
        assert (terminated, truncated) == (timestep.last() and timestep.discount == 0,
                                           timestep.last() and timestep.discount > 0)
        if timestep.last():
            ends.append(i)
            timestep = ref.reset()
            obs, _ = box.reset()
    assert ends == [1200]


def test_edits_equal_the_same_change_made_to_the_live_suite_model():
    """Gravity and damping need no recompile: dm_control's own edit of the compiled model is the
    reference for ours, made on the spec, step for step."""
    ref = suite.load("cheetah", "run", task_kwargs={"random": 3})
    ref.physics.model.opt.gravity[2] = -20.0
    for joint, value in {"bthigh": 12.0, "bshin": 9.0, "bfoot": 6.0}.items():
        ref.physics.named.model.dof_damping[joint] = value
    env = gym.make("dmc/CheetahRunXi-Harder-v0")
    timestep, (obs, _) = ref.reset(), env.reset(seed=3)
    for action in np.random.default_rng(1).uniform(-1, 1, (300, 6)):
        timestep = ref.step(action)
        obs, reward, *_ = env.step(action)
        assert reward == timestep.reward
    np.testing.assert_array_equal(obs, _flat(timestep.observation))
    assert env.unwrapped.xi["damping"] == {"bthigh": 12.0, "bshin": 9.0, "bfoot": 6.0, "fthigh": 4.5,
                                           "fshin": 3.0, "ffoot": 1.5}


def test_pendulum_length_carries_the_bob_and_mass_scales_it():
    env = gym.make("dmc/PendulumSwingupXi-Harder-v0").unwrapped
    model = env.dm_physics.named.model
    own = {k: v for k, v in env.xi.items() if k in ("gravity", "mass", "length", "damping")}
    assert own == {"gravity": -9.81, "mass": {"pole": 2.0}, "length": {"pole": 1.0},
                   "damping": {"hinge": 0.1}}
    assert env.default_xi["length"] == {"pole": 0.5} and env.default_xi["mass"] == {"pole": 1.0}
    np.testing.assert_array_equal(model.geom_pos["mass"], [0.0, 0.0, 1.0])
    # The massless pole leaves the bob alone: a 2 kg sphere of radius 0.05 m centred 1 m out.
    assert model.body_mass["pole"] == 2.0
    np.testing.assert_allclose(model.body_ipos["pole"], [0.0, 0.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(model.body_inertia["pole"], [0.4 * 2.0 * 0.05**2] * 3, rtol=1e-9)


def test_the_reacher_target_is_scaled_with_the_arm_s_reach():
    default = gym.make("dmc/ReacherEasyXi-v0").unwrapped
    short = gym.make("dmc/ReacherEasyXi-v0", length=0.05).unwrapped  # reach 0.12 m of 0.24
    for seed in (0, 1, 2):
        default.reset(seed=seed)
        short.reset(seed=seed)
        target = default.dm_physics.named.model.geom_pos["target"]
        np.testing.assert_allclose(short.dm_physics.named.model.geom_pos["target"][:2],
                                   0.5 * target[:2], rtol=1e-12)
        assert 0.05 <= np.hypot(*target[:2]) <= 0.20
        # The arm's start is the suite's draw, untouched.
        np.testing.assert_array_equal(short.dm_physics.data.qpos, default.dm_physics.data.qpos)
    short.set_xi({"length": {"arm": 0.24, "hand": 0.2}})  # reach 0.46: scale 23 / 12
    short.reset(seed=0)
    default.reset(seed=0)
    np.testing.assert_allclose(short.dm_physics.named.model.geom_pos["target"][:2],
                               23 / 12 * default.dm_physics.named.model.geom_pos["target"][:2],
                               rtol=1e-12)


def test_longer_hopper_legs_start_above_the_floor_as_the_default_ones_do():
    from mvc_envs.physics import lift_reference_height

    default = gym.make("dmc/HopperHopXi-v0").unwrapped
    assert lift_reference_height(default.model, ("torso", "")) == pytest.approx(0.06, abs=1e-9)
    assert default.dm_physics.named.model.body_pos["torso"][2] == 1.0
    # The legs hang straight down at qpos0: the torso rises by what they gained (thigh 0.33 m,
    # calf 0.32 m by default). Without the lift the lowest point would start at -0.07, -0.29
    # and +0.31 m.
    for length, rise in (({"calf": 0.45}, 0.13), (0.5, 0.35), (0.2, -0.25)):
        env = gym.make("dmc/HopperHopXi-v0", length=length).unwrapped
        assert lift_reference_height(env.model, ("torso", "")) == pytest.approx(0.06, abs=1e-9)
        assert env.dm_physics.named.model.body_pos["torso"][2] - 1.0 == pytest.approx(rise, abs=1e-9)


@pytest.mark.parametrize("kwargs", [
    {"mass": -1}, {"gravity": float("nan")}, {"length": 2}, {"damping": {"rootx": 1}},
    {"friction": {"head": -0.1}}, {"mass": 20, "density": 700},
])
def test_physics_errors_are_those_of_the_gymnasium_cheetah_word_for_word(kwargs):
    with pytest.raises(ValueError) as dmc_err:
        gym.make("dmc/CheetahRunXi-v0", **kwargs)
    with pytest.raises(ValueError) as gym_err:
        gym.make("HalfCheetahXi-v0", **kwargs)
    message = str(dmc_err.value)
    assert message == str(gym_err.value).replace("HalfCheetahXi-v0", "dmc/CheetahRunXi-v0")
    assert "valid" in message or "must be" in message or "not both" in message


@pytest.mark.filterwarnings("ignore:.*render_mode='rgb'.*:UserWarning")
@pytest.mark.parametrize(("kwargs", "message"), [
    ({"frame_skip": 2}, "unknown keyword 'frame_skip' for dmc/CheetahRunXi-v0; physics parameters: "
                        "gravity, mass, damping, density, friction, actuator_strength, stiffness, "
                        "armature, solref, wind, viscosity, medium_density, timestep; env keywords: "
                        "environment_kwargs, "
                        "flatten_observation, render_kwargs, render_mode, task_kwargs, visualize_reward; "
                        "challenge keywords: delay_spec, noise_spec, safety_spec, dimensionality_spec, "
                        "perturb_spec, combined_challenge"),
    ({"task_kwargs": {"seed": 1}}, "unknown task_kwargs 'seed' for dmc/CheetahRunXi-v0; valid: random, "
                                   "time_limit"),
    ({"environment_kwargs": {"physics": 1}}, "unknown environment_kwargs 'physics' for "
                                             "dmc/CheetahRunXi-v0; valid: control_timestep, n_sub_steps"),
    ({"render_mode": "rgb"}, "render_mode 'rgb' for dmc/CheetahRunXi-v0; valid: None, human, rgb_array"),
])
def test_other_bad_keywords_say_what_is_valid(kwargs, message):
    with pytest.raises(ValueError) as err:
        gym.make("dmc/CheetahRunXi-v0", **kwargs)
    assert message in str(err.value)


def test_task_and_environment_keywords_pass_through_as_in_suite_load():
    kwargs = {"task_kwargs": {"random": 4, "time_limit": 1.0}, "environment_kwargs": {"n_sub_steps": 2}}
    env, ref = gym.make("dmc/CheetahRunXi-v0", **kwargs), suite.load("cheetah", "run", **kwargs)
    obs, _ = env.reset()
    timestep = ref.reset()
    steps = 0
    while not timestep.last():
        timestep = ref.step(np.full(6, 0.2))
        obs, reward, _, truncated, _ = env.step(np.full(6, 0.2))
        steps += 1
        assert reward == timestep.reward
    np.testing.assert_array_equal(obs, _flat(timestep.observation))
    assert truncated and steps == 50  # 1 s of 2 x 0.01 s steps


def test_randomized_xi_observation_and_vector_envs():
    dists = {"gravity": Uniform(-20, -5), "damping.bthigh": Uniform(3, 12)}
    env = XiObservation(RandomizedXi(gym.make("dmc/CheetahRunXi-v0"), dists), keys=["gravity", "damping"])
    obs, info = env.reset(seed=5)
    draw = info["xi"]
    assert env.unwrapped.dm_physics.model.opt.gravity[2] == draw["gravity"]
    assert env.unwrapped.dm_physics.named.model.dof_damping["bthigh"] == draw["damping.bthigh"]
    np.testing.assert_allclose(obs[17:19], [draw["gravity"] / -9.81, draw["damping.bthigh"] / 6.0])
    # The rebuilt env is the env made with the drawn physics: same seed, same trajectory.
    fresh = gym.make("dmc/CheetahRunXi-v0", gravity=draw["gravity"],
                     damping={"bthigh": draw["damping.bthigh"]})
    fresh_obs, _ = fresh.reset(seed=5)
    np.testing.assert_array_equal(obs[:17], fresh_obs)
    for action in np.random.default_rng(2).uniform(-1, 1, (50, 6)):
        obs, reward, *_ = env.step(action)
        fresh_obs, fresh_reward, *_ = fresh.step(action)
        assert reward == fresh_reward
    np.testing.assert_array_equal(obs[:17], fresh_obs)
    assert env.reset(seed=5)[1]["xi"] == draw

    vec = make_vec("dmc/PendulumSwingupXi-v0", xis=[{}, {"mass": 2.0}])
    assert vec.observation_space.shape == (2, 3)
    vec.reset(seed=0)
    masses = [e.unwrapped.xi["mass"]["pole"] for e in vec.envs]
    assert masses == [1.0, 2.0]


def test_set_xi_rebuilds_keeps_the_task_and_a_bad_request_changes_nothing():
    import pickle

    env = gym.make("dmc/ReacherEasyXi-v0").unwrapped
    task = env.task
    env.set_xi({"damping": {"wrist": 0.05}})
    assert env.task is task and env.dm_physics.named.model.dof_damping["wrist"] == 0.05
    with pytest.raises(ValueError, match="unknown joint 'elbow' in damping"):
        env.set_xi({"damping": {"elbow": 1.0}})
    assert env.xi_request == {"damping": {"wrist": 0.05}} and env.xi["damping"]["wrist"] == 0.05
    assert pickle.loads(pickle.dumps(env)).xi == env.xi
    # Rebuilt and reseeded, it is the env made with that physics.
    made = gym.make("dmc/ReacherEasyXi-v0", damping={"wrist": 0.05})
    np.testing.assert_array_equal(env.reset(seed=9)[0], made.reset(seed=9)[0])
    for action in np.random.default_rng(3).uniform(-1, 1, (100, 2)):
        np.testing.assert_array_equal(env.step(action)[0], made.step(action)[0])


def test_schedules_edit_the_live_dm_control_model_within_an_episode():
    """``update_xi`` (and so ``ScheduledXi``) edits the model the dm_control ``Physics`` steps in
    place, as on the Gymnasium envs: no rebuild, the task's state kept."""
    from mvc_envs import Schedule, ScheduledXi

    env = ScheduledXi(gym.make("dmc/HopperHopXi-v0"), {
        "gravity": Schedule("drift_neg", -9.81, -30.0, -9.81, std=0.5),
        "mass.torso": Schedule("drift_pos", 3.0, 3.0, 10.0, std=0.5),
        "friction.floor": Schedule("random_walk", 1.0, 0.1, 2.0, std=0.1),
    }, every_steps=5)
    physics = env.unwrapped.dm_physics
    env.reset(seed=0)
    seen = [env.step(np.zeros(4))[4]["xi"] for _ in range(12)]
    assert seen[3] == seen[0] != seen[4] == seen[8] != seen[9]  # changes after steps 5 and 10
    assert env.unwrapped.dm_physics is physics and env.unwrapped.model is physics.model.ptr
    assert physics.model.opt.gravity[2] == seen[-1]["gravity"] < -9.81
    assert physics.named.model.body_mass["torso"] == pytest.approx(seen[-1]["mass.torso"], rel=1e-12)
    assert physics.named.model.geom_friction["floor", 0] == seen[-1]["friction.floor"]
    assert env.unwrapped.xi["mass"]["torso"] == pytest.approx(seen[-1]["mass.torso"], rel=1e-12)
def test_live_edits_within_an_episode_equal_dm_controls_own():
    """``update_xi`` of gravity and damping edits the live model, as dm_control's users do."""
    ref = suite.load("walker", "walk", task_kwargs={"random": 6})
    # Built with the elements to change (at their defaults), so that changing them can be live.
    env = gym.make("dmc/WalkerWalkXi-v0", gravity=-9.81, damping={"right_knee": 0.1}).unwrapped
    timestep, _ = ref.reset(), env.reset(seed=6)
    for i, action in enumerate(np.random.default_rng(4).uniform(-1, 1, (120, 6))):
        if i == 60:
            ref.physics.model.opt.gravity[2] = -15.0
            ref.physics.named.model.dof_damping["right_knee"] = 0.3
            assert env.update_xi({"gravity": -15.0, "damping": {"right_knee": 0.3}}) is True
        timestep = ref.step(action)
        obs, reward, *_ = env.step(action)
        assert reward == timestep.reward
    np.testing.assert_array_equal(obs, _flat(timestep.observation))
    assert env.xi["gravity"] == -15.0 and env.xi["damping"]["right_knee"] == 0.3
    assert env.update_xi({"density": 900.0}, rebuild=True) is False  # density recompiles
    assert env.xi["density"]["torso"] == pytest.approx(900.0)


def test_variants_are_registered_from_the_dmc_suite():
    dmc = mvc_envs.suites.load("dmc")
    assert list(dmc.tasks) == list(DMC_ENVS)
    for env_id, task in dmc.tasks.items():
        assert set(task.targets) == {"hard", "harder"}
        for variant in task.targets:
            vid = mvc_envs.variant_id(env_id, variant)
            assert vid == env_id.replace("Xi-v0", f"Xi-{variant.capitalize()}-v0")
            assert gym.spec(vid).kwargs == task.targets[variant]
            assert gym.spec(vid).max_episode_steps is None  # the task keeps time itself


def test_mvc_suite_dmc_states_each_change_from_default_to_target():
    from mvc_cli import app

    result = CliRunner().invoke(app, ["suite", "dmc"], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    assert "harder: mass.pole 1 -> 2, length.pole 0.5 -> 1" in result.output
    assert ("harder: gravity -9.81 -> -20, damping.bthigh 6 -> 12, damping.bshin 4.5 -> 9, "
            "damping.bfoot 3 -> 6") in result.output
    assert "hard: mass.hand 0.0356047 -> 0.0712094, density.hand 1000 -> 2000" in result.output
    assert result.output.count("hard: ") == 30 and result.output.count("harder: ") == 30
    assert "no change" not in result.output  # every target of the suite changes the model


def test_mvc_envs_shows_a_dmc_id_with_its_reference():
    from mvc_cli import app

    result = CliRunner().invoke(app, ["envs", "dmc/WalkerWalkXi-Harder-v0", "--json"])
    assert result.exit_code == 0, result.output
    [info] = json.loads(result.output)
    assert info["base"] == "dmc/WalkerWalkXi-v0" and info["reference"] == "dm_control/walker-walk-v0"
    assert info["xi"]["gravity"] == -20.0 and info["default_xi"]["damping"]["right_hip"] == 0.1


def test_rgb_array_equals_the_suite_render():
    """In a subprocess, because the GL backend is chosen when dm_control is first imported."""
    proc = _run(
        "import numpy as np, gymnasium as gym, mvc_envs\n"
        "from dm_control import suite\n"
        "ref = suite.load('walker', 'walk', task_kwargs={'random': 2})\n"
        "ref.reset()\n"
        "try:\n"
        "    expected = ref.physics.render(height=48, width=64, camera_id=0)\n"
        "except Exception as exc:\n"
        "    print('no GL:', exc); raise SystemExit\n"
        "env = gym.make('dmc/WalkerWalkXi-v0', render_mode='rgb_array',\n"
        "               render_kwargs={'height': 48, 'width': 64, 'camera_id': 0})\n"
        "env.reset(seed=2)\n"
        "image = env.render()\n"
        "print(image.shape, image.dtype, np.array_equal(image, expected), image.std() > 10)\n"
        "env.unwrapped.set_xi({'gravity': -15.0}); env.reset(seed=2)\n"
        "print(np.array_equal(env.render(), expected))\n",
        MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    assert proc.returncode == 0, proc.stderr
    if proc.stdout.startswith("no GL:"):
        pytest.skip(f"no offscreen OpenGL here (MUJOCO_GL=egl or osmesa): {proc.stdout}")
    # Gravity changes nothing before the first step: the same picture after the rebuild.
    assert proc.stdout.splitlines() == ["(48, 64, 3) uint8 True True", "True"]


@pytest.mark.skipif(bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")),
                    reason="with a display, rendering without MUJOCO_GL works")
def test_rendering_headless_without_mujoco_gl_says_what_to_set():
    proc = _run(
        "import os, gymnasium as gym, mvc_envs\n"
        "os.environ.pop('MUJOCO_GL', None)\n"
        "env = gym.make('dmc/PendulumSwingupXi-v0', render_mode='rgb_array')\n"
        "env.reset(seed=0)\n"
        "try:\n"
        "    env.render()\n"
        "except RuntimeError as exc:\n"
        "    print(exc)\n",
        MUJOCO_GL="")
    assert proc.returncode == 0, proc.stderr
    assert "set MUJOCO_GL=egl (or osmesa) in the environment before dm_control is imported" in proc.stdout


def test_mvc_bench_runs_sb3_and_mvc_on_a_dmc_id(tmp_path: Path):
    """Through the CLI only (``cli.app``), so it holds wherever the bench's code lives."""
    from mvc_cli import app

    suite_file = tmp_path / "dmc_short.yaml"
    suite_file.write_text(
        "name: dmc_short\n"
        "tasks:\n"
        "  dmc/PendulumSwingupXi-v0:\n"
        "    source: {task_kwargs: {time_limit: 1.0}}\n"  # 50-step episodes
        "    targets:\n"
        "      hard: {mass: 2.0, task_kwargs: {time_limit: 1.0}}\n")
    agents = tmp_path / "agents.yaml"
    agents.write_text(
        "sb3:TD3: {learning_starts: 50, buffer_size: 1000, policy_kwargs: {net_arch: [16]}}\n"
        "mvc: {transition_hidden: [16], reward_hidden: [16], termination_hidden: [16], "
        "value_hidden: [16], planner_starts: 8, model_batch_size: 16, value_batch_size: 16, "
        "buffer_size: 500, value_td: replay, model_train_every: 10, transfer_k: 2}\n")
    out = tmp_path / "results"
    result = CliRunner().invoke(app, [
        "bench", "--suite", str(suite_file), "--agent", "sb3:TD3", "--agent", "mvc",
        "--agent-config", str(agents), "--seeds", "1", "--source-steps", "100", "--target-steps", "100",
        "--eval-every", "50", "--eval-episodes", "1", "--out", str(out)])
    assert result.exit_code == 0, result.output
    said = " ".join(result.output.split())  # rich wraps long paths at the terminal's width
    assert "2 runs in" in said and "4 phases computed, 0 reused" in said
    for agent in ("sb3-TD3", "mvc"):
        run = out / "dmc" / "PendulumSwingupXi-v0" / agent / "seed_0"
        record = json.loads((run / "results.json").read_text())
        source, hard = record["phases"]["source"], record["phases"]["hard"]
        assert source["xi"]["mass"] == {"pole": 1.0} and hard["xi"]["mass"] == {"pole": 2.0}
        for phase in (source, hard):
            assert [p["step"] for p in phase["curve"]] == [0, 50, 100]
            # The swing-up's reward is 0 or 1 per step: a return counts upright steps, at most 50.
            returns = [r for p in phase["curve"] for r in p["returns"]]
            assert len(returns) == 3 and all(r == int(r) and 0 <= r <= 50 for r in returns)
    # Report and plot find runs of a namespaced id, one folder deeper than the others.
    report = CliRunner().invoke(app, ["report", str(out)], env={"COLUMNS": "200"})
    assert report.exit_code == 0, report.output
    assert "dmc/PendulumSwingupXi-v0" in report.output
    assert "sb3:TD3" in report.output and "mvc" in report.output
    plot = CliRunner().invoke(app, ["plot", str(out)])
    assert plot.exit_code == 0, plot.output
    assert (out / "dmc" / "PendulumSwingupXi-v0.png").is_file()
