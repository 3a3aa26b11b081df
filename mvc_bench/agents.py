"""Agents for the benchmark: the duck type, agent specs, and how each kind is built, loaded and
prepared for transfer.

An agent is anything with Stable-Baselines3's surface: ``learn(total_timesteps, ...)``,
``predict(obs, state=None, episode_start=None, deterministic=False)``, ``save(path)``,
``load(path, env=...)`` and ``set_env(env)``. SB3 models fit as they are, so does
``stable_baselines3.common.evaluation.evaluate_policy``. A spec names the agent:

    mvc                      the MVC agent of this package
    sb3:TD3                  any algorithm class of stable_baselines3 (TD3, SAC, DDPG, PPO, A2C)
    sb3-contrib:TRPO         any algorithm class of sb3_contrib (TRPO, TQC, ...)
    mypkg.agents:make_agent  a factory ``make_agent(env, seed) -> agent`` (or a class)
"""

from __future__ import annotations

import importlib
import inspect
import json
import math
import os
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import gymnasium as gym
import numpy as np

KINDS = ("mvc", "sb3", "sb3-contrib", "module")
DUCK_TYPE = ("learn", "predict", "save", "load", "set_env")


@runtime_checkable
class Agent(Protocol):
    """The Stable-Baselines3 duck type every benchmarked agent has."""

    def learn(self, total_timesteps: int, *args: Any, **kwargs: Any) -> Any:
        """Interact with the env set on the agent for ``total_timesteps`` steps and learn."""

    def predict(self, observation: Any, *args: Any, **kwargs: Any) -> tuple[Any, Any]:
        """Return ``(action, state)`` for an observation (SB3 signature)."""

    def save(self, path: str) -> None:
        """Write a checkpoint to ``path``."""

    def load(self, path: str, env: gym.Env | None = None) -> Any:
        """Read a checkpoint of ``save`` (SB3: a classmethod returning the agent)."""

    def set_env(self, env: gym.Env) -> None:
        """Make ``env`` the env the next ``learn`` interacts with."""


@dataclass
class AgentSpec:
    """An agent named on the command line, with the keyword arguments its constructor gets."""

    text: str
    """The spec as written: ``mvc``, ``sb3:TD3``, ``sb3-contrib:TRPO`` or ``module:factory``."""
    kwargs: dict[str, Any] = field(default_factory=dict)
    """Constructor keywords (SB3 hyper-parameters, MVC config fields); JSON-serialisable."""
    factory: Callable[..., Any] | None = field(default=None, repr=False, compare=False)
    """The resolved class or factory; filled by ``parse_agent_spec``."""

    @property
    def kind(self) -> str:
        """One of ``KINDS``."""
        if self.text == "mvc":
            return "mvc"
        prefix = self.text.split(":", 1)[0]
        return prefix if prefix in ("sb3", "sb3-contrib") else "module"

    @property
    def slug(self) -> str:
        """The spec as a directory name: ``sb3:TD3`` -> ``sb3-TD3``."""
        return self.text.replace(":", "-").replace("/", "-")

    def to_record(self) -> dict[str, Any]:
        """The spec as stored in every result record, in its JSON form (a tuple is a list), so that
        it equals what a record reads back."""
        return json.loads(json.dumps({"spec": self.text, "kind": self.kind, "kwargs": self.kwargs}))


def _sb3_module(prefix: str) -> Any:
    return importlib.import_module("stable_baselines3" if prefix == "sb3" else "sb3_contrib")


def _algorithm_names(module: Any) -> list[str]:
    from stable_baselines3.common.base_class import BaseAlgorithm

    return sorted(
        name
        for name in getattr(module, "__all__", dir(module))
        if inspect.isclass(getattr(module, name, None))
        and issubclass(getattr(module, name), BaseAlgorithm)
    )


def _mvc_class() -> type:
    try:
        module = importlib.import_module("mvc_agent")
        return module.MVC
    except (ImportError, AttributeError) as exc:
        raise ValueError(
            "agent 'mvc': the MVC agent (mvc_agent.MVC) is not available in this installation"
        ) from exc


def import_from_working_directory(name: str) -> Any:
    """Import module ``name`` as ``python -m`` would find it: from sys.path, and from the working
    directory even when the ``mvc`` console script left it off sys.path."""
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as exc:
        top = name.split(".")[0]
        cwd = os.getcwd()
        if exc.name != top or any(p in ("", ".", cwd) for p in sys.path):
            raise
    sys.path.insert(0, cwd)
    importlib.invalidate_caches()
    try:
        return importlib.import_module(name)
    except ImportError:
        sys.path.remove(cwd)
        raise


