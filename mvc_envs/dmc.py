"""The dm_control suite with settable physics: ``dmc/<Domain><Task>Xi-v0``.

Each id is one task of ``dm_control.suite``: the domain's own ``Physics`` subclass and ``Task``,
with the time limit and control time step its loader uses, on a model that
``mvc_envs.physics.build_model`` builds from the suite's own MJCF file (the one mechanism of every
Xi env: same keywords, same checks, same ``ValueError``s). With no physics keyword the model is
the suite's model bit for bit, and the env is ``suite.load(domain, task)`` step for step.

The Gymnasium side is Shimmy's ``DmControlCompatibilityV0``, as Farama's ``dm_control/...`` ids
use it: its action space, seeding (``reset(seed=s)`` reseeds the task's ``RandomState`` exactly
as ``task_kwargs={"random": s}`` does), step conversion (``terminated`` when the task ends with
discount 0, ``truncated`` at the time limit) and rendering. On top of it this module flattens the
observation ``Dict`` into one ``Box``, in dm_control's key order, so that an SB3 ``MlpPolicy``
takes it; ``flatten_observation=False`` keeps the ``Dict``.

This module imports dm_control and Shimmy (about a second, once); ``import mvc_envs`` does not
import it: only making a ``dmc/`` id does.
"""

from __future__ import annotations

import importlib
import math
import warnings
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import mujoco
import numpy as np
from gymnasium import spaces
from gymnasium.utils import EzPickle

from mvc_envs.base import XiParameters, rendered
from mvc_envs.physics import MODEL_SOURCES, model_facts, unstable_message
from mvc_envs.xi import PhysicsSchema

try:
    with warnings.catch_warnings():
        # Without a display, dm_control's probe of GLFW warns; offscreen rendering needs
        # MUJOCO_GL=egl or osmesa anyway (see the README), so the warning tells nobody anything.
        warnings.filterwarnings("ignore", message=".*DISPLAY environment variable is missing.*")
        from dm_control import suite
        from dm_control.mujoco import wrapper
        from dm_control.rl import control
        from shimmy.dm_control_compatibility import DmControlCompatibilityV0
        from shimmy.utils.dm_env import dm_env_step2gym_step
except ImportError as exc:
    raise ImportError(
        f"the dmc/ ids need dm-control and shimmy, dependencies of mvc-transfer that are not "
        f"importable here ({exc}); install them with: pip install 'dm-control>=1.0.20' 'shimmy>=2.0.1'"
    ) from exc

SUITE_DIR = Path(suite.__file__).parent

TASK_KEYWORDS = ("random", "time_limit")
"""``task_kwargs`` a suite task takes, as in ``suite.load(domain, task, task_kwargs=...)``."""
ENVIRONMENT_KEYWORDS = ("control_timestep", "n_sub_steps", "flat_observation", "legacy_step")
"""``environment_kwargs`` of ``control.Environment``, as in ``suite.load(..., environment_kwargs=...)``."""


@dataclass(frozen=True)
class SuiteTask:
    """One task of ``dm_control.suite`` as its loader function builds it.

    These mirror the loader functions (``cartpole.swingup`` builds ``Balance(swing_up=True,
    sparse=False)`` with a 10 s limit, ...); the tests hold every id to ``suite.load`` step for step.
    """

    domain: str
    name: str
    task_class: str
    """Class of the domain module that is the task."""
    time_limit: float
    """Episode length, s (the loader's default ``time_limit``)."""
    task_arguments: dict[str, Any] = field(default_factory=dict)
    """Keywords the loader passes to the task class, besides ``random``."""
    control_timestep: float | None = None
    """Seconds per env step where the loader sets one; else one physics step per env step."""
    model: str | None = None
    """Where the loader builds its model in Python: the name of that builder in
    ``mvc_envs.physics.MODEL_SOURCES``; else the model is the domain's MJCF file."""

    @property
    def model_path(self) -> str:
        """The domain's MJCF file, which ``get_model_and_assets`` reads (its includes resolve
        beside it), or the name of the model the loader builds in Python."""
        return self.model or str(SUITE_DIR / f"{self.domain}.xml")


