"""`simulate` and `bench`: runs, their summaries, contact-force statistics and step times."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Optional

import typer

from ..result import Result
from ..simulate import simulate as run_simulation
from .common import (
    EXIT_BAD_INPUT,
    EXIT_DIVERGED,
    EXIT_INTERRUPTED,
    EXIT_TERMINATED,
    ForceOption,
    SetOption,
    _exit_codes,
    _fail,
    _output,
    _plot_path,
    _print_json,
    _scenario,
    _terminate_like_interrupt,
    _write_plot,
    app,
)


def _print_summary(summary: dict, output: Path | None) -> None:
    rtf = summary["real_time_factor"]
    typer.echo(f"scenario        {summary['scenario']} ({summary['frame']} frame), status {summary['status']}")
    typer.echo(f"model           {summary['dof']} DOF, {summary['steps']} of {summary['planned_steps']} steps of {summary['time_step_s']} s")
    typer.echo(
        f"time            {summary['wall_time_s']:.2f} s wall for {summary['simulated_time_s']:.3f} s simulated"
        + (f" ({rtf:.1f}x real time)" if rtf else "")
    )
    typer.echo(f"step time       median {summary['step_time_us_median']:.1f} us, p99 {summary['step_time_us_p99']:.1f} us")
    a = summary["active_set"]
    typer.echo(f"droppers        {a['dropper_switches']} state switches, {a['factorizations']} factorisations")
    typer.echo("signals (raw, over the whole run):")
    for name, s in summary["signals"].items():
        if s["min"] is not None:
            typer.echo(f"{name:<28} min {s['min']: .6g}  max {s['max']: .6g}  mean {s['mean']: .6g}  {s['unit']}")
    for j, contact in enumerate(summary.get("contact_statistics_per_pantograph", [])):
        label = "contact force" if len(summary["contact_statistics_per_pantograph"]) == 1 else f"pantograph {j + 1}"
        if "unavailable" in contact:
            typer.echo(f"{label:<15} no statistics: {contact['unavailable']}")
        else:
            lo, hi = contact["window_m"]
            typer.echo(
                f"{label:<15} {lo:.0f}-{hi:.0f} m, 20 Hz low-pass: mean {contact['mean_contact_force_N']:.1f} N, "
                f"sigma {contact['standard_deviation_N']:.1f} N, max {contact['actual_maximum_N']:.1f} N, "
                f"min {contact['actual_minimum_N']:.1f} N, uplift {contact['maximum_support_uplift_mm']:.1f} mm, "
                f"loss {contact['loss_of_contact_percent']:.2f} %"
            )
    if output is not None:
        typer.echo(f"results         {output}")



def _window(text: str | None) -> tuple[float, float] | None:
    """--window LO:HI (m) as a pair, or exit 2 saying what is expected."""
    if text is None:
        return None
    lo, sep, hi = text.partition(":")
    try:
        window = (float(lo), float(hi))
    except ValueError:
        window = None
    if not sep or window is None or not all(map(math.isfinite, window)) or window[0] >= window[1]:
        _fail(f"--window {text!r}: expected LO:HI in metres along the line with LO < HI, e.g. 240:360", EXIT_BAD_INPUT)
    return window


@app.command()
def simulate(
    scenario: Annotated[str, typer.Argument(help="Scenario file or built-in name (see `catenary-rt scenarios`).")],
    output: Annotated[Optional[Path], typer.Option("-o", "--output", help="Write results to this HDF5 file (checked before the run).")] = None,
    as_json: Annotated[bool, typer.Option("--json", metavar="", help="Print one JSON summary on stdout.")] = False,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", metavar="", help="No progress bar.")] = False,
    plot: Annotated[Optional[Path], typer.Option("--plot", help="Write a PNG: contact force (with a pantograph), contact-point uplift, slack droppers.")] = None,
    window: Annotated[
        Optional[str],
        typer.Option("--window", help="Contact-force statistics over line positions LO:HI (m); default: EN 50318's 240:360 for its presets, else whole spans after one of run-in."),
    ] = None,
    force: ForceOption = False,
    set_: SetOption = None,
) -> None:
    """Run a scenario to its end and summarise it. SIGINT and SIGTERM stop it with the results so far saved."""
    from ..progress import TerminalProgress

    chosen = _scenario(scenario, set_)
    evaluation_window = _window(window)
    output = _output(output, force, (scenario,))
    plot = _plot_path(plot, force, (scenario,))
    if output is not None and plot is not None and output.resolve() == plot.resolve():
        _fail(f"-o and --plot name the same file {output}", EXIT_BAD_INPUT)
    with _exit_codes(), _terminate_like_interrupt() as received, TerminalProgress(f"simulating {chosen.name}", enabled=not quiet) as progress:
        try:
            result: Result = run_simulation(chosen, progress=progress, check=False)
        except KeyboardInterrupt:  # before the first step: nothing computed to keep
            _fail("interrupted before the run started", EXIT_TERMINATED if received else EXIT_INTERRUPTED)
    terminated = bool(received)
    per_pantograph = result.pantograph_contact_statistics(evaluation_window)
    if output is not None:
        result.save(output, per_pantograph)
    plot_failure = _write_plot(result.plot, plot) if plot is not None and result.time.size > 1 else None
    summary = result.summary()
    summary["output"] = str(output) if output is not None else None
    if per_pantograph:
        summary["contact_statistics"] = per_pantograph[0]  # the leading pantograph
        summary["contact_statistics_per_pantograph"] = per_pantograph
    if as_json:
        _print_json(summary)
    else:
        _print_summary(summary, output)
    if result.status == "diverged":
        _fail(f"{result.failure}" + (f"; results up to the failure saved in {output}" if output else ""), EXIT_DIVERGED)
    if plot_failure:
        _fail(plot_failure + (f"; the results are in {output}" if output else ""), EXIT_DIVERGED)
    if result.status == "interrupted":
        what = "terminated (SIGTERM)" if terminated else "interrupted"
        _fail(what + (f"; results so far saved in {output}" if output else ""), EXIT_TERMINATED if terminated else EXIT_INTERRUPTED)


@app.command()
def bench(
    as_json: Annotated[bool, typer.Option("--json", metavar="", help="Print one JSON object on stdout.")] = False,
    quick: Annotated[bool, typer.Option("--quick", metavar="", help="Reduced set (under a minute).")] = False,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", metavar="", help="No progress bar.")] = False,
) -> None:
    """Step-time distribution of the moving-frame model, ~500 to ~1e5 DOF, on this machine."""
    from ..bench.runner import run
    from ..progress import TerminalProgress

    with _exit_codes(), TerminalProgress("benchmark", enabled=not quiet, unit="cases") as progress:
        result = run(quick=quick, progress=progress)
    if as_json:
        _print_json(result)
        return
    typer.echo(f"{'case':<16} {'solver':<11} {'DOF':>7} {'steps':>6} {'median us':>10} {'p99 us':>9} {'p99.9 us':>9} {'max us':>9}")
    for c in result["cases"]:
        typer.echo(
            f"{c['name']:<16} {c['solver']:<11} {c['dof']:>7} {c['steps']:>6} {c['median_us']:>10.1f} "
            f"{c['p99_us']:>9.1f} {c['p999_us']:>9.1f} {c['max_us']:>9.1f}"
        )
    e = result.get("en50318")
    if e:
        typer.echo(
            f"{e['name']}: {e['dof']} DOF, {e['wall_s']:.2f} s wall for {e['simulated_s']:.2f} s simulated "
            f"(wall / simulated {e['wall_per_simulated']:.2f})"
        )


