"""Generalisation splits as data: a parameter space, and named train / test splits over it.

A split file is YAML, shipped with the package (``available()``) or a user's own::

    task: PendulumXi-v0
    reference: Packer et al. 2018, Table 1 (Pendulum)
    space:                                  # the axes, and their full range (the grid's)
      mass: {low: 0.5, high: 1.5, default: 1.0}     # absolute, in the parameter's unit
      damping: {low: 0.25, high: 4, log: true, relative: true}   # a factor of every default
    splits:
      extrapolation:                        # the kind, or any name with kind: <kind>
        train: {uniform: {mass: [0.75, 1.25]}}
        test: {grid: {mass: [0.5, 1.5, 6]}, outside: {mass: [0.75, 1.25]}}

An axis is a dotted key of the physics request (``mass``, ``damping.bthigh``). An absolute axis
takes the parameter's own values, and states its value at default physics (``default``); a
``relative`` axis multiplies every element's
default value (a damping factor of 2 doubles each joint's damping), and its default is 1. A
*context* gives a value to some axes; the others stay at their defaults, so every context is a
complete point of the space and contexts never leak into each other.

Training contexts (``train``) are one of:

- a distribution, drawn per episode from the env's seeded generator: per axis ``{uniform: [lo,
  hi]}``, ``{log_uniform: [lo, hi]}``, ``{normal: [mean, std]}`` or ``{categorical: [v, ...], p:
  [...]}``, and joint ones under ``joint:`` (``{axes: [a, b], normal: {mean: [..], cov: [[..]]}}``
  or ``{axes: [a, b], categorical: {values: [[..], ..], p: [..]}}``); draws are clipped to the
  space's range (a normal has no bounds of its own);
- a finite set of contexts (any of the test generators below), taken at each reset by
  ``selector``: ``round_robin`` (the default), ``random`` (seeded) or ``module:function``, called
  as ``function(rng, episode, contexts) -> index``; the index is ``info["context_id"]``.

Test contexts (``test``) are a fixed list: ``{grid: {axis: [lo, hi, n] | n}}`` (the product of
evenly spaced values, on a log scale for a ``log`` axis; ``n`` alone spans the space's range),
``{one_factor: {...}}`` (the same values, one axis at a time), ``{list: [{axis: v}, ...]}``, or
``{draws: n, seed: s}`` (n contexts drawn from the training distribution). Filters narrow a
generator: ``outside: {axis: [lo, hi]}`` keeps the contexts with some axis outside its interval,
``min_changed: k`` those with at least k axes off their defaults.

The kinds, and what loading checks of each:

- ``iid``: the test contexts are drawn from the training distribution;
- ``interpolation``: every test context lies inside the training range, and none is a training
  context (held out from it);
- ``extrapolation``: every test context lies outside the training range in some axis (Packer et
  al. 2018's train on "Random", test on "Extreme");
- ``combinatorial``: training contexts change at most one axis, test contexts at least two;
- ``grid``: a grid of test contexts, training at the default physics (``train`` may be omitted).

Each split has a content id (``Split.id``): a hash of its canonical form (task, the axes, the
training definition and the expanded test contexts), which every result records, so that two
results name the same split exactly when they were computed on the same contexts.
"""

from __future__ import annotations

import hashlib
import importlib
import itertools
import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from mvc_envs.xi import PARAMETERS, check_support, flatten_xi, unflatten_xi

SPLIT_DIR = Path(__file__).parent
KINDS = ("iid", "interpolation", "extrapolation", "combinatorial", "grid")
"""The kinds of split (Kirk et al.'s survey of zero-shot generalisation: independent and
identically distributed, interpolation, extrapolation, combinatorial; and a plain grid)."""
SELECTORS = ("round_robin", "random")
"""The built-in selectors of a finite training set (a ``module:function`` is the third kind)."""
_TOL = 1e-9


def available() -> list[str]:
    """Names of the split files shipped with the package (``pendulum``, ``halfcheetah``, ...)."""
    return sorted(p.stem for p in SPLIT_DIR.glob("*.yaml"))