class DmcXiEnv(XiParameters, DmControlCompatibilityV0):
    """A dm_control suite task with settable physics, as a Gymnasium env (one subclass per id).

    ## Keywords
    | Keyword               | Default | Meaning                                                      |
    |-----------------------|---------|--------------------------------------------------------------|
    | physics keywords      | -       | those of the domain (its class docstring; ``mvc envs``)      |
    | `flatten_observation` | True    | one ``Box``: the observation's entries raveled and concatenated in dm_control's key order; False: Shimmy's ``Dict`` (keys in dm_control's order) |
    | `task_kwargs`         | None    | as ``suite.load``'s: ``random`` (seed of the task's ``RandomState``), ``time_limit`` (s) |
    | `environment_kwargs`  | None    | as ``suite.load``'s: ``control_timestep``, ``n_sub_steps``, ``flat_observation``, ``legacy_step`` |
    | `visualize_reward`    | False   | as ``suite.load``'s: colour the bodies by the reward         |
    | `render_mode`         | None    | ``"rgb_array"``, ``"depth_array"``, ``"multi_camera"`` or ``"human"`` (Shimmy's) |
    | `render_kwargs`       | None    | ``width``, ``height``, ``camera_id`` of ``physics.render``   |

    ## Spaces, rewards, episode end
    The task's own: actions in [-1, 1] (float64), rewards in [0, 1]; an episode ends at the time
    limit (``truncated``; 1000 steps for every task here) or, where the task ends it, with discount
    0 (``terminated``). The discount is in ``info["timestep.discount"]``. ``gym.make`` adds no
    ``TimeLimit``: the task keeps time itself, as with Shimmy's ids.

    With ``flatten_observation`` the observation is a float64 ``Box(-inf, inf)``; its layout, key
    by key, is ``observation_keys`` (with each key's shape in ``observation_shapes``).
    """

    suite_task: ClassVar[SuiteTask]
    metadata: ClassVar[dict[str, Any]] = {
        "render_modes": ["human", "rgb_array", "depth_array", "multi_camera"],
        "render_fps": 100,
    }

    def __init__(
        self,
        flatten_observation: bool = True,
        task_kwargs: dict[str, Any] | None = None,
        environment_kwargs: dict[str, Any] | None = None,
        visualize_reward: bool = False,
        render_mode: str | None = None,
        render_kwargs: dict[str, Any] | None = None,
        **physics: Any,
    ) -> None:
        valid = frozenset({"flatten_observation", "task_kwargs", "environment_kwargs",
                           "visualize_reward", "render_mode", "render_kwargs"})
        request = self._take_request(physics, valid)
        task_kwargs, environment_kwargs = dict(task_kwargs or {}), dict(environment_kwargs or {})
        _check_keys("task_kwargs", task_kwargs, TASK_KEYWORDS, self.env_id)
        _check_keys("environment_kwargs", environment_kwargs, ENVIRONMENT_KEYWORDS, self.env_id)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode {render_mode!r} for {self.env_id}; valid: None, "
                             f"{', '.join(self.metadata['render_modes'])}")
        self.fullpath = self.suite_task.model_path
        self._xi_request = request
        self._environment_kwargs = environment_kwargs
        self._time_limit = task_kwargs.get("time_limit", self.suite_task.time_limit)
        model = self._compile(request)
        task = self._make_task(task_kwargs.get("random"))
        if visualize_reward:
            task.visualize_reward = True
        self.metadata = dict(self.metadata)  # Shimmy writes render_fps into it: keep that per env
        DmControlCompatibilityV0.__init__(self, self._environment(model, task), render_mode, render_kwargs)
        self.metadata["render_fps"] = round(1.0 / self._env.control_timestep())
        self.flatten_observation = bool(flatten_observation)
        spec = self._env.observation_spec()
        self.observation_keys: tuple[str, ...] = tuple(spec)
        self.observation_shapes: dict[str, tuple[int, ...]] = {k: tuple(v.shape) for k, v in spec.items()}
        if self.flatten_observation:
            size = sum(int(np.prod(s)) for s in self.observation_shapes.values())
            self.observation_space = spaces.Box(-np.inf, np.inf, (size,), np.float64)
        else:
            # Shimmy's Dict sorts its keys; keep dm_control's order, the order of each observation.
            self.observation_space = spaces.Dict(
                OrderedDict((k, self.observation_space[k]) for k in self.observation_keys))
        # Record what this class received, physics included, so pickling and deepcopy rebuild it.
        EzPickle.__init__(self, flatten_observation=flatten_observation, task_kwargs=task_kwargs,
                          environment_kwargs=environment_kwargs, visualize_reward=visualize_reward,
                          render_mode=render_mode, render_kwargs=render_kwargs, **request)

    def _make_task(self, random: Any) -> Any:
        domain = importlib.import_module(f"dm_control.suite.{self.suite_task.domain}")
        task_class = getattr(domain, self.suite_task.task_class)
        return task_class(**self.suite_task.task_arguments, random=random)

    def _environment(self, model: mujoco.MjModel, task: Any) -> control.Environment:
        """The loader's ``control.Environment`` around ``model``: its Physics class, limit, time step."""
        domain = importlib.import_module(f"dm_control.suite.{self.suite_task.domain}")
        physics = domain.Physics.from_model(wrapper.MjModel(model))
        timestep = {} if self.suite_task.control_timestep is None else {
            "control_timestep": self.suite_task.control_timestep}
        default = model_facts(self.fullpath, self.physics).timestep
        if float(model.opt.timestep) != default and not {"control_timestep", "n_sub_steps"} & set(
                self._environment_kwargs):
            # Another timestep: the control step keeps its duration (more or fewer sub-steps).
            timestep = {"control_timestep": self.suite_task.control_timestep or default}
        return control.Environment(physics, task, time_limit=self._time_limit,
                                   **{**timestep, **self._environment_kwargs})

    def _base_steps(self) -> int:
        default = model_facts(self.fullpath, self.physics).timestep
        return max(1, round((self.suite_task.control_timestep or default) / default))

    @property
    def model(self) -> mujoco.MjModel:
        """The ``MjModel`` the dm_control ``Physics`` simulates (``update_xi`` edits it live)."""
        return self._env.physics.model.ptr

    @property
    def dm_physics(self) -> Any:
        """The dm_control ``Physics`` this env steps (``physics`` here is the schema, as on every Xi env)."""
        return self._env.physics

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[Any, dict[str, Any]]:
        """Start an episode; ``seed`` reseeds the task's ``RandomState`` (Shimmy's reset)."""
        obs, info = super().reset(seed=seed, options=options)
        return (_flatten(obs) if self.flatten_observation else obs), info

    def step(self, action: np.ndarray) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        """One control step of the task, as Shimmy's step, with the observation flattened.

        Where the simulation goes unstable (dm_control raises ``PhysicsError``: MuJoCo's warnings
        of a bad qpos, qvel or qacc rose), the step is truncated with the observation and reward
        of the state MuJoCo left, ``info["physics_unstable"]`` is True, and Python warns once."""
        from dm_control.rl.control import PhysicsError

        try:
            if not self.flatten_observation:
                return super().step(action)
            timestep = self._env.step(action)
        except PhysicsError:
            return self._unstable_step()
        # Shimmy's conversion of all but the observation: its copy of the observation dict costs
        # more than flattening it, and the Box is all that is returned.
        _, reward, terminated, truncated, info = dm_env_step2gym_step(timestep._replace(observation=()))
        if self.render_mode == "human":
            self.viewer.render(self.render_mode)
        return _flatten(timestep.observation), reward, terminated, truncated, info

    def _unstable_step(self) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        if not getattr(self, "_warned_unstable", False):
            self._warned_unstable = True
            warnings.warn(unstable_message(self.env_id), RuntimeWarning, stacklevel=3)
        env = self._env
        observation = env.task.get_observation(env.physics)
        reward = float(env.task.get_reward(env.physics) or 0.0)
        obs = _flatten(observation) if self.flatten_observation else dict(observation)
        return obs, reward, False, True, {"physics_unstable": True}

    def render(self) -> np.ndarray | None:
        """Shimmy's render (``physics.render`` with ``render_kwargs``), with a hint where GL is missing."""
        return rendered(super().render, "dm_control", "before dm_control is imported, that is "
                        "before the first dmc/ id is made")

    def set_xi(self, request: dict[str, Any]) -> None:
        """Rebuild the model from a new request (all of it; unnamed parameters return to default).

        The task, and so its random state, is kept; call ``reset`` afterwards. A bad request raises
        ``ValueError`` and leaves the env as it was.
        """
        model = self._compile(request)
        old = self._env
        self._env = self._environment(model, old.task)
        old.physics.free()
        self._remember(request)


def _flatten(observation: dict[str, Any]) -> np.ndarray:
    """The entries of a dm_control observation, each raveled, in its (dm_control's) key order."""
    return np.concatenate(tuple(observation.values()), axis=None)


