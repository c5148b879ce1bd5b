"""Rich progress bars of the long commands (loaded only by the commands that draw one)."""

from __future__ import annotations

from typing import Any

from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    ProgressColumn,
    Task,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)
from rich.progress import Progress as RichProgress
from rich.text import Text

from .options import console

__all__ = ["SweepBar"]


class _RateColumn(ProgressColumn):
    """Points per second."""

    def render(self, task: Task) -> Text:
        speed = task.finished_speed or task.speed
        return Text("-- pt/s" if speed is None else f"{speed:,.1f} pt/s")


class SweepBar:
    """Rich progress bar implementing :class:`neurogel.sweep.engine.Progress`."""

    def __init__(self, enabled: bool) -> None:
        self._progress = RichProgress(
            TextColumn("sweep"), BarColumn(), MofNCompleteColumn(), _RateColumn(),
            TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn(),
            console=console(), disable=not enabled, transient=False)
        self._task: Any = None
        self._enabled = enabled

    def __enter__(self) -> SweepBar:
        self._progress.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._progress.stop()

    def start(self, total: int, done: int) -> None:
        self._task = self._progress.add_task("sweep", total=total - done)
        if done and self._enabled:
            console().print(f"resuming: {done} of {total} points already in the store")

    def advance(self, points: int) -> None:
        self._progress.advance(self._task, points)
