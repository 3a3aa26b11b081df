"""``XiEnv``: the mixin that gives a MuJoCo env its physics parameters (``XiParameters``: all share it).

The model edit stays apart from the task: a subclass of a Gymnasium MuJoCo env (or of
``MujocoEnv`` itself) adds this mixin first and declares its ``physics`` schema; reward,
termination and observation stay those of the env it extends. The mixin takes the physics
keywords out of the constructor's arguments, builds the model through ``physics.build_model``
in place of ``MujocoEnv._initialize_simulation``, and can rebuild it later (``set_xi``) or edit
the live model in place (``update_xi``, for gravity, damping, friction and mass) for physics that
changes between or within episodes.
"""

from __future__ import annotations

import functools
import inspect
import os
import warnings
from collections.abc import Mapping
from typing import Any, ClassVar

import mujoco
from gymnasium import utils
from gymnasium.envs.mujoco.mujoco_env import MujocoEnv

from mvc_envs.physics import (
    LIVE_PARAMS,
    LiveEditor,
    body_volume,
    build_model,
    can_edit_live,
    instability_count,
    model_facts,
    read_xi,
    unstable_message,
)
from mvc_envs.xi import PARAMETERS, PhysicsSchema, merge_xi, normalize_request


@functools.cache
def _accepted_keywords(cls: type) -> frozenset[str]:
    """Keywords the env classes above the mixin accept, up to and including ``MujocoEnv``."""
    names: set[str] = set()
    for klass in cls.__mro__:
        if klass is XiEnv or "__init__" not in vars(klass):
            continue
        params = inspect.signature(vars(klass)["__init__"]).parameters.values()
        names.update(p.name for p in params if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY))
        if klass is MujocoEnv:
            break
    names.discard("self")
    return frozenset(names)


