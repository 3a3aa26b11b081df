"""The MVC agent of Algorithm 1: act with the planner, learn the value and the model.

`MVCAgent` holds the algorithm's state (networks, optimisers, replay buffer, noise, random
generator, counters) and one env step's worth of Algorithm 1:

    action = agent.act(obs, explore=True)                  # line 4: Eq. 4 + OU noise
    obs2, r, terminated, truncated, _ = env.step(action)    # line 5
    agent.observe(obs, action, r, obs2, terminated)          # lines 5-8: store, learn, soft update

It knows nothing about envs beyond their Box spaces; the loop lives in `mvc_agent.loop`.
Actions are handled internally in [-1, 1] and mapped affinely onto the env's bounds.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import fields

import numpy as np
import torch
import torch.nn.functional as F
from gymnasium import spaces
from torch.autograd.graph import increment_version

from mvc_agent.config import MVCConfig, resolve_bf16
from mvc_agent.networks import VALUE_NETS, MVCNetworks, soft_update
from mvc_agent.noise import OrnsteinUhlenbeckNoise
from mvc_agent.normalisation import RunningMoments
from mvc_agent.planner import Gate, Planner
from mvc_agent.replay import ReplayBuffer

PHASES = ("train", "transfer")
RETUNABLE = ("transfer_k", "planner_starts", "planner_lr", "planner_action_cost", "planner_horizon",
             "planner_bf16", "value_td", "value_batch_size", "cvi_actions", "value_expectile",
             "value_n_step", "termination_cost", "value_updates_per_step", "tau", "n_envs",
             "model_train_every", "model_updates", "disagreement_cost")
"""Config fields a trained agent can take new values of (`MVCAgent.reconfigure`): the planner's
settings and the value's and the models' update schedules. The others fix network shapes,
optimisers, buffer or noise."""


def expectile_loss(prediction: torch.Tensor, target: torch.Tensor, expectile: float) -> torch.Tensor:
    """Mean of 2 * |expectile - 1(u < 0)| * u^2 over u = target - prediction: the mean squared
    error at 0.5 (computed as `F.mse_loss`, to the bit), an upper expectile above it."""
    if expectile == 0.5:
        return F.mse_loss(prediction, target)
    u = target - prediction
    weight = torch.where(u > 0, 2.0 * expectile, 2.0 * (1.0 - expectile))
    return (weight * u.square()).mean()


def resolve_device(device: str) -> torch.device:
    """'auto' -> CUDA when available else CPU; 'cpu'; 'cuda' (ValueError if unavailable)."""
    if device == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    if device == "cuda" and not torch.cuda.is_available():
        raise ValueError("--device cuda was asked for but CUDA is not available here")
    if device not in ("cpu", "cuda"):
        raise ValueError(f"unknown device {device!r}; use auto, cpu or cuda")
    return torch.device(device)


def check_box(space: spaces.Space, what: str) -> spaces.Box:
    """The space as a 1-D Box with finite bounds where needed; ValueError otherwise."""
    if not isinstance(space, spaces.Box) or len(space.shape) != 1:
        raise ValueError(f"MVC needs a 1-D Box {what} space, got {space}")
    if what == "action" and not (np.isfinite(space.low).all() and np.isfinite(space.high).all()):
        raise ValueError(f"MVC needs finite action bounds, got {space}")
    return space


class MVCAgent:
    """Networks, optimisers, replay buffer, OU noise and counters of one MVC run."""

    def __init__(
        self,
        observation_space: spaces.Box,
        action_space: spaces.Box,
        config: MVCConfig | None = None,
        seed: int = 0,
        device: str = "cpu",
    ):
        self.config = config = (config or MVCConfig()).validate()
        self.observation_space = check_box(observation_space, "observation")
        self.action_space = check_box(action_space, "action")
        self.obs_dim, self.act_dim = observation_space.shape[0], action_space.shape[0]
        self.device = resolve_device(device)
        self.seed = seed
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(seed)
            self.nets = MVCNetworks(self.obs_dim, self.act_dim, config).to(self.device)
        # The multi-tensor (foreach) Adam: one kernel per step for all of a network's tensors,
        # where the default on CPU loops over them, a few small ops each; or the fused one.
        kind = {"fused": True} if config.adam_fused else {"foreach": True}

        def adam(params, lr):
            return torch.optim.Adam(params, lr=lr, **kind)

        self.optimizers = {
            "transition": adam([p for m in self.nets.transition_members for p in m.parameters()],
                               lr=config.model_lr),
            "reward": adam(self.nets.reward.parameters(), lr=config.model_lr),
            "termination": adam(self.nets.termination.parameters(), lr=config.model_lr),
            "value": adam(self.nets.value.parameters(), lr=config.value_lr),
        }
        self.replay = ReplayBuffer(self.obs_dim, self.act_dim, config.buffer_size)
        self.moments = ({"obs": RunningMoments(self.obs_dim), "delta": RunningMoments(self.obs_dim),
                         "reward": RunningMoments(1)} if config.normalise else {})
        self.noises = [self._new_noise() for _ in range(config.n_envs)]
        """One OU process per env stepped side by side (`config.n_envs`)."""
        self.planner = self._new_planner(config)
        # One CPU generator drives every random choice, so a checkpoint captures it exactly.
        self.generator = torch.Generator().manual_seed(seed)
        self.phase = "train"
        self.steps = 0
        """Env steps observed in the current phase (drives k, model training and the noise)."""
        self.total_steps = 0
        """Env steps observed over the agent's whole life, source and transfers."""
        self.terminations_seen = 0
        """True terminations observed over the agent's whole life. Eq. 10's gate under
        `termination: auto` depends on it, not on the replay buffer, so a transferred agent keeps
        planning with the gate its source policy was trained with."""
        self._update_threads = 1
        self._executor: ThreadPoolExecutor | None = None
        self._low = torch.as_tensor(action_space.low, dtype=torch.float32)
        self._high = torch.as_tensor(action_space.high, dtype=torch.float32)

    @property
    def update_threads(self) -> int:
        """1: the updates of an env step run in order; 2: the value's and the models' run side
        by side on two threads, giving the same numbers to the bit (a run setting, not saved)."""
        return self._update_threads

    @update_threads.setter
    def update_threads(self, n: int) -> None:
        if n not in (1, 2) or isinstance(n, bool):
            raise ValueError(f"update_threads must be 1 or 2, got {n!r}")
        self._update_threads = n

    def _new_planner(self, config: MVCConfig) -> Planner:
        return Planner(self.nets, config.planner_starts, config.planner_lr,
                       resolve_bf16(config.planner_bf16, self.device.type),
                       action_cost=config.planner_action_cost, horizon=config.planner_horizon,
                       disagreement_cost=config.disagreement_cost)

    @property
    def noise(self) -> OrnsteinUhlenbeckNoise:
        """The OU process of the first env (the only one when `n_envs` is 1)."""
        return self.noises[0]

    def _new_noise(self) -> OrnsteinUhlenbeckNoise:
        c = self.config
        return OrnsteinUhlenbeckNoise(self.act_dim, c.noise_sigma, c.noise_theta, c.noise_dt,
                                      c.noise_decay_steps, c.noise_final_scale)

    # --- acting -------------------------------------------------------------------------------

    @property
    def k(self) -> int:
        """Planner Adam steps now: the from-scratch schedule, or the fixed transfer value."""
        c = self.config
        if self.phase == "transfer":
            return c.transfer_k
        return min(c.k_max, c.k_initial + self.steps // c.k_increase_every)

    @property
    def gate(self) -> Gate | None:
        """Eq. 10's termination gate, or None where the env does not (or is not known to) end."""
        c = self.config
        on = c.termination == "on" or (c.termination == "auto" and self.terminations_seen > 0)
        return Gate(c.termination_threshold, c.termination_temperature) if on else None

    def to_env_action(self, action: torch.Tensor) -> np.ndarray:
        """Map normalised actions in [-1, 1] onto the env's bounds."""
        action = action.cpu()
        env_action = self._low + (action + 1.0) * 0.5 * (self._high - self._low)
        return env_action.numpy().astype(self.action_space.dtype)

    def to_normalised(self, env_action: np.ndarray) -> torch.Tensor:
        """Map env actions onto [-1, 1] (the inverse of `to_env_action`), clipped to the bounds."""
        action = torch.as_tensor(np.asarray(env_action), dtype=torch.float32)
        action = 2.0 * (action - self._low) / (self._high - self._low) - 1.0
        return action.clamp(-1.0, 1.0)

    def plan(
        self, obs: np.ndarray | torch.Tensor, generator: torch.Generator | None = None
    ) -> torch.Tensor:
        """Eq. 4 / Eq. 10 for a batch of observations (n, obs_dim): normalised actions (n, act_dim)."""
        obs = torch.as_tensor(np.asarray(obs), dtype=torch.float32, device=self.device)
        action, _ = self.planner.plan(
            obs, self.k, self.config.gamma, self.gate, generator or self.generator
        )
        return action

    def act(self, obs: np.ndarray, explore: bool = True) -> np.ndarray:
        """The env action for one observation: planned, plus OU noise when exploring."""
        return self.act_many(np.asarray(obs)[None], explore)[0]

    def act_many(self, obs: np.ndarray, explore: bool = True) -> np.ndarray:
        """Env actions for the observations (n, obs_dim) of n envs side by side, in one planner
        call; exploring, row i takes the noise of OU process i. The first `random_steps` env
        steps of training from scratch are uniform instead (whole rounds of n)."""
        n = len(obs)
        if explore and n > len(self.noises):
            raise ValueError(f"{n} observations but {len(self.noises)} noise processes; the "
                             f"config has n_envs = {self.config.n_envs}")
        if explore and self.phase == "train" and self.steps < self.config.random_steps:
            action = torch.rand((n, self.act_dim), generator=self.generator) * 2.0 - 1.0
            for noise in self.noises[:n]:
                noise.skip(n)
        else:
            action = self.plan(obs).cpu()
            if explore:
                noise = torch.stack([p.sample(self.generator, n) for p in self.noises[:n]])
                action = (action + noise).clamp(-1.0, 1.0)
        return self.to_env_action(action)

    # --- learning -----------------------------------------------------------------------------

    def observe(
        self, obs: np.ndarray, env_action: np.ndarray, reward: float, next_obs: np.ndarray,
        terminated: bool,
    ) -> dict[str, float]:
        """Store a transition and run the updates Algorithm 1 does after it; returns the losses."""
        return self.observe_many(np.asarray(obs)[None], np.asarray(env_action)[None],
                                 np.array([reward]), np.asarray(next_obs)[None],
                                 np.array([terminated]))

    def observe_many(
        self, obs: np.ndarray, env_action: np.ndarray, reward: np.ndarray, next_obs: np.ndarray,
        terminated: np.ndarray,
    ) -> dict[str, float]:
        """Store the transitions of one round of n envs (rows, in env order) and run one env
        step's updates after them, as Stable-Baselines3 does per round of a VecEnv:
        `value_updates_per_step` value updates, and a round of model training where the round
        crossed a multiple of `model_train_every` env steps. Returns the losses."""
        c = self.config
        obs_t = torch.as_tensor(np.asarray(obs), dtype=torch.float32)
        next_t = torch.as_tensor(np.asarray(next_obs), dtype=torch.float32)
        actions = self.to_normalised(env_action)
        before = self.steps
        for i in range(len(obs_t)):
            r, done = float(reward[i]), bool(terminated[i])
            self.replay.add(obs_t[i], actions[i], r, next_t[i], done)
            self.terminations_seen += int(done)
            if self.moments:
                self.moments["obs"].update(obs_t[i])
                self.moments["delta"].update(next_t[i] - obs_t[i])
                self.moments["reward"].update(torch.tensor([r]))
        self.steps += len(obs_t)
        self.total_steps += len(obs_t)
        value_batches = [self._value_batch(obs_t, next_t, reward, terminated)
                         for _ in range(c.value_updates_per_step)]
        model_due = self.steps // c.model_train_every > before // c.model_train_every
        model_batches = ([self.replay.sample(c.model_batch_size, self.generator)
                          for _ in range(c.model_updates)] if model_due else [])
        # Every random draw is made above, in the order of the serial updates, so the updates
        # below give the same numbers serially or side by side (`update_threads`).
        if model_batches and self.update_threads > 1:
            return self._update_side_by_side(value_batches, model_batches)
        losses = {}
        for batch in value_batches:
            losses["value"] = self.update_value(batch)
        if model_batches:
            self._set_normalisation()
            for batch in model_batches:
                losses.update(self.update_model(batch))
        return losses

    def _value_batch(self, obs: torch.Tensor, next_obs: torch.Tensor, reward: np.ndarray,
                     terminated: np.ndarray) -> dict:
        """The batch of one value update, with the uniform actions of the CVI backup drawn."""
        c = self.config
        if c.value_td == "online":
            # Eq. 5 on the current transitions.
            batch = {"obs": obs, "reward": torch.as_tensor(np.asarray(reward), dtype=torch.float32),
                     "next_obs": next_obs,
                     "terminated": torch.as_tensor(np.asarray(terminated), dtype=torch.float32)}
        elif c.value_n_step > 1:
            batch = self.replay.sample_n_step(c.value_batch_size, c.value_n_step, c.gamma,
                                              c.n_envs, self.generator)
        else:
            batch = self.replay.sample(c.value_batch_size, self.generator)
        if c.value_td == "cvi":
            batch["drawn"] = torch.rand((len(batch["obs"]), c.cvi_actions, self.act_dim),
                                        generator=self.generator)
        return batch

    def _set_normalisation(self, nets: tuple[str, ...] | None = None) -> None:
        if self.moments:
            self.nets.set_normalisation(*(m.moments() for m in self.moments.values()), nets=nets)

    def _update_side_by_side(self, value_batches: list[dict], model_batches: list[dict]) -> dict:
        """The updates of `observe_many` on two threads, to the bit those of the serial order
        (value updates, then the models'): the models' thread computes its gradients at once but
        changes the models (weights and normalisation) only once the value's last CVI backup,
        which reads them, is done; the value's normalisation is set after both."""
        backups_done = threading.Event()
        if self.config.value_td != "cvi":
            backups_done.set()

        def models() -> dict[str, float]:
            losses: dict[str, float] = {}
            for batch in model_batches:
                if self.moments:
                    backups_done.wait()
                    self._set_normalisation(self.nets.model_nets)
                losses.update(self.update_model(batch, before_step=backups_done.wait))
            return losses

        future = self._worker().submit(models)
        losses = {}
        try:
            for i, batch in enumerate(value_batches):
                losses["value"] = self.update_value(
                    batch, after_target=backups_done.set if i == len(value_batches) - 1 else None)
        finally:
            backups_done.set()
            losses.update(future.result())
        self._set_normalisation(VALUE_NETS)
        return losses

    def _worker(self) -> ThreadPoolExecutor:
        """The thread of the models' updates, flushing denormals as this thread does."""
        if self._executor is None:
            flush = bool((torch.tensor([1e-39]) * 1.0).item() == 0.0)
            self._executor = ThreadPoolExecutor(1, initializer=torch.set_flush_denormal,
                                                initargs=(flush,))
        return self._executor

    def _to_device(self, batch: dict) -> dict:
        return {name: x.to(self.device) for name, x in batch.items()}

    def update_value(self, batch: dict, after_target: Callable[[], None] | None = None) -> float:
        """One TD step on f_V (Eq. 5; truncations bootstrap, terminations do not) + Eq. 7, on a
        1-step batch or an n-step one (`ReplayBuffer.sample_n_step`).

        With `value_td: cvi` the target is the model's backup `cvi_target` instead, over the
        uniform actions the batch holds as `drawn` (drawn here if it holds none).
        `after_target` is called once the target is computed."""
        b = self._to_device(batch)
        with torch.no_grad():
            if self.config.value_td == "cvi":
                target = self.cvi_target(b["obs"], b["action"], b.get("drawn"))
            else:
                bootstrap = self.nets.value_target(b["next_obs"])[:, 0]
                # An n-step batch (`value_n_step`) carries gamma to the steps it summed.
                discount = b.get("discount", self.config.gamma)
                reward = b["reward"]
                if self.config.termination_cost:
                    # The cost falls at the last of the steps an n-step batch summed.
                    reward = reward - (self.config.termination_cost * b["terminated"]
                                       * b.get("last_discount", 1.0))
                target = reward + discount * (1.0 - b["terminated"]) * bootstrap
        if after_target is not None:
            after_target()
        loss = expectile_loss(self.nets.value(b["obs"])[:, 0], target, self.config.value_expectile)
        self._step("value", loss)
        soft_update(self.nets.value_target, self.nets.value, self.config.tau)
        return loss.item()

    @torch.no_grad()
    def cvi_target(self, obs: torch.Tensor, action: torch.Tensor,
                   drawn: torch.Tensor | None = None) -> torch.Tensor:
        """max over a of f_R(s, a) + gamma * (1 - P_D(s, a)) * f_V'(s + f_T(s, a)) for states obs
        (n, obs_dim): CVI's backup (the paper's Eq. 1) with the learned model and the target
        value, the max taken over the stored actions `action` (n, act_dim) and `cvi_actions`
        uniform ones per state (`drawn`, in [0, 1), (n, cvi_actions, act_dim); drawn from the
        agent's generator if None). Every candidate goes through the model, the stored one too, so
        that no candidate is favoured by a different error.

        P_D = sigmoid(f_D) is the model's probability that (s, a) terminates, read once Eq. 10's
        gate is on (before, P_D = 0). It is not Eq. 10's gate: that gate, sigmoid((0.5 - P_D) /
        1), stays within [0.38, 0.62] and ranks actions in the planner, but as a factor of the
        bootstrap it would cut the discount to about 0.6."""
        if drawn is None:
            drawn = torch.rand((obs.shape[0], self.config.cvi_actions, self.act_dim),
                               generator=self.generator)
        candidates = torch.cat([action[:, None, :], drawn.to(obs.device) * 2.0 - 1.0], dim=1)
        nets, obs = self.nets, obs[:, None, :]
        bootstrap = nets.value_target(obs + nets.change(obs, candidates))[..., 0]
        j = nets.reward(obs, candidates)[..., 0]
        if self.gate is not None:
            p_d = torch.sigmoid(nets.termination(obs, candidates)[..., 0])
            bootstrap = bootstrap * (1.0 - p_d)
            if self.config.termination_cost:
                j = j - self.config.termination_cost * p_d
        j = j + self.config.gamma * bootstrap
        return j.max(dim=1).values

    def update_model(self, batch: dict, before_step: Callable[[], object] | None = None
                     ) -> dict[str, float]:
        """One supervised step of f_T (Eq. 2), f_R (Eq. 3) and f_D (cross-entropy) on a batch.
        `before_step` is called once the gradients are computed, before the weights change.

        f_D only trains while Eq. 10's gate is on (`gate`): nothing reads it before, and on an
        env that never terminates it would cost a third of model training for nothing."""
        b = self._to_device(batch)
        obs, action = b["obs"], b["action"]
        losses = {
            "transition": self.nets.transition_loss(obs, action, b["next_obs"] - obs),
            "reward": self.nets.reward.regression_loss(obs, action, b["reward"][:, None]),
        }
        if self.gate is not None:
            losses["termination"] = F.binary_cross_entropy_with_logits(
                self.nets.termination(obs, action)[:, 0], b["terminated"])
        # Each loss reads one network only, so all gradients can be taken before any step.
        for name, loss in losses.items():
            self.optimizers[name].zero_grad(set_to_none=True)
            loss.backward()
        if before_step is not None:
            before_step()
        for name in losses:
            self._apply(name)
        return {name: loss.item() for name, loss in losses.items()}

    def _step(self, name: str, loss: torch.Tensor) -> None:
        self.optimizers[name].zero_grad(set_to_none=True)
        loss.backward()
        self._apply(name)

    def _apply(self, name: str) -> None:
        """The optimiser step of network `name`. PyTorch's fused Adam changes the weights without
        bumping their version counters, which the planner's cache of prepared weights keys on
        (without the bump it would plan with the first weights forever), so they are bumped."""
        optimizer = self.optimizers[name]
        optimizer.step()
        if self.config.adam_fused:
            increment_version([p for group in optimizer.param_groups for p in group["params"]])

    # --- transfer and state -------------------------------------------------------------------

    def prepare_transfer(self, keep_replay: bool = False) -> None:
        """Start fine-tuning in a new env: empty B (unless `keep_replay`: the source's
        transitions stay), fresh noise, k fixed to `transfer_k`."""
        if not keep_replay:
            self.replay.clear()
        for noise in self.noises:
            noise.reset()
        self.phase = "transfer"
        self.steps = 0

    def reconfigure(self, config: MVCConfig) -> None:
        """Go on with `config`, e.g. to fine-tune a loaded agent with other planner settings.

        Only the `RETUNABLE` fields may differ from the current config; `ValueError` names any
        other field that does.
        """
        config = config.validate()
        changed = [f.name for f in fields(MVCConfig)
                   if getattr(config, f.name) != getattr(self.config, f.name)]
        fixed = [name for name in changed if name not in RETUNABLE]
        if fixed:
            details = ", ".join(f"{name} (agent: {getattr(self.config, name)!r}, asked: "
                                f"{getattr(config, name)!r})" for name in fixed)
            raise ValueError(f"a trained agent cannot change {details}; fields it can change: "
                             f"{', '.join(RETUNABLE)}")
        self.config = config
        while len(self.noises) < config.n_envs:  # a new env's process joins the decay where it is
            self.noises.append(self._new_noise())
            self.noises[-1].steps = self.noises[0].steps
        del self.noises[config.n_envs:]
        if any(name.startswith("planner_") or name == "disagreement_cost" for name in changed):
            self.planner = self._new_planner(config)

    def state_dict(self, include_replay: bool = True) -> dict:
        """Everything needed to continue exactly, as tensors, numbers and strings only."""
        state = {
            "networks": self.nets.state_dict(),
            "optimizers": {name: opt.state_dict() for name, opt in self.optimizers.items()},
            "noise": self.noise.state_dict(),
            "more_noise": [noise.state_dict() for noise in self.noises[1:]],
            "moments": {name: m.state_dict() for name, m in self.moments.items()},
            "generator": self.generator.get_state(),
            "counters": {"phase": self.phase, "steps": self.steps, "total_steps": self.total_steps,
                         "terminations_seen": self.terminations_seen},
        }
        if include_replay:
            state["replay"] = self.replay.state_dict()
        return state

    def load_state_dict(self, state: dict) -> None:
        """Restore what `state_dict` returned (the replay buffer only if it was saved)."""
        self.nets.load_state_dict(state["networks"])
        for name, opt in self.optimizers.items():
            opt.load_state_dict(state["optimizers"][name])
        self.noise.load_state_dict(state["noise"])
        for noise, saved in zip(self.noises[1:], state.get("more_noise", []), strict=False):
            noise.load_state_dict(saved)
        for name, m in self.moments.items():
            m.load_state_dict(state["moments"][name])
        self.generator.set_state(state["generator"])
        counters = state["counters"]
        if counters["phase"] not in PHASES:
            raise ValueError(f"unknown phase {counters['phase']!r} in the saved state")
        self.phase = counters["phase"]
        self.steps, self.total_steps = int(counters["steps"]), int(counters["total_steps"])
        self.terminations_seen = int(counters["terminations_seen"])
        if "replay" in state:
            self.replay.load_state_dict(state["replay"])
        else:
            self.replay.clear()
