"""The transfer protocol (paper Sec. 6.2): train on the source, then fine-tune on each target.

Per agent and seed: train on the source env, evaluating at step 0 and every ``eval_every``
steps (10 deterministic episodes each); save the checkpoint. For each target of the task: load
the source checkpoint fresh, reset exploration, set the target env, fine-tune for the same number
of steps for every agent, evaluating at target step 0 (zero-shot) and every ``eval_every`` steps.
"""

from __future__ import annotations

import inspect
import platform
import random
import time
from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from mvc_bench import runtime, store
from mvc_bench.agents import (  # noqa: F401  (policy_of: the protocol's, where it was first)
    Agent,
    AgentSpec,
    check_agent_fits,
    load_agent,
    make_agent,
    parse_agent_spec,
    policy_of,
    prepare_transfer,
    validate_schedule,
)
from mvc_bench.store import SOURCE

TENSORBOARD = "tensorboard"
"""Each phase's evaluations as TensorBoard scalars go to ``<phase dir>/tensorboard``."""


@dataclass(frozen=True)
class ProtocolConfig:
    """The step budget and evaluation schedule, the same for every agent of a bench."""

    source_steps: int
    """Env steps of training on the source env."""
    target_steps: int
    """Env steps of fine-tuning on each target env."""
    eval_every: int
    """Evaluate after every this many env steps (and at step 0)."""
    eval_episodes: int = 10
    """Deterministic episodes per evaluation."""
    keep_replay_buffer: bool = False
    """Carry the source replay buffer into the target phase (off-policy SB3 agents)."""
    torch_threads: int = 1
    """torch threads per run, fixed so results do not depend on the worker they ran on."""
    challenge: dict[str, Any] | None = None
    """RWRL's challenge keywords (``mvc_envs.challenges.SPEC_KEYWORDS``) for every env the bench
    trains and evaluates on; with ``safety_spec`` enabled, each evaluation records its
    ``violation_rate`` (the share of steps that violate a constraint)."""
    change_at: int | None = None
    """With it, each target phase also records how the source policy meets the target's physics
    arriving within an episode: ``eval_episodes`` episodes that start on the source's physics
    and change live to the target's after this many steps
    (``mvc_bench.adaptation.change_within_episode``), as the target's ``within_episode``."""

    def record(self) -> dict[str, Any]:
        """The settings as a run records them (``challenge`` and ``change_at`` only where given,
        so that benches without them keep the records they had)."""
        out = asdict(self)
        for key in ("challenge", "change_at"):
            if out[key] is None:
                del out[key]
        return out

    def __post_init__(self) -> None:
        if self.challenge is not None:
            from mvc_envs.challenges import SPEC_KEYWORDS

            unknown = sorted(set(self.challenge) - set(SPEC_KEYWORDS))
            if unknown:
                raise ValueError(f"unknown challenge keyword {unknown[0]!r}; valid: "
                                 f"{', '.join(SPEC_KEYWORDS)}")
        if self.change_at is not None and not (
                isinstance(self.change_at, int) and not isinstance(self.change_at, bool)
                and self.change_at >= 1):
            raise ValueError(f"change_at must be an int >= 1 (steps), got {self.change_at!r}")
        for name in ("source_steps", "target_steps", "eval_every", "eval_episodes",
                     "torch_threads"):
            least = 0 if name == "source_steps" else 1  # 0: the source comes from --source-from
            if getattr(self, name) < least:
                raise ValueError(f"{name} must be at least {least}, got {getattr(self, name)}")


@dataclass
class RunSpec:
    """One (env, agent, seed) run: what a backend executes and what lands in one directory."""

    task: Any
    """A ``mvc_envs.suites.Task`` (``env_id``, ``targets``, ``make(variant)``) or the same shape."""
    agent: AgentSpec
    seed: int
    variants: list[str]
    config: ProtocolConfig
    seeds: list[int]
    suite: str | None = None
    source_from: Path | None = None


@dataclass(frozen=True)
class Progress:
    """Where one run stands, for a live display: after each evaluation and each learning chunk."""

    env_id: str
    agent: str
    seed: int
    phase: str
    phase_index: int
    """0 for the source, then 1, 2, ... for the targets."""
    phases: int
    """How many phases the run has."""
    done: int
    """Env steps of this phase done so far."""
    total: int
    """Env steps of this phase in all."""
    status: str
    """'learning', 'evaluating', 'finished' or 'reused'."""


