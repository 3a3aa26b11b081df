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
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from mvc_envs.xi import PhysicsSchema, normalize_request

_SETTOTALMASS_WARNING = ".*settotalmass.*deprecated.*"


MODEL_SOURCES: dict[str, Callable[[], tuple[str | bytes, dict[str, bytes]]]] = {}
"""Models built in code, by name: an env whose model path is one of these names gets its MJCF
from the builder, as ``(xml, includes)`` (dm_control's swimmer, manipulator and quadruped write
theirs in Python), rather than from a file."""


@functools.cache
def _built(source: str) -> tuple[str, dict[str, bytes]]:
    xml, include = MODEL_SOURCES[source]()
    return (xml.decode() if isinstance(xml, bytes) else xml), dict(include)


def load_spec(source: str) -> mujoco.MjSpec:
    """The unedited spec of a model: an MJCF file, or a name of ``MODEL_SOURCES``."""
    if source in MODEL_SOURCES:
        xml, include = _built(source)
        return mujoco.MjSpec.from_string(xml, include=include)
    return mujoco.MjSpec.from_file(source)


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
    (damping, armature), joint (stiffness), geom (friction, solref, and the link's geom for
    length), actuator (actuator_strength). Looked up once: edits keep them."""
    gear: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))
    """Every actuator's default gear (6 components), by actuator id."""
    friction: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    """Every geom's default friction 3-vector, by geom id."""
    timestep: float = 0.0
    """The model's default simulation timestep, s."""
    lift_height: float | None = None
    """Default height of the schema's ``lift`` reference in the initial pose."""
    massless_geoms: frozenset[int] = frozenset()
    """Geoms given mass 0, whose volume holds no density (``read_xi``, ``body_volume``)."""
    unnamed: dict[str, int] = field(default_factory=dict)
    """``mass`` / ``density`` -> how many bodies its scalar form changes that its mapping form
    cannot name (the Ant's four lower legs have no name)."""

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
    spec = load_spec(path)
    model = compile_spec(spec)
    scale = 1.0
    if spec.compiler.settotalmass > 0:
        raw = load_spec(path)
        raw.compiler.settotalmass = -1
        scale = spec.compiler.settotalmass / float(compile_spec(raw).body_mass.sum())
    bodies = [b.name for b in _mass_bodies(spec, schema)]
    names = {
        "mass": tuple(bodies),
        "density": tuple(
            b.name for b in _mass_bodies(spec, schema) if b.geoms and not b.explicitinertial
        ),
        "damping": schema.damping_joints,
        "friction": tuple(n for i in colliding_geoms(model)
                          if (n := model.geom(i).name) and n not in schema.unreachable_geoms),
        "length": tuple(schema.links),
        "actuator_strength": tuple(actuator_name(model, i) for i in range(model.nu)),
    }
    names["stiffness"] = names["armature"] = schema.damping_joints
    names["solref"] = names["friction"]
    gravity_xy = (float(model.opt.gravity[0]), float(model.opt.gravity[1]))
    # Geoms given mass="0" (decorations: the quadruped's eyes) take no density, and their volume
    # holds none: a body's density is read over the volume of the geoms that have one.
    massless = frozenset(model.geom(g.name).id if g.name else i for i, g in enumerate(spec.geoms)
                         if g.mass == 0)
    try:
        index = {
            "mass": {b: model.body(b).id for b in names["mass"]},
            "density": {b: model.body(b).id for b in names["density"]},
            "damping": {j: int(model.joint(j).dofadr[0]) for j in names["damping"]},
            "friction": {g: model.geom(g).id for g in names["friction"]},
            "length": {k: model.geom(schema.links[k]).id for k in names["length"]},
            "actuator_strength": {a: i for i, a in enumerate(names["actuator_strength"])},
            "stiffness": {j: model.joint(j).id for j in names["stiffness"]},
            "armature": {j: int(model.joint(j).dofadr[0]) for j in names["armature"]},
        }
        index["solref"] = index["friction"]
        passive = {model.body(b).id for b in schema.passive_bodies}
        scalar_mass_ids = tuple(
            [model.body(b).id for b in schema.mass_bodies] if schema.mass_bodies
            else [i for i in range(1, model.nbody) if i not in passive and model.body_mass[i] > 0]
        )
        lift_height = lift_reference_height(model, schema.lift) if schema.lift else None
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
        gear=model.actuator_gear.copy(),
        friction=model.geom_friction.copy(),
        timestep=float(model.opt.timestep),
        default_xi=read_xi(model, schema, index, gravity_xy, gear=model.actuator_gear.copy(),
                           massless=massless),
        massless_geoms=massless,
        lift_height=lift_height,
        unnamed={
            "mass": len(set(scalar_mass_ids) - set(index["mass"].values())),
            "density": sum(
                1 for b in spec.bodies[1:]
                if b.name not in (*names["density"], *schema.passive_bodies) and not b.explicitinertial
                and any(math.isnan(g.mass) for g in b.geoms)
            ),
        },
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


