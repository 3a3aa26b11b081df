"""The eleven Gymnasium MuJoCo tasks with settable physics: Reacher, InvertedPendulum,
InvertedDoublePendulum, HalfCheetah, Hopper, Walker2d, Ant, Swimmer, Humanoid, HumanoidStandup
and Pusher.

Each class is its Gymnasium v5 env plus ``XiEnv``: same observation, reward, termination,
keywords and defaults (see the v5 class docstrings, which this module does not repeat), built
from Gymnasium's own MJCF file edited in memory. With no physics keyword the model is the v5
model bit for bit. Only the cheetah's model rescales its masses (``settotalmass``, folded in by
``physics``); every model takes its inertia from its geoms (``inertiafromgeom``), so mass follows
a length edit, and its ``angle="degree"`` touches only joint ranges, which no edit changes.
"""

from __future__ import annotations

import functools
from typing import Any

import mujoco
import numpy as np
from gymnasium.envs.mujoco.ant_v5 import AntEnv
from gymnasium.envs.mujoco.half_cheetah_v5 import HalfCheetahEnv
from gymnasium.envs.mujoco.hopper_v5 import HopperEnv
from gymnasium.envs.mujoco.humanoid_v5 import HumanoidEnv
from gymnasium.envs.mujoco.humanoidstandup_v5 import HumanoidStandupEnv
from gymnasium.envs.mujoco.inverted_double_pendulum_v5 import InvertedDoublePendulumEnv
from gymnasium.envs.mujoco.inverted_pendulum_v5 import InvertedPendulumEnv
from gymnasium.envs.mujoco.pusher_v5 import PusherEnv
from gymnasium.envs.mujoco.reacher_v5 import ReacherEnv
from gymnasium.envs.mujoco.swimmer_v5 import SwimmerEnv
from gymnasium.envs.mujoco.walker2d_v5 import Walker2dEnv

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

    ``goal_radius`` (m, default 0.2, ``Reacher-v5``'s) sets the goal range: the radius of that
    disc at default lengths (scaled with the reach as above). The draws are v5's, scaled, so a
    seed gives the same target directions at every radius.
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
    GOAL_RADIUS = 0.2
    """``Reacher-v5``'s target disc radius, m."""

    def __init__(self, *args: Any, goal_radius: float = GOAL_RADIUS, **kwargs: Any) -> None:
        if isinstance(goal_radius, bool) or not isinstance(goal_radius, (int, float)) \
                or not 0 < goal_radius < float("inf"):
            raise ValueError(f"goal_radius must be a finite number > 0 (m; Reacher-v5's is 0.2), "
                             f"got {goal_radius!r}")
        self.goal_radius = float(goal_radius)
        """The radius of the disc the target is drawn in at default lengths, m."""
        super().__init__(*args, **kwargs)
        self._ezpickle_kwargs["goal_radius"] = self.goal_radius

    def adapt_task(self, model: mujoco.MjModel) -> None:
        """Scale the target's disc and slide range with the arm's reach (1 at default lengths)
        and with ``goal_radius``."""
        self._target_scale = (_reach(model) / _reach(_default_model(self.fullpath))
                              * self.goal_radius / self.GOAL_RADIUS)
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
        },
    )


HUMANOID_JOINTS = (
    "abdomen_z", "abdomen_y", "abdomen_x", "right_hip_x", "right_hip_z", "right_hip_y",
    "right_knee", "left_hip_x", "left_hip_z", "left_hip_y", "left_knee", "right_shoulder1",
    "right_shoulder2", "right_elbow", "left_shoulder1", "left_shoulder2", "left_elbow",
)
HUMANOID_LIMBS = {
    "right_thigh": "right_thigh1", "right_shin": "right_shin1",
    "left_thigh": "left_thigh1", "left_shin": "left_shin1",
    "right_upper_arm": "right_uarm1", "right_lower_arm": "right_larm",
    "left_upper_arm": "left_uarm1", "left_lower_arm": "left_larm",
}
PLANAR_ROOT_NOTE = """
    The root joints (rootx, rootz, rooty) are not among the damped joints. A length edit moves
    ``rootz``'s reference with the torso, so the observed height is still the torso's height.
    """
LEGGED_LENGTH_NOTE = """
    A length edit stretches the limb about its joint; the robot is then raised or lowered so that
    its lowest point is where it is by default in the initial pose (it still stands on the floor).
    ``healthy_z_range`` and the other thresholds are v5 keywords: they do not follow the new
    geometry; pass them to suit it.
    """


