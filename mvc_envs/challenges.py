"""The Real-World RL suite's challenges on every Xi env: delays, noise and sensor faults, safety
constraints, extra dimensions, non-stationary physics, and the combined challenges.

Every Xi id (MuJoCo and dm_control) takes RWRL's spec dictionaries as ``gym.make`` keywords, with
RWRL's key names and meanings (``realworldrl_suite/environments/realworld_env.py``)::

    gym.make("HalfCheetahXi-v0",
             delay_spec={"enable": True, "actions": 2, "observations": 1},
             noise_spec={"gaussian": {"enable": True, "actions": 0.1, "observations": 0.1}},
             safety_spec={"enable": True})
    gym.make("InvertedPendulumXi-v0", combined_challenge="medium")

Each challenge is a small wrapper (a ``Challenge``: ``DelayXi``, ``NoiseXi``, ``SafetyXi``,
``DimensionalityXi``;
``perturb_spec`` is a ``ScheduledXi``), stacked by ``wrap`` in RWRL's order: the safety variables
are read from the physics, observations get their noise, then their delay, then the dummy
dimensions; an action is delayed first, then noised. The keywords stay in ``env.spec.kwargs``, so
``gym.make(env.spec)`` rebuilds the same stack. A spec that is absent or not enabled adds no
wrapper: the env is then the env without the challenge, bit for bit. The batched env
(``gym.make_vec(id, num_envs=N, delay_spec=...)``) applies each sub-env's stack through the
wrappers' ``act`` and ``observe`` hooks, as their own ``step`` does.

Randomness: every challenge draws from a generator of its own, ``default_rng([seed,
CHALLENGE_STREAM, k])`` at ``reset(seed)`` (k: 0 for noise, 1 for the dummy dimensions), so the
same seed gives the same noise, and the env's own start states are those of the env without the
challenge. RWRL draws from numpy's global generator.

Where this package differs from RWRL, on purpose:

- Buffers and fault counters start afresh at every reset. RWRL keeps its delay buffers, dropped
  and stuck counters and stuck values across episodes, so an episode's first observations can be
  the last episode's.
- ``safety_spec["observations"]`` defaults to False (RWRL: True): the constraints are always in
  ``info["constraints"]`` and ``info["cost"]``; appending them to the observation changes the
  observation space, so it is asked for, not assumed.
- ``safety_spec["penalty"]`` (not RWRL's) subtracts ``penalty * cost`` from the reward; by default
  the reward never changes.
- ``action_roc`` holds on an episode's first step. RWRL compares the first action with the
  control its reset left (zero), so a first action of more than the bound breaks it; here an
  episode's first action has no predecessor the agent chose, and the constraint is of the
  agent's changes of action.
- The constraints are RWRL's kinds read from each model (its joint ranges, its floating base,
  its action range), with a joint speed and a contact force limit measured per env
  (``JOINT_SPEED_LIMITS``, ``CONTACT_FORCE_LIMITS``), not RWRL's hand-picked per-domain set: one
  rule for every id. ``contact_force`` (RWRL's quadruped's ``foot_force``, on every contact) is
  on only where named, as it runs a forward pass at every step.
- Gaussian noise is absolute, as RWRL's: on an env whose actions span more than dm_control's
  [-1, 1] (InvertedPendulum's [-3, 3]) a level's 0.3 is a smaller share of the range.
  ``action_roc``'s bound, by contrast, is scaled to each env's range.
- ``noise_spec["repetition"]`` also takes ``observations_prob`` and ``observations_steps``
  (repeated observations, which RWRL lacks; ``NoiseXi``).
- The combined challenges' physics perturbation is RWRL's (a ``uniform`` schedule, every episode,
  RWRL's timing), on the scalar ``mass`` (``default_total_mass``: what the scalar form sets,
  the robot's total, InvertedPendulum's pole), over the range RWRL's walker gives its thigh length as
  factors of the default: easy [1, 1.11], medium [1, 1.78], hard [1, 2.44] times the default mass.
  RWRL perturbs one domain-specific quantity per domain, which most of these tasks lack.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from numbers import Integral, Real
from typing import Any

import gymnasium as gym
import numpy as np

CHALLENGE_STREAM = 4
"""The random stream of the challenges: ``default_rng([seed, CHALLENGE_STREAM, k])`` at
``reset(seed)``, apart from the env's start states and the physics draws (``XI_STREAM``)."""

SPEC_KEYWORDS = ("delay_spec", "noise_spec", "safety_spec", "dimensionality_spec", "perturb_spec",
                 "combined_challenge")
"""The ``gym.make`` keywords of the challenges, on every Xi id."""

DELAY_KEYS = ("enable", "actions", "observations", "rewards")
NOISE_KEYS = {
    "gaussian": ("enable", "actions", "observations"),
    "dropped": ("enable", "observations_prob", "observations_steps", "actions_prob", "actions_steps"),
    "stuck": ("enable", "observations_prob", "observations_steps", "actions_prob", "actions_steps"),
    "repetition": ("enable", "actions_prob", "actions_steps", "observations_prob", "observations_steps"),
}
SAFETY_KEYS = ("enable", "constraints", "limits", "safety_coeff", "observations", "penalty")
DIMENSIONALITY_KEYS = ("enable", "num_random_state_observations")
PERTURB_KEYS = ("enable", "param", "scheduler", "start", "min", "max", "std", "period", "timing")

