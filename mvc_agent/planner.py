"""Action selection of MVC: multi-start Adam on the one-step objective (paper Eq. 4, 8, 10).

    J(s, a) = f_R(s, a) + g(s, a) * gamma * f_V(s + f_T(s, a)),
    g(s, a) = sigmoid((t - sigmoid(f_D(s, a))) / temperature)   (Eq. 10; g = 1 when not gated)

`Planner.plan` draws `starts` random actions in [-1, 1] per state, takes k Adam steps of
gradient ascent on J for all of them at once (one batched tensor), clips them to the bounds after
each step, scores every start once more in fp32, and returns the best one.

Two implementations give the same result:

- `plan_reference`: plain eager PyTorch autograd with `torch.optim.Adam`; short and obviously
  right, it is what the tests and the speed benchmark compare against.
- `Planner`: the fast path used by the agent. It differentiates J by hand, which skips the
  weight gradients autograd would compute; evaluates the state's part of every first layer once
  per decision (only the action part changes across Adam steps); runs the first layers of the
  (s, a) networks, which share their input, as one matmul; and optionally runs the Adam steps
  in bfloat16 (AMX on recent Xeons), keeping Adam's state and the final scoring in fp32.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import torch
from torch import nn

from mvc_agent.networks import MVCNetworks, linear_layers

LOW_PRECISION_MIN_WIDTH = 128
"""Layers whose both sizes are at least this run in bf16 when the planner's bf16 is on."""


@dataclass
class Gate:
    """Eq. 10's soft termination gate: sigmoid((threshold - sigmoid(logit)) / temperature)."""

    threshold: float = 0.5
    temperature: float = 1.0


def objective(
    nets: MVCNetworks, obs: torch.Tensor, action: torch.Tensor, gamma: float, gate: Gate | None
) -> torch.Tensor:
    """J(s, a) of Eq. 4 / Eq. 10 by plain autograd-friendly forward passes; shape action[..., 0]."""
    reward = nets.reward(obs, action)[..., 0]
    next_obs = obs + nets.transition(obs, action)
    value = nets.value(next_obs)[..., 0]
    if gate is None:
        return reward + gamma * value
    done = torch.sigmoid(nets.termination(obs, action)[..., 0])
    return reward + torch.sigmoid((gate.threshold - done) / gate.temperature) * gamma * value


def random_starts(
    n: int, starts: int, act_dim: int, generator: torch.Generator | None
) -> torch.Tensor:
    """`starts` uniform actions in [-1, 1] for each of `n` states: shape (n, starts, act_dim)."""
    return torch.rand((n, starts, act_dim), generator=generator) * 2.0 - 1.0


