"""Progress of long runs: a rich progress bar on a terminal's stderr and a line updated in place
in a Jupyter notebook, each once the run has taken a second (a shorter run is over before a bar
would be read); plain lines elsewhere for the command line (logs, CI, pipes): one when the run
starts and one at each tenth of it. ``--quiet`` turns them off; ``simulate(progress=False)`` too."""

from __future__ import annotations

import sys
import time
from collections.abc import Callable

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

    def relabel(self, label: str) -> None:
        """A new label, shown from the next update on."""
        self.label = label
        if self._progress is not None:
            self._progress.update(self._task, description=label)

    def close(self) -> None:
        if self._progress is not None:
            self._progress.stop()

    def __enter__(self) -> TerminalProgress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def in_notebook() -> bool:
    """True inside a Jupyter kernel (IPython's ZMQ shell), where stderr is not a terminal."""
    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None and hasattr(ipython, "get_ipython") else None
    return shell is not None and type(shell).__name__ == "ZMQInteractiveShell"


class NotebookProgress:
    """Callable ``(done, planned)`` that shows one line in the notebook's output, updated in place
    (IPython's display handles: no widget library needed)."""

    def __init__(self, label: str, unit: str = "steps", display: Callable | None = None) -> None:
        if display is None:
            from IPython.display import display
        self._display = display
        self.label, self.unit = label, unit
        self.started = time.perf_counter()
        self._handle = None
        self._percent = -1

    def __call__(self, done: int, planned: int) -> None:
        if self._handle is None and time.perf_counter() - self.started < SHOW_AFTER_SECONDS:
            return
        percent = 100 * done // max(planned, 1)
        if percent == self._percent:
            return
        self._percent = percent
        elapsed = time.perf_counter() - self.started
        left = elapsed * (planned - done) / done if done else float("nan")
        bar = "#" * (percent // 5) + "." * (20 - percent // 5)
        text = f"{self.label}: [{bar}] {percent} % ({done} of {planned} {self.unit}), {left:.0f} s left"
        if self._handle is None:
            self._handle = self._display(_Text(text), display_id=True)
        else:
            self._handle.update(_Text(text))

    def relabel(self, label: str) -> None:
        """A new label, shown from the next update on."""
        self.label = label

    def close(self) -> None:
        pass


class _Text:
    """Plain text for IPython's display (its repr is what the notebook shows)."""

    def __init__(self, text: str) -> None:
        self.text = text

    def __repr__(self) -> str:
        return self.text


def automatic(label: str) -> TerminalProgress | NotebookProgress | None:
    """The progress display a Python caller sees by default: in a notebook, on a terminal, or none
    (a script whose stderr goes to a file or a pipe stays quiet)."""
    if in_notebook():
        return NotebookProgress(label)
    if sys.stderr is not None and sys.stderr.isatty():
        return TerminalProgress(label)
    return None


class PointsProgress:
    """Progress of a study: ``(done, total, failed)``, shown by a step-style display whose label
    carries the failed count (points done, failed, and the display's time left)."""

    def __init__(self, label: str, display: TerminalProgress | NotebookProgress) -> None:
        self.label, self.display = label, display
        self._failed = 0

    def __call__(self, done: int, total: int, failed: int) -> None:
        if failed != self._failed:
            self._failed = failed
            self.display.relabel(f"{self.label} ({failed} failed)")
        self.display(done, total)

    def close(self) -> None:
        self.display.close()


def points_progress(label: str, enabled: bool | None = None) -> PointsProgress | None:
    """A study's progress: in a notebook, on a terminal, or (``enabled=True``, the command line)
    plain lines on stderr when it is not a terminal; None when nothing is to be shown."""
    if enabled is False:
        return None
    if in_notebook():
        return PointsProgress(label, NotebookProgress(label, unit="points"))
    if enabled or (sys.stderr is not None and sys.stderr.isatty()):
        return PointsProgress(label, TerminalProgress(label, unit="points"))
    return None
