"""`sweep`: a parameter study on Dask into a Zarr store (docs/sweeps.md)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .common import EXIT_BAD_INPUT, EXIT_DIVERGED, EXIT_INTERRUPTED, SetOption, _fail, _print_json, _scenario, app


@app.command()
def sweep(
    scenario: Annotated[str, typer.Argument(help="Base scenario: a file or a built-in name.")],
    vary: Annotated[
        list[str],
        typer.Option("--vary", metavar="KEY=SPEC",
                     help="A key and its values: START:STOP:COUNT (evenly, ends included) or a,b,c; with --samples, "
                          "LOW:HIGH (uniform) or a,b,c (drawn among). Repeat for more keys: a grid of every combination."),
    ],
    output: Annotated[Path, typer.Option("-o", "--output", help="The Zarr store (study.zarr); an existing one of the same "
                                                                  "study is resumed.")],
    samples: Annotated[int | None, typer.Option("--samples", help="Random points instead of a grid.")] = None,
    seed: Annotated[int, typer.Option("--seed", help="Seed of the random points.")] = 0,
    scheduler: Annotated[str | None, typer.Option("--scheduler", metavar="ADDRESS",
                                                  help="A running Dask scheduler (tcp://HOST:PORT); default: a local "
                                                       "cluster of worker processes.")] = None,
    workers: Annotated[int | None, typer.Option("--workers", help="Local worker processes (default: one per core).")] = None,
    series: Annotated[list[str] | None, typer.Option("--series", metavar="SIGNAL",
                                                     help="Also store this signal's time series per point.")] = None,
    set_: SetOption = None,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", metavar="", help="No progress.")] = False,
    as_json: Annotated[bool, typer.Option("--json", metavar="", help="Print a JSON summary on stdout.")] = False,
) -> None:
    """Run a parameter study: one simulation per point on Dask workers, results in a Zarr store."""
    from ..outputs import OutputPathError, check_store_path
    from ..sweep import StoreMismatchError, grid, run_plan
    from ..sweep import samples as random_samples
    from ..sweep.plan import parse_specs

    base = _scenario(scenario, set_)
    try:
        output = check_store_path(output)  # before the plan and the cluster
        specs = parse_specs(vary, sampled=samples is not None)
        plan = random_samples(specs, samples, seed) if samples is not None else grid(specs)
    except (ValueError, OutputPathError) as err:
        _fail(str(err), EXIT_BAD_INPUT)
    try:
        summary = run_plan(base, plan, output, series=tuple(series or ()), scheduler=scheduler, workers=workers,
                           progress=False if quiet else "lines")
    except (StoreMismatchError, ValueError) as err:  # ScenarioError is a ValueError
        _fail(str(err), EXIT_BAD_INPUT)
    except ConnectionError as err:
        _fail(str(err), EXIT_BAD_INPUT)
    except KeyboardInterrupt:
        _fail(f"interrupted: the points finished so far are in {output}; run the same command to resume", EXIT_INTERRUPTED)
    if as_json:
        _print_json(dict(summary))
    else:
        typer.echo(f"{output}: {summary['complete']} of {summary['points']} points complete, {summary['failed']} failed "
                   f"({summary['computed']} computed now, {summary['skipped']} stored before)")
    if summary["failed"]:
        raise typer.Exit(EXIT_DIVERGED)
