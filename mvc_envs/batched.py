"""Batched physics: one vector env that steps many simulations, each with its own physics.

``gym.make_vec("HalfCheetahXi-v0", num_envs=64)`` returns a ``BatchedXiEnv`` for every MuJoCo
Xi id (the twelve tasks and their suite variants): a ``gymnasium.vector.VectorEnv`` over
``mujoco.batch.Batch``, which steps all simulations in one call on a thread pool.

    vec = gym.make_vec("HalfCheetahXi-v0", num_envs=3,
                       xis=[{}, {"gravity": -15}, {"mass": 20, "damping": {"bthigh": 12}}])
    vec = gym.make_vec("HopperXi-v0", num_envs=64, randomize={"mass": Uniform(2, 8)})

Sub-env i is ``gym.make(id, **kwargs, **xis[i])`` (wrapped in ``RandomizedXi(..., randomize)``
and then ``ScheduledXi(..., schedules, period, every_steps)`` where those are given), bit for bit:
its observations, rewards, terminations, truncations and infos equal those of a
``SyncVectorEnv`` of those envs reset with the same seeds and stepped with the same actions.
That is by construction where it can be: each sub-env keeps its single env, which draws its
reset noise from its own generator, applies its physics (``RandomizedXi``, ``ScheduledXi``,
live edits) to its own compiled model, and reports its reset info; the batch then steps the
simulations and ``mvc_envs.tasks`` computes the step's observation, reward and termination over
all rows at once, with the same arithmetic as the single env.

The physics reaches the batch in one of three ways, chosen at construction (``physics_mode``):
``"shared"`` where every sub-env has the same model; ``"expand"`` where the sub-envs' models
differ only in fields the batch can hold per simulation (``Batch.expand``): gravity, damping and
friction, whose compiled values are copied bit for bit; ``"models"`` where they differ in more
(mass, length, density: derived constants and statistics follow from the compiler), each
simulation then runs on its sub-env's own compiled model (``Batch.set_models``). A mass set by
``expand`` and ``set_const`` would differ from the compiler's in the last bits (the compiler sums
in its own order), so it goes through the sub-env's model instead.

A sub-env whose simulation goes unstable (MuJoCo's warnings of a bad ``qpos``, ``qvel`` or
``qacc`` rise in a step, or MuJoCo raises) is truncated with ``info["physics_unstable"]``, as its
single env's step is (``XiEnv.step``), and a ``RuntimeWarning`` names it once; the other
sub-envs go on.

The dm_control ids have no batched form: their tasks run Python per env.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Mapping, Sequence
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from mujoco import batch as mjbatch

from mvc_envs.challenges import SafetyXi, challenges_of
from mvc_envs.physics import UNSTABLE_WARNINGS, unstable_message
from mvc_envs.registration import BatchedEntry
from mvc_envs.tasks import Fields, PerEnv, Task, task_of
from mvc_envs.wrappers import RandomizedXi, ScheduledXi, scheduled_values

EXPANDED_FIELDS = {"gravity": ("opt.gravity",), "damping": ("dof_damping",),
                   "friction": ("geom_friction",)}
"""Live parameters whose edits write only fields that a batch holds per simulation."""

_INTEGRATION = mujoco.mjtState.mjSTATE_INTEGRATION


def batched_ids() -> list[str]:
    """The registered ids that have a batched form (``gym.make_vec`` returns a ``BatchedXiEnv``)."""
    return sorted(i for i, s in gym.registry.items() if isinstance(s.vector_entry_point, BatchedEntry))


def _entry_class(env_id: str) -> type:
    spec = gym.spec(env_id)
    entry = spec.entry_point
    creator = gym.envs.registration.load_env_creator(entry) if isinstance(entry, str) else entry
    return getattr(creator, "env_class", creator)  # an Xi id's XiEntry makes its class


def _model_fields(model: mujoco.MjModel) -> dict[str, Any]:
    """Every numeric field of a model that can differ between two models of one layout."""
    fields = {n: getattr(model, n) for n in dir(model) if not n.startswith("_")}
    out = {n: v for n, v in fields.items() if isinstance(v, np.ndarray) and v.dtype.kind in "iuf"}
    for group in ("opt", "stat"):
        obj = getattr(model, group)
        for n in dir(obj):
            value = getattr(obj, n)
            if not n.startswith("_") and not callable(value):
                out[f"{group}.{n}"] = np.asarray(value)
    return out


def _differing(a: mujoco.MjModel, b: mujoco.MjModel) -> set[str]:
    fa, fb = _model_fields(a), _model_fields(b)
    return {n for n, v in fa.items()
            if v.shape != fb[n].shape or not np.array_equal(v, fb[n], equal_nan=True)}


def _field(model: mujoco.MjModel, name: str) -> np.ndarray:
    group, _, attr = name.partition(".")
    return np.asarray(getattr(model.opt, attr)) if group == "opt" else getattr(model, name)


class BatchedXiEnv(VectorEnv):
    """Many simulations of one Xi task, each with its own physics, stepped by ``mujoco.batch``.

    Args:
        env_id: a MuJoCo Xi id (``batched_ids()``).
        num_envs: the number of sub-envs (>= 1).
        xis: one physics request per sub-env (mappings of ``gym.make`` physics keywords), over
            ``kwargs``; default: ``kwargs`` for every sub-env.
        num_threads: threads stepping the simulations (0: every CPU); default: the cores this
            process may use.
        autoreset_mode: Gymnasium's ``AutoresetMode`` (default ``NEXT_STEP``), or its value.
        randomize: distributions redrawn at every reset of each sub-env, seeded per sub-env
            (``RandomizedXi``'s).
        schedules, period, every_steps: physics that changes along schedules (``ScheduledXi``'s).
        render_envs: the sub-envs whose frames ``render`` returns (default: sub-env 0).
        **kwargs: the keywords of ``gym.make(env_id)``: physics and the v5 keywords, for every
            sub-env (``max_episode_steps`` too).
    """

    def __init__(
        self,
        env_id: str,
        num_envs: int = 1,
        *,
        xis: Sequence[Mapping[str, Any]] | None = None,
        num_threads: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        randomize: Mapping[str, Any] | None = None,
        schedules: Mapping[str, Any] | None = None,
        period: int = 1,
        every_steps: int | None = None,
        render_envs: Sequence[int] = (0,),
        **kwargs: Any,
    ) -> None:
        if env_id not in gym.registry:
            raise ValueError(f"unknown env id {env_id!r}; ids with a batched form: "
                             f"{', '.join(batched_ids())}")
        cls = _entry_class(env_id)
        task_cls = task_of(cls) if isinstance(cls, type) else None
        if task_cls is None:
            raise ValueError(f"{env_id} has no batched form (its task runs Python per env); ids with "
                             f"one: {', '.join(batched_ids())}; use gym.make_vec({env_id!r}, "
                             "vectorization_mode='sync')")
        if not (isinstance(num_envs, int) and not isinstance(num_envs, bool) and num_envs >= 1):
            raise ValueError(f"num_envs must be an int >= 1, got {num_envs!r}")
        if xis is None:
            xis = [{}] * num_envs
        elif isinstance(xis, Mapping) or not isinstance(xis, Sequence):
            raise ValueError(f"xis must be a list of mappings, one per sub-env, got {xis!r}")
        elif len(xis) != num_envs:
            raise ValueError(f"xis has {len(xis)} entries for num_envs={num_envs}; give one physics "
                             "request per sub-env")
        if num_threads is None:
            num_threads = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
        if not (isinstance(num_threads, int) and not isinstance(num_threads, bool) and num_threads >= 0):
            raise ValueError(f"num_threads must be an int >= 0 (0: every CPU), got {num_threads!r}")
        try:
            self.autoreset_mode = AutoresetMode(autoreset_mode)
        except ValueError:
            raise ValueError(f"unknown autoreset_mode {autoreset_mode!r}; valid: "
                             f"{', '.join(m.value for m in AutoresetMode)}") from None
        render_envs = list(render_envs)
        if any(not (isinstance(i, int) and 0 <= i < num_envs) for i in render_envs):
            raise ValueError(f"render_envs must be sub-env indices in [0, {num_envs}), got {render_envs}")
        from mvc_envs.challenges import SPEC_KEYWORDS

        per_env = sorted({k for xi in xis if isinstance(xi, Mapping) for k in xi} & set(SPEC_KEYWORDS))
        if per_env:
            raise ValueError(f"the Real-World RL challenges ({', '.join(per_env)}) apply to every "
                             f"sub-env alike: give them as keywords of the batched env, not in xis")
        self.env_id, self.num_envs, self.render_envs = env_id, num_envs, render_envs
        spec = gym.spec(env_id)
        self.envs: list[gym.Env] = []
        """The sub-envs' single envs: each resets its sub-env and holds its physics."""
        for i, xi in enumerate(xis):
            if not isinstance(xi, Mapping):
                raise ValueError(f"xis[{i}] must be a mapping of physics keywords, got {xi!r}")
            try:
                env = gym.make(spec, disable_env_checker=True, **{**kwargs, **xi})
                if randomize:
                    env = RandomizedXi(env, randomize)
                if schedules:
                    env = ScheduledXi(env, schedules, period=period, every_steps=every_steps)
            except (ValueError, TypeError) as exc:
                raise ValueError(f"sub-env {i} of {env_id}: {exc}") from None
            self.envs.append(env)
        first = self.envs[0].unwrapped
        skips = sorted({e.unwrapped.frame_skip for e in self.envs})
        if len(skips) > 1:
            raise ValueError(f"the sub-envs of {env_id} take {skips} simulation steps per env step "
                             "(their timesteps differ): one batch steps them all alike; give them one "
                             "timestep, or use gym.make_vec(..., vectorization_mode='sync')")
        self.metadata = {**first.metadata, "autoreset_mode": self.autoreset_mode}
        self.render_mode = first.render_mode
        self.spec = None
        self.single_observation_space = self.envs[0].observation_space  # a challenge may add dims
        self.single_action_space = first.action_space
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        limit = self.envs[0].get_wrapper_attr("_max_episode_steps") if _has_limit(self.envs[0]) else None
        self.max_episode_steps: int | None = limit
        self.num_threads = num_threads

        models = [e.unwrapped.model for e in self.envs]
        # The RWRL challenges of each sub-env (outermost first), which step() applies as the
        # sub-env's stack does; a perturb_spec inside the stack is a schedule like the others.
        self._challenges = [challenges_of(e) for e in self.envs]
        self._safety_data = mujoco.MjData(models[0]) if any(
            isinstance(c, SafetyXi) for c in self._challenges[0]) else None
        inner = {k for e in self.envs for k in (scheduled_values(e) or {})}
        dynamic = {key.partition(".")[0] for key in [*(randomize or {}), *(schedules or {}), *inner]}
        requests = [repr(sorted(e.unwrapped._xi_checked.items())) for e in self.envs]
        self.physics_mode, fields = _choose_mode(models, requests, dynamic)
        self._fields = sorted(fields)
        # cfrc_ext is what mj_rnePostConstraint computes after the step (Gymnasium's MuJoCo envs
        # call it then): a persistent batch keeps each simulation's MjData for that call.
        self._contact_forces = task_cls.needs_contact_forces
        self._batch = mjbatch.Batch(models[0], num_envs, num_threads, persistent=self._contact_forces)
        if self.physics_mode == "models":
            self._batch.set_models(models)
        for name in self._fields:
            rows = self._batch.expand(name)
            for i, model in enumerate(models):
                rows[i] = _field(model, name)
        self._models = models
        self._versions = [e.unwrapped.xi_version for e in self.envs]
        self._per = PerEnv(np.stack([m.body_mass for m in models]),
                           np.stack([e.unwrapped.init_qpos for e in self.envs]))
        self._f = Fields(self._batch)
        self._task: Task = task_cls(first)
        for name in self._task.derived:
            if name != "cfrc_ext":
                getattr(self._f, name)
        if self._contact_forces:
            self._scratch = mujoco.MjData(models[0])
            self._f.cfrc_ext = np.zeros((num_envs, *self._scratch.cfrc_ext.shape))
        self._frame_skip = first.frame_skip
        self._state = np.zeros(mujoco.mj_stateSize(models[0], _INTEGRATION))
        self._unstable_rows = [int(w) for w in UNSTABLE_WARNINGS]
        self._warned: set[int] = set()
        self._scheduled = any(scheduled_values(e) is not None for e in self.envs)
        self._ticking = bool(schedules) and every_steps is not None
        self._xi_info: dict[str, np.ndarray] = {}
        self._elapsed = np.zeros(num_envs, dtype=np.int64)
        self._autoreset = np.zeros(num_envs, dtype=bool)
        self.closed = False

    # --- physics -----------------------------------------------------------------------------

    @property
    def xis(self) -> list[dict[str, Any]]:
        """Each sub-env's resolved physics (its single env's ``xi``)."""
        return [e.unwrapped.xi for e in self.envs]

    def get_xi(self, index: int) -> dict[str, Any]:
        """Sub-env ``index``'s resolved physics."""
        return self.envs[index].unwrapped.xi

    def _sync(self, changed: Sequence[int]) -> None:
        """Bring the batch's physics of the sub-envs ``changed`` to their single envs' models."""
        rebind = False
        for i in changed:
            env = self.envs[i].unwrapped
            if env.xi_version == self._versions[i]:
                continue
            self._versions[i] = env.xi_version
            model = env.model
            if self.physics_mode == "expand":
                for name in self._fields:
                    self._batch.expand(name)[i] = _field(model, name)
            elif self.physics_mode == "models":
                rebind = True
            self._models[i] = model
            self._per.body_mass[i] = model.body_mass
            self._per.init_qpos[i] = env.init_qpos
        if rebind:  # the batch reads caller models afresh only when they are set again
            self._batch.set_models(self._models)

    # --- the vector env ----------------------------------------------------------------------

    def reset(self, *, seed: int | Sequence[int | None] | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset the sub-envs (all, or those of ``options["reset_mask"]``), as ``SyncVectorEnv``:
        an int seed gives sub-env i ``seed + i``; a list gives one seed per sub-env."""
        n = self.num_envs
        if seed is None:
            seeds = [None] * n
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(n)]
        else:
            seeds = list(seed)
            if len(seeds) != n:
                raise ValueError(f"a list of seeds must have num_envs={n} entries, got {len(seeds)}")
        super().reset(seed=int(seed) if isinstance(seed, (int, np.integer)) else None)
        options = dict(options) if options else None
        mask = np.ones(n, dtype=bool)
        if options is not None and "reset_mask" in options:
            mask = options.pop("reset_mask")
            if not (isinstance(mask, np.ndarray) and mask.shape == (n,) and mask.dtype == np.bool_):
                raise ValueError(f"options['reset_mask'] must be a bool array of shape ({n},)")
            if not mask.any():
                raise ValueError("options['reset_mask'] must reset at least one sub-env")
        ids = np.flatnonzero(mask)
        obs = np.zeros(self.observation_space.shape, dtype=self.single_observation_space.dtype)
        infos: dict[str, Any] = {}
        for i in ids.tolist():
            obs[i], info = self.envs[i].reset(seed=seeds[i], options=options)
            infos = self._add_info(infos, info, i)
        self._start(ids)
        if not mask.all():
            obs[~mask] = self._last_obs[~mask]
        self._last_obs = obs
        return obs.copy(), infos

    def _start(self, ids: np.ndarray) -> None:
        """The sub-envs ``ids`` were reset by their single envs: start their simulations there."""
        self._sync(ids.tolist())
        state = self._batch.state
        for i in ids.tolist():
            env = self.envs[i].unwrapped
            mujoco.mj_getState(env.model, env.data, self._state, _INTEGRATION)
            state[i] = self._state
        self._batch.forward(ids if len(ids) < self.num_envs else None)
        self._elapsed[ids] = 0
        self._autoreset[ids] = False
        if self._scheduled:
            self._update_xi_info(ids)

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Step every sub-env (in ``NEXT_STEP`` mode, those that ended last step are reset instead)."""
        n = self.num_envs
        actions = np.asarray(actions)
        if actions.shape != self.action_space.shape:
            raise ValueError(f"actions must have shape {self.action_space.shape} (num_envs, "
                             f"*action_shape), got {actions.shape}")
        if self.autoreset_mode == AutoresetMode.NEXT_STEP:
            resetting = self._autoreset.copy()
        else:  # SAME_STEP reset within the last step; DISABLED leaves resets to the caller
            resetting = np.zeros(n, dtype=bool)
        stepping = ~resetting
        all_step = bool(stepping.all())
        ids = None if all_step else np.flatnonzero(stepping)
        task, f, batch = self._task, self._f, self._batch
        # Every sub-env has the same challenges (they come from the env's keywords), or none.
        challenged = np.flatnonzero(stepping).tolist() if self._challenges[0] else []
        if challenged:  # each sub-env's challenges turn its action into the one it acts on
            actions = actions.astype(np.promote_types(actions.dtype, np.float32))
            for i in challenged:
                action = actions[i]
                for layer in self._challenges[i]:
                    action = layer.act(action)
                actions[i] = action
        controls = task.controls(actions)
        if all_step:
            f.ctrl[:] = controls
        else:
            f.ctrl[ids] = controls[ids]
        before = task.before(f, self._per)
        counts = self._batch.warning[:, self._unstable_rows, 1].sum(axis=1)
        failed = np.zeros(n, dtype=bool)
        if all_step or len(ids):
            try:
                batch.step(ids, nstep=self._frame_skip)
            except mjbatch.SimulationError as exc:  # those kept their state; the others ran
                failed[exc.ids] = True
                self._warn(exc.ids, f"; MuJoCo raised: {batch.error(int(exc.ids[0]))}")
        if self._contact_forces:
            self._post_constraint(np.flatnonzero(stepping & ~failed).tolist())
        out = task.step(f, before, actions, self._per)
        rewards = np.array(out.reward, dtype=np.float64)
        if self._challenges[0]:
            obs = np.zeros(self.observation_space.shape, dtype=self.single_observation_space.dtype)
            added: dict[int, dict[str, Any]] = {}
            for i in challenged:
                state = None
                if self._safety_data is not None:
                    data = batch.get_data(i, self._safety_data)
                    state = (data.qpos, data.qvel)
                row, reward, info = np.asarray(out.obs[i]), float(rewards[i]), {}
                for layer in reversed(self._challenges[i]):
                    row, reward, info = layer.observe(row, reward, info, state)
                obs[i], rewards[i], added[i] = row, reward, info
        else:
            obs = np.asarray(out.obs, dtype=self.single_observation_space.dtype).copy()
            added = {}
        terminated = (np.zeros(n, dtype=bool) if out.terminated is None
                      else np.array(out.terminated, dtype=bool))
        self._elapsed[stepping] += 1
        truncated = np.zeros(n, dtype=bool)
        if self.max_episode_steps is not None:
            truncated = self._elapsed >= self.max_episode_steps
        unstable = (self._batch.warning[:, self._unstable_rows, 1].sum(axis=1) > counts) | failed
        unstable &= stepping
        infos: dict[str, Any] = {}
        if stepping.any():
            infos = self._step_infos(out.info, stepping)
            for i, info in added.items():
                infos = self._add_info(infos, info, i)
        if unstable.any():  # as each single env reports it (XiEnv.step)
            truncated |= unstable
            infos["physics_unstable"], infos["_physics_unstable"] = unstable.copy(), unstable.copy()
            self._warn(np.flatnonzero(unstable & ~failed))
        if self._ticking:
            moved = [i for i in np.flatnonzero(stepping).tolist() if self.envs[i].tick()]
            if moved:
                self._sync(moved)
                self._update_xi_info(np.array(moved))
        if self._scheduled and stepping.any():
            infos = self._with_xi_info(infos, stepping)
        if resetting.any():
            rows = np.flatnonzero(resetting)
            rewards[rows], terminated[rows], truncated[rows] = 0.0, False, False
            for i in rows.tolist():
                obs[i], info = self.envs[i].reset()
                infos = self._add_info(infos, info, i)
            self._start(rows)
        ended = terminated | truncated
        if self.autoreset_mode == AutoresetMode.SAME_STEP and ended.any():
            rows = np.flatnonzero(ended).tolist()
            finals = {i: _row(infos, i) for i in rows}
            for i in rows:
                _clear_row(infos, i)  # the step's info moves to final_info, as SyncVectorEnv's
                infos = self._add_info(infos, {"final_obs": obs[i].copy(), "final_info": finals[i]}, i)
                obs[i], info = self.envs[i].reset()
                infos = self._add_info(infos, info, i)
            self._start(np.array(rows))
        self._autoreset = ended
        self._last_obs = obs
        return obs.copy(), rewards, terminated, truncated, infos

    def _post_constraint(self, rows: list[int]) -> None:
        """``mj_rnePostConstraint`` on each row's MjData after its step, for ``cfrc_ext``."""
        batch, data, out = self._batch, self._scratch, self._f.cfrc_ext
        for i in rows:
            batch.get_data(i, data)
            mujoco.mj_rnePostConstraint(self._models[i], data)
            out[i] = data.cfrc_ext

    def _step_infos(self, info: dict[str, np.ndarray], stepping: np.ndarray) -> dict[str, Any]:
        """The task's info arrays as ``SyncVectorEnv`` gathers them: zero where a sub-env did not
        step, with a ``_key`` mask of those that did."""
        out: dict[str, Any] = {}
        partial = not stepping.all()
        for key, values in info.items():
            values = np.array(values)
            if partial:
                values[~stepping] = 0
            out[key], out[f"_{key}"] = values, stepping.copy()
        return out

    def _update_xi_info(self, ids: np.ndarray) -> None:
        """Keep the values of each sub-env's schedules, which its step infos carry in ``xi``."""
        for i in np.asarray(ids).tolist():
            values = scheduled_values(self.envs[i]) or {}
            for key, value in values.items():
                if key not in self._xi_info:
                    kind = type(value)
                    number = kind in (int, float, bool) or issubclass(kind, np.number)
                    self._xi_info[key] = (np.zeros(self.num_envs, dtype=kind) if number
                                          else np.full(self.num_envs, None, dtype=object))
                self._xi_info[key][i] = value

    def _with_xi_info(self, infos: dict[str, Any], stepping: np.ndarray) -> dict[str, Any]:
        xi: dict[str, Any] = {}
        for key, values in self._xi_info.items():
            values = values.copy()
            values[~stepping] = 0 if values.dtype != object else None
            xi[key], xi[f"_{key}"] = values, stepping.copy()
        infos["xi"], infos["_xi"] = xi, stepping.copy()
        return infos

    def _warn(self, rows: Any, why: str = "") -> None:
        new = [int(i) for i in rows if int(i) not in self._warned]
        if new:
            self._warned.update(new)
            warnings.warn(unstable_message(self.env_id, f" sub-env(s) {new}") + why, RuntimeWarning,
                          stacklevel=3)

    def render(self) -> tuple[Any, ...] | None:
        """The frames of the sub-envs ``render_envs``, each rendered by its single env at the
        batch's state (``None`` without a ``render_mode``)."""
        if self.render_mode is None:
            return None
        return tuple(self.render_sub_env(i) for i in self.render_envs)

    def render_sub_env(self, index: int) -> Any:
        """Sub-env ``index``'s frame, rendered by its single env at the batch's state."""
        env = self.envs[index].unwrapped
        mujoco.mj_setState(env.model, env.data, self._batch.state[index], _INTEGRATION)
        mujoco.mj_forward(env.model, env.data)
        return env.render()

    def close_extras(self, **kwargs: Any) -> None:
        """Close the sub-envs' single envs (their renderers)."""
        for env in self.envs:
            env.close()


def _row(infos: dict[str, Any], i: int) -> dict[str, Any]:
    """Sub-env ``i``'s info out of vector infos (the keys its mask marks)."""
    return {k: _row(v, i) if isinstance(v, dict) else v[i] for k, v in infos.items()
            if not k.startswith("_") and infos[f"_{k}"][i]}


def _clear_row(infos: dict[str, Any], i: int) -> None:
    """Take sub-env ``i`` out of vector infos: its masks False, its values zero."""
    for key, value in infos.items():
        if key.startswith("_"):
            value[i] = False
        elif isinstance(value, dict):
            _clear_row(value, i)
        else:
            value[i] = None if value.dtype == object else 0


def _has_limit(env: gym.Env) -> bool:
    while isinstance(env, gym.Wrapper):
        if isinstance(env, gym.wrappers.TimeLimit):
            return True
        env = env.env
    return False


def _choose_mode(models: Sequence[mujoco.MjModel], requests: Sequence[str],
                 dynamic: set[str]) -> tuple[str, set[str]]:
    """``shared``, ``expand`` (with the fields to expand) or ``models``; see the module. Models
    built from equal requests are equal: one of each is compared with the first."""
    fields: set[str] = set()
    first = {}
    for model, request in zip(models, requests, strict=True):
        first.setdefault(request, model)
    for model in list(first.values())[1:]:
        fields |= _differing(models[0], model)
    for param in dynamic:
        fields |= set(EXPANDED_FIELDS.get(param, ()))
    if not fields and not dynamic:
        return "shared", set()
    expandable = all(name in mjbatch.MODEL_FIELDS for name in fields)
    if expandable and dynamic <= set(EXPANDED_FIELDS):
        return "expand", fields
    return "models", set()