def _check_keys(name: str, given: dict[str, Any], valid: tuple[str, ...], env_id: str) -> None:
    unknown = sorted(set(given) - set(valid))
    if unknown:
        raise ValueError(f"unknown {name} {', '.join(map(repr, unknown))} for {env_id}; "
                         f"valid: {', '.join(valid)}")


# --- the domains: one schema each ----------------------------------------------------------------

NO_CONTACT = "the model disables contacts (<flag contact=\"disable\"/>), so friction never acts"
NO_CONSTRAINT = ("the model disables all constraints, contacts among them (<flag constraint="
                 "\"disable\"/>), so friction never acts")
EXPLICIT_MASSES = "every geom's mass is given explicitly, so a density sets no mass"


class PendulumXiEnv(DmcXiEnv):
    """The dm_control pendulum with settable physics.

    A pole on a hinge with a 1 kg bob at its end (the pole itself is massless). ``friction`` and
    ``density`` are refused (``ValueError``): contacts are off, and every mass is explicit.

    | Parameter  | Scalar form means                      | Default | Mapping keys |
    |------------|----------------------------------------|---------|--------------|
    | `gravity`  | z-component of gravity, m/s^2          | -9.81   | - (or a 3-vector) |
    | `mass`     | mass of the pole body (its bob), kg    | 1       | pole         |
    | `length`   | length of the pole, hinge to bob, m    | 0.5     | pole         |
    | `damping`  | damping of the hinge, N*m*s/rad        | 0.1     | hinge        |

    ``friction`` is refused (``ValueError``): contacts are off. A longer pole carries the bob to
    its new end. ``dmc`` suite: Hard doubles the mass (1 -> 2);
    Harder also doubles the length (0.5 -> 1), as Table 2 does for Pendulum.
    """

    physics = PhysicsSchema(
        params=("gravity", "mass", "length", "damping"),
        refused={"friction": NO_CONTACT, "density": EXPLICIT_MASSES},
        mass_bodies=("pole",),
        links={"pole": "pole"},
        damping_joints=("hinge",),
        scalar_doc={"mass": "mass of the pole body (its bob)", "length": "length of the pole, hinge to bob",
                    "damping": "damping of the hinge"},
    )


class CartpoleXiEnv(DmcXiEnv):
    """The dm_control cart-pole with settable physics.

    A 1 kg cart on a rail with a 0.1 kg, 1 m pole on a hinge. ``friction`` and ``density`` are
    refused (``ValueError``): contacts are off, and every mass is explicit.

    | Parameter  | Scalar form means                         | Default | Mapping keys       |
    |------------|-------------------------------------------|---------|--------------------|
    | `gravity`  | z-component of gravity, m/s^2             | -9.81   | - (or a 3-vector)  |
    | `mass`     | mass of the pole, kg                      | 0.1     | cart, pole_1       |
    | `length`   | length of the pole, m                     | 1       | pole_1             |
    | `damping`  | damping of both joints (N*s/m for the slider) | slider 5e-4, hinge_1 2e-6 | slider, hinge_1 |

    ``friction`` is refused (``ValueError``): contacts are off.
    ``dmc`` suite: Hard sets gravity to -15; Harder sets gravity to -20 and damps the slider
    (0.5 N*s/m) and the hinge (0.01 N*m*s/rad): the defaults are near zero, so doubling them, as
    Table 2 does for InvertedPendulum, would change nothing.
    """

    physics = PhysicsSchema(
        params=("gravity", "mass", "length", "damping"),
        refused={"friction": NO_CONTACT, "density": EXPLICIT_MASSES},
        mass_bodies=("pole_1",),
        links={"pole_1": "pole_1"},
        damping_joints=("slider", "hinge_1"),
        scalar_doc={"mass": "mass of the pole", "length": "length of the pole",
                    "damping": "damping of both joints (slider, hinge_1)"},
    )


class AcrobotXiEnv(DmcXiEnv):
    """The dm_control acrobot with settable physics.

    Two 1 kg, 1 m arms; only the elbow is actuated. ``friction`` and ``density`` are refused
    (``ValueError``): constraints, contacts among them, are off, and every mass is explicit.

    | Parameter  | Scalar form means                       | Default | Mapping keys          |
    |------------|-----------------------------------------|---------|-----------------------|
    | `gravity`  | z-component of gravity, m/s^2           | -9.81   | - (or a 3-vector)     |
    | `mass`     | total mass of the two arms, kg          | 2       | upper_arm, lower_arm  |
    | `length`   | length of each arm, m                   | 1       | upper_arm, lower_arm  |
    | `damping`  | damping of both joints, N*m*s/rad       | 0.05    | shoulder, elbow       |

    ``friction`` is refused (``ValueError``): with constraints off, no contact acts. A longer
    upper arm carries the lower one with it; the target stays at 4 m.
    ``dmc`` suite: Hard sets gravity to -15; Harder sets gravity to -20 and doubles the damping of
    both joints (0.05 -> 0.1), as Table 2 does for InvertedDoublePendulum.
    """

    physics = PhysicsSchema(
        params=("gravity", "mass", "length", "damping"),
        refused={"friction": NO_CONSTRAINT, "density": EXPLICIT_MASSES},
        mass_bodies=("upper_arm", "lower_arm"),
        links={"upper_arm": "upper_arm", "lower_arm": "lower_arm"},
        damping_joints=("shoulder", "elbow"),
        scalar_doc={"mass": "total mass of the two arms", "length": "length of each arm",
                    "damping": "damping of both joints (shoulder, elbow)"},
    )


