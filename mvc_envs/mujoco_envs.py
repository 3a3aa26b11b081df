"""The four Gymnasium MuJoCo tasks with settable physics: Reacher, InvertedPendulum,
InvertedDoublePendulum and HalfCheetah.

Each class is its Gymnasium v5 env plus ``XiEnv``: same observation, reward, termination,
keywords and defaults (see the v5 class docstrings, which this module does not repeat), built
from Gymnasium's own MJCF file edited in memory. With no physics keyword the model is the v5
model bit for bit.
"""

from __future__ import annotations

import functools

import mujoco
import numpy as np
from gymnasium.envs.mujoco.half_cheetah_v5 import HalfCheetahEnv
from gymnasium.envs.mujoco.inverted_double_pendulum_v5 import InvertedDoublePendulumEnv
from gymnasium.envs.mujoco.inverted_pendulum_v5 import InvertedPendulumEnv
from gymnasium.envs.mujoco.reacher_v5 import ReacherEnv

from mvc_envs.base import XiEnv
from mvc_envs.xi import PhysicsSchema

ALL = ("gravity", "mass", "length", "damping", "density", "friction")

NO_CONTACT = (
    "no geom of this model can touch another (contype or conaffinity is 0 on every geom), "
    "so friction never acts"
)
"""Why ``friction`` is refused by the envs whose geoms never collide."""


class ReacherXiEnv(XiEnv, ReacherEnv):
    """``Reacher-v5`` with settable physics (``ReacherXi-v0``).

    All ``Reacher-v5`` keywords are accepted with the same defaults and meaning. Physics keywords:

    | Parameter  | Scalar form means                                    | Default | Mapping keys                |
    |------------|------------------------------------------------------|---------|-----------------------------|
    | `mass`     | total mass of the arm (body0, body1, fingertip), kg  | 0.0754  | body0, body1, fingertip     |
    | `length`   | length of each link (body0, body1), m                | 0.1     | body0, body1                |
    | `damping`  | damping of both arm joints, N*m*s/rad                | 1       | joint0, joint1              |
    | `density`  | density of every geom, kg/m^3                        | 1000    | body0, body1, fingertip     |

    ``gravity`` and ``friction`` are refused (``ValueError``): the arm moves in a horizontal plane
    on vertical hinges, so gravity does no work on it, and no geom collides, so friction never
    acts. The target is placed by ``reset`` and never moves, so its mass is not offered; its slide
    joints are not among the damped joints. Table 2: Hard doubles the density of ``body1``
    (1000 -> 2000); Harder also doubles the damping of ``joint1`` (1 -> 2).

    Stretching a link moves the next body along it; the fingertip keeps its 0.01 m offset. The
    task follows the arm: the target is drawn in a disc of radius 0.2 x reach / 0.21 (reach: base
    to fingertip, 0.21 m by default), so every target stays within reach, and its slide range
    (+-0.27) is scaled alike. At default lengths this is ``Reacher-v5``'s 0.2 bit for bit.
    """

    env_id = "ReacherXi-v0"
    physics = PhysicsSchema(
        params=("mass", "length", "damping", "density"),
        mass_bodies=("body0", "body1", "fingertip"),
        links={"body0": "link0", "body1": "link1"},
        damping_joints=("joint0", "joint1"),
        passive_bodies=("target",),
        refused={
            "gravity": "the arm moves in a horizontal plane on vertical hinges, so gravity does "
                       "no work on it",
            "friction": NO_CONTACT,
        },
        scalar_doc={
            "mass": "total mass of the arm (body0, body1, fingertip)",
            "length": "length of each link (body0, body1)",
            "damping": "damping of both arm joints (joint0, joint1)",
        },
    )
    _target_scale = 1.0

    def adapt_task(self, model: mujoco.MjModel) -> None:
        """Scale the target's disc and slide range with the arm's reach (1 at default lengths)."""
        self._target_scale = _reach(model) / _reach(_default_model(self.fullpath))
        if self._target_scale != 1.0:
            for joint in ("target_x", "target_y"):
                model.jnt_range[model.joint(joint).id] *= self._target_scale

    def reset_model(self) -> np.ndarray:
        """``Reacher-v5``'s reset, with the goal it drew scaled to the arm's reach."""
        obs = super().reset_model()
        if self._target_scale != 1.0:
            # The same draws, scaled: uniform in the scaled disc, with v5's random stream.
            self.goal = self.goal * self._target_scale
            qpos = self.data.qpos.copy()
            qpos[-2:] = self.goal
            self.set_state(qpos, self.data.qvel.copy())
            obs = self._get_obs()
        return obs


@functools.cache
def _default_model(path: str) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(path)


def _reach(model: mujoco.MjModel) -> float:
    """Distance from the Reacher's base to its fingertip, arm stretched out."""
    return float(np.linalg.norm(model.body("body1").pos) + np.linalg.norm(model.body("fingertip").pos))


