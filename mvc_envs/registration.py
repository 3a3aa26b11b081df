"""Register the Xi envs and the variants of the suites in ``REGISTERED_SUITES`` with Gymnasium."""

from __future__ import annotations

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

REGISTERED_SUITES = ("table2", "shift")
"""Suites whose targets are registered as ids (``HopperXi-GravityHalf-v0``)."""


def reference_id(env_id: str) -> str:
    """The Gymnasium env an Xi env reproduces at default parameters."""
    return ENVS[env_id][1]


def register_envs() -> list[str]:
    """Register every Xi id and its suite variants (idempotent); return the ids."""
    for env_id in ENVS:
        _register(env_id, env_id, {})
    ids = list(ENVS)
    # Variants second: the suite file names its tasks by the (now registered) base ids.
    for suite in REGISTERED_SUITES:
        for env_id, task in suites.load(suite).tasks.items():
            for variant, xi in task.targets.items():
                ids.append(_register(suites.variant_env_id(env_id, variant), env_id, xi))
    return ids


def _register(new_id: str, env_id: str, kwargs: dict) -> str:
    entry_point, reference = ENVS[env_id]
    if new_id not in gym.registry:
        ref = gym.spec(reference)
        gym.register(
            id=new_id,
            entry_point=entry_point,
            max_episode_steps=ref.max_episode_steps,
            reward_threshold=ref.reward_threshold,
            kwargs=dict(kwargs),
        )
    return new_id
