"""Register the Xi envs and the variants of the suites in ``REGISTERED_SUITES`` with Gymnasium."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import gymnasium as gym

from mvc_envs import suites

# Xi id -> (entry point, reference id whose episode limit and reward threshold it shares).
ENVS: dict[str, tuple[str, str]] = {
    "PendulumXi-v0": ("mvc_envs.pendulum:PendulumXiEnv", "Pendulum-v1"),
    "ReacherXi-v0": ("mvc_envs.mujoco_envs:ReacherXiEnv", "Reacher-v5"),
    "InvertedPendulumXi-v0": ("mvc_envs.mujoco_envs:InvertedPendulumXiEnv", "InvertedPendulum-v5"),
    "InvertedDoublePendulumXi-v0": (
        "mvc_envs.mujoco_envs:InvertedDoublePendulumXiEnv",
        "InvertedDoublePendulum-v5",
    ),
    "HalfCheetahXi-v0": ("mvc_envs.mujoco_envs:HalfCheetahXiEnv", "HalfCheetah-v5"),
    "HopperXi-v0": ("mvc_envs.mujoco_envs:HopperXiEnv", "Hopper-v5"),
    "Walker2dXi-v0": ("mvc_envs.mujoco_envs:Walker2dXiEnv", "Walker2d-v5"),
    "AntXi-v0": ("mvc_envs.mujoco_envs:AntXiEnv", "Ant-v5"),
    "SwimmerXi-v0": ("mvc_envs.mujoco_envs:SwimmerXiEnv", "Swimmer-v5"),
    "HumanoidXi-v0": ("mvc_envs.mujoco_envs:HumanoidXiEnv", "Humanoid-v5"),
    "HumanoidStandupXi-v0": ("mvc_envs.mujoco_envs:HumanoidStandupXiEnv", "HumanoidStandup-v5"),
    "PusherXi-v0": ("mvc_envs.mujoco_envs:PusherXiEnv", "Pusher-v5"),
}

# The dm_control suite (mvc_envs/dmc.py, which imports dm_control only when one of them is made):
# Xi id -> (entry point, the Shimmy id of the suite task it reproduces at default physics).
DMC_ENVS: dict[str, tuple[str, str]] = {
    f"dmc/{cls}Xi-v0": (f"mvc_envs.dmc:{cls}XiEnv", f"dm_control/{domain}-{task}-v0")
    for cls, domain, task in [
        ("PendulumSwingup", "pendulum", "swingup"),
        ("CartpoleBalance", "cartpole", "balance"),
        ("CartpoleSwingup", "cartpole", "swingup"),
        ("AcrobotSwingup", "acrobot", "swingup"),
        ("ReacherEasy", "reacher", "easy"),
        ("ReacherHard", "reacher", "hard"),
        ("CheetahRun", "cheetah", "run"),
        ("WalkerWalk", "walker", "walk"),
        ("HopperHop", "hopper", "hop"),
        ("AcrobotSwingupSparse", "acrobot", "swingup_sparse"),
        ("CartpoleBalanceSparse", "cartpole", "balance_sparse"),
        ("CartpoleSwingupSparse", "cartpole", "swingup_sparse"),
        ("HopperStand", "hopper", "stand"),
        ("WalkerStand", "walker", "stand"),
        ("WalkerRun", "walker", "run"),
        ("PointMassEasy", "point_mass", "easy"),
        ("BallInCupCatch", "ball_in_cup", "catch"),
        ("FishUpright", "fish", "upright"),
        ("FishSwim", "fish", "swim"),
        ("HumanoidStand", "humanoid", "stand"),
        ("HumanoidWalk", "humanoid", "walk"),
        ("HumanoidRun", "humanoid", "run"),
        ("FingerSpin", "finger", "spin"),
        ("FingerTurnEasy", "finger", "turn_easy"),
        ("FingerTurnHard", "finger", "turn_hard"),
        ("SwimmerSwimmer6", "swimmer", "swimmer6"),
        ("SwimmerSwimmer15", "swimmer", "swimmer15"),
        ("ManipulatorBringBall", "manipulator", "bring_ball"),
        ("QuadrupedWalk", "quadruped", "walk"),
        ("QuadrupedRun", "quadruped", "run"),
    ]
}
ENVS.update(DMC_ENVS)

REGISTERED_SUITES = ("table2", "dmc", "shift")
"""Suites whose targets are registered as ids: ``<Name>-<Variant>-v0`` (``ReacherXi-Harder-v0``,
``dmc/CheetahRunXi-Hard-v0``, ``HopperXi-GravityHalf-v0``, ``dmc/HopperHopXi-FrictionHalf-v0``)."""


@dataclass(frozen=True)
class BatchedEntry:
    """The ``vector_entry_point`` of a MuJoCo Xi id: ``gym.make_vec(id, num_envs=N, **kw)`` calls
    it as ``entry(num_envs=N, **kw)`` (the id's own keywords among ``kw``) for a
    ``mvc_envs.batched.BatchedXiEnv`` of the base id. It imports the batched env on first use."""

    env_id: str

    def __call__(self, **kwargs: Any) -> Any:
        from mvc_envs.batched import BatchedXiEnv

        return BatchedXiEnv(self.env_id, **kwargs)


@dataclass(frozen=True)
class XiEntry:
    """The ``entry_point`` of an Xi id and of its variants: ``gym.make`` calls it with the id's
    keywords. It makes the env class with the physics and other keywords, and stacks the
    Real-World RL challenges that RWRL's spec keywords ask for (``mvc_envs.challenges.wrap``), so
    that ``gym.make(id, delay_spec=...)`` works on every id and ``gym.make(env.spec)`` rebuilds it."""

    env_id: str
    path: str

    @property
    def env_class(self) -> type:
        """The env class this entry makes (imported on first use)."""
        return gym.envs.registration.load_env_creator(self.path)

    def __call__(self, **kwargs: Any) -> gym.Env:
        from mvc_envs.challenges import SPEC_KEYWORDS, wrap

        specs = {k: kwargs.pop(k) for k in SPEC_KEYWORDS if k in kwargs}
        env = self.env_class(**kwargs)
        return wrap(env, env_id=self.env_id, **specs) if specs else env


def entry_name(env_id: str) -> str:
    """The attribute of this module that is ``env_id``'s entry point (``HalfCheetahXi_v0``,
    ``dmc_CheetahRunXi_v0``): a string entry point, as Gymnasium's ``EnvSpec.to_json`` needs."""
    return env_id.replace("/", "_").replace("-", "_")


