"""Sponge-layer reflection coefficient vs frequency in the moving frame (1-20 Hz).

Writes docs/figures/sponge_reflection.png and prints a markdown table of the energy reflection
coefficient of Table I's pair of layers, the schema's default (L = 24 m; trailing beta_max =
40 kg/(s m), n = 1.5; leading beta_max = 90 kg/(s m), n = 3.5), and alternatives. The paper
presets' longer layers are measured in tools/domain_ends_study.py.
Method: examples/_sponge.py (broadband force pulse, difference against a 1.5 km domain).

    python examples/ex05_sponge_reflection.py            # all layers (about 1 minute)
    python examples/ex05_sponge_reflection.py --write    # ... and update docs/moving-frame.md's table
    python examples/ex05_sponge_reflection.py --quick    # default layer only
    python examples/ex05_sponge_reflection.py --scan     # equal layers over a grid (a few minutes)
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import _generated
from _sponge import Sponge, reflection_spectrum

FIGURES = Path(__file__).resolve().parent.parent / "docs" / "figures"
DEFAULT = Sponge(length=24.0, damping=40.0, exponent=1.5, leading_damping=90.0, leading_exponent=3.5)
ALTERNATIVES = [
    Sponge(length=24.0, damping=60.0, exponent=2.5),
    Sponge(length=24.0, damping=20.0, exponent=2.0),
    Sponge(length=24.0, damping=200.0, exponent=2.0),
    Sponge(length=24.0, damping=60.0, exponent=1.0),
    Sponge(length=24.0, damping=60.0, exponent=2.5, variant="material"),
    Sponge(length=12.0, damping=120.0, exponent=2.5),
    Sponge(length=48.0, damping=30.0, exponent=2.5),
    # The best equal pair of the --scan grid, and pairs near the default:
    Sponge(length=24.0, damping=67.0, exponent=3.0),
    Sponge(length=24.0, damping=40.0, exponent=1.5, leading_damping=80.0, leading_exponent=3.0),
    Sponge(length=24.0, damping=40.0, exponent=1.5, leading_damping=70.0, leading_exponent=3.0),
    Sponge(length=24.0, damping=35.0, exponent=1.25, leading_damping=90.0, leading_exponent=3.0),
]
#: --scan: equal layers on both sides over this grid, both variants.
SCAN_DAMPING = (20.0, 30.0, 40.0, 50.0, 60.0, 67.0, 80.0, 100.0, 150.0, 200.0, 300.0, 400.0)
SCAN_EXPONENT = (1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0)
TABLE_FREQUENCIES = [1.0, 1.5, 2.0, 3.0, 5.0, 10.0, 20.0]
BLOCK = ("ex05_sponge_reflection.py", "sponge reflection study")


def main(quick: bool = False, figure_dir: Path = FIGURES, write: bool = False) -> dict:
    sponges = [DEFAULT] if quick else [DEFAULT, *ALTERNATIVES]
    freq, spectra = reflection_spectrum(sponges)
    band = (freq >= 2.0) & (freq <= 20.0)
    lines = [
        "| layer | " + " | ".join(f"{f:g} Hz" for f in TABLE_FREQUENCIES) + " | max 2-20 Hz |",
        "|---|" + "---|" * (len(TABLE_FREQUENCIES) + 1),
    ]
    summary = {}
    for s in sponges:
        r = spectra[s.label]
        at = [r[np.argmin(np.abs(freq - f))] for f in TABLE_FREQUENCIES]
        worst = float(r[band].max())
        summary[s.label] = {"max_2_20_Hz": worst, "at": dict(zip(TABLE_FREQUENCIES, map(float, at)))}
        label = s.label + (" (Table I's pair, the schema default)" if s is DEFAULT else "")
        lines.append(f"| {label} | " + " | ".join(f"{100 * x:.2f} %" for x in at) + f" | {100 * worst:.2f} % at {freq[band][np.argmax(r[band])]:.2f} Hz |")
    table = "\n".join(lines)
    summary["table"] = table
    print(table)
    if write:
        if quick:
            raise SystemExit("--write needs the full study (all layers), not --quick")
        _generated.write(_generated.DOCS / "moving-frame.md", *BLOCK, table + "\n\n(Rows after the first: the same layer on both sides.)")
    plot(freq, spectra, sponges, figure_dir=figure_dir)
    return summary


def plot(freq, spectra, sponges, figure_dir: Path = FIGURES) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 4.5))
    keep = (freq >= 0.8) & (freq <= 22)
    for i, s in enumerate(sponges):
        ax.semilogy(freq[keep], 100 * spectra[s.label][keep], lw=2.0 if i == 0 else 0.9, label=s.label + (" (Table I's pair)" if i == 0 else ""))
    ax.axhline(1.0, color="k", lw=0.8, ls="--")
    ax.axvspan(2, 20, color="0.95", zorder=0)
    ax.set_xlabel("frequency in the moving frame (Hz)")
    ax.set_ylabel("reflected energy (%)")
    ax.set_ylim(1e-3, 300)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title("Sponge layers, Table I contact wire at 60 m/s")
    fig.tight_layout()
    Path(figure_dir).mkdir(parents=True, exist_ok=True)
    fig.savefig(Path(figure_dir) / "sponge_reflection.png", dpi=120)


def scan() -> None:
    """The best equal pair of layers (L = 24 m) over the grid, for each variant."""
    for variant in ("frame", "material"):
        sponges = [DEFAULT] + [
            Sponge(length=24.0, damping=d, exponent=n, variant=variant) for d in SCAN_DAMPING for n in SCAN_EXPONENT
        ]
        freq, spectra = reflection_spectrum(sponges)
        band = (freq >= 2.0) & (freq <= 20.0)
        worst = {s.label: float(spectra[s.label][band].max()) for s in sponges[1:]}
        best = min(worst, key=worst.get)
        print(f"{variant}: best equal pair over {len(worst)}: {best}, {100 * worst[best]:.2f} % max over 2-20 Hz")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--figures", type=Path, default=FIGURES, help="folder for the figure (default: docs/figures)")
    parser.add_argument("--write", action="store_true", help="update the generated table of docs/moving-frame.md")
    parser.add_argument("--scan", action="store_true", help="only the scan of equal layers")
    args = parser.parse_args()
    if args.scan:
        scan()
    else:
        main(args.quick, figure_dir=args.figures, write=args.write)
