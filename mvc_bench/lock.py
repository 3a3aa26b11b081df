"""One writer per output directory: the lock `mvc train`, `transfer` and `bench` take on ``--out``.

``with DirectoryLock(out, "mvc train ..."):`` holds an exclusive ``flock`` on ``out/.lock``,
which the kernel releases when the process ends, however it ends (``kill -9`` included). The
file also names its holder (pid, host, command, start time), so that a second process is told
who writes there, and a file left by a process that is gone is taken over, with a message.
"""

from __future__ import annotations

import fcntl
import json
import os
import socket
import time
from pathlib import Path
from typing import Any

LOCK_NAME = ".lock"


class LockedError(RuntimeError):
    """Another live process holds the directory's lock; the message names it."""


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # someone else's process: alive
        return True
    return True


class DirectoryLock:
    """An exclusive lock on a directory (created if missing), for the duration of a ``with``."""

    def __init__(self, directory: str | Path, command: str) -> None:
        self.directory, self.command = Path(directory), command
        self.path = self.directory / LOCK_NAME
        self.taken_over: dict[str, Any] | None = None
        """The record a process that is gone left behind, where this lock took it over."""
        self._fd: int | None = None

    def __enter__(self) -> DirectoryLock:
        self._created = not self.directory.exists()
        self.directory.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = self._read(fd)
            os.close(fd)
            raise LockedError(f"{self.directory} is being written by {describe(holder)}; wait for "
                              "it to finish, or give another --out") from None
        previous = self._read(fd)
        if previous and previous.get("host") == socket.gethostname() and not _alive(int(previous["pid"])):
            self.taken_over = previous
        record = {"pid": os.getpid(), "host": socket.gethostname(), "command": self.command,
                  "since": time.strftime("%Y-%m-%d %H:%M:%S")}
        os.ftruncate(fd, 0)
        os.pwrite(fd, json.dumps(record).encode(), 0)
        os.fsync(fd)
        self._fd = fd
        return self

    @staticmethod
    def _read(fd: int) -> dict[str, Any]:
        try:
            data = json.loads(os.pread(fd, 4096, 0).decode() or "{}")
        except (ValueError, UnicodeDecodeError):
            return {}
        return data if isinstance(data, dict) and "pid" in data else {}

    def __exit__(self, *exc: object) -> None:
        if self._fd is not None:
            os.ftruncate(self._fd, 0)  # a file left empty names nobody
            if self._created and [p.name for p in self.directory.iterdir()] == [LOCK_NAME]:
                # Nothing was written: leave no directory behind (a failed command made it).
                self.path.unlink()
                self.directory.rmdir()
            fcntl.flock(self._fd, fcntl.LOCK_UN)
            os.close(self._fd)
            self._fd = None


def describe(holder: dict[str, Any]) -> str:
    """A lock record in words: ``process 123 on host (`mvc train ...`, since ...)``."""
    if not holder:
        return "another process"
    return (f"process {holder['pid']} on {holder.get('host', '?')} (`{holder.get('command', '?')}`, "
            f"since {holder.get('since', '?')})")
