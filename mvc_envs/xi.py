"""Physics parameters ("xi"): what an env declares, how a request is checked, parsed and flattened.

A request is what a user passes to ``gym.make`` as keyword arguments::

    {"gravity": -20, "damping": {"bthigh": 12}, "mass": 2}

Each parameter has a *scalar form* (one number whose meaning the env documents: a total mass,
every robot joint's damping, ...) and, where it makes sense, a *mapping form* keyed by MJCF
element name. ``gravity`` takes the signed z-component, or a full 3-vector.

The resolved xi (``env.unwrapped.xi``) is always in mapping form, one entry per element, read back
from the compiled model, so it states exactly what the simulator runs with.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from numbers import Real
from typing import Any

import numpy as np

PARAMETERS: dict[str, str] = {
    "gravity": "m/s^2",
    "mass": "kg",
    "length": "m",
    "damping": "N*m*s/rad; N*s/m for slides",
    "density": "kg/m^3",
    "friction": "sliding coefficient",
}
"""Every physics parameter the family knows, with its unit."""

# Lower bounds: mass, length and density must be positive; damping and friction may be zero.
_POSITIVE = {"mass", "length", "density"}
_NON_NEGATIVE = {"damping", "friction"}


@dataclass(frozen=True, eq=False)  # compared and hashed by identity: one schema per env class
class PhysicsSchema:
    """What one env exposes of its model, and what the scalar forms mean.

    Element names valid in mapping forms are derived from these fields and the model itself:
    ``mass`` and ``density`` take any body that carries mass, ``friction`` any geom,
    ``damping`` the robot joints below, ``length`` the link bodies below.
    """

    params: tuple[str, ...]
    """Parameters this env accepts, a subset of ``PARAMETERS``."""
    mass_bodies: tuple[str, ...] = ()
    """Bodies whose total mass is the scalar ``mass``; a scalar scales all of them alike."""
    links: Mapping[str, str] = field(default_factory=dict)
    """Link -> its capsule geom, whose length is that link's ``length``. A link is named by its
    body, or by the geom itself where the body has no name (the Ant's lower legs)."""
    damping_joints: tuple[str, ...] = ()
    """The robot joints: the scalar ``damping`` sets all of them; root joints are not among them."""
    scalar_doc: Mapping[str, str] = field(default_factory=dict)
    """Parameter -> what its scalar form means for this env, where it differs from ``SCALAR_DOC``."""
    refused: Mapping[str, str] = field(default_factory=dict)
    """Parameter -> why it cannot change this env's physics; asking for it raises ``ValueError``."""
    passive_bodies: tuple[str, ...] = ()
    """Bodies whose mass never acts on the task (a target moved only by ``reset``): not offered."""
    length_bodies: tuple[str, ...] = ()
    """Link bodies the scalar ``length`` sets (default: every link)."""
    lift: tuple[str, str] | None = None
    """``(root body, reference)``: after a length edit the root body is raised or lowered so the
    reference (a site name, or ``""`` for the lowest point of the root's geoms) stays at its default
    height in the initial pose: a legged robot keeps standing on the floor."""

    def scalar_meaning(self, param: str) -> str:
        """What the scalar form of ``param`` means for this env (shown by ``mvc envs``)."""
        return self.scalar_doc.get(param, SCALAR_DOC.get(param, ""))


SCALAR_DOC = {
    "gravity": "z-component of gravity",
    "density": "density of every geom",
    "friction": "sliding friction of every geom (floor included)",
}
"""The scalar forms whose meaning is the same in every env."""


def _is_number(value: Any) -> bool:
    # float and int first: the abstract Real check costs a microsecond a call.
    kind = type(value)
    return kind is float or kind is int or (isinstance(value, Real) and kind is not bool) or (
        kind is np.ndarray and value.ndim == 0 and value.dtype.kind in "iuf")


def _check_value(param: str, value: Any, where: str) -> float:
    if not _is_number(value):
        raise ValueError(
            f"{where} must be a number, got {value!r} ({type(value).__name__})"
        )
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{where} must be finite, got {value}")
    if param in _POSITIVE and value <= 0:
        raise ValueError(f"{where} must be > 0 ({PARAMETERS[param]}), got {value}")
    if param in _NON_NEGATIVE and value < 0:
        raise ValueError(f"{where} must be >= 0 ({PARAMETERS[param]}), got {value}")
    return value


def check_support(param: str, low: float, high: float, what: str) -> None:
    """``ValueError`` where values in ``[low, high]`` (a distribution's or a schedule's range)
    fall outside what ``param`` may take (mass, length and density > 0, damping and friction
    >= 0), naming the parameter; ``param`` may be a dotted key (``damping.bthigh``)."""
    name = param.partition(".")[0]
    if name in _POSITIVE and low <= 0:
        raise ValueError(f"{param}: {what} reaches {low}, and {name} must be > 0 ({PARAMETERS[name]})")
    if name in _NON_NEGATIVE and low < 0:
        raise ValueError(f"{param}: {what} reaches {low}, and {name} must be >= 0 ({PARAMETERS[name]})")


def normalize_request(
    request: Mapping[str, Any], schema: PhysicsSchema, valid_names: Mapping[str, Iterable[str]], env: str
) -> dict[str, Any]:
    """Check a request against an env and return it with plain floats; raise ``ValueError`` if bad.

    ``valid_names`` maps each mapping-form parameter to the element names the model offers.
    ``None`` values mean "not given" and are dropped, so ``gym.make(id, mass=None)`` is the default.
    """
    clean: dict[str, Any] = {}
    for param, value in request.items():
        if value is None:
            continue
        if param in schema.refused:
            raise ValueError(f"{param} cannot change the physics of {env}: {schema.refused[param]}")
        if param not in schema.params:
            raise ValueError(
                f"unknown physics parameter {param!r} for {env}; valid: {', '.join(schema.params)}"
            )
        if _is_number(value):
            clean[param] = _check_value(param, value, param)
            continue
        if param == "gravity" and isinstance(value, Mapping):
            raise ValueError("gravity has no mapping form; give a number or a 3-vector")
        if param == "gravity":
            if isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
                raise ValueError(
                    f"gravity must be a number (the z-component) or a 3-vector, got {value!r}"
                )
            vector = list(value)
            if len(vector) != 3:
                raise ValueError(f"gravity as a vector needs 3 components, got {len(vector)}")
            clean[param] = [_check_value(param, v, f"gravity[{i}]") for i, v in enumerate(vector)]
        elif isinstance(value, Mapping):
            names = sorted(valid_names[param])
            entries = {}
            for name, v in value.items():
                if name not in names:
                    raise ValueError(
                        f"unknown {_element_kind(param)} {name!r} in {param} for {env}; "
                        f"valid: {', '.join(names)}"
                    )
                entries[name] = _check_value(param, v, f"{param}[{name!r}]")
            if entries:
                clean[param] = entries
        else:
            clean[param] = _check_value(param, value, param)
    if "mass" in clean and "density" in clean:
        raise ValueError(
            "mass and density both set the bodies' masses; pass one of them, not both (where a "
            "variant id sets one, e.g. ReacherXi-Hard-v0's density, pass the other as None: "
            "gym.make(id, mass=..., density=None))"
        )
    return clean


def _element_kind(param: str) -> str:
    return {"damping": "joint", "friction": "geom", "length": "link body"}.get(param, "body")


def parse_xi(assignments: Iterable[str]) -> dict[str, Any]:
    """Parse command-line assignments into a request: ``["mass=2", "damping.bthigh=12"]``.

    ``name=value`` sets a scalar form, ``name.element=value`` one entry of the mapping form,
    ``gravity=0,0,-9.81`` a vector. Names must be physics parameters (``PARAMETERS``); values
    are not range-checked here, nor the names against one env's schema: the env does that.
    """
    flat: dict[str, Any] = {}
    for text in assignments:
        key, sep, raw = text.partition("=")
        key, raw = key.strip(), raw.strip()
        if not sep or not key or not raw:
            raise ValueError(
                f"bad xi assignment {text!r}; expected NAME=VALUE or NAME.ELEMENT=VALUE, "
                "e.g. mass=2 or damping.bthigh=12"
            )
        try:
            value: Any = [float(v) for v in raw.split(",")] if "," in raw else float(raw)
        except ValueError:
            raise ValueError(f"bad xi value in {text!r}: {raw!r} is not a number") from None
        if key.partition(".")[0] not in PARAMETERS:
            raise ValueError(
                f"unknown physics parameter {key.partition('.')[0]!r} in {text!r}; "
                f"parameters: {', '.join(PARAMETERS)}"
            )
        flat[key] = value
    return unflatten_xi(flat)


def unflatten_xi(flat: Mapping[str, Any]) -> dict[str, Any]:
    """Turn dotted keys into mapping forms: ``{"damping.bthigh": 12} -> {"damping": {"bthigh": 12}}``."""
    nested: dict[str, Any] = {}
    for key, value in flat.items():
        param, dot, element = key.partition(".")
        if not dot:
            if isinstance(nested.get(param), dict):
                raise ValueError(f"{param!r} given both as a scalar and per element")
            nested[param] = value
            continue
        entries = nested.setdefault(param, {})
        if not isinstance(entries, dict):
            raise ValueError(f"{param!r} given both as a scalar and per element")
        entries[element] = value
    return nested


def flatten_xi(xi: Mapping[str, Any]) -> dict[str, Any]:
    """The inverse of ``unflatten_xi``: ``{"damping": {"bthigh": 12}} -> {"damping.bthigh": 12}``."""
    flat: dict[str, Any] = {}
    for param, value in xi.items():
        if isinstance(value, Mapping):
            flat.update({f"{param}.{name}": v for name, v in value.items()})
        else:
            flat[param] = value
    return flat


def same_physics(a: Mapping[str, Any] | None, b: Mapping[str, Any] | None,
                 rtol: float = 1e-9) -> bool:
    """Whether two resolved xi agree on every entry both hold (to ``rtol``). Entries only one
    holds (a parameter one version reads back and another refuses) say nothing of the physics;
    ``None`` (an env without settable physics) agrees with anything."""
    if a is None or b is None:
        return True
    a, b = flatten_xi(a), flatten_xi(b)
    return all(np.allclose(a[k], b[k], rtol=rtol, atol=0.0) for k in a.keys() & b.keys())


def merge_xi(base: Mapping[str, Any], update: Mapping[str, Any]) -> dict[str, Any]:
    """Combine two requests; ``update`` wins, entry by entry for mapping forms."""
    merged = {k: (dict(v) if isinstance(v, Mapping) else v) for k, v in base.items()}
    for param, value in update.items():
        if isinstance(value, Mapping) and isinstance(merged.get(param), dict):
            merged[param].update(value)
        else:
            merged[param] = dict(value) if isinstance(value, Mapping) else value
    return merged
