"""At default parameters the Xi envs are their references, step for step."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import mvc_envs
from mvc_envs.base import XiEnv

MUJOCO_PAIRS = [
    ("ReacherXi-v0", "Reacher-v5"),
    ("InvertedPendulumXi-v0", "InvertedPendulum-v5"),
    ("InvertedDoublePendulumXi-v0", "InvertedDoublePendulum-v5"),
    ("HalfCheetahXi-v0", "HalfCheetah-v5"),
    ("HopperXi-v0", "Hopper-v5"),
    ("Walker2dXi-v0", "Walker2d-v5"),
    ("AntXi-v0", "Ant-v5"),
    ("SwimmerXi-v0", "Swimmer-v5"),
    ("HumanoidXi-v0", "Humanoid-v5"),
    ("HumanoidStandupXi-v0", "HumanoidStandup-v5"),
    ("PusherXi-v0", "Pusher-v5"),
]
# Steps per pair; the first four run past their time limit, the others reset halfway through
# if no episode has ended by then (the Swimmer and HumanoidStandup never terminate).
STEPS = {"ReacherXi-v0": 1200, "InvertedPendulumXi-v0": 1200, "InvertedDoublePendulumXi-v0": 1200,
         "HalfCheetahXi-v0": 1200}


@pytest.mark.parametrize(("xi_id", "ref_id"), MUJOCO_PAIRS)
def test_default_env_reproduces_v5_exactly(xi_id, ref_id):
    env, ref = gym.make(xi_id), gym.make(ref_id)
    assert env.observation_space == ref.observation_space
    assert env.action_space == ref.action_space
    assert env.spec.max_episode_steps == ref.spec.max_episode_steps
    actions = np.random.default_rng(0)
    obs, _ = env.reset(seed=7)
    ref_obs, _ = ref.reset(seed=7)
    np.testing.assert_array_equal(obs, ref_obs)
    resets = 0
    steps = STEPS.get(xi_id, 300)
    for t in range(steps):
        a = actions.uniform(env.action_space.low, env.action_space.high).astype(np.float32)
        o, r, term, trunc, _ = env.step(a)
        ro, rr, rterm, rtrunc, _ = ref.step(a)
        np.testing.assert_array_equal(o, ro)
        assert (r, term, trunc) == (rr, rterm, rtrunc)
        if term or trunc or (t == steps // 2 and not resets):
            resets += 1
            o, _ = env.reset(seed=t)
            ro, _ = ref.reset(seed=t)
            np.testing.assert_array_equal(o, ro)
    assert resets >= 1


@pytest.mark.parametrize(("xi_id", "ref_id"), MUJOCO_PAIRS)
def test_default_model_equals_reference_model(xi_id, ref_id):
    model = gym.make(xi_id).unwrapped.model
    ref = gym.make(ref_id).unwrapped.model
    for field in ("body_mass", "body_inertia", "body_pos", "dof_damping", "geom_size", "geom_friction"):
        np.testing.assert_array_equal(getattr(model, field), getattr(ref, field), err_msg=field)
    np.testing.assert_array_equal(model.opt.gravity, ref.opt.gravity)


def test_v5_keywords_pass_through_unchanged():
    env = gym.make("HalfCheetahXi-v0", ctrl_cost_weight=0.5, exclude_current_positions_from_observation=False)
    ref = gym.make("HalfCheetah-v5", ctrl_cost_weight=0.5, exclude_current_positions_from_observation=False)
    assert env.observation_space.shape == ref.observation_space.shape == (18,)
    env.reset(seed=3)
    ref.reset(seed=3)
    a = np.full(6, 0.5, dtype=np.float32)
    assert env.step(a)[1] == ref.step(a)[1]


@pytest.mark.parametrize("env_id", mvc_envs.ENVS)
def test_every_env_passes_check_env_and_pickles(env_id):
    import copy
    import pickle

    env = gym.make(env_id).unwrapped
    check_env(env, skip_render_check=True)
    assert pickle.loads(pickle.dumps(env)).xi == env.xi
    assert copy.deepcopy(env).xi == env.xi
    assert gym.make(env.spec).unwrapped.xi == env.xi


@pytest.mark.parametrize("env_id", [i for i in mvc_envs.ENV_IDS if i not in mvc_envs.ENVS])
def test_every_variant_makes_and_steps(env_id):
    # A variant runs its base env's code with other physics: that physics compiles and steps
    # (pickling and rebuilding with physics: test_perturbed_env_pickles_with_its_physics).
    env = gym.make(env_id)
    env.reset(seed=0)
    assert np.all(np.isfinite(env.step(env.action_space.sample())[0]))
    assert env.unwrapped.xi != env.unwrapped.default_xi


def test_make_by_module_path_needs_no_import():
    env = gym.make("mvc_envs:PendulumXi-Harder-v0")
    assert env.unwrapped.xi["mass"] == {"rod": 2.0}


def test_perturbed_env_pickles_with_its_physics():
    import pickle

    env = gym.make("HalfCheetahXi-v0", gravity=-20, damping={"bthigh": 12}).unwrapped
    clone = pickle.loads(pickle.dumps(env))
    assert clone.xi["gravity"] == -20.0 and clone.xi["damping"]["bthigh"] == 12.0
    assert clone.model.opt.gravity[2] == -20.0


@pytest.mark.parametrize(("xi_id", "ref_id", "kwargs"), [
    ("HopperXi-v0", "Hopper-v5", {"healthy_z_range": (1.0, 2.0), "forward_reward_weight": 2.0}),
    ("Walker2dXi-v0", "Walker2d-v5", {"exclude_current_positions_from_observation": False}),
    ("AntXi-v0", "Ant-v5", {"include_cfrc_ext_in_observation": False, "ctrl_cost_weight": 0.1}),
    ("SwimmerXi-v0", "Swimmer-v5", {"forward_reward_weight": 0.5}),
    ("HumanoidXi-v0", "Humanoid-v5", {"include_cinert_in_observation": False}),
    ("HumanoidStandupXi-v0", "HumanoidStandup-v5", {"uph_cost_weight": 2.0}),
    ("PusherXi-v0", "Pusher-v5", {"reward_near_weight": 1.0}),
])
def test_new_envs_take_v5_keywords(xi_id, ref_id, kwargs):
    env, ref = gym.make(xi_id, **kwargs), gym.make(ref_id, **kwargs)
    assert env.observation_space == ref.observation_space
    np.testing.assert_array_equal(env.reset(seed=1)[0], ref.reset(seed=1)[0])
    a = np.full(env.action_space.shape, 0.3, dtype=np.float32)
    for _ in range(5):
        o, r, *_ = env.step(a)
        ro, rr, *_ = ref.step(a)
    np.testing.assert_array_equal(o, ro)
    assert r == rr


@pytest.mark.parametrize("env_id", list(mvc_envs.ENVS))
def test_docstring_documents_every_parameter(env_id):
    # The class that declares the schema documents it: the env's own class, or for a dm_control
    # task its domain's (the tasks of a domain share its schema and its docstring).
    from mvc_envs.base import XiParameters
    from mvc_envs.xi import UNIVERSAL

    cls = next(c for c in type(gym.make(env_id).unwrapped).__mro__ if "physics" in vars(c))
    for param in cls.physics.params:
        # The parameters every model has are documented once, for all envs.
        where = XiParameters if param in UNIVERSAL else cls
        assert f"| `{param}`" in where.__doc__, param
    for param in cls.physics.refused:
        if param == "solref" and "friction" in cls.physics.refused:
            continue  # refused with friction, for the same reason (PhysicsSchema)
        assert f"``{param}``" in cls.__doc__ and "refused" in cls.__doc__, param


@pytest.mark.parametrize(("xi_id", "ref_id"), MUJOCO_PAIRS)
def test_step_is_the_v5_code(xi_id, ref_id):
    # No per-step code of ours: the step is v5's own function (the Reacher and the double
    # pendulum change their reset or their model for length edits, never the step).
    # XiEnv.step only passes it through, to report a simulation gone unstable.
    cls, ref_cls = type(gym.make(xi_id).unwrapped), type(gym.make(ref_id).unwrapped)
    assert [k for k in cls.__mro__ if "step" in vars(k)][:2] == [XiEnv, ref_cls]
    assert cls._get_obs is ref_cls._get_obs