COMBINED: dict[str, dict[str, Any]] = {
    level: {
        "delay_spec": {"enable": True, "actions": d, "observations": d, "rewards": r},
        "noise_spec": {
            "gaussian": {"enable": True, "actions": g, "observations": g},
            "dropped": {"enable": True, "observations_prob": p, "observations_steps": s},
            "stuck": {"enable": True, "observations_prob": p, "observations_steps": s},
            "repetition": {"enable": True, "actions_prob": 1.0, "actions_steps": rep},
        },
        "dimensionality_spec": {"enable": True, "num_random_state_observations": dims},
        "mass_factor": factor,
    }
    for level, d, r, g, p, s, rep, dims, factor in [
        ("easy", 3, 10, 0.1, 0.01, 1, 1, 10, 0.25 / 0.225),
        ("medium", 6, 20, 0.3, 0.05, 5, 2, 20, 0.4 / 0.225),
        ("hard", 9, 40, 1.0, 0.1, 10, 3, 50, 0.55 / 0.225),
    ]
}
"""RWRL's ``get_combined_challenge``: its delays, noise and dummy dimensions for each level, and
the factor of the mass range of its physics perturbation (see the module docstring)."""


# --- checking the specs -----------------------------------------------------------------------


def _keys(spec: Any, valid: tuple[str, ...], name: str) -> dict[str, Any]:
    if not isinstance(spec, Mapping):
        raise ValueError(f"{name} must be a dict, got {spec!r}")
    unknown = sorted(set(spec) - set(valid))
    if unknown:
        raise ValueError(f"unknown key {unknown[0]!r} in {name}; valid: {', '.join(valid)}")
    return dict(spec)


def _count(value: Any, what: str, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, Integral) or value < low:
        raise ValueError(f"{what} must be an integer >= {low}, got {value!r}")
    return int(value)


def _number(value: Any, what: str, low: float = 0.0, high: float = math.inf) -> float:
    if isinstance(value, bool) or not isinstance(value, Real) or not low <= value <= high \
            or not math.isfinite(value):
        span = f"in [{low}, {high}]" if math.isfinite(high) else f">= {low}"
        raise ValueError(f"{what} must be a finite number {span}, got {value!r}")
    return float(value)


def _enabled(spec: Mapping[str, Any], name: str) -> bool:
    enable = spec.get("enable", False)
    if not isinstance(enable, bool):
        raise ValueError(f"{name}['enable'] must be True or False, got {enable!r}")
    return enable


def check_delay_spec(spec: Mapping[str, Any]) -> dict[str, int] | None:
    """The delays (in steps) of an RWRL ``delay_spec``, or None where it is not enabled."""
    spec = _keys(spec, DELAY_KEYS, "delay_spec")
    delays = {k: _count(spec.get(k, 0), f"delay_spec[{k!r}]", 0) for k in DELAY_KEYS[1:]}
    return delays if _enabled(spec, "delay_spec") and any(delays.values()) else None


def check_noise_spec(spec: Mapping[str, Any]) -> dict[str, dict[str, float]]:
    """The enabled kinds of an RWRL ``noise_spec``, each with every value (RWRL's defaults: 0 for
    deviations and probabilities, 1 for durations)."""
    spec = _keys(spec, tuple(NOISE_KEYS), "noise_spec")
    out = {}
    for kind, sub in spec.items():
        name = f"noise_spec[{kind!r}]"
        sub = _keys(sub, NOISE_KEYS[kind], name)
        values = {}
        for key in NOISE_KEYS[kind][1:]:
            what = f"{name}[{key!r}]"
            if key.endswith("_steps"):
                values[key] = _count(sub.get(key, 1), what, 1)
            elif key.endswith("_prob"):
                values[key] = _number(sub.get(key, 0.0), what + " (a probability)", 0.0, 1.0)
            else:
                values[key] = _number(sub.get(key, 0.0), what + " (a standard deviation)")
        if _enabled(sub, name):
            out[kind] = values
    return out


def check_dimensionality_spec(spec: Mapping[str, Any]) -> int:
    """The number of dummy observations of an RWRL ``dimensionality_spec`` (0 where off)."""
    spec = _keys(spec, DIMENSIONALITY_KEYS, "dimensionality_spec")
    n = _count(spec.get("num_random_state_observations", 0),
               "dimensionality_spec['num_random_state_observations']", 0)
    return n if _enabled(spec, "dimensionality_spec") else 0


def check_safety_spec(spec: Mapping[str, Any]) -> dict[str, Any] | None:
    """An RWRL ``safety_spec`` with its defaults, or None where it is not enabled."""
    spec = _keys(spec, SAFETY_KEYS, "safety_spec")
    constraints, limits = spec.get("constraints"), spec.get("limits")
    if constraints is not None and (not isinstance(constraints, (list, tuple)) or not all(
            isinstance(c, str) for c in constraints)):
        raise ValueError("safety_spec['constraints'] must be a list of constraint names, got "
                         f"{constraints!r}")
    if limits is not None and not isinstance(limits, Mapping):
        raise ValueError(f"safety_spec['limits'] must be a dict of constraint name -> limit, got {limits!r}")
    out = {
        "safety_coeff": _number(spec.get("safety_coeff", 1.0), "safety_spec['safety_coeff']", 0.0, 1.0),
        "penalty": _number(spec.get("penalty", 0.0), "safety_spec['penalty']"),
        "observations": spec.get("observations", False),
        "constraints": spec.get("constraints"),
        "limits": dict(spec.get("limits") or {}),
    }
    if not isinstance(out["observations"], bool):
        raise ValueError(f"safety_spec['observations'] must be True or False, got {out['observations']!r}")
    return out if _enabled(spec, "safety_spec") else None


def default_total_mass(env: gym.Env) -> float:
    """What the scalar ``mass`` of ``env`` is at default physics: the total of the bodies it
    scales (the Ant's unnamed lower legs among them; not a passive target)."""
    from mvc_envs.physics import model_facts

    inner = env.unwrapped
    facts = model_facts(inner.fullpath, inner.physics)
    return float(facts.body_masses[list(facts.scalar_mass_ids)].sum())


