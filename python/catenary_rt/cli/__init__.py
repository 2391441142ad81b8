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
    app()
