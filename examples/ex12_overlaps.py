"""Overlaps between tension sections: the EN 50318:2002 pantograph at 300 km/h over the
en50318-2002-tension-sections line (three sections, two three-span overlaps), resting frame. The
contact force's shares on each section's wire along both overlaps, their sum, and its statistics
(20 Hz low-pass, as the standard's) over the spans before, through and after each overlap.

Writes docs/figures/overlap_transfer.png and prints the table of docs/overlaps.md.

    python examples/ex12_overlaps.py            # table and figure
    python examples/ex12_overlaps.py --write    # ... and update docs/overlaps.md's table
"""

from __future__ import annotations

from pathlib import Path

import _generated
import numpy as np

import catenary_rt as crt
from catenary_rt.contact import lowpass

FIGURES = _generated.FIGURES
PAGE = _generated.DOCS / "overlaps.md"
BLOCK = ("ex12_overlaps.py", "overlap table")
PRESET = "en50318-2002-tension-sections"
#: (label, line positions (m)): the plain wire before, each overlap's outer and middle spans, after.
WINDOWS = (
    ("section 1, plain wire", (180.0, 300.0)),
    ("overlap 1, first span", (300.0, 360.0)),
    ("overlap 1, middle span (hand-over at 390 m)", (360.0, 420.0)),
    ("overlap 1, last span", (420.0, 480.0)),
    ("section 2, plain wire", (480.0, 600.0)),
    ("overlap 2, middle span (hand-over at 690 m)", (660.0, 720.0)),
    ("section 3, plain wire", (780.0, 900.0)),
)


def run(duration: float | None = None) -> crt.Result:
    scenario = crt.Scenario.builtin(PRESET)
    if duration is not None:
        scenario = scenario.with_overrides({"integrator.duration": duration})
    return crt.simulate(scenario, progress=False)


def rows(result: crt.Result, windows=WINDOWS) -> list[dict]:
    x = np.asarray(result.pantograph_position, dtype=float)
    dt = float(result.time[1] - result.time[0])
    total = np.asarray(result.contact_force, dtype=float).reshape(len(x), -1)[:, 0]
    shares = np.asarray(result.signals["contact_force_by_section"], dtype=float).reshape(len(x), -1)
    filtered = lowpass(total, dt)
    out = []
    for label, (lo, hi) in windows:
        inside = (x >= lo) & (x < hi)
        both = inside & ((shares > 0.0).sum(axis=1) > 1)
        out.append({
            "window": label, "from_m": lo, "to_m": hi,
            "mean_N": float(filtered[inside].mean()), "sigma_N": float(filtered[inside].std()),
            "min_N": float(filtered[inside].min()), "max_N": float(filtered[inside].max()),
            "raw_min_N": float(total[inside].min()),
            "loss_percent": 100.0 * float(np.mean(total[inside] <= 0.0)),
            "both_wires_m": float(both.sum()) * float(np.median(np.diff(x))),
            "shares_N": [float(v) for v in shares[inside].mean(axis=0)],
        })
    return out


def markdown(table: list[dict]) -> str:
    lines = ["| spans | line positions (m) | mean (N) | σ (N) | min (N) | max (N) | raw min (N) | loss of contact (%) "
             "| both wires touched (m) | mean share per section (N) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in table:
        shares = ", ".join(f"{v:.1f}" for v in r["shares_N"])
        lines.append(
            f"| {r['window']} | {r['from_m']:.0f}–{r['to_m']:.0f} | {r['mean_N']:.1f} | {r['sigma_N']:.1f} | {r['min_N']:.1f} "
            f"| {r['max_N']:.1f} | {r['raw_min_N']:.1f} | {r['loss_percent']:.2f} | {r['both_wires_m']:.1f} | {shares} |"
        )
    return "\n".join(lines)


def figure(result: crt.Result, path: Path) -> Path:
    from matplotlib.figure import Figure

    x = np.asarray(result.pantograph_position, dtype=float)
    dt = float(result.time[1] - result.time[0])
    total = lowpass(np.asarray(result.contact_force, dtype=float).reshape(len(x), -1)[:, 0], dt)
    shares = np.asarray(result.signals["contact_force_by_section"], dtype=float).reshape(len(x), -1)
    fig = Figure(figsize=(9, 6))
    axes = fig.subplots(2, 1)
    for ax, (lo, hi) in zip(axes, ((290.0, 490.0), (590.0, 790.0))):
        inside = (x >= lo) & (x <= hi)
        for k in range(shares.shape[1]):
            if shares[inside, k].any():
                ax.plot(x[inside], shares[inside, k], lw=0.8, label=f"section {k + 1}'s wire (raw)")
        ax.plot(x[inside], total[inside], "k", lw=1.2, label="sum, 20 Hz low-pass")
        ax.set_ylabel("contact force (N)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_title("Overlaps of en50318-2002-tension-sections at 300 km/h (resting frame)", fontsize=9)
    axes[-1].set_xlabel("line position (m)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    return path


def main(figure_dir: Path = FIGURES, write: bool = False) -> list[dict]:
    result = run()
    table = rows(result)
    text = markdown(table)
    print(text)
    figure(result, figure_dir / "overlap_transfer.png")
    if write:
        _generated.write(PAGE, *BLOCK, text)
    return table


if __name__ == "__main__":
    _generated.command_line(__doc__, main, PAGE)