ProgressCallback = Callable[[Progress], None]


@dataclass
class RunOutcome:
    """What one run did: its record and which phases were computed now or found finished."""

    record: dict[str, Any]
    computed: list[str] = field(default_factory=list)
    reused: list[str] = field(default_factory=list)


@dataclass
class BenchResults:
    """The records of a bench and the phases it computed or reused, keyed ``(env, agent, seed,
    phase)``."""

    out: Path
    records: list[dict[str, Any]]
    computed: list[tuple[str, str, int, str]]
    reused: list[tuple[str, str, int, str]]

    def record(self, env_id: str, agent: str, seed: int) -> dict[str, Any]:
        """The record of one run."""
        for rec in self.records:
            if (rec["env_id"], rec["agent"]["spec"], rec["seed"]) == (env_id, agent, seed):
                return rec
        raise KeyError((env_id, agent, seed))


def _seed_everything(seed: int, threads: int) -> None:
    # Every phase, on the local backend and on a Ray worker alike, computes with the CLI's numerics.
    runtime.apply_run_settings(threads)
    random.seed(seed)
    np.random.seed(seed)
    try:
        import torch
    except ImportError:  # an agent of another framework
        return
    torch.manual_seed(seed)


def _xi(env: gym.Env) -> dict[str, Any] | None:
    return getattr(env.unwrapped, "xi", None)


@dataclass(frozen=True)
class SplitTask:
    """A task of a split bench (``mvc bench --split``): the source trains on the split's
    training contexts (``ContextXi``: drawn per episode from the run's seeded generator, or
    taken from its finite set), its curve is evaluated at the default physics, and its checkpoint
    is then swept (``mvc_bench.sweep``) over the split's test and training contexts. It has no
    targets."""

    env_id: str
    split: Any
    """A ``mvc_envs.splits.Split``."""
    targets: dict[str, Any] = field(default_factory=dict)

    def make(self, variant: str | None = None, **kwargs: Any) -> gym.Env:
        """The training env: the id at default physics, under the split's contexts."""
        from mvc_envs.wrappers import ContextXi

        return ContextXi(gym.make(self.env_id, **kwargs), self.split)

    def make_evaluation(self, variant: str | None = None, **kwargs: Any) -> gym.Env:
        """The env the source curve is evaluated on: the id at default physics (``kwargs``: the
        challenge keywords)."""
        return gym.make(self.env_id, **kwargs)

    def xi(self, variant: str | None = None) -> dict[str, Any]:
        """The keywords the env is made with (none: the split sets the physics)."""
        return {}


def _evaluation_env(task: Any, variant: str | None, challenge: dict[str, Any] | None = None) -> gym.Env:
    """The env a phase is evaluated on (recorded without its ``challenge``)."""
    return getattr(task, "make_evaluation", task.make)(variant, **(challenge or {}))


def _env_id(task: Any, variant: str | None, env: gym.Env) -> str:
    """The id a phase's env is recorded (and normalised) under: a target's registered variant id
    where the registry holds one with the target's physics, else the id the env was made from."""
    if variant is not None and hasattr(task, "variant_id"):
        registered = task.variant_id(variant)
        spec = gym.registry.get(registered)
        if spec is not None and spec.entry_point == gym.spec(task.env_id).entry_point and (
                dict(spec.kwargs) == task.xi(variant)):
            return registered
    return env.spec.id if env.spec is not None else task.env_id


def _check_reusable(run: RunSpec, phase: str, pdir: Path, metrics: dict[str, Any]) -> None:
    """A finished phase is reused only for the same agent, env, physics and source checkpoint;
    ``ValueError`` naming what differs otherwise."""
    import mvc_envs

    if metrics["agent"] != run.agent.to_record():
        raise ValueError(f"{pdir} was run with agent settings {metrics['agent']}, not "
                         f"{run.agent.to_record()}; use another --out directory")
    variant = None if phase == SOURCE else phase
    env = _evaluation_env(run.task, variant)
    try:
        now = {"env_id": _env_id(run.task, variant, env), "xi": _xi(env)}
    finally:
        env.close()
    if phase == SOURCE:
        now["source_from"] = None if run.source_from is None else str(source_checkpoint(run))
    for key, value in now.items():
        agree = (mvc_envs.same_physics(metrics.get(key), value) if key == "xi"
                 else metrics.get(key) == value)
        if not agree:
            raise ValueError(f"{pdir} was run with {key} {metrics.get(key)!r}, not {value!r}; "
                             "use another --out directory")


