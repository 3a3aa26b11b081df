"""Hyper-parameters of the MVC agent: one dataclass, presets shipped as YAML.

The defaults are the paper's (Appendix C). Where the paper names no value (discount, soft-update
rate, OU's theta and dt, the noise decay and its final scale) the default says so in its
docstring. Presets live in `mvc_agent/presets/*.yaml`; a user YAML file overrides any field of the
preset or of the defaults.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from dataclasses import dataclass, field, fields
from importlib import resources
from pathlib import Path
from typing import Any, Literal

import yaml


@dataclass
class MVCConfig:
    """Every hyper-parameter of the MVC agent (paper Sec. 4.3 and Appendix C)."""

    gamma: float = 0.99
    """Discount factor (not stated in the paper; 0.99 as in its DDPG baselines)."""
    transition_hidden: list[int] = field(default_factory=lambda: [512, 512])
    """Hidden layer sizes of the transition network f_T(s, a) -> s' - s."""
    reward_hidden: list[int] = field(default_factory=lambda: [512, 512])
    """Hidden layer sizes of the reward network f_R(s, a)."""
    termination_hidden: list[int] = field(default_factory=lambda: [512, 512])
    """Hidden layer sizes of the termination network f_D(s, a) (a logit of P(terminated))."""
    value_hidden: list[int] = field(default_factory=lambda: [256, 256, 128, 128])
    """Hidden layer sizes of the value network f_V(s) and of its target copy."""
    model_lr: float = 1e-3
    """Adam learning rate of the transition, reward and termination networks."""
    value_lr: float = 1e-4
    """Adam learning rate of the value network."""
    tau: float = 0.001
    """Soft target update rate, applied after every value update (not stated; DDPG's value)."""

    value_td: str = "online"
    """The value's TD target: 'online', the paper's Eq. 5 on the current transition; 'replay',
    r + gamma * V'(s') on replay minibatches; 'cvi', the backup of Continuous Value Iteration
    (the paper's Eq. 1) through the learned model on replay states: the best of J'(s, a) over the
    stored action and `cvi_actions` random ones, J'(s, a) = f_R + gamma * (1 - P_D) * f_V'(s + f_T)
    with the target value and the model's termination probability P_D (`MVCAgent.cvi_target`).
    'replay' learns the value of the replay's mix of past policies; 'cvi' that of the greedy one."""
    value_updates_per_step: int = 2
    """Value updates per env step."""
    value_batch_size: int = 256
    """Minibatch size of value TD when value_td is 'replay' or 'cvi'."""
    cvi_actions: int = 16
    """Random actions per state scored by the model in a 'cvi' target, besides the stored one."""
    value_expectile: float = 0.5
    """The expectile f_V is fit to: the TD error u = target - f_V(s) is weighed by this where
    u > 0 and by 1 minus it elsewhere, twice that squared being the loss. 0.5 is the mean
    squared error of Eq. 5. Above 0.5, on replay TD, f_V leans toward the better of the stored
    actions' returns from each state, the value of the best behaviour in the buffer rather than
    of its average, as in IQL's value (Kostrikov et al., 2022); in a deterministic env the
    target r + gamma * V'(s') is that action's exact one-step return (not in the paper)."""
    termination_cost: float = 0.0
    """Subtracted from the reward of a terminating transition in the value's target, so that
    f_V falls further before a termination than the reward alone makes it: replay TD targets
    r - c * terminated + gamma * (1 - terminated) * f_V'(s'), the cost discounted as its step in
    an n-step target; a CVI backup takes c * P_D off each candidate once Eq. 10's gate is on.
    The models, the planner and the returns reported keep the env's reward. 0 is the paper's
    target (not in the paper)."""
    value_n_step: int = 1
    """Steps of reward summed in a replay TD target before f_V' bootstraps: r_t + gamma r_{t+1}
    + ... + gamma^n V'(s_{t+n}), cut short where the episode ends (not in the paper, whose
    Eq. 5 is the 1-step target). Replay TD fits f_V to the value of the buffer's behaviour in
    either form (for one behaviour policy, to the same fixed point); n steps carry a reward, or
    a fall, n times as far back per update. Only with `value_td: replay`."""

    model_train_every: int = 40
    """Env steps between two rounds of model (transition, reward, termination) training."""
    model_updates: int = 2
    """Gradient steps per model network in each round."""
    model_batch_size: int = 512
    """Minibatch size of model training, drawn uniformly from the replay buffer."""
    model_ensemble: int = 1
    """Members of the transition network f_T, each from its own initial weights and all trained
    on the same minibatches; the model's s' - s is their mean (1: one f_T, the paper's)."""
    disagreement_cost: float = 0.0
    """lambda in J(s, a) - lambda * u(s, a), the objective the planner maximises, u being the
    variance of f_T's members' predicted changes about their mean, averaged over the dimensions,
    each in units of its std of the change with `normalise` on and in the state's own units
    otherwise (`MVCNetworks.disagreement`), so lambda's scale depends on both: a penalty on
    actions whose outcome the model does not know, so that the planner does not exploit its
    errors. Needs `model_ensemble` > 1 (not in the paper; 0 is Eq. 4 / Eq. 10 as written)."""
    buffer_size: int = 1_000_000
    """Capacity of the replay buffer (transitions)."""
    adam_fused: bool = False
    """Step the networks' Adam optimisers with PyTorch's fused kernel (`fused=True`) instead of
    the multi-tensor one (`foreach=True`). The same update, rounded differently (1e-6 apart after
    50 steps): 2.0-2.8x faster per Adam step and 1.16x more env steps/s with the `pendulum`
    preset on one CPU thread (`benchmarks/train_speed.py --adam`). Off by default, so that runs
    repeat the figures in docs/RESULTS.md to the digit."""
    normalise: bool = False
    """Standardise the networks' state inputs, and the transition's and reward's targets, by the
    running mean and std of all data seen, refreshed before each round of model training (not in
    the paper, whose networks read raw states)."""

    planner_starts: int = 200
    """Random initial actions of the multi-start Adam planner."""
    planner_lr: float = 0.1
    """Adam learning rate of the planner, in normalised action units ([-1, 1])."""
    planner_action_cost: float = 0.0
    """c in J(s, a) - c * mean(a^2), the objective the planner maximises, with a in normalised
    units: a tie-breaker toward gentle actions where f_V is flat across the states one action
    can reach (not in the paper; 0 is Eq. 4 / Eq. 10 as written)."""
    planner_horizon: int = 1
    """Steps the planner looks ahead through the learned model: it optimises sequences of this
    many actions on J_H = sum_t gamma^t G_t f_R(s_t, a_t) + gamma^H G_H f_V(s_H) (G_t: the
    product of Eq. 10's gates so far) and acts with the first. 1 is Eq. 4 / Eq. 10 as written;
    above 1 the planner runs in fp32 by autograd (`mvc_agent.planner`), not the fused fast path."""
    planner_bf16: bool | Literal["auto"] = "auto"
    """Run the planner's Adam steps in bfloat16 for networks at least 128 wide; Adam's state
    stays fp32 and the best starts are rescored in fp32. False: exact fp32. 'auto': bf16 on a CPU
    with AMX (recent Xeons, where it measured 1.8x faster than fp32) and on a CUDA device that
    has bf16, fp32 on any other CPU (`resolve_bf16`)."""
    k_initial: int = 0
    """Planner Adam steps at the start of training from scratch."""
    k_increase_every: int = 150_000
    """From scratch, k grows by 1 every this many env steps."""
    k_max: int = 10
    """Upper bound of k during training from scratch."""
    transfer_k: int = 10
    """Fixed planner Adam steps when fine-tuning after transfer."""

    termination: str = "auto"
    """Eq. 10's gate: 'on', 'off', or 'auto' (on once a true termination has been observed).
    f_D trains only while the gate is on, so under 'auto' the first plans after the first
    termination (and, with `value_td: cvi`, the first backups, which scale the bootstrap by
    1 - P_D) read an f_D that has had few updates, near its initial weights; the
    presets that terminate take random warm-up steps (`random_steps`) over that stretch."""
    termination_threshold: float = 0.5
    """Decision boundary t of Eq. 10 on f_D = sigmoid(logit)."""
    termination_temperature: float = 1.0
    """Gate is sigmoid((t - f_D) / temperature); 1.0 is Eq. 10 as printed."""

    noise_sigma: float = 0.15
    """Ornstein-Uhlenbeck sigma, in normalised action units."""
    noise_theta: float = 0.15
    """Ornstein-Uhlenbeck mean reversion (not stated in the paper; the DDPG value)."""
    noise_dt: float = 0.01
    """Ornstein-Uhlenbeck time step (not stated in the paper; as in DDPG's and Stable-Baselines3's
    OU noise)."""
    noise_decay_steps: int = 1_000_000
    """Env steps over which the noise scale falls linearly from 1 to noise_final_scale (not
    stated in the paper, which decays the noise "with the progress of training": 10^6 steps, the
    length of its longer runs, is this package's choice)."""
    noise_final_scale: float = 0.1
    """Noise scale left after noise_decay_steps (not stated in the paper)."""

    random_steps: int = 0
    """Uniformly random actions for the first steps of training from scratch (0 in the paper)."""

    n_envs: int = 1
    """Envs stepped side by side in training, as Stable-Baselines3's `n_envs`: each round plans
    for all of them in one planner call, steps each once, and then does one env step's updates
    (so n times fewer updates per env step, and at most one round of model training per round,
    when the round reaches or passes a multiple of `model_train_every` env steps); the schedules of k,
    noise, random warm-up and model training count env steps. 1 is Algorithm 1 as written."""

    def validate(self) -> MVCConfig:
        """Raise ValueError naming the field, what it takes and the value given, if a field has
        the wrong type or an impossible value; return the config.

        Types come from the annotations and ranges from `_RANGES` and `_CHOICES`, so a field
        added later is type-checked with nothing more to write; a number not in `_RANGES` must be
        finite and, if its default is not negative, >= 0.
        """
        hints = typing.get_type_hints(type(self))
        for f in fields(self):
            value, annotation = getattr(self, f.name), hints[f.name]
            if not _conforms(value, annotation):
                raise ValueError(f"config field {f.name} must be {_describe(annotation)}, got "
                                 f"{value!r} ({type(value).__name__})")
            if f.name in _CHOICES and value not in _CHOICES[f.name]:
                raise ValueError(f"config field {f.name} must be one of "
                                 f"{', '.join(map(repr, _CHOICES[f.name]))}, got {value!r}")
            if isinstance(value, list) and f.name.endswith("_hidden"):
                if not value or any(h <= 0 for h in value):
                    raise ValueError(f"config field {f.name} must be a non-empty list of positive "
                                     f"sizes, got {value!r}")
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                _check_range(f, value)
        if self.value_n_step > 1 and self.value_td != "replay":
            raise ValueError(f"config field value_n_step > 1 needs value_td 'replay', got "
                             f"value_n_step {self.value_n_step} with value_td {self.value_td!r}")
        if self.disagreement_cost > 0 and self.model_ensemble < 2:
            raise ValueError(f"config field disagreement_cost > 0 needs model_ensemble >= 2 (the "
                             f"spread of one f_T is 0), got disagreement_cost "
                             f"{self.disagreement_cost} with model_ensemble {self.model_ensemble}")
        return self

    def to_dict(self) -> dict[str, Any]:
        """A JSON-serialisable copy of every field."""
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, values: dict[str, Any], base: MVCConfig | None = None) -> MVCConfig:
        """Build a config from `base` (or the defaults) with `values` overriding fields.

        Unknown field names raise ValueError listing the valid ones.
        """
        known = {f.name for f in fields(cls)}
        unknown = sorted(str(name) for name in set(values) - known)  # a YAML key may be 3 or true
        if unknown:
            raise ValueError(
                f"unknown config field(s) {', '.join(unknown)}; valid fields: {', '.join(sorted(known))}"
            )
        merged = (base or cls()).to_dict()
        merged.update(values)
        return cls(**merged).validate()