@dataclass(frozen=True)
class Axis:
    """One parameter of a space: its range, its spacing, and whether it is a factor of defaults."""

    key: str
    low: float
    high: float
    log: bool = False
    relative: bool = False
    default: float | None = None
    """The value at default physics (1 for a relative axis; None: read from the env)."""

    def values(self, low: float, high: float, n: int) -> list[float]:
        """``n`` evenly spaced values from ``low`` to ``high`` (in log space for a log axis)."""
        if n == 1:
            return [float(low)]
        if self.log:
            return [float(v) for v in np.geomspace(low, high, n)]
        return [float(v) for v in np.linspace(low, high, n)]

    def record(self) -> dict[str, Any]:
        """The axis as data (its canonical form)."""
        return {"key": self.key, "low": self.low, "high": self.high, "log": self.log,
                "relative": self.relative, "default": self.default}


@dataclass(frozen=True)
class Space:
    """The axes of a split file, by key."""

    axes: dict[str, Axis]

    def default_of(self, key: str, default_xi: Mapping[str, Any] | None = None) -> float:
        """An axis's value at default physics."""
        axis = self.axes[key]
        if axis.relative:
            return 1.0
        if axis.default is not None:
            return axis.default
        value = _scalar_default(key, default_xi or {})
        if value is None:
            raise ValueError(f"axis {key!r} is absolute and its default is not one number in the "
                             "env's xi: give it as default: in the space")
        return value

    def request(self, context: Mapping[str, float], default_xi: Mapping[str, Any]) -> dict[str, Any]:
        """The ``gym.make`` keywords of a context: every axis of the space, at the context's
        value or its default; a relative axis multiplies every element's default. A parameter
        whose axes all sit at their defaults is ``None`` (the default physics, bit for bit, not
        the defaults read back and set again)."""
        flat: dict[str, Any] = {}
        moved: set[str] = set()
        for key, axis in self.axes.items():
            value = context.get(key)
            param, _, element = key.partition(".")
            default = self.default_of(key, default_xi)
            if value is not None and float(value) != default:
                moved.add(param)
            if not axis.relative:
                flat[key] = float(value) if value is not None else default
                continue
            factor = 1.0 if value is None else float(value)
            base = default_xi[param]
            if element:
                flat[key] = factor * base[element]
            elif isinstance(base, Mapping):
                flat.update({f"{param}.{name}": factor * v for name, v in base.items()})
            else:
                flat[key] = factor * (base[2] if isinstance(base, list) else base)
        request = unflatten_xi(flat)
        return {param: (value if param in moved else None) for param, value in request.items()}

    def changed(self, context: Mapping[str, float], default_xi: Mapping[str, Any] | None = None) -> int:
        """How many axes a context moves off their defaults."""
        return sum(1 for key, v in context.items()
                   if not math.isclose(v, self.default_of(key, default_xi), rel_tol=_TOL, abs_tol=_TOL))


def _scalar_default(key: str, default_xi: Mapping[str, Any]) -> float | None:
    """The scalar form's value at default physics: the number itself; for ``mass`` the total of
    its bodies (the scalar mass is the total); for another mapping, its elements' common value
    where they share one (the scalar form sets them all alike)."""
    value = flatten_xi(default_xi).get(key) if "." in key else default_xi.get(key)
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, list):  # a gravity vector: its z-component
        return float(value[2])
    if isinstance(value, Mapping) and value:
        if key == "mass":
            return float(sum(value.values()))
        if len(set(value.values())) == 1:
            return float(next(iter(value.values())))
    return None


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{where} must be a finite number, got {value!r}")
    return float(value)


def _interval(value: Any, where: str) -> tuple[float, float]:
    if not isinstance(value, Sequence) or isinstance(value, str) or len(value) != 2:
        raise ValueError(f"{where} must be [low, high], got {value!r}")
    low, high = (_number(v, where) for v in value)
    if not low < high:
        raise ValueError(f"{where} needs low < high, got [{low}, {high}]")
    return low, high