def evaluate(agent: Agent, env: Any, episodes: int, seed: int,
             costs: list[dict[str, float]] | None = None) -> list[float]:
    """Returns of ``episodes`` deterministic episodes by the shared protocol
    (``mvc_envs.evaluation.evaluate_policy``, resets seeded from ``seed`` and the episode index);
    ``env`` is one env, a list of them (``side_by_side``) or a vector env (``evaluation_envs``),
    whose episodes run side by side
    with one policy call per step for all, for every agent alike."""
    from mvc_envs.evaluation import evaluate_policy

    return evaluate_policy(policy_of(agent, seed), env, episodes, seed, costs)


def _learn(agent: Agent, steps: int, first: bool) -> None:
    # SB3 restarts its step counter (and the env) only when told; chunked learning continues.
    resets = "reset_num_timesteps" in inspect.signature(agent.learn).parameters
    before = 0 if resets and first else getattr(agent, "num_timesteps", None)
    if resets:
        agent.learn(steps, reset_num_timesteps=first)
    else:
        agent.learn(steps)
    if getattr(agent, "interrupted", False) is True:
        # MVC catches Ctrl-C itself and returns early: a short chunk must not count as whole.
        raise KeyboardInterrupt
    after = getattr(agent, "num_timesteps", None)
    if isinstance(before, int) and isinstance(after, int) and after - before != steps:
        # An agent that steps in units the spec checks cannot see (ARS's batches of episodes, a
        # factory's PPO with its own n_steps) would be charged the steps it was asked for.
        raise ValueError(
            f"{type(agent).__name__}.learn({steps}) took {after - before} env steps: it steps in "
            "larger units (whole rollouts or episodes); give --eval-every and the budgets in "
            "multiples of them, or use another agent"
        )


PARTIAL = "partial.json"
"""Within a phase, the last evaluation's checkpoint: ``<phase>/partial.json`` names the folder
(``partial-<step>``) that holds the agent, its replay buffer and the curve so far."""


def _save_partial(agent: Agent, pdir: Path, done: int, curve: list[dict[str, Any]],
                  timing: dict[str, float], extra: dict[str, Any]) -> None:
    """Keep what a phase has done after an evaluation: a fresh ``partial-<done>`` folder, then
    ``partial.json`` pointing at it (written atomically, last), then the older folders go. A
    stop at any moment leaves the last complete one."""
    import shutil

    folder = pdir / f"partial-{done}"
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    agent.save(str(folder / store.CHECKPOINT))
    if hasattr(agent, "save_replay_buffer"):
        agent.save_replay_buffer(str(folder / store.REPLAY_BUFFER))
    store.write_json(pdir / PARTIAL, {"folder": folder.name, "done": done, "curve": curve,
                                      "timing": timing, "extra": extra})
    for old in pdir.glob("partial-*"):
        if old != folder:
            shutil.rmtree(old, ignore_errors=True)


def _load_partial(run: RunSpec, pdir: Path, env: gym.Env) -> tuple[Agent, dict[str, Any]] | None:
    """The agent and the state of a phase stopped after an evaluation, if ``pdir`` holds one."""
    path = pdir / PARTIAL
    if not path.is_file():
        return None
    state = store.read_json(path)
    folder = pdir / state["folder"]
    agent = load_agent(run.agent, str(folder / store.CHECKPOINT), env, run.seed)
    if hasattr(agent, "load_replay_buffer") and (folder / store.REPLAY_BUFFER).is_file():
        agent.load_replay_buffer(str(folder / store.REPLAY_BUFFER))
    return agent, state


def _drop_partial(pdir: Path) -> None:
    import shutil

    (pdir / PARTIAL).unlink(missing_ok=True)
    for old in pdir.glob("partial-*"):
        shutil.rmtree(old, ignore_errors=True)


