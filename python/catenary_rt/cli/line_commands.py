"""`elasticity`: the contact wire's static elasticity along the span (docs/lines.md)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import numpy as np
import typer

from .common import (
    EXIT_BAD_INPUT, EXIT_DIVERGED, ForceOption, SetOption, _exit_codes, _fail, _output, _plot_path, _print_json, _scenario,
    _write_plot, app,
)


def _write_csv(profile, path: Path) -> None:
    from ..outputs import replaced_when_complete

    table = np.column_stack([profile.positions, 1e3 * profile.elasticity, 1e3 * profile.uplift, profile.slack_droppers])
    with replaced_when_complete(path) as partial:
        np.savetxt(partial, table, delimiter=",", fmt=["%.6f", "%.6e", "%.6e", "%d"],
                   header="position_m,elasticity_mm_per_N,uplift_mm,slack_droppers", comments="")


@app.command()
def elasticity(
    scenario: Annotated[str, typer.Argument(help="Scenario file or built-in name.")],
    uplift: Annotated[
        Optional[float],
        typer.Option("--uplift", help="Static upward force on the contact wire (N); default: the pantograph's static uplift force, else load.force."),
    ] = None,
    spans: Annotated[int, typer.Option("--spans", help="Spans evaluated, in the middle of the line.")] = 1,
    spacing: Annotated[float, typer.Option("--spacing", help="Distance between evaluated points (m).")] = 0.5,
    plot: Annotated[Optional[Path], typer.Option("--plot", help="Write the elasticity plot (PNG).")] = None,
    output: Annotated[Optional[Path], typer.Option("-o", "--output", help="Write the profile as CSV (position m, elasticity mm/N, uplift mm, slack droppers).")] = None,
    as_json: Annotated[bool, typer.Option("--json", metavar="", help="Print one JSON object (figures and profile) on stdout.")] = False,
    force: ForceOption = False,
    set_: SetOption = None,
) -> None:
    """Static elasticity of the contact wire: maximum, minimum, uniformity coefficient, and the plot."""
    from ..elasticity import elasticity as compute

    chosen = _scenario(scenario, set_)
    plot = _plot_path(plot, force, (scenario,))
    output = _output(output, force, (scenario,))
    with _exit_codes():
        try:
            profile = compute(chosen, force=uplift, spans=spans, spacing=spacing)
        except ValueError as err:
            _fail(str(err), EXIT_BAD_INPUT)
    if output is not None:
        _write_csv(profile, output)
    plot_failure = _write_plot(profile.plot, plot) if plot is not None else None
    summary = profile.summary()
    if as_json:
        summary["positions_m"] = profile.positions.tolist()
        summary["elasticity_mm_per_N"] = (1e3 * profile.elasticity).tolist()
        summary["plot"] = str(plot) if plot else None
        summary["output"] = str(output) if output else None
        _print_json(summary)
        if plot_failure:
            _fail(plot_failure, EXIT_DIVERGED)
        return
    typer.echo(
        f"{chosen.name}: static elasticity under {summary['uplift_force_N']:g} N over {summary['spans']} span(s), "
        f"{summary['points']} points\n"
        f"  maximum     {summary['elasticity_max_mm_per_N']:.4f} mm/N at {summary['position_of_max_m']:.2f} m\n"
        f"  minimum     {summary['elasticity_min_mm_per_N']:.4f} mm/N at {summary['position_of_min_m']:.2f} m\n"
        f"  mean        {summary['elasticity_mean_mm_per_N']:.4f} mm/N\n"
        f"  uniformity  {summary['uniformity_percent']:.1f} %  ((e_max - e_min) / (e_max + e_min))"
    )
    for label, path in (("plot", plot), ("profile", output)):
        if path is not None:
            typer.echo(f"  {label}: {path}")
    if plot_failure:
        _fail(plot_failure, EXIT_DIVERGED)
