"""The joint speed limits of ``mvc_envs.challenges.JOINT_SPEED_LIMITS``: for every base id, the
99th percentile of the largest joint speed per step (the floating base left out) under uniform
random actions, over 5 episodes of 200 steps from seeds 0-4, at default physics; printed as the
dict, to two significant figures.

    .venv/bin/python benchmarks/constraint_limits.py
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

import mvc_envs
from mvc_envs.challenges import _root_dofs, mujoco_state


def limit(env_id: str, episodes: int = 5, steps: int = 200) -> float | None:
    env = gym.make(env_id)
    model, _ = mujoco_state(env)
    dofs = np.array([d for d in range(model.nv) if d not in _root_dofs(model)])
    if not dofs.size:
        return None
    speeds = []
    for seed in range(episodes):
        env.reset(seed=seed)
        env.action_space.seed(seed)
        for _ in range(steps):
            _, _, terminated, truncated, _ = env.step(env.action_space.sample())
            speeds.append(float(np.max(np.abs(mujoco_state(env)[1].qvel[dofs]))))
            if terminated or truncated:
                env.reset()
    return float(f"{np.percentile(speeds, 99):.2g}")


if __name__ == "__main__":
    print("JOINT_SPEED_LIMITS = {")
    for env_id in mvc_envs.ENVS:
        print(f'    "{env_id}": {limit(env_id)},')
    print("}")