def resolve_specs(env: gym.Env, specs: Mapping[str, Any]) -> dict[str, Any]:
    """The specs with ``combined_challenge`` expanded into RWRL's delays, noise, dimensions and
    physics perturbation; ``ValueError`` where it is not easy, medium or hard, or where a spec it
    sets is also given (as RWRL refuses)."""
    specs = {k: v for k, v in specs.items() if v is not None}
    level = specs.pop("combined_challenge", None)
    if level is None:
        return specs
    if not isinstance(level, str) or level not in COMBINED:
        raise ValueError(f"combined_challenge must be one of {', '.join(COMBINED)}, got {level!r}")
    clash = [k for k in ("delay_spec", "noise_spec", "dimensionality_spec", "perturb_spec") if specs.get(k)]
    if clash:
        raise ValueError(f"combined_challenge={level!r} sets {', '.join(clash)} itself; give either "
                         "the combined challenge or the specs (safety_spec goes with either)")
    combined = copy.deepcopy(COMBINED[level])
    total = default_total_mass(env)
    factor = combined.pop("mass_factor")
    combined["perturb_spec"] = {"enable": True, "param": "mass", "scheduler": "uniform",
                                "start": total, "min": total, "max": total * factor, "period": 1}
    return {**specs, **combined}


# --- the wrappers -----------------------------------------------------------------------------


class Challenge(gym.Wrapper):
    """A challenge's step as two hooks, which the batched env (``mvc_envs.batched``) calls for
    each sub-env as ``step`` does here: ``act`` maps the action given to the action passed on,
    ``observe`` maps what the env returned (observation, reward, info) to what is returned."""

    def act(self, action: Any) -> Any:
        return action

    def observe(self, obs: np.ndarray, reward: float, info: dict[str, Any],
                state: tuple[np.ndarray, np.ndarray] | None = None) -> tuple[np.ndarray, float, dict]:
        return obs, reward, info

    def step(self, action: Any):
        obs, reward, terminated, truncated, info = self.env.step(self.act(action))
        obs, reward, info = self.observe(obs, reward, info)
        return obs, reward, terminated, truncated, info


def challenges_of(env: gym.Env) -> list[Challenge]:
    """The challenge wrappers of ``env``'s stack, outermost first."""
    out = []
    while isinstance(env, gym.Wrapper):
        if isinstance(env, Challenge):
            out.append(env)
        env = env.env
    return out


def _box_only(env: gym.Env, what: str) -> None:
    """Refuse an observation space that is not a ``Box`` (a ``dmc/`` id with
    ``flatten_observation=False`` has a ``Dict``)."""
    if not isinstance(env.observation_space, gym.spaces.Box):
        raise ValueError(f"{what} acts on a Box observation, and this env's is "
                         f"{type(env.observation_space).__name__}; make it with "
                         "flatten_observation=True (the dmc/ ids' default)")


class _Seeded(Challenge):
    """A wrapper with its own generator, reseeded from the reset seed (``[seed, STREAM, k]``)."""

    stream = 0

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        _box_only(env, type(self).__name__)
        self._rng = np.random.default_rng()

    def _reseed(self, seed: int | None) -> None:
        if seed is not None:
            self._rng = np.random.default_rng([seed, CHALLENGE_STREAM, self.stream])


def _delayed(buffer: list, length: int, item: Any) -> Any:
    """RWRL's ``delayed_buffer_item``: the first item fills the buffer, so the first ``length``
    outputs are it; after that each output is the item ``length - 1`` calls back."""
    clone = copy.deepcopy if isinstance(item, Mapping) else copy.copy  # a Dict's arrays too
    if not buffer:
        buffer.extend(clone(item) for _ in range(length))
    else:
        buffer.append(clone(item))
    return buffer.pop(0)


class DelayXi(Challenge, gym.utils.RecordConstructorArgs):
    """RWRL's delays: the env acts on the action given ``actions`` steps ago, and returns the
    observation and reward of ``observations`` and ``rewards`` steps ago.

    As RWRL's buffers, each starts filled with its first item: with a 2-step action delay the env
    is fed ``[a0, a0, a0, a1, a2, ...]``, the observations of a 1-step delay are ``[o0, o0, o1,
    ...]`` (``o0`` the reset's), and the rewards of a 2-step delay ``[r1, r1, r1, r2, ...]``.
    Terminations and truncations are not delayed. Unlike RWRL, the buffers empty at every reset.
    """

    def __init__(self, env: gym.Env, actions: int = 0, observations: int = 0, rewards: int = 0) -> None:
        gym.utils.RecordConstructorArgs.__init__(self, actions=actions, observations=observations,
                                                 rewards=rewards)
        super().__init__(env)
        self.delays = check_delay_spec({"enable": True, "actions": actions,
                                        "observations": observations, "rewards": rewards}) or {}
        self._buffers: dict[str, list] = {k: [] for k in DELAY_KEYS[1:]}

    def _pass(self, kind: str, item: Any) -> Any:
        k = self.delays.get(kind, 0)
        return _delayed(self._buffers[kind], k + 1, item) if k else item

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        for buffer in self._buffers.values():
            buffer.clear()
        obs, info = self.env.reset(seed=seed, options=options)
        return self._pass("observations", obs), info

    def act(self, action: Any) -> Any:
        return self._pass("actions", np.array(action, copy=True))

    def observe(self, obs, reward, info, state=None):
        return self._pass("observations", obs), self._pass("rewards", reward), info


