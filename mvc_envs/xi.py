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
    "friction": "coefficient (torsional, rolling: m)",
    "actuator_strength": "x default gear",
    "stiffness": "N*m/rad; N/m for slides",
    "armature": "kg*m^2; kg for slides",
    "solref": "s (and a damping ratio)",
    "wind": "m/s",
    "viscosity": "Pa*s",
    "medium_density": "kg/m^3",
    "timestep": "s",
}
"""Every physics parameter the family knows, with its unit."""

UNIVERSAL = ("actuator_strength", "stiffness", "armature", "solref", "wind", "viscosity",
             "medium_density", "timestep")
"""Parameters every MuJoCo model has, which every env takes unless its schema refuses them."""
VECTORS = {"gravity": 3, "wind": 3}
"""Parameters that are one vector for the model; the scalar form is one component of it
(gravity's z, wind's x), the others staying the model's own."""
ELEMENT_VECTORS = {"friction": 3, "solref": 2}
"""Parameters whose value per element may be a vector, as MuJoCo's field is; the scalar form is
its first component (sliding friction; the time constant), the others staying the element's."""
SCALAR_ONLY = frozenset({"viscosity", "medium_density", "timestep"})
"""Parameters of the whole model: one number, no mapping form."""
AIR_DENSITY = 1.204
"""kg/m^3 of air at 20 C: the medium a ``wind`` blows in where the request gives none (MuJoCo's
fluid forces act only through a medium of some density or viscosity)."""

# Lower bounds: mass, length, density, timestep and solref's components must be positive;
# damping, friction, strengths, stiffness, armature and the medium's may be zero.
_POSITIVE = {"mass", "length", "density", "timestep", "solref"}
_NON_NEGATIVE = {"damping", "friction", "actuator_strength", "stiffness", "armature", "viscosity",
                 "medium_density"}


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
    unreachable_geoms: tuple[str, ...] = ()
    """Geoms that could collide but that nothing can reach (ball_in_cup's ground, below the
    ball's reach): ``friction`` and ``solref`` do not offer them, as they would never act."""
    lift: tuple[str, str] | None = None
    """``(root body, reference)``: after a length edit the root body is raised or lowered so the
    reference (a site name, or ``""`` for the lowest point of the root's geoms) stays at its default
    height in the initial pose: a legged robot keeps standing on the floor."""

    def __post_init__(self) -> None:
        # Every model has these: the env takes them unless its schema refuses them. Contact
        # softness acts where friction does: where contacts are off, it is refused alike.
        if "friction" in self.refused and "solref" not in self.refused:
            object.__setattr__(self, "refused", {**self.refused, "solref": self.refused["friction"]})
        extra = tuple(p for p in UNIVERSAL if p not in self.params and p not in self.refused)
        object.__setattr__(self, "params", (*self.params, *extra))

    def scalar_meaning(self, param: str) -> str:
        """What the scalar form of ``param`` means for this env (shown by ``mvc envs``)."""
        return self.scalar_doc.get(param, SCALAR_DOC.get(param, ""))


SCALAR_DOC = {
    "gravity": "z-component of gravity",
    "density": "density of every geom",
    "friction": "sliding friction of every geom (floor included; or all three components)",
    "actuator_strength": "one factor on every actuator's gear (1: as built)",
    "stiffness": "stiffness of every robot joint",
    "armature": "armature of every robot joint",
    "solref": "contact time constant of every geom (floor included; or it and the damping ratio)",
    "wind": "x-component of the wind (or a 3-vector; in air unless a medium is given)",
    "viscosity": "viscosity of the medium",
    "medium_density": "density of the medium",
    "timestep": "simulation timestep (the env step keeps its duration)",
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
        width = ELEMENT_VECTORS.get(param)
        if _is_number(value) or (width and _is_vector(value)):
            clean[param] = _element_value(param, value, param, width)
            continue
        if param in VECTORS:
            if isinstance(value, Mapping) or not _is_vector(value):
                raise ValueError(f"{param} must be a number ({SCALAR_DOC[param]}) or a "
                                 f"{VECTORS[param]}-vector, got {value!r}")
            vector = list(value)
            if len(vector) != VECTORS[param]:
                raise ValueError(f"{param} as a vector needs {VECTORS[param]} components, got {len(vector)}")
            clean[param] = [_check_value(param, v, f"{param}[{i}]") for i, v in enumerate(vector)]
        elif param in SCALAR_ONLY:
            raise ValueError(f"{param} takes one number ({PARAMETERS[param]}), got {value!r}")
        elif isinstance(value, Mapping):
            names = sorted(valid_names[param])
            entries = {}
            for name, v in value.items():
                if name not in names:
                    raise ValueError(
                        f"unknown {_element_kind(param)} {name!r} in {param} for {env}; "
                        f"valid: {', '.join(names)}"
                    )
                entries[name] = _element_value(param, v, f"{param}[{name!r}]", width)
            if entries:
                clean[param] = entries
        else:
            clean[param] = _check_value(param, value, param)
    if "wind" in clean and "medium_density" not in clean and "viscosity" not in clean:
        clean["medium_density"] = AIR_DENSITY  # a wind blows in a medium: air, unless given
    if "mass" in clean and "density" in clean:
        raise ValueError(
            "mass and density both set the bodies' masses; pass one of them, not both (where a "
            "variant id sets one, e.g. ReacherXi-Hard-v0's density, pass the other as None: "
            "gym.make(id, mass=..., density=None))"
        )
    return clean


def _is_vector(value: Any) -> bool:
    return not isinstance(value, (str, bytes, Mapping)) and isinstance(value, Iterable)


def _element_value(param: str, value: Any, where: str, width: int | None) -> float | list[float]:
    """One element's value: a number, or (``ELEMENT_VECTORS``) a vector of ``width`` numbers."""
    if width is None or _is_number(value):
        return _check_value(param, value, where)
    vector = list(value) if _is_vector(value) else None
    if vector is None or len(vector) != width:
        raise ValueError(f"{where} must be a number or a {width}-vector ({PARAMETERS[param]}), "
                         f"got {value!r}")
    return [_check_value(param, v, f"{where}[{i}]") for i, v in enumerate(vector)]


def _element_kind(param: str) -> str:
    return {"damping": "joint", "stiffness": "joint", "armature": "joint", "friction": "geom",
            "solref": "geom", "length": "link body", "actuator_strength": "actuator"}.get(param, "body")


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
