"""EN 50318 validation report: ``python tools/en50318_report.py [--quick] [--out DIR]``.

Writes ``docs/validation/en50318.md`` with its figures and ``en50318.json`` (every number in the
page). The sensitivity and convergence runs are one parameter study (``catenary_rt.sweep``, on a
local Dask cluster, stored in ``out/en50318-study.zarr`` and resumed from it if interrupted). Sections: the reference results at 250 and 300 km/h against the ranges; a sensitivity table
over the uncertain inputs (each alternative changes one input of the preset, nothing is tuned); the
mesh and time-step convergence of the statistics; the moving-frame model against the resting frame
with the same pantograph; the wall time of the 300 km/h run. Takes about ten minutes on one core.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from catenary_rt.contact import ContactStatistics, contact_statistics, lowpass
from catenary_rt.result import Result
from catenary_rt.scenario import Scenario
from catenary_rt.sweep import sweep
from catenary_rt.validation import en50318

#: The repository's docs (this script is the lab's, not installed).
DOCS = Path(__file__).resolve().parents[1] / "docs" / "validation"

#: The dropper layout of a span of length L: 5 m from each support, the other seven evenly between.
def dropper_positions(span: float, first: float = 5.0, count: int = 9) -> list[float]:
    return [float(x) for x in np.linspace(first, span - first, count)]


@dataclass(frozen=True)
class Alternative:
    """One uncertain input set to a plausible other value (key -> value overrides)."""

    label: str
    provenance: str
    overrides: dict = field(default_factory=dict)
    span: float = 60.0
    window_spans: tuple[int, int] = (4, 6)  #: masts bounding the evaluation window


ALTERNATIVES = [
    Alternative("preset (as the secondary sources give it)", "-"),
    Alternative(
        "span length 55 m (droppers 5 m from supports, rest even)",
        "secondary, conflicting (the 2015 benchmark's span)",
        {"catenary.span_length": 55.0, "catenary.droppers.positions": dropper_positions(55.0)},
        span=55.0,
    ),
    Alternative("pre-sag 55 mm", "one source", {"catenary.droppers.pre_sag": 0.055}),
    Alternative("messenger support 1e5 N/m", "secondary: order 1e5 - 1e6", {"catenary.masts.stiffness": 1.0e5}),
    Alternative("steady-arm vertical spring 5 kN/m", "recollection: 'a support spring', no value", {"catenary.steady_arm.stiffness": 5000.0}),
    Alternative("no steady-arm mass", "recollection: about 1 kg", {"catenary.steady_arm.mass": 0.0}),
    Alternative(
        "droppers evenly spaced (6 m apart, 6 m from supports)",
        "positions uncertain",
        {"catenary.droppers.positions": dropper_positions(60.0, first=6.0)},
    ),
    Alternative(
        "no Rayleigh damping",
        "secondary: about 0.5 % at 1 and 20 Hz",
        {
            "catenary.carrier_wire.damping": 0.0,
            "catenary.carrier_wire.stiffness_damping": 0.0,
            "catenary.contact_wire.damping": 0.0,
            "catenary.contact_wire.stiffness_damping": 0.0,
        },
    ),
    Alternative("static uplift 110 N", "recollection: about 120 N", {"pantograph.static_uplift_force": 110.0}),
    Alternative("evaluation over spans 4-7 (180-420 m)", "'central spans', how many uncertain", window_spans=(3, 7)),
]

STATISTICS = list(en50318.RANGES)


def _run(speed: int, alternative: Alternative, quick: bool) -> tuple[Result, ContactStatistics]:
    result = en50318.simulate(Scenario.builtin(en50318.PRESET).with_overrides(_overrides(speed, alternative, quick)))
    return result, contact_statistics(result, _window(alternative))


def _verdicts(stats: ContactStatistics, speed: int) -> dict:
    return {row.statistic: row.as_dict() for row in en50318.rows(stats, speed)}


def _plot_contact_force(results: dict[int, Result], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(results), 1, figsize=(10, 3.2 * len(results)), sharex=True)
    for ax, (speed, r) in zip(np.atleast_1d(axes), results.items()):
        x = r.pantograph_position
        f = np.asarray(r.contact_force).reshape(len(x), -1)[:, 0]
        ax.plot(x, f, color="0.75", lw=0.6, label="raw")
        ax.plot(x, lowpass(f, float(np.median(np.diff(r.time)))), color="C0", lw=1.0, label="low-pass 20 Hz")
        lo, hi = en50318.EVALUATION_WINDOW_M
        ax.axvspan(lo, hi, color="C2", alpha=0.08, label="evaluated spans")
        for mast in r.model["mast_positions"]:
            ax.axvline(mast, color="k", lw=0.5, ls=":")
        ax.set_ylabel("contact force (N)")
        ax.set_title(f"EN 50318:2002 reference model, {speed} km/h (dotted: supports)")
        ax.legend(loc="upper right", fontsize=8)
    np.atleast_1d(axes)[-1].set_xlabel("pantograph position (m)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _plot_uplift(results: dict[int, Result], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(results), figsize=(10, 3.4), sharey=True)
    for ax, (speed, r) in zip(np.atleast_1d(axes), results.items()):
        masts = np.asarray(r.model["mast_positions"])
        uplift = np.asarray(r.support_uplift).reshape(len(r.time), -1)
        for k, xm in enumerate(masts):
            if en50318.EVALUATION_WINDOW_M[0] <= xm <= en50318.EVALUATION_WINDOW_M[1]:
                ax.plot(r.pantograph_position - xm, 1e3 * uplift[:, k], lw=1.0, label=f"support at {xm:.0f} m")
        ax.set_xlabel("pantograph position relative to the support (m)")
        ax.set_title(f"{speed} km/h")
        ax.axvline(0.0, color="k", lw=0.5, ls=":")
        ax.legend(fontsize=8)
    np.atleast_1d(axes)[0].set_ylabel("contact-wire uplift at support (mm)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _fmt(value: float) -> str:
    return f"{value:.1f}" if abs(value) >= 10 else f"{value:.2f}"


CONVERGENCE_FIGURES = ("mean_contact_force_N", "standard_deviation_N", "actual_maximum_N", "maximum_support_uplift_mm")


class _Figures:
    """A study point's contact statistics as ``en50318.rows`` reads them."""

    def __init__(self, figures: dict) -> None:
        self.figures = figures

    def as_dict(self) -> dict:
        return self.figures