class ReacherXiEnv(DmcXiEnv):
    """The dm_control two-link reacher with settable physics.

    A planar arm (``arm`` 0.12 m, ``hand`` 0.1 m, a ``finger`` sphere); contacts are off.

    | Parameter  | Scalar form means                          | Default | Mapping keys       |
    |------------|--------------------------------------------|---------|--------------------|
    | `mass`     | total mass of the arm (arm, hand, finger), kg | 0.0817 | arm, hand, finger |
    | `length`   | length of each link (arm, hand), m         | 0.12, 0.1 | arm, hand        |
    | `damping`  | damping of both joints, N*m*s/rad          | 0.01    | shoulder, wrist    |
    | `density`  | density of every geom, kg/m^3              | 1000    | arm, hand, finger  |

    ``gravity`` and ``friction`` are refused (``ValueError``): the arm moves in a horizontal plane
    on vertical hinges, so gravity does no work on it, and contacts are off, so friction never
    acts. Stretching a link moves the next body along it (the finger keeps its 0.02 m offset),
    and the target, drawn as the suite draws it (0.05 to 0.20 m out), is scaled with the arm's
    reach (0.24 m by default), as on ``ReacherXi-v0``: a shorter arm gets targets it can reach.
    ``dmc`` suite: Hard doubles the density of ``hand`` (1000 -> 2000); Harder also doubles the
    damping of ``wrist`` (0.01 -> 0.02), as Table 2 does for Reacher's second link.
    """

    FINGER_OFFSET = 0.02
    """How far the finger's centre sits past the end of the ``hand`` link, m."""

    physics = PhysicsSchema(
        params=("mass", "length", "damping", "density"),
        refused={"gravity": "the arm moves in a horizontal plane on vertical hinges, so gravity does "
                            "no work on it", "friction": NO_CONTACT},
        mass_bodies=("arm", "hand", "finger"),
        links={"arm": "arm", "hand": "hand"},
        damping_joints=("shoulder", "wrist"),
        scalar_doc={"mass": "total mass of the arm (arm, hand, finger)",
                    "length": "length of each link (arm, hand)", "damping": "damping of both joints"},
    )

    def _make_task(self, random: Any) -> Any:
        task = super()._make_task(random)
        suite_start = task.initialize_episode

        def initialize_episode(physics: Any) -> None:
            """The suite's start, with the target it drew scaled to the arm's reach."""
            suite_start(physics)
            scale = self._reach(self.xi) / self._reach(self.default_xi)
            if scale != 1.0:
                for axis in ("x", "y"):
                    physics.named.model.geom_pos["target", axis] *= scale

        task.initialize_episode = initialize_episode
        return task

    @classmethod
    def _reach(cls, xi: dict[str, Any]) -> float:
        return sum(xi["length"].values()) + cls.FINGER_OFFSET


class CheetahXiEnv(DmcXiEnv):
    """The dm_control cheetah with settable physics.

    | Parameter  | Scalar form means                                | Default | Mapping keys       |
    |------------|--------------------------------------------------|---------|--------------------|
    | `gravity`  | z-component of gravity, m/s^2                    | -9.81   | - (or a 3-vector)  |
    | `mass`     | total mass of the cheetah, kg                    | 14      | torso, bthigh, bshin, bfoot, fthigh, fshin, ffoot |
    | `damping`  | damping of the six leg joints, N*m*s/rad         | bthigh 6, bshin 4.5, bfoot 3, fthigh 4.5, fshin 3, ffoot 1.5 | the six joints |
    | `density`  | density of every geom, kg/m^3                    | ~661    | the seven bodies   |
    | `friction` | sliding friction of every geom (ground included) | 0.4 (ground 1) | any geom name |

    As in ``HalfCheetahXi-v0``, the compiler rescales all masses to 14 kg (``settotalmass``); a
    mass or density edit folds that rescaling into the densities first, so the edit holds.
    ``dmc`` suite: Hard sets gravity to -15; Harder sets gravity to -20 and doubles the damping of
    the back leg (bthigh 6 -> 12, bshin 4.5 -> 9, bfoot 3 -> 6), as Table 2 does for HalfCheetah.
    """

    physics = PhysicsSchema(
        params=("gravity", "mass", "damping", "density", "friction"),
        mass_bodies=("torso", "bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"),
        damping_joints=("bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"),
        scalar_doc={"mass": "total mass of the cheetah", "damping": "damping of the six leg joints",
                    "friction": "sliding friction of every geom (ground included)"},
    )


class WalkerXiEnv(DmcXiEnv):
    """The dm_control planar walker with settable physics.

    | Parameter  | Scalar form means                                | Default | Mapping keys       |
    |------------|--------------------------------------------------|---------|--------------------|
    | `gravity`  | z-component of gravity, m/s^2                    | -9.81   | - (or a 3-vector)  |
    | `mass`     | total mass of the walker, kg                     | 28.54   | torso and each leg's thigh, leg, foot |
    | `damping`  | damping of the six leg joints, N*m*s/rad         | 0.1     | right_hip, right_knee, right_ankle, left_hip, left_knee, left_ankle |
    | `density`  | density of every geom, kg/m^3                    | 1000    | the seven bodies   |
    | `friction` | sliding friction of every geom (floor included)  | 0.7     | any geom name      |

    The root joints (rootz, rootx, rooty) are not among the damped joints. ``dmc`` suite: Hard sets
    gravity to -15; Harder sets gravity to -20 and doubles the damping of the right leg's three
    joints (0.1 -> 0.2), as Table 2 does for the cheetah's back leg.
    """

    physics = PhysicsSchema(
        params=("gravity", "mass", "damping", "density", "friction"),
        mass_bodies=("torso", "right_thigh", "right_leg", "right_foot", "left_thigh", "left_leg",
                     "left_foot"),
        damping_joints=("right_hip", "right_knee", "right_ankle", "left_hip", "left_knee",
                        "left_ankle"),
        scalar_doc={"mass": "total mass of the walker", "damping": "damping of the six leg joints",
                    "friction": "sliding friction of every geom (floor included)"},
    )


class HopperXiEnv(DmcXiEnv):
    """The dm_control planar hopper with settable physics.

    | Parameter  | Scalar form means                                | Default | Mapping keys       |
    |------------|--------------------------------------------------|---------|--------------------|
    | `gravity`  | z-component of gravity, m/s^2                    | -9.81   | - (or a 3-vector)  |
    | `mass`     | total mass of the hopper, kg                     | 12.44   | torso, pelvis, thigh, calf, foot |
    | `length`   | length of the thigh and of the calf, m           | 0.33, 0.32 | thigh, calf     |
    | `damping`  | damping of the four leg joints, N*m*s/rad        | 0.05    | waist, hip, knee, ankle |
    | `density`  | density of every geom, kg/m^3                    | 1000    | the five bodies    |
    | `friction` | sliding friction of every geom (floor included)  | 1       | any geom name      |

    A longer thigh or calf carries what hangs below it, and the hopper is raised so that its
    lowest point in the model's initial (upright) pose is where it is by default, 6 cm above
    the floor; the task then draws the start angles as the suite does. The root joints are not
    damped. ``dmc`` suite: Hard sets gravity to -15; Harder sets gravity to -20 and doubles the damping of
    the four leg joints (0.05 -> 0.1).
    """

    physics = PhysicsSchema(
        params=("gravity", "mass", "length", "damping", "density", "friction"),
        mass_bodies=("torso", "pelvis", "thigh", "calf", "foot"),
        links={"thigh": "thigh", "calf": "calf"},
        lift=("torso", ""),
        damping_joints=("waist", "hip", "knee", "ankle"),
        scalar_doc={"mass": "total mass of the hopper", "length": "length of the thigh and of the calf",
                    "damping": "damping of the four leg joints",
                    "friction": "sliding friction of every geom (floor included)"},
    )


