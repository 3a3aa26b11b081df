"""The networks of MVC (paper Appendix C): transition, reward, termination, value and target value.

All are ReLU MLPs with Xavier-uniform weights and zero biases. The (s, a) networks read the
concatenation [s, a] with the action normalised to [-1, 1]; the planner relies on that column
order to split their first layer into a state part and an action part.
"""

from __future__ import annotations

import copy

import torch
from torch import nn

from mvc_agent.config import MVCConfig


def mlp(in_dim: int, hidden: list[int], out_dim: int) -> nn.Sequential:
    """A ReLU MLP `in_dim -> hidden... -> out_dim` with Xavier-uniform weights, zero biases."""
    layers: list[nn.Module] = []
    sizes = [in_dim, *hidden]
    for fan_in, fan_out in zip(sizes[:-1], sizes[1:], strict=True):
        layers += [nn.Linear(fan_in, fan_out), nn.ReLU()]
    layers.append(nn.Linear(sizes[-1], out_dim))
    for layer in layers:
        if isinstance(layer, nn.Linear):
            nn.init.xavier_uniform_(layer.weight)
            nn.init.zeros_(layer.bias)
    return nn.Sequential(*layers)


def linear_layers(net: nn.Sequential) -> list[nn.Linear]:
    """The Linear layers of an `mlp`, input first."""
    return [m for m in net if isinstance(m, nn.Linear)]


class StateActionNet(nn.Module):
    """An MLP of (s, a): the transition, reward and termination networks share this form."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: list[int], out_dim: int):
        super().__init__()
        self.obs_dim, self.act_dim = obs_dim, act_dim
        self.net = mlp(obs_dim + act_dim, list(hidden), out_dim)

    def forward(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """Output for a batch of states and normalised actions (broadcast over leading dims)."""
        obs = obs.expand(*action.shape[:-1], obs.shape[-1])
        return self.net(torch.cat([obs, action], dim=-1))


class MVCNetworks(nn.Module):
    """The five networks of MVC, built from one config.

    - `transition(s, a)` predicts s' - s;
    - `reward(s, a)` predicts r (shape [..., 1]);
    - `termination(s, a)` predicts the logit of P(terminated) (shape [..., 1]);
    - `value(s)` and `value_target(s)` predict V(s) (shape [..., 1]).
    """

    def __init__(self, obs_dim: int, act_dim: int, config: MVCConfig):
        super().__init__()
        self.obs_dim, self.act_dim = obs_dim, act_dim
        self.transition = StateActionNet(obs_dim, act_dim, config.transition_hidden, obs_dim)
        self.reward = StateActionNet(obs_dim, act_dim, config.reward_hidden, 1)
        self.termination = StateActionNet(obs_dim, act_dim, config.termination_hidden, 1)
        self.value = mlp(obs_dim, list(config.value_hidden), 1)
        self.value_target = copy.deepcopy(self.value)
        self.value_target.requires_grad_(False)


@torch.no_grad()
def soft_update(target: nn.Module, source: nn.Module, tau: float) -> None:
    """theta_target <- tau * theta + (1 - tau) * theta_target (paper Eq. 7)."""
    torch._foreach_lerp_(list(target.parameters()), list(source.parameters()), tau)