ENTRY_NAMES = {entry_name(env_id): env_id for env_id in ENVS}


def __getattr__(name: str) -> XiEntry:
    """``mvc_envs.registration:<entry name>`` resolves to that id's ``XiEntry``."""
    env_id = ENTRY_NAMES.get(name)
    if env_id is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return XiEntry(env_id, ENVS[env_id][0])


def reference_id(env_id: str) -> str:
    """The Gymnasium env an Xi env reproduces at default parameters."""
    return ENVS[env_id][1]


def register_envs() -> list[str]:
    """Register every Xi id and its suite variants (idempotent); return the ids."""
    for env_id in ENVS:
        _register(env_id, env_id, {})
    ids = list(ENVS)
    # Variants second: the suite files name their tasks by the (now registered) base ids.
    for suite in REGISTERED_SUITES:
        for env_id, task in suites.load(suite).tasks.items():
            for variant, xi in task.targets.items():
                ids.append(_register(suites.variant_env_id(env_id, variant), env_id, xi))
    return ids


def _register(new_id: str, env_id: str, kwargs: dict) -> str:
    reference = ENVS[env_id][1]
    if new_id not in gym.registry:
        # A dm_control task ends its episodes itself and has no reward threshold, as Shimmy
        # registers it (whose ids exist only once shimmy, and so dm_control, is imported).
        ref = None if env_id in DMC_ENVS else gym.spec(reference)
        gym.register(
            id=new_id,
            entry_point=f"{__name__}:{entry_name(env_id)}",
            max_episode_steps=ref and ref.max_episode_steps,
            reward_threshold=ref and ref.reward_threshold,
            kwargs=dict(kwargs),
            vector_entry_point=None if env_id in DMC_ENVS else BatchedEntry(env_id),
        )
    return new_id