def parse_agent_spec(text: str, kwargs: dict[str, Any] | None = None) -> AgentSpec:
    """Parse and resolve an agent spec; ``ValueError`` with the valid forms if it names nothing."""
    text = text.strip()
    forms = "valid forms: mvc, sb3:<Algorithm>, sb3-contrib:<Algorithm>, <module>:<factory>"
    spec = AgentSpec(text=text, kwargs=dict(kwargs or {}))
    if text == "mvc":
        spec.factory = _mvc_class()
        return spec
    prefix, sep, name = text.partition(":")
    if not sep or not prefix or not name:
        raise ValueError(f"unknown agent spec {text!r}; {forms}")
    if prefix in ("sb3", "sb3-contrib"):
        module = _sb3_module(prefix)
        valid = _algorithm_names(module)
        if name not in valid:
            raise ValueError(
                f"unknown agent spec {text!r}: {prefix} has no algorithm {name!r}; "
                f"valid: {', '.join(valid)}"
            )
        spec.factory = getattr(module, name)
        return spec
    try:
        module = import_from_working_directory(prefix)
    except ImportError as exc:
        raise ValueError(
            f"unknown agent spec {text!r}: cannot import module {prefix!r} ({exc}); looked in "
            f"the working directory {os.getcwd()} and on sys.path (add its folder to PYTHONPATH)"
        ) from None
    factory = getattr(module, name, None)
    if callable(factory):
        spec.factory = factory
        return spec
    raise ValueError(f"unknown agent spec {text!r}: module {prefix!r} has no callable {name!r}")


def _sb3_kwargs(spec: AgentSpec, action_space: gym.spaces.Space) -> dict[str, Any]:
    """SB3 constructor keywords: the user's, with action noise given as data turned into objects.

    TD3 and DDPG default to Gaussian action noise (sigma 0.1, the RL Zoo's choice): SB3's own
    default is none, which leaves them no exploration after the warm-up.
    """
    from stable_baselines3.common.noise import NormalActionNoise, OrnsteinUhlenbeckActionNoise

    kwargs = dict(spec.kwargs)
    noise = kwargs.pop("action_noise", None)
    name = spec.text.split(":", 1)[1]
    if noise is None and name in ("TD3", "DDPG"):
        noise = {"type": "normal", "sigma": 0.1}
    if isinstance(noise, dict):
        kinds = {"normal": NormalActionNoise, "ou": OrnsteinUhlenbeckActionNoise}
        if noise.get("type") not in kinds:
            raise ValueError(f"{spec.text}: action_noise.type must be one of {sorted(kinds)}")
        size = int(np.prod(action_space.shape))
        kwargs["action_noise"] = kinds[noise["type"]](
            mean=np.zeros(size), sigma=float(noise.get("sigma", 0.1)) * np.ones(size)
        )
    elif noise is not None:
        kwargs["action_noise"] = noise
    kwargs.setdefault("policy", "MlpPolicy")
    kwargs.setdefault("verbose", 0)
    kwargs.setdefault("device", "cpu")
    return kwargs


def make_agent(spec: AgentSpec, env: gym.Env, seed: int) -> Agent:
    """Build a fresh agent of ``spec`` on ``env`` with ``seed``."""
    if spec.kind in ("sb3", "sb3-contrib"):
        kwargs = _sb3_kwargs(spec, env.action_space)
        return spec.factory(env=env, seed=seed, **kwargs)
    if spec.kind == "mvc":
        return spec.factory(env, seed=seed, config=mvc_config(spec.kwargs))
    return spec.factory(env, seed, **spec.kwargs)


def mvc_config(kwargs: dict[str, Any], base: Any = None) -> Any:
    """The MVC config of a spec's keywords: ``preset`` (name or YAML path) plus field overrides;
    with ``base``, the overrides apply to that config and the preset is not read."""
    from dataclasses import replace

    from mvc_agent import load_config

    fields = dict(kwargs)
    preset = fields.pop("preset", None)
    config = load_config(preset) if base is None else base
    try:
        return replace(config, **fields).validate()
    except TypeError as exc:
        raise ValueError(f"agent 'mvc': {exc}") from None


