"""Making envs and reading them back, for any agent; and the two small utilities that ``mvc_agent``
and ``mvc_bench`` share (an atomic file writer, the library versions a result depends on), kept
here because ``mvc_envs`` is the one package both import (neither imports the other's way:
``mvc_bench`` -> ``mvc_agent`` -> ``mvc_envs``).

    env = make_env("PendulumXi-v0", "harder", {"mass": 3})   # ValueError for bad ids or physics
    env_id_of(env), env_xi(env)                               # "PendulumXi-Harder-v0", its xi
    registered_xi("PendulumXi-Harder-v0")                     # the physics that id is made with

Nothing here imports torch.
"""

from __future__ import annotations

import os
import platform
import tempfile
from collections.abc import Callable
from importlib import metadata
from pathlib import Path
from typing import IO, Any

import gymnasium as gym


def make_env(env_id: str, variant: str | None = None, xi: dict | None = None, **kwargs) -> gym.Env:
    """`gym.make` of an id (or of its Table 2 variant) with physics parameters `xi`.

    Unknown ids and variants and invalid parameters raise ValueError (gym.error.Error for an
    id Gymnasium does not know is turned into ValueError too).
    """
    if variant is not None:
        from mvc_envs import variant_id  # the package's own function: imported when called

        env_id = variant_id(env_id, variant)
    try:
        return gym.make(env_id, **(xi or {}), **kwargs)
    except gym.error.Error as exc:
        raise ValueError(f"cannot make env {env_id!r}: {exc}") from None
    except TypeError as exc:
        raise ValueError(f"env {env_id!r} does not accept these parameters: {exc}") from None


def env_id_of(env: gym.Env) -> str:
    """The registered id of an env (or its class name if it was not made by `gym.make`)."""
    spec = getattr(env, "spec", None)
    return spec.id if spec is not None else type(env.unwrapped).__name__


def env_xi(env: gym.Env) -> dict[str, Any]:
    """The resolved physics parameters of an `mvc_envs` env, or {} for other envs."""
    xi = getattr(env.unwrapped, "xi", None)
    return dict(xi) if isinstance(xi, dict) else {}


def registered_xi(env_id: str) -> dict[str, Any] | None:
    """The physics ``gym.make(env_id)`` runs with, read back from the made env: for a base id its
    default physics (``default_xi``), for a variant id (``PendulumXi-Harder-v0``) the variant's.
    ``None`` for an id this process does not register, or an env without physics parameters."""
    try:
        env = gym.make(env_id)
    except gym.error.Error:  # an id this process does not register
        return None
    try:
        return getattr(env.unwrapped, "xi", None)
    finally:
        env.close()


# --- shared by mvc_agent (checkpoints) and mvc_bench (run records) ---------------------------


def library_versions() -> dict[str, str]:
    """Versions of Python, of this package and of the libraries a run's numbers depend on
    (``"not installed"`` for those that are not)."""
    found = {"python": platform.python_version()}
    for dist in ("mvc-transfer", "numpy", "torch", "gymnasium", "mujoco", "stable-baselines3",
                 "sb3-contrib"):
        try:
            found[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            found[dist] = "not installed"
    return found


def _umask() -> int:
    """The process's umask, read without changing it where Linux tells it (no race with threads)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except OSError:
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _fsync_directory(directory: Path) -> None:
    """Make a rename in ``directory`` durable; skipped where directories cannot be opened."""
    try:
        fd = os.open(directory, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:  # a filesystem that cannot sync a directory
        pass
    finally:
        os.close(fd)


def write_atomic(path: str | Path, data: bytes | Callable[[IO[bytes]], Any]) -> None:
    """Write a file atomically and durably: a reader, or the disk after a crash, has the old file
    or the whole new one, never a part.

    ``data`` is the bytes, or a function that writes them into the binary handle it is given
    (``torch.save`` streams a state that way). They go to a temporary file in the same
    directory (created with its parents if missing), which is flushed and fsynced, gets the
    permissions a plain ``open`` would give (0o666 less the umask, not ``mkstemp``'s 0o600: a
    shared results folder stays readable), and then replaces ``path`` with ``os.replace``; the
    directory is fsynced last. On any failure (Ctrl-C included) the temporary file is removed
    and ``path`` is left as it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            os.fchmod(handle.fileno(), 0o666 & ~_umask())
            if callable(data):
                data(handle)
            else:
                handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    _fsync_directory(path.parent)


def read_yaml_file(name_or_path: str | Path, directory: Path, available: list[str], kind: str) -> Any:
    """The data of a shipped YAML file (by name: ``directory/<name>.yaml``) or of one by path;
    ``ValueError`` naming the ``kind`` of data (``suite``, ``split``) where the name is unknown,
    the file missing or not YAML."""
    import yaml

    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        if str(name_or_path) not in available:
            raise ValueError(f"unknown {kind} {str(name_or_path)!r}; shipped {kind}s: "
                             f"{', '.join(available)} (or give the path of a .yaml {kind} file)")
        path = Path(directory) / f"{name_or_path}.yaml"
    if not path.is_file():
        raise ValueError(f"{kind} file {str(path)!r} does not exist")
    try:
        return yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ValueError(f"{kind} file {str(path)!r} is not valid YAML: {' '.join(str(exc).split())}"
                         ) from None
