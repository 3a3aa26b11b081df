"""Running mean and standard deviation of the data MVC learns from (states, changes, rewards).

Welford's algorithm in float64, over every transition the agent has observed in its life: a
transfer keeps the source's statistics and goes on adding the target's, so the networks compute
the same function at the first step in the target as at the end of the source.
"""

from __future__ import annotations

import torch

MIN_STD = 1e-3
"""Floor of the reported std: a constant dimension (a reward that is always 1, say) is divided by
this, not by zero."""


class RunningMoments:
    """Mean and std per dimension of everything passed to `update`."""

    def __init__(self, dim: int):
        self.count = 0
        self.mean = torch.zeros(dim, dtype=torch.float64)
        self.m2 = torch.zeros(dim, dtype=torch.float64)

    def update(self, x: torch.Tensor) -> None:
        """Add one sample (dim,)."""
        x = x.to(torch.float64).reshape(self.mean.shape)
        self.count += 1
        delta = x - self.mean
        self.mean += delta / self.count
        self.m2 += delta * (x - self.mean)

    def moments(self) -> tuple[torch.Tensor, torch.Tensor]:
        """(mean, std) in float32; std is the population std, floored at `MIN_STD`."""
        var = self.m2 / max(self.count, 1)
        return self.mean.float(), var.sqrt().clamp_min(MIN_STD).float()

    def state_dict(self) -> dict:
        """The accumulators, to continue exactly."""
        return {"count": self.count, "mean": self.mean.clone(), "m2": self.m2.clone()}

    def load_state_dict(self, state: dict) -> None:
        """Restore what `state_dict` returned."""
        self.count = int(state["count"])
        self.mean.copy_(state["mean"])
        self.m2.copy_(state["m2"])