def _window(alternative: Alternative) -> tuple[float, float]:
    """The masts bounding an alternative's evaluated spans (240-360 m for the preset)."""
    return alternative.window_spans[0] * alternative.span, alternative.window_spans[1] * alternative.span


def _overrides(speed: int, alternative: Alternative, quick: bool) -> dict:
    """The scenario keys of one alternative at one speed, run to one span past its window."""
    overrides = dict(alternative.overrides)
    end = alternative.window_spans[1] * alternative.span + alternative.span
    if quick:
        overrides.update({"mesh.target_element_length": 0.5, "integrator.time_step": 0.001})
    overrides.update({"load.speed": speed / 3.6, "integrator.duration": end / (speed / 3.6)})
    return overrides


def _study_cases(quick: bool) -> tuple[dict[str, dict], dict[str, tuple[float, float]], list[str]]:
    """The sensitivity's and the convergence's points, "label @ speed" -> scenario overrides, and
    each one's window; the convergence levels: element length and time step halved together from
    the preset (and doubled, for the trend)."""
    cases, windows = {}, {}
    for alt in ALTERNATIVES[1:]:
        for speed in en50318.SPEEDS_KMH:
            cases[f"{alt.label} @ {speed}"] = _overrides(speed, alt, quick)
            windows[f"{alt.label} @ {speed}"] = _window(alt)
    base_h, base_dt = (0.5, 0.001) if quick else (0.25, 0.0005)
    levels = []
    for factor in (2.0, 1.0, 0.5):
        h, dt = base_h * factor, base_dt * factor
        level = f"{h:g} m, {1e3 * dt:g} ms"
        levels.append(level)
        for speed in en50318.SPEEDS_KMH:
            overrides = _overrides(speed, ALTERNATIVES[0], False)
            overrides.update({"mesh.target_element_length": h, "integrator.time_step": dt})
            cases[f"{level} @ {speed}"] = overrides
            windows[f"{level} @ {speed}"] = _window(ALTERNATIVES[0])
    return cases, windows, levels