def _phase(agent: Agent, task: Any, variant: str | None, steps: int, run: RunSpec,
           report: Callable[[int, str], None] | None = None, logdir: Path | None = None,
           pdir: Path | None = None, resumed: dict[str, Any] | None = None,
           extra: dict[str, Any] | None = None
           ) -> tuple[list[dict[str, Any]], dict[str, float]]:
    """Learn ``steps`` steps on the agent's env, evaluating on a fresh env of ``variant``
    (the shared protocol, seeded with the run's seed: the same episodes at every point).

    With ``pdir``, the agent, its replay buffer and the curve are kept after every evaluation
    but the last (``_save_partial``); ``resumed`` is such a state, whose curve the phase goes on
    from (with the agent loaded from it, a fresh episode and fresh random streams: a resumed
    phase is not bit for bit the uninterrupted one, which `mvc train --resume` is)."""
    from mvc_envs.evaluation import evaluation_envs

    cfg = run.config
    eval_envs = evaluation_envs(_evaluation_env(task, variant, cfg.challenge), cfg.eval_episodes)
    safety = bool(((cfg.challenge or {}).get("safety_spec") or {}).get("enable"))
    curve: list[dict[str, Any]] = list(resumed["curve"]) if resumed else []
    timing = dict(resumed["timing"]) if resumed else {"learn_time_s": 0.0, "eval_time_s": 0.0}
    done = resumed["done"] if resumed else 0
    from mvc_bench.tblog import ScalarLog

    report = report or (lambda done, status: None)
    log = ScalarLog(logdir, fresh=resumed is None)  # a phase that runs again starts its log again
    evaluate_now = resumed is None
    while True:
        if evaluate_now:
            report(done, "evaluating")
            tic = time.perf_counter()
            costs: list[dict[str, float]] = []
            returns = evaluate(agent, eval_envs, cfg.eval_episodes, run.seed, costs)
            timing["eval_time_s"] += time.perf_counter() - tic
            point = {"step": done, "mean": float(np.mean(returns)), "std": float(np.std(returns)),
                     "returns": returns}
            if safety:
                point["violation_rate"] = (sum(c["violations"] for c in costs)
                                           / max(1, sum(c["steps"] for c in costs)))
            if hasattr(agent, "num_timesteps"):
                point["agent_steps"] = int(agent.num_timesteps)
            curve.append(point)
            log.add("eval/mean_return", point["mean"], done)
            if done >= steps:
                break
            if pdir is not None:
                _save_partial(agent, pdir, done, curve, timing, extra or {})
        evaluate_now = True
        chunk = min(cfg.eval_every, steps - done)
        report(done, "learning")
        tic = time.perf_counter()
        _learn(agent, chunk, first=done == 0)
        timing["learn_time_s"] += time.perf_counter() - tic
        done += chunk
    for env in eval_envs if isinstance(eval_envs, list) else [eval_envs]:
        env.close()
    log.close()
    return curve, timing


def _phase_record(run: RunSpec, phase: str, pdir: Path, env: gym.Env,
                  curve: list[dict[str, Any]], steps: int, timing: dict[str, float],
                  **extra: Any) -> dict[str, Any]:
    variant = None if phase == SOURCE else phase
    if hasattr(run.task, "make_evaluation"):  # trained under changing contexts: record the evaluation env
        env = run.task.make_evaluation(variant)
        env.close()
    return {
        "schema_version": store.SCHEMA_VERSION,
        "phase": phase,
        "env_id": _env_id(run.task, variant, env),
        "xi": _xi(env),
        "agent": run.agent.to_record(),
        "seed": run.seed,
        "steps": steps,
        "eval_every": run.config.eval_every,
        "eval_episodes": run.config.eval_episodes,
        "curve": curve,
        "final_return": curve[-1]["mean"],
        "zero_shot_return": curve[0]["mean"],
        "checkpoint": [p.name for p in store.checkpoint_files(pdir)],
        "timing": timing,
        **extra,
    }


