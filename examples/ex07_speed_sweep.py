"""Contact-force standard deviation and maximum against speed, for two static uplift forces: a
parameter study on Dask (catenary_rt.sweep) over the EN 50318 reference model in the real-time
moving frame, evaluated over the standard's window (spans 5 and 6, 240-360 m).

Writes docs/figures/speed_sweep.png, prints the table, and keeps the study in out/speed_sweep.zarr
(run it again: nothing is recomputed; interrupt it: it resumes).

    python examples/ex07_speed_sweep.py            # 7 speeds from 200 to 320 km/h x 2 forces
    python examples/ex07_speed_sweep.py --quick    # 3 speeds (the tests)
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import catenary_rt as crt
from catenary_rt.sweep import sweep
from catenary_rt.validation import en50318

ROOT = Path(__file__).resolve().parent.parent
FIGURES = ROOT / "docs" / "figures"
UPLIFT_N = [100.0, 130.0]


def main(quick: bool = False, figure_dir: Path = FIGURES, store: Path | None = None, workers: int | None = None) -> dict:
    speeds_kmh = [200.0, 260.0, 320.0] if quick else [float(v) for v in np.linspace(200.0, 320.0, 7)]
    base = crt.Scenario.builtin("en50318-2002-moving")
    # The run covers the window at the slowest speed (the duration is a scenario key like any other:
    # here fixed, the window is the same line positions at every speed).
    duration = en50318.evaluation(base).run_end_m / (min(speeds_kmh) / 3.6)
    base = base.with_overrides({"integrator.duration": duration})
    store = store or ROOT / "out" / ("speed_sweep_quick.zarr" if quick else "speed_sweep.zarr")
    study = sweep(base, {"load.speed": [v / 3.6 for v in speeds_kmh], "pantograph.static_uplift_force": UPLIFT_N},
                  store=store, window=en50318.EVALUATION_WINDOW_M, workers=workers)
    sigma = study["standard_deviation_N"].sel(pantograph=0)
    maximum = study["actual_maximum_N"].sel(pantograph=0)
    rows = {}
    lines = ["| speed (km/h) | " + " | ".join(f"sigma, {f:g} N (N) | max, {f:g} N (N)" for f in UPLIFT_N) + " |",
             "|---:|" + "---:|---:|" * len(UPLIFT_N)]
    for i, v in enumerate(speeds_kmh):
        cells = []
        for j, force in enumerate(UPLIFT_N):
            rows[(v, force)] = {"sigma_N": float(sigma[i, j]), "max_N": float(maximum[i, j])}
            cells += [f"{float(sigma[i, j]):.1f}", f"{float(maximum[i, j]):.1f}"]
        lines.append(f"| {v:.0f} | " + " | ".join(cells) + " |")
    print("\n".join(lines))
    _plot(speeds_kmh, sigma, maximum, figure_dir / "speed_sweep.png")
    return rows


def _plot(speeds_kmh, sigma, maximum, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for j, force in enumerate(UPLIFT_N):
        axes[0].plot(speeds_kmh, sigma[:, j], "o-", label=f"static uplift {force:g} N")
        axes[1].plot(speeds_kmh, maximum[:, j], "o-", label=f"static uplift {force:g} N")
    axes[0].set_ylabel("contact force standard deviation (N)")
    axes[1].set_ylabel("actual maximum contact force (N)")
    for ax in axes:
        ax.set_xlabel("speed (km/h)")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle("EN 50318 reference catenary, moving frame, spans 5-6 (catenary_rt.sweep)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--workers", type=int, default=None)
    args = parser.parse_args()
    main(quick=args.quick, workers=args.workers)
