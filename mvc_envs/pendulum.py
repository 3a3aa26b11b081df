"""``PendulumXi-v0``: classic control's ``Pendulum-v1``, simulated by MuJoCo with settable physics."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from gymnasium import spaces, utils
from gymnasium.envs.mujoco.mujoco_env import MujocoEnv

from mvc_envs.base import XiEnv
from mvc_envs.xi import PhysicsSchema

MODEL_PATH = str(Path(__file__).parent / "assets" / "xml" / "pendulum.xml")

# Reset bounds of Pendulum-v1: theta ~ U(-pi, pi), theta_dot ~ U(-1, 1).
DEFAULT_X, DEFAULT_Y = math.pi, 1.0


def angle_normalize(x: float) -> float:
    """Wrap an angle to [-pi, pi), as Pendulum-v1 does."""
    return ((x + math.pi) % (2 * math.pi)) - math.pi


class PendulumTask(MujocoEnv, utils.EzPickle):
    """Pendulum-v1's task on a MuJoCo model of the rod: step, reward, observation, reset."""

    metadata = {"render_modes": ["human", "rgb_array", "depth_array"], "render_fps": 20}
    max_speed = 8.0
    max_torque = 2.0

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        """Apply a torque for one 0.05 s step."""
        theta, theta_dot = float(self.data.qpos[0]), float(self.data.qvel[0])
        u = min(max(float(action[0]), -self.max_torque), self.max_torque)
        cost = angle_normalize(theta) ** 2 + 0.1 * theta_dot**2 + 0.001 * u**2
        self.data.ctrl[0] = u
        mujoco.mj_step(self.model, self.data)
        new_dot = float(self.data.qvel[0])
        if abs(new_dot) > self.max_speed:
            # Pendulum-v1 clips the speed before the position update: redo that update.
            new_dot = math.copysign(self.max_speed, new_dot)
            self.data.qvel[0] = new_dot
            self.data.qpos[0] = theta + new_dot * self.model.opt.timestep
        if self.render_mode == "human":
            self.render()
        return self._get_obs(), -cost, False, False, {}

    def _get_obs(self) -> np.ndarray:
        theta = float(self.data.qpos[0])
        return np.array([math.cos(theta), math.sin(theta), self.data.qvel[0]], dtype=np.float32)

    def reset_model(self) -> np.ndarray:
        """Draw theta and theta_dot as ``Pendulum-v1`` does (options give the bounds)."""
        high = np.array(self._reset_bounds)
        theta, theta_dot = self.np_random.uniform(low=-high, high=high)
        self.set_state(np.array([theta]), np.array([theta_dot]))
        return self._get_obs()

    x_init, y_init = DEFAULT_X, DEFAULT_Y

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Reset; ``options`` may carry ``x_init`` and ``y_init`` as in ``Pendulum-v1`` (the
        env's own bounds, its keywords, otherwise)."""
        options = options or {}
        self._reset_bounds = (
            float(options.get("x_init", self.x_init)),
            float(options.get("y_init", self.y_init)),
        )
        return super().reset(seed=seed, options=options)


class PendulumXiEnv(XiEnv, PendulumTask):
    """``Pendulum-v1`` with settable physics (``PendulumXi-v0``).

    A uniform rod of mass ``m`` and length ``l`` swings on a hinge at one end; theta = 0 is
    upright. The dynamics equal classic Pendulum's, theta'' = 3 g / (2 l) sin(theta) +
    3 u / (m l^2), integrated by MuJoCo's semi-implicit Euler with dt = 0.05, then the speed limit
    |theta_dot| <= 8 is applied as Pendulum-v1 applies it (the position update uses the clipped
    speed). Observation, reward, reset distribution and the 200-step limit are those of
    ``Pendulum-v1``.

    ## Action space
    ``Box(-2.0, 2.0, (1,), float32)``: the torque at the hinge, N*m (clipped to the range).

    ## Observation space
    ``Box([-1, -1, -8], [1, 1, 8], (3,), float32)``: cos(theta), sin(theta), theta_dot.

    ## Reward
    ``-(theta^2 + 0.1 theta_dot^2 + 0.001 u^2)``, theta normalised to [-pi, pi), before the step.

    ## Starting state
    theta ~ U(-x_init, x_init), theta_dot ~ U(-y_init, y_init): ``Pendulum-v1``'s bounds, pi and
    1, unless the keywords ``x_init`` and ``y_init`` (rad, rad/s) set the env's own;
    ``options={"x_init": ..., "y_init": ...}`` changes them for one reset, as in ``Pendulum-v1``.

    ## Episode end
    Never terminates; truncated after 200 steps (the ``TimeLimit`` added by ``gym.make``).

    ## Arguments
    | Parameter     | Default | Meaning                                                     |
    |---------------|---------|-------------------------------------------------------------|
    | `gravity`     | -10     | z-component of gravity, m/s^2 (Pendulum-v1's ``g=10``); or a 3-vector |
    | `mass`        | 1       | mass of the rod, kg (mapping key: ``rod``)                  |
    | `length`      | 1       | length of the rod, m (mapping key: ``rod``)                 |
    | `damping`     | 0       | hinge damping, N*m*s/rad (mapping key: ``hinge``); Pendulum-v1 has none |
    | `render_mode` | None    | ``"human"``, ``"rgb_array"`` or ``"depth_array"``           |
    | `width`, `height` | 480 | render size, pixels                                         |

    ``timestep`` and ``solref`` are refused (``ValueError``): Pendulum-v1's dynamics are one
    0.05 s integrator step per env step, and the rod touches nothing.
    """

    env_id = "PendulumXi-v0"

    def __init__(self, *args: Any, x_init: float = DEFAULT_X, y_init: float = DEFAULT_Y,
                 **kwargs: Any) -> None:
        for name, value in (("x_init", x_init), ("y_init", y_init)):
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 <= value < float("inf"):
                raise ValueError(f"{name} must be a finite number >= 0 (the half-width of the start "
                                 f"{'angle, rad' if name == 'x_init' else 'speed, rad/s'}), got {value!r}")
        self.x_init, self.y_init = float(x_init), float(y_init)
        super().__init__(*args, **kwargs)
        self._ezpickle_kwargs.update(x_init=self.x_init, y_init=self.y_init)

    physics = PhysicsSchema(
        params=("gravity", "mass", "length", "damping"),
        mass_bodies=("rod",),
        links={"rod": "rod"},
        damping_joints=("hinge",),
        refused={
            "timestep": "Pendulum-v1's dynamics are one 0.05 s step of its integrator (and its "
                        "speed clip) per env step: another timestep would change them, not refine them",
            "solref": "the rod touches nothing (the model has no contacts)",
        },
        scalar_doc={
            "gravity": "z-component of gravity (Pendulum-v1's g=10 is -10)",
            "mass": "mass of the rod",
            "length": "length of the rod",
            "damping": "damping of the hinge (Pendulum-v1 has none)",
        },
    )

    def fixed_keywords(self) -> dict[str, Any]:
        """The model file, one MuJoCo step per env step, the observation space, the camera."""
        high = np.array([1.0, 1.0, self.max_speed], dtype=np.float32)
        return {
            "model_path": MODEL_PATH,
            "frame_skip": 1,
            "observation_space": spaces.Box(low=-high, high=high, dtype=np.float32),
            "default_camera_config": {"distance": 5.0, "elevation": 0.0, "azimuth": 90.0},
        }
