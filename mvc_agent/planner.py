"""Action selection of MVC: multi-start Adam on the one-step objective (paper Eq. 4, 8, 10).

    J(s, a) = f_R(s, a) + g(s, a) * gamma * f_V(s + f_T(s, a)) - c * mean(a^2) - lambda * u(s, a),
    g(s, a) = sigmoid((t - sigmoid(f_D(s, a))) / temperature)   (Eq. 10; g = 1 when not gated)

c, the action cost, is 0 in the paper (and by default); a small c breaks the ties of a flat f_V
toward gentle actions. With an ensemble f_T (`model_ensemble`), f_T(s, a) is its members' mean
and u(s, a) their disagreement (`MVCNetworks.disagreement`); lambda, the disagreement cost, is 0
in the paper (and by default).

With a horizon H > 1 (not in the paper; 1 by default) the planner looks H steps ahead through
the learned model: it optimises a sequence a_0 .. a_{H-1} from s_0 = s, s_{t+1} = s_t + f_T(s_t,
a_t), on

    J_H = sum_t gamma^t G_t (f_R(s_t, a_t) - c * mean(a_t^2) - lambda * u(s_t, a_t))
          + gamma^H G_H f_V(s_H),
    G_t = g(s_0, a_0) ... g(s_{t-1}, a_{t-1}),

and acts with a_0. J_1 is J. A sequence is one action vector of H * act_dim numbers, so the
random starts, Adam and the bounds treat it as they treat one action.

`Planner.plan` draws `starts` random actions in [-1, 1] per state, takes k Adam steps of
gradient ascent on J for all of them at once (one batched tensor), clips them to the bounds after
each step, scores the starts once more in fp32, and returns the best one.

Two implementations give the same result:

- `plan_reference`: plain eager PyTorch autograd with `torch.optim.Adam`; short and obviously
  right, it is what the tests and the speed benchmark compare against.
- `Planner`: the fast path used by the agent. It differentiates J by hand, which skips the
  weight gradients autograd would compute; evaluates the state's part of every first layer once
  per decision (only the action part changes across Adam steps); and stacks the (s, a) networks,
  which share their input and, by default, their sizes, so that each of their layers is one
  batched matmul for all of them, forward and backward. With bf16 on, networks at least
  `LOW_PRECISION_MIN_WIDTH` wide take their Adam steps in bfloat16 (AMX on recent Xeons); Adam's
  state stays fp32, the starts are ranked in bf16 and the best `RESCORE` rescored in fp32.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import torch
from torch import nn

from mvc_agent.networks import MVCNetworks, folded_layers


@dataclass
class Gate:
    """Eq. 10's soft termination gate: sigmoid((threshold - sigmoid(logit)) / temperature)."""

    threshold: float = 0.5
    temperature: float = 1.0


def objective(
    nets: MVCNetworks, obs: torch.Tensor, action: torch.Tensor, gamma: float, gate: Gate | None,
    action_cost: float = 0.0, disagreement_cost: float = 0.0,
) -> torch.Tensor:
    """J(s, a) of Eq. 4 / Eq. 10 by plain autograd-friendly forward passes; shape action[..., 0].

    An `action` of H * act_dim numbers is a sequence of H actions, scored by J_H (module
    docstring); H = 1 is Eq. 4 / Eq. 10.
    """
    horizon = action.shape[-1] // nets.act_dim
    total, cost, weight, state = 0.0, 0.0, 1.0, obs
    for t in range(horizon):
        a = action[..., t * nets.act_dim : (t + 1) * nets.act_dim]
        total = total + weight * nets.reward(state, a)[..., 0]
        if action_cost:
            cost = cost + weight * (action_cost * a.square().mean(-1))
        if disagreement_cost:  # the members' predictions once, for their spread and their mean
            changes = nets.member_changes(state, a)
            cost = cost + weight * (disagreement_cost * nets.disagreement_of(changes))
            change = changes.mean(0)
        else:
            change = nets.change(state, a)
        if gate is not None:
            done = torch.sigmoid(nets.termination(state, a)[..., 0])
            weight = weight * torch.sigmoid((gate.threshold - done) / gate.temperature)
        weight = gamma * weight
        state = state + change
    total = total + weight * nets.value(state)[..., 0]
    return total - cost if action_cost or disagreement_cost else total


Generators = torch.Generator | Sequence[torch.Generator] | None
"""Where a plan's random starts come from: one generator for the whole batch of states, or one
per state, so that each state's starts (and so its action) do not depend on the others."""


