"""The four Gymnasium MuJoCo tasks with settable physics: Reacher, InvertedPendulum,
InvertedDoublePendulum and HalfCheetah.

Each class is its Gymnasium v5 env plus ``XiEnv``: same observation, reward, termination,
keywords and defaults (see the v5 class docstrings, which this module does not repeat), built
from Gymnasium's own MJCF file edited in memory. With no physics keyword the model is the v5
model bit for bit.
"""

from __future__ import annotations

from gymnasium.envs.mujoco.half_cheetah_v5 import HalfCheetahEnv
from gymnasium.envs.mujoco.inverted_double_pendulum_v5 import InvertedDoublePendulumEnv
from gymnasium.envs.mujoco.inverted_pendulum_v5 import InvertedPendulumEnv
from gymnasium.envs.mujoco.reacher_v5 import ReacherEnv

from mvc_envs.base import XiEnv
from mvc_envs.xi import PhysicsSchema

ALL = ("gravity", "mass", "length", "damping", "density", "friction")


class ReacherXiEnv(XiEnv, ReacherEnv):
    """``Reacher-v5`` with settable physics (``ReacherXi-v0``).

    All ``Reacher-v5`` keywords are accepted with the same defaults and meaning. Physics keywords:

    | Parameter  | Scalar form means                                    | Default | Mapping keys                |
    |------------|------------------------------------------------------|---------|-----------------------------|
    | `gravity`  | z-component of gravity, m/s^2 (the arm is planar)    | -9.81   | - (or a 3-vector)           |
    | `mass`     | total mass of the arm (body0, body1, fingertip), kg  | 0.0754  | body0, body1, fingertip, target |
    | `length`   | length of each link (body0, body1), m                | 0.1     | body0, body1                |
    | `damping`  | damping of both arm joints, N*m*s/rad                | 1       | joint0, joint1              |
    | `density`  | density of every geom, kg/m^3                        | 1000    | body0, body1, fingertip, target |
    | `friction` | sliding friction of every geom                       | 1       | any geom name               |

    The target's slide joints are not among the damped joints. Table 2: Hard doubles the density
    of ``body1`` (1000 -> 2000); Harder also doubles the damping of ``joint1`` (1 -> 2).
    Stretching a link moves the next body along it; the fingertip keeps its 0.01 m offset.
    """

    env_id = "ReacherXi-v0"
    physics = PhysicsSchema(
        params=ALL,
        mass_bodies=("body0", "body1", "fingertip"),
        links={"body0": "link0", "body1": "link1"},
        damping_joints=("joint0", "joint1"),
        scalar_doc={
            "mass": "total mass of the arm (body0, body1, fingertip)",
            "length": "length of each link (body0, body1)",
            "damping": "damping of both arm joints (joint0, joint1)",
        },
    )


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
    | `friction` | sliding friction of every geom                   | 1       | rail, cart, cpole|

    Table 2: Hard sets gravity to -15; Harder sets gravity to -20 and all damping 1 -> 2.
    A longer pole keeps its density, so it is heavier too (pass ``mass`` to hold it).
    """

    env_id = "InvertedPendulumXi-v0"
    physics = PhysicsSchema(
        params=ALL,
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
    | `friction` | sliding friction of every geom                     | 1       | any geom name        |

    Table 2: Hard sets gravity to -15; Harder sets gravity to -20 and all damping 0.05 -> 0.1.
    Stretching the lower pole carries the upper one (and the ``tip`` site) with it.
    """

    env_id = "InvertedDoublePendulumXi-v0"
    physics = PhysicsSchema(
        params=ALL,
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