NO_GRAVITY = "the model disables gravity (<flag gravity=\"disable\"/>), so it never acts"


class PointMassXiEnv(DmcXiEnv):
    """The dm_control point mass with settable physics.

    A 0.3 kg ball on two horizontal slides, pushed toward the origin by two tendons.

    | Parameter  | Scalar form means                        | Default | Mapping keys     |
    |------------|------------------------------------------|---------|------------------|
    | `mass`     | mass of the ball, kg                     | 0.3     | pointmass        |
    | `damping`  | damping of both slides, N*s/m            | 1       | root_x, root_y   |

    ``gravity``, ``friction`` and ``density`` are refused (``ValueError``): the slides are
    horizontal, so gravity does no work; contacts are off; the ball's mass is explicit.
    ``dmc`` suite: Hard doubles the mass (0.3 -> 0.6); Harder also doubles the damping (1 -> 2).

    ``goal`` (an ``(x, y)`` in metres, default ``(0, 0)``, the suite's) moves the target: the
    task's reward is the ball's closeness to it. It must lie inside the walls, within 0.29 m.
    """

    GOAL_BOUND = 0.29
    """How far from the centre a goal may lie, m (the arena's walls stand at 0.3)."""

    def __init__(self, *args: Any, goal: Any = (0.0, 0.0), **kwargs: Any) -> None:
        try:
            x, y = (float(v) for v in goal)
        except (TypeError, ValueError):
            raise ValueError(f"goal must be (x, y) in metres, got {goal!r}") from None
        if not all(math.isfinite(v) and abs(v) <= self.GOAL_BOUND for v in (x, y)):
            raise ValueError(f"goal must lie inside the walls (|x|, |y| <= {self.GOAL_BOUND} m), "
                             f"got {goal!r}")
        self.goal = (x, y)
        super().__init__(*args, **kwargs)
        self._ezpickle_kwargs["goal"] = self.goal

    def adapt_task(self, model: mujoco.MjModel) -> None:
        """Put the target at ``goal``."""
        if self.goal != (0.0, 0.0):
            model.geom_pos[model.geom("target").id, :2] = self.goal

    physics = PhysicsSchema(
        params=("mass", "damping"),
        refused={"gravity": "the ball moves on two horizontal slides, so gravity does no work on it",
                 "friction": NO_CONTACT, "density": EXPLICIT_MASSES},
        mass_bodies=("pointmass",),
        damping_joints=("root_x", "root_y"),
        scalar_doc={"mass": "mass of the ball", "damping": "damping of both slides"},
    )


class BallInCupXiEnv(DmcXiEnv):
    """The dm_control ball in cup with settable physics.

    A cup on two actuated slides, with a ball on a tendon below it.

    | Parameter  | Scalar form means                        | Default | Mapping keys  |
    |------------|------------------------------------------|---------|---------------|
    | `gravity`  | z-component of gravity, m/s^2            | -9.81   | - (or a 3-vector) |
    | `mass`     | total mass of the cup and the ball, kg   | 0.1306  | cup, ball     |
    | `damping`  | damping of the cup's slides, N*s/m       | 3       | cup_x, cup_z  |
    | `density`  | density of every geom, kg/m^3            | 1000    | cup, ball     |
    | `friction` | sliding friction of the cup's and the ball's geoms | 1 | cup_part_0..4, ball |

    The ball's slides are undamped by default and not among the damped joints. The ground lies
    below the ball's reach (3000 random steps touch it never), so ``friction`` and ``solref`` do
    not offer it: the scalar forms set the cup and the ball.
    ``dmc`` suite: Hard sets gravity to -15; Harder sets it to -20 and doubles the ball's mass.
    """

    physics = PhysicsSchema(
        params=("gravity", "mass", "damping", "density", "friction"),
        mass_bodies=("cup", "ball"),
        damping_joints=("cup_x", "cup_z"),
        unreachable_geoms=("ground",),
        scalar_doc={"mass": "total mass of the cup and the ball",
                    "damping": "damping of the cup's slides (cup_x, cup_z)"},
    )


class FingerXiEnv(DmcXiEnv):
    """The dm_control finger with settable physics.

    A two-link planar finger (``proximal``, ``distal``) that turns a free ``spinner`` on a hinge.

    | Parameter  | Scalar form means                        | Default | Mapping keys     |
    |------------|------------------------------------------|---------|------------------|
    | `mass`     | total mass of the finger and spinner, kg | 3.98    | proximal, distal, spinner |
    | `damping`  | damping of the three hinges, N*m*s/rad   | proximal 2.5, distal 2.5, hinge 0.5 | proximal, distal, hinge |
    | `density`  | density of every geom, kg/m^3            | 1000    | the three bodies |
    | `friction` | sliding friction of the fingertip and the spinner's caps | 1 | fingertip, cap1, cap2 |

    ``gravity`` is refused (``ValueError``): the model disables it. The spinner's hinge is among
    the damped joints: its damping is what the finger works against. Only the fingertip and the
    spinner's two caps ever touch (30 starts x 300 random steps: 269 contacts, all fingertip-cap),
    so ``friction`` and ``solref`` offer those three: the ground, the proximal link and the
    decorations lie out of reach.
    ``dmc`` suite: Hard doubles the spinner's mass; Harder also doubles the damping of its hinge.
    """

    physics = PhysicsSchema(
        params=("mass", "damping", "density", "friction"),
        refused={"gravity": NO_GRAVITY},
        mass_bodies=("proximal", "distal", "spinner"),
        damping_joints=("proximal", "distal", "hinge"),
        unreachable_geoms=("ground", "proximal_decoration", "proximal", "spinner_decoration"),
        scalar_doc={"mass": "total mass of the finger and the spinner",
                    "damping": "damping of the three hinges (proximal, distal, hinge)",
                    "friction": "sliding friction of the fingertip and the spinner's caps"},
    )