def _friction_of(geom: mujoco.MjsGeom, value: float | list[float]) -> list[float]:
    """A geom's friction 3-vector with ``value``: the sliding component, or all three."""
    return list(value) if isinstance(value, list) else [value, geom.friction[1], geom.friction[2]]


def set_friction(spec: mujoco.MjSpec, friction: float | list[float] | Mapping[str, Any]) -> None:
    """Set each named geom's friction: a number is the sliding component (torsional and rolling
    kept), a 3-vector all three, as MuJoCo's ``geom_friction`` holds them.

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
            geom.friction = _friction_of(geom, friction)
        return
    top = max(g.priority for g in spec.geoms) + 1
    unedited = [g for g in spec.geoms if g.name not in friction]
    for name, value in friction.items():
        geom = spec.geom(name)
        geom.friction = _friction_of(geom, value)
        geom.priority = top
        touching = [g.condim for g in unedited
                    if (geom.contype & g.conaffinity) or (g.contype & geom.conaffinity)]
        geom.condim = max([geom.condim, *touching])


def actuator_name(model: mujoco.MjModel, i: int) -> str:
    """An actuator's name, or where it has none (the v5 Hopper's, Ant's, ...), the name of the
    joint it drives."""
    name = model.actuator(i).name
    if name or model.actuator_trntype[i] != mujoco.mjtTrn.mjTRN_JOINT:
        return name or f"actuator{i}"
    return model.joint(int(model.actuator_trnid[i, 0])).name


def set_actuator_strength(spec: mujoco.MjSpec, strength: float | Mapping[str, float],
                          index: Mapping[str, int]) -> None:
    """Multiply each named actuator's gear (every actuator's, for a number) by its factor: the
    force or torque it applies for a given control scales alike (a worn motor below 1).
    ``index``: actuator name -> its index (the spec's actuators are in the model's order)."""
    actuators = ([(spec.actuators[index[n]], f) for n, f in strength.items()]
                 if isinstance(strength, Mapping) else [(a, strength) for a in spec.actuators])
    for actuator, factor in actuators:
        actuator.gear = np.asarray(actuator.gear, dtype=float) * factor


def set_joint_field(spec: mujoco.MjSpec, field_name: str, values: Mapping[str, float]) -> None:
    """Set each named joint's ``stiffness`` (MuJoCo 4 stores it as a 3-vector, as damping: the
    linear term) or ``armature``."""
    for name, value in values.items():
        joint = spec.joint(name)
        if field_name == "stiffness":
            joint.stiffness = [value, 0.0, 0.0]
        else:
            joint.armature = value


def set_solref(spec: mujoco.MjSpec, solref: float | list[float] | Mapping[str, Any]) -> None:
    """Set the contact softness of each named geom (every geom, for a number or a pair): a
    number is the time constant (the damping ratio kept), a pair both. A contact mixes its two
    geoms' ``solref`` by their ``solmix`` weights (equal by default), so one geom's alone moves
    its contacts half way; the scalar form sets the floor's too."""
    geoms = ([(spec.geom(n), v) for n, v in solref.items()] if isinstance(solref, Mapping)
             else [(g, solref) for g in spec.geoms])
    for geom, value in geoms:
        geom.solref = list(value) if isinstance(value, list) else [value, geom.solref[1]]


