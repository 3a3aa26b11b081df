"""Live progress for the commands: one label line and one bar line per task, so that at 80
columns the step count, the rate and the ETA are never cut.

    with LiveProgress(console) as live:
        task = live.add("train PendulumXi-v0", total=6000, done=0)
        live.update(task, done=100, note="return last -512.3 mean -640.1")
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any


def _rate_text(rate: float | None) -> str:
    return "- steps/s" if rate is None else f"{rate:,.0f} steps/s" if rate >= 10 else (
        f"{rate:.1f} steps/s")


def _eta_text(seconds: float | None) -> str:
    if seconds is None:
        return "ETA -:--:--"
    seconds = int(round(seconds))
    return f"ETA {seconds // 3600}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"


@dataclass
class _Task:
    label: str
    total: int
    done: int
    start_done: int
    started: float = field(default_factory=time.perf_counter)
    note: str = ""

    def rate(self) -> float | None:
        elapsed = time.perf_counter() - self.started
        steps = self.done - self.start_done
        return steps / elapsed if steps > 0 and elapsed > 0 else None

    def eta(self) -> float | None:
        rate = self.rate()
        return None if rate is None else max(self.total - self.done, 0) / rate


class LiveProgress:
    """A rich ``Live`` display of tasks: a label line (what runs, and a note such as the last
    return), then ``[bar] done/total  rate  ETA``; the bar takes what width is left."""

    def __init__(self, console: Any, transient: bool = False):
        from rich.live import Live

        self.console = console
        self.tasks: dict[int, _Task] = {}
        self._next = 0
        self._live = Live(console=console, transient=transient, refresh_per_second=4,
                          get_renderable=self._render)

    def __enter__(self) -> LiveProgress:
        self._live.__enter__()
        return self

    def __exit__(self, *exc: Any) -> None:
        self._live.__exit__(*exc)
        if not self.console.is_terminal:  # rich leaves the last render without its line end
            self.console.line()

    def add(self, label: str, total: int, done: int = 0, note: str = "") -> int:
        """Show a new task; return its id."""
        self._next += 1
        self.tasks[self._next] = _Task(label, total, done, done, note=note)
        return self._next

    def update(self, task: int, done: int | None = None, note: str | None = None,
               label: str | None = None, skip: int = 0) -> None:
        """Move a task on; ``skip`` steps count as done without counting toward the rate (work
        found finished)."""
        item = self.tasks[task]
        item.done += skip
        item.start_done += skip
        if done is not None:
            item.done = done
        if note is not None:
            item.note = note
        if label is not None:
            item.label = label

    def remove(self, task: int) -> None:
        """Stop showing a task."""
        self.tasks.pop(task, None)

    def _render(self) -> Any:
        from rich.console import Group
        from rich.progress_bar import ProgressBar
        from rich.table import Table
        from rich.text import Text

        parts = []
        for item in self.tasks.values():
            label = Text(item.label, style="bold", overflow="fold")
            if item.note:
                label.append(f"  {item.note}", style="default")
            parts.append(label)
            grid = Table.grid(padding=(0, 1), expand=True)
            grid.add_column(ratio=1)
            for _ in range(3):
                grid.add_column(no_wrap=True, justify="right")
            grid.add_row(ProgressBar(total=max(item.total, 1), completed=item.done),
                         f"{item.done}/{item.total}", _rate_text(item.rate()), _eta_text(item.eta()))
            parts.append(grid)
        return Group(*parts)