class FishXiEnv(DmcXiEnv):
    """The dm_control fish with settable physics.

    A fish with a free root, a two-joint tail and two two-joint fins, in a fluid of 5000 kg/m^3
    (the model's ``density``: ``medium_density`` here).

    | Parameter  | Scalar form means                        | Default | Mapping keys     |
    |------------|------------------------------------------|---------|------------------|
    | `mass`     | total mass of the fish, kg               | 0.0345  | torso, tail1, tail2, finright, finleft |
    | `damping`  | damping of the seven tail and fin joints, N*m*s/rad | 0 | tail1, tail_twist, tail2, finright_roll, finright_pitch, finleft_roll, finleft_pitch |

    ``gravity``, ``friction`` and ``density`` are refused (``ValueError``): the model disables
    gravity, and all constraints, contacts among them; the torso's visible geoms have explicit
    zero masses, its mass being a hidden box's.
    ``dmc`` suite: Hard halves the medium's density (5000 -> 2500), Harder quarters it (1250).
    """

    physics = PhysicsSchema(
        params=("mass", "damping"),
        refused={"gravity": NO_GRAVITY, "friction": NO_CONSTRAINT,
                 "density": "the torso's visible geoms have explicit zero masses and its mass is a "
                            "hidden box's (torso_massive): a density would not set what it sets "
                            "elsewhere, the mass of every geom's volume"},
        mass_bodies=("torso", "tail1", "tail2", "finright", "finleft"),
        damping_joints=("tail1", "tail_twist", "tail2", "finright_roll", "finright_pitch",
                        "finleft_roll", "finleft_pitch"),
        scalar_doc={"mass": "total mass of the fish", "damping": "damping of the tail and fin joints"},
    )


class HumanoidXiEnv(DmcXiEnv):
    """The dm_control humanoid with settable physics.

    | Parameter  | Scalar form means                        | Default | Mapping keys     |
    |------------|------------------------------------------|---------|------------------|
    | `gravity`  | z-component of gravity, m/s^2            | -9.81   | - (or a 3-vector) |
    | `mass`     | total mass of the humanoid, kg           | 40.8    | its 16 bodies    |
    | `damping`  | damping of the 21 joints, N*m*s/rad      | abdomen and hips 5, the others 0.2 | the 21 joints |
    | `density`  | density of every geom, kg/m^3            | 1000    | its 16 bodies    |
    | `friction` | sliding friction of every geom (floor included) | 0.7 | any geom name |

    The free root joint is not damped. ``dmc`` suite: Hard sets gravity to -15; Harder sets it to
    -20 and doubles the damping of the right leg (hip, knee, ankle).
    """

    physics = PhysicsSchema(
        params=("gravity", "mass", "damping", "density", "friction"),
        mass_bodies=("torso", "head", "lower_waist", "pelvis", "right_thigh", "right_shin",
                     "right_foot", "left_thigh", "left_shin", "left_foot", "right_upper_arm",
                     "right_lower_arm", "right_hand", "left_upper_arm", "left_lower_arm", "left_hand"),
        damping_joints=("abdomen_z", "abdomen_y", "abdomen_x", "right_hip_x", "right_hip_z",
                        "right_hip_y", "right_knee", "right_ankle_y", "right_ankle_x", "left_hip_x",
                        "left_hip_z", "left_hip_y", "left_knee", "left_ankle_y", "left_ankle_x",
                        "right_shoulder1", "right_shoulder2", "right_elbow", "left_shoulder1",
                        "left_shoulder2", "left_elbow"),
        scalar_doc={"mass": "total mass of the humanoid", "damping": "damping of the 21 joints",
                    "friction": "sliding friction of every geom (floor included)"},
    )


class SwimmerXiEnv(DmcXiEnv):
    """The dm_control swimmer with settable physics.

    A chain of ``n`` capsule links (``head``, ``segment_0`` ... ``segment_<n-2>``) on horizontal
    slides and a vertical hinge, driven at the ``n - 1`` joints between links, in a fluid of
    3000 kg/m^3 (the model's ``density``: ``medium_density`` here), which is what it swims in.

    | Parameter  | Scalar form means                        | Default | Mapping keys     |
    |------------|------------------------------------------|---------|------------------|
    | `mass`     | total mass of the links, kg              | 0.01 per link | head, segment_0 ... |
    | `damping`  | damping of the joints between links, N*m*s/rad | 0 | joint_0 ... joint_<n-2> |

    ``gravity``, ``friction`` and ``density`` are refused (``ValueError``): the swimmer moves in the
    horizontal plane, so gravity does no work on it; the model disables contacts; every link's
    mass is an explicit invisible box's. The model is the one dm_control's loader builds in
    Python (``swimmer.get_model_and_assets(n)``).
    ``dmc`` suite: Hard halves the medium's density (3000 -> 1500); Harder also doubles the links'
    masses.
    """

    n_links: ClassVar[int]


def _swimmer(n: int) -> type[SwimmerXiEnv]:
    """The swimmer domain of ``n`` links: its model builder and its schema (names depend on n)."""
    def build() -> tuple[bytes, dict[str, bytes]]:
        from dm_control.suite import swimmer

        return swimmer.get_model_and_assets(n)

    MODEL_SOURCES[f"dm_control swimmer{n}"] = build
    schema = PhysicsSchema(
        params=("mass", "damping"),
        refused={"gravity": "the swimmer moves in the horizontal plane (two slides and a vertical "
                            "hinge), so gravity does no work on it",
                 "friction": NO_CONTACT, "density": EXPLICIT_MASSES},
        mass_bodies=("head", *(f"segment_{i}" for i in range(n - 1))),
        damping_joints=tuple(f"joint_{i}" for i in range(n - 1)),
        scalar_doc={"mass": "total mass of the links", "damping": "damping of the joints between links"},
    )
    return type(f"Swimmer{n}XiEnv", (SwimmerXiEnv,), {
        "__doc__": SwimmerXiEnv.__doc__, "__module__": __name__, "n_links": n, "physics": schema})


def _manipulator_model() -> tuple[bytes, dict[str, bytes]]:
    from dm_control.suite import manipulator

    return manipulator.make_model(use_peg=False, insert=False)


MODEL_SOURCES["dm_control manipulator bring_ball"] = _manipulator_model


