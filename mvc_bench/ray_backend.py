"""The Ray backend: each (env, agent, seed) run is one Ray task.

A task runs in a scratch directory on its worker and returns the run's files; the driver writes
them into the same layout the local backend uses. So a cluster needs no shared filesystem, and
the two backends give the same files for the same seeds. Ray is an optional extra
(``pip install .[ray]``); nothing else in the package imports it.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from mvc_bench import store
from mvc_bench.protocol import RunOutcome, RunSpec, execute_run


def _import_ray() -> Any:
    try:
        import ray
    except ImportError as exc:
        raise RuntimeError("the Ray backend needs ray: pip install 'mvc-transfer[ray]'") from exc
    return ray


def _run_in_scratch(run: RunSpec, files: dict[str, bytes]) -> tuple[dict[str, bytes], RunOutcome]:
    """Execute one run in a scratch copy of its directory; return the directory's files."""
    with tempfile.TemporaryDirectory(prefix="mvc-bench-") as scratch:
        directory = Path(scratch) / "run"
        store.unpack_dir(directory, files, keep_finished=False)
        outcome = execute_run(run, directory, backend="ray")
        return store.pack_dir(directory), outcome


def run_with_ray(runs: list[RunSpec], out: Path, address: str | None = None,
                 on_run_done: Callable[[RunOutcome], None] | None = None) -> list[RunOutcome]:
    """Run every run as a Ray task and write results as each finishes (so a stop keeps them).

    Joins the cluster at ``address`` (``auto`` or ``HOST:PORT``), or an already initialised Ray,
    or starts a local one with this machine's cores.
    """
    ray = _import_ray()
    if not ray.is_initialized():
        if address is None:
            ray.init(num_cpus=os.cpu_count(), include_dashboard=False, log_to_driver=False)
        else:
            ray.init(address=address, log_to_driver=False)
    remote = ray.remote(num_cpus=1, max_retries=0)(_run_in_scratch)
    pending: dict[Any, int] = {}
    for index, run in enumerate(runs):
        # Imported source checkpoints are already in the run directory: they travel with it.
        files = store.pack_dir(store.run_dir(out, run.task.env_id, run.agent.slug, run.seed))
        pending[remote.remote(run, files)] = index
    outcomes: list[RunOutcome | None] = [None] * len(runs)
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