def _parse_axis(key: Any, entry: Any, where: str, require_default: bool = True) -> Axis:
    if not isinstance(key, str) or key.partition(".")[0] not in PARAMETERS:
        raise ValueError(f"{where}: unknown parameter {key!r}; parameters: {', '.join(PARAMETERS)}")
    if not isinstance(entry, Mapping) or set(entry) - {"low", "high", "log", "relative", "default"}:
        raise ValueError(f"{where}: axis {key!r} must be a mapping with low, high and optionally "
                         "log, relative, default")
    low, high = _interval([entry.get("low"), entry.get("high")], f"{where}: axis {key!r}")
    log, relative = bool(entry.get("log", False)), bool(entry.get("relative", False))
    if log and low <= 0:
        raise ValueError(f"{where}: axis {key!r} is log-spaced and needs low > 0, got {low}")
    if relative:
        if low <= 0:
            raise ValueError(f"{where}: axis {key!r} is a factor of the defaults and needs low > 0")
    else:
        check_support(key, low, high, f"axis range [{low}, {high}]")
    default = entry.get("default")
    if default is not None:
        default = _number(default, f"{where}: default of {key!r}")
        if relative:
            raise ValueError(f"{where}: relative axis {key!r} has default 1; drop its default:")
    elif not relative and require_default:
        raise ValueError(f"{where}: absolute axis {key!r} needs its value at default physics "
                         "(default:)")
    return Axis(key, low, high, log, relative, default)


# --- distributions ---------------------------------------------------------------------------

@dataclass(frozen=True)
class Distribution:
    """Training contexts drawn per episode: independent per axis, or jointly over several."""

    factors: tuple[tuple[tuple[str, ...], str, Any], ...]
    """``(axes, kind, parameters)`` of each factor: ``uniform``/``log_uniform`` (low, high),
    ``normal`` (mean, std, or a mean vector and a covariance), ``categorical`` (values, p)."""
    space: Space

    def sample(self, rng: np.random.Generator) -> dict[str, float]:
        """One context."""
        out: dict[str, float] = {}
        for axes, kind, params in self.factors:
            if kind == "uniform":
                values = [rng.uniform(*params)]
            elif kind == "log_uniform":
                values = [math.exp(rng.uniform(math.log(params[0]), math.log(params[1])))]
            elif kind == "normal" and len(axes) == 1:
                values = [rng.normal(*params)]
            elif kind == "normal":
                values = list(rng.multivariate_normal(params[0], params[1]))
            else:  # categorical
                choice = params[0][int(rng.choice(len(params[0]), p=params[1]))]
                values = list(choice) if len(axes) > 1 else [choice]
            for key, value in zip(axes, values, strict=True):
                axis = self.space.axes[key]
                out[key] = float(min(max(value, axis.low), axis.high))
        return out

    def box(self) -> dict[str, tuple[float, float]]:
        """The smallest and largest value of each axis it draws."""
        out = {}
        for axes, kind, params in self.factors:
            for i, key in enumerate(axes):
                axis = self.space.axes[key]
                if kind in ("uniform", "log_uniform"):
                    out[key] = params
                elif kind == "normal":
                    out[key] = (axis.low, axis.high)
                else:
                    column = [v[i] if len(axes) > 1 else v for v in params[0]]
                    out[key] = (min(column), max(column))
        return out

    def record(self) -> list[Any]:
        """The distribution as data (its canonical form)."""
        return [[list(axes), kind, _plain(params)] for axes, kind, params in self.factors]


def _plain(value: Any) -> Any:
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_plain(v) for v in value]
    return float(value) if isinstance(value, (int, float, np.floating)) else value


