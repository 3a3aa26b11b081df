"""A Stable-Baselines3 ``VecEnv`` view of the batched env, so SB3 agents train on it.

    from mvc_envs.sb3 import BatchedVecEnv
    venv = BatchedVecEnv("HalfCheetahXi-v0", num_envs=8, xis=[...])  # or BatchedVecEnv(batched_env)
    model = PPO("MlpPolicy", venv, seed=0).learn(10_000)

It behaves as SB3's ``DummyVecEnv`` over the same single envs, step for step: the reset seeds of
``seed()``, ``float32`` rewards, ``dones`` that end at termination or truncation, each info
with ``TimeLimit.truncated`` and, at an episode's end, ``terminal_observation`` (the sub-env is
then reset, and ``reset_infos`` holds its reset info). This module imports Stable-Baselines3,
and so torch; ``mvc_envs`` itself imports neither.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from mvc_envs.batched import BatchedXiEnv, _row


class BatchedVecEnv(VecEnv):
    """SB3's ``VecEnv`` over a ``BatchedXiEnv`` (given, or made from an id and its keywords)."""

    def __init__(self, env: BatchedXiEnv | str, num_envs: int | None = None, **kwargs: Any) -> None:
        if isinstance(env, str):
            env = BatchedXiEnv(env, num_envs or len(kwargs.get("xis") or [None]), **kwargs)
        elif num_envs is not None or kwargs:
            raise ValueError("BatchedVecEnv takes a BatchedXiEnv, or an id with its keywords, not both")
        if not isinstance(env, BatchedXiEnv):
            raise ValueError(f"BatchedVecEnv needs a BatchedXiEnv or a MuJoCo Xi id, got {env!r}")
        env.autoreset_mode = AutoresetMode.DISABLED  # this view resets ended sub-envs itself
        env.metadata["autoreset_mode"] = AutoresetMode.DISABLED
        self.env = env
        self.render_mode = env.render_mode
        super().__init__(env.num_envs, env.single_observation_space, env.single_action_space)
        self._actions: np.ndarray | None = None

    def reset(self) -> np.ndarray:
        """Reset every sub-env with the seeds of ``seed()`` (then forgotten) and its options."""
        obs, infos = self.env.reset(seed=list(self._seeds), options=self._options[0] or None)
        self.reset_infos = [_row(infos, i) for i in range(self.num_envs)]
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        obs, rewards, terminated, truncated, infos = self.env.step(self._actions)
        dones = terminated | truncated
        out = [_row(infos, i) for i in range(self.num_envs)]
        for i, info in enumerate(out):
            info["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
        if dones.any():
            for i in np.flatnonzero(dones).tolist():
                out[i]["terminal_observation"] = obs[i].copy()
            fresh, reset_infos = self.env.reset(options={"reset_mask": dones})
            obs[dones] = fresh[dones]
            for i in np.flatnonzero(dones).tolist():
                self.reset_infos[i] = _row(reset_infos, i)
        return obs, rewards.astype(np.float32), dones, out

    def close(self) -> None:
        self.env.close()

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [self.env.render_sub_env(i) for i in range(self.num_envs)]

    def _targets(self, indices: Any) -> list[Any]:
        return [self.env.envs[i] for i in self._get_indices(indices)]

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        """An attribute of each sub-env's single env."""
        return [env.get_wrapper_attr(attr_name) for env in self._targets(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        for env in self._targets(indices):
            setattr(env.unwrapped, attr_name, value)

    def env_method(self, method_name: str, *method_args: Any, indices: Any = None,
                   **method_kwargs: Any) -> list[Any]:
        return [env.get_wrapper_attr(method_name)(*method_args, **method_kwargs)
                for env in self._targets(indices)]

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        from stable_baselines3.common import env_util

        return [env_util.is_wrapped(env, wrapper_class) for env in self._targets(indices)]
