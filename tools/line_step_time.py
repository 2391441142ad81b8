"""Moving-frame step time of the built-in lines on this machine: the paper's catenary (three spans
with Table I's 24 m layers, a uniform mesh like the lines', the per-DOF reference; and the preset as
shipped, one span with 120 m layers of coarser elements), the EN 50318 line, the 55 m line (EA / length droppers with their own mass,
steady-arm springs), the 55 m line with support dampers, a hinged steady arm and a generated
irregularity, the twelve-span line of differing spans of examples/ex09_line_frames.py (its
statics solved whole, its supports travelling from the line's list), and the Re330-like stitched
line with and without its stitch wires (the same domain), and the EN 50318 line with two
pantographs 200 m apart (both simulated, or the trailing one a rig's). Per case: DOF, median and p99.9 of the Rust loop's per-step compute time, the median
per DOF against the paper catenary's three spans, and the budgets of 1 kHz and 10 kHz loops. The cases run
interleaved, `--repeats` rounds, and the figures are the medians over rounds (one run, side by
side: the machine is shared and noisy). Writes docs/benchmarks/line-step-time.md and .json.

    python tools/line_step_time.py --out docs/benchmarks/line-step-time.md
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
import numpy as np  # noqa: E402

sys.path.insert(0, str(ROOT / "examples"))
import catenary_rt as crt  # noqa: E402
from ex09_line_frames import LINE_OF_SPANS  # noqa: E402
from catenary_rt import _core  # noqa: E402
from catenary_rt.bench.machine import machine  # noqa: E402

SUPPORTS = {
    "catenary.masts.damping": 500.0,
    "catenary.steady_arm.damping": 200.0,
    "catenary.steady_arm.arm_length": 1.2,
    "catenary.steady_arm.arm_mass_per_length": 1.0,
    "catenary.steady_arm.arm_clamp_mass": 0.3,
    "catenary.irregularity": {"spectrum": {"wavelengths": [50.0, 10.0, 2.0], "densities": [2e-6, 8e-6, 8e-6],
                                           "seed": 1, "harmonics": 1024}},
}
#: (label, built-in, overrides)
CASES = [
    ("paper catenary, three spans, Table I's 24 m layers", "paper-linear",
     {**crt.TABLE_I_ENDS, "moving_frame.interior_length": 180.0}),
    ("paper catenary as shipped: one span, 120 m layers (paper-linear)", "paper-linear", {}),
    ("EN 50318:2002 (en50318-2002-moving)", "en50318-2002-moving", {}),
    ("simple 55 m (simple-55m-moving)", "simple-55m-moving", {}),
    ("simple 55 m, dampers, hinged arm, irregularity", "simple-55m-moving", SUPPORTS),
    ("EN 50318:2002 wires, line of differing spans, bridge, hinged arms, irregularity", "en50318-2002-moving",
     LINE_OF_SPANS),
    ("Re330-like, stitched (re330-stitched-moving)", "re330-stitched-moving", {}),
    ("Re330-like, the same without stitch wires", "re330-stitched-moving", {"catenary.stitch_wire": None}),
    ("EN 50318:2002, two pantographs 200 m apart (en50318-2002-two-pantographs-moving)",
     "en50318-2002-two-pantographs-moving", {}),
    ("the same, the trailing pantograph the rig's (pantograph.external = 1)", "en50318-2002-two-pantographs-moving",
     {"pantograph.external": 1}),
]


def measure(name: str, overrides: dict, steps: int) -> tuple[int, np.ndarray, float]:
    base = crt.Scenario.builtin(name)
    s = base.with_overrides({**overrides, "integrator.duration": (steps + 200) * base.time_step,
                             "outputs.signals": ["contact_point_displacement"], "outputs.sample_interval": 100 * base.time_step})
    run = _core.Run(s.text, list(s.overrides))
    run.advance(run.remaining)
    if run.failure:
        raise SystemExit(f"{name}: {run.failure}")
    times = np.asarray(run.step_times_us())[200:]
    return int(run.statistics()["dof"]), times, s.time_step


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--steps", type=int, default=6000)
    a = ap.parse_args()
    rounds: dict[str, list] = {label: [] for label, _, _ in CASES}
    dof, dt = {}, {}
    for _ in range(a.repeats):
        for label, name, overrides in CASES:
            dof[label], times, dt[label] = measure(name, overrides, a.steps)
            rounds[label].append((float(np.median(times)), float(np.quantile(times, 0.999))))
    rows = []
    for label, _, _ in CASES:
        median = float(np.median([r[0] for r in rounds[label]]))
        p999 = float(np.median([r[1] for r in rounds[label]]))
        rows.append({"case": label, "dof": dof[label], "dt_s": dt[label], "median_us": median, "p999_us": p999,
                     "median_ns_per_dof": 1e3 * median / dof[label]})
    paper = rows[0]["median_ns_per_dof"]
    for r in rows:
        r["per_dof_vs_paper"] = r["median_ns_per_dof"] / paper
    info = machine()
    result = {"rows": rows, "machine": info, "repeats": a.repeats, "steps": a.steps}
    a.out.with_suffix(".json").write_text(json.dumps(result, indent=2) + "\n")
    lines = [
        "# Moving-frame step time of the built-in lines",
        "",
        f"Generated by `python tools/line_step_time.py --out {a.out.as_posix()}` (`make bench`), release build, on "
        f"{info}; {a.repeats} interleaved rounds of {a.steps} steps each, medians over the "
        "rounds. Per-step compute time of the Rust loop (no Python in it).",
        "",
        "| line | DOF | dt (ms) | median (µs) | p99.9 (µs) | median per DOF (ns) | per DOF vs the paper catenary, three spans | 1 kHz (1000 µs) | 10 kHz (100 µs) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        fits = lambda budget: "holds" if r["p999_us"] < budget else "misses"
        lines.append(f"| {r['case']} | {r['dof']} | {1e3 * r['dt_s']:g} | {r['median_us']:.1f} | {r['p999_us']:.1f} "
                     f"| {r['median_ns_per_dof']:.2f} | {r['per_dof_vs_paper']:.2f}x | {fits(1000.0)} | {fits(100.0)} |")
    lines += ["", "A budget holds when the p99.9 step fits in it; a real-time loop also spends time on I/O and its "
              "own bookkeeping (docs/benchmarks/hil-latency.md).", ""]
    a.out.write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