def _parse_distribution(data: Mapping[str, Any], space: Space, where: str) -> Distribution:
    factors: list[tuple[tuple[str, ...], str, Any]] = []

    def axis_of(key: Any) -> Axis:
        if key not in space.axes:
            raise ValueError(f"{where}: unknown axis {key!r}; the space's axes: {', '.join(space.axes)}")
        return space.axes[key]

    for kind, entries in data.items():
        if kind == "joint":
            if not isinstance(entries, list):
                raise ValueError(f"{where}: joint must be a list of {{axes, normal | categorical}}")
            for entry in entries:
                factors.append(_joint_factor(entry, axis_of, where))
            continue
        if kind not in ("uniform", "log_uniform", "normal", "categorical"):
            raise ValueError(f"{where}: unknown distribution {kind!r}; valid: uniform, log_uniform, "
                             "normal, categorical, joint")
        if not isinstance(entries, Mapping) or not entries:
            raise ValueError(f"{where}: {kind} must map axes to their parameters")
        for key, params in entries.items():
            axis = axis_of(key)
            at = f"{where}: {kind} of {key!r}"
            if kind == "categorical":
                values, p = _categorical(params, at, 1)
                factors.append(((key,), kind, (values, p)))
                for v in values:
                    _inside(axis, v, at)
                continue
            a, b = (_interval(params, at) if kind != "normal" else
                    tuple(_number(v, at) for v in (params if isinstance(params, list) and len(params) == 2
                                                   else _bad(at, "[mean, std]"))))
            if kind == "normal":
                if b <= 0:
                    raise ValueError(f"{at}: std must be > 0, got {b}")
                _inside(axis, a, at)
            else:
                if kind == "log_uniform" and a <= 0:
                    raise ValueError(f"{at}: log_uniform needs low > 0, got {a}")
                _inside(axis, a, at)
                _inside(axis, b, at)
            factors.append(((key,), kind, (a, b)))
    keys = [k for axes, _, _ in factors for k in axes]
    twice = sorted({k for k in keys if keys.count(k) > 1})
    if twice:
        raise ValueError(f"{where}: {', '.join(twice)} drawn by more than one distribution")
    if not factors:
        raise ValueError(f"{where}: the distribution draws nothing")
    return Distribution(tuple(factors), space)


def _bad(where: str, expected: str) -> Any:
    raise ValueError(f"{where} must be {expected}")


def _categorical(params: Any, where: str, width: int) -> tuple[list[Any], list[float]]:
    values = params.get("values") if isinstance(params, Mapping) else params
    p = params.get("p") if isinstance(params, Mapping) else None
    if not isinstance(values, list) or not values:
        raise ValueError(f"{where}: categorical needs a non-empty list of values")
    for v in values:
        row = v if width > 1 else [v]
        if not isinstance(row, list) or len(row) != width:
            raise ValueError(f"{where}: each value must have {width} components, got {v!r}")
        for x in row:
            _number(x, where)
    if p is None:
        p = [1.0 / len(values)] * len(values)
    if not isinstance(p, list) or len(p) != len(values) or any(_number(x, where) < 0 for x in p) \
            or not math.isclose(sum(p), 1.0, rel_tol=1e-6):
        raise ValueError(f"{where}: p must be {len(values)} non-negative numbers summing to 1")
    return values, [float(x) for x in p]