def execute_run(run: RunSpec, directory: Path, backend: str = "local",
                on_progress: ProgressCallback | None = None) -> RunOutcome:
    """Run (or finish) one (env, agent, seed) run in ``directory``; finished phases are reused.
    ``on_progress`` hears where the run stands after every evaluation and learning chunk."""
    directory = Path(directory)
    outcome = RunOutcome(record={})
    phases: dict[str, dict[str, Any]] = {}
    started = time.time()
    names = [SOURCE, *run.variants]
    for index, phase in enumerate(names):
        pdir = directory / phase
        total = (0 if run.source_from is not None else run.config.source_steps) if phase == SOURCE \
            else run.config.target_steps

        def report(done: int, status: str, phase: str = phase, index: int = index,
                   total: int = total) -> None:
            if on_progress is not None:
                on_progress(Progress(run.task.env_id, run.agent.text, run.seed, phase, index,
                                     len(names), done, total, status))

        if store.phase_done(pdir):
            metrics = store.read_json(pdir / "metrics.json")
            _check_reusable(run, phase, pdir, metrics)
            phases[phase] = metrics
            outcome.reused.append(phase)
            report(total, "reused")
            continue
        pdir.mkdir(parents=True, exist_ok=True)
        tic = time.perf_counter()
        metrics = (_source_phase(run, pdir, report) if phase == SOURCE
                   else _target_phase(run, phase, directory / SOURCE, pdir, report))
        report(total, "finished")
        metrics["timing"].update(wall_time_s=time.perf_counter() - tic, backend=backend,
                                 host=platform.node(), cpu=runtime.cpu())
        store.write_json(pdir / "metrics.json", metrics)
        phases[phase] = metrics
        outcome.computed.append(phase)
    # Phases finished by earlier calls with other targets belong to the run's record too.
    for pdir in sorted(p for p in directory.iterdir() if p.is_dir()):
        if pdir.name not in phases and store.phase_done(pdir):
            metrics = store.read_json(pdir / "metrics.json")
            if metrics["agent"] == run.agent.to_record():
                phases[pdir.name] = metrics
    sweep = None
    if isinstance(run.task, SplitTask):
        sweep, swept = _split_sweep(run, directory)
        if swept:
            outcome.computed.append(SWEEP)
        else:
            outcome.reused.append(SWEEP)
    results = directory / "results.json"
    if (outcome.computed or not results.is_file()
            or set(store.read_json(results)["phases"]) != set(phases)):
        from mvc_envs.making import library_versions  # the versions checkpoints record too

        record = {
            "schema_version": store.SCHEMA_VERSION,
            "suite": run.suite,
            "env_id": run.task.env_id,
            "agent": run.agent.to_record(),
            "seed": run.seed,
            "seeds": list(run.seeds),
            "protocol": run.config.record(),
            "source_from": None if run.source_from is None else str(run.source_from),
            "source_score": phases[SOURCE]["final_return"],
            "phases": {name: {k: v for k, v in m.items() if k not in ("schema_version", "agent",
                                                                      "seed")}
                       for name, m in phases.items()},
            "versions": library_versions(),
            "timing": {"wall_time_s": sum(m["timing"]["wall_time_s"] for m in phases.values()),
                       "this_call_s": time.time() - started, "backend": backend},
        }
        if sweep is not None:
            record["sweep"] = sweep
        store.write_json(results, record)
    outcome.record = store.read_json(results)
    return outcome


SWEEP = "sweep"
"""The directory (and the step) of a split bench's sweep of its source checkpoint."""


def _split_sweep(run: RunSpec, directory: Path) -> tuple[dict[str, Any], bool]:
    """Sweep the run's source checkpoint over its split's test and training contexts (the
    evaluation protocol, seeded with the run's seed, ``eval_episodes`` a context) into
    ``<run>/sweep``; return what the record keeps of it, and whether anything was computed.
    A sweep already finished there is reused."""
    from mvc_bench import sweep as sweeps

    split = run.task.split
    sdir = directory / SWEEP
    settings = sweeps.settings_of(run.task.env_id, split,
                                  {"path": f"{SOURCE}/{store.CHECKPOINT}", "agent": run.agent.text},
                                  run.config.eval_episodes, run.seed)
    existing = sweeps.read_sweep(sdir)
    computed = existing is None or "metrics" not in existing

    def policy() -> Callable[[np.ndarray], Any]:
        _seed_everything(run.seed, run.config.torch_threads)
        env = gym.make(run.task.env_id)
        agent = load_agent(run.agent, str(directory / SOURCE / store.CHECKPOINT), env, run.seed)
        return policy_of(agent, run.seed)

    contexts = sweeps.plan_contexts(split, run.task.env_id)
    data = sweeps.run_sweep(policy, run.task.env_id, split, contexts, run.config.eval_episodes,
                            run.seed, sdir, settings)
    sweeps.write_outputs(data, sdir, split)
    kept = [{"set": c["set"], "context": c["context"], "mean": float(np.mean(c["returns"])),
             "random_mean": float(np.mean(c["random_returns"]))} for c in data["contexts"]]
    return {"split": split.record(), "episodes": data["episodes"], "contexts": kept,
            "metrics": data["metrics"]}, computed