class XiParameters:
    """What every Xi env has, whatever simulates it: a schema, a request, a model built from them.

    A subclass declares ``env_id`` and its ``physics`` schema and sets ``fullpath`` (its MJCF
    file) before the first ``_compile``; ``build_model`` then edits and compiles the model, and
    ``xi``, ``default_xi`` and ``xi_request`` report on it; ``update_xi`` edits the live
    ``model`` where it can. A subclass provides ``model`` (the ``MjModel`` it simulates) and
    ``set_xi`` (its rebuild): ``XiEnv`` (Gymnasium's MuJoCo envs) and ``mvc_envs.dmc.DmcXiEnv``
    (the dm_control suite) are the two simulators built on it.

    ## The parameters every model has
    Each env's docstring documents its own parameters; these every env takes as well, unless
    its schema refuses one (saying why: ``solref`` where contacts are off, as ``friction``):

    | Parameter           | Scalar form means                             | Unit, bounds  |
    |---------------------|-----------------------------------------------|---------------|
    | `actuator_strength` | a factor on every actuator's gear (0: dead)   | 1, >= 0       |
    | `stiffness`         | stiffness of every robot joint                | N*m/rad, >= 0 |
    | `armature`          | armature (rotor inertia) of every robot joint | kg*m^2, >= 0  |
    | `solref`            | contact time constant of every geom           | s, > 0        |
    | `wind`              | x-component of the medium's velocity          | m/s           |
    | `viscosity`         | viscosity of the medium                       | Pa*s, >= 0    |
    | `medium_density`    | density of the medium                         | kg/m^3, >= 0  |
    | `timestep`          | simulation timestep (the env step keeps its duration) | s, > 0 |

    Mapping forms: ``actuator_strength`` by actuator (an unnamed one by its joint),
    ``stiffness`` and ``armature`` by robot joint, ``solref`` by colliding geom (a number, or
    [time constant, damping ratio]); ``wind`` also takes a 3-vector.
    ``friction`` also takes a 3-vector (sliding, torsional, rolling), for all geoms or per geom.
    MuJoCo's fluid forces (its inertia-box model, on every body with mass) act through a medium
    of some density or viscosity: a ``wind`` without either blows in air (``medium_density``
    1.204). A ``timestep`` changes how many simulation steps an env step takes (``frame_skip``;
    dm_control's sub-steps) so that ``dt``, which v5's velocities and rewards divide by, stays:
    it must divide the env step into whole steps. A contact mixes its geoms' ``solref`` by their
    ``solmix`` (equal weights by default). All but ``armature`` and ``timestep`` are edited live
    (``update_xi``), as a recompile gives them (the gear's ``actuator_acc0`` to rounding).
    """

    physics: ClassVar[PhysicsSchema]
    env_id: ClassVar[str]
    fullpath: str

    def _take_request(self, kwargs: dict[str, Any], valid: frozenset[str]) -> dict[str, Any]:
        """Pop the physics keywords out of ``kwargs``; ``ValueError`` for any keyword not in ``valid``."""
        request = {k: kwargs.pop(k) for k in list(kwargs) if k in PARAMETERS}
        for key in kwargs:
            if key not in valid:
                from mvc_envs.challenges import SPEC_KEYWORDS

                raise ValueError(
                    f"unknown keyword {key!r} for {self.env_id}; physics parameters: "
                    f"{', '.join(self.physics.params)}; env keywords: {', '.join(sorted(valid))}; "
                    f"challenge keywords: {', '.join(SPEC_KEYWORDS)}"
                )
        return request

    xi_version = 0
    """Counts the changes of physics (builds and live edits), so a reader can tell it is stale."""

    def _compile(self, request: dict[str, Any]) -> mujoco.MjModel:
        self.mj_spec, model, self._xi = build_model(self.fullpath, self.physics, request, self.env_id)
        self._xi_stale: set[str] = set()
        self.xi_version += 1
        self._xi_checked = self._check(request)
        self.adapt_task(model)
        return model

    def _check(self, request: dict[str, Any]) -> dict[str, Any]:
        facts = model_facts(self.fullpath, self.physics)
        checked = normalize_request(request, self.physics, facts.names, self.env_id)
        if "timestep" in checked:
            self._steps_per_step(checked["timestep"], facts.timestep)
        return checked

    def _steps_per_step(self, timestep: float, default: float) -> int:
        """Simulation steps per env step at ``timestep``, so that the env step keeps its duration
        (``default`` times the steps the env was made with); ``ValueError`` where that is not a
        whole number."""
        base = self._base_steps()
        ratio = default * base / timestep
        if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
            valid = ", ".join(f"{default * base / k:g}" for k in range(1, 5))
            raise ValueError(f"timestep={timestep} does not divide {self.env_id}'s step of "
                             f"{default * base:g} s into whole simulation steps; valid: {valid}, ...")
        return int(round(ratio))

    def _base_steps(self) -> int:
        """Simulation steps per env step at the default timestep."""
        return 1

    def check_xi(self, request: Mapping[str, Any]) -> dict[str, Any]:
        """Check a request against this env without applying it (no compile): the request
        with plain floats, or ``ValueError`` naming what is wrong and what is valid."""
        return self._check({k: v for k, v in request.items() if v is not None})

    def adapt_task(self, model: mujoco.MjModel) -> None:
        """Let the task follow a newly built model (nothing by default; the Reacher scales its
        target disc with the arm's reach)."""

    @property
    def xi(self) -> dict[str, Any]:
        """The full, resolved physics parameters this env simulates (JSON-serialisable)."""
        stale = self._xi_stale
        if stale:  # live edits since the last read: read those parameters back from the model
            facts = model_facts(self.fullpath, self.physics)
            self._xi.update(read_xi(self.model, self.physics, facts.index, facts.gravity_xy,
                                    params=stale, volumes=self._volumes, gear=facts.gear,
                                    massless=facts.massless_geoms,
                                    friction0=facts.friction))
            self._xi_stale = set()
        return _copy(self._xi)

    @property
    def default_xi(self) -> dict[str, Any]:
        """The physics parameters of the unedited model."""
        return _copy(model_facts(self.fullpath, self.physics).default_xi)

    @property
    def unnamed_bodies(self) -> dict[str, int]:
        """``mass`` / ``density`` -> how many bodies the parameter's scalar form changes that
        its mapping form cannot name (unnamed bodies, as the Ant's lower legs)."""
        return dict(model_facts(self.fullpath, self.physics).unnamed)

    @property
    def xi_request(self) -> dict[str, Any]:
        """The physics keywords this env was built from (what the user asked for)."""
        return _copy(self._xi_request)

    def update_xi(self, request: Mapping[str, Any] | None = None, /, *, rebuild: bool = False,
                  **params: Any) -> bool:
        """Change some physics parameters and keep the others; return whether it was in place.

        The change (a mapping, keywords, or both: ``update_xi(gravity=-5)``) is merged over the
        current request, entry by entry for mapping forms (``merge_xi``); ``None`` returns a
        parameter to its default. Where it changes only live values (gravity, damping,
        friction, mass; ``physics.can_edit_live``), the live model is edited in place: no
        recompile, and the state is kept, so this also serves changes within an episode (True).
        A change that needs a recompile (length, density, a parameter back to its default, a
        per-geom friction newly named) raises ``ValueError`` saying so, unless ``rebuild=True``:
        then the model is rebuilt as ``set_xi`` does (the state is reset; call ``reset``
        afterwards) and the result is False. A bad request raises ``ValueError`` and changes
        nothing.
        """
        merged = merge_xi(self._xi_request, {**(request or {}), **params})
        request = {k: v for k, v in merged.items() if v is not None}
        checked = self._check(request)
        if not can_edit_live(self._xi_checked, checked):
            if not rebuild:
                changed = sorted(k for k in set(checked) | set(self._xi_checked)
                                 if checked.get(k) != self._xi_checked.get(k))
                raise ValueError(
                    f"changing {', '.join(changed) or 'nothing'} of {self.env_id} this way needs the "
                    f"model recompiled (live: the values of {', '.join(LIVE_PARAMS)} in the forms "
                    "already set); pass rebuild=True, or call set_xi, then reset")
            self.set_xi(request)
            return False
        editor = getattr(self, "_editor", None)
        if editor is None or editor.model is not self.model:  # made once per compiled model
            facts = model_facts(self.fullpath, self.physics)
            editor = self._editor = LiveEditor(self.model, facts)
            self._volumes = {b: body_volume(self.model, b, facts.massless_geoms)
                             for b in facts.names["density"]}
        editor.apply(checked)
        # ``xi`` reads back, when next asked, what a live edit can change (a mass changes the
        # density too): a change within an episode does not pay for a read nobody makes.
        stale = self._xi_stale.union(checked.keys() & LIVE_PARAMS)
        if "mass" in stale and "density" in self.physics.params:
            stale.add("density")
        self._xi_stale = stale
        self._xi_checked = checked
        self.xi_version += 1
        self._remember(request)
        return True

    def _remember(self, request: dict[str, Any]) -> None:
        # The request is what pickling and deepcopy rebuild the env from.
        self._xi_request = dict(request)
        self._ezpickle_kwargs = {
            **{k: v for k, v in self._ezpickle_kwargs.items() if k not in PARAMETERS},
            **request,
        }