def _joint_factor(entry: Any, axis_of: Callable[[Any], Axis], where: str
                  ) -> tuple[tuple[str, ...], str, Any]:
    if not isinstance(entry, Mapping) or "axes" not in entry or len(entry) != 2:
        raise ValueError(f"{where}: a joint distribution is {{axes: [...], normal: ... | categorical: ...}}")
    axes = entry["axes"]
    if not isinstance(axes, list) or len(axes) < 2 or len(set(axes)) != len(axes):
        raise ValueError(f"{where}: a joint distribution needs at least two distinct axes")
    for key in axes:
        axis_of(key)
    kind = next(k for k in entry if k != "axes")
    at = f"{where}: joint {kind} of {axes}"
    if kind == "normal":
        spec = entry[kind]
        mean = np.asarray(spec.get("mean") if isinstance(spec, Mapping) else None, dtype=float)
        cov = np.asarray(spec.get("cov") if isinstance(spec, Mapping) else None, dtype=float)
        if mean.shape != (len(axes),) or cov.shape != (len(axes), len(axes)):
            raise ValueError(f"{at}: needs mean ({len(axes)}) and cov ({len(axes)}x{len(axes)})")
        if not np.allclose(cov, cov.T) or np.linalg.eigvalsh(cov).min() < -1e-12:
            raise ValueError(f"{at}: cov must be symmetric positive semi-definite")
        for key, m in zip(axes, mean, strict=True):
            _inside(axis_of(key), float(m), at)
        return tuple(axes), "normal", (mean.tolist(), cov.tolist())
    if kind == "categorical":
        values, p = _categorical(entry[kind], at, len(axes))
        for row in values:
            for key, v in zip(axes, row, strict=True):
                _inside(axis_of(key), v, at)
        return tuple(axes), "categorical", ([[float(x) for x in row] for row in values], p)
    raise ValueError(f"{at}: a joint distribution is normal or categorical")


def _inside(axis: Axis, value: float, where: str) -> None:
    if not axis.low - _TOL <= value <= axis.high + _TOL:
        raise ValueError(f"{where}: {value} is outside the space's range of {axis.key!r} "
                         f"[{axis.low}, {axis.high}]")


# --- context sets ----------------------------------------------------------------------------

def _axis_values(axis: Axis, spec: Any, where: str) -> list[float]:
    if isinstance(spec, int) and not isinstance(spec, bool):
        low, high, n = axis.low, axis.high, spec
    elif isinstance(spec, list) and len(spec) == 3:
        low, high = _interval(spec[:2], where)
        n = spec[2]
    else:
        raise ValueError(f"{where}: {axis.key!r} takes n or [low, high, n], got {spec!r}")
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise ValueError(f"{where}: {axis.key!r} needs a whole number of points >= 1, got {n!r}")
    _inside(axis, low, where)
    _inside(axis, high, where)
    return axis.values(low, high, n)


def _contexts(data: Any, space: Space, where: str, train: Distribution | None
              ) -> list[dict[str, float]]:
    if not isinstance(data, Mapping):
        raise ValueError(f"{where} must be a mapping with one of grid, one_factor, list, draws")
    generators = [k for k in ("grid", "one_factor", "list", "draws") if k in data]
    unknown = set(data) - {"grid", "one_factor", "list", "draws", "seed", "outside", "min_changed",
                           "selector"}
    if unknown or len(generators) != 1:
        raise ValueError(f"{where} must have exactly one of grid, one_factor, list, draws (and "
                         f"optionally seed, outside, min_changed), got {sorted(data)}")
    kind = generators[0]
    spec = data[kind]
    if kind in ("grid", "one_factor"):
        if not isinstance(spec, Mapping) or not spec:
            raise ValueError(f"{where}: {kind} must map axes to n or [low, high, n]")
        columns = {}
        for key, axis_spec in spec.items():
            if key not in space.axes:
                raise ValueError(f"{where}: unknown axis {key!r}; the space's axes: {', '.join(space.axes)}")
            columns[key] = _axis_values(space.axes[key], axis_spec, where)
        if kind == "grid":
            contexts = [dict(zip(columns, point, strict=True))
                        for point in itertools.product(*columns.values())]
        else:
            contexts = [{key: v} for key, values in columns.items() for v in values]
    elif kind == "list":
        if not isinstance(spec, list) or not spec:
            raise ValueError(f"{where}: list must be a non-empty list of contexts")
        contexts = []
        for entry in spec:
            if not isinstance(entry, Mapping):
                raise ValueError(f"{where}: each context must map axes to values, got {entry!r}")
            for key, v in entry.items():
                if key not in space.axes:
                    raise ValueError(f"{where}: unknown axis {key!r}; the space's axes: "
                                     f"{', '.join(space.axes)}")
                _inside(space.axes[key], _number(v, f"{where}: {key}"), where)
            contexts.append({k: float(v) for k, v in entry.items()})
    else:
        if train is None:
            raise ValueError(f"{where}: draws need a training distribution to draw from")
        if not isinstance(spec, int) or isinstance(spec, bool) or spec < 1:
            raise ValueError(f"{where}: draws must be a whole number >= 1, got {spec!r}")
        rng = np.random.default_rng(int(data.get("seed", 0)))
        contexts = [train.sample(rng) for _ in range(spec)]
    if "outside" in data:
        box = {key: _interval(v, f"{where}: outside {key!r}") for key, v in data["outside"].items()}
        for key in box:
            if key not in space.axes:
                raise ValueError(f"{where}: unknown axis {key!r} in outside")
        contexts = [c for c in contexts if _outside(c, box, space)]
    if "min_changed" in data:
        k = data["min_changed"]
        contexts = [c for c in contexts if space.changed(c) >= k]
    if not contexts:
        raise ValueError(f"{where}: no context is left")
    return contexts


