"""`export-fmu`: the real-time model as a co-simulation FMU (docs/fmu.md)."""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import Annotated

import typer

from .common import EXIT_BAD_INPUT, SetOption, _fail, _print_json, _scenario, app


class FmiVersion(str, Enum):
    fmi3 = "3"
    fmi2 = "2"


class Inputs(str, Enum):
    force = "force"
    head_motion = "head-motion"


@app.command("export-fmu")
def export_fmu(
    scenario: Annotated[str, typer.Argument(help="Scenario file or built-in name.")],
    output: Annotated[Path, typer.Option("-o", "--output", help="The FMU file to write (line.fmu).")],
    fmi: Annotated[FmiVersion, typer.Option("--fmi", help="FMI version.")] = FmiVersion.fmi3,
    inputs: Annotated[
        Inputs,
        typer.Option(
            "--inputs",
            help="force: the pantograph's contact force is the input; head-motion: its head displacement and "
            "velocity, the model computing the contact force with the scenario's contact stiffness.",
        ),
    ] = Inputs.force,
    set_: SetOption = None,
    force: Annotated[bool, typer.Option("--force", help="Replace an existing output file.")] = False,
    as_json: Annotated[bool, typer.Option("--json", metavar="", help="Print JSON.")] = False,
) -> None:
    """Write a co-simulation FMU (Linux x86-64) of the scenario."""
    from ..fmu import export_fmu as export

    resolved = _scenario(scenario, set_)
    try:
        path = export(resolved, output, fmi=int(fmi.value), inputs=inputs.value.replace("-", "_"), overwrite=force)
    except (ValueError, FileExistsError) as err:
        _fail(str(err), EXIT_BAD_INPUT)
    except (FileNotFoundError, OSError) as err:
        _fail(str(err), 1)
    summary = {"fmu": str(path), "fmi": int(fmi.value), "inputs": inputs.value, "scenario": resolved.name,
               "time_step": resolved.time_step}
    if as_json:
        _print_json(summary)
    else:
        typer.echo(f"wrote {path}: FMI {fmi.value}.0 co-simulation, {inputs.value} inputs, "
                   f"internal step {resolved.time_step} s")
