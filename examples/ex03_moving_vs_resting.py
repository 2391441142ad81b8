"""Moving (real-time) frame against the resting-frame reference: the seed paper's Fig. 5 and 6 study.

Prints a markdown table (RMS difference, lag, DOF, dropper switches) for the linear and the
slack-dropper case: the preset as shipped (one span with long absorbing layers), and Table I's
ends (a 24 m sponge pair) at one, two and three spans of interior, the truncation study. Checks
the reference's own convergence (halving element length and time step), and writes
docs/figures/moving_vs_resting.png (the preset's run).

    python examples/ex03_moving_vs_resting.py            # full study (about 2 minutes)
    python examples/ex03_moving_vs_resting.py --write    # ... and update docs/moving-frame.md's tables
    python examples/ex03_moving_vs_resting.py --quick    # the preset only, no refinement
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import _generated
import catenary_rt as crt
from catenary_rt.compare import agreement

BLOCK = ("ex03_moving_vs_resting.py", "agreement study")

FIGURES = Path(__file__).resolve().parent.parent / "docs" / "figures"
WINDOW = (2.0, 12.0)
SIGNAL = {"outputs.signals": ["contact_point_displacement"]}


def reference(kind: str, refined: bool = False) -> crt.Result:
    overrides = dict(SIGNAL)
    if refined:
        overrides.update({"mesh.target_element_length": 0.15, "integrator.time_step": 0.00125, "outputs.sample_interval": 0.0025})
    return crt.simulate(crt.Scenario.builtin(f"paper-{kind}-resting").with_overrides(overrides))


#: The runs of the table: (key of the returned figures, ends, interior m, overrides of the preset).
#: The preset's own first.
DEFAULT = "the preset's: 120 m layers of 0.5 m, outer 40 m bare"
RUNS = [("default", DEFAULT, 60.0, {})] + [
    (f"table_i_{interior:g}m", "Table I's: 24 m pair", interior, {**crt.TABLE_I_ENDS, "moving_frame.interior_length": interior})
    for interior in (60.0, 120.0, 180.0)]


def moving(kind: str, overrides: dict) -> crt.Result:
    return crt.simulate(crt.Scenario.builtin(f"paper-{kind}").with_overrides({**overrides, **SIGNAL}))


def span_to_span(result: crt.Result, span_time: float = 1.0) -> list[float]:
    """RMS difference of each span passage's contact-point history to the one before (relative to
    its RMS): how fast the start-up transient dies out."""
    t, z = result.time, result.contact_point_displacement
    passages = [z[(t >= k * span_time) & (t < (k + 1) * span_time)] for k in range(int(t[-1] / span_time))]
    n = min(len(p) for p in passages)
    return [float(np.sqrt(np.mean((b[:n] - a[:n]) ** 2)) / np.sqrt(np.mean(b[:n] ** 2))) for a, b in zip(passages, passages[1:])]


def main(quick: bool = False, figure_dir: Path = FIGURES, write: bool = False) -> dict:
    runs = RUNS[:1] if quick else RUNS
    rows = []
    figures = {}
    results = {}
    for kind in ("linear", "nonlinear"):
        ref = reference(kind)
        results[kind] = {"reference": ref}
        fine = None
        if not quick:
            fine = reference(kind, refined=True)
            conv = agreement(ref.time, fine.contact_point_displacement, ref.contact_point_displacement, WINDOW)
            figures[f"{kind}_reference_change_on_refinement"] = conv.relative_rms_difference
        for key, ends, interior, overrides in runs:
            mov = moving(kind, overrides)
            a = agreement(ref.time, ref.contact_point_displacement, mov.contact_point_displacement, WINDOW)
            s = mov.summary()
            rows.append((kind, ends, interior, s["dof"], a, s["active_set"]))
            figures[f"{kind}_{key}"] = a.relative_rms_difference
            results[kind][key] = mov
            if fine is not None:
                b = agreement(ref.time, fine.contact_point_displacement, mov.contact_point_displacement, WINDOW)
                figures[f"{kind}_{key}_vs_refined_reference"] = b.relative_rms_difference
                figures[f"{kind}_{key}_vs_refined_reference_lag"] = b.lag_samples
    names = {"linear": "linear, 100 N", "nonlinear": "slack, 200 N"}
    lines = ["| case | domain ends | interior (m) | DOF | RMS difference | lag (steps) | dropper switches / s |",
             "|---|---|---|---|---|---|---|"]
    for kind, ends, interior, dof, a, act in rows:
        lines.append(f"| {names[kind]} | {ends} | {interior:g} | {dof} | {100 * a.relative_rms_difference:.2f} % | "
                     f"{a.lag_samples} | {act['dropper_switches'] / 12.0:.0f} |")
    figures["table"] = "\n".join(lines)
    if not quick:
        lines += [
            "",
            "| case | reference RMS (mm) | reference change when h and dt are halved | the preset vs the refined reference "
            "| Table I's ends, three spans, vs the refined reference |",
            "|---|---|---|---|---|",
        ]
        for kind in ("linear", "nonlinear"):
            ref_rms = next(a.reference_rms for k, _, _, _, a, _ in rows if k == kind)
            versus = lambda key: (f"{100 * figures[f'{kind}_{key}_vs_refined_reference']:.2f} % "
                                  f"(lag {figures[f'{kind}_{key}_vs_refined_reference_lag']})")
            lines.append(f"| {names[kind]} | {1e3 * ref_rms:.0f} | {100 * figures[f'{kind}_reference_change_on_refinement']:.2f} % "
                         f"| {versus('default')} | {versus('table_i_180m')} |")
        periodic = span_to_span(results["linear"]["default"])
        lines += ["", "Span-to-span change of the preset's linear run's contact-point history (passage k against k - 1, "
                  "k = 2..12): " + ", ".join(f"{100 * d:.1f} %" for d in periodic) + "."]
    table = "\n".join(lines)
    print(table)
    if write:
        if quick:
            raise SystemExit("--write needs the full study, not --quick")
        _generated.write(_generated.DOCS / "moving-frame.md", *BLOCK, table)
    plot(results, figure_dir=figure_dir)
    return figures


def plot(results: dict, figure_dir: Path = FIGURES) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True)
    for ax, kind, title in zip(axes, ("linear", "nonlinear"), ("two-sided droppers, 100 N", "slack droppers, 200 N")):
        ref = results[kind]["reference"]
        mov = results[kind]["default"]
        ax.plot(ref.time, 1e3 * ref.contact_point_displacement, color="0.6", lw=1.6, label="resting frame, 34 spans")
        ax.plot(mov.time, 1e3 * mov.contact_point_displacement, color="tab:red", lw=0.9, label="moving frame, one-span interior (the preset)")
        ax.set_ylabel("uplift (mm)")
        ax.set_title(f"Table I catenary at 60 m/s, {title}")
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right")
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    Path(figure_dir).mkdir(parents=True, exist_ok=True)
    fig.savefig(Path(figure_dir) / "moving_vs_resting.png", dpi=120)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--figures", type=Path, default=FIGURES, help="folder for the figure (default: docs/figures)")
    parser.add_argument("--write", action="store_true", help="update the generated tables of docs/moving-frame.md")
    args = parser.parse_args()
    main(args.quick, figure_dir=args.figures, write=args.write)