def _outside(context: Mapping[str, float], box: Mapping[str, tuple[float, float]], space: Space) -> bool:
    return any(not low - _TOL <= context.get(key, space.default_of(key)) <= high + _TOL
               for key, (low, high) in box.items())


# --- splits ----------------------------------------------------------------------------------

@dataclass(frozen=True)
class Split:
    """One named split: how training contexts are drawn or chosen, and the fixed test contexts."""

    task: str
    name: str
    kind: str
    space: Space
    test: tuple[dict[str, float], ...]
    distribution: Distribution | None = None
    contexts: tuple[dict[str, float], ...] = ()
    """The finite training set, where training takes named contexts."""
    selector: str = "round_robin"
    file: str = ""
    reference: str = ""
    id: str = field(default="", compare=False)

    @property
    def axes(self) -> list[str]:
        """The axes this split moves (those of the space it uses), in the space's order."""
        used = {k for c in (*self.test, *self.contexts) for k in c}
        if self.distribution is not None:
            used |= {k for axes, _, _ in self.distribution.factors for k in axes}
        return [k for k in self.space.axes if k in used]

    def training_box(self) -> dict[str, tuple[float, float]]:
        """Per axis, the smallest and largest training value (the default where training leaves
        the axis alone)."""
        if self.distribution is not None:
            box = self.distribution.box()
        else:
            box = {}
            for c in self.contexts:
                for key, v in c.items():
                    low, high = box.get(key, (v, v))
                    box[key] = (min(low, v), max(high, v))
        return box

    def training_contexts(self, n: int = 20, seed: int = 0) -> list[dict[str, float]]:
        """Contexts to evaluate training performance on: the finite set, or ``n`` draws of the
        distribution (seeded), or the default context where training is at default physics."""
        if self.contexts:
            return [dict(c) for c in self.contexts]
        if self.distribution is not None:
            rng = np.random.default_rng(seed)
            return [self.distribution.sample(rng) for _ in range(n)]
        return [{}]

    def record(self) -> dict[str, Any]:
        """What a result records of the split."""
        return {"file": self.file, "name": self.name, "kind": self.kind, "id": self.id,
                "task": self.task}

    def canonical(self) -> dict[str, Any]:
        """The split's canonical form, whose hash is its id."""
        return {
            "task": self.task, "kind": self.kind,
            "axes": [self.space.axes[k].record() for k in self.space.axes],
            "train": (self.distribution.record() if self.distribution is not None else
                      {"contexts": [_sorted(c) for c in self.contexts], "selector": self.selector}),
            "test": [_sorted(c) for c in self.test],
        }


def _sorted(context: Mapping[str, float]) -> dict[str, float]:
    return {k: float(context[k]) for k in sorted(context)}


