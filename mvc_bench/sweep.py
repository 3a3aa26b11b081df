"""Sweeps: one policy evaluated on every context of a split or a grid (``mvc sweep``).

Context ``c`` of a sweep with ``episodes`` episodes and seed ``s`` gets exactly the evaluation
``mvc eval POLICY --env ID --xi c --eval-episodes episodes --seed s`` gives: episode ``i`` reset
with ``episode_seed(s, i)``, the deterministic policy (``agents.policy_of``) until the episode
ends. What differs is how they run: every episode of many contexts at once, a sub-env per
(context, episode) of one batched vector env (``mvc_envs.batched``, one ``mujoco.batch`` call a
step for all, one policy call a step for all), in chunks of ``batch`` sub-envs; for an id without
a batched form (the pendulum, the dm_control ids), the same slots as a list of envs.

The results directory::

    <out>/sweep.json    settings, every context's axis values, its gym.make keywords, the set it
                        belongs to (test or train), its per-episode returns and those of a
                        uniform random policy, and the robustness metrics (mvc_bench.robustness)
    <out>/sweep.csv     one row per context
    <out>/sweep.png     a heatmap over two axes (the training range outlined), a line over one

``sweep.json`` is rewritten atomically after every chunk, so a stopped sweep keeps what it
computed, and a rerun with the same settings computes only the missing contexts.
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from mvc_envs.making import write_atomic
from mvc_envs.splits import Split

SWEEP_FILE = "sweep.json"
FORMAT = 1
MAX_CONTEXTS = 1000
BATCH = 256
"""Sub-envs per chunk: enough for the batched env's speed, small enough for progress and memory."""
TRAIN_DRAWS = 20
"""Training contexts drawn, where a split trains on a distribution, to measure the gap on."""


@dataclass(frozen=True)
class Context:
    """One point of a sweep: its axis values, its ``gym.make`` keywords, and its set."""

    values: dict[str, float]
    request: dict[str, Any]
    set: str
    """``test`` or ``train``."""

    @property
    def key(self) -> str:
        """What identifies it among a sweep's contexts."""
        return json.dumps([self.set, {k: self.values[k] for k in sorted(self.values)}], sort_keys=True)


def plan_contexts(split: Split, env_id: str, train_draws: int = TRAIN_DRAWS) -> list[Context]:
    """Every context a sweep of ``split`` evaluates: its test contexts, then its training ones
    (the finite set, or ``train_draws`` draws of its distribution, or the default physics),
    each checked against the env (``ValueError`` naming the bad one)."""
    probe = gym.make(env_id)
    try:
        base = probe.unwrapped
        if not hasattr(base, "check_xi"):
            raise ValueError(f"{env_id} has no settable physics: it cannot be swept")
        default_xi = base.default_xi
        out = []
        for name, contexts in (("test", split.test), ("train", split.training_contexts(train_draws))):
            for values in contexts:
                full = {k: values.get(k, split.space.default_of(k, default_xi)) for k in split.axes}
                request = split.space.request(full, default_xi)
                try:
                    base.check_xi(request)
                except ValueError as exc:
                    raise ValueError(f"context {full} of {split.file}:{split.name}: {exc}") from None
                out.append(Context(full, request, name))
        return out
    finally:
        probe.close()


def _has_batched_form(env_id: str) -> bool:
    from mvc_envs.registration import BatchedEntry

    return isinstance(gym.spec(env_id).vector_entry_point, BatchedEntry)


def evaluate_contexts(policy: Callable[[np.ndarray], Any], env_id: str,
                      requests: Sequence[dict[str, Any]], episodes: int, seed: int,
                      num_threads: int | None = None, per_context: bool = True) -> list[list[float]]:
    """The returns of ``episodes`` evaluation episodes on each request's physics, all run side
    by side (``evaluate_slots``); one list of returns per request. The policy is called once a
    step per context (``per_context``: each context's episodes get the batches `mvc eval` gives
    them, so even a torch policy returns what it returns there), or once a step for all."""
    from mvc_envs.evaluation import evaluate_slots

    xis = [r for r in requests for _ in range(episodes)]
    indices = [i for _ in requests for i in range(episodes)]
    if _has_batched_form(env_id):
        from mvc_envs.batched import BatchedXiEnv

        spec = gym.spec(env_id)
        envs: Any = BatchedXiEnv(env_id, len(xis), xis=xis, autoreset_mode="Disabled",
                                 num_threads=num_threads, max_episode_steps=spec.max_episode_steps)
        close = [envs]
    else:
        envs = [gym.make(env_id, **xi) for xi in xis]
        close = envs
    try:
        groups = [c for c in range(len(requests)) for _ in range(episodes)] if per_context else None
        flat = evaluate_slots(policy, envs, indices, seed, groups)
    finally:
        for env in close:
            env.close()
    return [flat[i * episodes:(i + 1) * episodes] for i in range(len(requests))]