_CHOICES: dict[str, tuple[str, ...]] = {
    "value_td": ("online", "replay", "cvi"),
    "termination": ("auto", "on", "off"),
}
"""The values a string field may take."""

_RANGES: dict[str, str] = {
    **dict.fromkeys(["model_train_every", "model_updates", "model_batch_size", "buffer_size",
                     "planner_starts", "planner_horizon", "value_updates_per_step", "value_batch_size",
                     "value_n_step", "model_ensemble",
                     "k_increase_every", "noise_decay_steps", "model_lr", "value_lr",
                     "planner_lr", "termination_temperature", "noise_dt", "n_envs"], "(0, inf)"),
    "gamma": "[0, 1]",
    "tau": "(0, 1]",
    "termination_threshold": "[0, 1]",
    "value_expectile": "(0, 1)",
    "noise_final_scale": "[0, 1]",
}
"""Interval of each number field that needs more than the default rule (finite, >= 0)."""


def _check_range(f: dataclasses.Field, value: float) -> None:
    if not math.isfinite(value):
        raise ValueError(f"config field {f.name} must be a finite number, got {value!r}")
    interval = _RANGES.get(f.name)
    if interval is None:
        default = f.default if f.default is not dataclasses.MISSING else 0
        interval = "[0, inf)" if not (isinstance(default, (int, float)) and default < 0) else None
    if interval is None:
        return
    low, high = (float(x) for x in interval[1:-1].split(","))
    above = value > low if interval[0] == "(" else value >= low
    below = value < high if interval[-1] == ")" else value <= high
    if not (above and below):
        raise ValueError(f"config field {f.name} must lie in {interval}, got {value!r}")


