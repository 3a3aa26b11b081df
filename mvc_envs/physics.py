"""The model edit: xi -> MjSpec edits -> MjModel, and the model -> resolved xi read-back.

One code path serves every env: an env hands over its MJCF file, its ``PhysicsSchema`` and a
checked request; ``build_model`` edits the spec (one small function per kind of edit) and compiles
it in memory. Models are never round-tripped through ``spec.to_xml()``, which is lossy.

An empty request leaves the spec untouched, so the compiled model is the reference model bit for
bit. A model whose compiler rescales masses (``settotalmass``, as in ``half_cheetah.xml``) keeps
that rescaling unless masses are edited; then the rescaling is folded into the geom densities
first (the cheetah's effective density is about 661 kg/m^3) so that the edit really holds.
"""

from __future__ import annotations

import functools
import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from mvc_envs.xi import PhysicsSchema, normalize_request

_SETTOTALMASS_WARNING = ".*settotalmass.*deprecated.*"


def compile_spec(spec: mujoco.MjSpec) -> mujoco.MjModel:
    """Compile a spec in memory, silencing MuJoCo's deprecation notice for ``settotalmass``."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=_SETTOTALMASS_WARNING)
        return spec.compile()


@dataclass(frozen=True)
class ModelFacts:
    """What an unedited model offers, computed once per (file, schema) and cached."""

    names: dict[str, tuple[str, ...]]
    """Parameter -> element names valid in its mapping form."""
    default_masses: dict[str, float]
    """Body -> compiled mass (after any ``settotalmass`` rescaling)."""
    total_mass_scale: float
    """Factor the compiler's ``settotalmass`` applies to every mass (1.0 when absent)."""
    gravity_xy: tuple[float, float]
    """The model's own x and y gravity components, kept when a scalar gravity is given."""
    default_xi: dict[str, Any]


def _mass_bodies(spec: mujoco.MjSpec) -> list[mujoco.MjsBody]:
    return [b for b in spec.bodies if b.name != "world" and (b.geoms or b.explicitinertial)]


@functools.cache
def model_facts(path: str, schema: PhysicsSchema) -> ModelFacts:
    """Read defaults and valid element names from the unedited model at ``path``."""
    spec = mujoco.MjSpec.from_file(path)
    model = compile_spec(spec)
    scale = 1.0
    if spec.compiler.settotalmass > 0:
        raw = mujoco.MjSpec.from_file(path)
        raw.compiler.settotalmass = -1
        scale = spec.compiler.settotalmass / float(compile_spec(raw).body_mass.sum())
    bodies = [b.name for b in _mass_bodies(spec)]
    names = {
        "mass": tuple(bodies),
        "density": tuple(b.name for b in _mass_bodies(spec) if b.geoms and not b.explicitinertial),
        "damping": schema.damping_joints,
        "friction": tuple(g.name for g in spec.geoms if g.name),
        "length": tuple(schema.links),
    }
    gravity_xy = (float(model.opt.gravity[0]), float(model.opt.gravity[1]))
    return ModelFacts(
        names=names,
        default_masses={b: float(model.body(b).mass[0]) for b in bodies},
        total_mass_scale=scale,
        gravity_xy=gravity_xy,
        default_xi=read_xi(spec, model, schema, names, gravity_xy, scale),
    )


# --- one small function per kind of edit ---------------------------------------------------------


def set_gravity(spec: mujoco.MjSpec, gravity: float | list[float]) -> None:
    """Set gravity: a number replaces only the z-component (other components are kept)."""
    if isinstance(gravity, list):
        spec.option.gravity = gravity
    else:
        spec.option.gravity = [spec.option.gravity[0], spec.option.gravity[1], gravity]


def set_damping(spec: mujoco.MjSpec, damping: Mapping[str, float]) -> None:
    """Set each named joint's damping (MuJoCo 4 stores damping as a 3-vector)."""
    for name, value in damping.items():
        spec.joint(name).damping = [value, 0.0, 0.0]


def set_friction(spec: mujoco.MjSpec, friction: Mapping[str, float]) -> None:
    """Set each named geom's sliding friction, keeping torsional and rolling friction."""
    for name, value in friction.items():
        geom = spec.geom(name)
        geom.friction = [value, geom.friction[1], geom.friction[2]]


def set_length(spec: mujoco.MjSpec, lengths: Mapping[str, float], links: Mapping[str, str]) -> None:
    """Stretch link bodies to new lengths, moving what hangs off their far end along with it.

    The link geom's ``fromto`` end moves along the link; child bodies, sites and the body's geoms
    centred on that end are shifted by the same displacement so the model stays connected.
    Geom-derived inertia follows from the new geometry; an explicit inertial is rescaled as a
    uniform rod (centre of mass x f, inertia x f^2).
    """
    for body_name, length in lengths.items():
        body = spec.body(body_name)
        fromto = np.array(spec.geom(links[body_name]).fromto, dtype=float)
        start, end = fromto[:3], fromto[3:]
        factor = length / float(np.linalg.norm(end - start))
        shift = (factor - 1.0) * (end - start)
        spec.geom(links[body_name]).fromto = np.concatenate([start, start + factor * (end - start)])
        for child in body.bodies:
            child.pos = np.asarray(child.pos) + shift
        for site in body.sites:
            site.pos = np.asarray(site.pos) + shift
        for geom in body.geoms:
            # A geom centred on the far end (the dm_control pendulum's bob) hangs off it too.
            if geom.name != links[body_name] and np.allclose(geom.pos, end):
                geom.pos = np.asarray(geom.pos) + shift
        if body.explicitinertial:
            body.ipos = np.asarray(body.ipos) * factor
            body.inertia = np.asarray(body.inertia) * factor**2