def set_option(spec: mujoco.MjSpec, request: Mapping[str, Any]) -> None:
    """The medium (``wind``: a number is its x-component; ``viscosity``, ``medium_density``) and
    the ``timestep``, in ``<option>``. MuJoCo's inertia-box fluid model then acts on every body
    with mass: drag and viscous resistance against the body's velocity relative to the wind."""
    option = spec.option
    if "wind" in request:
        wind = request["wind"]
        option.wind = list(wind) if isinstance(wind, list) else [wind, option.wind[1], option.wind[2]]
    if "viscosity" in request:
        option.viscosity = request["viscosity"]
    if "medium_density" in request:
        option.density = request["medium_density"]
    if "timestep" in request:
        option.timestep = request["timestep"]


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


UNSTABLE_WARNINGS = (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL,
                     mujoco.mjtWarning.mjWARN_BADQACC)
"""MuJoCo's warnings of a simulation gone unstable (it then resets the state inside the step)."""


def instability_count(data: Any) -> int:
    """How many times ``data``'s simulation went unstable (``UNSTABLE_WARNINGS``) so far."""
    warning = data.warning
    return sum(int(warning[w].number) for w in UNSTABLE_WARNINGS)


def unstable_message(env: str, where: str = "") -> str:
    """The warning an env gives, once, when its simulation goes unstable."""
    return (f"{env}{where}: the simulation went unstable (MuJoCo found a NaN, Inf or huge value in "
            "qpos, qvel or qacc and reset the state); the step is truncated, with "
            "info['physics_unstable'] = True. Physics this extreme is outside what the model can "
            "simulate at its timestep")


# --- the one path: request -> model --------------------------------------------------------------


def build_model(
    path: str, schema: PhysicsSchema, request: Mapping[str, Any], env: str
) -> tuple[mujoco.MjSpec, mujoco.MjModel, dict[str, Any]]:
    """Edit the model at ``path`` as ``request`` asks and compile it; return spec, model, xi.

    Raises ``ValueError`` (naming the bad input and what is valid) before anything is built.
    """
    facts = model_facts(path, schema)
    request = normalize_request(request, schema, facts.names, env)
    spec = load_spec(path)
    if "gravity" in request:
        set_gravity(spec, request["gravity"])
    if "damping" in request:
        set_damping(spec, _per_element(request["damping"], schema.damping_joints))
    if "friction" in request:
        set_friction(spec, request["friction"])
    if "actuator_strength" in request:
        set_actuator_strength(spec, request["actuator_strength"], facts.index["actuator_strength"])
    for name in ("stiffness", "armature"):
        if name in request:
            set_joint_field(spec, name, _per_element(request[name], schema.damping_joints))
    if "solref" in request:
        set_solref(spec, request["solref"])
    set_option(spec, request)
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
    return spec, model, read_xi(model, schema, facts.index, facts.gravity_xy, gear=facts.gear,
                                friction0=facts.friction, massless=facts.massless_geoms)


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
    gear: np.ndarray | None = None,
    friction0: np.ndarray | None = None,
    massless: frozenset[int] = frozenset(),
) -> dict[str, Any]:
    """The resolved parameters (or those in ``params``), read from the compiled model.

    ``index`` is ``ModelFacts.index``. Gravity is reported as its z-component while x and y are
    the model's own, else as a vector. A body's density is its mass over the volume of its geoms
    (``volumes``, if given, holds them; the ``massless`` geoms, given mass 0, do not count): what
    the model really holds, also where its geoms had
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
            vol = volumes or {b: body_volume(model, b, massless) for b in ids}
            masses = model.body_mass[list(ids.values())].tolist()
            xi[param] = {b: _derived(m / vol[b]) for b, m in zip(ids, masses, strict=True)}
        elif param == "damping":
            xi[param] = dict(zip(ids, model.dof_damping[list(ids.values())].tolist(), strict=True))
        elif param == "friction":
            xi[param] = _friction_read(model, friction0, ids)
        elif param == "actuator_strength":
            base = (model.actuator_gear if gear is None else gear)[:, 0]
            xi[param] = {a: _derived(float(model.actuator_gear[i, 0]) / float(base[i]))
                         if base[i] else 1.0 for a, i in ids.items()}
        elif param == "stiffness":
            xi[param] = dict(zip(ids, model.jnt_stiffness[list(ids.values())].tolist(), strict=True))
        elif param == "armature":
            xi[param] = dict(zip(ids, model.dof_armature[list(ids.values())].tolist(), strict=True))
        elif param == "solref":
            xi[param] = {g: model.geom_solref[i].tolist() for g, i in ids.items()}
        elif param == "wind":
            xi[param] = model.opt.wind.tolist()
        elif param == "viscosity":
            xi[param] = float(model.opt.viscosity)
        elif param == "medium_density":
            xi[param] = float(model.opt.density)
        elif param == "timestep":
            xi[param] = float(model.opt.timestep)
        elif param == "length":
            lengths = (2.0 * model.geom_size[list(ids.values()), 1]).tolist()
            xi[param] = {name: _derived(x) for name, x in zip(ids, lengths, strict=True)}
    return xi


def _friction_read(model: mujoco.MjModel, friction0: np.ndarray | None,
                   ids: Mapping[str, int]) -> dict[str, float | list[float]]:
    """Each geom's friction: its sliding component, or its 3-vector where the torsional or
    rolling component differs from the default model's (``friction0``)."""
    out: dict[str, float | list[float]] = {}
    for name, i in ids.items():
        row = model.geom_friction[i]
        same = friction0 is None or (row[1] == friction0[i, 1] and row[2] == friction0[i, 2])
        out[name] = float(row[0]) if same else row.tolist()
    return out