class HopperXiEnv(XiEnv, HopperEnv):
    __doc__ = """``Hopper-v5`` with settable physics (``HopperXi-v0``).

    All ``Hopper-v5`` keywords are accepted with the same defaults and meaning. Physics keywords:

    | Parameter  | Scalar form means                               | Default | Mapping keys                     |
    |------------|-------------------------------------------------|---------|----------------------------------|
    | `gravity`  | z-component of gravity, m/s^2                   | -9.81   | - (or a 3-vector)                |
    | `mass`     | total mass of the hopper, kg                    | 15.82   | torso, thigh, leg, foot          |
    | `length`   | length of the leg (shin), m                     | 0.5     | thigh 0.45, leg 0.5, foot 0.39   |
    | `damping`  | damping of the three leg joints, N*m*s/rad      | 1       | thigh_joint, leg_joint, foot_joint |
    | `density`  | density of every geom, kg/m^3                   | 1000    | torso, thigh, leg, foot          |
    | `friction` | sliding friction of every geom (floor included) | see keys| floor 1, torso_geom 0.9, thigh_geom 0.9, leg_geom 0.9, foot_geom 2 |

    """ + PLANAR_ROOT_NOTE + LEGGED_LENGTH_NOTE

    env_id = "HopperXi-v0"
    physics = PhysicsSchema(
        params=ALL,
        mass_bodies=("torso", "thigh", "leg", "foot"),
        links={"thigh": "thigh_geom", "leg": "leg_geom", "foot": "foot_geom"},
        length_bodies=("leg",),
        damping_joints=("thigh_joint", "leg_joint", "foot_joint"),
        lift=("torso", ""),
        scalar_doc={
            "mass": "total mass of the hopper",
            "length": "length of the leg (shin; thigh and foot by name)",
            "damping": "damping of the three leg joints",
        },
    )


class Walker2dXiEnv(XiEnv, Walker2dEnv):
    __doc__ = """``Walker2d-v5`` with settable physics (``Walker2dXi-v0``).

    All ``Walker2d-v5`` keywords are accepted with the same defaults and meaning. Physics keywords:

    | Parameter  | Scalar form means                               | Default | Mapping keys                     |
    |------------|-------------------------------------------------|---------|----------------------------------|
    | `gravity`  | z-component of gravity, m/s^2                   | -9.81   | - (or a 3-vector)                |
    | `mass`     | total mass of the walker, kg                    | 23.68   | torso, thigh, leg, foot, thigh_left, leg_left, foot_left |
    | `length`   | length of both legs (shins), m                  | 0.5     | thigh(_left) 0.45, leg(_left) 0.5, foot(_left) 0.2 |
    | `damping`  | damping of the six leg joints, N*m*s/rad        | 0.1     | thigh_joint, leg_joint, foot_joint, thigh_left_joint, leg_left_joint, foot_left_joint |
    | `density`  | density of every geom, kg/m^3                   | 1000    | the seven bodies                 |
    | `friction` | sliding friction of every geom (floor included) | see keys| floor 0.7, torso, thigh, leg geoms 0.9, foot geoms 1.9 |

    """ + PLANAR_ROOT_NOTE + LEGGED_LENGTH_NOTE

    env_id = "Walker2dXi-v0"
    physics = PhysicsSchema(
        params=ALL,
        mass_bodies=("torso", "thigh", "leg", "foot", "thigh_left", "leg_left", "foot_left"),
        links={
            "thigh": "thigh_geom", "leg": "leg_geom", "foot": "foot_geom",
            "thigh_left": "thigh_left_geom", "leg_left": "leg_left_geom",
            "foot_left": "foot_left_geom",
        },
        length_bodies=("leg", "leg_left"),
        damping_joints=("thigh_joint", "leg_joint", "foot_joint",
                        "thigh_left_joint", "leg_left_joint", "foot_left_joint"),
        lift=("torso", ""),
        scalar_doc={
            "mass": "total mass of the walker",
            "length": "length of both legs (shins; thighs and feet by name)",
            "damping": "damping of the six leg joints",
        },
    )


