"""The Ray backend: each (env, agent, seed) run is one Ray task.

A task runs in a scratch directory on its worker and returns the run's files; the driver writes
them into the same layout the local backend uses. So a cluster needs no shared filesystem, and
the two backends give the same files for the same seeds. Ray is an optional extra
(``pip install .[ray]``); nothing else in the package imports it.

It does not import the protocol either (``protocol.run_bench`` imports it, so that would be an
import circle): ``run_bench`` hands it ``protocol.execute_run``, the function a task runs, and
the runs it gets are ``protocol.RunSpec`` objects, of which it reads only ``task.env_id``,
``agent.slug`` and ``seed``.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from mvc_bench import store

Execute = Callable[..., Any]
"""``protocol.execute_run``: ``(run, directory, backend=...) -> RunOutcome``."""


def _import_ray() -> Any:
    try:
        import ray
    except ImportError as exc:
        raise RuntimeError("the Ray backend needs ray: pip install 'mvc-transfer[ray]'") from exc
    return ray


def _run_in_scratch(execute: Execute, run: Any, files: dict[str, bytes]) -> tuple[dict[str, bytes], Any]:
    """Execute one run in a scratch copy of its directory; return the directory's files."""
    with tempfile.TemporaryDirectory(prefix="mvc-bench-") as scratch:
        directory = Path(scratch) / "run"
        store.unpack_dir(directory, files, keep_finished=False)
        outcome = execute(run, directory, backend="ray")
        return store.pack_dir(directory), outcome


def init_ray(address: str | None = None) -> Any:
    """The `ray` module, initialised: joined to ``address``, or already running, or a local
    instance with this machine's cores whose workers run at the driver's priority."""
    ray = _import_ray()
    if not ray.is_initialized():
        if address is None:
            # Ray's raylet starts workers at niceness 15 unless told otherwise; on a machine
            # shared with anything else, a bench's runs then get a fraction of their cores.
            os.environ.setdefault("RAY_worker_niceness", "0")
            ray.init(num_cpus=os.cpu_count(), include_dashboard=False, log_to_driver=False)
        else:
            ray.init(address=address, log_to_driver=False)
    return ray


def run_with_ray(runs: list[Any], out: Path, execute: Execute, address: str | None = None,
                 on_run_done: Callable[[Any], None] | None = None) -> list[Any]:
    """Run every run (a ``protocol.RunSpec``) as a Ray task, ``execute(run, directory,
    backend="ray")`` on a worker, and write results as each finishes (so a stop keeps them);
    returns the ``RunOutcome`` of each run, in order.

    Joins the cluster at ``address`` (``auto`` or ``HOST:PORT``), or an already initialised Ray,
    or starts a local one with this machine's cores.
    """
    ray = init_ray(address)
    remote = ray.remote(num_cpus=1, max_retries=0)(_run_in_scratch)
    pending: dict[Any, int] = {}
    for index, run in enumerate(runs):
        # Imported source checkpoints are already in the run directory: they travel with it.
        files = store.pack_dir(store.run_dir(out, run.task.env_id, run.agent.slug, run.seed))
        pending[remote.remote(execute, run, files)] = index
    outcomes: list[Any] = [None] * len(runs)
    while pending:
        done, _ = ray.wait(list(pending), num_returns=1)
        index = pending.pop(done[0])
        files, outcome = ray.get(done[0])
        run = runs[index]
        store.unpack_dir(store.run_dir(out, run.task.env_id, run.agent.slug, run.seed), files)
        outcomes[index] = outcome
        if on_run_done is not None:
            on_run_done(outcome)
    return outcomes


def map_with_ray(function: Callable[..., Any], calls: list[tuple[Any, ...]],
                 address: str | None = None) -> Any:
    """Run ``function(*args)`` for every ``args`` of ``calls`` as a Ray task; yield ``(index,
    result)`` as each finishes (a sweep's chunks of contexts)."""
    ray = init_ray(address)
    remote = ray.remote(num_cpus=1, max_retries=0)(function)
    pending = {remote.remote(*args): index for index, args in enumerate(calls)}
    while pending:
        done, _ = ray.wait(list(pending), num_returns=1)
        index = pending.pop(done[0])
        yield index, ray.get(done[0])