def _derived(x: float) -> float:
    """A derived read-back value without its last-bit noise (12 significant digits)."""
    return float(f"{x:.12g}")


def body_volume(model: mujoco.MjModel, body: str, massless: frozenset[int] = frozenset()) -> float:
    """Total volume of a body's own geoms, from their compiled sizes (but the ``massless``, unless
    all of them are)."""
    geoms = np.flatnonzero(model.geom_bodyid == model.body(body).id)
    volume = 0.0
    for i in [g for g in geoms if g not in massless] or geoms:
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

LIVE_PARAMS = ("gravity", "damping", "friction", "mass", "actuator_strength", "stiffness", "solref",
               "wind", "viscosity", "medium_density")
"""Parameters a compiled model can take in place, as a recompile would give them (armature,
which the compiler's constants depend on throughout, and the timestep, which the env's steps
per step follow, are rebuilt)."""


def can_edit_live(old: Mapping[str, Any], new: Mapping[str, Any]) -> bool:
    """Whether ``new`` follows from ``old`` (both checked requests) by edits ``LiveEditor`` makes
    as a recompile would: the other parameters unchanged; a live parameter added (but a per-geom
    friction, whose ``priority`` and ``condim`` are set at build) or changed in value in the same
    form, a mapping of damping or mass also naming more elements. A live parameter dropped (back
    to its default) is not. Checked requests hold plain dicts, lists and floats
    (``normalize_request``)."""
    for param in set(old) | set(new):
        before, value = old.get(param), new.get(param)
        if param not in LIVE_PARAMS:
            if value != before:
                return False
        elif value is None:
            return False
        elif before is None:
            if param == "friction" and isinstance(value, dict):
                return False
        elif isinstance(value, dict) != isinstance(before, dict) or (
            isinstance(value, list) != isinstance(before, list)
        ):
            return False
        elif isinstance(value, dict):
            if set(value) != set(before) if param == "friction" else not set(value) >= set(before):
                return False
    return True


CLOSED_FORM_MIN_DOFS = 20
"""Models of at least this many dofs take a scalar mass through ``ScaledMassConstants``; smaller
ones through ``mj_setConst``, which is cheaper there than the closed forms' dozen numpy calls
(timed alone: level at the Ant's 14 dofs, 2.4 times cheaper at the Humanoid's 23; docs/RESULTS.md,
"Changing physics")."""