def load_agent(spec: AgentSpec, path: str, env: gym.Env, seed: int) -> Agent:
    """Load a checkpoint written by ``agent.save(path)`` as a fresh agent bound to ``env``.

    SB3-style ``load`` is a classmethod; for a user agent whose ``load`` is an instance method,
    a fresh agent is built by its factory and loads the file into itself.
    """
    if spec.kind in ("sb3", "sb3-contrib"):
        # The spec's hyper-parameters apply to what follows, as MVC's fields do below: SB3's
        # load sets them on the model before it is set up (policy_kwargs must match the file's).
        kwargs = {k: v for k, v in _sb3_kwargs(spec, env.action_space).items()
                  if k not in ("policy", "device")}
        return spec.factory.load(path, env=env, device=spec.kwargs.get("device", "cpu"), **kwargs)
    if spec.kind == "mvc":
        model = spec.factory.load(path, env=env, device=spec.kwargs.get("device", "cpu"))
        # The fields the spec sets explicitly apply to what follows: a no-op on the bench's own
        # source, other planner or value-update settings on one from --source-from.
        if set(spec.kwargs) - {"preset", "device"}:
            fields = {k: v for k, v in spec.kwargs.items() if k != "device"}
            model.agent.reconfigure(mvc_config(fields, base=model.agent.config))
        return model
    fresh = make_agent(spec, env, seed)
    load = inspect.getattr_static(type(fresh), "load", None)
    if isinstance(load, (classmethod, staticmethod)):
        return type(fresh).load(path, env=env)
    loaded = fresh.load(path, env=env)
    return fresh if loaded is None else loaded


def check_agent_fits(spec: AgentSpec, env: gym.Env, seed: int = 0) -> None:
    """Build the agent on ``env`` and act once; ``ValueError`` in one line if the spaces do not fit."""
    try:
        agent = make_agent(spec, env, seed)
    except (AssertionError, ValueError, TypeError) as exc:
        message = " ".join(str(exc).split()) or type(exc).__name__
        raise ValueError(f"agent {spec.text!r} does not fit {_env_name(env)}: {message}") from exc
    missing = [name for name in DUCK_TYPE if not callable(getattr(agent, name, None))]
    if missing:
        raise ValueError(f"agent {spec.text!r} has no {', '.join(missing)}: a benchmarked agent "
                         f"needs {', '.join(DUCK_TYPE)} (Stable-Baselines3's surface)")
    for attr in ("observation_space", "action_space"):
        space = getattr(agent, attr, None)
        if space is not None and space != getattr(env, attr):
            raise ValueError(
                f"agent {spec.text!r} does not fit {_env_name(env)}: its {attr} is {space}, "
                f"the env's is {getattr(env, attr)}"
            )
    obs, _ = env.reset(seed=seed)
    action, state = agent.predict(obs, deterministic=True)
    if state is not None:
        raise ValueError(
            f"agent {spec.text!r} returned a recurrent state from predict (a policy with memory, "
            "as RecurrentPPO's LSTM); the bench evaluates memoryless policies, predict(obs) per "
            "step, which would reset that memory at every step"
        )
    if np.shape(action) != env.action_space.shape:
        raise ValueError(
            f"agent {spec.text!r} does not fit {_env_name(env)}: it returned actions of shape "
            f"{np.shape(action)}, the env's action space is {env.action_space}"
        )


def _env_name(env: gym.Env) -> str:
    return env.spec.id if env.spec is not None else type(env.unwrapped).__name__


def validate_schedule(spec: AgentSpec, eval_every: int, source_steps: int,
                      target_steps: int) -> None:
    """Agents that step in chunks (an on-policy SB3 agent's rollout of ``n_steps``, an
    off-policy one's ``train_freq``, MVC's round of ``n_envs``) would overrun a chunk that ends
    mid-way and learn more steps than the curve says: the evaluation interval and both step
    budgets must be multiples of the chunk."""
    chunk = _chunk(spec)
    if chunk is None:
        return
    size, what, field_name = chunk
    for name, option, value in (("evaluation interval", "--eval-every", eval_every),
                                ("source budget", "--source-steps", source_steps),
                                ("target budget", "--target-steps", target_steps)):
        if value % size:
            raise ValueError(
                f"agent {spec.text!r} {what}, so the {name} ({value}) must be a multiple of it; "
                f"set {field_name} in the agent config or change {option}"
            )