class ManipulatorXiEnv(DmcXiEnv):
    """The dm_control manipulator (with the ball) with settable physics.

    A planar four-link arm with a two-fingered hand, which brings a ball to a target.

    | Parameter  | Scalar form means                        | Default | Mapping keys     |
    |------------|------------------------------------------|---------|------------------|
    | `gravity`  | z-component of gravity, m/s^2            | -9.81   | - (or a 3-vector) |
    | `mass`     | total mass of the arm, the hand and the ball, kg | 0.323 | upper_arm ... fingertip, ball |
    | `damping`  | damping of the arm's and hand's eight hinges, N*m*s/rad | arm 2 to 0.5, hand 0.5 and 0.01 | arm_root, arm_shoulder, arm_elbow, arm_wrist, thumb, thumbtip, finger, fingertip |
    | `density`  | density of every geom, kg/m^3            | 500; the ball 1000 | the bodies |
    | `friction` | sliding friction of every geom that can touch another | 0.7 | any such geom name |

    The target ball only marks the goal (no joint, no contact): it is not among the masses. The
    ball's own slides and hinge are not damped. The model is the one dm_control's loader builds
    in Python (``manipulator.make_model(use_peg=False, insert=False)``).
    ``dmc`` suite: Hard sets gravity to -15; Harder sets it to -20 and doubles the ball's mass.
    """

    physics = PhysicsSchema(
        params=("gravity", "mass", "damping", "density", "friction"),
        passive_bodies=("target_ball",),
        mass_bodies=("upper_arm", "middle_arm", "lower_arm", "hand", "thumb", "thumbtip", "finger",
                     "fingertip", "ball"),
        damping_joints=("arm_root", "arm_shoulder", "arm_elbow", "arm_wrist", "thumb", "thumbtip",
                        "finger", "fingertip"),
        scalar_doc={"mass": "total mass of the arm, the hand and the ball",
                    "damping": "damping of the arm's and the hand's eight hinges",
                    "friction": "sliding friction of every geom that can touch another"},
    )


def _quadruped_model(speed: str) -> Any:
    def build() -> tuple[bytes, dict[str, bytes]]:
        from dm_control.suite import common, quadruped

        # As the loaders: the floor spans the distance the task's speed covers in its time limit.
        size = quadruped._DEFAULT_TIME_LIMIT * getattr(quadruped, speed)
        return quadruped.make_model(floor_size=size), common.ASSETS

    return build


MODEL_SOURCES["dm_control quadruped walk"] = _quadruped_model("_WALK_SPEED")
MODEL_SOURCES["dm_control quadruped run"] = _quadruped_model("_RUN_SPEED")


class QuadrupedXiEnv(DmcXiEnv):
    """The dm_control quadruped with settable physics.

    A four-legged robot with a free torso; each leg has a hip (yaw and pitch), a knee and an
    ankle, driven by three position actuators.

    | Parameter  | Scalar form means                        | Default | Mapping keys     |
    |------------|------------------------------------------|---------|------------------|
    | `gravity`  | z-component of gravity, m/s^2            | -9.81   | - (or a 3-vector) |
    | `mass`     | total mass of the quadruped, kg          | 107.1   | torso and its 16 leg bodies |
    | `damping`  | damping of the 16 leg joints, N*m*s/rad  | 30      | yaw_front_left ... ankle_back_left |
    | `density`  | density of every geom, kg/m^3            | torso 1000, legs 500 (the eyes, mass 0, take none) | the 17 bodies |
    | `friction` | sliding friction of every geom (floor included) | 1; the toes 1.5 | any geom name |

    The free root joint is not damped. ``actuator_strength`` scales the position actuators'
    gear, so their force for a given target error. The model is the one dm_control's loader
    builds in Python (``quadruped.make_model(floor_size=...)``; the floor is 10 m for walk and
    100 m for run).
    ``dmc`` suite: Hard sets gravity to -15; Harder sets it to -20 and doubles the damping of the
    front left leg.
    """

    physics = PhysicsSchema(
        params=("gravity", "mass", "damping", "density", "friction"),
        damping_joints=tuple(f"{kind}_{leg}" for leg in ("front_left", "front_right", "back_right",
                                                         "back_left")
                             for kind in ("yaw", "pitch", "knee", "ankle")),
        scalar_doc={"mass": "total mass of the quadruped", "damping": "damping of the 16 leg joints",
                    "friction": "sliding friction of every geom (floor included)"},
    )


# --- the tasks: one id each ------------------------------------------------------------------------


def _task_env(domain_env: type[DmcXiEnv], env_id: str, suite_task: SuiteTask) -> type[DmcXiEnv]:
    """The class of one id: its domain's class with the task's loader settings."""
    name = env_id.removeprefix("dmc/").replace("-v0", "Env")
    doc = (f"``{env_id}``: ``suite.load({suite_task.domain!r}, {suite_task.name!r})`` with settable "
           f"physics.\n\n    {domain_env.__doc__}")
    return type(name, (domain_env,), {"__doc__": doc, "__module__": __name__, "env_id": env_id,
                                       "suite_task": suite_task})


PendulumSwingupXiEnv = _task_env(PendulumXiEnv, "dmc/PendulumSwingupXi-v0",
                                 SuiteTask("pendulum", "swingup", "SwingUp", time_limit=20))
CartpoleBalanceXiEnv = _task_env(CartpoleXiEnv, "dmc/CartpoleBalanceXi-v0", SuiteTask(
    "cartpole", "balance", "Balance", time_limit=10, task_arguments={"swing_up": False, "sparse": False}))
CartpoleSwingupXiEnv = _task_env(CartpoleXiEnv, "dmc/CartpoleSwingupXi-v0", SuiteTask(
    "cartpole", "swingup", "Balance", time_limit=10, task_arguments={"swing_up": True, "sparse": False}))
AcrobotSwingupXiEnv = _task_env(AcrobotXiEnv, "dmc/AcrobotSwingupXi-v0", SuiteTask(
    "acrobot", "swingup", "Balance", time_limit=10, task_arguments={"sparse": False}))
ReacherEasyXiEnv = _task_env(ReacherXiEnv, "dmc/ReacherEasyXi-v0", SuiteTask(
    "reacher", "easy", "Reacher", time_limit=20, task_arguments={"target_size": 0.05}))
ReacherHardXiEnv = _task_env(ReacherXiEnv, "dmc/ReacherHardXi-v0", SuiteTask(
    "reacher", "hard", "Reacher", time_limit=20, task_arguments={"target_size": 0.015}))
CheetahRunXiEnv = _task_env(CheetahXiEnv, "dmc/CheetahRunXi-v0",
                            SuiteTask("cheetah", "run", "Cheetah", time_limit=10))
WalkerWalkXiEnv = _task_env(WalkerXiEnv, "dmc/WalkerWalkXi-v0", SuiteTask(
    "walker", "walk", "PlanarWalker", time_limit=25, task_arguments={"move_speed": 1},
    control_timestep=0.025))