def random_starts(n: int, starts: int, act_dim: int, generator: Generators) -> torch.Tensor:
    """`starts` uniform actions in [-1, 1] for each of `n` states: shape (n, starts, act_dim).

    `generator` is one generator for all states, or a sequence of `n`, state i's starts drawn
    from the i-th alone.
    """
    if isinstance(generator, Sequence):
        if len(generator) != n:
            raise ValueError(f"{len(generator)} generators for {n} states; give one per state")
        draws = [torch.rand((starts, act_dim), generator=g) for g in generator]
        return torch.stack(draws) * 2.0 - 1.0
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
    generator: Generators = None,
    action_cost: float = 0.0,
    horizon: int = 1,
    disagreement_cost: float = 0.0,
) -> tuple[torch.Tensor, torch.Tensor]:
    """Eager autograd planner: best action (n, act_dim) and its objective (n,) for obs (n, obs_dim).

    With `horizon` H > 1 it optimises sequences of H actions on J_H and returns the first action
    of the best one, with that sequence's J_H.
    """
    obs = obs[:, None, :]
    action = random_starts(obs.shape[0], starts, nets.act_dim * horizon, generator)
    action.requires_grad_(True)
    optimizer = torch.optim.Adam([action], lr=lr, maximize=True)
    for _ in range(k):
        optimizer.zero_grad()
        objective(nets, obs, action, gamma, gate, action_cost, disagreement_cost).sum().backward()
        optimizer.step()
        with torch.no_grad():
            action.clamp_(-1.0, 1.0)
    with torch.no_grad():
        best, value = _best(action.detach(), objective(nets, obs, action, gamma, gate, action_cost,
                                                       disagreement_cost))
    return best[:, : nets.act_dim], value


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


Layer = tuple[torch.Tensor, torch.Tensor, torch.Tensor]
"""One linear layer of a stack: weight (G, out, in), bias (G, 1, out), weight transposed (G, in, out)."""

LOW_PRECISION_MIN_WIDTH = 128
"""A network runs in bf16 when the planner's bf16 is on and its widest hidden layer has at least
this many units; narrower ones gain nothing from AMX and stay fp32."""

RESCORE = 8
"""With bf16 Adam steps, the starts are ranked in bf16 and the best `RESCORE` rescored in fp32."""

CHUNK_ROWS = 800
"""Rows (states x starts) per chunk of a batched plan: 4 states of 200 starts. The bf16 GEMM
(M x 512) @ (512 x 512) ran fastest at M = 800 (about 1 TFLOP/s on AMX, half that at M = 3200),
and at HalfCheetah's sizes, k = 10, 1 thread, 25 states per call took 0.61 of one state's time
per state with 800-row chunks against 0.73 with 2000-row ones (`benchmarks/planner_speed.py
--batch --gemm`, interleaved rounds)."""


def _stack(nets: list[nn.Sequential], bf16: bool) -> list[Layer]:
    """The layers of MLPs of equal sizes, stacked; outputs zero-padded to the widest one."""
    per_net = [folded_layers(net) for net in nets]
    wide = max(w.shape[0] for w, _ in per_net[0][:-1]) >= LOW_PRECISION_MIN_WIDTH
    dtype = torch.bfloat16 if bf16 and wide else torch.float32
    out = []
    for layers in zip(*per_net, strict=True):
        rows = max(w.shape[0] for w, _ in layers)
        w = layers[0][0].new_zeros(len(layers), rows, layers[0][0].shape[1])
        b = layers[0][1].new_zeros(len(layers), 1, rows)
        for g, (weight, bias) in enumerate(layers):
            w[g, : weight.shape[0]] = weight
            b[g, 0, : weight.shape[0]] = bias
        out.append((w.to(dtype), b.to(dtype), w.transpose(1, 2).to(dtype).contiguous()))
    return out


def _relu_(h: torch.Tensor) -> torch.Tensor:
    """ReLU in place. A bf16 tensor goes through its int16 view: the sign bit decides in both, so
    the bits are the same, and the integer kernel is vectorised where the bf16 one is not (about
    4x faster on AVX-512)."""
    if h.dtype == torch.bfloat16:
        h.view(torch.int16).clamp_min_(0)
        return h
    return h.relu_()


