"""The model edit: xi -> MjSpec edits -> MjModel, and the model -> resolved xi read-back.

One code path serves every env: an env hands over its MJCF file, its ``PhysicsSchema`` and a
checked request; ``build_model`` edits the spec (one small function per kind of edit) and compiles
it in memory. Models are never round-tripped through ``spec.to_xml()``, which is lossy.

An empty request leaves the spec untouched, so the compiled model is the reference model bit for
bit. A model whose compiler rescales masses (``settotalmass``, as in ``half_cheetah.xml``) keeps
that rescaling unless masses are edited; then the rescaling is folded into the geom densities
first (the cheetah's effective density is about 661 kg/m^3) so that the edit really holds.

``LiveEditor`` is the other path, for changes of gravity, damping, friction and mass on a model
already built with the same structure: it writes the compiled model in place, as a recompile
would fill it, at a small fraction of a recompile's cost.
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
    body_masses: np.ndarray
    """Compiled mass of every body, by model id (after any ``settotalmass`` rescaling)."""
    total_mass_scale: float
    """Factor the compiler's ``settotalmass`` applies to every mass (1.0 when absent)."""
    gravity_xy: tuple[float, float]
    """The model's own x and y gravity components, kept when a scalar gravity is given."""
    default_xi: dict[str, Any]
    scalar_mass_ids: tuple[int, ...]
    """Model ids of the bodies the scalar ``mass`` scales: the schema's ``mass_bodies``, or every
    body with mass (named or not: the Ant's lower legs have no name) but the passive ones."""
    index: dict[str, dict[str, int]]
    """Parameter -> element name -> its id in the model: body (mass, density), dof address
    (damping), geom (friction, and the link's geom for length). Looked up once: edits keep them."""
    lift_height: float | None = None
    """Default height of the schema's ``lift`` reference in the initial pose."""

    @functools.cached_property
    def scalar_mass_index(self) -> slice | np.ndarray:
        """``scalar_mass_ids`` as a numpy index: a slice where the ids are consecutive (a view,
        the cheapest in-place edit), else an integer array."""
        ids = self.scalar_mass_ids
        if ids and list(ids) == list(range(ids[0], ids[-1] + 1)):
            return slice(ids[0], ids[-1] + 1)
        return np.array(ids, dtype=np.intp)


def _mass_bodies(spec: mujoco.MjSpec, schema: PhysicsSchema) -> list[mujoco.MjsBody]:
    return [
        b for b in spec.bodies
        if b.name not in ("", "world", *schema.passive_bodies) and (b.geoms or b.explicitinertial)
    ]