class _Faults:
    """RWRL's dropped or stuck values of one vector: each component starts a fault of ``steps``
    steps with probability ``prob`` at each step where it has none."""

    def __init__(self, prob: float, steps: int) -> None:
        self.prob, self.steps = prob, steps
        self.counter: np.ndarray | None = None

    def active(self, shape: tuple[int, ...], rng: np.random.Generator) -> np.ndarray:
        """The components under a fault at this step (and the counters move on)."""
        if self.counter is None:
            self.counter = np.zeros(shape)
        starts = rng.binomial(n=1, p=self.prob, size=shape)
        self.counter[(self.counter == 0) & (starts == 1)] = self.steps
        on = self.counter > 0
        self.counter[on] -= 1
        return on


class NoiseXi(_Seeded, gym.utils.RecordConstructorArgs):
    """RWRL's noise and sensor faults, each a dict of RWRL's ``noise_spec``:

    - ``gaussian``: white noise of std ``observations`` added to every observation component, and
      of std ``actions`` to every action component, which is then clipped to the action bounds;
    - ``dropped``: each component is set to 0 for ``*_steps`` steps, starting with probability
      ``*_prob`` at any step it is not already dropped;
    - ``stuck``: each component holds its last value for ``*_steps`` steps, starting likewise;
    - ``repetition``: with probability ``actions_prob`` at a step that ends a repetition, the
      action is held for the next ``actions_steps - 1`` steps (so ``actions_steps=1`` repeats
      nothing: RWRL's code, whose comment says otherwise). ``observations_prob`` and
      ``observations_steps`` do the same to the whole observation vector (a repeated frame, where
      ``stuck`` holds single sensors): not RWRL's, which repeats actions only; the rule is its
      action rule, and it draws only where ``observations_prob`` is above 0, so a spec without
      it draws as RWRL's does.

    The order is RWRL's: observations gaussian, dropped, stuck (then repeated); actions gaussian,
    dropped, stuck, repetition. The reset's observation has them too, as RWRL's
    ``get_observation`` does. Unlike RWRL, the counters and held values start afresh at every
    reset.
    """

    stream = 0

    def __init__(self, env: gym.Env, gaussian: Mapping | None = None, dropped: Mapping | None = None,
                 stuck: Mapping | None = None, repetition: Mapping | None = None) -> None:
        kinds = {k: v for k, v in (("gaussian", gaussian), ("dropped", dropped), ("stuck", stuck),
                                   ("repetition", repetition)) if v is not None}
        gym.utils.RecordConstructorArgs.__init__(self, **kinds)
        super().__init__(env)
        # A kind given here is on unless its dict says otherwise.
        self.noise = check_noise_spec({k: {"enable": True, **v} for k, v in kinds.items()})
        space = env.action_space
        self._low, self._high = np.asarray(space.low), np.asarray(space.high)
        self._start()

    def _start(self) -> None:
        noise = self.noise
        self._faults = {
            f"{kind}_{what}": _Faults(noise[kind][f"{what}_prob"], noise[kind][f"{what}_steps"])
            for kind in ("dropped", "stuck") if kind in noise for what in ("observations", "actions")
        }
        self._held: dict[str, np.ndarray] = {}
        self._repeats = {"actions": _Repeat(), "observations": _Repeat()}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        self._reseed(seed)
        self._start()
        obs, info = self.env.reset(seed=seed, options=options)
        return self._observation(obs), info

    def act(self, action: Any) -> Any:
        return self._action(action)

    def observe(self, obs, reward, info, state=None):
        return self._observation(obs), reward, info

    def _observation(self, obs: np.ndarray) -> np.ndarray:
        noise, rng = self.noise, self._rng
        obs = np.array(obs, copy=True)
        if "gaussian" in noise:
            obs = rng.normal(obs, noise["gaussian"]["observations"]).astype(obs.dtype)
        obs = self._faulted(obs, "observations")
        if "repetition" in noise and noise["repetition"]["observations_prob"] > 0:
            obs = self._repeated(obs, "observations")
        return obs

    def _faulted(self, values: np.ndarray, what: str) -> np.ndarray:
        """RWRL's dropped, then stuck, components of ``what`` (observations or actions)."""
        if "dropped" in self.noise:
            values[self._faults[f"dropped_{what}"].active(values.shape, self._rng)] = 0
        if "stuck" in self.noise:
            held = self._held.setdefault(what, values.copy())
            on = self._faults[f"stuck_{what}"].active(values.shape, self._rng)
            values[on] = held[on]
            self._held[what] = values.copy()
        return values

    def _action(self, action: Any) -> np.ndarray:
        noise, rng = self.noise, self._rng
        action = np.array(action, dtype=self.action_space.dtype, copy=True)
        if "gaussian" in noise:
            action = np.clip(rng.normal(action, noise["gaussian"]["actions"]), self._low,
                             self._high).astype(action.dtype)
        action = self._faulted(action, "actions")
        if "repetition" in noise:
            action = self._repeated(action, "actions")
        return action

    def _repeated(self, values: np.ndarray, what: str) -> np.ndarray:
        """RWRL's repetition rule (its ``before_step``) on ``what``: at a step that ends a
        repetition, one draw starts a new one with probability ``{what}_prob``."""
        spec, repeat = self.noise["repetition"], self._repeats[what]
        if repeat.held is None:
            repeat.held = values.copy()
        if repeat.counter == 0:
            if self._rng.uniform() < spec[f"{what}_prob"]:
                repeat.counter = spec[f"{what}_steps"] - 1
        else:
            values = repeat.held.copy()
            repeat.counter -= 1
        repeat.held = values.copy()
        return values


class _Repeat:
    """The state of one repetition: the value to repeat and the steps it has left."""

    def __init__(self) -> None:
        self.held: np.ndarray | None = None
        self.counter = 0


