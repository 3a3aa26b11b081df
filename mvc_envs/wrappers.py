"""Beyond fixed physics: per-reset randomisation, xi in the observation, one xi per sub-env.

- ``RandomizedXi(env, {"mass": Uniform(0.5, 2), "damping.bthigh": LogUniform(3, 12)})`` draws new
  parameters at every reset, reproducibly from the reset seed, and puts the draw in ``info["xi"]``.
- ``XiObservation(env)`` appends the resolved xi, divided by its defaults, to the observation.
- ``make_vec(id, xis=[...])`` builds a ``SyncVectorEnv`` with a different xi per sub-env.

Keys of a distribution mapping use the same dotted form as ``mvc train --xi``: ``mass`` for a
scalar form, ``damping.bthigh`` for one element of a mapping form.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

from mvc_envs.xi import flatten_xi, merge_xi, unflatten_xi


@dataclass(frozen=True)
class Uniform:
    """Uniform on [low, high]."""

    low: float
    high: float

    def sample(self, rng: np.random.Generator) -> float:
        """Draw one value."""
        return float(rng.uniform(self.low, self.high))


@dataclass(frozen=True)
class LogUniform:
    """Log-uniform on [low, high] (both > 0): uniform in log space, for scale-like parameters."""

    low: float
    high: float

    def __post_init__(self) -> None:
        if not (self.low > 0 and self.high > 0):
            raise ValueError(f"LogUniform needs low > 0 and high > 0, got {self.low}, {self.high}")

    def sample(self, rng: np.random.Generator) -> float:
        """Draw one value."""
        return float(math.exp(rng.uniform(math.log(self.low), math.log(self.high))))


@dataclass(frozen=True)
class Choice:
    """One of the given values, each equally likely."""

    values: tuple[Any, ...]

    def __init__(self, values: Sequence[Any]) -> None:
        if not values:
            raise ValueError("Choice needs at least one value")
        object.__setattr__(self, "values", tuple(values))

    def sample(self, rng: np.random.Generator) -> Any:
        """Draw one value."""
        return self.values[int(rng.integers(len(self.values)))]


class RandomizedXi(gym.Wrapper):
    """Draw new physics parameters at each reset and rebuild the model with them.

    The draw is reproducible: ``reset(seed=s)`` reseeds the wrapper's generator from ``s``, so the
    same seed gives the same parameters (and, through the env, the same initial state). Drawn
    values are merged over the keywords the env was made with and must be valid for it; the draw
    is returned in ``info["xi"]`` (dotted keys), the full resolved set stays in
    ``env.unwrapped.xi``.
    """

    def __init__(self, env: gym.Env, distributions: Mapping[str, Any]) -> None:
        super().__init__(env)
        if not hasattr(env.unwrapped, "set_xi"):
            raise ValueError(f"{env.unwrapped} has no settable physics (not an mvc_envs Xi env)")
        if not distributions:
            raise ValueError("RandomizedXi needs at least one distribution")
        for key, dist in distributions.items():
            if not hasattr(dist, "sample"):
                raise ValueError(f"distribution for {key!r} must have .sample(rng), got {dist!r}")
        self.distributions = dict(distributions)
        self.base_xi = env.unwrapped.xi_request
        self._rng = np.random.default_rng()
        # Fail now, not at the first reset, if the keys do not fit the env.
        self._draw_and_apply()

    def _draw_and_apply(self) -> dict[str, Any]:
        draw = {key: dist.sample(self._rng) for key, dist in self.distributions.items()}
        self.env.unwrapped.set_xi(merge_xi(self.base_xi, unflatten_xi(draw)))
        return draw

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Draw parameters, rebuild the model, then reset the env with the same seed."""
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        draw = self._draw_and_apply()
        obs, info = self.env.reset(seed=seed, options=options)
        return obs, {**info, "xi": draw}


class XiObservation(gym.ObservationWrapper):
    """Append the env's physics parameters, each divided by its default, to the observation.

    ``keys`` picks dotted entries of the resolved xi (``"mass.rod"``, ``"gravity"``) or whole
    parameters (``"damping"``); by default every entry. At default physics the appended part is
    all ones. Values are read at every reset, so this composes with ``RandomizedXi`` (put it
    outside). The appended columns follow the order of ``keys`` (a whole parameter in its
    elements' order); ``columns`` names them, e.g. ``["mass.rod", "length.rod"]``.
    """

    def __init__(self, env: gym.Env, keys: Sequence[str] | None = None) -> None:
        super().__init__(env)
        base = env.observation_space
        if not isinstance(base, gym.spaces.Box) or len(base.shape) != 1:
            raise ValueError(f"XiObservation needs a flat Box observation space, got {base}")
        defaults = _scalar_entries(env.unwrapped.default_xi)
        if keys is None:
            self.keys = list(defaults)
        else:
            self.keys = list(dict.fromkeys(
                k for key in keys for k in defaults if k == key or k.startswith(f"{key}.")))
            missing = [key for key in keys if not any(
                k == key or k.startswith(f"{key}.") for k in defaults)]
            if missing:
                raise ValueError(f"unknown xi keys {missing}; valid: {', '.join(defaults)}")
        self.columns = list(self.keys)
        """The names of the appended observation columns, in order."""
        self._defaults = np.array([defaults[k] for k in self.keys])
        # A zero default (e.g. the pendulum's damping) is shown as the raw value.
        self._defaults[self._defaults == 0] = 1.0
        n = len(self.keys)
        self.observation_space = gym.spaces.Box(
            low=np.concatenate([base.low, np.full(n, -np.inf)]).astype(base.dtype),
            high=np.concatenate([base.high, np.full(n, np.inf)]).astype(base.dtype),
            dtype=base.dtype,
        )
        self._update()

    def _update(self) -> None:
        values = _scalar_entries(self.env.unwrapped.xi)
        self._xi = (np.array([values[k] for k in self.keys]) / self._defaults).astype(
            self.observation_space.dtype
        )

    def reset(self, **kwargs: Any):
        """Reset the env, then read its (possibly new) physics."""
        obs, info = self.env.reset(**kwargs)
        self._update()
        return self.observation(obs), info

    def observation(self, observation: np.ndarray) -> np.ndarray:
        """The env's observation with the normalised xi appended."""
        return np.concatenate([observation, self._xi])


def _scalar_entries(xi: Mapping[str, Any]) -> dict[str, float]:
    flat = {}
    for key, value in flatten_xi(xi).items():
        # A gravity vector counts by its z-component, so the entries do not change with its form.
        flat[key] = value[2] if isinstance(value, list) else value
    return flat


def make_vec(env_id: str, xis: Sequence[Mapping[str, Any]], **kwargs: Any) -> gym.vector.SyncVectorEnv:
    """A ``SyncVectorEnv`` with one sub-env per xi (``gym.make(env_id, **xi, **kwargs)``).

    Every xi is checked before the vector env is returned: a bad one raises ``ValueError``.
    """
    if not xis:
        raise ValueError("make_vec needs at least one xi")
    return gym.vector.SyncVectorEnv(
        [lambda xi=dict(xi): gym.make(env_id, **{**kwargs, **xi}) for xi in xis]
    )