def _conforms(value: Any, annotation: Any) -> bool:
    """Whether `value` has the type `annotation` (bool is no number; an integer is a float)."""
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if annotation is Any:
        return True
    if origin in (typing.Union, types.UnionType):
        return any(_conforms(value, arg) for arg in args)
    if origin is typing.Literal:
        return value in args
    if annotation is type(None):
        return value is None
    if annotation is bool:
        return isinstance(value, bool)
    if annotation is int:
        return isinstance(value, int) and not isinstance(value, bool)
    if annotation is float:
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if origin in (list, tuple):
        if not isinstance(value, origin):
            return False
        if origin is tuple and args and args[-1] is not Ellipsis:
            return len(value) == len(args) and all(map(_conforms, value, args))
        return all(_conforms(v, args[0]) for v in value) if args else True
    if origin is dict:
        return isinstance(value, dict) and (not args or all(
            _conforms(k, args[0]) and _conforms(v, args[1]) for k, v in value.items()))
    return isinstance(value, origin or annotation)


def _describe(annotation: Any) -> str:
    """`annotation` in words, for an error message."""
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    names = {bool: "true or false", int: "an integer", float: "a number", str: "a string",
             type(None): "null"}
    if annotation in names:
        return names[annotation]
    if origin in (typing.Union, types.UnionType):
        return " or ".join(_describe(arg) for arg in args)
    if origin is typing.Literal:
        return "one of " + ", ".join(map(repr, args))
    if origin in (list, tuple) and args:
        item = _describe(args[0])
        return f"a list of {item.removeprefix('an ').removeprefix('a ')}s"
    return f"a {getattr(origin or annotation, '__name__', str(annotation))}"


