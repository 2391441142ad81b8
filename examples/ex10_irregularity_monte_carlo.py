"""Monte Carlo over contact-wire irregularities: the EN 50318 line in the real-time moving frame at
300 km/h with a generated 1.6 mm RMS irregularity (wavelengths 2-50 m), one realisation per seed,
on Dask (catenary_rt.sweep); the spread of the contact-force statistics across realisations is
what a single run cannot tell.

Prints the table of docs/lines.md and keeps the study in out/irregularity_monte_carlo.zarr (run it
again: nothing is recomputed).

    python examples/ex10_irregularity_monte_carlo.py            # 16 seeds
    python examples/ex10_irregularity_monte_carlo.py --quick    # 4 seeds (the tests)
    python examples/ex10_irregularity_monte_carlo.py --write    # ... and update docs/lines.md
"""

from __future__ import annotations

import argparse
from pathlib import Path

import _generated
import numpy as np

import catenary_rt as crt
from catenary_rt.sweep import sweep

ROOT = Path(__file__).resolve().parent.parent
PAGE = _generated.DOCS / "lines.md"
BLOCK = ("ex10_irregularity_monte_carlo.py", "monte carlo table")
#: One-sided density of the deviation over spatial frequency (m^3): 2.5e-6 m^2 mean square.
SPECTRUM = {"wavelengths": [50.0, 10.0, 2.0], "densities": [2e-6, 8e-6, 8e-6], "seed": 0, "harmonics": 1024}
WINDOW = (240.0, 360.0)  # m: the EN 50318 evaluation spans 5 and 6
FIGURES = ("mean_contact_force_N", "standard_deviation_N", "actual_maximum_N", "actual_minimum_N")


def main(quick: bool = False, store: Path | None = None, workers: int | None = None, write: bool = False) -> dict:
    seeds = list(range(1, 5 if quick else 17))
    base = crt.Scenario.builtin("en50318-2002-moving").with_overrides({"catenary.irregularity": {"spectrum": SPECTRUM}})
    store = store or ROOT / "out" / ("irregularity_mc_quick.zarr" if quick else "irregularity_monte_carlo.zarr")
    study = sweep(base, {"catenary.irregularity.spectrum.seed": seeds}, store=store, window=WINDOW, workers=workers)
    smooth = crt.contact_statistics(crt.simulate(crt.Scenario.builtin("en50318-2002-moving"), progress=False), WINDOW)
    rows = {}
    for key in FIGURES:
        values = np.asarray(study[key].sel(pantograph=0), dtype=float)
        rows[key] = {"smooth": getattr(smooth, key), "mean": float(values.mean()), "std": float(values.std(ddof=1)),
                     "min": float(values.min()), "max": float(values.max())}
    table = markdown(rows, len(seeds))
    print(table)
    if write:
        if quick:
            raise SystemExit("--write needs the full study, not --quick")
        _generated.write(PAGE, *BLOCK, table)
    return rows


def markdown(rows: dict, realisations: int) -> str:
    names = {"mean_contact_force_N": "mean", "standard_deviation_N": "σ", "actual_maximum_N": "maximum",
             "actual_minimum_N": "minimum"}
    lines = [f"| contact force (N) | smooth line | {realisations} realisations: mean | spread (1 std) | lowest | highest |",
             "|---|---|---|---|---|---|"]
    for key, r in rows.items():
        lines.append(f"| {names[key]} | {r['smooth']:.1f} | {r['mean']:.1f} | {r['std']:.1f} | {r['min']:.1f} | {r['max']:.1f} |")
    return "\n".join(lines)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="4 seeds")
    parser.add_argument("--write", action="store_true", help="update the generated table of docs/lines.md")
    args = parser.parse_args()
    main(args.quick, write=args.write)