POLICY_CALLS = ("per-context", "one")
"""How a sweep calls the policy each step: once per context (what `mvc eval` gives each
context's episodes, bit for bit), or once for all sub-envs (faster where the policy's calls cost
more than the physics; a torch network's float rounding then differs with the batch)."""


def settings_of(env_id: str, split: Split, policy: dict[str, Any], episodes: int, seed: int,
                policy_calls: str = "per-context") -> dict:
    """What a sweep's results depend on: a rerun with other settings is refused."""
    if policy_calls not in POLICY_CALLS:
        raise ValueError(f"policy calls must be one of {', '.join(POLICY_CALLS)}, got {policy_calls!r}")
    return {"format": FORMAT, "env_id": env_id, "split": split.record(), "policy": policy,
            "episodes": episodes, "seed": seed, "policy_calls": policy_calls}


def read_sweep(out: Path) -> dict[str, Any] | None:
    """``out``'s ``sweep.json``, or None where there is none; ``ValueError`` if it is unreadable."""
    path = Path(out) / SWEEP_FILE
    if not path.exists():
        return None
    try:
        return json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path} is not a sweep's results file: {exc}") from None


def check_resumable(existing: dict[str, Any] | None, settings: dict[str, Any], out: Path) -> None:
    """``ValueError`` where ``out`` holds a sweep of other settings."""
    if existing is None:
        return
    old = {k: existing.get(k) for k in settings}
    if old != settings:
        differ = sorted(k for k in settings if old[k] != settings[k])
        raise ValueError(f"{out} holds a sweep with other settings ({', '.join(differ)}); "
                         "give another --out, or --overwrite to replace it")