class ScaledMassConstants:
    """What ``mj_setConst`` recomputes when one factor F scales the masses and inertias of a set
    of bodies (the scalar ``mass``'s), as closed-form functions of F, set up once per model.

    At ``qpos0`` the joint-space inertia is M(F) = B + (F - 1) M_s, where B is the model's own and
    M_s the part of the scaled bodies: it is linear in their masses and inertias, and nothing
    else moves. With B = L L^T and L^-1 M_s L^-T = Q diag(mu) Q^T (so 0 <= mu <= 1), W = L^-T Q
    gives M(F)^-1 = W diag(w) W^T with w = 1 / (1 + (F - 1) mu), and every inverse weight that
    ``mj_setConst`` takes, a mean of some k^T M^-1 k over the rows k of a body's Jacobian, a
    joint's dofs or a tendon (``body_invweight0``, ``dof_invweight0``, ``tendon_invweight0``), is
    its value at F = 1 plus P (w - 1), P the means of (k^T W)^2: one matrix-vector product for
    all of them. ``actuator_acc0`` = |M^-1 m| for each actuator's moment m is |x0 + W diag(w - 1)
    W^T m|, x0 = B^-1 m; ``dof_M0`` and ``body_subtreemass`` are linear in F. Cameras and lights
    that follow a subtree's centre of mass (``cam_poscom0``) are recomputed by ``mj_comPos`` only
    where that subtree holds both scaled and other bodies, as elsewhere the centre stays put.

    The results equal ``mj_setConst``'s to 8.3e-14 relative or better on the 21 Xi ids at
    factors 0.2 to 5 (the worst, the Humanoid's ``dof_invweight0``, where M's condition number is
    5.5e3), and at F = 1 bit for bit but ``actuator_acc0``, a norm numpy sums in another order
    (1 ulp). Bodies of ``body_simple`` 2 keep MuJoCo's 1/mass weights and are left alone when
    unscaled; ``build`` returns None where a scaled one has them, or where the closed forms at
    F = 1 miss the model's own values by more than 1e-12, and the caller uses ``mj_setConst``.
    """

    def __init__(self, model: mujoco.MjModel, ids: np.ndarray | slice, data: mujoco.MjData):
        m, d, nv = model, data, model.nv
        self.model, self.data, self.ids = m, d, ids
        self.base_mass, self.base_inertia = m.body_mass[ids].copy(), m.body_inertia[ids].copy()
        self.base_total = sum(self.base_mass.tolist())
        scaled = np.zeros(m.nbody, dtype=bool)
        scaled[ids] = True
        inertia_b, subtree_mass = self._inertia_matrix(), m.body_subtreemass.copy()
        stat = m.stat.meanmass, m.stat.meaninertia  # the compiler's, which setConst's differ from
        m.body_mass[ids] *= 2.0
        m.body_inertia[ids] *= 2.0
        mujoco.mj_setConst(m, d)  # the subtree masses (and centres) of the doubled bodies
        inertia_s = self._inertia_matrix() - inertia_b  # M_s: what doubling the bodies added
        m.body_mass[ids], m.body_inertia[ids] = self.base_mass, self.base_inertia
        mujoco.mj_setConst(m, d)
        m.body_subtreemass[:] = subtree_mass
        m.stat.meanmass, m.stat.meaninertia = stat
        self._inertia_matrix()  # back at qpos0 and the base masses (setConst ends elsewhere)
        mujoco.mj_tendon(m, d)
        mujoco.mj_transmission(m, d)
        # The rows whose quadratic forms setConst averages, and where each mean goes.
        rows, means = [], []  # means: (field, flat index, rows averaged)
        jac = np.zeros((6, nv))
        for b in range(1, m.nbody):
            if m.body_dofnum[m.body_weldid[b]] and m.body_simple[b] != 2:
                mujoco.mj_jacBodyCom(m, d, jac[:3], jac[3:], b)
                first = len(rows)
                rows.extend(jac.copy())
                means += [("body_invweight0", 2 * b, range(first, first + 3)),
                          ("body_invweight0", 2 * b + 1, range(first + 3, first + 6))]
        for j in range(m.njnt):
            if m.body_simple[m.jnt_bodyid[j]] == 2:
                continue
            adr, first = int(m.jnt_dofadr[j]), len(rows)
            n = {int(mujoco.mjtJoint.mjJNT_FREE): 6, int(mujoco.mjtJoint.mjJNT_BALL): 3}.get(
                int(m.jnt_type[j]), 1)
            rows.extend(np.eye(nv)[adr:adr + n])
            for k in range(n):  # a free joint's 3 + 3 dofs, or a ball's 3, share their mean
                group = first + 3 * (k // 3) if n > 1 else first
                means.append(("dof_invweight0", adr + k, range(group, group + min(n, 3))))
        for t in range(m.ntendon):
            row = np.zeros((1, nv))
            mujoco.mju_sparse2dense(row, d.ten_J, m.ten_J_rownnz[t:t + 1], m.ten_J_rowadr[t:t + 1],
                                    m.ten_J_colind)
            means.append(("tendon_invweight0", t, range(len(rows), len(rows) + 1)))
            rows.append(row[0])
        moments = np.zeros((len(m.actuator_acc0), nv))
        mujoco.mju_sparse2dense(moments, d.actuator_moment, d.moment_rownnz, d.moment_rowadr,
                                d.moment_colind)
        chol = np.linalg.cholesky(inertia_b)
        inv_chol = np.linalg.solve(chol, np.eye(nv))
        reduced = inv_chol @ inertia_s @ inv_chol.T
        self.mu, q = np.linalg.eigh((reduced + reduced.T) / 2)
        w_mat = inv_chol.T @ q
        squares = (np.array(rows).reshape(-1, nv) @ w_mat) ** 2
        weights = np.zeros((len(means), len(rows)))
        for i, (_, _, averaged) in enumerate(means):
            weights[i, list(averaged)] = 1.0 / len(averaged)
        self.p = weights @ squares
        # y = base + lin @ [w - 1, F - 1]: the inverse weights, then dof_M0 and body_subtreemass.
        subtree = np.zeros((m.nbody, m.nbody))
        for i in range(m.nbody):
            j = i
            while True:
                subtree[j, i] = 1.0
                if j == 0:
                    break
                j = m.body_parentid[j]
        targets = [(name, index) for name, index, _ in means]
        targets += [("dof_M0", i) for i in range(nv)] + [("body_subtreemass", b) for b in range(m.nbody)]
        self.lin = np.zeros((len(targets), nv + 2))  # times [w - 1, F - 1, 1]
        self.lin[:len(means), :nv] = self.p
        self.lin[len(means):len(means) + nv, nv] = np.diag(inertia_s)
        self.lin[len(means) + nv:, nv] = subtree @ np.where(scaled, m.body_mass, 0.0)
        self.base = np.array([getattr(m, name).reshape(-1)[i] for name, i in targets])
        self.lin[:, nv + 1] = self.base
        self.writes = []  # (a view of the model's field, or the field and its indices; y's rows)
        names = [name for name, _ in targets]
        for name in dict.fromkeys(names):
            sel = [k for k, n in enumerate(names) if n == name]
            index = np.array([targets[k][1] for k in sel])
            flat = getattr(m, name).reshape(-1)
            rows_of = slice(sel[0], sel[-1] + 1)
            if np.array_equal(index, np.arange(index[0], index[0] + len(index))):
                self.writes.append((flat[index[0]:index[0] + len(index)], None, rows_of))
            else:
                self.writes.append((flat, index, rows_of))
        self.z, self.y = np.zeros(nv + 2), np.zeros(len(targets))
        self.z[-1] = 1.0
        self.mu_view, self.den = self.z[:nv], np.zeros(nv)
        # actuator_acc0 = |x0 + (U diag(w - 1)) W^T| row by row.
        mujoco.mj_makeM(m, d)  # B, at the base masses the comPos above used
        mujoco.mj_factorM(m, d)
        self.acc_x0 = np.zeros_like(moments)
        if len(moments):
            mujoco.mj_solveM(m, d, self.acc_x0, moments)
        self.acc_u, self.acc_wt = moments @ w_mat, np.ascontiguousarray(w_mat.T)
        # x = [U diag(w - 1), x0] @ [W^T; I]: the right half of the buffer holds x0 throughout.
        self.acc_buf = np.concatenate([np.zeros_like(moments), self.acc_x0], axis=1)
        self.acc_stack = np.concatenate([self.acc_wt, np.eye(nv)])
        self.acc_left = self.acc_buf[:, :nv]
        self.acc_x = np.zeros_like(moments)
        self.acc_out = m.actuator_acc0
        mixed = (subtree @ scaled > 0) & (subtree @ (~scaled & (m.body_mass > 0)) > 0)
        cams = np.where(m.cam_targetbodyid >= 0, m.cam_targetbodyid, m.cam_bodyid)
        lights = np.where(m.light_targetbodyid >= 0, m.light_targetbodyid, m.light_bodyid)
        self.follow = bool(mixed[cams].any() or mixed[lights].any())
        if self.follow:
            modes = m.cam_mode.copy(), m.light_mode.copy()
            m.cam_mode[:], m.light_mode[:] = 0, 0  # fixed, as setConst computes them
            mujoco.mj_camlight(m, d)
            m.cam_mode[:], m.light_mode[:] = modes
            self.cams, self.cam_xpos = cams, d.cam_xpos.copy()
            self.lights, self.light_xpos = lights, d.light_xpos.copy()
        self.simple_scaled = bool((m.body_simple[ids] == 2).any())
        views = isinstance(ids, slice)
        self.mass_out = m.body_mass[ids] if views else None
        self.inertia_out = m.body_inertia[ids] if views else None

    def _inertia_matrix(self) -> np.ndarray:
        m, d = self.model, self.data
        d.qpos[:] = m.qpos0
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_makeM(m, d)
        full = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, full)
        return full

    @classmethod
    def build(cls, model: mujoco.MjModel, ids: np.ndarray | slice) -> ScaledMassConstants | None:
        """The constants for ``model``'s bodies ``ids``, or None where they cannot stand in for
        ``mj_setConst`` (see the class)."""
        if model.nv == 0:
            return None
        constants = cls(model, ids, mujoco.MjData(model))
        if constants.simple_scaled:
            return None
        # At F = 1 the closed forms, taken whole, give back what the compiler's setConst left.
        whole = np.sqrt(np.square(constants.acc_u @ constants.acc_wt).sum(1))
        checks = [(constants.p.sum(1), constants.base[:len(constants.p)]),
                  (whole, model.actuator_acc0)]
        for mine, theirs in checks:
            if len(theirs) and np.max(np.abs(mine - theirs) / np.maximum(np.abs(theirs), 1e-300)) > 1e-12:
                return None
        return constants

    def apply(self, mass: float) -> None:
        """Set the scaled bodies' total mass to ``mass`` and every constant that depends on it."""
        m, factor = self.model, mass / self.base_total
        if self.mass_out is not None:
            np.multiply(self.base_mass, factor, out=self.mass_out)
            np.multiply(self.base_inertia, factor, out=self.inertia_out)
        else:
            m.body_mass[self.ids] = self.base_mass * factor
            m.body_inertia[self.ids] = self.base_inertia * factor
        g = factor - 1.0
        w_minus_1, den = self.mu_view, self.den
        np.multiply(self.mu, g, out=w_minus_1)  # s = (F - 1) mu
        np.subtract(-1.0, w_minus_1, out=den)
        np.divide(w_minus_1, den, out=w_minus_1)  # w - 1 = -s / (1 + s)
        self.z[-2] = g
        y = np.matmul(self.lin, self.z, out=self.y)
        for view, index, rows in self.writes:
            if index is None:
                view[:] = y[rows]
            else:
                view[index] = y[rows]
        if len(self.acc_x0):
            np.multiply(self.acc_u, w_minus_1, out=self.acc_left)
            x = np.matmul(self.acc_buf, self.acc_stack, out=self.acc_x)
            np.square(x, out=x)
            np.sqrt(x.sum(1), out=self.acc_out)
        if self.follow:
            mujoco.mj_comPos(m, self.data)
            m.cam_poscom0[:] = self.cam_xpos - self.data.subtree_com[self.cams]
            m.light_poscom0[:] = self.light_xpos - self.data.subtree_com[self.lights]