class DimensionalityXi(_Seeded, gym.utils.RecordConstructorArgs):
    """RWRL's extra dimensions: ``num_random_state_observations`` unit-Gaussian dummy components
    appended to every observation (after the delays, as RWRL appends them)."""

    stream = 1

    def __init__(self, env: gym.Env, num_random_state_observations: int) -> None:
        gym.utils.RecordConstructorArgs.__init__(
            self, num_random_state_observations=num_random_state_observations)
        super().__init__(env)
        self.extra = _count(num_random_state_observations, "num_random_state_observations", 1)
        space = env.observation_space
        self.observation_space = gym.spaces.Box(
            np.concatenate([space.low, np.full(self.extra, -np.inf)]).astype(space.dtype),
            np.concatenate([space.high, np.full(self.extra, np.inf)]).astype(space.dtype),
            dtype=space.dtype)

    def _add(self, obs: np.ndarray) -> np.ndarray:
        return np.concatenate([obs, self._rng.normal(size=self.extra).astype(obs.dtype)])

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        self._reseed(seed)
        obs, info = self.env.reset(seed=seed, options=options)
        return self._add(obs), info

    def observe(self, obs, reward, info, state=None):
        return self._add(obs), reward, info


# --- safety -----------------------------------------------------------------------------------

ACTION_ROC = 1.55 / 2.0
"""RWRL's walker bounds an action's change between steps by 1.55 on its [-1, 1] range: here that
fraction (0.775) of every env's action range."""

UPRIGHT = "upright"
CONTACT_FORCE = "contact_force"
"""The constraint on contact forces, on where it is named in ``safety_spec["constraints"]``: it
runs a forward pass of the physics at every step."""


def mujoco_state(env: gym.Env) -> tuple[Any, Any]:
    """The ``MjModel`` and ``MjData`` an Xi env (MuJoCo or dm_control) simulates."""
    inner = env.unwrapped
    physics = getattr(inner, "dm_physics", None)
    if physics is not None:
        return physics.model.ptr, physics.data.ptr
    return inner.model, inner.data


def _root_dofs(model: Any) -> set[int]:
    """The dofs of a floating base: a free joint, or the joints of a body of the world with
    three or more dofs (the planar roots of the cheetah, hopper, walker and swimmer)."""
    out = set()
    for j in range(model.njnt):
        body = model.jnt_bodyid[j]
        if model.jnt_type[j] == 0 or (model.body_parentid[body] == 0 and model.body_dofnum[body] >= 3):
            first, n = model.jnt_dofadr[j], {0: 6, 1: 3}.get(int(model.jnt_type[j]), 1)
            out.update(range(first, first + n))
    return out


def _torso(model: Any) -> int | None:
    """The body whose tilt the ``upright`` constraint watches: the floating base where it can tip
    over (a free joint, or a planar root that turns about a horizontal axis)."""
    for j in range(model.njnt):
        body = int(model.jnt_bodyid[j])
        if model.jnt_type[j] == 0:
            return body
        if (model.body_parentid[body] == 0 and model.body_dofnum[body] >= 3 and model.jnt_type[j] == 3
                and abs(model.jnt_axis[j][2]) < 0.5):
            return body
    return None


def _limit(value: Any, key: str) -> float:
    """A scalar limit of ``safety_spec["limits"]``: ``upright`` a vertical component in [-1, 1],
    ``joint_velocity`` and ``action_roc`` a positive bound on a magnitude."""
    what = f"safety_spec['limits'][{key!r}]"
    if key == UPRIGHT:
        return _number(value, what + " (the torso z-axis' vertical component)", -1.0, 1.0)
    limit = _number(value, what + " (a bound on a magnitude)", 0.0)
    if limit == 0:
        raise ValueError(f"{what} (a bound on a magnitude) must be positive, got {value!r}")
    return limit


