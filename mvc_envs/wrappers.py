"""Beyond fixed physics: per-reset randomisation, xi in the observation, one xi per sub-env.

- ``RandomizedXi(env, {"mass": Uniform(0.5, 2), "damping.bthigh": LogUniform(3, 12)})`` draws new
  parameters at every reset, reproducibly from the reset seed, and puts the draw in ``info["xi"]``.
- ``ScheduledXi(env, {"gravity": Schedule("saw_wave", -9.81, -15, -5, std=0.5)}, period=2,
  every_steps=100)`` moves parameters along schedules (the Real-World RL suite's), every
  ``period`` episodes and, for live-editable parameters, every N steps within an episode.
- ``XiObservation(env)`` appends the resolved xi, divided by its defaults, to the observation.
- ``make_vec(id, xis=[...])`` builds a vector env with a different xi per sub-env (the batched
  env of ``mvc_envs.batched`` for a MuJoCo id).

Keys of a distribution mapping use the same dotted form as ``mvc train --xi``: ``mass`` for a
scalar form, ``damping.bthigh`` for one element of a mapping form.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, fields
from numbers import Real
from typing import Any

import gymnasium as gym
import numpy as np

from mvc_envs.physics import LIVE_PARAMS
from mvc_envs.xi import UNIVERSAL, check_support, flatten_xi, merge_xi, unflatten_xi

XI_STREAM = 3
"""The random stream of the physics draws: ``default_rng([seed, XI_STREAM])`` at ``reset(seed)``,
and ``[seed, XI_STREAM, n]`` for a wrapper with n others of its kind below it (stacked wrappers
draw independently). Not the reset seed's own stream, which the env's start state comes from
(``EVAL_STREAM`` is 1)."""


def _check_range(kind: str, low: float, high: float) -> None:
    values = (low, high)
    if not all(isinstance(v, Real) and not isinstance(v, bool) and math.isfinite(v) for v in values):
        raise ValueError(f"{kind} needs finite numbers, got low={low!r}, high={high!r}")
    if not low < high:
        raise ValueError(f"{kind} needs low < high, got low={low}, high={high}")


@dataclass(frozen=True)
class Uniform:
    """Uniform on [low, high] (``low < high``, both finite)."""

    low: float
    high: float

    def __post_init__(self) -> None:
        _check_range("Uniform", self.low, self.high)

    @property
    def support(self) -> tuple[float, float]:
        """The smallest and largest values it draws."""
        return self.low, self.high

    def sample(self, rng: np.random.Generator) -> float:
        """Draw one value."""
        return float(rng.uniform(self.low, self.high))


@dataclass(frozen=True)
class LogUniform:
    """Log-uniform on [low, high] (both > 0): uniform in log space, for scale-like parameters."""

    low: float
    high: float

    def __post_init__(self) -> None:
        _check_range("LogUniform", self.low, self.high)
        if not self.low > 0:
            raise ValueError(f"LogUniform needs low > 0, got {self.low}")

    @property
    def support(self) -> tuple[float, float]:
        """The smallest and largest values it draws."""
        return self.low, self.high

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

    @property
    def support(self) -> tuple[float, float] | None:
        """The smallest and largest values, where all are numbers."""
        if all(_is_scalar(v) for v in self.values):
            return min(self.values), max(self.values)
        return None

    def sample(self, rng: np.random.Generator) -> Any:
        """Draw one value."""
        return self.values[int(rng.integers(len(self.values)))]


SCHEDULES = (
    "constant", "random_walk", "drift_pos", "drift_neg", "cyclic_pos", "cyclic_neg", "uniform",
    "saw_wave",
)
"""The schedule kinds, those of the Real-World RL suite's perturbation scheduler."""

TIMINGS = ("episodes", "rwrl")
"""When ``ScheduledXi``'s schedules move on across episodes (its docstring)."""