def _relu_backward(grad: torch.Tensor, h: torch.Tensor) -> torch.Tensor:
    """`grad` where the ReLU output `h` > 0, else 0: ReLU's own backward kernel, on int16 views
    for bf16 (as in `_relu_`; `h` >= 0, so its int16 order is its bf16 order)."""
    if h.dtype == grad.dtype == torch.bfloat16:
        as_int = torch.ops.aten.threshold_backward(grad.view(torch.int16), h.view(torch.int16), 0)
        return as_int.view(torch.bfloat16)
    return torch.ops.aten.threshold_backward(grad, h, 0)


def _forward(layers: list[Layer], h: torch.Tensor) -> tuple[torch.Tensor, list[torch.Tensor]]:
    """A stack's ReLU layers then its linear output, one `baddbmm` per layer for all networks.

    `h` is (rows, in), shared by the stack's networks, or (G, rows, in). Returns the output
    (G, rows, out) in fp32 and the hidden activations the backward pass masks with.
    """
    hidden = []
    for i, (_, b, w_t) in enumerate(layers):
        h = h.to(w_t.dtype)
        h = torch.baddbmm(b, h.expand(w_t.shape[0], *h.shape[-2:]) if h.dim() == 2 else h, w_t)
        if i < len(layers) - 1:
            hidden.append(_relu_(h))
    return h.float(), hidden


def _backward(layers: list[Layer], hidden: list[torch.Tensor], grad: torch.Tensor) -> torch.Tensor:
    """Gradient w.r.t. a stack's input (G, rows, in) from its output's (G, rows, out); weights get
    none."""
    for (w, _, _), h in zip(reversed(layers[1:]), reversed(hidden), strict=True):
        grad = _relu_backward(torch.bmm(grad.to(w.dtype), w), h)
    return torch.bmm(grad.to(layers[0][0].dtype), layers[0][0]).float()


@dataclass
class _StateActionStack:
    """(s, a) networks of equal layer sizes, stacked, with their first layer split in two: the
    state's part, in fp32, evaluated once per decision by `first`, and the action's part,
    `layers[0]`, whose bias is that result."""

    names: list[str]
    out_dims: list[int]
    w_state_t: torch.Tensor
    b_first: torch.Tensor
    layers: list[Layer]

    def first(self, obs: torch.Tensor) -> torch.Tensor:
        """The state's part of the first layer plus its bias: (G, n, hidden) for obs (n, obs_dim)."""
        return torch.baddbmm(self.b_first, obs.expand(len(self.names), *obs.shape), self.w_state_t)