def colliding_geoms(model: mujoco.MjModel) -> list[int]:
    """Geoms that friction can act on: those that can touch another geom (contype /
    conaffinity) in a contact with friction (the larger ``condim`` of the two is 3 or more)."""
    # With contacts, or all constraints (contacts among them), disabled, nothing ever touches.
    off = mujoco.mjtDisableBit.mjDSBL_CONTACT | mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    if model.opt.disableflags & off:
        return []
    contype, conaffinity, body = model.geom_contype, model.geom_conaffinity, model.geom_bodyid
    condim = model.geom_condim
    return [
        i for i in range(model.ngeom)
        if any(((contype[i] & conaffinity[j]) or (contype[j] & conaffinity[i]))
               and max(condim[i], condim[j]) >= 3
               for j in range(model.ngeom) if body[j] != body[i])
    ]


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
    bodies = [b.name for b in _mass_bodies(spec, schema)]
    names = {
        "mass": tuple(bodies),
        "density": tuple(
            b.name for b in _mass_bodies(spec, schema) if b.geoms and not b.explicitinertial
        ),
        "damping": schema.damping_joints,
        "friction": tuple(n for i in colliding_geoms(model) if (n := model.geom(i).name)),
        "length": tuple(schema.links),
    }
    gravity_xy = (float(model.opt.gravity[0]), float(model.opt.gravity[1]))
    try:
        index = {
            "mass": {b: model.body(b).id for b in names["mass"]},
            "density": {b: model.body(b).id for b in names["density"]},
            "damping": {j: int(model.joint(j).dofadr[0]) for j in names["damping"]},
            "friction": {g: model.geom(g).id for g in names["friction"]},
            "length": {k: model.geom(schema.links[k]).id for k in names["length"]},
        }
        passive = {model.body(b).id for b in schema.passive_bodies}
        scalar_mass_ids = tuple(
            [model.body(b).id for b in schema.mass_bodies] if schema.mass_bodies
            else [i for i in range(1, model.nbody) if i not in passive and model.body_mass[i] > 0]
        )
    except KeyError as exc:  # an xml_file without the elements the physics parameters name
        raise ValueError(
            f"the model {path} lacks an element that this env's physics parameters name "
            f"({exc.args[0].split('.')[0]}): an xml_file must keep the names of the env's own "
            "model (its bodies, joints and geoms)"
        ) from None
    return ModelFacts(
        names=names,
        body_masses=model.body_mass.copy(),
        scalar_mass_ids=scalar_mass_ids,
        total_mass_scale=scale,
        gravity_xy=gravity_xy,
        index=index,
        default_xi=read_xi(model, schema, index, gravity_xy),
        lift_height=lift_reference_height(model, schema.lift) if schema.lift else None,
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


def set_friction(spec: mujoco.MjSpec, friction: float | Mapping[str, float]) -> None:
    """Set each named geom's sliding friction, keeping torsional and rolling friction.

    MuJoCo gives a contact the larger friction of its two geoms when their ``priority`` is equal,
    so a lower value on one geom alone would not act. A per-geom edit (a mapping) therefore
    also raises the edited geoms' ``priority`` above every other geom's: a contact between an
    edited geom and an unedited one then uses the edited geom's friction (two edited geoms still
    combine by the maximum, as before). With priority MuJoCo also takes the contact's ``condim``
    from that geom, so an edited geom's ``condim`` is raised to the largest of the unedited geoms
    it can touch: its contacts with them keep their friction (the Humanoid's feet, condim 1, keep
    the floor's 3; their contacts with the robot's other condim-1 geoms then gain friction too).
    Editing every colliding geom (as the ``shift`` suite does) changes no ``condim``. A scalar
    sets every geom alike and needs none of this.
    """
    if not isinstance(friction, Mapping):
        for geom in spec.geoms:
            geom.friction = [friction, geom.friction[1], geom.friction[2]]
        return
    top = max(g.priority for g in spec.geoms) + 1
    unedited = [g for g in spec.geoms if g.name not in friction]
    for name, value in friction.items():
        geom = spec.geom(name)
        geom.friction = [value, geom.friction[1], geom.friction[2]]
        geom.priority = top
        touching = [g.condim for g in unedited
                    if (geom.contype & g.conaffinity) or (g.contype & geom.conaffinity)]
        geom.condim = max([geom.condim, *touching])


def set_length(spec: mujoco.MjSpec, lengths: Mapping[str, float], links: Mapping[str, str]) -> None:
    """Stretch links to new lengths about their joint; what they carry keeps its place along them.

    A link is a capsule geom, given by ``fromto`` or by ``pos``, ``size`` and ``quat``. It is
    stretched along its axis about the anchor (the point of the axis nearest the body's joint, or
    the capsule's start where the body has none). Every child body, site and other geom of the
    body moves with the point of the link it sits at: a point at a fraction of the link stays at
    that fraction, one beyond an end moves with that end (the Reacher's fingertip keeps its 0.01 m
    past the link; the dm_control pendulum's bob, centred on the far end, moves with it), one
    behind the anchor stays. Geom-derived inertia follows from the new geometry; an explicit
    inertial is rescaled as a uniform rod (centre of mass x f, inertia x f^2).
    """
    for link, length in lengths.items():
        geom = spec.geom(links[link])
        body = geom.parent
        start, end = _segment(geom)
        axis = (end - start) / np.linalg.norm(end - start)
        factor = length / float(np.linalg.norm(end - start))
        joint_pos = np.asarray(body.joints[0].pos, dtype=float) if body.joints else start
        anchor = start + axis * float(np.dot(joint_pos - start, axis))
        lo, hi = sorted((float(np.dot(start - anchor, axis)), float(np.dot(end - anchor, axis))))

        def moved(point: np.ndarray, anchor=anchor, axis=axis, lo=lo, hi=hi, f=factor) -> np.ndarray:
            along = min(max(float(np.dot(np.asarray(point, dtype=float) - anchor, axis)), lo), hi)
            return np.asarray(point, dtype=float) + (f - 1.0) * along * axis

        for child in body.bodies:
            child.pos = moved(child.pos)
        for site in body.sites:
            site.pos = moved(site.pos)
        for other in body.geoms:
            if other.name == geom.name:  # the link itself (links are named)
                continue
            if np.isnan(other.fromto[0]):
                other.pos = moved(other.pos)
            else:
                other.fromto = np.concatenate([moved(other.fromto[:3]), moved(other.fromto[3:])])
        new_start, new_end = moved(start), moved(end)
        if np.isnan(geom.fromto[0]):
            geom.pos = (new_start + new_end) / 2
            geom.size = [geom.size[0], float(np.linalg.norm(new_end - new_start)) / 2, geom.size[2]]
        else:
            geom.fromto = np.concatenate([new_start, new_end])
        if body.explicitinertial:
            body.ipos = np.asarray(body.ipos) * factor
            body.inertia = np.asarray(body.inertia) * factor**2


def _segment(geom: mujoco.MjsGeom) -> tuple[np.ndarray, np.ndarray]:
    """A capsule's axis end points in its body's frame."""
    if not np.isnan(geom.fromto[0]):
        fromto = np.asarray(geom.fromto, dtype=float)
        return fromto[:3], fromto[3:]
    axis = np.zeros(3)
    mujoco.mju_rotVecQuat(axis, np.array([0.0, 0.0, 1.0]), np.asarray(geom.quat, dtype=float))
    centre, half = np.asarray(geom.pos, dtype=float), float(geom.size[1])
    return centre - half * axis, centre + half * axis


def lift(spec: mujoco.MjSpec, rule: tuple[str, str], height: float) -> None:
    """Raise the root body of ``rule`` so that its reference is at ``height`` in the initial pose.

    A vertical slide joint of the root (the Hopper's ``rootz``) has its ``ref`` raised alike, so
    that its position still reads the root's height.
    """
    body = spec.body(rule[0])
    rise = height - lift_reference_height(compile_spec(spec.copy()), rule)
    body.pos = np.asarray(body.pos, dtype=float) + [0.0, 0.0, rise]
    for joint in body.joints:
        if joint.type == mujoco.mjtJoint.mjJNT_SLIDE and tuple(joint.axis) == (0.0, 0.0, 1.0):
            joint.ref = joint.ref + rise


def lift_reference_height(model: mujoco.MjModel, rule: tuple[str, str]) -> float:
    """Height of a lift reference in the model's initial pose: a site, or the lowest geom point."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    root, site = rule
    if site:
        return float(data.site(site).xpos[2])
    subtree = model.body_rootid == model.body(root).id
    lowest = math.inf
    for i in np.flatnonzero(subtree[model.geom_bodyid]):
        size, z_axis = model.geom_size[i], abs(float(data.geom_xmat[i][8]))
        kind = model.geom_type[i]
        if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
            extent = size[0]
        elif kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
            extent = size[0] + z_axis * size[1]
        else:
            raise ValueError(f"lift handles spheres and capsules, not geom {model.geom(i).name!r}")
        lowest = min(lowest, float(data.geom_xpos[i][2]) - extent)
    return lowest


def scale_mass(factors: list[tuple[mujoco.MjsBody, float]]) -> None:
    """Multiply each body's mass and inertia by a factor, through its geoms or inertial."""
    for body, factor in factors:
        if body.explicitinertial:
            body.mass = body.mass * factor
            body.inertia = np.asarray(body.inertia) * factor
            continue
        for geom in body.geoms:
            if math.isnan(geom.mass):
                geom.density = geom.density * factor
            else:
                geom.mass = geom.mass * factor


def set_density(spec: mujoco.MjSpec, density: float | Mapping[str, float]) -> None:
    """Set the density of each named body's geoms, or of every body's geoms for a number.

    A geom with an explicit mass keeps its mass.
    """
    if isinstance(density, Mapping):
        bodies = [(spec.body(name), value) for name, value in density.items()]
    else:
        bodies = [(b, density) for b in spec.bodies[1:]]
    for body, value in bodies:
        for geom in body.geoms:
            geom.density = value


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
    if "gravity" in request:
        set_gravity(spec, request["gravity"])
    if "damping" in request:
        set_damping(spec, _per_element(request["damping"], schema.damping_joints))
    if "friction" in request:
        set_friction(spec, request["friction"])
    if "length" in request:
        set_length(spec, _per_element(request["length"], _length_links(schema)), schema.links)
        if schema.lift:
            lift(spec, schema.lift, facts.lift_height)
    if "mass" in request or "density" in request or "length" in request:
        if spec.compiler.settotalmass > 0:
            # The compiler would rescale the new masses back to its total: fold it in first.
            fold_total_mass(spec, facts.total_mass_scale)
    if "density" in request:
        set_density(spec, request["density"])
    if "mass" in request:
        scale_mass(_mass_factors(spec, schema, facts, request))
    try:
        model = compile_spec(spec)
    except ValueError as exc:  # a value in range that MuJoCo still cannot build a model from
        reason = " ".join(str(exc).removeprefix("Error: ").split())
        asked = ", ".join(f"{k}={v}" for k, v in request.items())
        raise ValueError(f"{env} with {asked} does not compile in MuJoCo: {reason}") from None
    return spec, model, read_xi(model, schema, facts.index, facts.gravity_xy)


def _length_links(schema: PhysicsSchema) -> tuple[str, ...]:
    return schema.length_bodies or tuple(schema.links)


def _per_element(value: float | Mapping[str, float], names: tuple[str, ...]) -> dict[str, float]:
    return dict(value) if isinstance(value, Mapping) else dict.fromkeys(names, value)


def _mass_factors(
    spec: mujoco.MjSpec, schema: PhysicsSchema, facts: ModelFacts, request: Mapping[str, Any]
) -> list[tuple[mujoco.MjsBody, float]]:
    stretched = _per_element(request.get("length", {}), _length_links(schema))
    bodies = [spec.geom(schema.links[b]).parent for b in stretched]
    if any(not body.explicitinertial and any(math.isnan(g.mass) for g in body.geoms) for body in bodies):
        # Stretched links changed their geom-derived masses: read the current ones. (Geoms of
        # explicit mass, as the dm_control pendulum's, keep theirs: no second compile.)
        masses = compile_spec(spec.copy()).body_mass
    else:
        masses = facts.body_masses
    # Spec bodies are in the compiled model's order: a body's index is its model id.
    index = {b.name: i for i, b in enumerate(spec.bodies) if b.name}
    mass = request["mass"]
    if isinstance(mass, Mapping):
        return [(spec.body(b), m / masses[index[b]]) for b, m in mass.items()]
    ids = facts.scalar_mass_ids
    factor = mass / sum(float(masses[i]) for i in ids)
    return [(spec.bodies[i], factor) for i in ids]


def read_xi(
    model: mujoco.MjModel,
    schema: PhysicsSchema,
    index: Mapping[str, Mapping[str, int]],
    gravity_xy: tuple[float, float],
    params: tuple[str, ...] | None = None,
    volumes: Mapping[str, float] | None = None,
) -> dict[str, Any]:
    """The resolved parameters (or those in ``params``), read from the compiled model.

    ``index`` is ``ModelFacts.index``. Gravity is reported as its z-component while x and y are
    the model's own, else as a vector. A body's density is its mass over the volume of its geoms
    (``volumes``, if given, holds them): what the model really holds, also where its geoms had
    different densities or the compiler rescaled the masses. Density and length are derived
    (mass over volume, twice a half-size) and rounded to 12 significant digits, so a requested
    0.6 reads back as 0.6 rather than with the derivation's last-bit noise.
    """
    xi: dict[str, Any] = {}
    for param in schema.params if params is None else params:
        ids = index.get(param, {})
        if param == "gravity":
            g = model.opt.gravity.tolist()
            xi[param] = g[2] if tuple(g[:2]) == gravity_xy else g
        elif param == "mass":
            xi[param] = dict(zip(ids, model.body_mass[list(ids.values())].tolist(), strict=True))
        elif param == "density":
            vol = volumes or {b: body_volume(model, b) for b in ids}
            masses = model.body_mass[list(ids.values())].tolist()
            xi[param] = {b: _derived(m / vol[b]) for b, m in zip(ids, masses, strict=True)}
        elif param == "damping":
            xi[param] = dict(zip(ids, model.dof_damping[list(ids.values())].tolist(), strict=True))
        elif param == "friction":
            xi[param] = dict(zip(ids, model.geom_friction[list(ids.values()), 0].tolist(), strict=True))
        elif param == "length":
            lengths = (2.0 * model.geom_size[list(ids.values()), 1]).tolist()
            xi[param] = {name: _derived(x) for name, x in zip(ids, lengths, strict=True)}
    return xi


def _derived(x: float) -> float:
    """A derived read-back value without its last-bit noise (12 significant digits)."""
    return float(f"{x:.12g}")


def body_volume(model: mujoco.MjModel, body: str) -> float:
    """Total volume of a body's own geoms, from their compiled sizes."""
    volume = 0.0
    for i in np.flatnonzero(model.geom_bodyid == model.body(body).id):
        a, b, c = (float(v) for v in model.geom_size[i])
        kind = model.geom_type[i]
        # The formulas in the order MuJoCo's compiler evaluates them, so that at a uniform density
        # the mass over this volume gives that density back exactly.
        if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
            volume += 4 * math.pi * a * a * a / 3
        elif kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
            volume += math.pi * (a * a * 2 * b + 4.0 / 3.0 * a * a * a)
        elif kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
            volume += math.pi * a * a * 2 * b
        elif kind == mujoco.mjtGeom.mjGEOM_ELLIPSOID:
            volume += 4 * math.pi * a * b * c / 3
        elif kind == mujoco.mjtGeom.mjGEOM_BOX:
            volume += a * b * c * 8
        else:
            raise ValueError(f"no volume formula for geom {model.geom(i).name!r} of body {body!r}")
    return volume


# --- live edits: the compiled model changed in place, no recompile --------------------------------

LIVE_PARAMS = ("gravity", "damping", "friction", "mass")
"""Parameters a compiled model can take in place, as a recompile would give them."""


def can_edit_live(old: Mapping[str, Any], new: Mapping[str, Any]) -> bool:
    """Whether ``new`` differs from ``old`` (both checked requests) only in the values of live
    parameters, with the same forms and the same mapping keys: then ``LiveEditor`` applies it.
    Checked requests hold plain dicts, lists and floats (``normalize_request``)."""
    if set(old) != set(new):
        return False
    for param, value in new.items():
        before = old[param]
        if param not in LIVE_PARAMS:
            if value != before:
                return False
        elif isinstance(value, dict) != isinstance(before, dict) or (
            isinstance(value, list) != isinstance(before, list)
        ):
            return False
        elif isinstance(value, dict) and set(value) != set(before):
            return False
    return True


class LiveEditor:
    """Writes a request's live parameters into one compiled model, in place, with no recompile.

    Made once per compiled model (it holds views of the model's arrays and a data for
    ``mj_setConst``, so one edit pays for no lookup), for requests built with the same structure
    (``can_edit_live``). Gravity, damping and friction land in the fields a recompile fills, bit
    for bit (a per-geom friction's ``priority`` and ``condim`` were set when the model was built
    with those geoms). A mass scales the body's mass and inertia, as ``scale_mass`` does through
    the spec, and ``mj_setConst`` (on a data of its own, so the simulation's state is kept)
    recomputes what depends on mass (``dof_M0``, ``body_invweight0``, ``actuator_acc0``,
    ``body_subtreemass``, ...), with the statistics the solver scales by (``stat.meanmass``,
    ``stat.meaninertia``): equal to a recompile to rounding (about 1e-15 relative), as the
    compiler sums in its own order.
    """

    def __init__(self, model: mujoco.MjModel, facts: ModelFacts):
        self.model = model
        self.scratch = mujoco.MjData(model)
        self.index = facts.index
        self.gravity, self.damping, self.friction = model.opt.gravity, model.dof_damping, model.geom_friction
        self.robot_dofs = list(facts.index.get("damping", {}).values())
        self.body_mass, self.inertia, self.dof_M0 = model.body_mass, model.body_inertia, model.dof_M0
        self.scalar_ids = ids = facts.scalar_mass_index
        # Where the bodies are consecutive (a slice), a scalar mass scales views of them in place.
        self.scalar_views = (self.body_mass[ids], self.inertia[ids]) if isinstance(ids, slice) else None
        self.stat, self.bodies, self.nv = model.stat, model.body_mass[1:], model.nv

    def apply(self, request: Mapping[str, Any]) -> None:
        """Edit the model to the checked ``request`` (``normalize_request``: plain dicts, lists and
        floats; only its live parameters are read)."""
        index = self.index
        if "gravity" in request:
            gravity = request["gravity"]
            if isinstance(gravity, list):
                self.gravity[:] = gravity
            else:
                self.gravity[2] = gravity
        if "damping" in request:
            damping = request["damping"]
            if isinstance(damping, dict):
                for joint, value in damping.items():
                    self.damping[index["damping"][joint]] = value
            else:
                self.damping[self.robot_dofs] = damping
        if "friction" in request:
            friction = request["friction"]
            if isinstance(friction, dict):
                for geom, value in friction.items():
                    self.friction[index["friction"][geom], 0] = value
            else:
                self.friction[:, 0] = friction
        if "mass" in request:
            mass, body_mass, inertia = request["mass"], self.body_mass, self.inertia
            if isinstance(mass, dict):
                for name, value in mass.items():
                    body = index["mass"][name]
                    factor = value / body_mass[body]
                    body_mass[body] *= factor
                    inertia[body] *= factor
            elif self.scalar_views is not None:
                masses, inertias = self.scalar_views
                # Python's sum over a list: for a few bodies, faster than numpy's reduce.
                factor = mass / sum(masses.tolist())
                masses *= factor
                inertias *= factor
            else:
                ids = self.scalar_ids
                factor = mass / sum(body_mass[ids].tolist())
                body_mass[ids] *= factor
                inertia[ids] *= factor
            mujoco.mj_setConst(self.model, self.scratch)
            # The compiler's statistics over bodies and dofs, summed in order as it does.
            stat = self.stat
            stat.meanmass = sum(self.bodies.tolist()) / len(self.bodies)
            stat.meaninertia = sum(self.dof_M0.tolist()) / self.nv