HopperHopXiEnv = _task_env(HopperXiEnv, "dmc/HopperHopXi-v0", SuiteTask(
    "hopper", "hop", "Hopper", time_limit=20, task_arguments={"hopping": True}, control_timestep=0.02))
# The other tasks of these domains in dm_control's BENCHMARKING list: the same models, other
# task arguments (the loaders': sparse rewards, standing, running).
AcrobotSwingupSparseXiEnv = _task_env(AcrobotXiEnv, "dmc/AcrobotSwingupSparseXi-v0", SuiteTask(
    "acrobot", "swingup_sparse", "Balance", time_limit=10, task_arguments={"sparse": True}))
CartpoleBalanceSparseXiEnv = _task_env(CartpoleXiEnv, "dmc/CartpoleBalanceSparseXi-v0", SuiteTask(
    "cartpole", "balance_sparse", "Balance", time_limit=10,
    task_arguments={"swing_up": False, "sparse": True}))
CartpoleSwingupSparseXiEnv = _task_env(CartpoleXiEnv, "dmc/CartpoleSwingupSparseXi-v0", SuiteTask(
    "cartpole", "swingup_sparse", "Balance", time_limit=10,
    task_arguments={"swing_up": True, "sparse": True}))
HopperStandXiEnv = _task_env(HopperXiEnv, "dmc/HopperStandXi-v0", SuiteTask(
    "hopper", "stand", "Hopper", time_limit=20, task_arguments={"hopping": False}, control_timestep=0.02))
WalkerStandXiEnv = _task_env(WalkerXiEnv, "dmc/WalkerStandXi-v0", SuiteTask(
    "walker", "stand", "PlanarWalker", time_limit=25, task_arguments={"move_speed": 0},
    control_timestep=0.025))
WalkerRunXiEnv = _task_env(WalkerXiEnv, "dmc/WalkerRunXi-v0", SuiteTask(
    "walker", "run", "PlanarWalker", time_limit=25, task_arguments={"move_speed": 8},
    control_timestep=0.025))
# More BENCHMARKING tasks, of domains whose models are MJCF files of the suite.
PointMassEasyXiEnv = _task_env(PointMassXiEnv, "dmc/PointMassEasyXi-v0", SuiteTask(
    "point_mass", "easy", "PointMass", time_limit=20, task_arguments={"randomize_gains": False}))
BallInCupCatchXiEnv = _task_env(BallInCupXiEnv, "dmc/BallInCupCatchXi-v0", SuiteTask(
    "ball_in_cup", "catch", "BallInCup", time_limit=20, control_timestep=0.02))
FingerSpinXiEnv = _task_env(FingerXiEnv, "dmc/FingerSpinXi-v0", SuiteTask(
    "finger", "spin", "Spin", time_limit=20, control_timestep=0.02))
FingerTurnEasyXiEnv = _task_env(FingerXiEnv, "dmc/FingerTurnEasyXi-v0", SuiteTask(
    "finger", "turn_easy", "Turn", time_limit=20, task_arguments={"target_radius": 0.07},
    control_timestep=0.02))
FingerTurnHardXiEnv = _task_env(FingerXiEnv, "dmc/FingerTurnHardXi-v0", SuiteTask(
    "finger", "turn_hard", "Turn", time_limit=20, task_arguments={"target_radius": 0.03},
    control_timestep=0.02))
FishUprightXiEnv = _task_env(FishXiEnv, "dmc/FishUprightXi-v0", SuiteTask(
    "fish", "upright", "Upright", time_limit=40, control_timestep=0.04))
FishSwimXiEnv = _task_env(FishXiEnv, "dmc/FishSwimXi-v0", SuiteTask(
    "fish", "swim", "Swim", time_limit=40, control_timestep=0.04))
HumanoidStandXiEnv = _task_env(HumanoidXiEnv, "dmc/HumanoidStandXi-v0", SuiteTask(
    "humanoid", "stand", "Humanoid", time_limit=25, task_arguments={"move_speed": 0, "pure_state": False},
    control_timestep=0.025))
HumanoidWalkXiEnv = _task_env(HumanoidXiEnv, "dmc/HumanoidWalkXi-v0", SuiteTask(
    "humanoid", "walk", "Humanoid", time_limit=25, task_arguments={"move_speed": 1, "pure_state": False},
    control_timestep=0.025))
HumanoidRunXiEnv = _task_env(HumanoidXiEnv, "dmc/HumanoidRunXi-v0", SuiteTask(
    "humanoid", "run", "Humanoid", time_limit=25, task_arguments={"move_speed": 10, "pure_state": False},
    control_timestep=0.025))
# The BENCHMARKING tasks whose loaders build their models in Python, and quadruped's walk and run.
Swimmer6XiEnv, Swimmer15XiEnv = _swimmer(6), _swimmer(15)
SwimmerSwimmer6XiEnv = _task_env(Swimmer6XiEnv, "dmc/SwimmerSwimmer6Xi-v0", SuiteTask(
    "swimmer", "swimmer6", "Swimmer", time_limit=30, control_timestep=0.03,
    model="dm_control swimmer6"))
SwimmerSwimmer15XiEnv = _task_env(Swimmer15XiEnv, "dmc/SwimmerSwimmer15Xi-v0", SuiteTask(
    "swimmer", "swimmer15", "Swimmer", time_limit=30, control_timestep=0.03,
    model="dm_control swimmer15"))
ManipulatorBringBallXiEnv = _task_env(ManipulatorXiEnv, "dmc/ManipulatorBringBallXi-v0", SuiteTask(
    "manipulator", "bring_ball", "Bring", time_limit=10, control_timestep=0.01,
    task_arguments={"use_peg": False, "insert": False, "fully_observable": True},
    model="dm_control manipulator bring_ball"))
QuadrupedWalkXiEnv = _task_env(QuadrupedXiEnv, "dmc/QuadrupedWalkXi-v0", SuiteTask(
    "quadruped", "walk", "Move", time_limit=20, control_timestep=0.02,
    task_arguments={"desired_speed": 0.5}, model="dm_control quadruped walk"))
QuadrupedRunXiEnv = _task_env(QuadrupedXiEnv, "dmc/QuadrupedRunXi-v0", SuiteTask(
    "quadruped", "run", "Move", time_limit=20, control_timestep=0.02,
    task_arguments={"desired_speed": 5}, model="dm_control quadruped run"))
