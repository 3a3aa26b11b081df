"""What each env offers, for people: parameters, meanings, units, defaults, and what a request resolves to."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import gymnasium as gym

from mvc_envs.registration import ENVS, reference_id
from mvc_envs.xi import PARAMETERS, flatten_xi


@dataclass(frozen=True)
class ParameterInfo:
    """One physics parameter of one env."""

    name: str
    unit: str
    scalar: str
    """What the scalar form means for this env."""
    default: Any
    """Default, in the resolved (per element) form."""
    value: Any
    """Value in the env as made, in the resolved form."""


@dataclass(frozen=True)
class EnvInfo:
    """An env id and its physics parameters."""

    env_id: str
    base_id: str
    reference_id: str
    kwargs: dict[str, Any]
    parameters: list[ParameterInfo]
    refused: dict[str, str]
    """Parameters this env refuses, each with the reason it cannot act."""


def base_id_of(env_id: str) -> str:
    """The Xi env an id is built on (itself, or the env a variant id perturbs)."""
    spec = gym.spec(env_id)
    from mvc_envs.registration import ENTRY_NAMES

    entry = spec.entry_point
    if isinstance(entry, str) and entry.partition(":")[2] in ENTRY_NAMES:
        return ENTRY_NAMES[entry.partition(":")[2]]
    raise ValueError(f"{env_id!r} is not an mvc_envs env; valid: {', '.join(ENVS)} and their variants")


def variants(base_id: str) -> dict[str, dict[str, Any]]:
    """Registered ids built on ``base_id`` with preset physics keywords, e.g. its Table 2 variants."""
    entry_point = gym.spec(base_id).entry_point
    return {
        env_id: dict(spec.kwargs)
        for env_id, spec in gym.registry.items()
        if spec.entry_point == entry_point and env_id != base_id
    }


def describe(env_id: str, xi: dict[str, Any] | None = None) -> EnvInfo:
    """Make ``env_id`` (with extra physics keywords ``xi``) and report its parameters."""
    base = base_id_of(env_id)
    env = gym.make(env_id, **(xi or {}))
    try:
        unwrapped = env.unwrapped
        schema = unwrapped.physics
        resolved, default = unwrapped.xi, unwrapped.default_xi
        params = [
            ParameterInfo(p, PARAMETERS[p], schema.scalar_meaning(p), default[p], resolved[p])
            for p in schema.params
        ]
        # As gym.make does: a keyword replaces the registered one (a mapping is not merged).
        kwargs = {**gym.spec(env_id).kwargs, **(xi or {})}
        return EnvInfo(env_id, base, reference_id(base), kwargs, params, dict(schema.refused))
    finally:
        env.close()


def changes(env_id: str, xi: dict[str, Any] | None = None) -> dict[str, tuple[Any, Any]]:
    """What ``gym.make(env_id, **xi)`` changes in the model: dotted key -> (default, value).

    Both sides are read back from compiled models, so this states what the simulator really runs
    with (a longer link that keeps its density is heavier too, and says so).
    """
    info = describe(env_id, xi)
    default = flatten_xi({p.name: p.default for p in info.parameters})
    value = flatten_xi({p.name: p.value for p in info.parameters})
    return {k: (default[k], v) for k, v in value.items() if v != default[k]}
