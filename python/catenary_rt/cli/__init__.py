"""Command line: ``catenary-rt scenarios | show | simulate | validate en50318 | bench | serve | rig |
export-fmu | sweep | elasticity``.

Exit codes: 0 success, 1 numerical blow-up or a failed run (partial results saved), 2 bad input
(including output paths checked before the run and runs too large for the memory), 130 interrupted
by SIGINT and 143 by SIGTERM (partial results saved). ``--json`` prints one JSON object on stdout
and nothing else there.
"""

from __future__ import annotations

# Each module registers its commands on the app; imported in the order --help lists them.
from . import scenario_commands  # noqa: F401, I001
from . import run_commands  # noqa: F401
from . import hil_commands  # noqa: F401
from . import validate_commands  # noqa: F401
from . import fmu_commands  # noqa: F401
from . import sweep_commands  # noqa: F401
from . import line_commands  # noqa: F401
from .common import app


def main() -> None:
    """The ``catenary-rt`` command: a usage error (an unknown option, a value of the wrong type or
    out of an option's range) is one ``error:`` line and exit 2, like every other bad input."""
    import sys

    import typer

    try:
        code = app(standalone_mode=False)
    except typer.Abort:  # Ctrl-C at a prompt or before a command's own handling
        print("error: interrupted", file=sys.stderr)
        sys.exit(130)
    except typer.exceptions.TyperException as err:  # click's usage and other errors, typer's copy
        message = " ".join(err.format_message().split())
        context = getattr(err, "ctx", None)  # a usage error's command: point at its help
        if context is not None:
            message += f" (see `{' '.join(['catenary-rt', *context.command_path.split()[1:]])} --help`)"
        if err.format_message().strip():  # none when no arguments were given: the help was printed
            print(f"error: {message}", file=sys.stderr)
        sys.exit(err.exit_code)
    sys.exit(code if isinstance(code, int) else 0)