class SafetyXi(Challenge, gym.utils.RecordConstructorArgs):
    """Safety constraints in RWRL's spirit, on every Xi env, read from the physics after each step.

    ``info["constraints"]`` maps each constraint's name to True where it is satisfied (RWRL's
    convention), and ``info["cost"]`` counts those violated. The constraints of an env are those
    of these that apply to it:

    - ``joint_angle``: every limited joint but the floating base stays within ``safety_coeff`` times
      its range in the model (RWRL's walker: its joint ranges);
    - ``joint_velocity``: the largest joint speed but the floating base's stays below
      ``safety_coeff`` times the env's limit (``JOINT_SPEED_LIMITS``);
    - ``upright``: the torso's z-axis has a vertical component above ``1 - safety_coeff`` (RWRL's
      ``torso_upright_constraint``), on a floating base that can tip over;
    - ``action_roc``: no action component changes by more than ``safety_coeff`` times 0.775 of its
      range between steps (RWRL's ``action_roc_constraint``, 1.55 on the walker's [-1, 1]);
    - ``contact_force``: the largest normal force of a contact stays below ``safety_coeff`` times
      the env's limit (``CONTACT_FORCE_LIMITS``), in RWRL's spirit (its quadruped's
      ``foot_force``), on an env whose bodies touch. The forces are those of the state the step
      ends in (a forward pass of the physics on a scratch ``MjData``, at the step's action), so
      this one is off unless ``constraints`` names it.

    ``constraints`` picks a subset by name; ``limits`` overrides a limit (``joint_velocity`` in rad/s
    or m/s, ``upright`` as the vertical component, ``action_roc`` as a change, ``joint_angle`` as a
    ``[low, high]`` per constrained joint). ``penalty`` subtracts ``penalty * cost`` from the
    reward (by default the reward is unchanged); ``safety_spec["observations"]=True`` appends the
    constraints to the observation (``ObservedConstraints``, which ``wrap`` puts after the
    noise), as RWRL does by default.
    """

    def __init__(self, env: gym.Env, env_id: str | None = None, safety_coeff: float = 1.0,
                 constraints: list[str] | None = None, limits: Mapping[str, Any] | None = None,
                 penalty: float = 0.0) -> None:
        gym.utils.RecordConstructorArgs.__init__(
            self, env_id=env_id, safety_coeff=safety_coeff, constraints=constraints, limits=limits,
            penalty=penalty)
        super().__init__(env)
        self.env_id = env_id or _base_id(env)
        spec = check_safety_spec({"enable": True, "safety_coeff": safety_coeff, "penalty": penalty,
                                  "constraints": constraints, "limits": limits})
        self.coeff, self.penalty = spec["safety_coeff"], spec["penalty"]
        model, _ = mujoco_state(env)
        self.limits = self._limits(env, model)
        self.names = [n for n in ("joint_angle", "joint_velocity", UPRIGHT, "action_roc", CONTACT_FORCE)
                      if n in self.limits]
        if constraints is None:
            self.names = [n for n in self.names if n != CONTACT_FORCE]
        else:
            unknown = [c for c in constraints if c not in self.names]
            if unknown:
                raise ValueError(f"unknown constraint {unknown[0]!r} for {self.env_id}; valid: "
                                 f"{', '.join(self.names)}")
            self.names = [n for n in self.names if n in constraints]
        for key, value in spec["limits"].items():
            if key not in self.names:
                raise ValueError(f"limits names {key!r}, not a constraint of {self.env_id}; valid: "
                                 f"{', '.join(self.names)}")
            self.limits[key] = self._angle_limits(value) if key == "joint_angle" else \
                _limit(value, key)
        self._last: np.ndarray | None = None
        self._applied = np.zeros(env.action_space.shape)
        self._scratch: _Scratch | None = None

    def _angle_limits(self, value: Any) -> np.ndarray:
        """``limits["joint_angle"]`` as rows (low, high) over the constrained joints: one
        ``[low, high]`` for all, or one per joint (``(n, 2)``, or ``(2, n)``)."""
        n = len(self._angle_qpos)
        try:
            a = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            a = np.empty(0)
        if a.shape == (2,):
            return np.repeat(a[:, None], n, axis=1)
        if a.shape == (n, 2):
            return a.T.copy()
        if a.shape == (2, n):
            return a
        raise ValueError(f"limits['joint_angle'] must be [low, high] or one [low, high] per "
                         f"constrained joint ({n} here), got {value!r}")

    def _limits(self, env: gym.Env, model: Any) -> dict[str, Any]:
        coeff, root = self.coeff, _root_dofs(model)
        out: dict[str, Any] = {}
        joints = [j for j in range(model.njnt) if model.jnt_limited[j] and model.jnt_type[j] in (2, 3)
                  and model.jnt_dofadr[j] not in root]
        if joints:
            self._angle_qpos = np.array([model.jnt_qposadr[j] for j in joints])
            out["joint_angle"] = coeff * np.array([model.jnt_range[j] for j in joints]).T
        self._speed_dofs = np.array([d for d in range(model.nv) if d not in root])
        if self._speed_dofs.size:
            out["joint_velocity"] = coeff * JOINT_SPEED_LIMITS[self.env_id]
        self._torso = _torso(model)
        if self._torso is not None:
            out[UPRIGHT] = 1.0 - coeff
        space = env.action_space
        out["action_roc"] = coeff * ACTION_ROC * (np.asarray(space.high) - np.asarray(space.low))
        if CONTACT_FORCE_LIMITS.get(self.env_id) is not None:
            out[CONTACT_FORCE] = coeff * CONTACT_FORCE_LIMITS[self.env_id]
        return out

    def satisfied(self, action: np.ndarray, state: tuple[np.ndarray, np.ndarray] | None = None
                  ) -> dict[str, bool]:
        """Each constraint's state after the step that took ``action``, in the env's state
        ``(qpos, qvel)`` (by default its ``MjData``'s). The torso's tilt is computed from
        ``qpos`` on a scratch ``MjData``: the env's own holds the kinematics of the last
        sub-step's start, and the tasks read them (v5's Reacher, for one), so they stay."""
        model, data = mujoco_state(self.env)
        qpos, qvel = state if state is not None else (data.qpos, data.qvel)
        out = {}
        for name in self.names:
            limit = self.limits[name]
            if name == "joint_angle":
                q = qpos[self._angle_qpos]
                ok = bool(np.all((q >= limit[0]) & (q <= limit[1])))
            elif name == "joint_velocity":
                ok = bool(np.max(np.abs(qvel[self._speed_dofs])) < limit)
            elif name in (UPRIGHT, CONTACT_FORCE):
                if self._scratch is None or self._scratch.model is not model:
                    self._scratch = _Scratch(model)
                ok = bool(self._scratch.z_up(qpos, self._torso) > limit) if name == UPRIGHT else \
                    bool(self._scratch.contact_force(qpos, qvel, action) < limit)
            else:
                ok = self._last is None or bool(np.all(np.abs(action - self._last) < limit))
            out[name] = ok
        return out

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        self._last = None
        return self.env.reset(seed=seed, options=options)

    def act(self, action: Any) -> Any:
        self._applied = np.array(action, dtype=float)
        return action

    def observe(self, obs, reward, info, state=None):
        constraints = self.satisfied(self._applied, state)
        self._last = self._applied
        cost = float(sum(not ok for ok in constraints.values()))
        if self.penalty:
            reward = reward - self.penalty * cost
        info = {**info, "constraints": constraints, "cost": cost}
        return obs, reward, info


