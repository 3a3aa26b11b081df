"""The results layout on disk.

    <out>/bench.json                                   protocol settings of this results directory
    <out>/<env_id>/<agent>/seed_<k>/results.json       one record per run (all phases), written last
    <out>/<env_id>/<agent>/seed_<k>/<phase>/metrics.json   one phase: curve, xi, choices, timing
    <out>/<env_id>/<agent>/seed_<k>/<phase>/model[.zip]    the checkpoint after that phase

A phase is finished when its ``metrics.json`` exists; it is written atomically after the
checkpoint, so an interrupted phase leaves no ``metrics.json`` and is run again, and a finished
one is never recomputed or overwritten.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

SCHEMA_VERSION = 1
SOURCE = "source"
"""The phase (and its directory) that trains on the source env; every other phase is a target."""
CHECKPOINT = "model"
"""The path every agent's ``save`` and ``load`` get; SB3 adds ``.zip``, MVC writes a directory."""
REPLAY_BUFFER = "replay_buffer.pkl"
RECORD_KEYS = frozenset({"schema_version", "suite", "env_id", "agent", "seed", "seeds", "protocol",
                         "source_from", "source_score", "phases", "versions", "timing"})
"""The keys of a run's ``results.json`` (docs/BENCHMARKING.md describes each)."""
OPTIONAL_RECORD_KEYS = frozenset({"sweep"})
"""A split bench's run also records its sweep over the split's contexts."""
PHASE_KEYS = frozenset({"schema_version", "phase", "env_id", "xi", "agent", "seed", "steps",
                        "eval_every", "eval_episodes", "curve", "final_return",
                        "zero_shot_return", "checkpoint", "timing"})
"""The keys of every phase's ``metrics.json``; target phases add ``variant`` and ``transfer``
(and ``within_episode`` in a bench with ``--change-at``), a source given by ``--source-from``
adds ``source_from``."""


def run_dir(out: Path, env_id: str, agent_slug: str, seed: int) -> Path:
    """The directory of one (env, agent, seed) run."""
    return Path(out) / env_id / agent_slug / f"seed_{seed}"


def checkpoint_files(phase_dir: Path) -> list[Path]:
    """What ``save(phase_dir / CHECKPOINT)`` wrote: ``model``, ``model.zip``, ... (file or dir)."""
    return sorted(p for p in Path(phase_dir).glob(f"{CHECKPOINT}*")
                  if p.name == CHECKPOINT or p.name.startswith(CHECKPOINT + "."))


def copy_checkpoint(src_dir: Path, dst_dir: Path, replay: bool = False) -> None:
    """Copy the checkpoint of one phase directory into another, and its replay buffer (which
    must be there) if ``replay``."""
    dst_dir.mkdir(parents=True, exist_ok=True)
    if replay:
        shutil.copyfile(Path(src_dir) / REPLAY_BUFFER, Path(dst_dir) / REPLAY_BUFFER)
    for path in checkpoint_files(src_dir):
        if path.is_dir():
            shutil.copytree(path, dst_dir / path.name, dirs_exist_ok=True)
        else:
            shutil.copyfile(path, dst_dir / path.name)


def find_phase(path: Path) -> tuple[Path, dict[str, Any], str] | None:
    """The finished bench phase that ``path`` names (its directory, or the checkpoint in it):
    ``(phase directory, its metrics, the env id the run started from)``; ``None`` if none."""
    path = Path(path)
    for phase_dir in (path, path.parent):
        if phase_done(phase_dir) and checkpoint_files(phase_dir):
            metrics = read_json(phase_dir / "metrics.json")
            source = phase_dir.parent / SOURCE / "metrics.json"
            start = read_json(source)["env_id"] if source.is_file() else metrics["env_id"]
            return phase_dir, metrics, start
    return None


def phase_done(phase_dir: Path) -> bool:
    """Whether the phase in ``phase_dir`` finished."""
    return (phase_dir / "metrics.json").is_file()


