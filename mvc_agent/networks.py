"""The networks of MVC (paper Appendix C): transition, reward, termination, value and target value.

All are ReLU MLPs with Xavier-uniform weights and zero biases. The (s, a) networks read the
concatenation [s, a] with the action normalised to [-1, 1]; the planner relies on that column
order to split their first layer into a state part and an action part.

With `normalise` on, each MLP also holds fixed `Affine` maps (buffers, not parameters): its
input is standardised by the running mean and std of the states seen, and the transition's and
reward's outputs are de-standardised by those of their targets, so every state dimension and
every predicted change weighs alike whatever its units. `folded_layers` folds these maps into the
first and last linear layers, which is how the planner reads every network.
"""

from __future__ import annotations

import copy

import torch
import torch.nn.functional as F
from torch import nn

from mvc_agent.config import MVCConfig


class Affine(nn.Module):
    """y = x * scale + shift per element, with fixed buffers: a normalisation, not a layer."""

    def __init__(self, dim: int):
        super().__init__()
        self.register_buffer("scale", torch.ones(dim))
        self.register_buffer("shift", torch.zeros(dim))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """The affine map of `x` (broadcast over leading dims)."""
        return torch.addcmul(self.shift, x, self.scale)

    @torch.no_grad()
    def standardise(self, mean: torch.Tensor, std: torch.Tensor, start: int = 0) -> None:
        """Map elements `start:` to (x - mean) / std; the others stay as they are."""
        end = start + len(mean)
        self.scale[start:end], self.shift[start:end] = 1.0 / std, -mean / std

    @torch.no_grad()
    def destandardise(self, mean: torch.Tensor, std: torch.Tensor) -> None:
        """Map x to x * std + mean (a standardised prediction back to its units)."""
        self.scale.copy_(std)
        self.shift.copy_(mean)


def mlp(in_dim: int, hidden: list[int], out_dim: int, normalise_in: bool = False,
        normalise_out: bool = False) -> nn.Sequential:
    """A ReLU MLP `in_dim -> hidden... -> out_dim` with Xavier-uniform weights, zero biases,
    and an `Affine` on its input and/or output if asked (identity until set)."""
    layers: list[nn.Module] = []
    sizes = [in_dim, *hidden]
    for fan_in, fan_out in zip(sizes[:-1], sizes[1:], strict=True):
        layers += [nn.Linear(fan_in, fan_out), nn.ReLU()]
    layers.append(nn.Linear(sizes[-1], out_dim))
    for layer in layers:
        if isinstance(layer, nn.Linear):
            nn.init.xavier_uniform_(layer.weight)
            nn.init.zeros_(layer.bias)
    if normalise_in:
        layers.insert(0, Affine(in_dim))
    if normalise_out:
        layers.append(Affine(out_dim))
    return nn.Sequential(*layers)


def linear_layers(net: nn.Sequential) -> list[nn.Linear]:
    """The Linear layers of an `mlp`, input first."""
    return [m for m in net if isinstance(m, nn.Linear)]


def affine_ends(net: nn.Sequential) -> tuple[Affine | None, Affine | None]:
    """The input and output `Affine` of an `mlp` (None where it has none)."""
    first, last = net[0], net[-1]
    return (first if isinstance(first, Affine) else None,
            last if isinstance(last, Affine) else None)


@torch.no_grad()
def folded_layers(net: nn.Sequential) -> list[tuple[torch.Tensor, torch.Tensor]]:
    """(weight, bias) of each linear layer of an `mlp`, input first, with its `Affine` ends
    folded into the first and last layers: the same function as `net`, in linear layers only."""
    pairs = [(m.weight.detach(), m.bias.detach()) for m in linear_layers(net)]
    into, out = affine_ends(net)
    if into is not None:
        w, b = pairs[0]
        pairs[0] = (w * into.scale, b + w @ into.shift)
    if out is not None:
        w, b = pairs[-1]
        pairs[-1] = (out.scale[:, None] * w, out.scale * b + out.shift)
    return pairs