_GEAR_ONLY = PhysicsSchema(params=("actuator_strength",))


def _write(array: np.ndarray, value: Any, ids: Mapping[str, int], every: Any) -> None:
    """Write a checked request's value into a model field: per element (a mapping, by ``ids``)
    or into every row of ``every``; a number into a 2-D field's first column (sliding friction,
    the contact time constant), a vector into the whole row."""
    items = [(ids[k], v) for k, v in value.items()] if isinstance(value, dict) else [(every, value)]
    for where, v in items:
        if array.ndim == 2 and not isinstance(v, list):
            array[where, 0] = v
        else:
            array[where] = v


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
    compiler sums in its own order. On models of ``CLOSED_FORM_MIN_DOFS`` dofs or more a scalar
    mass, one factor on all its bodies, takes ``ScaledMassConstants`` instead: the same fields in
    closed form, to 1e-13 of ``mj_setConst`` (the inverse weights) at about half its cost.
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
        self.scalar_views = (self.body_mass[ids], self.inertia[ids])
        # Every mass edit scales the compiled model's masses and inertias, not the last edit's:
        # a value gives the same bits whatever edits came before it.
        self.base_mass, self.base_inertia = self.body_mass.copy(), self.inertia.copy()
        self.scalar_base = (self.base_mass[ids], self.base_inertia[ids])
        self.scalar_base_total = sum(self.scalar_base[0].tolist())
        self.scaled_mass: ScaledMassConstants | None | bool = None
        """A scalar mass's constants in closed form (``ScaledMassConstants``), set up at the first
        scalar mass edit; False where ``mj_setConst`` recomputes them."""
        self.stat, self.bodies, self.nv = model.stat, model.body_mass[1:], model.nv
        # A strength scales the gear the model was built with (the request's factor is on the
        # default gear: the model's gear over its factors as built).
        built = read_xi(model, _GEAR_ONLY, facts.index, facts.gravity_xy, gear=facts.gear)
        factors = np.ones(model.nu)
        for name, value in built.get("actuator_strength", {}).items():
            factors[facts.index["actuator_strength"][name]] = value
        safe = np.where(factors == 0, 1.0, factors)
        self.gear, self.base_gear = model.actuator_gear, facts.gear
        # The per-element fields a request writes, with the rows its scalar form sets.
        self.fields = (("damping", self.damping, self.robot_dofs),
                       ("friction", self.friction, slice(None)),
                       ("stiffness", model.jnt_stiffness, list(facts.index.get("stiffness", {}).values())),
                       ("solref", model.geom_solref, slice(None)))
        # acc0 of a unit strength at this model's masses (to rounding: a division).
        self.base_acc0 = model.actuator_acc0 / np.abs(safe)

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
        for name, array, every in self.fields:
            if name in request:
                _write(array, request[name], index[name], every)
        if "actuator_strength" in request:
            strength = request["actuator_strength"]
            factors = np.ones(len(self.gear))
            if isinstance(strength, dict):
                for name, value in strength.items():
                    factors[index["actuator_strength"][name]] = value
            else:
                factors[:] = strength
            # The gear, and the acceleration a unit control gives (|M^-1 moment|, linear in it).
            np.multiply(self.base_gear, factors[:, None], out=self.model.actuator_gear)
            np.multiply(self.base_acc0, np.abs(factors), out=self.model.actuator_acc0)
        option = self.model.opt
        if "wind" in request:
            wind = request["wind"]
            if isinstance(wind, list):
                option.wind[:] = wind
            else:
                option.wind[0] = wind
        if "viscosity" in request:
            option.viscosity = request["viscosity"]
        if "medium_density" in request:
            option.density = request["medium_density"]
        if "mass" in request:
            mass, body_mass, inertia = request["mass"], self.body_mass, self.inertia
            if isinstance(mass, dict):
                base_mass, base_inertia = self.base_mass, self.base_inertia
                for name, value in mass.items():
                    body = index["mass"][name]
                    factor = value / base_mass[body]
                    body_mass[body] = base_mass[body] * factor
                    inertia[body] = base_inertia[body] * factor
                mujoco.mj_setConst(self.model, self.scratch)
            else:
                if self.scaled_mass is None:
                    self.scaled_mass = (self.model.nv >= CLOSED_FORM_MIN_DOFS and ScaledMassConstants.build(
                        self.model, self.scalar_ids)) or False
                if self.scaled_mass:
                    self.scaled_mass.apply(mass)
                else:
                    masses, inertias = self.scalar_views
                    base_masses, base_inertias = self.scalar_base
                    factor = mass / self.scalar_base_total
                    np.multiply(base_masses, factor, out=masses)
                    np.multiply(base_inertias, factor, out=inertias)
                    if not isinstance(self.scalar_ids, slice):  # copies, not views: write back
                        body_mass[self.scalar_ids], inertia[self.scalar_ids] = masses, inertias
                    mujoco.mj_setConst(self.model, self.scratch)
            # The compiler's statistics over bodies and dofs, summed in order as it does.
            stat = self.stat
            stat.meanmass = sum(self.bodies.tolist()) / len(self.bodies)
            stat.meaninertia = sum(self.dof_M0.tolist()) / self.nv
