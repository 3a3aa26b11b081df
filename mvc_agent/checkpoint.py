"""Checkpoints of MVC runs: one directory per run, saved atomically, loaded without unpickling code.

A run directory holds

    checkpoint.json         the manifest: format and version, config, env id and resolved xi,
                            observation/action spaces, seed, counters, library versions, and
                            the sha256 of each data file below
    state-<tag>.pt          networks, optimiser states, noise, random generator, counters,
                            metrics (plain tensors and numbers: loads with weights_only=True)
    replay-<tag>.pt         the replay buffer (only when asked for)
    metrics.csv             every episode and evaluation, a readable copy of the metrics

Saving writes the data files under new names first and replaces the manifest last, each file
through `mvc_envs.making.write_atomic` (a temporary file, fsynced, then `os.replace`), so an
interrupted save leaves the previous checkpoint whole; files no manifest names are removed
afterwards. Loading checks the format version and the files' hashes and uses
`torch.load(weights_only=True)`; every failure is a `CheckpointError` with a readable message.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import os  # noqa: F401 - write_atomic's os.replace; tests/test_checkpoint.py patches it through here
import uuid
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch
from gymnasium import spaces

from mvc_agent.agent import MVCAgent
from mvc_agent.config import MVCConfig
from mvc_agent.replay import ReplayBuffer
from mvc_envs.making import library_versions, write_atomic

FORMAT = "mvc-checkpoint"
FORMAT_VERSION = 1
MANIFEST = "checkpoint.json"
METRICS = "metrics.csv"
METRIC_FIELDS = ["kind", "phase", "step", "total_step", "episode", "return", "length",
                 "eval_mean", "eval_std", "env_id", "wall_time"]


class CheckpointError(ValueError):
    """A checkpoint is missing, corrupt, foreign, from a newer format, or does not fit an env."""


@dataclass
class RunInfo:
    """What a checkpoint records about its run besides the agent's own state."""

    env_id: str
    xi: dict[str, Any] = field(default_factory=dict)
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    seed: int = 0
    episodes: int = 0
    metrics: list[dict[str, Any]] = field(default_factory=list)
    source_env_id: str | None = None


def space_to_dict(space: spaces.Box) -> dict[str, Any]:
    """A JSON description of a Box space."""
    return {"type": "Box", "shape": list(space.shape), "dtype": str(space.dtype),
            "low": space.low.tolist(), "high": space.high.tolist()}


def space_from_dict(data: dict[str, Any]) -> spaces.Box:
    """The Box space `space_to_dict` described."""
    return spaces.Box(np.array(data["low"], dtype=data["dtype"]),
                      np.array(data["high"], dtype=data["dtype"]), dtype=data["dtype"])


def is_checkpoint(directory: str | Path) -> bool:
    """Whether `directory` holds a checkpoint manifest."""
    return (Path(directory) / MANIFEST).is_file()


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def write_metrics_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    """Write metric rows to a CSV file atomically."""
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=METRIC_FIELDS, extrasaction="ignore")
    writer.writeheader()
    writer.writerows(rows)
    write_atomic(path, out.getvalue().encode())


def save_checkpoint(
    directory: str | Path, agent: MVCAgent, run: RunInfo, include_replay: bool = False
) -> Path:
    """Save `agent` and `run` into `directory` atomically; returns the directory."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    tag = f"{agent.total_steps:010d}-{uuid.uuid4().hex[:8]}"
    state = agent.state_dict(include_replay=False)
    state["run"] = {"episodes": run.episodes, "metrics": run.metrics}
    files = {f"state-{tag}.pt": state}
    if include_replay:
        files[f"replay-{tag}.pt"] = agent.replay.state_dict()
    hashes = {}
    for name, payload in files.items():
        write_atomic(directory / name, lambda handle, p=payload: torch.save(p, handle))
        hashes[name] = _sha256(directory / name)
    manifest = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "env_id": run.env_id,
        "source_env_id": run.source_env_id,
        "xi": run.xi,
        "env_kwargs": run.env_kwargs,
        "seed": run.seed,
        "observation_space": space_to_dict(agent.observation_space),
        "action_space": space_to_dict(agent.action_space),
        "config": agent.config.to_dict(),
        "counters": {"phase": agent.phase, "steps": agent.steps, "total_steps": agent.total_steps,
                     "episodes": run.episodes},
        "has_replay": include_replay,
        "files": hashes,
        "versions": library_versions(),
    }
    write_atomic(directory / MANIFEST, json.dumps(manifest, indent=2, sort_keys=True).encode())
    # The files of earlier saves, and of saves a crash cut short; no other file is touched.
    for pattern in ("state-*.pt", "replay-*.pt", ".state-*.pt.*.tmp", ".replay-*.pt.*.tmp"):
        for old in directory.glob(pattern):
            if old.name not in hashes:
                old.unlink(missing_ok=True)
    write_metrics_csv(directory / METRICS, run.metrics)
    return directory


def read_manifest(directory: str | Path) -> dict[str, Any]:
    """The checked manifest of a checkpoint directory (CheckpointError if absent or foreign)."""
    directory = Path(directory)
    path = directory / MANIFEST
    if not directory.exists():
        raise CheckpointError(f"checkpoint {directory} does not exist")
    if not path.is_file():
        raise CheckpointError(f"{directory} is not an MVC checkpoint (it has no {MANIFEST})")
    try:
        manifest = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise CheckpointError(f"checkpoint manifest {path} is corrupt: {exc}") from None
    if not isinstance(manifest, dict) or manifest.get("format") != FORMAT:
        raise CheckpointError(f"{path} is not an MVC checkpoint manifest")
    version = manifest.get("format_version")
    if not isinstance(version, int) or version > FORMAT_VERSION:
        raise CheckpointError(
            f"checkpoint {directory} has format version {version!r}; this package reads up to "
            f"{FORMAT_VERSION} (upgrade mvc-transfer to load it)"
        )
    required = ["env_id", "observation_space", "action_space", "config", "counters", "files"]
    missing = [key for key in required if key not in manifest]
    if missing:
        raise CheckpointError(f"checkpoint manifest {path} lacks {', '.join(missing)}")
    files = manifest["files"]
    if not isinstance(files, dict) or not all(isinstance(h, str) for h in files.values()):
        raise CheckpointError(f"checkpoint manifest {path} has no mapping of file names to sha256")
    return manifest


def _load_file(directory: Path, name: str, expected_sha: str) -> dict:
    path = directory / name
    if not path.is_file():
        raise CheckpointError(f"checkpoint {directory} is incomplete: {name} is missing")
    if _sha256(path) != expected_sha:
        raise CheckpointError(
            f"checkpoint file {path} is truncated or was modified (its sha256 does not match)"
        )
    try:
        return torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # noqa: BLE001 - any unpickling failure means an unusable file
        first_line = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise CheckpointError(
            f"checkpoint file {path} holds something other than plain tensors and numbers; "
            f"refused to load it ({first_line})"
        ) from None


def save_replay(path: str | Path, replay: ReplayBuffer) -> Path:
    """Write the replay buffer alone to the file `path`, atomically (plain tensors)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    state = replay.state_dict()
    write_atomic(path, lambda handle: torch.save(state, handle))
    return path


