"""The moving frame's domain ends compared (issue: a one-span domain as accurate as three spans):
clamped ends and far-field ends (`moving_frame.end_condition = "far_field"`: the condensed static
stiffness of the line beyond each end), with Table I's sponge pair, with the weak pair that suits
far-field ends (the best of a grid over beta_max and n per side on the one-span linear case), with
long layers on coarse elements (`moving_frame.sponge_element_length`), with and without a bare
outer part (`moving_frame.bare_length`), and the paper presets' own ends, at one, two and three
spans of interior. Per case: the RMS difference of the contact-point displacement to the 34-span
resting reference over 2-12 s and the lag (examples/ex03_moving_vs_resting.py's measure, paper mesh
0.3 m and step 2.5 ms, the 100 N linear and the 200 N slack case), the slack case's dropper
switches, and the step time of the Rust loop (release build, interleaved rounds, medians over
rounds: one run, side by side); then the layers' reflection and EN 50318. Writes
docs/benchmarks/domain-ends.md and .json.

    python tools/domain_ends_study.py --out docs/benchmarks/domain-ends.md
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))
sys.path.insert(0, str(ROOT / "tools"))
import numpy as np  # noqa: E402

import catenary_rt as crt  # noqa: E402
import ex03_moving_vs_resting as ex03  # noqa: E402
from catenary_rt.bench.machine import machine  # noqa: E402
from catenary_rt.compare import agreement  # noqa: E402
from catenary_rt.contact import contact_statistics  # noqa: E402
from line_step_time import measure  # noqa: E402
from _sponge import Sponge, reflection_spectrum  # noqa: E402

#: The seed paper's Table I ends (the schema's defaults: a 24 m pair on 0.3 m elements), the
#: base of every case but the preset's own.
TABLE_I = crt.TABLE_I_ENDS
FAR = {**TABLE_I, "moving_frame.end_condition": "far_field"}


def graded(length: float, bare: float = 0.0, element: float | None = None) -> dict:
    """`length` m layers of `element` m elements (80 a layer unless given: as many as the 24 m
    layers at 0.3 m, so the one-span domain keeps its 1444 DOF); the outer `bare` m of each without
    supports, which fade in over 12 m after it (with supports to the end, the default 6 m fade)."""
    fade = {"moving_frame.bare_length": bare, "moving_frame.fade_length": 12.0} if bare > 0 else {}
    return {**TABLE_I, **fade, "moving_frame.sponge_length": length,
            "moving_frame.sponge_element_length": element or length / 80,
            "moving_frame.trailing_sponge_damping": 10.0, "moving_frame.trailing_sponge_exponent": 3.0,
            "moving_frame.leading_sponge_damping": 20.0, "moving_frame.leading_sponge_exponent": 3.0}


#: The best pair of the grid trailing beta_max in {4, 8, 14, 20, 30} kg/(s m), n in {2, 3, 4, 6},
#: the same for the leading layer, on the one-span linear case with far-field ends.
WEAK = {"moving_frame.trailing_sponge_damping": 8.0, "moving_frame.trailing_sponge_exponent": 6.0,
        "moving_frame.leading_sponge_damping": 30.0, "moving_frame.leading_sponge_exponent": 3.0}
#: The paper presets' own ends (no overrides): 120 m layers of 0.5 m, the outer 40 m bare.
PRESET = "clamped, 120 m layers of 0.5 m, outer 40 m bare (the preset)"
#: The comparison of the step-time column: the paper presets' ends before this study.
BEFORE = ("clamped, Table I's 24 m pair", 180.0)
#: (label, overrides)
CASES = [
    (BEFORE[0], TABLE_I),
    ("far-field, Table I's 24 m pair", FAR),
    ("far-field, weak sponges", {**FAR, **WEAK}),
    ("clamped, weak sponges", {**TABLE_I, **WEAK}),
    ("clamped, coarse 72 m layers", graded(72.0)),
    ("clamped, coarse 96 m layers", graded(96.0)),
    ("clamped, coarse 144 m layers", graded(144.0)),
    ("clamped, coarse 120 m layers, outer 40 m bare", graded(120.0, 40.0)),
    ("clamped, coarse 144 m layers, outer 60 m bare", graded(144.0, 60.0)),
    ("clamped, 120 m layers of 0.75 m, outer 40 m bare", graded(120.0, 40.0, 0.75)),
    (PRESET, {}),
]
#: Longer layers for the three-span interior alone (the issue's 0.3 % bar there).
THREE_SPAN_CASES = [("clamped, 192 m layers of 0.5 m, outer 64 m bare", graded(192.0, 64.0, 0.5)),
                    ("clamped, 240 m layers of 0.75 m, outer 80 m bare", graded(240.0, 80.0, 0.75))]
ONE_SPAN = {"moving_frame.interior_length": 60.0}
#: EN 50318:2002 with its pantograph, one-span interior, against the resting-frame preset at both
#: speeds of the standard (the issue's bar: mean within 1 N, sigma within 2 %).
EN50318 = [("three spans, 24 m layers (the preset)", {}), ("one span, 24 m layers", ONE_SPAN),
           ("one span, coarse 96 m layers", {**ONE_SPAN, **graded(96.0)}),
           ("one span, coarse 144 m layers", {**ONE_SPAN, **graded(144.0)}),
           ("one span, coarse 120 m layers, outer 40 m bare", {**ONE_SPAN, **graded(120.0, 40.0)}),
           ("one span, the paper presets' ends (120 m of 0.5 m, outer 40 m bare)", {**ONE_SPAN, **graded(120.0, 40.0, 0.5)})]
INTERIORS = (60.0, 120.0, 180.0)
#: The layers' reflection of the incident energy, 1-20 Hz (examples/_sponge.py's measure).
REFLECTION = [("24 m default pair", Sponge(length=24.0, damping=40.0, exponent=1.5, leading_damping=90.0, leading_exponent=3.5)),
              ("24 m default pair, far-field ends", Sponge(length=24.0, damping=40.0, exponent=1.5, leading_damping=90.0,
                                                           leading_exponent=3.5, end_condition="far_field")),
              ("24 m weak pair, far-field ends", Sponge(length=24.0, damping=8.0, exponent=6.0, leading_damping=30.0,
                                                        leading_exponent=3.0, end_condition="far_field"))] + [
    (f"coarse {L:g} m layers", Sponge(length=L, element_length=L / 80, damping=10.0, exponent=3.0, leading_damping=20.0,
                                      leading_exponent=3.0)) for L in (72.0, 96.0, 120.0, 144.0)] + [
    ("120 m layers of 0.5 m (the paper presets')", Sponge(length=120.0, element_length=0.5, damping=10.0, exponent=3.0,
                                                          leading_damping=20.0, leading_exponent=3.0))]
REFLECTION_FREQUENCIES = (1.0, 1.5, 2.0, 5.0, 10.0, 20.0)


def en50318_rows() -> list[str]:
    signals = {"outputs.signals": ["contact_force", "pantograph_position"]}
    cells: dict[str, list[str]] = {label: [] for label, _ in EN50318}
    for kmh in (250.0, 300.0):
        speed = {"load.speed": kmh / 3.6, **signals}
        ref = contact_statistics(crt.simulate(crt.Scenario.builtin("en50318-2002").with_overrides(speed)))
        for label, overrides in EN50318:
            r = contact_statistics(crt.simulate(crt.Scenario.builtin("en50318-2002-moving").with_overrides({**speed, **overrides})))
            cells[label] += [f"{r.mean_contact_force_N - ref.mean_contact_force_N:+.2f} N",
                             f"{100 * (r.standard_deviation_N / ref.standard_deviation_N - 1):+.2f} %"]
    return [f"| {label} | " + " | ".join(c) + " |" for label, c in cells.items()]


def accuracy_rows(runs: list) -> list[dict]:
    """Each run's agreement with the resting reference, linear and slack, and the slack case's
    dropper switches per second (chattering shows there)."""
    references = {kind: ex03.reference(kind) for kind in ("linear", "nonlinear")}
    rows = []
    for label, interior, overrides in runs:
        row = {"case": label, "interior_m": interior}
        for kind, ref in references.items():
            r = crt.simulate(crt.Scenario.builtin(f"paper-{kind}").with_overrides({**overrides, **ex03.SIGNAL}))
            g = agreement(ref.time, ref.contact_point_displacement, r.contact_point_displacement, ex03.WINDOW)
            row[kind] = {"rms": g.relative_rms_difference, "lag": g.lag_samples}
            row["dof"] = r.summary()["dof"]
        row["slack_switches_per_s"] = r.summary()["active_set"]["dropper_switches"] / float(r.time[-1])
        rows.append(row)
    return rows


def time_steps(runs: list, rows: list[dict], repeats: int, steps: int) -> None:
    """Median step time of each run, linear and slack, over interleaved rounds (into `rows`)."""
    medians = {(k, kind): [] for k in range(len(runs)) for kind in ("linear", "nonlinear")}
    for _ in range(repeats):
        for k, (_, _, overrides) in enumerate(runs):
            for kind in ("linear", "nonlinear"):
                _, times, _ = measure(f"paper-{kind}", overrides, steps)
                medians[k, kind].append(float(np.median(times)))
    for k, row in enumerate(rows):
        row["median_us"] = {kind: float(np.median(medians[k, kind])) for kind in ("linear", "nonlinear")}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--steps", type=int, default=6000)
    a = ap.parse_args()
    runs = [(label, interior, {**o, "moving_frame.interior_length": interior}) for label, o in CASES for interior in INTERIORS]
    runs += [(label, 180.0, {**o, "moving_frame.interior_length": 180.0}) for label, o in THREE_SPAN_CASES]
    rows = accuracy_rows(runs)
    time_steps(runs, rows, a.repeats, a.steps)
    before = next(r["median_us"] for r in rows if (r["case"], r["interior_m"]) == BEFORE)
    info = machine()
    a.out.with_suffix(".json").write_text(json.dumps({"rows": rows, "machine": info, "repeats": a.repeats,
                                                      "steps": a.steps}, indent=2) + "\n")
    lines = [
        "# Moving-frame domain ends: accuracy and step time",
        "",
        f"Generated by `python tools/domain_ends_study.py --out {a.out.as_posix()}` (`make bench`), release build, on "
        f"{info}. Accuracy: RMS difference of the contact-point displacement to the converged resting-frame "
        "reference over 2-12 s, and the lag in steps (docs/moving-frame.md, \"Agreement\"), paper mesh 0.3 m and step "
        "2.5 ms; the slack case's dropper switches per second. Every case but the preset's own is the paper preset "
        "with Table I's ends (`catenary_rt.TABLE_I_ENDS`) and the settings its label names. Step time: "
        f"{a.repeats} interleaved rounds of {a.steps} steps, medians over the rounds, linear / slack; the last column "
        "against three spans with Table I's pair (the paper presets' ends before this study), linear / slack.",
        "",
        "| ends and sponges | interior (m) | DOF | linear, 100 N | slack, 200 N | slack: dropper switches per s "
        "| median step (µs) | vs three spans, Table I |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        acc = lambda k: f"{100 * r[k]['rms']:.2f} % (lag {r[k]['lag']})"
        step, ratio = (" / ".join(f(kind) for kind in ("linear", "nonlinear")) for f in (
            lambda k: f"{r['median_us'][k]:.1f}", lambda k: f"{r['median_us'][k] / before[k]:.2f}x"))
        lines.append(f"| {r['case']} | {r['interior_m']:g} | {r['dof']} | {acc('linear')} | {acc('nonlinear')} | "
                     f"{r['slack_switches_per_s']:.0f} | {step} | {ratio} |")
    freq, spectra = reflection_spectrum([s for _, s in REFLECTION])
    band = (freq >= 1.0) & (freq <= 20.0)
    lines += ["", "Reflected share of the incident energy (`examples/_sponge.py`: decoupled wires, a force pulse, the "
              "difference against a 1.5 km domain), 120 m interior:", "",
              "| layers | " + " | ".join(f"{f:g} Hz" for f in REFLECTION_FREQUENCIES) + " | largest 1-20 Hz |",
              "|---|" + "---|" * (len(REFLECTION_FREQUENCIES) + 1)]
    for label, sponge in REFLECTION:
        r = spectra[sponge.label]
        at = [r[np.argmin(np.abs(freq - f))] for f in REFLECTION_FREQUENCIES]
        lines.append(f"| {label} | " + " | ".join(f"{100 * v:.2f} %" for v in at) + f" | {100 * float(r[band].max()):.2f} % |")
    lines += ["", "EN 50318:2002 with its pantograph (`en50318-2002-moving` against `en50318-2002`, the same line "
              "positions, 20 Hz low-pass): the moving frame's mean and sigma of the contact force minus the resting "
              "frame's:", "", "| moving domain | 250 km/h: mean | 250 km/h: sigma | 300 km/h: mean | 300 km/h: sigma |",
              "|---|---|---|---|---|"]
    lines += en50318_rows()
    lines.append("")
    a.out.write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