class StateActionNet(nn.Module):
    """An MLP of (s, a): the transition, reward and termination networks share this form."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: list[int], out_dim: int,
                 normalise_in: bool = False, normalise_out: bool = False):
        super().__init__()
        self.obs_dim, self.act_dim = obs_dim, act_dim
        self.net = mlp(obs_dim + act_dim, list(hidden), out_dim, normalise_in, normalise_out)

    def forward(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """Output for a batch of states and normalised actions (broadcast over leading dims)."""
        obs = obs.expand(*action.shape[:-1], obs.shape[-1])
        return self.net(torch.cat([obs, action], dim=-1))

    def regression_loss(self, obs: torch.Tensor, action: torch.Tensor, target: torch.Tensor):
        """Mean squared error against `target`, in standardised units where the output is
        de-standardised (each output dimension then weighs alike)."""
        _, out = affine_ends(self.net)
        if out is None:
            return F.mse_loss(self(obs, action), target)
        return ((self(obs, action) - target) / out.scale).square().mean()


VALUE_NETS = ("value", "value_target")


class MVCNetworks(nn.Module):
    """The networks of MVC, built from one config: five, or more with an ensemble f_T.

    - `transition(s, a)` predicts s' - s (the first member of an ensemble: read the model's
      prediction with `change`);
    - `reward(s, a)` predicts r (shape [..., 1]);
    - `termination(s, a)` predicts the logit of P(terminated) (shape [..., 1]);
    - `value(s)` and `value_target(s)` predict V(s) (shape [..., 1]).

    With `model_ensemble` E > 1, f_T is an ensemble: `transition` and E - 1 more members
    `transition_1` ... `transition_{E-1}` of the same form, each from its own initial weights
    (drawn after the five networks', so E = 1 draws the same weights as ever). `change(s, a)`, the
    model's s' - s wherever the agent reads it, is their mean, and `disagreement(s, a)` their
    spread, which the planner may be told to avoid (`disagreement_cost`).
    """

    def __init__(self, obs_dim: int, act_dim: int, config: MVCConfig):
        super().__init__()
        self.obs_dim, self.act_dim = obs_dim, act_dim
        norm = config.normalise
        self.transition = StateActionNet(obs_dim, act_dim, config.transition_hidden, obs_dim, norm, norm)
        self.reward = StateActionNet(obs_dim, act_dim, config.reward_hidden, 1, norm, norm)
        self.termination = StateActionNet(obs_dim, act_dim, config.termination_hidden, 1, norm)
        self.value = mlp(obs_dim, list(config.value_hidden), 1, norm)
        self.value_target = copy.deepcopy(self.value)
        self.value_target.requires_grad_(False)
        for e in range(1, config.model_ensemble):
            self.add_module(f"transition_{e}", StateActionNet(
                obs_dim, act_dim, config.transition_hidden, obs_dim, norm, norm))
        self.transition_names = ("transition",
                                 *(f"transition_{e}" for e in range(1, config.model_ensemble)))
        """The names of f_T's members (one unless `model_ensemble` > 1)."""
        self.model_nets = (*self.transition_names, "reward", "termination")
        """The names of the (s, a) networks: the model."""

    @property
    def transition_members(self) -> list[StateActionNet]:
        """f_T's members, `transition` first."""
        return [getattr(self, name) for name in self.transition_names]

    def member_changes(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """Each member's s' - s, stacked: shape (E, ..., obs_dim)."""
        return torch.stack([m(obs, action) for m in self.transition_members])

    def change(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """The model's s' - s: f_T, or the mean of its members' predictions."""
        if len(self.transition_names) == 1:
            return self.transition(obs, action)
        return self.member_changes(obs, action).mean(0)

    def transition_loss(self, obs: torch.Tensor, action: torch.Tensor, target: torch.Tensor):
        """f_T's regression loss against the true changes `target`: every member's on the same
        batch, their mean for an ensemble."""
        losses = [m.regression_loss(obs, action, target) for m in self.transition_members]
        return losses[0] if len(losses) == 1 else torch.stack(losses).mean()

    def change_scale(self) -> torch.Tensor:
        """Per state dimension, the unit `disagreement` measures the change in: the std of the
        true changes seen with `normalise` on, else 1."""
        _, out = affine_ends(self.transition.net)
        if out is not None:
            return out.scale
        return torch.ones(self.obs_dim, device=linear_layers(self.transition.net)[0].weight.device)

    def disagreement(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """u(s, a): the variance of f_T's members' predictions of s' - s about their mean, each
        dimension in units of `change_scale`, averaged over the dimensions (shape action[..., 0];
        0 with one member). Where the members were trained on data they agree; away from it their
        different initial weights leave them apart. A dimension whose change never varies (std at
        `normalisation.MIN_STD`, as Reacher's target) counts like the others, in units of that
        floor."""
        return self.disagreement_of(self.member_changes(obs, action))

    def disagreement_of(self, changes: torch.Tensor) -> torch.Tensor:
        """`disagreement` of the members' predictions `changes` (`member_changes`)."""
        return (changes / self.change_scale()).var(0, correction=0).mean(-1)

    @torch.no_grad()
    def set_normalisation(self, obs: tuple, delta: tuple, reward: tuple,
                          nets: tuple[str, ...] | None = None) -> None:
        """Standardise inputs by the (mean, std) of states `obs`; de-standardise the transition's
        and reward's outputs by those of `delta` (s' - s) and `reward`. Needs `normalise`.
        `nets` names the networks to set (`model_nets`, `VALUE_NETS`; default: all of them)."""
        for name in nets or self.model_nets + VALUE_NETS:
            net = getattr(self, name)
            ends = affine_ends(getattr(net, "net", net))
            ends[0].standardise(*obs)
            if name in self.transition_names:
                ends[1].destandardise(*delta)
            elif name == "reward":
                ends[1].destandardise(*reward)


@torch.no_grad()
def soft_update(target: nn.Module, source: nn.Module, tau: float) -> None:
    """theta_target <- tau * theta + (1 - tau) * theta_target (paper Eq. 7)."""
    torch._foreach_lerp_(list(target.parameters()), list(source.parameters()), tau)