def _source_phase(run: RunSpec, pdir: Path, report: Callable[[int, str], None] | None = None
                  ) -> dict[str, Any]:
    cfg = run.config
    _seed_everything(run.seed, cfg.torch_threads)
    env = run.task.make(None, **(cfg.challenge or {}))
    env.reset(seed=run.seed)
    ckpt = pdir / store.CHECKPOINT
    resumed = None
    if run.source_from is not None:
        # import_source_checkpoints put the given checkpoint here before the run started.
        agent = load_agent(run.agent, str(ckpt), env, run.seed)
        steps, extra = 0, {"source_from": str(source_checkpoint(run))}
    else:
        steps, extra = cfg.source_steps, {}
        partial = _load_partial(run, pdir, env)
        agent, resumed = partial if partial is not None else (make_agent(run.agent, env, run.seed), None)
    curve, timing = _phase(agent, run.task, None, steps, run, report, pdir / TENSORBOARD,
                           pdir=pdir, resumed=resumed)
    agent.save(str(ckpt))
    # A --source-from run's buffer was imported with its checkpoint; a loaded agent has none.
    if cfg.keep_replay_buffer and hasattr(agent, "save_replay_buffer") and run.source_from is None:
        agent.save_replay_buffer(str(pdir / store.REPLAY_BUFFER))
    env.close()
    _drop_partial(pdir)
    return _phase_record(run, SOURCE, pdir, env, curve, steps, timing, **extra)


def _within_episode(run: RunSpec, variant: str, source_dir: Path) -> dict[str, Any]:
    """The source policy through the target's physics arriving live after ``change_at`` steps
    of an episode on the source's (``adaptation.change_within_episode``); where the live model
    cannot take the change, ``{"change_at", "skipped": why}``. Run before the target phase
    seeds its own streams, so that its fine-tuning is the same with or without it."""
    from mvc_bench.adaptation import NotLive, change_within_episode

    cfg = run.config
    _seed_everything(run.seed, cfg.torch_threads)
    env = _evaluation_env(run.task, None, cfg.challenge)
    try:
        agent = load_agent(run.agent, str(source_dir / store.CHECKPOINT), env, run.seed)
        source, target = run.task.xi(None), run.task.xi(variant)
        change = {**dict.fromkeys(k for k in source if k not in target), **target}
        return change_within_episode(policy_of(agent, run.seed), env, change, cfg.change_at,
                                     cfg.eval_episodes, run.seed)
    except NotLive as err:
        return {"change_at": cfg.change_at, "skipped": str(err)}
    finally:
        env.close()


def _target_phase(run: RunSpec, variant: str, source_dir: Path, pdir: Path,
                  report: Callable[[int, str], None] | None = None) -> dict[str, Any]:
    cfg = run.config
    within = {} if cfg.change_at is None else {
        "within_episode": _within_episode(run, variant, source_dir)}
    _seed_everything(run.seed, cfg.torch_threads)
    env = run.task.make(variant, **(cfg.challenge or {}))
    env.reset(seed=run.seed)
    partial = _load_partial(run, pdir, env)
    if partial is not None:
        agent, resumed = partial
        choices = resumed["extra"]["transfer"]
    else:
        agent, resumed = load_agent(run.agent, str(source_dir / store.CHECKPOINT), env, run.seed), None
        buffer = source_dir / store.REPLAY_BUFFER
        choices = prepare_transfer(agent, run.agent, env, run.seed,
                                   str(buffer) if cfg.keep_replay_buffer and buffer.is_file() else None)
    curve, timing = _phase(agent, run.task, variant, cfg.target_steps, run, report,
                           pdir / TENSORBOARD, pdir=pdir, resumed=resumed,
                           extra={"transfer": choices})
    agent.save(str(pdir / store.CHECKPOINT))
    env.close()
    _drop_partial(pdir)
    return _phase_record(run, variant, pdir, env, curve, cfg.target_steps, timing,
                         variant=variant, transfer=choices, **within)


def as_agent_spec(agent: str | AgentSpec | Callable[..., Any],
                  kwargs: dict[str, Any] | None = None) -> AgentSpec:
    """An ``AgentSpec`` from a spec string, a spec, or a factory ``(env, seed) -> agent``."""
    if isinstance(agent, AgentSpec):
        return agent
    if isinstance(agent, str):
        return parse_agent_spec(agent, kwargs)
    if callable(agent):
        text = f"{agent.__module__}:{agent.__qualname__}"
        return AgentSpec(text=text, kwargs=dict(kwargs or {}), factory=agent)
    raise ValueError(f"an agent is a spec string or a factory (env, seed) -> agent, not {agent!r}")