def content_id(data: Any) -> str:
    """The first 12 hex digits of the SHA-256 of ``data``'s canonical JSON."""
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def _check_kind(split: Split, where: str) -> None:
    box = split.training_box()
    space = split.space

    def inside(c: Mapping[str, float]) -> bool:
        return not _outside(c, box, space)

    if split.kind == "iid" and split.distribution is None:
        raise ValueError(f"{where}: an iid split trains on a distribution (its test contexts are "
                         "draws of it)")
    if split.kind == "interpolation":
        train = [_sorted(c) for c in split.contexts]
        for c in split.test:
            if not inside(c):
                raise ValueError(f"{where}: test context {c} lies outside the training range {box}")
            if _sorted(c) in train:
                raise ValueError(f"{where}: test context {c} is a training context (not held out)")
    if split.kind == "extrapolation":
        for c in split.test:
            if inside(c):
                raise ValueError(f"{where}: test context {c} lies inside the training range {box}")
    if split.kind == "combinatorial":
        if split.distribution is not None or any(space.changed(c) > 1 for c in split.contexts):
            raise ValueError(f"{where}: a combinatorial split trains on contexts that change one "
                             "axis each (one_factor)")
        if any(space.changed(c) < 2 for c in split.test):
            raise ValueError(f"{where}: a combinatorial split tests on contexts that change at "
                             "least two axes (min_changed: 2)")


def parse(data: Any, origin: str = "<split file>") -> dict[str, Split]:
    """The splits of an already-loaded split file, by name, each checked against its kind."""
    import gymnasium as gym

    from mvc_envs.making import registered_xi  # noqa: F401  (registers the ids)

    where = f"split file {origin}"
    if not isinstance(data, Mapping):
        raise ValueError(f"{where}: the top level must be a mapping with task, space and splits")
    unknown = set(data) - {"task", "description", "reference", "space", "splits"}
    if unknown:
        raise ValueError(f"{where}: unknown keys {sorted(unknown)}; valid: task, description, "
                         "reference, space, splits")
    task = data.get("task")
    if not isinstance(task, str) or task not in gym.registry:
        raise ValueError(f"{where}: task {task!r} is not a registered env id")
    if not isinstance(data.get("space"), Mapping) or not data["space"]:
        raise ValueError(f"{where}: space must map parameters to {{low, high, ...}}")
    space = Space({key: _parse_axis(key, entry, where) for key, entry in data["space"].items()})
    if not isinstance(data.get("splits"), Mapping) or not data["splits"]:
        raise ValueError(f"{where}: splits must map names to {{train, test}}")
    splits = {}
    for name, entry in data["splits"].items():
        at = f"{where}: split {name!r}"
        if not isinstance(entry, Mapping) or "test" not in entry or set(entry) - {"kind", "train", "test"}:
            raise ValueError(f"{at} must be a mapping with test, and optionally kind and train")
        kind = entry.get("kind", name)
        if kind not in KINDS:
            raise ValueError(f"{at}: unknown kind {kind!r}; valid: {', '.join(KINDS)}")
        train = entry.get("train") or {}
        distribution, contexts, selector = None, (), "round_robin"
        if not isinstance(train, Mapping):
            raise ValueError(f"{at}: train must be a mapping")
        if any(k in train for k in ("grid", "one_factor", "list", "draws")):
            contexts = tuple(_contexts(train, space, f"{at}: train", None))
            selector = train.get("selector", "round_robin")
            if selector not in SELECTORS and ":" not in str(selector):
                raise ValueError(f"{at}: selector must be round_robin, random or module:function, "
                                 f"got {selector!r}")
        elif train:
            distribution = _parse_distribution(train, space, f"{at}: train")
        test = tuple(_contexts(entry["test"], space, f"{at}: test", distribution))
        split = Split(task, str(name), kind, space, test, distribution, contexts, str(selector),
                      file=origin, reference=str(data.get("reference", "")))
        _check_kind(split, at)
        object.__setattr__(split, "id", content_id(split.canonical()))
        splits[str(name)] = split
    return splits