def load_replay(path: str | Path, replay: ReplayBuffer) -> None:
    """Fill `replay` from a file `save_replay` wrote; CheckpointError if it is missing, not a
    replay buffer, or holds transitions of other sizes than `replay`'s."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"replay buffer file {path} does not exist")
    try:
        state = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # noqa: BLE001 - any unpickling failure means an unusable file
        raise CheckpointError(f"{path} is not a replay buffer of plain tensors "
                              f"({type(exc).__name__})") from None
    names = ("capacity", "size", "position", "obs", "action", "reward", "next_obs", "terminated")
    if not isinstance(state, dict) or any(name not in state for name in names):
        raise CheckpointError(f"{path} is not an MVC replay buffer")
    dims = (state["obs"].shape[-1], state["action"].shape[-1])
    if dims != (replay.obs.shape[-1], replay.action.shape[-1]):
        raise CheckpointError(f"replay buffer {path} holds observations and actions of sizes "
                              f"{dims}; this agent's are {(replay.obs.shape[-1], replay.action.shape[-1])}")
    try:
        replay.load_state_dict(state)
    except (ValueError, RuntimeError) as exc:
        raise CheckpointError(f"replay buffer {path} does not fit this agent: {exc}") from None


def load_checkpoint(
    directory: str | Path, device: str = "cpu", load_replay: bool = True
) -> tuple[MVCAgent, RunInfo, dict[str, Any]]:
    """Rebuild the agent and run info saved in `directory`; returns (agent, run, manifest)."""
    directory = Path(directory)
    manifest = read_manifest(directory)
    try:
        config = MVCConfig.from_dict(manifest["config"])
        obs_space = space_from_dict(manifest["observation_space"])
        act_space = space_from_dict(manifest["action_space"])
    except (ValueError, KeyError, TypeError) as exc:
        raise CheckpointError(f"checkpoint {directory} has an unreadable manifest: {exc}") from None
    files = manifest["files"]
    state_name = next((n for n in files if n.startswith("state-")), None)
    if state_name is None:
        raise CheckpointError(f"checkpoint {directory} names no state file")
    state = _load_file(directory, state_name, files[state_name])
    replay_name = next((n for n in files if n.startswith("replay-")), None)
    if replay_name is not None and load_replay:
        state["replay"] = _load_file(directory, replay_name, files[replay_name])
    agent = MVCAgent(obs_space, act_space, config, seed=int(manifest.get("seed", 0)), device=device)
    try:
        agent.load_state_dict(state)
        run_state = state["run"]
        run = RunInfo(
            env_id=manifest["env_id"], xi=manifest.get("xi") or {},
            env_kwargs=manifest.get("env_kwargs") or {}, seed=int(manifest.get("seed", 0)),
            episodes=int(run_state["episodes"]), metrics=list(run_state["metrics"]),
            source_env_id=manifest.get("source_env_id"),
        )
    except (KeyError, RuntimeError, ValueError, TypeError) as exc:
        raise CheckpointError(f"checkpoint {directory} has an inconsistent state: {exc}") from None
    return agent, run, manifest


def check_spaces(manifest: dict[str, Any], env) -> None:
    """CheckpointError unless `env`'s spaces fit the ones the checkpoint was trained on."""
    saved_obs = manifest["observation_space"]
    saved_act = manifest["action_space"]
    obs, act = env.observation_space, env.action_space
    if not isinstance(obs, spaces.Box) or list(obs.shape) != saved_obs["shape"]:
        raise CheckpointError(
            f"the checkpoint was trained on observations of shape {tuple(saved_obs['shape'])} "
            f"({manifest['env_id']}), but this env's observation space is {obs}"
        )
    fits = (
        isinstance(act, spaces.Box)
        and list(act.shape) == saved_act["shape"]
        and np.allclose(act.low, saved_act["low"])
        and np.allclose(act.high, saved_act["high"])
    )
    if not fits:
        raise CheckpointError(
            f"the checkpoint was trained on actions {space_from_dict(saved_act)} "
            f"({manifest['env_id']}), but this env's action space is {act}"
        )