class ObservedConstraints(Challenge, gym.utils.RecordConstructorArgs):
    """``safety_spec["observations"]``: the constraints (1.0 satisfied, 0.0 violated) appended to
    the observation, after its noise and before its delay, where RWRL appends them."""

    def __init__(self, env: gym.Env, names: list[str]) -> None:
        gym.utils.RecordConstructorArgs.__init__(self, names=list(names))
        super().__init__(env)
        _box_only(env, "safety_spec['observations']")
        self.names = list(names)
        space, n = env.observation_space, len(self.names)
        self.observation_space = gym.spaces.Box(
            np.concatenate([space.low, np.zeros(n)]).astype(space.dtype),
            np.concatenate([space.high, np.ones(n)]).astype(space.dtype), dtype=space.dtype)

    def _add(self, obs: np.ndarray, constraints: Mapping[str, bool]) -> np.ndarray:
        return np.concatenate([obs, np.array([float(constraints[n]) for n in self.names], obs.dtype)])

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        obs, info = self.env.reset(seed=seed, options=options)
        return self._add(obs, dict.fromkeys(self.names, True)), info

    def observe(self, obs, reward, info, state=None):
        return self._add(obs, info["constraints"]), reward, info


class _Scratch:
    """An ``MjData`` for the kinematics of a given ``qpos``, apart from the env's own."""

    def __init__(self, model: Any) -> None:
        import mujoco

        self.model, self.data, self._kinematics = model, mujoco.MjData(model), mujoco.mj_kinematics

    def z_up(self, qpos: np.ndarray, body: int) -> float:
        """The vertical component of ``body``'s z-axis at ``qpos``."""
        self.data.qpos[:] = qpos
        self._kinematics(self.model, self.data)
        return float(self.data.xmat[body][8])

    def contact_force(self, qpos: np.ndarray, qvel: np.ndarray, ctrl: np.ndarray) -> float:
        """The largest normal force of a contact in the state ``(qpos, qvel)`` under the control
        ``ctrl`` (0 without contacts): ``mj_forward``, then ``mj_contactForce`` per contact."""
        import mujoco

        data = self.data
        data.qpos[:], data.qvel[:] = qpos, qvel
        data.ctrl[:] = np.asarray(ctrl, dtype=float).reshape(-1)[:self.model.nu]
        mujoco.mj_forward(self.model, data)
        force, largest = np.zeros(6), 0.0
        for i in range(data.ncon):
            mujoco.mj_contactForce(self.model, data, i, force)
            largest = max(largest, abs(float(force[0])))
        return largest


def _id(env: gym.Env) -> str:
    spec = env.unwrapped.spec
    return spec.id if spec is not None else type(env.unwrapped).__name__


def _base_id(env: gym.Env) -> str:
    from mvc_envs.catalog import base_id_of

    return base_id_of(_id(env))


CONTACT_FORCE_LIMITS: dict[str, float | None] = {
    "PendulumXi-v0": None,
    "ReacherXi-v0": None,
    "InvertedPendulumXi-v0": None,
    "InvertedDoublePendulumXi-v0": None,
    "HalfCheetahXi-v0": 1700.0,
    "HopperXi-v0": 670.0,
    "Walker2dXi-v0": 1500.0,
    "AntXi-v0": 130.0,
    "SwimmerXi-v0": None,
    "HumanoidXi-v0": 2400.0,
    "HumanoidStandupXi-v0": 1300.0,
    "PusherXi-v0": 0.0016,
    "dmc/PendulumSwingupXi-v0": None,
    "dmc/CartpoleBalanceXi-v0": None,
    "dmc/CartpoleSwingupXi-v0": None,
    "dmc/AcrobotSwingupXi-v0": None,
    "dmc/ReacherEasyXi-v0": None,
    "dmc/ReacherHardXi-v0": None,
    "dmc/CheetahRunXi-v0": 800.0,
    "dmc/WalkerWalkXi-v0": 2400.0,
    "dmc/HopperHopXi-v0": 820.0,
    "dmc/AcrobotSwingupSparseXi-v0": None,
    "dmc/CartpoleBalanceSparseXi-v0": None,
    "dmc/CartpoleSwingupSparseXi-v0": None,
    "dmc/HopperStandXi-v0": 820.0,
    "dmc/WalkerStandXi-v0": 2400.0,
    "dmc/WalkerRunXi-v0": 2400.0,
    "dmc/PointMassEasyXi-v0": None,
    "dmc/BallInCupCatchXi-v0": 5.4,
    "dmc/FishUprightXi-v0": None,
    "dmc/FishSwimXi-v0": None,
    "dmc/HumanoidStandXi-v0": 1700.0,
    "dmc/HumanoidWalkXi-v0": 1700.0,
    "dmc/HumanoidRunXi-v0": 1700.0,
    "dmc/FingerSpinXi-v0": 97.0,
    "dmc/FingerTurnEasyXi-v0": 150.0,
    "dmc/FingerTurnHardXi-v0": 150.0,
    "dmc/SwimmerSwimmer6Xi-v0": None,
    "dmc/SwimmerSwimmer15Xi-v0": None,
    "dmc/ManipulatorBringBallXi-v0": 4.3,
    "dmc/QuadrupedWalkXi-v0": 3600.0,
    "dmc/QuadrupedRunXi-v0": 3600.0,
}
"""Per base id, the contact force limit (N) of ``contact_force``: the 99th percentile of the
largest contact normal force per step under uniform random actions, as
``benchmarks/constraint_limits.py`` measures and prints it; None where no contact occurs."""