def load_file(name_or_path: str | Path) -> dict[str, Split]:
    """The splits of a shipped split file (``"pendulum"``) or of a YAML file by path."""
    from mvc_envs.making import read_yaml_file

    data = read_yaml_file(name_or_path, SPLIT_DIR, available(), "split")
    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        path = SPLIT_DIR / f"{name_or_path}.yaml"
    return parse(data, origin=str(path) if path.parent != SPLIT_DIR else path.stem)


def for_task(env_id: str) -> str | None:
    """The shipped split file whose task is ``env_id``, if any."""
    for name in available():
        data = yaml.safe_load((SPLIT_DIR / f"{name}.yaml").read_text())
        if data.get("task") == env_id:
            return name
    return None


def get(split: str, env_id: str | None = None) -> Split:
    """A split by name: ``FILE:NAME`` (a shipped file's name or a YAML path, then the split), or
    ``NAME`` alone for the shipped file of ``env_id``'s task. ``ValueError`` naming what is
    valid otherwise, and where the split's task is not ``env_id``."""
    file, sep, name = split.rpartition(":")
    if not sep:
        file, name = (for_task(env_id) if env_id else None), split
        if file is None:
            shipped = ", ".join(available())
            raise ValueError(f"no shipped split file for {env_id}: give FILE:NAME (shipped files: "
                             f"{shipped}, or a .yaml path)")
    splits = load_file(file)
    if name not in splits:
        raise ValueError(f"split file {file} has no split {name!r}; valid: {', '.join(splits)}")
    chosen = splits[name]
    if env_id is not None and chosen.task != env_id:
        raise ValueError(f"split {file}:{name} is for {chosen.task}, not {env_id}")
    return chosen


def grid_split(task: str, specs: Sequence[str], default_xi: Mapping[str, Any] | None = None) -> Split:
    """A grid split from ``P=LO:HI:N[:log][:relative]`` texts (``mvc sweep --grid``), training at
    the default physics. ``ValueError`` naming the bad text."""
    axes, grid = {}, {}
    for text in specs:
        key, sep, rest = text.partition("=")
        parts = rest.split(":")
        if not sep or len(parts) < 3 or set(parts[3:]) - {"log", "relative"}:
            raise ValueError(f"bad --grid {text!r}; expected P=LO:HI:N[:log][:relative], e.g. "
                             "gravity=-20:-5:9 or damping=0.25:4:9:log:relative")
        try:
            low, high = float(parts[0]), float(parts[1])
            n = int(parts[2])
        except ValueError:
            raise ValueError(f"bad --grid {text!r}: LO and HI must be numbers and N a whole "
                             "number") from None
        if n < 1:
            raise ValueError(f"--grid {text!r}: N must be >= 1, got {n}")
        if key in axes:
            raise ValueError(f"--grid {key!r} is given twice")
        relative = "relative" in parts[3:]
        default = None if relative else _scalar_default(key, default_xi or {})
        axes[key] = _parse_axis(key, {"low": low, "high": high, "log": "log" in parts[3:],
                                      "relative": relative, "default": default},
                                f"--grid {text!r}", require_default=False)
        grid[key] = n
    if not axes:
        raise ValueError("--grid needs at least one P=LO:HI:N")
    space = Space(axes)
    test = tuple(_contexts({"grid": grid}, space, "--grid", None))
    split = Split(task, "grid", "grid", space, test, file="--grid")
    object.__setattr__(split, "id", content_id(split.canonical()))
    return split


def selector_function(selector: str) -> Callable[[np.random.Generator, int, Sequence[Any]], int]:
    """The function a finite training set's ``selector`` names."""
    if selector == "round_robin":
        return lambda rng, episode, contexts: episode % len(contexts)
    if selector == "random":
        return lambda rng, episode, contexts: int(rng.integers(len(contexts)))
    module, _, name = selector.partition(":")
    try:
        function = getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError) as exc:
        raise ValueError(f"selector {selector!r}: {exc}") from None
    if not callable(function):
        raise ValueError(f"selector {selector!r} is not callable")
    return function
