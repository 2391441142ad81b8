"""What every command shares: the app, exit codes, options, scenario and output-path handling, errors."""

from __future__ import annotations

import json
import signal
import sys
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Optional

import typer

from ..errors import CatenaryError, ModelError, ScenarioError
from ..outputs import OutputPathError, check_output_path
from ..scenario import Scenario

app = typer.Typer(add_completion=False, no_args_is_help=True, help="Real-time finite-element railway catenary model.")


def _print_version(value: bool) -> None:
    if value:
        from .. import __version__

        typer.echo(f"catenary-rt {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool, typer.Option("--version", callback=_print_version, is_eager=True, metavar="", help="Print the version and exit.")
    ] = False,
) -> None:
    """Real-time finite-element railway catenary model."""
    import warnings

    def one_line(message, category, filename, lineno, file=None, line=None):
        # A warning about the user's scenario is a remark to the user, not a source location.
        typer.echo(f"warning: {message}", err=True)

    warnings.showwarning = one_line

EXIT_DIVERGED = 1
EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130
EXIT_TERMINATED = 143

ForceOption = Annotated[bool, typer.Option("--force", metavar="", help="Replace existing output files (never a directory, link, device or the input).")]

SetOption = Annotated[
    Optional[list[str]],
    typer.Option(
        "--set", help="Override a scenario value: --set integrator.duration=2.0; an empty value removes the key (repeatable)."
    ),
]


def _fail(message: str, code: int) -> None:
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


def _parse_overrides(items: list[str] | None) -> dict[str, str]:
    overrides = {}
    for item in items or []:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            _fail(f"--set {item!r}: expected KEY=VALUE, like integrator.duration=2.0", EXIT_BAD_INPUT)
        overrides[key.strip()] = value.strip()
    return overrides


def _scenario(name_or_path: str, overrides: list[str] | None) -> Scenario:
    try:
        scenario = Scenario.resolve(name_or_path)
        return scenario.with_toml_overrides(_parse_overrides(overrides)) if overrides else scenario
    except OSError as err:
        _fail(f"cannot read {name_or_path}: {err.strerror}", EXIT_BAD_INPUT)
    except ScenarioError as err:
        _fail(str(err), EXIT_BAD_INPUT)


def _output(path: Path | None, force: bool, inputs: tuple[str, ...] = (), option: str = "-o") -> Path | None:
    """An output path checked before the run (outputs.py's rule), or exit 2 saying why."""
    if path is None:
        return None
    try:
        return check_output_path(path, force=force, inputs=[p for p in inputs if Path(p).is_file()], option=option)
    except OutputPathError as err:
        _fail(str(err), EXIT_BAD_INPUT)


def _plot_path(path: Path | None, force: bool, inputs: tuple[str, ...] = ()) -> Path | None:
    """``--plot``'s path checked like an output, and its suffix one that matplotlib writes, before
    the run (an unknown suffix failed after a whole run, with a traceback)."""
    path = _output(path, force, inputs, option="--plot")
    if path is None:
        return None
    from matplotlib.backend_bases import FigureCanvasBase

    formats = FigureCanvasBase.get_supported_filetypes()
    suffix = path.suffix.lower().lstrip(".")
    if suffix not in formats:
        _fail(f"--plot {path}: the suffix {path.suffix or '(none)'!r} is not a figure format: allowed "
              + ", ".join(f".{f}" for f in sorted(formats)), EXIT_BAD_INPUT)
    return path


def _write_plot(draw, path: Path) -> str | None:
    """Draws into ``path``; returns why it failed (the run's results and ``--json`` are kept)."""
    try:
        draw(path)
    except (OSError, ValueError, RuntimeError) as err:
        return f"the plot {path} could not be written: {err}"
    return None


@contextmanager
def _terminate_like_interrupt():
    """While the block runs, SIGTERM stops it as Ctrl-C does (a KeyboardInterrupt where the run
    is, so results are kept); yields a list that holds "SIGTERM" once one arrived."""
    received: list[str] = []

    def interrupt(signum, frame):
        received.append("SIGTERM")
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, interrupt)
    try:
        yield received
    finally:
        signal.signal(signal.SIGTERM, previous)



@contextmanager
def _exit_codes():
    """Bad input exits with 2, a numerical failure with 1; never a traceback."""
    try:
        yield
    except (ModelError, ScenarioError) as err:
        _fail(str(err), EXIT_BAD_INPUT)
    except CatenaryError as err:
        _fail(str(err), EXIT_DIVERGED)
    except MemoryError as err:
        _fail(f"not enough memory: {err}", EXIT_BAD_INPUT)


def _print_json(obj: dict) -> None:
    """The one JSON object of ``--json``: the whole of stdout."""
    sys.stdout.write(json.dumps(obj) + "\n")