def scale_mass(spec: mujoco.MjSpec, factors: Mapping[str, float]) -> None:
    """Multiply each named body's mass and inertia by a factor, through its geoms or inertial."""
    for name, factor in factors.items():
        body = spec.body(name)
        if body.explicitinertial:
            body.mass = body.mass * factor
            body.inertia = np.asarray(body.inertia) * factor
            continue
        for geom in body.geoms:
            if math.isnan(geom.mass):
                geom.density = geom.density * factor
            else:
                geom.mass = geom.mass * factor


def fold_total_mass(spec: mujoco.MjSpec, scale: float) -> None:
    """Replace the compiler's ``settotalmass`` by the densities it amounts to, so edits hold."""
    spec.compiler.settotalmass = -1
    for geom in spec.geoms:
        if math.isnan(geom.mass):
            geom.density = geom.density * scale
        else:
            geom.mass = geom.mass * scale


# --- the one path: request -> model --------------------------------------------------------------


def build_model(
    path: str, schema: PhysicsSchema, request: Mapping[str, Any], env: str
) -> tuple[mujoco.MjSpec, mujoco.MjModel, dict[str, Any]]:
    """Edit the model at ``path`` as ``request`` asks and compile it; return spec, model, xi.

    Raises ``ValueError`` (naming the bad input and what is valid) before anything is built.
    """
    facts = model_facts(path, schema)
    request = normalize_request(request, schema, facts.names, env)
    spec = mujoco.MjSpec.from_file(path)
    scale = facts.total_mass_scale
    if "gravity" in request:
        set_gravity(spec, request["gravity"])
    if "damping" in request:
        set_damping(spec, _per_element(request["damping"], schema.damping_joints))
    if "friction" in request:
        set_friction(spec, _per_element(request["friction"], facts.names["friction"]))
    if "length" in request:
        set_length(spec, _per_element(request["length"], tuple(schema.links)), schema.links)
    if "mass" in request or "density" in request:
        if spec.compiler.settotalmass > 0:
            fold_total_mass(spec, scale)
            scale = 1.0
        scale_mass(spec, _mass_factors(spec, schema, facts, request))
    model = compile_spec(spec)
    return spec, model, read_xi(spec, model, schema, facts.names, facts.gravity_xy, scale)


def _per_element(value: float | Mapping[str, float], names: tuple[str, ...]) -> dict[str, float]:
    return dict(value) if isinstance(value, Mapping) else dict.fromkeys(names, value)


def _mass_factors(
    spec: mujoco.MjSpec, schema: PhysicsSchema, facts: ModelFacts, request: Mapping[str, Any]
) -> dict[str, float]:
    if "density" in request:
        targets = _per_element(request["density"], facts.names["density"])
        return {b: d / facts.default_xi["density"][b] for b, d in targets.items()}
    masses = facts.default_masses
    stretched = _per_element(request.get("length", {}), tuple(schema.links))
    if any(not spec.body(b).explicitinertial and math.isnan(spec.geom(schema.links[b]).mass)
           for b in stretched):
        # Stretched links changed their geom-derived masses: read the current ones. (A link geom
        # of explicit mass, as the dm_control pendulum's, keeps it: no second compile.)
        current = compile_spec(spec.copy())
        masses = {b: float(current.body(b).mass[0]) for b in masses}
    mass = request["mass"]
    if isinstance(mass, Mapping):
        return {b: m / masses[b] for b, m in mass.items()}
    factor = mass / sum(masses[b] for b in schema.mass_bodies)
    return dict.fromkeys(schema.mass_bodies, factor)


def read_xi(
    spec: mujoco.MjSpec,
    model: mujoco.MjModel,
    schema: PhysicsSchema,
    element_names: Mapping[str, tuple[str, ...]],
    gravity_xy: tuple[float, float],
    total_mass_scale: float,
) -> dict[str, Any]:
    """The resolved parameters, read from the compiled model (and, for density, the spec).

    Gravity is reported as its z-component while x and y are the model's own, else as a vector.
    """
    xi: dict[str, Any] = {}
    for param in schema.params:
        names = element_names.get(param, ())
        if param == "gravity":
            g = [float(v) for v in model.opt.gravity]
            xi[param] = g[2] if tuple(g[:2]) == gravity_xy else g
        elif param == "mass":
            xi[param] = {b: float(model.body(b).mass[0]) for b in names}
        elif param == "density":
            xi[param] = {
                b: float(spec.body(b).geoms[0].density) * total_mass_scale for b in names
            }
        elif param == "damping":
            xi[param] = {j: float(model.dof_damping[model.joint(j).dofadr[0]]) for j in names}
        elif param == "friction":
            xi[param] = {g: float(model.geom(g).friction[0]) for g in names}
        elif param == "length":
            xi[param] = {b: 2.0 * float(model.geom(schema.links[b]).size[1]) for b in names}
    return xi