@dataclass(frozen=True)
class Schedule:
    """How one physics parameter changes over time (the Real-World RL suite's schedulers).

    The value starts at ``start`` and each change draws ``delta ~ N(0, std)``:

    - ``constant``: stays at ``start``;
    - ``random_walk``: adds ``delta``;
    - ``drift_pos`` / ``drift_neg``: adds / subtracts ``|delta|``;
    - ``cyclic_pos``: adds ``|delta|``, back to ``start`` once ``max`` is reached;
      ``cyclic_neg``: subtracts ``|delta|``, back to ``start`` once ``min`` is reached;
    - ``uniform``: a fresh draw from U(min, max);
    - ``saw_wave``: drifts up (``drift_pos``) until ``max`` is reached, then down (``drift_neg``)
      until ``min`` is reached, and so on. That is the suite's documented behaviour; its code
      instead sets the value to ``+-|delta|`` (not added to the value) and turns only when such a
      draw crosses a bound.

    Values are clipped to ``[min, max]`` after every change.
    """

    kind: str
    start: float
    min: float
    max: float
    std: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in SCHEDULES:
            raise ValueError(f"unknown schedule {self.kind!r}; valid: {', '.join(SCHEDULES)}")
        values = (self.start, self.min, self.max, self.std)
        if not all(isinstance(v, Real) and not isinstance(v, bool) and math.isfinite(v)
                   for v in values):
            raise ValueError(f"schedule start, min, max and std must be finite numbers, got {values}")
        if not self.min <= self.start <= self.max:
            raise ValueError(f"schedule needs min <= start <= max, got {self.min}, {self.start}, {self.max}")
        if self.std < 0:
            raise ValueError(f"schedule std must be >= 0, got {self.std}")

    @property
    def support(self) -> tuple[float, float]:
        """The smallest and largest values it takes."""
        return self.min, self.max

    def first(self, rng: np.random.Generator) -> tuple[float, float]:
        """The value and direction (+1 up, -1 down, for ``saw_wave``) of the first episode."""
        return float(self.start), 1.0

    def advance(self, value: float, direction: float, rng: np.random.Generator) -> tuple[float, float]:
        """The next value and direction."""
        kind = self.kind
        if kind == "constant":
            return value, direction
        if kind == "uniform":
            return float(rng.uniform(self.min, self.max)), direction
        delta = float(rng.normal(0.0, self.std))
        if kind == "random_walk":
            value += delta
        elif kind in ("drift_pos", "cyclic_pos"):
            value += abs(delta)
            if kind == "cyclic_pos" and value >= self.max:
                value = self.start
        elif kind in ("drift_neg", "cyclic_neg"):
            value -= abs(delta)
            if kind == "cyclic_neg" and value <= self.min:
                value = self.start
        else:  # saw_wave
            value += direction * abs(delta)
            if value >= self.max:
                direction = -1.0
            elif value <= self.min:
                direction = 1.0
        return min(max(value, self.min), self.max), direction


@dataclass(frozen=True)
class _Draw:
    """A distribution as a schedule: a fresh draw every time."""

    distribution: Any

    @property
    def support(self) -> tuple[float, float] | None:
        return getattr(self.distribution, "support", None)

    def first(self, rng: np.random.Generator) -> tuple[Any, float]:
        return self.distribution.sample(rng), 1.0

    def advance(self, value: Any, direction: float, rng: np.random.Generator) -> tuple[Any, float]:
        return self.distribution.sample(rng), direction


def _is_scalar(value: Any) -> bool:
    return isinstance(value, Real) and not isinstance(value, bool)


def _per_element(keys: Sequence[str]) -> list[str]:
    """The parameters that ``keys`` name per element (``mass`` of ``mass.torso``)."""
    return sorted({key.partition(".")[0] for key in keys if "." in key})


def _over_base(env: gym.Env, per_element: Sequence[str]) -> dict[str, Any]:
    """The env's current request with every parameter of ``per_element`` in its mapping form, as
    the env resolved it, so that an element's new value leaves the others where the request put
    them (``mass=20`` keeps the other bodies' share of 20 kg). Raises ``ValueError`` where the
    scalar also changes bodies that no name reaches."""
    env = env.unwrapped
    out = env.xi_request
    for param in per_element:
        if param in out and not isinstance(out[param], Mapping):
            unnamed = env.unnamed_bodies.get(param, 0)
            if unnamed:
                raise ValueError(
                    f"{param}.<body> cannot change over the scalar {param}={out[param]!r} of "
                    f"{env.spec.id if env.spec else type(env).__name__}: the scalar also sets "
                    f"{unnamed} unnamed bodies, which the per-body form cannot keep; schedule "
                    f"the scalar {param!r}, or make the env with {param} per body"
                )
            out[param] = dict(env.xi[param])
    return out