def resolve_bf16(planner_bf16: bool | Literal["auto"], device: str = "cpu") -> bool:
    """Whether the planner runs in bf16 on `device` ('cpu' or 'cuda'): `planner_bf16` itself
    when it is true or false; for 'auto', whether the CPU has AMX tiles, or the CUDA device bf16."""
    if planner_bf16 != "auto":
        return bool(planner_bf16)
    import torch

    if str(device).startswith("cuda"):
        return torch.cuda.is_available() and torch.cuda.is_bf16_supported()
    amx = getattr(torch.cpu, "_is_amx_tile_supported", None)
    return bool(amx and amx())


def preset_names() -> list[str]:
    """Names of the presets shipped in `mvc_agent/presets/`."""
    folder = resources.files("mvc_agent") / "presets"
    return sorted(p.name[: -len(".yaml")] for p in folder.iterdir() if p.name.endswith(".yaml"))


def task_of(env_id: str) -> str:
    """The task an env id belongs to, as preset files name it: "PendulumXi-Harder-v0",
    "mvc_envs:PendulumXi-v0" and "Pendulum-v1" all give "pendulum"."""
    name = env_id.rsplit(":", 1)[-1].rsplit("/", 1)[-1].split("-", 1)[0]
    return name.removesuffix("Xi").lower()


def preset_for(env_id: str) -> str | None:
    """The preset tuned for the task of `env_id` (`presets/<task>.yaml`), or None if none is."""
    task = task_of(env_id)
    return task if task in preset_names() else None


