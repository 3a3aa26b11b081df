"""The replay buffer B of Algorithm 1: a ring of (s, a, r, s', terminated) tensors."""

from __future__ import annotations

import torch


class ReplayBuffer:
    """Fixed-capacity FIFO buffer of transitions, sampled uniformly with a torch generator.

    Actions are stored normalised to [-1, 1], as the networks see them. `terminated` is a true
    termination only; time-limit truncations are stored as not terminated, so they bootstrap.
    """

    def __init__(self, obs_dim: int, act_dim: int, capacity: int):
        self.capacity = capacity
        self.obs = torch.zeros((capacity, obs_dim))
        self.action = torch.zeros((capacity, act_dim))
        self.reward = torch.zeros(capacity)
        self.next_obs = torch.zeros((capacity, obs_dim))
        self.terminated = torch.zeros(capacity)
        self.size = 0
        self.position = 0

    def __len__(self) -> int:
        return self.size

    def add(
        self, obs: torch.Tensor, action: torch.Tensor, reward: float, next_obs: torch.Tensor,
        terminated: bool,
    ) -> None:
        """Store one transition, overwriting the oldest once full."""
        i = self.position
        self.obs[i], self.action[i], self.next_obs[i] = obs, action, next_obs
        self.reward[i], self.terminated[i] = float(reward), float(terminated)
        self.position = (i + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def sample(self, batch_size: int, generator: torch.Generator | None = None) -> dict:
        """A uniform minibatch (with replacement) as a dict of tensors."""
        index = torch.randint(0, self.size, (batch_size,), generator=generator)
        return {
            "obs": self.obs[index], "action": self.action[index], "reward": self.reward[index],
            "next_obs": self.next_obs[index], "terminated": self.terminated[index],
        }

    def sample_n_step(
        self, batch_size: int, n: int, gamma: float, stride: int = 1,
        generator: torch.Generator | None = None,
    ) -> dict:
        """A uniform minibatch (the same draw as `sample`) of n-step transitions: from each drawn
        row i, the rewards of up to `n` consecutive steps of its episode, discounted and summed,
        with `next_obs` and `terminated` of the last of them, `discount`, gamma to the number
        of steps taken, and `last_discount`, gamma to one step fewer (that of the last reward).
        The TD target is then reward + discount * (1 - terminated) * V'(next_obs).

        Rows of one env follow each other `stride` rows apart (a round of `stride` envs adds
        one row each, in env order). A window stops early at a termination, where the episode
        ended (the next row of the env does not start at the previous row's `next_obs`, as after a
        time-limit truncation and reset) and at the newest row stored, so no window crosses from
        one episode into another nor into overwritten rows."""
        index = torch.randint(0, self.size, (batch_size,), generator=generator)
        offsets = torch.arange(n) * stride
        rows = (index[:, None] + offsets) % self.capacity  # (batch, n)
        # How many rows were stored after row i (before the ring is full, position is size).
        newer = (self.position - 1 - index) % self.capacity
        follows = (self.obs[rows[:, 1:]] == self.next_obs[rows[:, :-1]]).all(dim=-1)
        go_on = (offsets[1:] <= newer[:, None]) & follows & (self.terminated[rows[:, :-1]] == 0)
        alive = torch.cat([torch.ones(batch_size, 1, dtype=torch.bool),
                           go_on.long().cumprod(dim=1).bool()], dim=1)
        steps = alive.sum(dim=1)
        powers = gamma ** torch.arange(n, dtype=torch.float32)
        last = rows[torch.arange(batch_size), steps - 1]
        return {
            "obs": self.obs[index], "action": self.action[index],
            "reward": (self.reward[rows] * alive * powers).sum(dim=1),
            "next_obs": self.next_obs[last], "terminated": self.terminated[last],
            "discount": gamma ** steps.to(torch.float32),
            "last_discount": gamma ** (steps - 1).to(torch.float32),
        }

    def clear(self) -> None:
        """Empty the buffer (transfer starts with an empty B, Algorithm 1 line 2)."""
        self.size = self.position = 0

    def state_dict(self) -> dict:
        """The stored transitions only (not the unused capacity), as tensors and ints."""
        n = self.size
        return {
            "capacity": self.capacity, "size": n, "position": self.position,
            "obs": self.obs[:n].clone(), "action": self.action[:n].clone(),
            "reward": self.reward[:n].clone(), "next_obs": self.next_obs[:n].clone(),
            "terminated": self.terminated[:n].clone(),
        }

    def load_state_dict(self, state: dict) -> None:
        """Restore what `state_dict` returned, into a buffer of the same capacity."""
        if int(state["capacity"]) != self.capacity:
            raise ValueError(
                f"replay buffer capacity {state['capacity']} differs from the config's {self.capacity}"
            )
        n = int(state["size"])
        for name in ("obs", "action", "reward", "next_obs", "terminated"):
            getattr(self, name)[:n] = state[name]
        self.size, self.position = n, int(state["position"])