def run_sweep(policy_factory: Callable[[], Callable[[np.ndarray], Any]], env_id: str, split: Split,
              contexts: list[Context], episodes: int, seed: int, out: Path,
              settings: dict[str, Any], batch: int = BATCH, num_threads: int | None = None,
              on_chunk: Callable[[int, int], None] | None = None,
              chunk_runner: Callable[..., Any] | None = None) -> dict[str, Any]:
    """Evaluate every context not yet in ``out/sweep.json``, chunk by chunk, writing the file
    after each; return its final content (metrics included).

    ``policy_factory()`` gives the deterministic policy; a uniform random policy
    (``random_policy``, seeded) is swept on the same contexts for the normalised scores.
    ``chunk_runner`` (the Ray backend) evaluates chunks elsewhere: it takes the list of chunks
    and yields ``(chunk index, returns, random returns)`` as each finishes.
    """
    existing = read_sweep(out)
    check_resumable(existing, settings, out)
    done = {c["key"]: c for c in (existing or {}).get("contexts", [])}
    missing = [c for c in contexts if c.key not in done]
    per_chunk = max(1, batch // episodes)
    chunks = [missing[i:i + per_chunk] for i in range(0, len(missing), per_chunk)]
    if on_chunk is not None:
        on_chunk(len(contexts) - len(missing), len(contexts))

    def record(context: Context, returns: list[float], random_returns: list[float]) -> None:
        done[context.key] = {"key": context.key, "set": context.set, "context": context.values,
                             "xi": context.request, "returns": returns, "random_returns": random_returns}

    def save() -> dict[str, Any]:
        ordered = [done[c.key] for c in contexts if c.key in done]
        data = {**settings, "axes": split.axes, "contexts": ordered}
        if len(ordered) == len(contexts):
            data["metrics"] = sweep_metrics(data)
        write_atomic(Path(out) / SWEEP_FILE, (json.dumps(data, indent=1) + "\n").encode())
        return data

    def local(chunks: list[list[Context]]) -> Any:
        policy, baseline = policy_factory(), _random(env_id, seed)
        for index, chunk in enumerate(chunks):
            yield index, *evaluate_chunk(policy, baseline, env_id, chunk, episodes, seed, num_threads,
                                         settings["policy_calls"] == "per-context")

    data = existing if existing is not None and not missing else None
    finished = len(contexts) - len(missing)
    for index, returns, random_returns in (chunk_runner or local)(chunks) if chunks else ():
        for context, r, rr in zip(chunks[index], returns, random_returns, strict=True):
            record(context, r, rr)
        data = save()
        finished += len(chunks[index])
        if on_chunk is not None:
            on_chunk(finished, len(contexts))
    if data is None or "metrics" not in data:
        data = save()
    return data


def _random(env_id: str, seed: int) -> Callable[[np.ndarray], Any]:
    from mvc_envs.evaluation import random_policy

    probe = gym.make(env_id)
    try:
        return random_policy(probe.action_space, seed)
    finally:
        probe.close()


def evaluate_chunk(policy: Callable[[np.ndarray], Any], baseline: Callable[[np.ndarray], Any],
                   env_id: str, chunk: Sequence[Context], episodes: int, seed: int,
                   num_threads: int | None = None, per_context: bool = True
                   ) -> tuple[list[list[float]], list[list[float]]]:
    """The policy's and the random baseline's returns on each context of a chunk (the
    baseline, a function of each row alone, in one call a step)."""
    requests = [c.request for c in chunk]
    return (evaluate_contexts(policy, env_id, requests, episodes, seed, num_threads, per_context),
            evaluate_contexts(baseline, env_id, requests, episodes, seed, num_threads, False))


def _matrix(contexts: list[dict[str, Any]], key: str = "returns") -> np.ndarray:
    return np.array([c[key] for c in contexts], dtype=float).T


def sweep_metrics(data: dict[str, Any], reps: int = 2000) -> dict[str, Any]:
    """The robustness metrics of a finished sweep's contents (``mvc_bench.robustness``)."""
    from mvc_bench.robustness import as_record, robustness
    from mvc_bench.stats import normaliser

    test = [c for c in data["contexts"] if c["set"] == "test"]
    train = [c for c in data["contexts"] if c["set"] == "train"]
    norm = normaliser(data["env_id"], data["env_id"])
    metrics = robustness(_matrix(test), _matrix(train) if train else None,
                         random=_matrix(test, "random_returns").mean(axis=0),
                         reference=None if norm is None else norm[1], reps=reps, seed=0)
    return as_record(metrics)


def csv_text(data: dict[str, Any]) -> str:
    """One row per context: its set, axis values, mean, std, min and max return, the random
    policy's mean, and the normalised score where the env has a reference."""
    from mvc_bench.stats import normaliser

    norm = normaliser(data["env_id"], data["env_id"])
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    axes = data["axes"]
    writer.writerow(["set", *axes, "episodes", "mean", "std", "min", "max", "random_mean", "normalised"])
    for c in data["contexts"]:
        r, rr = np.array(c["returns"]), np.array(c["random_returns"])
        normalised = ("" if norm is None else
                      f"{100 * (r.mean() - rr.mean()) / (norm[1] - rr.mean()):.2f}")
        writer.writerow([c["set"], *(repr(c["context"][a]) for a in axes), len(r), f"{r.mean():.4f}",
                         f"{r.std():.4f}", f"{r.min():.4f}", f"{r.max():.4f}", f"{rr.mean():.4f}",
                         normalised])
    return buffer.getvalue()


def write_outputs(data: dict[str, Any], out: Path, split: Split) -> list[Path]:
    """``sweep.csv`` and the picture beside ``sweep.json``."""
    from mvc_bench.plot import plot_sweep

    csv_path = Path(out) / "sweep.csv"
    write_atomic(csv_path, csv_text(data).encode())
    return [csv_path, *plot_sweep(data, split, Path(out) / "sweep.png")]


def summary_rows(data: dict[str, Any]) -> list[tuple[str, str]]:
    """(metric, value [interval]) for a table."""
    names = {"mean": "mean over contexts", "IQM": "IQM over contexts", "worst": "worst context",
             "CVaR10": "CVaR 10 %", "normalised": "normalised score", "gap": "generalisation gap"}
    rows = []
    for key, label in names.items():
        m = data.get("metrics", {}).get(key)
        if m is None:
            continue
        interval = ("no CI: 1 episode" if m["low"] is None else f"[{m['low']:.1f}, {m['high']:.1f}]")
        rows.append((label, f"{m['point']:.1f} {interval}"))
    return rows


def policy_files(path: Path) -> dict[str, bytes]:
    """A checkpoint's files, to send to a worker: a directory's, or the files beside it whose
    names start with its own (an SB3 ``model`` is ``model.zip`` on disk)."""
    from mvc_bench import store

    path = Path(path)
    if path.is_dir():
        return store.pack_dir(path)
    return {p.name: p.read_bytes() for p in sorted(path.parent.glob(f"{path.name}*")) if p.is_file()}


def remote_chunk(checkpoint: Any, files: dict[str, bytes], is_dir: bool, env_id: str,
                 chunk: list[Context], episodes: int, seed: int, per_context: bool = True,
                 threads: int = 1) -> tuple[list[list[float]], list[list[float]]]:
    """Evaluate one chunk on a worker (the Ray backend): the checkpoint is rebuilt from its
    files in a scratch directory and loaded there."""
    import dataclasses
    import tempfile

    from mvc_bench import store
    from mvc_bench.agents import load_checkpoint, policy_of
    from mvc_bench.runtime import apply_run_settings

    apply_run_settings(threads)
    with tempfile.TemporaryDirectory(prefix="mvc-sweep-") as scratch:
        root = Path(scratch) / "checkpoint"
        store.unpack_dir(root, files, keep_finished=False)
        local = root if is_dir else root / Path(checkpoint.path).name
        found = dataclasses.replace(checkpoint, path=local)
        env = gym.make(env_id)
        try:
            agent = load_checkpoint(found, env, seed)
            return evaluate_chunk(policy_of(agent, seed), _random(env_id, seed), env_id, chunk,
                                  episodes, seed, threads, per_context)
        finally:
            env.close()