def plan_runs(tasks: Iterable[Any], agents: Iterable[AgentSpec], seeds: Iterable[int],
              config: ProtocolConfig, variants: list[str] | None = None, suite: str | None = None,
              source_from: Path | None = None) -> list[RunSpec]:
    """Every (env, agent, seed) run of a bench, in the order the local backend runs them;
    ``ValueError`` for an unknown variant or a schedule an agent cannot keep."""
    seeds = list(seeds)
    agents = list(agents)
    if config.source_steps == 0 and source_from is None:
        raise ValueError("source_steps is 0 but no source_from is given: a bench trains each "
                         "source for at least 1 step, or takes its sources from another bench")
    for agent in agents:
        validate_schedule(agent, config.eval_every, config.source_steps, config.target_steps)
    runs = []
    for task in tasks:
        chosen = list(task.targets) if variants is None else list(variants)
        for variant in chosen:
            if variant not in task.targets:
                raise ValueError(f"{task.env_id} has no target {variant!r}; "
                                 f"valid: {', '.join(task.targets)}")
        for agent in agents:
            for seed in seeds:
                runs.append(RunSpec(task=task, agent=agent, seed=seed, variants=chosen,
                                    config=config, seeds=seeds, suite=suite,
                                    source_from=source_from))
    return runs


def plan_split_bench(split: str, env_ids: list[str], agents: list[str], seeds: list[int],
                     config: ProtocolConfig, agent_config: dict[str, dict[str, Any]] | None = None
                     ) -> list[RunSpec]:
    """Validate a split bench (``mvc bench --split NAME --env ID``) and plan its runs: each
    agent trains on the split's training contexts, and its checkpoint is swept over the
    split's contexts. ``ValueError`` in one line for an unknown split or env, an agent spec
    or an agent that does not fit; writes nothing."""
    from mvc_bench import sweep as sweeps
    from mvc_envs import splits

    if not env_ids:
        raise ValueError("a split bench needs its env: --env ENV_ID (the split's task)")
    tasks = []
    for env_id in env_ids:
        chosen = splits.get(split, env_id)
        sweeps.plan_contexts(chosen, env_id)  # every context fits the env
        tasks.append(SplitTask(env_id, chosen))
    specs = _fitting_specs(agents, agent_config or {}, tasks)
    return plan_runs(tasks, specs, seeds, config, variants=[], suite=f"split {split}")


def _fitting_specs(agents: list[str], agent_config: dict[str, dict[str, Any]], tasks: list[Any]
                   ) -> list[AgentSpec]:
    """The agents' specs, each named once and able to act on every task's env (ValueError)."""
    for text in set(agent_config) - set(agents):  # one file may serve several benches
        parse_agent_spec(text, agent_config[text])  # but a misspelt spec is still an error
    specs = [parse_agent_spec(text, agent_config.get(text)) for text in agents]
    if len({spec.slug for spec in specs}) < len(specs):
        raise ValueError(f"an agent is named twice: {', '.join(agents)}")
    for spec in specs:  # an agent that cannot act on the env: said before its schedule
        for task in tasks:
            env = task.make(None)
            try:
                check_agent_fits(spec, env)
            finally:
                env.close()
    return specs


def plan_suite_bench(suite: str, env_ids: list[str], agents: list[str], seeds: list[int],
                     config: ProtocolConfig, variants: list[str] | None = None,
                     agent_config: dict[str, dict[str, Any]] | None = None,
                     source_from: Path | None = None) -> list[RunSpec]:
    """Validate a bench named on the command line and plan its runs; writes nothing.

    ``ValueError`` in one line for an unknown suite, env, variant or agent spec, an agent whose
    spaces do not fit an env, or a missing ``source_from`` checkpoint.
    """
    import mvc_envs

    loaded = mvc_envs.suites.load(suite)
    tasks = [loaded.task(env_id) for env_id in env_ids] or list(loaded.tasks.values())
    specs = _fitting_specs(agents, agent_config or {}, tasks)
    runs = plan_runs(tasks, specs, seeds, config, variants=variants or None,
                     suite=loaded.name, source_from=source_from)
    _check_source_checkpoints(runs)
    return runs