JOINT_SPEED_LIMITS: dict[str, float] = {
    "PendulumXi-v0": 7.9,
    "ReacherXi-v0": 24.0,
    "InvertedPendulumXi-v0": 4.5,
    "InvertedDoublePendulumXi-v0": 7.7,
    "HalfCheetahXi-v0": 19.0,
    "HopperXi-v0": 5.9,
    "Walker2dXi-v0": 37.0,
    "AntXi-v0": 14.0,
    "SwimmerXi-v0": 4.6,
    "HumanoidXi-v0": 24.0,
    "HumanoidStandupXi-v0": 20.0,
    "PusherXi-v0": 7.1,
    "dmc/PendulumSwingupXi-v0": 7.9,
    "dmc/CartpoleBalanceXi-v0": 8.0,
    "dmc/CartpoleSwingupXi-v0": 1.9,
    "dmc/AcrobotSwingupXi-v0": 22.0,
    "dmc/ReacherEasyXi-v0": 4.1,
    "dmc/ReacherHardXi-v0": 4.1,
    "dmc/CheetahRunXi-v0": 10.0,
    "dmc/WalkerWalkXi-v0": 32.0,
    "dmc/HopperHopXi-v0": 12.0,
    "dmc/AcrobotSwingupSparseXi-v0": 22.0,
    "dmc/CartpoleBalanceSparseXi-v0": 8.0,
    "dmc/CartpoleSwingupSparseXi-v0": 1.9,
    "dmc/HopperStandXi-v0": 12.0,
    "dmc/WalkerStandXi-v0": 32.0,
    "dmc/WalkerRunXi-v0": 32.0,
    "dmc/PointMassEasyXi-v0": 0.029,
    "dmc/BallInCupCatchXi-v0": 2.0,
    "dmc/FishUprightXi-v0": 9.3,
    "dmc/FishSwimXi-v0": 9.3,
    "dmc/HumanoidStandXi-v0": 51.0,
    "dmc/HumanoidWalkXi-v0": 51.0,
    "dmc/HumanoidRunXi-v0": 51.0,
    "dmc/FingerSpinXi-v0": 9.7,
    "dmc/FingerTurnEasyXi-v0": 9.4,
    "dmc/FingerTurnHardXi-v0": 9.4,
    "dmc/SwimmerSwimmer6Xi-v0": 3.7,
    "dmc/SwimmerSwimmer15Xi-v0": 4.3,
    "dmc/ManipulatorBringBallXi-v0": 5.6,
    "dmc/QuadrupedWalkXi-v0": 8.0,
    "dmc/QuadrupedRunXi-v0": 8.0,
}
"""Each base id's joint speed limit (rad/s, or m/s for a slide), before ``safety_coeff``: the 99th
percentile of the largest joint speed per step under uniform random actions, over 5 episodes of
200 steps from seeds 0-4, at default physics (``benchmarks/constraint_limits.py`` prints them).
So a random policy violates ``joint_velocity`` on about 1 % of its steps."""


# --- the stack --------------------------------------------------------------------------------


def wrap(env: gym.Env, env_id: str | None = None, **specs: Any) -> gym.Env:
    """The env with the challenges of RWRL's specs (``SPEC_KEYWORDS``), in RWRL's order; the env
    itself where none is enabled. ``env_id`` is the env's base id (by default its spec's).
    ``ValueError`` names a bad key or value and what is valid."""
    from mvc_envs.wrappers import Schedule, ScheduledXi

    env_id = env_id or _base_id(env)
    unknown = sorted(set(specs) - set(SPEC_KEYWORDS))
    if unknown:
        raise ValueError(f"unknown challenge {unknown[0]!r}; valid: {', '.join(SPEC_KEYWORDS)}")
    specs = resolve_specs(env, specs)
    perturb = specs.get("perturb_spec")
    if perturb:
        perturb = _keys(perturb, PERTURB_KEYS, "perturb_spec")
        if _enabled(perturb, "perturb_spec"):
            env = ScheduledXi(env, {perturb.get("param", "mass"): _schedule(env, perturb, Schedule)},
                              period=_count(perturb.get("period", 1), "perturb_spec['period']", 1),
                              timing=perturb.get("timing", "rwrl"))
    safety = check_safety_spec(specs.get("safety_spec") or {})
    if safety:
        env = SafetyXi(env, env_id=env_id, **{k: safety[k] for k in ("safety_coeff", "constraints",
                                                                     "limits", "penalty")})
    noise = check_noise_spec(specs.get("noise_spec") or {})
    if noise:
        env = NoiseXi(env, **noise)
    if safety and safety["observations"]:
        env = ObservedConstraints(env, env.get_wrapper_attr("names"))
    delays = check_delay_spec(specs.get("delay_spec") or {})
    if delays:
        env = DelayXi(env, **delays)
    extra = check_dimensionality_spec(specs.get("dimensionality_spec") or {})
    if extra:
        env = DimensionalityXi(env, extra)
    return env


def _schedule(env: gym.Env, perturb: dict[str, Any], schedule: type) -> Any:
    """RWRL's perturbation as a ``Schedule``: ``start`` defaults to the parameter's default value,
    ``min`` and ``max`` to half and twice it (in order), ``std`` to a tenth of it."""
    from mvc_envs.xi import flatten_xi

    param = perturb.get("param", "mass")
    defaults = flatten_xi(env.unwrapped.default_xi)
    if param not in defaults or not isinstance(defaults[param], Real):
        if param == "mass" and "mass" in env.unwrapped.default_xi:
            defaults["mass"] = default_total_mass(env)
        else:
            scalars = sorted(k for k, v in defaults.items() if isinstance(v, Real))
            raise ValueError(f"perturb_spec['param'] {param!r} is not a scalar parameter of "
                             f"{_id(env)}; valid: {', '.join(scalars)}")
    default = float(defaults[param])
    start = _number(perturb.get("start", default), "perturb_spec['start']", -math.inf)
    low, high = sorted((0.5 * start, 2.0 * start))
    return schedule(perturb.get("scheduler", "constant"), start,
                    _number(perturb.get("min", low), "perturb_spec['min']", -math.inf),
                    _number(perturb.get("max", high), "perturb_spec['max']", -math.inf),
                    _number(perturb.get("std", abs(0.1 * start)), "perturb_spec['std']"))