class XiEnv(XiParameters):
    """Mixin for MuJoCo envs whose physics is set from the MJCF model at construction.

    Physics keywords (``gravity``, ``mass``, ``length``, ``damping``, ``density``, ``friction``;
    those the env's ``physics`` schema lists) are taken out of the constructor's keywords; all
    other keywords go to the env this mixin extends, unchanged.
    """

    def fixed_keywords(self) -> dict[str, Any]:
        """Constructor keywords of the class below that this env sets itself (none by default).

        A user may not pass these, nor ``model_path`` and ``observation_space``, which the
        Gymnasium v5 envs set themselves.
        """
        return {}

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        fixed = self.fixed_keywords()
        valid = _accepted_keywords(type(self)) - {"model_path", "observation_space", *fixed}
        request = self._take_request(kwargs, valid)
        self._xi_request = request
        default_skip = _default_frame_skip(type(self))
        self._frame_skip = int(fixed.get("frame_skip", kwargs.get("frame_skip", default_skip)))
        super().__init__(*args, **fixed, **kwargs)
        # Record what this class received, physics included, so pickling and deepcopy rebuild it.
        utils.EzPickle.__init__(self, *args, **kwargs, **request)

    @property
    def frame_skip(self) -> int:
        """Simulation steps per env step: those the env was made with, times the default
        timestep over the current one, so that ``dt`` (the env step's duration, which v5's
        velocities and rewards divide by) stays the same when ``timestep`` changes."""
        model = getattr(self, "model", None)
        if model is None:
            return self._frame_skip
        default = model_facts(self.fullpath, self.physics).timestep
        if model.opt.timestep == default:
            return self._frame_skip
        return self._steps_per_step(float(model.opt.timestep), default)

    @frame_skip.setter
    def frame_skip(self, value: int) -> None:
        self._frame_skip = int(value)

    def _base_steps(self) -> int:
        return self._frame_skip

    def _initialize_simulation(self) -> tuple[mujoco.MjModel, mujoco.MjData]:
        model = self._compile(self._xi_request)
        # As MujocoEnv does: grow the offscreen framebuffer to the render size, never shrink it.
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, self.width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, self.height)
        return model, mujoco.MjData(model)

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        """The step of the env this mixin extends; where MuJoCo's instability warnings rose in it,
        ``truncated`` is True and ``info["physics_unstable"]`` too, and Python warns once."""
        before = instability_count(self.data)
        obs, reward, terminated, truncated, info = super().step(action)
        if instability_count(self.data) > before:
            truncated = True
            info["physics_unstable"] = True
            if not getattr(self, "_warned_unstable", False):
                self._warned_unstable = True
                warnings.warn(unstable_message(self.env_id), RuntimeWarning, stacklevel=2)
        return obs, reward, terminated, truncated, info

    def render(self) -> Any:
        """``MujocoEnv.render``, with what to set where no OpenGL context can be made."""
        return rendered(super().render, self.env_id, "before the env is made")

    def set_xi(self, request: dict[str, Any]) -> None:
        """Rebuild the model from a new request (all of it; unnamed parameters return to default).

        The state is reset to the model's initial state; call ``reset`` afterwards. A bad request
        raises ``ValueError`` and leaves the env as it was.
        """
        model = self._compile(request)
        model.vis.global_.offwidth = self.model.vis.global_.offwidth
        model.vis.global_.offheight = self.model.vis.global_.offheight
        self.model, self.data = model, mujoco.MjData(model)
        renderer = self.mujoco_renderer
        renderer.close()
        renderer.model, renderer.data, renderer._viewers, renderer.viewer = model, self.data, {}, None
        self.init_qpos = self.data.qpos.ravel().copy()
        self.init_qvel = self.data.qvel.ravel().copy()
        self._remember(request)


def rendered(render: Any, who: str, when: str) -> Any:
    """``render()``; where it fails for want of an OpenGL context and ``MUJOCO_GL`` is unset
    (a machine without a display), a ``RuntimeError`` that says what to set, and ``when``."""
    try:
        return render()
    except mujoco.FatalError as exc:
        if os.environ.get("MUJOCO_GL"):
            raise
        raise RuntimeError(f"{who} found no OpenGL context to render with: without a display, set "
                           f"MUJOCO_GL=egl (or osmesa) in the environment {when}") from exc


@functools.cache
def _default_frame_skip(cls: type) -> int:
    """The ``frame_skip`` default of the Gymnasium env below the mixin (1 where none)."""
    for klass in cls.__mro__:
        if klass is XiEnv or "__init__" not in vars(klass):
            continue
        parameter = inspect.signature(vars(klass)["__init__"]).parameters.get("frame_skip")
        if parameter is not None and parameter.default is not inspect.Parameter.empty:
            return int(parameter.default)
    return 1


def _copy(xi: dict[str, Any]) -> dict[str, Any]:
    return {k: (dict(v) if isinstance(v, dict) else list(v) if isinstance(v, list) else v)
            for k, v in xi.items()}