def _best(action: torch.Tensor, value: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    index = value.argmax(dim=1)
    rows = torch.arange(action.shape[0], device=action.device)
    return action[rows, index], value[rows, index]


def plan_reference(
    nets: MVCNetworks,
    obs: torch.Tensor,
    k: int,
    gamma: float,
    gate: Gate | None = None,
    starts: int = 200,
    lr: float = 0.1,
    generator: torch.Generator | None = None,
) -> tuple[torch.Tensor, torch.Tensor]:
    """Eager autograd planner: best action (n, act_dim) and its objective (n,) for obs (n, obs_dim)."""
    obs = obs[:, None, :]
    action = random_starts(obs.shape[0], starts, nets.act_dim, generator).requires_grad_(True)
    optimizer = torch.optim.Adam([action], lr=lr, maximize=True)
    for _ in range(k):
        optimizer.zero_grad()
        objective(nets, obs, action, gamma, gate).sum().backward()
        optimizer.step()
        with torch.no_grad():
            action.clamp_(-1.0, 1.0)
    with torch.no_grad():
        return _best(action.detach(), objective(nets, obs, action, gamma, gate))


def adam_ascent(
    value_and_grad: Callable[[torch.Tensor], tuple[torch.Tensor, torch.Tensor]],
    action: torch.Tensor,
    k: int,
    lr: float = 0.1,
    betas: tuple[float, float] = (0.9, 0.999),
    eps: float = 1e-8,
) -> torch.Tensor:
    """k steps of Adam gradient ascent on every start at once, clipped to [-1, 1] after each.

    `value_and_grad(action)` returns the objective and its gradient for the whole batch of
    starts; it is called exactly once per step. The update is `torch.optim.Adam`'s.
    """
    action = action.clone()
    m, v = torch.zeros_like(action), torch.zeros_like(action)
    beta1, beta2 = betas
    for step in range(1, k + 1):
        _, grad = value_and_grad(action)
        m.mul_(beta1).add_(grad, alpha=1 - beta1)
        v.mul_(beta2).addcmul_(grad, grad, value=1 - beta2)
        denom = (v / (1 - beta2**step)).sqrt_().add_(eps)
        action.addcdiv_(m, denom, value=lr / (1 - beta1**step)).clamp_(-1.0, 1.0)
    return action


@dataclass
class _SplitNet:
    """An (s, a) MLP with its first layer split into a state part and an action part."""

    w_state: torch.Tensor
    b_first: torch.Tensor
    w_action: torch.Tensor
    rest: list[tuple[torch.Tensor, torch.Tensor]]


def _split(net: nn.Sequential, obs_dim: int) -> _SplitNet:
    layers = linear_layers(net)
    w = layers[0].weight.detach()
    return _SplitNet(
        w[:, :obs_dim], layers[0].bias.detach(), w[:, obs_dim:],
        [(m.weight.detach(), m.bias.detach()) for m in layers[1:]],
    )


def _linear(h: torch.Tensor, w_t: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    h = h.to(w_t.dtype)
    return torch.addmm(b, h, w_t) if h.dim() == 2 else h @ w_t + b


def _mlp_forward(
    layers: list[tuple[torch.Tensor, torch.Tensor, torch.Tensor]], h: torch.Tensor
) -> tuple[torch.Tensor, list[torch.Tensor]]:
    """Forward through ReLU layers then a linear output; returns output and hidden activations.

    Each layer is (weight, bias, weight transposed and contiguous): the forward pass reads the
    transposed copy, which bf16 GEMMs run about a third faster on than on a transposed view.
    """
    hidden = []
    for _, b, w_t in layers[:-1]:
        h = torch.relu(_linear(h, w_t, b))
        hidden.append(h)
    _, b, w_t = layers[-1]
    return _linear(h, w_t, b), hidden


def _mlp_backward(
    layers: list[tuple[torch.Tensor, torch.Tensor, torch.Tensor]],
    hidden: list[torch.Tensor],
    grad: torch.Tensor,
    to_input: bool = True,
) -> torch.Tensor:
    """Gradient w.r.t. the input of `layers` given the output gradient (weights get none).

    With `to_input=False`, `hidden[0]` is the activation of a layer outside `layers` and the
    gradient stops at that layer's pre-activation.
    """
    for (w, _, _), h in zip(reversed(layers), reversed(hidden), strict=False):
        # ReLU's own backward kernel: vectorised for bf16, unlike a compare-and-multiply.
        grad = torch.ops.aten.threshold_backward((grad.to(w.dtype) @ w).to(h.dtype), h, 0)
    return grad.to(layers[0][0].dtype) @ layers[0][0] if to_input else grad


def _cast(layers: list[tuple[torch.Tensor, torch.Tensor]], dtype: torch.dtype) -> list:
    """(weight, bias, weight transposed) per layer; only the wide hidden-to-hidden GEMMs, where
    the time goes, take `dtype`: the thin input and output layers stay fp32 and keep the gradient
    accurate."""
    out = []
    for w, b in layers:
        d = dtype if min(w.shape) >= LOW_PRECISION_MIN_WIDTH else torch.float32
        out.append((w.to(d), b.to(d), w.t().to(d).contiguous()))
    return out


def _fp32_and_low(layers: list[tuple[torch.Tensor, torch.Tensor]], dtype: torch.dtype) -> tuple:
    """`_cast` to fp32 and to `dtype`; the fp32 list serves for both when `dtype` is fp32."""
    fp32 = _cast(layers, torch.float32)
    return fp32, fp32 if dtype == torch.float32 else _cast(layers, dtype)


class Planner:
    """Fast multi-start Adam planner on an `MVCNetworks` (see the module docstring).

    The networks' weights are read afresh whenever an optimiser has changed them, so one planner
    serves a whole training run.
    """

    def __init__(
        self,
        nets: MVCNetworks,
        starts: int = 200,
        lr: float = 0.1,
        bf16: bool = True,
        betas: tuple[float, float] = (0.9, 0.999),
        eps: float = 1e-8,
    ):
        self.nets, self.starts, self.lr, self.bf16 = nets, starts, lr, bf16
        self.betas, self.eps = betas, eps
        self._keys: dict[str, tuple] = {}
        self._caches: dict[str, dict] = {}

    def _weights(self, dtype: torch.dtype, gated: bool) -> dict:
        """Split and cast weights, each network group cached until its parameters change.

        The value network changes at every env step, the (s, a) networks only every
        `model_train_every` steps, so the two groups are prepared and cached apart.
        """
        names = ["transition", "reward"] + (["termination"] if gated else [])
        sa = self._cached("sa", [getattr(self.nets, n) for n in names], (dtype, gated),
                          lambda: self._prepare_sa(names, dtype))
        value = self._cached("value", [self.nets.value], (dtype,), lambda: self._prepare_value(dtype))
        return {**sa, **value}

    def _cached(self, group: str, modules: list[nn.Module], extra: tuple, build: Callable) -> dict:
        params = [p for m in modules for p in m.parameters()]
        key = (*extra, *(p._version for p in params), *(id(p) for p in params))
        if self._keys.get(group) != key:
            self._caches[group], self._keys[group] = build(), key
        return self._caches[group]

    def _prepare_sa(self, names: list[str], dtype: torch.dtype) -> dict:
        split = [_split(getattr(self.nets, name).net, self.nets.obs_dim) for name in names]
        rest = [_fp32_and_low(s.rest, dtype) for s in split]
        w_action = torch.cat([s.w_action for s in split])
        return {
            "sizes": [s.b_first.shape[0] for s in split],
            "w_state": torch.cat([s.w_state for s in split]),
            "b_first": torch.cat([s.b_first for s in split]),
            "w_action": w_action,
            "w_action_t": w_action.t().contiguous(),
            "rest32": [fp32 for fp32, _ in rest],
            "rest": [low for _, low in rest],
        }

    def _prepare_value(self, dtype: torch.dtype) -> dict:
        value = [(m.weight.detach(), m.bias.detach()) for m in linear_layers(self.nets.value)]
        value32, value_low = _fp32_and_low(value, dtype)
        return {"value32": value32, "value": value_low}

    @staticmethod
    def _evaluate(
        w: dict, first: torch.Tensor, obs: torch.Tensor, action: torch.Tensor, gamma: float,
        gate: Gate | None, low: bool, need_grad: bool,
    ) -> tuple[torch.Tensor, torch.Tensor | None]:
        """Objective (n, S) and, if asked, its gradient w.r.t. the actions (n, S, act_dim)."""
        rest = w["rest"] if low else w["rest32"]
        value_layers = w["value"] if low else w["value32"]
        w_action = w["w_action"]
        if action.dim() == 2:
            pre = torch.addmm(first, action, w["w_action_t"])
        else:
            pre = first + action @ w["w_action_t"]
        chunks = pre.split(w["sizes"], dim=-1)
        outs, hiddens = [], []
        for chunk, layers in zip(chunks, rest, strict=True):
            # Cast once to the next layer's dtype, then ReLU in place: the backward pass masks
            # with this tensor, and ReLU has the same zeros in either dtype.
            h = chunk.to(layers[0][0].dtype).relu_()
            out, hidden = _mlp_forward(layers, h)
            outs.append(out)
            hiddens.append([h, *hidden])
        delta, reward = outs[0], outs[1][..., 0]
        value, value_hidden = _mlp_forward(value_layers, obs + delta.float())
        value = value[..., 0]
        if gate is None:
            g = None
            total = reward + gamma * value
        else:
            done = torch.sigmoid(outs[2][..., 0])
            g = torch.sigmoid((gate.threshold - done) / gate.temperature)
            total = reward + g * gamma * value
        if not need_grad:
            return total.float(), None
        grad_next = _mlp_backward(value_layers, value_hidden, torch.ones_like(value)[..., None])
        scale = gamma if g is None else gamma * g[..., None]
        upstream = [grad_next * scale, torch.ones_like(reward)[..., None]]
        if g is not None:
            dg = -g * (1 - g) / gate.temperature * done * (1 - done)
            upstream.append((gamma * value * dg)[..., None])
        grads = [
            _mlp_backward(layers, hidden, up, to_input=False)
            for up, layers, hidden in zip(upstream, rest, hiddens, strict=True)
        ]
        grad_action = torch.cat(grads, dim=-1).float() @ w_action
        return total.float(), grad_action

    @torch.no_grad()
    def plan(
        self,
        obs: torch.Tensor,
        k: int,
        gamma: float,
        gate: Gate | None = None,
        generator: torch.Generator | None = None,
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Best normalised action (n, act_dim) and its fp32 objective (n,) for obs (n, obs_dim)."""
        # With k = 0 there are no Adam steps, so no bf16 copies of the weights are needed.
        low = self.bf16 and k > 0
        w = self._weights(torch.bfloat16 if low else torch.float32, gate is not None)
        obs = obs.float()[:, None, :]
        # The state's part of the first layers does not change across Adam steps.
        first = obs @ w["w_state"].t() + w["b_first"]
        action = random_starts(obs.shape[0], self.starts, self.nets.act_dim, generator)
        action = action.to(obs.device)
        if obs.shape[0] == 1:
            # 2-D operands take the fastest GEMM path; the batch of one state is restored below.
            obs, first, action = obs[0], first[0], action[0]
        def value_and_grad(a: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
            return self._evaluate(w, first, obs, a, gamma, gate, low, need_grad=True)

        action = adam_ascent(value_and_grad, action, k, self.lr, self.betas, self.eps)
        total, _ = self._evaluate(w, first, obs, action, gamma, gate, False, need_grad=False)
        if action.dim() == 2:
            action, total = action[None], total[None]
        return _best(action, total)
