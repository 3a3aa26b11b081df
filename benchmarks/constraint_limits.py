"""The limits of ``mvc_envs.challenges.JOINT_SPEED_LIMITS`` and ``CONTACT_FORCE_LIMITS``: for
every base id, under uniform random actions, over 5 episodes of 200 steps from seeds 0-4, at
default physics, the 99th percentile of the largest joint speed per step (the floating base left
out) and of the largest contact normal force over the steps that end in contact (at the state
the step ends in, as the ``contact_force`` constraint reads it; None where no contact occurs);
printed as the two dicts, to two significant figures.

    .venv/bin/python benchmarks/constraint_limits.py
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

import mvc_envs
from mvc_envs.challenges import _root_dofs, _Scratch, mujoco_state


def limits(env_id: str, episodes: int = 5, steps: int = 200) -> tuple[float | None, float | None]:
    env = gym.make(env_id)
    model, _ = mujoco_state(env)
    dofs = np.array([d for d in range(model.nv) if d not in _root_dofs(model)])
    scratch = _Scratch(model)
    speeds, forces = [], []
    for seed in range(episodes):
        env.reset(seed=seed)
        env.action_space.seed(seed)
        for _ in range(steps):
            action = env.action_space.sample()
            _, _, terminated, truncated, _ = env.step(action)
            data = mujoco_state(env)[1]
            if dofs.size:
                speeds.append(float(np.max(np.abs(data.qvel[dofs]))))
            force = scratch.contact_force(data.qpos, data.qvel, action)
            if force > 0:
                forces.append(force)
            if terminated or truncated:
                env.reset()
    speed = float(f"{np.percentile(speeds, 99):.2g}") if speeds else None
    force = float(f"{np.percentile(forces, 99):.2g}") if forces else None
    return speed, force


if __name__ == "__main__":
    measured = {env_id: limits(env_id) for env_id in mvc_envs.ENVS}
    for name, index in (("JOINT_SPEED_LIMITS", 0), ("CONTACT_FORCE_LIMITS", 1)):
        print(f"{name} = {{")
        for env_id, values in measured.items():
            print(f'    "{env_id}": {values[index]},')
        print("}")