def _chunk(spec: AgentSpec) -> tuple[int, str, str] | None:
    """(env steps per chunk, what the chunk is, the setting) of an agent that steps in chunks."""
    if spec.kind == "mvc":
        n_envs = mvc_config(spec.kwargs).n_envs
        return (n_envs, f"steps {n_envs} envs per round (n_envs={n_envs})", "n_envs") \
            if n_envs > 1 else None
    if spec.kind not in ("sb3", "sb3-contrib"):
        return None
    from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
    from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm

    defaults = inspect.signature(spec.factory).parameters
    if issubclass(spec.factory, OnPolicyAlgorithm):
        n_steps = int(spec.kwargs.get("n_steps", defaults["n_steps"].default))
        return n_steps, f"collects n_steps={n_steps} env steps per update", "n_steps"
    if issubclass(spec.factory, OffPolicyAlgorithm):
        freq = spec.kwargs.get("train_freq", defaults["train_freq"].default)
        n, unit = (freq, "step") if isinstance(freq, int) else tuple(freq)
        if unit != "step":
            raise ValueError(f"agent {spec.text!r}: train_freq {freq!r} counts episodes, which "
                             "overrun any step budget; give it in steps")
        return (int(n), f"collects train_freq={n} env steps per update", "train_freq") \
            if int(n) > 1 else None
    return None


def prepare_transfer(
    agent: Agent, spec: AgentSpec, env: gym.Env, seed: int, replay_buffer_path: str | None
) -> dict[str, Any]:
    """Make a freshly loaded agent ready to fine-tune on ``env``; return the choices made.

    Exploration is reset and the env switched for every agent. An off-policy SB3 agent gets
    ``learning_starts = 0``: its step counter restarts at 0 on the target, and with the source
    value it would act uniformly at random and not train for the first ``learning_starts``
    target steps. Its replay buffer, and MVC's, starts empty unless ``replay_buffer_path``
    names the source's buffer to keep.
    """
    from stable_baselines3.common.base_class import BaseAlgorithm

    # By the object, not the spec: a user's factory may well return an SB3 model.
    if isinstance(agent, BaseAlgorithm):
        choices = _prepare_sb3(agent, replay_buffer_path)
        agent.set_env(env)
        agent.set_random_seed(seed)
        return choices
    if spec.kind == "mvc":
        choices = _prepare_mvc(agent, env, replay_buffer_path)
    else:
        reset = getattr(agent, "reset_exploration", None)
        if callable(reset):
            reset()
        choices = {
            "exploration": "reset_exploration() called" if callable(reset) else
            "agent has no reset_exploration(); left as loaded",
            "replay_buffer": "whatever the agent's load() restores",
        }
        agent.set_env(env)
    return choices


def _prepare_mvc(agent: Any, env: gym.Env, replay_buffer_path: str | None) -> dict[str, Any]:
    agent.prepare_transfer()
    if replay_buffer_path is not None:
        agent.load_replay_buffer(replay_buffer_path)
    agent.set_env(env)
    return {
        "exploration": "Ornstein-Uhlenbeck noise reset by prepare_transfer()",
        "replay_buffer": "kept from source" if replay_buffer_path is not None else "empty",
        "replay_buffer_size_at_switch": len(agent.agent.replay),
        "planner_k": agent.config.transfer_k,
    }


def _prepare_sb3(model: Any, replay_buffer_path: str | None) -> dict[str, Any]:
    import torch
    from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm

    choices: dict[str, Any] = {}
    if isinstance(model, OffPolicyAlgorithm):
        choices["learning_starts"] = {"source": int(model.learning_starts), "target": 0}
        model.learning_starts = 0
        if replay_buffer_path is not None:
            model.load_replay_buffer(replay_buffer_path)
            choices["replay_buffer"] = "kept from source"
        else:
            # `load` builds a new, empty buffer; saying so keeps the record honest.
            choices["replay_buffer"] = "empty"
        choices["replay_buffer_size_at_switch"] = int(model.replay_buffer.size())
        if model.action_noise is not None:
            model.action_noise.reset()
            choices["action_noise"] = f"reset ({type(model.action_noise).__name__})"
        else:
            choices["action_noise"] = "none"
        if getattr(model, "log_ent_coef", None) is not None:
            init = 1.0
            if isinstance(model.ent_coef, str) and "_" in model.ent_coef:
                init = float(model.ent_coef.split("_")[1])
            with torch.no_grad():
                model.log_ent_coef.fill_(math.log(init))
            model.ent_coef_optimizer = torch.optim.Adam([model.log_ent_coef],
                                                        lr=model.lr_schedule(1))
            choices["entropy_coefficient"] = f"reset to {init}"
    else:
        policy = model.policy
        if getattr(policy, "log_std", None) is not None:
            with torch.no_grad():
                policy.log_std.fill_(float(policy.log_std_init))
            choices["policy_log_std"] = f"reset to {float(policy.log_std_init)}"
        choices["replay_buffer"] = "none (on-policy)"
    return choices