def _read_yaml(text: str, origin: str) -> dict[str, Any]:
    try:
        values = yaml.safe_load(text) or {}
    except yaml.YAMLError as exc:
        raise ValueError(f"{origin} is not valid YAML: {exc}") from None
    if not isinstance(values, dict):
        raise ValueError(f"{origin} must hold a mapping of config fields, got {type(values).__name__}")
    return values


def load_config(name_or_path: str | None = None) -> MVCConfig:
    """Config from a preset name, a YAML file path, or the paper defaults when None.

    A YAML file may set `base: <preset>` to start from that preset; its other keys override
    fields. Raises ValueError for an unknown preset, a missing file, a bad field or a chain of
    bases that comes back to itself.
    """
    if name_or_path is None:
        return MVCConfig().validate()
    return _load_config(name_or_path, ())


def _link(name_or_path: str) -> str:
    """What names one link of a chain of bases: a file's resolved path, or a preset's name."""
    path = Path(name_or_path)
    return str(path.resolve()) if path.suffix in (".yaml", ".yml") or path.exists() else name_or_path


def _load_config(name_or_path: str, chain: tuple[str, ...]) -> MVCConfig:
    """`load_config` of one link of a chain of bases; `chain` holds the links that led here."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") or path.exists():
        if path.is_dir():
            raise ValueError(f"config file {path} is a directory")
        if not path.is_file():
            raise ValueError(f"config file {path} does not exist")
        try:
            text = path.read_text()
        except (OSError, UnicodeDecodeError) as exc:
            raise ValueError(f"config file {path} cannot be read: {exc}") from None
        values = _read_yaml(text, f"config file {path}")
    elif name_or_path in preset_names():
        text = (resources.files("mvc_agent") / "presets" / f"{name_or_path}.yaml").read_text()
        values = _read_yaml(text, f"preset {name_or_path}")
    else:
        raise ValueError(
            f"unknown config preset {name_or_path!r}; presets: {', '.join(preset_names())} "
            "(or give a path to a .yaml file)"
        )
    # A preset may start from another one, so short-run presets state only what they change.
    base_name = values.pop("base", None)
    if base_name is not None and not isinstance(base_name, str):
        raise ValueError(f"{name_or_path}: base must be a preset name or a YAML path, got {base_name!r}")
    if base_name is None:
        return MVCConfig.from_dict(values, None)
    chain = (*chain, _link(name_or_path))
    if _link(base_name) in chain:
        raise ValueError(f"{name_or_path}: base {base_name!r} leads back to itself "
                         f"({' -> '.join((*chain, _link(base_name)))})")
    base = _load_config(base_name, chain)
    return MVCConfig.from_dict(values, base)


def with_overrides(config: MVCConfig, assignments: list[str] | tuple[str, ...]) -> MVCConfig:
    """``config`` with ``field=value`` assignments applied (``mvc train --set transfer_k=10``),
    each value read as YAML (``10``, ``0.5``, ``replay``, ``[256, 256]``). Raises ValueError for
    a malformed assignment, an unknown field or a bad value, naming it."""
    values: dict[str, Any] = {}
    for text in assignments:
        name, sep, raw = text.partition("=")
        if not sep or not name.strip():
            raise ValueError(f"--set needs FIELD=VALUE, got {text!r}")
        try:
            values[name.strip()] = yaml.safe_load(raw) if raw.strip() else None
        except yaml.YAMLError as exc:
            raise ValueError(f"--set {text}: the value is not YAML ({' '.join(str(exc).split())})") from None
    return MVCConfig.from_dict(values, config) if values else config


def config_bases(name_or_path: str | None) -> list[str]:
    """The chain of ``base:`` a preset or config file starts from, nearest first (empty for
    none), so that a command can say what a config is built on."""
    chain: list[str] = []
    current = name_or_path
    while current is not None and len(chain) < 32:
        path = Path(current)
        if path.suffix in (".yaml", ".yml") or path.exists():
            text = path.read_text() if path.is_file() else ""
        elif current in preset_names():
            text = (resources.files("mvc_agent") / "presets" / f"{current}.yaml").read_text()
        else:
            break
        data = yaml.safe_load(text) or {}
        current = data.get("base") if isinstance(data, dict) else None
        if isinstance(current, str):
            chain.append(current)
        else:
            break
    return chain