def _check_source_checkpoints(runs: list[RunSpec]) -> None:
    for run in runs:
        if run.source_from is None:
            continue
        if not store.checkpoint_files(source_checkpoint(run)):
            raise ValueError(f"--source-from: no checkpoint in {source_checkpoint(run)}")
        if run.config.keep_replay_buffer and not (source_checkpoint(run) / store.REPLAY_BUFFER).is_file():
            raise ValueError(f"--keep-buffer with --source-from: {source_checkpoint(run)} has no "
                             f"{store.REPLAY_BUFFER}; run that bench with --keep-buffer, or "
                             "fine-tune without it")


def source_checkpoint(run: RunSpec) -> Path:
    """The source phase directory of a ``--source-from`` run (the same layout as ``out``)."""
    return store.run_dir(run.source_from, run.task.env_id, run.agent.slug, run.seed) / SOURCE


def import_source_checkpoints(runs: list[RunSpec], out: Path) -> None:
    """Copy the given source checkpoints into the runs' source phase directories, with their
    replay buffers where the runs keep them."""
    for run in (run for run in runs if run.source_from is not None):
        pdir = store.run_dir(out, run.task.env_id, run.agent.slug, run.seed) / SOURCE
        if not store.phase_done(pdir):
            store.copy_checkpoint(source_checkpoint(run), pdir, replay=run.config.keep_replay_buffer)


def run_bench(runs: list[RunSpec], out: Path, backend: str = "local",
              ray_address: str | None = None,
              on_run_done: Callable[[RunOutcome], None] | None = None,
              on_progress: ProgressCallback | None = None) -> BenchResults:
    """Execute ``runs`` into ``out`` with the local or the Ray backend; resume what is there.

    ``on_progress`` hears every phase's progress on the local backend; the Ray backend reports
    whole runs through ``on_run_done`` only."""
    out = Path(out)
    if runs:
        _check_source_checkpoints(runs)
        store.check_bench_settings(out, runs[0].config.record())
        import_source_checkpoints(runs, out)
    if backend == "local":
        outcomes = []
        for run in runs:
            directory = store.run_dir(out, run.task.env_id, run.agent.slug, run.seed)
            outcomes.append(execute_run(run, directory, on_progress=on_progress))
            if on_run_done is not None:
                on_run_done(outcomes[-1])
    elif backend == "ray":
        from mvc_bench.ray_backend import run_with_ray

        outcomes = run_with_ray(runs, out, execute_run, address=ray_address,
                                on_run_done=on_run_done)
    else:
        raise ValueError(f"unknown backend {backend!r}; valid: local, ray")
    computed, reused = [], []
    for run, outcome in zip(runs, outcomes, strict=True):
        key = (run.task.env_id, run.agent.text, run.seed)
        computed += [(*key, phase) for phase in outcome.computed]
        reused += [(*key, phase) for phase in outcome.reused]
    return BenchResults(out=out, records=[o.record for o in outcomes], computed=computed,
                        reused=reused)


def run_transfer(agent_factory: str | AgentSpec | Callable[..., Any], task: Any,
                 seeds: int | Iterable[int], source_steps: int, target_steps: int,
                 eval_every: int | None = None, out: str | Path = "results/bench",
                 variants: list[str] | None = None, eval_episodes: int = 10,
                 keep_replay_buffer: bool = False, source_from: str | Path | None = None,
                 agent_kwargs: dict[str, Any] | None = None, backend: str = "local",
                 ray_address: str | None = None) -> BenchResults:
    """Benchmark one agent's transfer on ``task`` and return the results (also under ``out``).

    ``agent_factory`` is a spec (``"sb3:TD3"``, ``"mypkg.agents:make_agent"``) or a callable
    ``(env, seed) -> agent`` with the SB3 duck type; ``task`` a ``mvc_envs`` suite task;
    ``seeds`` a count (seeds 0..n-1) or the seeds. ``eval_every`` defaults to a tenth of
    ``target_steps``. Finished phases found under ``out`` are reused, not recomputed.
    """
    seeds = list(range(seeds)) if isinstance(seeds, int) else list(seeds)
    config = ProtocolConfig(source_steps=source_steps, target_steps=target_steps,
                            eval_every=eval_every or max(1, target_steps // 10),
                            eval_episodes=eval_episodes, keep_replay_buffer=keep_replay_buffer)
    spec = as_agent_spec(agent_factory, agent_kwargs)
    runs = plan_runs([task], [spec], seeds, config, variants=variants,
                     source_from=None if source_from is None else Path(source_from))
    return run_bench(runs, Path(out), backend=backend, ray_address=ray_address)
