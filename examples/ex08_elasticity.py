"""Static elasticity of the built-in lines, and of a Re330-like stitched line with and without its
stitch wires: the contact wire's uplift per newton along a span under the static uplift force, its
extremes and uniformity coefficient (catenary_rt.elasticity).

Writes docs/figures/elasticity.png and prints the table of docs/lines.md.

    python examples/ex08_elasticity.py            # table and figure
    python examples/ex08_elasticity.py --write    # ... and update docs/lines.md's table
"""

from __future__ import annotations

from pathlib import Path

import _generated

import catenary_rt as crt

FIGURES = _generated.FIGURES
PAGE = _generated.DOCS / "lines.md"
BLOCK = ("ex08_elasticity.py", "elasticity table")
#: The lines of the table: built-in scenario and the force they are evaluated with (N).
LINES = {"paper-linear": 100.0, "en50318-2002-moving": 120.0, "simple-55m-moving": 120.0}


def stitched_lines() -> dict[str, crt.Scenario]:
    """The Re330-like preset as given, and the same line with its droppers on the messenger."""
    line = crt.Scenario.builtin("re330-stitched")
    return {"Re330-like, 18 m stitch wires": line,
            "Re330-like, no stitch wires": line.with_overrides({"catenary.stitch_wire": None})}


def markdown(profiles: dict[str, crt.Elasticity]) -> str:
    rows = [
        "| line | force (N) | max (mm/N) | at (m) | min (mm/N) | at (m) | mean (mm/N) | uniformity | slack droppers at most |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, p in profiles.items():
        s = p.summary()
        rows.append(
            f"| {name} | {s['uplift_force_N']:g} | {s['elasticity_max_mm_per_N']:.3f} | {s['position_of_max_m']:.1f} "
            f"| {s['elasticity_min_mm_per_N']:.3f} | {s['position_of_min_m']:.1f} | {s['elasticity_mean_mm_per_N']:.3f} "
            f"| {s['uniformity_percent']:.1f} % | {int(p.slack_droppers.max())} |"
        )
    return "\n".join(rows)


def figure(profiles: dict[str, crt.Elasticity], path: Path) -> Path:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 3.6))
    ax = fig.subplots()
    for name, p in profiles.items():
        ax.plot(p.positions, 1e3 * p.elasticity, lw=1.2, label=f"{name}, {p.uplift_force:g} N, span {p.masts[-1]:g} m")
    ax.set_xlabel("position from the mast (m)")
    ax.set_ylabel("static elasticity (mm/N)")
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower center")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    return path


def main(figure_dir: Path = FIGURES, write: bool = False) -> dict[str, crt.Elasticity]:
    profiles = {name: crt.elasticity(name, force=force, spacing=0.25) for name, force in LINES.items()}
    profiles.update({name: crt.elasticity(s, force=120.0, spacing=0.25) for name, s in stitched_lines().items()})
    table = markdown(profiles)
    print(table)
    figure(profiles, figure_dir / "elasticity.png")
    if write:
        _generated.write(PAGE, *BLOCK, table)
    return profiles


if __name__ == "__main__":
    _generated.command_line(__doc__, main, PAGE)