def policy_of(agent: Agent, seed: int) -> Callable[[np.ndarray], Any]:
    """The deterministic policy an agent is evaluated with: its ``evaluation_policy(seed)`` if it
    offers one (MVC: planner starts seeded as in its own ``learn``), else
    ``predict(obs, deterministic=True)`` on the batch of observations."""
    own = getattr(agent, "evaluation_policy", None)
    if callable(own):
        return own(seed)
    return lambda obs: agent.predict(obs, deterministic=True)[0]


def load_agent_config(path: str | None) -> dict[str, dict[str, Any]]:
    """Read a YAML file mapping agent specs to constructor keywords (``{"sb3:TD3": {...}}``)."""
    if path is None:
        return {}
    import yaml

    try:
        data = yaml.safe_load(Path(path).read_text()) or {}
    except (OSError, yaml.YAMLError) as exc:
        raise ValueError(f"agent config {path}: {' '.join(str(exc).split())}") from None
    if not isinstance(data, dict) or not all(isinstance(v, dict) for v in data.values()):
        raise ValueError(f"agent config {path}: expected a mapping of agent spec -> keywords")
    return data


@dataclass(frozen=True)
class Checkpoint:
    """What a path to evaluate is (``identify_checkpoint``)."""

    spec: AgentSpec | None
    """The agent that saved it; None for an MVC checkpoint directory of `mvc train | transfer`."""
    path: Path
    """What the agent's ``load`` takes."""
    env_id: str
    """The env it ran on last."""
    source_env_id: str | None
    """The env its run started from (a transfer's source), where known."""
    is_bench: bool = False
    """Whether it is a bench phase's checkpoint (its records beside it)."""
    recorded_xi: dict[str, Any] | None = None
    """The physics the bench phase recorded, if it did."""


def identify_checkpoint(path: str | Path, agent: str | None = None, env_id: str | None = None
                        ) -> Checkpoint:
    """The checkpoint at ``path``: a bench phase's (its directory or its model file: the spec and
    envs it recorded; ``agent`` overrides the spec), a third-party agent's file (``agent`` given:
    ``env_id`` is then needed), or an MVC checkpoint directory. Raises ValueError saying why not."""
    from mvc_bench import store

    path = Path(path)
    phase = store.find_phase(path)
    if phase is not None:
        phase_dir, metrics, start = phase
        spec = parse_agent_spec(agent or metrics["agent"]["spec"], metrics["agent"]["kwargs"])
        return Checkpoint(spec, phase_dir / store.CHECKPOINT, metrics["env_id"], start,
                          is_bench=True, recorded_xi=metrics.get("xi"))
    if agent not in (None, "mvc"):
        spec = parse_agent_spec(agent)
        if env_id is None:
            raise ValueError(f"{path} has no bench record beside it: give its env with --env")
        return Checkpoint(spec, path, env_id, None)
    from mvc_agent.checkpoint import CheckpointError, read_manifest

    try:
        manifest = read_manifest(path)
    except CheckpointError as exc:
        raise ValueError(str(exc)) from None
    return Checkpoint(None, path, manifest["env_id"], manifest.get("source_env_id"))


def load_checkpoint(checkpoint: Checkpoint, env: gym.Env, seed: int, device: str = "cpu") -> Agent:
    """Load ``checkpoint`` onto ``env``; ValueError naming the file where its agent cannot."""
    if checkpoint.spec is None:
        from mvc_agent import MVC, CheckpointError

        try:
            return MVC.load(checkpoint.path, env=env, device=device)
        except CheckpointError as exc:
            raise ValueError(str(exc)) from None
    try:
        return load_agent(checkpoint.spec, str(checkpoint.path), env, seed)
    except Exception as exc:  # a third-party load can fail in any way; say which file
        raise ValueError(f"cannot load {checkpoint.path} as {checkpoint.spec.text}: "
                         f"{' '.join(str(exc).split())}") from None