def write_bytes_atomic(path: Path, data: bytes) -> None:
    """Write a file atomically and durably, with the permissions a plain ``open`` gives it
    (``mvc_envs.making.write_atomic``, the one writer the checkpoints use too)."""
    from mvc_envs.making import write_atomic  # imported when writing: `import mvc_bench` stays light

    write_atomic(path, data)


def write_json(path: Path, data: Any) -> None:
    """Write JSON atomically (``write_bytes_atomic``), keys sorted, indented."""
    write_bytes_atomic(path, (json.dumps(data, indent=2, sort_keys=True) + "\n").encode())


def read_json(path: Path) -> Any:
    """Read a JSON file; ``ValueError`` naming the file if it is not JSON."""
    try:
        return json.loads(Path(path).read_text())
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path} is not valid JSON: {exc}") from None


def check_bench_settings(out: Path, settings: dict[str, Any]) -> None:
    """Record the protocol settings of ``out``, or ``ValueError`` if it holds a different bench.

    Runs of different step budgets in one directory would be silently mixed in plots and tables.
    """
    path = Path(out) / "bench.json"
    if path.is_file():
        stored = read_json(path)
        diffs = [f"{key} {stored.get(key)!r} != {value!r}" for key, value in settings.items()
                 if stored.get(key) != value]
        if diffs:
            raise ValueError(
                f"{out} holds a bench with other settings ({'; '.join(diffs)}); "
                "use another --out directory"
            )
        return
    write_json(path, {"schema_version": SCHEMA_VERSION, **settings})


def finished_phases(out: Path) -> int:
    """How many finished phases ``out`` holds."""
    return sum(1 for _ in Path(out).glob("**/seed_*/*/metrics.json"))


def load_records(out: Path) -> list[dict[str, Any]]:
    """All finished run records under ``out``, sorted by env, agent and seed; ``ValueError``
    where ``out`` holds two runs of one (env, agent, seed), i.e. several benches whose tables
    would mix them."""
    out = Path(out)
    if not out.is_dir():
        raise ValueError(f"no results directory at {out}")
    # Any depth: a namespaced env id ("dmc/CheetahRunXi-v0") is one folder deeper.
    found: dict[tuple, Path] = {}
    records = []
    for path in sorted(out.glob("**/seed_*/results.json")):
        record = read_json(path)
        key = (record["env_id"], record["agent"]["spec"], int(record["seed"]))
        if key in found:
            raise ValueError(
                f"{out} holds two runs of {key[1]} on {key[0]}, seed {key[2]} ({found[key]} and "
                f"{path}), so it holds more than one bench; report one bench directory at a time")
        found[key] = path
        records.append(record)
    records.sort(key=lambda r: (r["env_id"], r["agent"]["spec"], r["seed"]))
    return records


def strip_timing(data: Any) -> Any:
    """A copy of a record without its ``timing`` entries (wall times, host, CPU, backend)."""
    if isinstance(data, dict):
        return {k: strip_timing(v) for k, v in data.items() if k != "timing"}
    if isinstance(data, list):
        return [strip_timing(v) for v in data]
    return data


def pack_dir(directory: Path) -> dict[str, bytes]:
    """Every file under ``directory`` as ``{relative path: bytes}`` (to ship a run to a worker)."""
    directory = Path(directory)
    if not directory.is_dir():
        return {}
    return {str(p.relative_to(directory)): p.read_bytes()
            for p in sorted(directory.rglob("*")) if p.is_file()}


def unpack_dir(directory: Path, files: dict[str, bytes], keep_finished: bool = True) -> None:
    """Write ``files`` under ``directory``; with ``keep_finished`` never touch a finished phase
    nor a file that already holds the same bytes (a run's ``results.json`` changes only when
    the run computed a phase, and then it must be replaced)."""
    directory = Path(directory)
    for rel, data in sorted(files.items(), key=lambda item: item[0].endswith("metrics.json")):
        target = directory / rel
        if keep_finished and target.parent != directory and phase_done(target.parent):
            continue
        if keep_finished and target.is_file() and target.read_bytes() == data:
            continue
        write_bytes_atomic(target, data)