#: The study's store (git ignores out/): an interrupted report resumes from it.
STUDY = Path(__file__).resolve().parents[1] / "out" / "en50318-study.zarr"


def build(quick: bool = False, out: Path = DOCS, workers: int | None = None, study_store: Path = STUDY) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    from datetime import date

    from catenary_rt.bench.machine import machine

    data: dict = {"quick": quick, "reference": {}, "sensitivity": {}, "convergence": {}, "frames": {}, "wall_time": {},
                  "machine": machine(), "date": date.today().isoformat()}
    # 1. Reference results; 6. wall time of the 300 km/h run (a benchmark figure, one run).
    results = {}
    for speed in en50318.SPEEDS_KMH:
        started = time.perf_counter()
        result, stats = _run(speed, ALTERNATIVES[0], quick)
        wall = time.perf_counter() - started
        results[speed] = result
        data["reference"][str(speed)] = _verdicts(stats, speed)
        simulated = float(result.time[-1])
        data["wall_time"][str(speed)] = {
            "simulated_s": simulated,
            "wall_s": wall,
            "wall_per_simulated": wall / simulated,
            "dof": int(result.statistics.get("dof", 0)),
            "steps": int(result.statistics.get("steps", 0)),
        }
    _plot_contact_force(results, out / "en50318_contact_force.png")
    _plot_uplift(results, out / "en50318_support_uplift.png")
    # 2. Sensitivity and 3. convergence: one study on Dask (catenary_rt.sweep), a case per
    # alternative or level and speed, stored in out/en50318-study.zarr (resumed if interrupted).
    study_cases, windows, convergence_labels = _study_cases(quick)
    study = sweep(Scenario.builtin(en50318.PRESET), cases=study_cases, store=study_store, window=windows,
                  workers=workers)
    figures = {label: {f: float(study[f].sel(case=label, pantograph=0)) for f in STATISTICS} for label in study_cases}
    failed = [label for label in study_cases if str(study["status"].sel(case=label).values) != "complete"]
    if failed:
        raise RuntimeError(f"study points failed: {failed} (their errors are in {study_store})")
    for alt in ALTERNATIVES[1:]:
        data["sensitivity"][alt.label] = {"provenance": alt.provenance}
        for speed in en50318.SPEEDS_KMH:
            data["sensitivity"][alt.label][str(speed)] = _verdicts(_Figures(figures[f"{alt.label} @ {speed}"]), speed)
    for speed in en50318.SPEEDS_KMH:
        data["convergence"][str(speed)] = {
            level: {k: figures[f"{level} @ {speed}"][k] for k in CONVERGENCE_FIGURES}
            for level in convergence_labels
        }
    # 4. Moving frame vs resting frame, same pantograph, same catenary.
    for speed in en50318.SPEEDS_KMH:
        extra = {"mesh.target_element_length": 0.5, "integrator.time_step": 0.001} if quick else {}
        resting = en50318.simulate(en50318.scenario(speed, **extra))
        moving_base = Scenario.builtin("en50318-2002-moving")
        moving = en50318.simulate(en50318.scenario(speed, moving_base, **extra))
        rs = contact_statistics(resting, en50318.EVALUATION_WINDOW_M)
        ms = contact_statistics(moving, en50318.EVALUATION_WINDOW_M)
        data["frames"][str(speed)] = {
            "resting": rs.as_dict(),
            "moving": ms.as_dict(),
            "moving_dof": int(moving.statistics.get("dof", 0)),
            "moving_step_us_median": float(moving.statistics.get("step_time_us_median", 0.0)),
            "resting_dof": int(resting.statistics.get("dof", 0)),
        }
    (out / "en50318.json").write_text(json.dumps(data, indent=1, default=float) + "\n")
    (out / "en50318.md").write_text(markdown(data))
    return data


