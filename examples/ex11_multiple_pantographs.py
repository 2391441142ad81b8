"""Multiple operation: the trailing pantograph against the leading one as the spacing changes, at
the EN 50318 speeds, in the real-time moving frame (the EN 50318:2002 catenary and pantograph,
two pantographs of the same design); each pantograph evaluated over the two central spans of its
section (docs/validation/en50318.md) with the standard's 20 Hz filter, and a single pantograph
at the same speed beside them: what one sub-domain per pantograph would give the trailing one.

Writes docs/figures/pantograph_spacing.png and prints the table of docs/pantographs.md.

    python examples/ex11_multiple_pantographs.py            # table and figure
    python examples/ex11_multiple_pantographs.py --write    # ... and update docs/pantographs.md's table
"""

from __future__ import annotations

from pathlib import Path

import _generated

import catenary_rt as crt
from catenary_rt.validation import en50318

FIGURES = _generated.FIGURES
PAGE = _generated.DOCS / "pantographs.md"
BLOCK = ("ex11_multiple_pantographs.py", "spacing table")
PRESET = "en50318-2002-two-pantographs-moving"
SINGLE = "en50318-2002-moving"
SPEEDS_KMH = (250, 300)
#: Spacings (m): coupled units (50-100 m) to well past the high-speed lines' 200 m.
SPACINGS_M = (50.0, 100.0, 200.0, 300.0, 400.0, 600.0)


def two_pantographs(speed_kmh: int, spacing: float) -> tuple[int, list[crt.ContactStatistics]]:
    """DOF and the statistics of both pantographs (leading first) at one speed and spacing: the
    trailing one starts at the first mast, the leading one ``spacing`` ahead."""
    base = crt.Scenario.builtin(PRESET).with_overrides({"pantograph.trailing": [{"distance": spacing}],
                                                         "load.start_position": spacing})
    result, statistics = en50318.run(speed_kmh, base)
    return int(result.statistics["dof"]), statistics


def single(speed_kmh: int) -> crt.ContactStatistics:
    return en50318.run(speed_kmh, crt.Scenario.builtin(SINGLE))[1][0]


def rows(speeds=SPEEDS_KMH, spacings=SPACINGS_M) -> list[dict]:
    out = []
    for speed in speeds:
        alone = single(speed)
        for spacing in spacings:
            dof, (leading, trailing) = two_pantographs(speed, spacing)
            out.append({"speed_kmh": speed, "spacing_m": spacing, "dof": dof, "leading": leading.as_dict(),
                        "trailing": trailing.as_dict(), "single": alone.as_dict()})
    return out


def markdown(table: list[dict]) -> str:
    lines = [
        "| speed (km/h) | spacing (m) | DOF | σ leading (N) | σ trailing (N) | trailing / leading | σ single (N) "
        "| mean trailing (N) | min trailing (N) | max trailing (N) | loss of contact trailing (%) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in table:
        lead, trail, alone = r["leading"], r["trailing"], r["single"]
        lines.append(
            f"| {r['speed_kmh']} | {r['spacing_m']:.0f} | {r['dof']} | {lead['standard_deviation_N']:.1f} "
            f"| {trail['standard_deviation_N']:.1f} | {trail['standard_deviation_N'] / lead['standard_deviation_N']:.2f} "
            f"| {alone['standard_deviation_N']:.1f} | {trail['mean_contact_force_N']:.1f} "
            f"| {trail['actual_minimum_N']:.1f} | {trail['actual_maximum_N']:.1f} "
            f"| {trail['loss_of_contact_percent']:.2f} |"
        )
    return "\n".join(lines)


def figure(table: list[dict], path: Path) -> Path:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7, 3.6))
    ax = fig.subplots()
    for speed in sorted({r["speed_kmh"] for r in table}):
        these = [r for r in table if r["speed_kmh"] == speed]
        x = [r["spacing_m"] for r in these]
        line, = ax.plot(x, [r["trailing"]["standard_deviation_N"] for r in these], "o-", label=f"trailing, {speed} km/h")
        ax.plot(x, [r["leading"]["standard_deviation_N"] for r in these], "s--", color=line.get_color(),
                label=f"leading, {speed} km/h")
        ax.axhline(these[0]["single"]["standard_deviation_N"], color=line.get_color(), lw=0.8, ls=":",
                   label=f"one pantograph, {speed} km/h")
    ax.set_xlabel("pantograph spacing (m)")
    ax.set_ylabel("σ of the contact force, 20 Hz (N)")
    ax.set_title("EN 50318:2002 catenary, two pantographs (moving frame)", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    return path


def main(figure_dir: Path = FIGURES, write: bool = False) -> list[dict]:
    table = rows()
    text = markdown(table)
    print(text)
    figure(table, figure_dir / "pantograph_spacing.png")
    if write:
        _generated.write(PAGE, *BLOCK, text)
    return table


if __name__ == "__main__":
    _generated.command_line(__doc__, main, PAGE)