class AntXiEnv(XiEnv, AntEnv):
    __doc__ = """``Ant-v5`` with settable physics (``AntXi-v0``).

    All ``Ant-v5`` keywords are accepted with the same defaults and meaning. Physics keywords:

    | Parameter  | Scalar form means                                  | Default | Mapping keys                  |
    |------------|----------------------------------------------------|---------|-------------------------------|
    | `gravity`  | z-component of gravity, m/s^2                      | -9.81   | - (or a 3-vector)             |
    | `mass`     | total mass of the ant (every body), kg             | 0.9109  | the named bodies: torso, front_left_leg, aux_1, ... |
    | `length`   | length of the four lower legs, m                   | 0.5657  | aux_1 ... aux_4 (upper legs, 0.2828); left_ankle_geom, right_ankle_geom, third_ankle_geom, fourth_ankle_geom (lower legs) |
    | `damping`  | damping of the eight leg joints, N*m*s/rad         | 1       | hip_1 ... hip_4, ankle_1 ... ankle_4 |
    | `density`  | density of every geom, kg/m^3                      | 5       | the named bodies              |
    | `friction` | sliding friction of every geom (floor included)    | 1       | any colliding geom name       |

    The lower legs' bodies have no name in ``ant.xml``: their lengths are keyed by their geoms,
    and their masses are reached by the scalar ``mass`` and ``density`` only. The root (free)
    joint is not among the damped joints.
    """ + LEGGED_LENGTH_NOTE

    env_id = "AntXi-v0"
    physics = PhysicsSchema(
        params=ALL,
        links={
            "aux_1": "left_leg_geom", "aux_2": "right_leg_geom", "aux_3": "back_leg_geom",
            "aux_4": "rightback_leg_geom", "left_ankle_geom": "left_ankle_geom",
            "right_ankle_geom": "right_ankle_geom", "third_ankle_geom": "third_ankle_geom",
            "fourth_ankle_geom": "fourth_ankle_geom",
        },
        length_bodies=("left_ankle_geom", "right_ankle_geom", "third_ankle_geom",
                       "fourth_ankle_geom"),
        damping_joints=("hip_1", "ankle_1", "hip_2", "ankle_2", "hip_3", "ankle_3", "hip_4",
                        "ankle_4"),
        lift=("torso", ""),
        scalar_doc={
            "mass": "total mass of the ant (every body)",
            "length": "length of the four lower legs (upper legs by name)",
            "damping": "damping of the eight leg joints",
        },
    )


class SwimmerXiEnv(XiEnv, SwimmerEnv):
    """``Swimmer-v5`` with settable physics (``SwimmerXi-v0``).

    All ``Swimmer-v5`` keywords are accepted with the same defaults and meaning. Physics keywords:

    | Parameter  | Scalar form means                                  | Default | Mapping keys          |
    |------------|----------------------------------------------------|---------|-----------------------|
    | `mass`     | total mass of the swimmer, kg                      | 106.81  | torso, mid, back      |
    | `damping`  | damping of the two body joints, N*m*s/rad          | 0       | motor1_rot, motor2_rot|
    | `density`  | density of every geom, kg/m^3                      | 1000    | torso, mid, back      |

    ``gravity`` and ``friction`` are refused (``ValueError``): the swimmer moves in a horizontal
    plane (slides along x and y, hinges about z), so gravity does no work on it, and no geom
    collides. The root joints (slider1, slider2, free_body_rot) are not among the damped joints.
    """

    env_id = "SwimmerXi-v0"
    physics = PhysicsSchema(
        params=("mass", "damping", "density"),
        mass_bodies=("torso", "mid", "back"),
        damping_joints=("motor1_rot", "motor2_rot"),
        refused={
            "gravity": "the swimmer moves in a horizontal plane (slides along x and y, hinges "
                       "about z), so gravity does no work on it",
            "friction": NO_CONTACT,
        },
        scalar_doc={
            "mass": "total mass of the swimmer",
            "damping": "damping of the two body joints (motor1_rot, motor2_rot)",
        },
    )


_HUMANOID_TABLE = """
    | Parameter  | Scalar form means                                  | Default | Mapping keys             |
    |------------|----------------------------------------------------|---------|--------------------------|
    | `gravity`  | z-component of gravity, m/s^2                      | -9.81   | - (or a 3-vector)        |
    | `mass`     | total mass of the humanoid, kg                     | 42.12   | the 13 bodies: torso, lwaist, pelvis, right_thigh, ... |
    | `damping`  | damping of the 17 body joints, N*m*s/rad           | see keys| abdomen_*, *_hip_* 5; *_knee, *_shoulder*, *_elbow 1 |
    | `density`  | density of every geom, kg/m^3                      | 1000    | the 13 bodies            |
    | `friction` | sliding friction of every geom (floor included)    | 1       | any geom name            |
"""