def _schedule_of(key: str, fields_: Mapping[str, Any]) -> Schedule:
    """A ``Schedule`` from a mapping of its fields (as ``asdict`` writes it)."""
    valid = [f.name for f in fields(Schedule)]
    unknown = set(fields_) - set(valid)
    missing = {"kind", "start", "min", "max"} - set(fields_)
    if unknown or missing:
        raise ValueError(f"the schedule for {key!r} is a mapping with keys {sorted(fields_)}; a "
                         f"Schedule's fields are {', '.join(valid)} (std optional)")
    return Schedule(**fields_)


class ScheduledXi(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """Physics that changes over time: each parameter follows its schedule, across episodes and,
    optionally, within them.

    ``schedules`` maps dotted keys (``"gravity"``, ``"mass"``, ``"damping.bthigh"``) to a
    ``Schedule`` (or a mapping of its fields, which is how the env's spec records it, so that
    ``env.spec.to_json()`` rebuilds it) or to a distribution (``Uniform``, ... : a fresh draw at
    each change). Every
    ``period`` episodes, at reset, each schedule takes its next value; with ``every_steps=N``
    each also takes its next value every N steps within an episode, on the live model. The
    current values are in ``info["xi"]`` of every reset and step.

    Two timings (``timing``):

    - ``"episodes"`` (the default): the first ``period`` episodes run at the start values, and the
      schedules move on at every ``period``-th reset after that. ``reset(seed=s)`` reseeds the
      wrapper's generator from ``s`` and restarts every schedule at its start, so the same seed
      and the same actions give the same values; a seed at every reset therefore keeps every
      schedule at its start.
    - ``"rwrl"``: RWRL's ``LoggingEnv.reset``: the schedules move on at every reset whose count
      (from 0) is a multiple of ``period``, the first included, so the first episode already runs
      one change past the start (RWRL's ``uniform`` never plays its start). A seed reseeds the
      generator only; the schedules and the count go on, as RWRL's never restart. This is the
      timing of ``perturb_spec`` (RWRL's name); the default keeps the start as a first, unchanged
      episode, the baseline a transfer study compares against.

    Reproducible either way: the same seeds and the same actions give the same values. Values are
    merged over the env's current request: the keywords it was made with and what wrappers inside
    this one set, so that wrappers stack (each changes only its own keys; ``info["xi"]`` holds
    all of them). A change that touches only gravity, damping,
    friction or mass edits the live model in place (``XiEnv.update_xi``); any other (``length``,
    ``density``) recompiles the model, at reset only: ``every_steps`` with such a key raises
    ``ValueError``.
    """

    def __init__(
        self,
        env: gym.Env,
        schedules: Mapping[str, Any],
        period: int = 1,
        every_steps: int | None = None,
        timing: str = "episodes",
    ) -> None:
        if isinstance(schedules, Mapping):
            schedules = {key: _schedule_of(key, s) if isinstance(s, Mapping) else s
                         for key, s in schedules.items()}
            recorded: Any = {key: asdict(s) if isinstance(s, Schedule) else s
                             for key, s in schedules.items()}
        else:
            recorded = schedules
        gym.utils.RecordConstructorArgs.__init__(
            self, schedules=recorded, period=period, every_steps=every_steps, timing=timing)
        if not isinstance(schedules, Mapping):
            raise ValueError(f"schedules must map parameter keys to schedules, got {schedules!r}")
        if timing not in TIMINGS:
            raise ValueError(f"timing must be one of {', '.join(TIMINGS)}, got {timing!r}")
        self.timing = timing
        super().__init__(env)
        if not hasattr(env.unwrapped, "update_xi"):
            raise ValueError(f"{env.unwrapped} has no settable physics (not an mvc_envs Xi env)")
        if not schedules:
            raise ValueError(f"{type(self).__name__} needs at least one schedule")
        if not (isinstance(period, int) and period >= 1):
            raise ValueError(f"period must be an int >= 1 (episodes), got {period!r}")
        if every_steps is not None:
            if not (isinstance(every_steps, int) and every_steps >= 1):
                raise ValueError(f"every_steps must be an int >= 1 or None, got {every_steps!r}")
            slow = [k for k in schedules if k.partition(".")[0] not in LIVE_PARAMS]
            if slow:
                raise ValueError(
                    f"{', '.join(slow)} cannot change within an episode (the model would be "
                    f"recompiled); live-editable: {', '.join(LIVE_PARAMS)}"
                )
        # A distribution is a schedule that draws afresh at every change.
        schedules = {key: _Draw(s) if hasattr(s, "sample") and not hasattr(s, "first") else s
                     for key, s in schedules.items()}
        for key, schedule in schedules.items():
            if not (hasattr(schedule, "first") and hasattr(schedule, "advance")):
                raise ValueError(f"schedule for {key!r} must be a Schedule or a distribution "
                                 f"(with .sample(rng)), got {schedule!r}")
            support = getattr(schedule, "support", None)
            if support is not None:  # caught here, not at a later reset
                check_support(key, *support, what=repr(getattr(schedule, "distribution", schedule)))
        self.schedules = schedules
        self._per_element = _per_element(list(schedules))
        self.period, self.every_steps = period, every_steps
        self._episode = self._steps = 0
        # Fail now, not at the first reset, if the keys do not fit the env; this also builds the
        # model once with every scheduled element, so that later changes can be live. The build
        # takes fixed first values, so that every instance edits the same compiled model.
        self._rng = np.random.default_rng([0, XI_STREAM])
        self._restart()
        self._apply()
        self._rng = np.random.default_rng()
        # Wrappers stacked on one env all see the same reset seed: each one below this adds a
        # stream, so that their draws are independent (a single wrapper keeps [seed, XI_STREAM]).
        inner, below = env, 0
        while isinstance(inner, gym.Wrapper):
            below += isinstance(inner, ScheduledXi)
            inner = inner.env
        self._stream = [XI_STREAM, below] if below else [XI_STREAM]

    @property
    def values(self) -> dict[str, Any]:
        """The current value of every scheduled key."""
        return dict(self._values)

    def _restart(self) -> None:
        firsts = {key: s.first(self._rng) for key, s in self.schedules.items()}
        self._values = {key: v for key, (v, _) in firsts.items()}
        self._directions = {key: d for key, (_, d) in firsts.items()}

    def _advance(self) -> None:
        for key, schedule in self.schedules.items():
            self._values[key], self._directions[key] = schedule.advance(
                self._values[key], self._directions[key], self._rng)

    def _apply(self) -> bool:
        # Over the env's current request, so that what other wrappers (an inner RandomizedXi)
        # or the env's keywords set stays, and only the scheduled keys change.
        base = _over_base(self.env, self._per_element)
        update = unflatten_xi(self._values)
        gravity = base.get("gravity")
        if gravity is not None and not _is_scalar(gravity) and _is_scalar(update.get("gravity")):
            # A scalar is the z-component; the request's x and y (a list, tuple or array) stay.
            update["gravity"] = [*(float(g) for g in list(gravity)[:2]), update["gravity"]]
        return self.env.unwrapped.update_xi(merge_xi(base, update), rebuild=True)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Take the schedules' values for this episode, apply them, then reset the env."""
        if seed is not None:
            self._rng = np.random.default_rng([seed, *self._stream])
            if self.timing == "episodes":
                self._episode = 0
        if self.timing == "rwrl":
            if self._episode == 0:
                self._restart()
            if self._episode % self.period == 0:
                self._advance()
        elif self._episode == 0:
            self._restart()
        elif self._episode % self.period == 0:
            self._advance()
        self._episode += 1
        self._steps = 0
        self._apply()
        obs, info = self.env.reset(seed=seed, options=options)
        return obs, self._info(info)

    def step(self, action: Any):
        """Step; every ``every_steps`` steps the schedules move on and the live model follows.

        The step that moves them returns the new values in ``info["xi"]``: the values of the
        physics from the next step on (this step's transition ran on the values before)."""
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.tick()
        return obs, reward, terminated, truncated, self._info(info)

    def tick(self) -> bool:
        """Count one step of the episode; every ``every_steps`` steps move the schedules on and
        edit the live model. Return whether they moved (the batched env, which steps the
        simulation itself, calls this for each sub-env's step)."""
        self._steps += 1
        if self.every_steps and self._steps % self.every_steps == 0:
            self._advance()
            self._apply()
            return True
        return False

    def _info(self, info: dict) -> dict:
        # An inner wrapper's keys stay beside this one's.
        return {**info, "xi": {**info.get("xi", {}), **self._values}}


def scheduled_values(env: gym.Env) -> dict[str, Any] | None:
    """What the ``ScheduledXi`` wrappers around ``env`` put in a step's ``info["xi"]`` (the
    inner ones' keys beside the outer ones'), or None where there are none."""
    layers = []
    while isinstance(env, gym.Wrapper):
        if isinstance(env, ScheduledXi):
            layers.append(env._values)
        env = env.env
    if not layers:
        return None
    return {k: v for values in reversed(layers) for k, v in values.items()}


class RandomizedXi(ScheduledXi):
    """Draw new physics parameters at each reset: a ``ScheduledXi`` whose every schedule is a
    fresh draw from a distribution, every episode.

    The draw is reproducible: ``reset(seed=s)`` reseeds the wrapper's generator from ``s``, so the
    same seed gives the same parameters (and, through the env, the same initial state). Drawn
    values are merged over the env's current request (its keywords, and what wrappers inside this
    one set) and must be valid for it; the draw
    is returned in ``info["xi"]`` (dotted keys), the full resolved set stays in
    ``env.unwrapped.xi``. Where every drawn parameter is live-editable (gravity, damping,
    friction, mass), a new draw edits the live model instead of recompiling it.
    """

    def __init__(self, env: gym.Env, distributions: Mapping[str, Any]) -> None:
        if not distributions:
            raise ValueError("RandomizedXi needs at least one distribution")
        for key, dist in distributions.items():
            if not hasattr(dist, "sample"):
                raise ValueError(f"distribution for {key!r} must have .sample(rng), got {dist!r}")
        gym.utils.RecordConstructorArgs.__init__(self, distributions=distributions)
        self.distributions = dict(distributions)
        super().__init__(env, self.distributions)


class XiObservation(gym.ObservationWrapper, gym.utils.RecordConstructorArgs):
    """Append the env's physics parameters, each divided by its default, to the observation.

    ``keys`` picks dotted entries of the resolved xi (``"mass.rod"``, ``"gravity"``) or whole
    parameters (``"damping"``); by default every entry of the env's own parameters (those every
    model has, as ``wind`` or ``solref``, only where ``keys`` names them). At default physics the
    appended part is all ones. Values are read again whenever the env's physics changed, at a
    reset or within an episode, so this composes with ``RandomizedXi`` and ``ScheduledXi`` (put
    it outside). The appended columns follow the order of ``keys`` (a whole parameter in its
    elements' order); ``columns`` names them, e.g. ``["mass.rod", "length.rod"]``.
    """

    def __init__(self, env: gym.Env, keys: Sequence[str] | None = None) -> None:
        gym.utils.RecordConstructorArgs.__init__(self, keys=keys)
        super().__init__(env)
        base = env.observation_space
        if not isinstance(base, gym.spaces.Box) or len(base.shape) != 1:
            raise ValueError(f"XiObservation needs a flat Box observation space, got {base}")
        defaults = _scalar_entries(env.unwrapped.default_xi)
        if keys is None:  # the env's own parameters; those every model has are named in keys
            self.keys = [k for k in defaults if k.partition(".")[0] not in UNIVERSAL]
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
        self._version = self.env.unwrapped.xi_version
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
        if self.env.unwrapped.xi_version != self._version:  # changed within the episode
            self._update()
        return np.concatenate([observation, self._xi])


def _scalar_entries(xi: Mapping[str, Any]) -> dict[str, float]:
    flat = {}
    for key, value in flatten_xi(xi).items():
        # A vector counts by its scalar form's component (gravity's z, wind's x, friction's
        # sliding, solref's time constant), so the entries do not change with its form.
        if isinstance(value, list):
            value = value[2] if key == "gravity" else value[0]
        flat[key] = value
    return flat


def make_vec(env_id: str, xis: Sequence[Mapping[str, Any]], **kwargs: Any) -> gym.vector.VectorEnv:
    """A vector env with one sub-env per xi, sub-env i being ``gym.make(env_id, **kwargs, **xi)``.

    A MuJoCo Xi id gives its batched form (``mvc_envs.batched.BatchedXiEnv``, all sub-envs
    stepped by ``mujoco.batch``; ``kwargs`` may then also hold its ``num_threads``, ``randomize``,
    ...); a dm_control id a ``SyncVectorEnv``. Every xi is checked before the vector env is
    returned: a bad one raises ``ValueError``.
    """
    if not xis:
        raise ValueError("make_vec needs at least one xi")
    from mvc_envs.registration import BatchedEntry

    if isinstance(gym.spec(env_id).vector_entry_point, BatchedEntry):
        from mvc_envs.batched import BatchedXiEnv

        return BatchedXiEnv(env_id, len(xis), xis=xis, **kwargs)
    return gym.vector.SyncVectorEnv(
        [lambda xi=dict(xi): gym.make(env_id, **{**kwargs, **xi}) for xi in xis]
    )


class ContextXi(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """Train on a split's contexts: at each reset, the physics of a new context (a complete point
    of the split's space, every axis not given at its default).

    ``split`` is a ``mvc_envs.splits.Split`` or a ``"FILE:NAME"`` (or ``"NAME"``, for the
    shipped file of this env's id). A split that trains on a distribution draws a context per
    episode; one that trains on a finite set takes one by its selector (round robin, random, or
    a user's function) and reports its index in ``info["context_id"]``; one that trains at the
    default physics keeps it. The draws and random choices come from the wrapper's generator,
    reseeded by ``reset(seed=s)`` as ``RandomizedXi``'s is (``[s, XI_STREAM]``), which also
    restarts the round robin: the same seed gives the same contexts. ``info["xi"]`` holds the
    context's axis values. Each context is applied over the request the env was made with.
    """

    def __init__(self, env: gym.Env, split: Any) -> None:
        gym.utils.RecordConstructorArgs.__init__(self, split=split if isinstance(split, str) else None)
        super().__init__(env)
        from mvc_envs.splits import Split, get, selector_function

        base = env.unwrapped
        if not hasattr(base, "update_xi"):
            raise ValueError(f"{base} has no settable physics (not an mvc_envs Xi env)")
        self.split = split if isinstance(split, Split) else get(str(split), None if ":" in str(split)
                                                               else getattr(env.spec, "id", None))
        self._select = selector_function(self.split.selector) if self.split.contexts else None
        self._made_with = base.xi_request
        self._default_xi = base.default_xi
        self._rng = np.random.default_rng([0, XI_STREAM])
        self._episode = 0
        self.context: dict[str, float] = {}
        """The current context's axis values."""
        self.context_id: int | None = None
        # Fail now, not at the first reset, if the split's axes do not fit the env.
        for context in (*self.split.contexts[:1], *self.split.test[:1]):
            base.update_xi(self._request(context), rebuild=True)
        base.update_xi(merge_xi(self._made_with, self.split.space.request({}, self._default_xi)),
                       rebuild=True)

    def _request(self, context: Mapping[str, float]) -> dict[str, Any]:
        return merge_xi(self._made_with, self.split.space.request(context, self._default_xi))

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Take this episode's context, apply it, then reset the env."""
        if seed is not None:
            self._rng = np.random.default_rng([seed, XI_STREAM])
            self._episode = 0
        split = self.split
        if split.contexts:
            self.context_id = int(self._select(self._rng, self._episode, split.contexts))
            if not 0 <= self.context_id < len(split.contexts):
                raise ValueError(f"selector {split.selector!r} chose {self.context_id}, not an index "
                                 f"of the {len(split.contexts)} training contexts")
            self.context = dict(split.contexts[self.context_id])
        elif split.distribution is not None:
            self.context = split.distribution.sample(self._rng)
        self._episode += 1
        self.env.unwrapped.update_xi(self._request(self.context), rebuild=True)
        obs, info = self.env.reset(seed=seed, options=options)
        return obs, self._info(info)

    def step(self, action: Any):
        """Step the env; the infos carry the context."""
        obs, reward, terminated, truncated, info = self.env.step(action)
        return obs, reward, terminated, truncated, self._info(info)

    def _info(self, info: dict) -> dict:
        out = {**info, "xi": {**info.get("xi", {}), **self.context}}
        if self.context_id is not None:
            out["context_id"] = self.context_id
        return out
