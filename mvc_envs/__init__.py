"""Gymnasium environments whose physics is set from the MJCF model at construction.

    import gymnasium as gym
    import mvc_envs                                   # registers the ids below

    env = gym.make("PendulumXi-v0", mass=2, length=2)
    env = gym.make("HalfCheetahXi-v0", gravity=-20, damping={"bthigh": 12})
    env = gym.make("ReacherXi-Harder-v0")             # a Table 2 variant by id
    env = gym.make("dmc/CheetahRunXi-Harder-v0")      # a dm_control suite task, dmc suite variant
    env.unwrapped.xi                                  # the resolved parameters actually applied
    mvc_envs.suites.load("table2")                    # the Hard / Harder suite as data

Ids: PendulumXi-v0, ReacherXi-v0, InvertedPendulumXi-v0, InvertedDoublePendulumXi-v0,
HalfCheetahXi-v0 (each also as ``-Hard-v0`` and ``-Harder-v0``, Table 2), HopperXi-v0,
Walker2dXi-v0, AntXi-v0, SwimmerXi-v0, HumanoidXi-v0, HumanoidStandupXi-v0, PusherXi-v0, and the
dm_control suite's dmc/PendulumSwingupXi-v0, dmc/CartpoleBalanceXi-v0, dmc/CartpoleSwingupXi-v0,
dmc/AcrobotSwingupXi-v0, dmc/ReacherEasyXi-v0, dmc/ReacherHardXi-v0, dmc/CheetahRunXi-v0,
dmc/WalkerWalkXi-v0, dmc/HopperHopXi-v0 (``mvc_envs.dmc``; each also as ``-Hard-v0`` and
``-Harder-v0``, the ``dmc`` suite); where gravity or friction acts, also as ``-GravityHalf-v0``,
``-GravityDouble-v0``, ``-FrictionHalf-v0`` and ``-FrictionDouble-v0`` (the ``shift`` suite).
This package imports neither torch nor, until a ``dmc/`` id is made, dm_control.
"""

from __future__ import annotations

from mvc_envs import suites
from mvc_envs.making import env_id_of, env_xi, make_env, registered_xi
from mvc_envs.registration import ENVS, REGISTERED_SUITES, reference_id, register_envs
from mvc_envs.wrappers import (
    Choice,
    LogUniform,
    RandomizedXi,
    Schedule,
    ScheduledXi,
    Uniform,
    XiObservation,
    make_vec,
)
from mvc_envs.xi import PARAMETERS, flatten_xi, parse_xi, same_physics, unflatten_xi

__all__ = [
    "ENVS",
    "PARAMETERS",
    "Choice",
    "LogUniform",
    "RandomizedXi",
    "Schedule",
    "ScheduledXi",
    "Uniform",
    "XiObservation",
    "env_id_of",
    "env_xi",
    "flatten_xi",
    "make_env",
    "make_vec",
    "parse_xi",
    "registered_xi",
    "same_physics",
    "reference_id",
    "register_envs",
    "suites",
    "unflatten_xi",
    "variant_id",
]

ENV_IDS: list[str] = register_envs()


def variant_id(env_id: str, variant: str, suite: str | None = None) -> str:
    """The registered id of a suite variant: ``("PendulumXi-v0", "harder") -> "PendulumXi-Harder-v0"``.

    ``suite`` defaults to the registered suite (``REGISTERED_SUITES``) that has this variant of
    the env: ``table2``'s ``hard``, ``shift``'s ``gravity_half`` (of a Gymnasium or a ``dmc/``
    id), ``dmc``'s ``hard`` of a ``dmc/`` id. Raises ``ValueError`` naming the valid env ids or
    variants (of the first suite that has the env: ``table2``, else ``dmc``, else ``shift``).
    """
    if suite is None:
        having = [s for s in REGISTERED_SUITES if env_id in suites.load(s).tasks]
        with_variant = [s for s in having if variant in suites.load(s).tasks[env_id].targets]
        suite = (with_variant or having or list(REGISTERED_SUITES))[0]
    return suites.load(suite).task(env_id).variant_id(variant)
