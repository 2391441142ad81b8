"""Slack droppers (the seed paper's Fig. 6 case, 200 N at 60 m/s): stability and chattering.

Counts dropper state switches and switches undone on the very next step (chattering) for the
resting-frame reference and the moving frame with average-acceleration Newmark (the scheme of the
seed paper and of the independent implementation quoted in the moving-frame issue) and with
generalized-alpha (our default there), and writes docs/figures/dropper_slack_map.png: where,
relative to the pantograph, droppers are slack over time.

    python examples/ex04_dropper_slackening.py            # 12 s runs (about 1 minute)
    python examples/ex04_dropper_slackening.py --quick    # 4 s runs
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import catenary_rt as crt

FIGURES = Path(__file__).resolve().parent.parent / "docs" / "figures"
CASES = {
    "resting frame, average acceleration (reference)": ("paper-nonlinear-resting", {}),
    "moving frame, average acceleration": (
        "paper-nonlinear",
        {"integrator.scheme": '"average_acceleration"', "integrator.spectral_radius": None, "integrator.divergence_limit": 1e3},
    ),
    "moving frame, average acceleration, dt = 1 ms (paper's workaround)": (
        "paper-nonlinear",
        {"integrator.scheme": '"average_acceleration"', "integrator.spectral_radius": None, "integrator.time_step": 0.001},
    ),
    "moving frame, average acceleration, raised damping (x5, the paper's other workaround)": (
        "paper-nonlinear",
        {
            "integrator.scheme": '"average_acceleration"',
            "integrator.spectral_radius": None,
            "integrator.divergence_limit": 1e3,
            "catenary.carrier_wire.damping": 3.0,
            "catenary.contact_wire.damping": 1.0,
        },
    ),
    "moving frame, generalized-alpha 0.7 (default)": ("paper-nonlinear", {}),
}


def main(quick: bool = False, figure_dir: Path = FIGURES) -> dict:
    duration = 4.0 if quick else 12.0
    out = {}
    results = {}
    print("| case | status | switches / s | reversals per dropper passage | max uplift (mm) |")
    print("|---|---|---|---|---|")
    for label, (name, overrides) in CASES.items():
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", crt.CatenaryWarning)
            r = crt.simulate(crt.Scenario.builtin(name).with_overrides({"integrator.duration": duration, **overrides}), check=False)
        a = r.summary()["active_set"]
        simulated = float(r.time[-1])
        passages = 6 * 60.0 * simulated / 60.0
        row = {
            "status": r.status,
            "switches_per_s": a["dropper_switches"] / simulated,
            "reversals_per_passage": a["dropper_switch_reversals"] / passages,
            "max_uplift_m": float(np.nanmax(r.contact_point_displacement)),
        }
        out[label] = row
        results[label] = r
        print(f"| {label} | {r.status} | {row['switches_per_s']:.0f} | {row['reversals_per_passage']:.2f} | {1e3 * row['max_uplift_m']:.0f} |")
    plot(results, figure_dir=figure_dir)
    return out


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
    args = parser.parse_args()
    main(args.quick, figure_dir=args.figures)