def markdown(data: dict) -> str:
    speeds = [str(v) for v in en50318.SPEEDS_KMH]
    lines = [
        "# EN 50318:2002 reference model",
        "",
        "Regenerate with `python tools/en50318_report.py` (about ten minutes; every number below",
        "is in `en50318.json`). Quick check of the main table: `catenary-rt validate en50318`.",
        "",
        "**Inputs.** The preset `en50318-2002` (`crates/catenary-core/scenarios/en50318-2002.toml`) gives",
        "the provenance of every input beside it. The standard's own input tables could not be read: the",
        "values are those secondary sources commonly reproduce, and several are uncertain. No input was",
        "tuned to make a range pass; the sensitivity table shows what each uncertain input does.",
        "",
        "**Evaluation.** Ten 60 m spans, the pantograph starting at the first mast; statistics over the",
        "central two spans (240-360 m, supports at 240, 300 and 360 m). Contact force low-pass filtered at",
        "20 Hz: 4th-order Butterworth applied forward and backward (zero phase, so extremes stay where",
        "they occur; unit gain over 0-20 Hz). Maximum uplift: contact wire at the three supports of the",
        "window. Loss of contact: share of samples with zero raw contact force.",
        "",
        "## Results against the acceptance ranges",
        "",
        "| statistic | " + " | ".join(f"{v} km/h | range | verdict" for v in speeds) + " |",
        "|---|" + "---|---|---|" * len(speeds),
    ]
    for name in STATISTICS:
        cells = []
        for v in speeds:
            row = data["reference"][v][name]
            lo, hi = row["range"]
            cells += [_fmt(row["value"]), f"{lo:g} - {hi:g}", "pass" if row["pass"] else "**FAIL**"]
        lines.append(f"| {en50318.LABELS[name]} | " + " | ".join(cells) + " |")
    fails = [(v, n) for v in speeds for n in STATISTICS if not data["reference"][v][n]["pass"]]
    lines += [
        "",
        f"{sum(not data['reference'][v][n]['pass'] for v in speeds for n in STATISTICS)} of "
        f"{len(speeds) * len(STATISTICS)} rows fail with the preset's inputs: "
        + ", ".join(f"{en50318.LABELS[n]} at {v} km/h" for v, n in fails)
        + ". This is a finding, not a number to fix: see the sensitivity table for which uncertain input",
        "moves which statistic, and how far.",
        "",
        "![contact force](en50318_contact_force.png)",
        "",
        "![uplift at supports](en50318_support_uplift.png)",
        "",
        "## Sensitivity to the uncertain inputs",
        "",
        "Each row changes one input of the preset (evaluation window: the alternative's central spans).",
        "Values; a `*` marks a statistic outside its range.",
        "",
    ]
    short = {
        "mean_contact_force_N": "Fm",
        "standard_deviation_N": "sigma",
        "statistical_maximum_N": "Fm+3s",
        "statistical_minimum_N": "Fm-3s",
        "actual_maximum_N": "max",
        "actual_minimum_N": "min",
        "maximum_support_uplift_mm": "uplift mm",
        "loss_of_contact_percent": "loss %",
    }
    for v in speeds:
        lines += [f"### {v} km/h", "", "| alternative | provenance | " + " | ".join(short.values()) + " | rows failing |",
                  "|---|---|" + "---|" * (len(short) + 1)]
        table = {"preset (as published on the reference page)": {"provenance": "-", v: data["reference"][v]}}
        table.update(data["sensitivity"])
        for label, entry in table.items():
            rowset = entry[v]
            cells = [_fmt(rowset[n]["value"]) + ("" if rowset[n]["pass"] else "*") for n in STATISTICS]
            failing = sum(not rowset[n]["pass"] for n in STATISTICS)
            lines.append(f"| {label} | {entry['provenance']} | " + " | ".join(cells) + f" | {failing} |")
        lines.append("")
    lines += ["## Mesh and time-step convergence", "",
              "Element length and time step halved together from the preset (and doubled, for the trend).", ""]
    for v in speeds:
        levels = data["convergence"][v]
        keys = list(levels)
        lines += [f"### {v} km/h", "", "| element, time step | Fm (N) | sigma (N) | max (N) | uplift (mm) |", "|---|---|---|---|---|"]
        for k in keys:
            s = levels[k]
            lines.append(f"| {k} | {s['mean_contact_force_N']:.2f} | {s['standard_deviation_N']:.2f} | "
                         f"{s['actual_maximum_N']:.1f} | {s['maximum_support_uplift_mm']:.2f} |")
        preset, fine = levels[keys[1]], levels[keys[2]]
        dm = abs(fine["mean_contact_force_N"] - preset["mean_contact_force_N"]) / abs(preset["mean_contact_force_N"])
        ds = abs(fine["standard_deviation_N"] - preset["standard_deviation_N"]) / abs(preset["standard_deviation_N"])
        lines += ["", f"Halving both from the preset changes Fm by {100 * dm:.2f} % and sigma by {100 * ds:.2f} % "
                  f"(target: < 1 %: {'met' if dm < 0.01 and ds < 0.01 else 'NOT met'}).", ""]
    lines += ["## Moving frame against resting frame", "",
              "The same pantograph on the same catenary: the moving-frame preset `en50318-2002-moving` (three",
              "spans of interior, sponge pair; clamp and steady-arm masses travel through the domain as moving",
              "masses) against the resting-frame ten-span section, over the same line positions (240-360 m).", "",
              "| speed | frame | DOF | Fm (N) | sigma (N) | max (N) | min (N) | Fm diff (N, target < 2) | sigma diff (target < 10 %) | max diff (target < 10 %) |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for v in speeds:
        f = data["frames"][v]
        r, m = f["resting"], f["moving"]
        dm = m["mean_contact_force_N"] - r["mean_contact_force_N"]
        ds = (m["standard_deviation_N"] - r["standard_deviation_N"]) / r["standard_deviation_N"]
        dx = (m["actual_maximum_N"] - r["actual_maximum_N"]) / r["actual_maximum_N"]
        lines.append(f"| {v} km/h | resting | {f['resting_dof']} | {r['mean_contact_force_N']:.2f} | {r['standard_deviation_N']:.2f} | "
                     f"{r['actual_maximum_N']:.1f} | {r['actual_minimum_N']:.1f} | | | |")
        lines.append(f"| {v} km/h | moving | {f['moving_dof']} | {m['mean_contact_force_N']:.2f} | {m['standard_deviation_N']:.2f} | "
                     f"{m['actual_maximum_N']:.1f} | {m['actual_minimum_N']:.1f} | {dm:+.2f} | {100 * ds:+.2f} % | {100 * dx:+.2f} % |")
    lines += ["", "## Wall time (benchmark, one run, not a test)", "",
              f"On {data['machine']}, {data['date']}.", "",
              "| speed | DOF | steps | simulated (s) | wall (s) | wall / simulated |", "|---|---|---|---|---|---|"]
    for v in speeds:
        w = data["wall_time"][v]
        lines.append(f"| {v} km/h | {w['dof']} | {w['steps']} | {w['simulated_s']:.2f} | {w['wall_s']:.2f} | {w['wall_per_simulated']:.2f} |")
    lines.append("")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="coarse mesh and step (for tests; not the published page)")
    parser.add_argument("--out", type=Path, default=DOCS)
    parser.add_argument("--workers", type=int, default=None, help="local Dask workers (default: one per core)")
    parser.add_argument("--study", type=Path, default=STUDY, help="the sensitivity and convergence study's Zarr store")
    args = parser.parse_args()
    build(quick=args.quick, out=args.out, workers=args.workers, study_store=args.study)
    print(f"wrote {args.out / 'en50318.md'}")


if __name__ == "__main__":
    main()
