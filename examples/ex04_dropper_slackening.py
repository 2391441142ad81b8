"""Slack droppers (the seed paper's Fig. 6 case, 200 N at 60 m/s): stability and chattering.

Counts dropper state switches and switches undone on the very next step (chattering) for the
resting-frame reference and the moving frame with average-acceleration Newmark (the scheme of the
seed paper and of the independent implementation quoted in the moving-frame issue) and with
generalized-alpha (our default there), and writes docs/figures/dropper_slack_map.png: where,
relative to the pantograph, droppers are slack over time.

    python examples/ex04_dropper_slackening.py            # 12 s runs (seconds)
    python examples/ex04_dropper_slackening.py --write    # ... and update docs/moving-frame.md's table
    python examples/ex04_dropper_slackening.py --quick    # 4 s runs
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import _generated
import catenary_rt as crt

BLOCK = ("ex04_dropper_slackening.py", "chattering study")

FIGURES = Path(__file__).resolve().parent.parent / "docs" / "figures"
#: The moving rows' domain unless named: three spans with Table I's ends (the paper presets'
#: default before their long absorbing layers).
THREE_SPANS = {**crt.TABLE_I_ENDS, "moving_frame.interior_length": 180.0}
AVERAGE_ACCELERATION = {"integrator.scheme": "average_acceleration", "integrator.spectral_radius": None}
DEFAULT = "moving frame, generalized-alpha 0.7, the preset's domain (one span, 120 m layers of 0.5 m: the default)"
CASES = {
    "resting frame, average acceleration (reference)": ("paper-nonlinear-resting", {}),
    "moving frame, average acceleration": ("paper-nonlinear", {**THREE_SPANS, **AVERAGE_ACCELERATION, "integrator.divergence_limit": 1e3}),
    "moving frame, average acceleration, dt = 1 ms (paper's workaround)": (
        "paper-nonlinear", {**THREE_SPANS, **AVERAGE_ACCELERATION, "integrator.time_step": 0.001},
    ),
    "moving frame, average acceleration, raised damping (x5, the paper's other workaround)": (
        "paper-nonlinear",
        {**THREE_SPANS, **AVERAGE_ACCELERATION, "integrator.divergence_limit": 1e3, "catenary.carrier_wire.damping": 3.0,
         "catenary.contact_wire.damping": 1.0},
    ),
    "moving frame, generalized-alpha 0.7": ("paper-nonlinear", THREE_SPANS),
    DEFAULT: ("paper-nonlinear", {}),
}


def main(quick: bool = False, figure_dir: Path = FIGURES, write: bool = False) -> dict:
    duration = 4.0 if quick else 12.0
    out = {}
    results = {}
    for label, (name, overrides) in CASES.items():
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", crt.CatenaryWarning)
            scenario = crt.Scenario.builtin(name).with_overrides({"integrator.duration": duration, **overrides})
            r = crt.simulate(scenario, check=False, progress=False)
        a = r.summary()["active_set"]
        simulated = float(r.time[-1])
        passages = 6 * 60.0 * simulated / 60.0  # six droppers per 60 m span pass at 60 m/s
        row = {
            "status": r.status,
            "simulated_s": simulated,
            "switches_per_s": a["dropper_switches"] / simulated,
            "reversals_per_passage": a["dropper_switch_reversals"] / passages,
            "max_uplift_m": float(np.nanmax(r.contact_point_displacement)),
        }
        out[label] = row
        results[label] = r
    table = markdown(out, duration)
    print(table)
    if write:
        _generated.write(_generated.DOCS / "moving-frame.md", *BLOCK, table)
    plot(results, figure_dir=figure_dir)
    return out


def markdown(rows: dict, duration: float) -> str:
    lines = [
        f"| case ({duration:g} s) | switches / s | reversals (switch undone on the next step) per dropper passage | max uplift (mm) |",
        "|---|---|---|---|",
    ]
    for label, row in rows.items():
        status = "" if row["status"] == "complete" else f" ({row['status']} at {row['simulated_s']:.2f} s)"
        lines.append(
            f"| {label} | {row['switches_per_s']:.0f} | {row['reversals_per_passage']:.2f} | {1e3 * row['max_uplift_m']:.0f}{status} |"
        )
    return "\n".join(lines)


def plot(results: dict, figure_dir: Path = FIGURES) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = [k for k in results if k.startswith("moving")]
    labels = [labels[0], labels[-1]]
    fig, axes = plt.subplots(len(labels), 1, figsize=(10, 6), sharex=True, squeeze=False)
    for ax, label in zip(axes[:, 0], labels):
        r = results[label]
        slack = r.signals["dropper_slack"]
        pos = r.signals["dropper_position"] - r.signals["pantograph_position"][:, None]
        rows, cols = np.nonzero(slack > 0.5)
        ax.scatter(r.time[rows], pos[rows, cols], s=0.5, color="tab:red")
        ax.set_ylabel("slack dropper - pantograph (m)")
        ax.set_title(label)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    Path(figure_dir).mkdir(parents=True, exist_ok=True)
    fig.savefig(Path(figure_dir) / "dropper_slack_map.png", dpi=120)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--figures", type=Path, default=FIGURES, help="folder for the figure (default: docs/figures)")
    parser.add_argument("--write", action="store_true", help="update the generated table of docs/moving-frame.md")
    args = parser.parse_args()
    main(args.quick, figure_dir=args.figures, write=args.write)
