"""Contact-force statistics of the built-in lines, and of a line of differing spans, with the EN 50318
pantograph in both frames: the resting-frame section (reference) and the real-time moving frame,
over the same line positions (two spans), with a figure of the contact force along them; and
convergence: the same statistics with the element length and the time step halved.

Writes docs/figures/line_frames.png and prints the tables of docs/lines.md.

    python examples/ex09_line_frames.py            # table and figure
    python examples/ex09_line_frames.py --write    # ... and update docs/lines.md's table
"""

from __future__ import annotations

from pathlib import Path

import _generated
import numpy as np

import catenary_rt as crt
from catenary_rt.contact import lowpass

FIGURES = _generated.FIGURES
PAGE = _generated.DOCS / "lines.md"
BLOCK = ("ex09_line_frames.py", "frames table")
CONVERGENCE_BLOCK = ("ex09_line_frames.py", "convergence table")
#: Halved element length (m) and time step (s) of the 55 m presets (0.25 m, 0.5 ms).
REFINED = {"mesh.target_element_length": 0.125, "integrator.time_step": 0.00025}
#: A generated contact-wire irregularity: 5 mm RMS over wavelengths 2-50 m (docs/lines.md).
IRREGULARITY = {"catenary.irregularity": {"spectrum": {
    "wavelengths": [50.0, 10.0, 2.0], "densities": [2e-5, 8e-5, 8e-5], "seed": 3, "harmonics": 1024}}}
#: Five 2 kg hard spots over the EN 50318 evaluation spans (line positions, m).
HARD_SPOTS = {"catenary.irregularity": {"hard_spots": [
    {"position": x, "mass": 2.0} for x in (257.0, 281.5, 300.0, 318.0, 342.7)]}}


def _dropper_positions(length: float) -> list[float]:
    """Nine droppers from 5 m after the mast to 5 m before the next, evenly spaced (m)."""
    return [5.0 + i * (length - 10.0) / 8 for i in range(9)]


#: A line of twelve differing spans (720 m) with the EN 50318:2002 wires: spans of 54 to 66 m, a
#: low bridge lowering supports 5 and 6 by 0.2 m with a system height of 0.9 m (0.05 m at supports
#: 4 and 7), hinged steady arms (1 m, 1 kg/m, 0.5 kg clamp, 2000 N/m) and the 5 mm irregularity.
#: Every value beyond the preset's is an assumption, made to exercise the line description.
SPAN_LENGTHS = (60.0, 60.0, 57.0, 63.0, 54.0, 66.0, 60.0, 60.0, 63.0, 57.0, 60.0, 60.0)
BRIDGE = {4: {"contact_wire_height": -0.05}, 5: {"contact_wire_height": -0.2, "encumbrance": 0.9},
          6: {"contact_wire_height": -0.2, "encumbrance": 0.9}, 7: {"contact_wire_height": -0.05}}
LINE_OF_SPANS = {
    "catenary.line": {"spans": [
        {"length": length, **({} if length == 60.0 else {"dropper_positions": _dropper_positions(length)}),
         **BRIDGE.get(k, {})} for k, length in enumerate(SPAN_LENGTHS)]},
    "catenary.spans": None,
    "catenary.steady_arm": {"mass": 0.0, "arm_length": 1.0, "arm_mass_per_length": 1.0, "arm_clamp_mass": 0.5,
                            "stiffness": 2000.0},
    # From 120 m (the moving domain's 114 m half-length on the line) to 430 m.
    "load.start_position": 120.0, "integrator.duration": 3.72,
    **IRREGULARITY,
}
#: The Re330-like presets' stitch wire (an assumption on the EN 50318 wires: 18 m, 3.5 kN).
STITCH_WIRE = {"length": 18.0, "tension": 3500.0, "mass_per_length": 0.31, "clamp_mass": 0.2}
#: Line: (resting preset, moving preset, evaluated line positions (m): two central spans, overrides).
LINES = {
    "EN 50318:2002 (60 m)": ("en50318-2002", "en50318-2002-moving", (240.0, 360.0), {}),
    "EN 50318:2002, 5 mm irregularity": ("en50318-2002", "en50318-2002-moving", (240.0, 360.0), IRREGULARITY),
    "EN 50318:2002, five 2 kg hard spots": ("en50318-2002", "en50318-2002-moving", (240.0, 360.0), HARD_SPOTS),
    "simple 55 m": ("simple-55m", "simple-55m-moving", (275.0, 385.0), {}),
    "line of differing spans, low bridge, hinged arms, 5 mm irregularity":
        ("en50318-2002", "en50318-2002-moving", (294.0, 420.0), LINE_OF_SPANS),
    "the same line with 18 m stitch wires": ("en50318-2002", "en50318-2002-moving", (294.0, 420.0),
                                             {**LINE_OF_SPANS, "catenary.stitch_wire": STITCH_WIRE}),
    "Re330-like, 18 m stitch wires (65 m)": ("re330-stitched", "re330-stitched-moving", (260.0, 390.0), {}),
    "Re330-like, no stitch wires": ("re330-stitched", "re330-stitched-moving", (260.0, 390.0),
                                    {"catenary.stitch_wire": None}),
    "Re330-like, 18 m stitch wires, 5 mm irregularity": ("re330-stitched", "re330-stitched-moving", (260.0, 390.0),
                                                          IRREGULARITY),
}
#: The lines whose convergence is shown.
CONVERGED = ("simple 55 m", "line of differing spans, low bridge, hinged arms, 5 mm irregularity",
             "Re330-like, 18 m stitch wires (65 m)")


