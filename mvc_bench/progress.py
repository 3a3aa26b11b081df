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


def _rate_text(rate: float | None, unit: str = "steps") -> str:
    if rate is None:
        return f"- {unit}/s"
    if rate >= 10:
        return f"{rate:,.0f} {unit}/s"
    return f"{rate:.1f} {unit}/s" if rate >= 0.1 else f"{60 * rate:.1f} {unit}/min"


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
    unit: str = "steps"

    def rate(self) -> float | None:
        elapsed = time.perf_counter() - self.started
        steps = self.done - self.start_done
        return steps / elapsed if steps > 0 and elapsed > 0 else None

    def eta(self) -> float | None:
        rate = self.rate()
        return None if rate is None else max(self.total - self.done, 0) / rate


class LiveProgress:
    """A rich ``Live`` display of tasks: a label line (what runs, and a note such as the last
    return), then ``[bar] done/total  rate  ETA``; the bar takes what width is left.

    Where the console is not a terminal (output piped to a file or a log), a plain line per task
    ``label: done/total, rate, ETA, note`` is printed every ``line_every`` seconds and at the end
    instead, so that a log shows the run going on."""

    line_every = 30.0
    """Seconds between the plain lines where the console is not a terminal."""

    def __init__(self, console: Any, transient: bool = False, line_every: float | None = None):
        from rich.live import Live

        self.console = console
        self.tasks: dict[int, _Task] = {}
        self._next = 0
        self._lines = not console.is_terminal
        if line_every is not None:
            self.line_every = line_every
        self._last_line = time.perf_counter()
        self._live = None if self._lines else Live(
            console=console, transient=transient, refresh_per_second=4, get_renderable=self._render)

    def __enter__(self) -> LiveProgress:
        if self._live is not None:
            self._live.__enter__()
        return self

    def __exit__(self, *exc: Any) -> None:
        if self._live is not None:
            self._live.__exit__(*exc)
        else:
            self._print_lines()

    def _print_lines(self) -> None:
        for item in self.tasks.values():  # the live view's two lines, without the bar
            self.console.print(item.label + (f"  {item.note}" if item.note else ""), highlight=False)
            self.console.print(f"  {item.done}/{item.total} {_rate_text(item.rate(), item.unit)} "
                               f"{_eta_text(item.eta())}", highlight=False)
        self._last_line = time.perf_counter()

    def add(self, label: str, total: int, done: int = 0, note: str = "", unit: str = "steps") -> int:
        """Show a new task, counted in ``unit``; return its id."""
        self._next += 1
        self.tasks[self._next] = _Task(label, total, done, done, note=note, unit=unit)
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
        if self._lines and time.perf_counter() - self._last_line >= self.line_every:
            self._print_lines()

    def remove(self, task: int) -> None:
        """Stop showing a task (in plain lines: its last line first)."""
        item = self.tasks.pop(task, None)
        if item is not None and self._lines:
            self.tasks[task] = item
            self._print_lines()
            del self.tasks[task]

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
                         f"{item.done}/{item.total}", _rate_text(item.rate(), item.unit),
                         _eta_text(item.eta()))
            parts.append(grid)
        return Group(*parts)


class BenchProgress:
    """What `mvc bench` shows as the bench runs: one task for the whole bench, one for the phase
    that runs, each moved on by the protocol's events (``phase_event``) and by each finished run
    (``run_done``, which returns its line). ``per_phase=False`` (Ray: no events from the workers)
    moves the whole bench on by each run's steps instead."""

    def __init__(self, live: LiveProgress, label: str, total: int, per_phase: bool = True):
        self.live, self.per_phase = live, per_phase
        self.overall = live.add(label, total=total)
        self.current: int | None = None
        self.finished = 0  # steps of the phases done, this call or before

    def phase_event(self, event: Any) -> None:
        """One of the protocol's progress events (``mvc_bench.protocol``)."""
        live = self.live
        if event.status in ("finished", "reused"):
            if self.current is not None:
                live.remove(self.current)
                self.current = None
            self.finished += event.total
            if event.status == "reused":
                live.update(self.overall, skip=event.total)
            else:
                live.update(self.overall, done=self.finished)
            return
        if self.current is None:
            label = (f"{event.env_id} · {event.agent} · seed {event.seed} · {event.phase} "
                     f"({event.phase_index + 1}/{event.phases})")
            self.current = live.add(label, total=max(event.total, 1), done=event.done)
        live.update(self.current, done=event.done, note=event.status)
        live.update(self.overall, done=self.finished + event.done)

    def run_done(self, outcome: Any) -> str:
        """A run finished: its line (final scores, what was computed)."""
        rec = outcome.record
        order = ["source", *sorted(set(rec["phases"]) - {"source"})]
        scores = ", ".join(f"{p} {rec['phases'][p]['final_return']:.1f}" for p in order)
        if not self.per_phase:
            self.finished += sum(m["steps"] for m in rec["phases"].values())
            self.live.update(self.overall, done=self.finished)
        return (f"done: {rec['env_id']} · {rec['agent']['spec']} · seed {rec['seed']}: "
                f"final {scores} (computed: {', '.join(outcome.computed) or 'nothing'})")