def _state_action_stacks(nets: MVCNetworks, names: list[str], bf16: bool) -> list:
    """The (s, a) networks `names`, grouped by layer sizes (one group by default), stacked."""
    groups: dict[tuple, list[str]] = {}
    for name in names:
        sizes = tuple(w.shape[0] for w, _ in folded_layers(getattr(nets, name).net)[:-1])
        groups.setdefault(sizes, []).append(name)
    stacks = []
    for group in groups.values():
        seqs = [getattr(nets, name).net for name in group]
        layers = _stack(seqs, bf16)
        folded = [folded_layers(seq) for seq in seqs]
        w_first = torch.stack([f[0][0] for f in folded])
        b_first = torch.stack([f[0][1] for f in folded])
        w_action = w_first[:, :, nets.obs_dim :].to(layers[0][0].dtype)
        layers[0] = (w_action, None, w_action.transpose(1, 2).contiguous())
        stacks.append(_StateActionStack(
            group, [f[-1][0].shape[0] for f in folded],
            w_first[:, :, : nets.obs_dim].transpose(1, 2).contiguous(), b_first[:, None, :], layers,
        ))
    return stacks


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
        action_cost: float = 0.0,
        horizon: int = 1,
        disagreement_cost: float = 0.0,
    ):
        if horizon < 1:
            raise ValueError(f"the planner's horizon must be a whole number >= 1, got {horizon!r}")
        self.nets, self.starts, self.lr, self.bf16 = nets, starts, lr, bf16
        self.betas, self.eps, self.action_cost, self.horizon = betas, eps, action_cost, horizon
        if disagreement_cost and len(nets.transition_names) < 2:
            raise ValueError("a disagreement cost needs an ensemble f_T (model_ensemble >= 2); "
                             "these networks have one transition network")
        self.disagreement_cost = disagreement_cost
        self._keys: dict[tuple, tuple] = {}
        self._caches: dict[tuple, object] = {}

    def _weights(self, bf16: bool, gated: bool) -> tuple[list[_StateActionStack], list[Layer]]:
        """Stacked (and, with `bf16`, cast) weights, each network group cached until its
        parameters change: the value network changes at every env step, the (s, a) networks
        only every `model_train_every` steps, so the two groups are prepared apart."""
        names = [*self.nets.transition_names, "reward"] + (["termination"] if gated else [])
        sa = self._cached(("sa", bf16, gated), [getattr(self.nets, n) for n in names],
                          lambda: _state_action_stacks(self.nets, names, bf16))
        value = self._cached(("value", bf16), [self.nets.value],
                             lambda: _stack([self.nets.value], bf16))
        return sa, value

    def _cached(self, group: tuple, modules: list[nn.Module], build: Callable):
        # Buffers too: the normalisation's `Affine` maps are part of each network's function.
        params = [p for m in modules for p in (*m.parameters(), *m.buffers())]
        key = (*(p._version for p in params), *(id(p) for p in params))
        if self._keys.get(group) != key:
            self._caches[group], self._keys[group] = build(), key
        return self._caches[group]

    def _evaluate(
        self, stacks: list[_StateActionStack], value_layers: list[Layer],
        firsts: list[torch.Tensor], obs: torch.Tensor, action: torch.Tensor, gamma: float,
        gate: Gate | None, need_grad: bool,
    ) -> tuple[torch.Tensor, torch.Tensor | None]:
        """Objective (rows,) and, if asked, its gradient w.r.t. the actions (rows, act_dim).

        `obs` (rows or 1, obs_dim) and each stack's `first` (G, rows or 1, hidden) belong to
        `action` (rows, act_dim) row by row, or are shared by all rows.
        """
        outs, hiddens = {}, []
        for stack, first in zip(stacks, firsts, strict=True):
            w_action, _, w_action_t = stack.layers[0]
            out, hidden = _forward([(w_action, first, w_action_t), *stack.layers[1:]], action)
            hiddens.append(hidden)
            for g, (name, dim) in enumerate(zip(stack.names, stack.out_dims, strict=True)):
                outs[name] = out[g, :, :dim]
        reward = outs["reward"][:, 0]
        members = self.nets.transition_names
        if len(members) == 1:
            change = outs["transition"]
        else:
            preds = torch.stack([outs[name] for name in members])
            change = preds.mean(0)
        if self.disagreement_cost:
            scale = self.nets.change_scale()
            spread = (preds - change) / scale  # (E, rows, obs_dim)
        value, value_hidden = _forward(value_layers, obs + change)
        value = value[0, :, 0]
        if gate is None:
            g = None
            total = reward + gamma * value
        else:
            done = torch.sigmoid(outs["termination"][:, 0])
            g = torch.sigmoid((gate.threshold - done) / gate.temperature)
            total = reward + g * gamma * value
        if self.action_cost:
            total = total - self.action_cost * action.square().mean(-1)
        if self.disagreement_cost:
            total = total - self.disagreement_cost * spread.square().mean((0, 2))
        if not need_grad:
            return total, None
        grad_next = _backward(value_layers, value_hidden, torch.ones_like(value)[None, :, None])[0]
        grad_change = grad_next * (gamma if g is None else gamma * g[:, None])
        upstream = {"reward": torch.ones_like(reward)[:, None]}
        if len(members) == 1:
            upstream["transition"] = grad_change
        else:
            # Each member moves the mean by 1 / E of its change, and u by 2 / (E * D) of its
            # deviation from the mean over the scale squared (the mean's own share cancels).
            for name in members:
                upstream[name] = grad_change / len(members)
            if self.disagreement_cost:
                pull = 2.0 * self.disagreement_cost / (len(members) * len(scale))
                for name, dev in zip(members, spread, strict=True):
                    upstream[name] = upstream[name] - pull * dev / scale
        if g is not None:
            dg = -g * (1 - g) / gate.temperature * done * (1 - done)
            upstream["termination"] = (gamma * value * dg)[:, None]
        grad_action = 0.0
        for stack, hidden in zip(stacks, hiddens, strict=True):
            up = action.new_zeros(len(stack.names), action.shape[0], stack.layers[-1][0].shape[1])
            for i, name in enumerate(stack.names):
                up[i, :, : stack.out_dims[i]] = upstream[name]
            grad_action = grad_action + _backward(stack.layers, hidden, up).sum(0)
        if self.action_cost:
            grad_action = grad_action - (2.0 * self.action_cost / action.shape[-1]) * action
        return total, grad_action

    @torch.no_grad()
    def plan(
        self,
        obs: torch.Tensor,
        k: int,
        gamma: float,
        gate: Gate | None = None,
        generator: Generators = None,
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Best normalised action (n, act_dim) and its fp32 objective (n,) for obs (n, obs_dim).

        The random starts of all states are drawn first (`random_starts`); the states are then
        planned in chunks of `CHUNK_ROWS` rows (starts x states), the size where a CPU's GEMMs
        are fastest: beyond it the activations leave the cache and the time per state grows.
        """
        obs = obs.float()
        if self.horizon > 1:
            return self._plan_sequences(obs, k, gamma, gate, generator)
        action = random_starts(obs.shape[0], self.starts, self.nets.act_dim, generator)
        action = action.to(obs.device)
        per_chunk = max(1, CHUNK_ROWS // self.starts)
        chunks = [self._plan_chunk(obs[i : i + per_chunk], action[i : i + per_chunk], k, gamma, gate)
                  for i in range(0, obs.shape[0], per_chunk)]
        if len(chunks) == 1:
            return chunks[0]
        return torch.cat([a for a, _ in chunks]), torch.cat([v for _, v in chunks])

    def _plan_sequences(
        self, obs: torch.Tensor, k: int, gamma: float, gate: Gate | None, generator: Generators
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """`plan` with a horizon H > 1: Adam on sequences of H actions, J_H and its gradient by
        autograd (fp32; the fast path's fused one-step layers do not chain through f_T). Returns
        the first action of each state's best sequence and that sequence's J_H."""
        act_dim = self.nets.act_dim
        action = random_starts(obs.shape[0], self.starts, act_dim * self.horizon, generator)
        obs = obs[:, None, :]

        def value_and_grad(a: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
            with torch.enable_grad():
                a = a.detach().requires_grad_(True)
                total = objective(self.nets, obs, a, gamma, gate, self.action_cost,
                                  self.disagreement_cost)
                (grad,) = torch.autograd.grad(total.sum(), a)
            return total.detach(), grad

        action = adam_ascent(value_and_grad, action.to(obs.device), k, self.lr, self.betas,
                             self.eps)
        best, value = _best(action, objective(self.nets, obs, action, gamma, gate,
                                              self.action_cost, self.disagreement_cost))
        return best[:, :act_dim], value

    def _plan_chunk(
        self, obs: torch.Tensor, action: torch.Tensor, k: int, gamma: float, gate: Gate | None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """`plan` for states obs (n, obs_dim) from their random starts action (n, starts, act_dim)."""
        n, starts = action.shape[:2]
        # With k = 0 there are no Adam steps, so no bf16 copies of the weights are needed.
        low = self.bf16 and k > 0
        weights32 = self._weights(False, gate is not None)
        # The state's part of the first layers does not change across Adam steps.
        firsts = [stack.first(obs) for stack in weights32[0]]

        def rows(per: int, stacks: list[_StateActionStack]) -> tuple:
            """`obs` and `firsts` for `per` actions of each state, flattened state-major, with
            the firsts in the dtype of `stacks`; shared by all rows for a single state."""
            per = 1 if n == 1 else per
            return obs.repeat_interleave(per, 0), [
                f.to(stack.layers[0][0].dtype).repeat_interleave(per, 1)
                for f, stack in zip(firsts, stacks, strict=True)]

        action = action.reshape(n * starts, -1)
        weights = self._weights(True, gate is not None) if low else weights32

        if k > 0:
            obs_rows, first_rows = rows(starts, weights[0])

            def value_and_grad(a: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
                return self._evaluate(*weights, first_rows, obs_rows, a, gamma, gate, True)

            action = adam_ascent(value_and_grad, action, k, self.lr, self.betas, self.eps)
            if low and starts > RESCORE:
                ranked, _ = self._evaluate(*weights, first_rows, obs_rows, action, gamma, gate,
                                           need_grad=False)
                best = ranked.reshape(n, starts).topk(RESCORE, dim=1).indices
                action = action.reshape(n, starts, -1).gather(
                    1, best[..., None].expand(-1, -1, action.shape[-1])).reshape(n * RESCORE, -1)
                starts = RESCORE
        obs_rows, first_rows = rows(starts, weights32[0])
        total, _ = self._evaluate(*weights32, first_rows, obs_rows, action, gamma, gate, False)
        return _best(action.reshape(n, starts, -1), total.reshape(n, starts))