class InvertedPendulumXiEnv(XiEnv, InvertedPendulumEnv):
    """``InvertedPendulum-v5`` with settable physics (``InvertedPendulumXi-v0``).

    All ``InvertedPendulum-v5`` keywords are accepted with the same defaults and meaning.
    Physics keywords:

    | Parameter  | Scalar form means                                | Default | Mapping keys     |
    |------------|--------------------------------------------------|---------|------------------|
    | `gravity`  | z-component of gravity, m/s^2                    | -9.81   | - (or a 3-vector)|
    | `mass`     | mass of the pole, kg                             | 5.0186  | cart, pole       |
    | `length`   | length of the pole, m                            | 0.6     | pole             |
    | `damping`  | damping of all joints (slider, hinge)            | 1       | slider, hinge    |
    | `density`  | density of every geom, kg/m^3                    | 1000    | cart, pole       |

    ``friction`` is refused (``ValueError``): no geom collides, so friction never acts.
    Table 2: Hard sets gravity to -15; Harder sets gravity to -20 and all damping 1 -> 2.
    A longer pole keeps its density, so it is heavier too (pass ``mass`` to hold it). The episode
    ends when the pole leans more than 0.2 rad, whatever its length (v5's rule, an angle).
    """

    env_id = "InvertedPendulumXi-v0"
    physics = PhysicsSchema(
        params=("gravity", "mass", "length", "damping", "density"),
        refused={"friction": NO_CONTACT},
        mass_bodies=("pole",),
        links={"pole": "cpole"},
        damping_joints=("slider", "hinge"),
        scalar_doc={
            "mass": "mass of the pole",
            "length": "length of the pole",
            "damping": "damping of all joints (slider, hinge)",
        },
    )


class InvertedDoublePendulumXiEnv(XiEnv, InvertedDoublePendulumEnv):
    """``InvertedDoublePendulum-v5`` with settable physics (``InvertedDoublePendulumXi-v0``).

    All ``InvertedDoublePendulum-v5`` keywords are accepted with the same defaults and meaning.
    Physics keywords:

    | Parameter  | Scalar form means                                  | Default | Mapping keys         |
    |------------|----------------------------------------------------|---------|----------------------|
    | `gravity`  | z-component of gravity, m/s^2 (x stays 1e-5)       | -9.81   | - (or a 3-vector)    |
    | `mass`     | total mass of the two poles, kg                    | 8.3974  | cart, pole, pole2    |
    | `length`   | length of each pole, m                             | 0.6     | pole, pole2          |
    | `damping`  | damping of all joints (slider, hinge, hinge2)      | 0.05    | slider, hinge, hinge2|
    | `density`  | density of every geom, kg/m^3                      | 1000    | cart, pole, pole2    |

    ``friction`` is refused (``ValueError``): no geom collides, so friction never acts.
    Table 2: Hard sets gravity to -15; Harder sets gravity to -20 and all damping 0.05 -> 0.1.
    Stretching the lower pole carries the upper one (and the ``tip`` site) with it.

    v5 ends the episode when the tip falls to y <= 1 and rewards -(y - 2)^2, with the tip at
    y = 1.2 upright. A length edit raises (or lowers) the cart so the upright tip stays at 1.2:
    the episode still ends when the tip has dropped 0.2 m, the reward keeps its meaning, and
    nothing else changes (no geom collides, gravity is uniform). At default lengths the model is
    v5's bit for bit. Poles shorter than 0.1 m in all can never drop 0.2 m and never terminate.
    """

    env_id = "InvertedDoublePendulumXi-v0"
    physics = PhysicsSchema(
        params=("gravity", "mass", "length", "damping", "density"),
        refused={"friction": NO_CONTACT},
        lift=("cart", "tip"),
        mass_bodies=("pole", "pole2"),
        links={"pole": "cpole", "pole2": "cpole2"},
        damping_joints=("slider", "hinge", "hinge2"),
        scalar_doc={
            "gravity": "z-component of gravity (x stays 1e-5)",
            "mass": "total mass of the two poles",
            "length": "length of each pole",
            "damping": "damping of all joints (slider, hinge, hinge2)",
        },
    )


class HalfCheetahXiEnv(XiEnv, HalfCheetahEnv):
    """``HalfCheetah-v5`` with settable physics (``HalfCheetahXi-v0``).

    All ``HalfCheetah-v5`` keywords are accepted with the same defaults and meaning.
    Physics keywords:

    | Parameter  | Scalar form means                                  | Default | Mapping keys          |
    |------------|----------------------------------------------------|---------|-----------------------|
    | `gravity`  | z-component of gravity, m/s^2                      | -9.81   | - (or a 3-vector)     |
    | `mass`     | total mass of the cheetah, kg                      | 14      | torso, bthigh, bshin, bfoot, fthigh, fshin, ffoot |
    | `damping`  | damping of the six leg joints, N*m*s/rad           | see keys| bthigh 6, bshin 4.5, bfoot 3, fthigh 4.5, fshin 3, ffoot 1.5 |
    | `density`  | density of every geom, kg/m^3                      | ~661    | the seven bodies      |
    | `friction` | sliding friction of every geom (floor included)    | 0.4     | any geom name         |

    The model's compiler rescales all masses to a total of 14 kg (``settotalmass``), which makes
    the effective density 1000 x 14 / 21.18 ~ 661 kg/m^3; a mass or density edit replaces that
    rescaling by the equivalent densities first, so the edit holds. The root joints (rootx, rootz,
    rooty) are not among the damped joints. Table 2: Hard sets gravity to -15; Harder sets gravity
    to -20 and doubles the damping of bthigh (6 -> 12), bshin (4.5 -> 9) and bfoot (3 -> 6).
    """

    env_id = "HalfCheetahXi-v0"
    physics = PhysicsSchema(
        params=("gravity", "mass", "damping", "density", "friction"),
        mass_bodies=("torso", "bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"),
        damping_joints=("bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"),
        scalar_doc={
            "mass": "total mass of the cheetah",
            "damping": "damping of the six leg joints",
            "friction": "sliding friction of every geom (floor included)",
        },
    )
