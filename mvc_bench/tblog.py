"""TensorBoard scalars beside the CSV and JSON the commands write (``pip install .[tensorboard]``).

`mvc train` and `mvc transfer` log every episode's return and every evaluation to
``<out>/tensorboard/``; `mvc bench` logs each phase's evaluations to
``<run>/<phase>/tensorboard/``. ``tensorboard --logdir <out>`` shows them. Without the
``tensorboard`` package nothing is written and nothing fails.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any


def tensorboard_available() -> bool:
    """Whether the ``tensorboard`` package (which torch's writer needs) is installed."""
    try:
        import tensorboard  # noqa: F401
    except ImportError:
        return False
    return True


class ScalarLog:
    """Scalars written to one TensorBoard log directory; a no-op without tensorboard."""

    def __init__(self, logdir: Path | None, fresh: bool = False):
        """With ``fresh``, what an earlier, unfinished attempt left in ``logdir`` goes first;
        with ``logdir`` None, nothing is written."""
        self.logdir = None if logdir is None else Path(logdir)
        self._writer: Any = None
        if self.logdir is None or not tensorboard_available():
            return
        if fresh and self.logdir.is_dir():
            shutil.rmtree(self.logdir)
        from torch.utils.tensorboard import SummaryWriter

        self._writer = SummaryWriter(str(self.logdir))

    @property
    def active(self) -> bool:
        """Whether scalars are being written."""
        return self._writer is not None

    def add(self, tag: str, value: float, step: int) -> None:
        """One scalar ``tag`` at env step ``step``."""
        if self._writer is not None:
            self._writer.add_scalar(tag, float(value), int(step))

    def close(self) -> None:
        """Flush and close the event file."""
        if self._writer is not None:
            self._writer.close()
            self._writer = None

    def __enter__(self) -> ScalarLog:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def log_metrics(log: ScalarLog, rows: list[dict[str, Any]]) -> None:
    """The rows of an MVC run's metrics (episodes and evaluations) as scalars, tagged by phase:
    ``train/episode_return``, ``train/eval_mean_return``, ``transfer/...``."""
    for row in rows:
        if row["kind"] == "episode":
            log.add(f"{row['phase']}/episode_return", row["return"], row["step"])
        elif row["kind"] == "eval":
            log.add(f"{row['phase']}/eval_mean_return", row["eval_mean"], row["step"])
