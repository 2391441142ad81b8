"""`validate en50318`: the EN 50318:2002 reference model against its acceptance ranges."""

from __future__ import annotations

from typing import Annotated, Optional

import typer

from .common import EXIT_BAD_INPUT, EXIT_DIVERGED, SetOption, _exit_codes, _fail, _print_json, _scenario, app


validate_app = typer.Typer(no_args_is_help=True, help="Validate against published references.")
app.add_typer(validate_app, name="validate")


@validate_app.command("en50318")
def validate_en50318(
    speed: Annotated[
        Optional[list[int]], typer.Option("--speed", help="The EN 50318 case, named by its speed in km/h as the standard names it: 250 or 300 (repeatable; default both). Scenario speeds are m/s (69.44, 83.33).")
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", metavar="", help="Print one JSON object on stdout.")] = False,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", metavar="", help="No progress bar.")] = False,
    set_: SetOption = None,
) -> None:
    """Run the EN 50318:2002 reference model and compare each statistic with its acceptance range."""
    from ..progress import TerminalProgress
    from ..validation import en50318

    speeds = speed or list(en50318.SPEEDS_KMH)
    for v in speeds:
        if v not in en50318.SPEEDS_KMH:
            _fail(f"--speed = {v} km/h: the reference model defines 250 and 300 km/h only", EXIT_BAD_INPUT)
    for item in set_ or []:
        key = item.partition("=")[0].strip()
        if key in en50318.KEYS_SET:
            _fail(f"--set {key}: validate en50318 sets {key} itself, from {en50318.KEYS_SET[key]}; the value given "
                  f"would be ignored", EXIT_BAD_INPUT)
    # The run's duration follows from the evaluation window; until then a short one keeps a moved
    # start or an added pantograph from failing the preset's own duration.
    base = _scenario(en50318.PRESET, ["integrator.duration=0.05", *(set_ or [])])
    try:
        evaluation = en50318.evaluation(base)
    except ValueError as err:
        _fail(str(err), EXIT_BAD_INPUT)
    if evaluation.note:
        typer.echo(f"note: {evaluation.note}", err=True)
    lo, hi = evaluation.window_m
    results: dict[str, list[dict]] = {}
    for v in speeds:
        with _exit_codes(), TerminalProgress(f"EN 50318 at {v} km/h", enabled=not quiet) as progress:
            _, per_pantograph = en50318.run(v, base, progress=progress)
        leading = {row.statistic: row.as_dict() for row in en50318.rows(per_pantograph[0], v)}
        # The acceptance ranges are the single-pantograph reference's: trailing figures are reported only.
        trailing = [{name: {"value": value} for name, value in s.as_dict().items() if name in en50318.RANGES} for s in per_pantograph[1:]]
        results[str(v)] = [leading, *trailing]
    failed = [f"{name} at {v} km/h" for v, tables in results.items() for name, row in tables[0].items() if not row["pass"]]
    if as_json:
        _print_json({"preset": en50318.PRESET, "evaluation_window_m": [lo, hi], "window_note": evaluation.note, "results": results})
        if failed:
            raise typer.Exit(EXIT_DIVERGED)
        return
    typer.echo(f"EN 50318:2002 reference model (preset {en50318.PRESET}; inputs not verified, see its provenance)")
    typer.echo(f"evaluated spans: {lo:g}-{hi:g} m of each pantograph's path, contact force low-pass 20 Hz")
    for v, tables in results.items():
        typer.echo(f"\n{v} km/h" + (" (pantograph 1, the leading one, against the ranges)" if len(tables) > 1 else ""))
        for name, row in tables[0].items():
            low, high = row["range"]
            verdict = "pass" if row["pass"] else "FAIL"
            extra = "".join(f"  {t[name]['value']:>9.2f}" for t in tables[1:])
            typer.echo(f"  {en50318.LABELS[name]:<40} {row['value']:>9.2f}   [{low:g}, {high:g}]   {verdict}{extra}")
        if len(tables) > 1:
            typer.echo("  (trailing pantographs' figures in the last columns: reported, not judged; the ranges are for one pantograph)")
    if failed:
        _fail("outside the EN 50318 acceptance range: " + ", ".join(failed), EXIT_DIVERGED)