def run(name: str, window: tuple[float, float], overrides: dict | None = None) -> tuple[crt.Result, dict]:
    result = crt.simulate(crt.Scenario.builtin(name).with_overrides(overrides or {}), progress=False)
    return result, crt.contact_statistics(result, window).as_dict()


def markdown(rows: dict) -> str:
    lines = [
        "| line | frame | DOF | mean (N) | σ (N) | max (N) | min (N) | support uplift max (mm) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for line, frames in rows.items():
        for frame, (dof, s) in frames.items():
            lines.append(
                f"| {line} | {frame} | {dof} | {s['mean_contact_force_N']:.1f} | {s['standard_deviation_N']:.2f} "
                f"| {s['actual_maximum_N']:.1f} | {s['actual_minimum_N']:.1f} | {s['maximum_support_uplift_mm']:.1f} |"
            )
        (_, r), (_, m) = frames["resting"], frames["moving"]
        lines.append(
            f"| {line} | moving − resting | | {m['mean_contact_force_N'] - r['mean_contact_force_N']:+.2f} "
            f"| {100 * (m['standard_deviation_N'] / r['standard_deviation_N'] - 1):+.1f} % | | | |"
        )
    return "\n".join(lines)


FIGURES_OF = (("mean_contact_force_N", "mean"), ("standard_deviation_N", "σ"), ("actual_maximum_N", "max"),
              ("actual_minimum_N", "min"))


def convergence_markdown(rows: dict) -> str:
    lines = ["| line | frame | " + " | ".join(f"{label} (N): base, refined, change" for _, label in FIGURES_OF) + " |",
             "|---|---|" + "---|" * len(FIGURES_OF)]
    for (line, frame), (base, refined) in rows.items():
        cells = [f"{base[k]:.2f}, {refined[k]:.2f}, {100 * (refined[k] / base[k] - 1):+.2f} %" for k, _ in FIGURES_OF]
        lines.append(f"| {line} | {frame} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def convergence() -> dict:
    """The converged lines at their mesh and step, and with both halved: {(line, frame): (base, refined)}."""
    out = {}
    for line in CONVERGED:
        resting, moving, window, overrides = LINES[line]
        for frame, name in (("resting", resting), ("moving", moving)):
            out[(line, frame)] = (run(name, window, overrides)[1], run(name, window, {**overrides, **REFINED})[1])
    return out


def figure(results: dict, path: Path) -> Path:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 3.2 * len(results)))
    axes = fig.subplots(len(results), 1, squeeze=False)[:, 0]
    for ax, (line, (window, frames)) in zip(axes, results.items()):
        for frame, result in frames.items():
            x = np.asarray(result.pantograph_position)
            force = lowpass(np.asarray(result.contact_force, dtype=float).reshape(len(x), -1)[:, 0],
                            float(result.time[1] - result.time[0]))
            inside = (x >= window[0]) & (x <= window[1])
            ax.plot(x[inside], force[inside], lw=1.0, label=f"{frame} frame")
        ax.set_title(f"{line}: contact force, 20 Hz low-pass", fontsize=9)
        ax.set_ylabel("contact force (N)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1].set_xlabel("line position (m)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    return path


def main(figure_dir: Path = FIGURES, write: bool = False) -> dict:
    rows, results = {}, {}
    for line, (resting, moving, window, overrides) in LINES.items():
        rows[line], results[line] = {}, (window, {})
        for frame, name in (("resting", resting), ("moving", moving)):
            result, stats = run(name, window, overrides)
            rows[line][frame] = (int(result.statistics["dof"]), stats)
            results[line][1][frame] = result
    table = markdown(rows)
    print(table)
    figure(results, figure_dir / "line_frames.png")
    refinement = convergence()
    refined_table = convergence_markdown(refinement)
    print(refined_table)
    if write:
        _generated.write(PAGE, *BLOCK, table)
        _generated.write(PAGE, *CONVERGENCE_BLOCK, refined_table)
    return {"frames": rows, "convergence": refinement}


if __name__ == "__main__":
    _generated.command_line(__doc__, main, PAGE)
