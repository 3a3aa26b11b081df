"""Ornstein-Uhlenbeck exploration noise with a linear decay (paper Appendix C)."""

from __future__ import annotations

import math

import torch


class OrnsteinUhlenbeckNoise:
    """Temporally correlated noise x <- x + theta (mu - x) dt + sigma sqrt(dt) N(0, 1), mu = 0.

    The sample returned is `scale * x`, where `scale` falls linearly from 1 to `final_scale`
    over `decay_steps` env steps. Each `sample` (and each `skip`, for a step that drew no noise,
    such as a uniformly random warm-up action) counts `env_steps` of them: 1 for one env, n for a
    round of n envs side by side, so that the decay counts env steps as the agent's other
    schedules do. `reset_episode` zeroes x (a new episode);
    `reset` also restarts the decay (a transfer starts exploring afresh).
    """

    def __init__(
        self,
        act_dim: int,
        sigma: float = 0.15,
        theta: float = 0.15,
        dt: float = 0.01,
        decay_steps: int = 1_000_000,
        final_scale: float = 0.1,
    ):
        self.sigma, self.theta, self.dt = sigma, theta, dt
        self.decay_steps, self.final_scale = decay_steps, final_scale
        self.x = torch.zeros(act_dim)
        self.steps = 0

    @property
    def scale(self) -> float:
        """Current multiplier of the noise (1 at the start, `final_scale` after the decay)."""
        progress = min(1.0, self.steps / self.decay_steps)
        return 1.0 + (self.final_scale - 1.0) * progress

    def sample(self, generator: torch.Generator | None = None, env_steps: int = 1) -> torch.Tensor:
        """Advance the process one step and return the scaled noise (act_dim,); the decay
        counts `env_steps`."""
        normal = torch.randn(self.x.shape, generator=generator)
        self.x = self.x - self.theta * self.x * self.dt + self.sigma * math.sqrt(self.dt) * normal
        scale = self.scale
        self.steps += env_steps
        return scale * self.x

    def skip(self, env_steps: int = 1) -> None:
        """Count env steps that drew no noise: the decay goes on, the process state stays."""
        self.steps += env_steps

    def reset_episode(self) -> None:
        """Zero the process state at an episode start; the decay goes on."""
        self.x = torch.zeros_like(self.x)

    def reset(self) -> None:
        """Zero the state and restart the decay, as when transferring to a new env."""
        self.reset_episode()
        self.steps = 0

    def state_dict(self) -> dict:
        """Tensors and numbers only, so checkpoints load with `weights_only=True`."""
        return {"x": self.x.clone(), "steps": self.steps}

    def load_state_dict(self, state: dict) -> None:
        """Restore what `state_dict` returned."""
        self.x = state["x"].clone()
        self.steps = int(state["steps"])
