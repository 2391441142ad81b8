"""Progress of long runs on stderr: a rich progress bar on a terminal (once the run has taken a
second), and plain lines elsewhere (logs, CI, pipes): one when the run starts and one at each tenth
of it. ``--quiet`` turns both off."""

from __future__ import annotations

import sys
import time

#: Runs shorter than this (s) never show a bar.
SHOW_AFTER_SECONDS = 1.0


class TerminalProgress:
    """Callable ``(done, planned)``, called once with ``done = 0`` when stepping starts."""

    def __init__(self, label: str, enabled: bool = True, stream=None, unit: str = "steps") -> None:
        self.unit = unit
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.interactive = enabled and self.stream.isatty()
        self.label = label
        self.started = time.perf_counter()
        self._progress = None
        self._task = None
        self._tenths = -1

    def __call__(self, done: int, planned: int) -> None:
        if not self.enabled:
            return
        if not self.interactive:
            self._line(done, planned)
            return
        if self._progress is None:
            if time.perf_counter() - self.started < SHOW_AFTER_SECONDS:
                return
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

            self._progress = Progress(
                TextColumn("{task.description}"),
                BarColumn(),
                MofNCompleteColumn(),
                TextColumn(self.unit),
                TimeRemainingColumn(),
                console=Console(stderr=True),
                transient=True,
            )
            self._progress.start()
            self._task = self._progress.add_task(self.label, total=planned)
        self._progress.update(self._task, completed=done)

    def _line(self, done: int, planned: int) -> None:
        tenths = 10 * done // max(planned, 1)
        if tenths <= self._tenths:
            return
        self._tenths = tenths
        if done == 0:
            text = f"{self.label}: started, {planned} {self.unit}"
        else:
            text = f"{self.label}: {10 * tenths} % ({done} of {planned} {self.unit})"
        print(text, file=self.stream, flush=True)

    def close(self) -> None:
        if self._progress is not None:
            self._progress.stop()

    def __enter__(self) -> TerminalProgress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