class HumanoidXiEnv(XiEnv, HumanoidEnv):
    __doc__ = """``Humanoid-v5`` with settable physics (``HumanoidXi-v0``).

    All ``Humanoid-v5`` keywords are accepted with the same defaults and meaning. Physics keywords:
    """ + _HUMANOID_TABLE + """\
    | `length`   | length of both shins, m                            | 0.3     | right_thigh, left_thigh 0.3401; right_shin, left_shin 0.3; right/left_upper_arm 0.2771; right/left_lower_arm 0.2771 |

    The root (free) joint is not among the damped joints.
    """ + LEGGED_LENGTH_NOTE

    env_id = "HumanoidXi-v0"
    physics = PhysicsSchema(
        params=ALL,
        links=HUMANOID_LIMBS,
        length_bodies=("right_shin", "left_shin"),
        damping_joints=HUMANOID_JOINTS,
        lift=("torso", ""),
        scalar_doc={
            "mass": "total mass of the humanoid",
            "length": "length of both shins (thighs and arms by name)",
            "damping": "damping of the 17 body joints",
        },
    )


class HumanoidStandupXiEnv(XiEnv, HumanoidStandupEnv):
    __doc__ = """``HumanoidStandup-v5`` with settable physics (``HumanoidStandupXi-v0``).

    All ``HumanoidStandup-v5`` keywords are accepted with the same defaults and meaning. Physics
    keywords (the humanoid lies on the floor; ``length`` is not offered):
    """ + _HUMANOID_TABLE + """
    The root (free) joint is not among the damped joints.
    """

    env_id = "HumanoidStandupXi-v0"
    physics = PhysicsSchema(
        params=("gravity", "mass", "damping", "density", "friction"),
        damping_joints=HUMANOID_JOINTS,
        scalar_doc=HumanoidXiEnv.physics.scalar_doc,
    )


class PusherXiEnv(XiEnv, PusherEnv):
    """``Pusher-v5`` with settable physics (``PusherXi-v0``).

    All ``Pusher-v5`` keywords are accepted with the same defaults and meaning. Physics keywords:

    | Parameter  | Scalar form means                                  | Default | Mapping keys           |
    |------------|----------------------------------------------------|---------|------------------------|
    | `gravity`  | z-component of gravity, m/s^2 (v5 has none)        | 0       | - (or a 3-vector)      |
    | `mass`     | total mass of the arm (ten links), kg              | 13.67   | the arm's links, object |
    | `damping`  | damping of the seven arm joints, N*m*s/rad         | see keys| r_shoulder_pan_joint 1, r_shoulder_lift_joint 1, the other five 0.1 |
    | `density`  | density of every geom, kg/m^3                      | see keys| arm links 300, object 0.01 |

    ``friction`` is refused (``ValueError``): every geom has ``condim`` 1, so every contact is
    frictionless. The goal is placed by ``reset`` and never moves, so its mass is not offered; the
    object's and the goal's slide joints are not among the damped joints.
    """

    env_id = "PusherXi-v0"
    physics = PhysicsSchema(
        params=("gravity", "mass", "damping", "density"),
        refused={"friction": "every geom has condim 1, so every contact is frictionless"},
        mass_bodies=(
            "r_shoulder_pan_link", "r_shoulder_lift_link", "r_upper_arm_roll_link",
            "r_upper_arm_link", "r_elbow_flex_link", "r_forearm_roll_link", "r_forearm_link",
            "r_wrist_flex_link", "r_wrist_roll_link", "tips_arm",
        ),
        damping_joints=(
            "r_shoulder_pan_joint", "r_shoulder_lift_joint", "r_upper_arm_roll_joint",
            "r_elbow_flex_joint", "r_forearm_roll_joint", "r_wrist_flex_joint",
            "r_wrist_roll_joint",
        ),
        passive_bodies=("goal",),
        scalar_doc={
            "gravity": "z-component of gravity (Pusher-v5 has none)",
            "mass": "total mass of the arm (ten links)",
            "damping": "damping of the seven arm joints",
        },
    )
