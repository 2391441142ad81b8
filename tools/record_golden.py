"""Records the golden histories tests/test_golden.py compares against: for every built-in scenario,
a short run's contact-point displacement and height, contact force, pantograph head displacement
and the number of slack droppers at each sample.

    python tools/record_golden.py [--out tests/data/golden-histories.npz]

Recorded before a refactoring, these prove it changed no behaviour; re-record only for a change
meant to alter results, and say so in the commit.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import catenary_rt as crt

OUT = Path(__file__).resolve().parents[1] / "tests" / "data" / "golden-histories.npz"
#: Steps per run: long enough for droppers to slacken and the pantograph to settle into contact.
STEPS = {"paper-linear": 400, "paper-nonlinear": 400, "paper-linear-resting": 400, "paper-nonlinear-resting": 400,
         "en50318-2002": 1200, "en50318-2002-moving": 1200, "simple-55m": 1200, "simple-55m-moving": 1200,
         "re330-stitched": 1200, "re330-stitched-moving": 1200,
         "en50318-2002-two-pantographs": 1200, "en50318-2002-two-pantographs-moving": 1200,
         "en50318-2002-tension-sections": 1200}
SIGNALS = ("contact_point_displacement", "contact_point_height", "contact_force", "pantograph_head_displacement")


def histories() -> dict[str, np.ndarray]:
    out = {}
    for name in crt.builtin_scenarios():
        scenario = crt.Scenario.builtin(name)
        scenario = scenario.with_overrides({"integrator.duration": STEPS[name] * scenario.time_step})
        result = crt.simulate(scenario, progress=False)
        for signal in SIGNALS:
            out[f"{name}/{signal}"] = np.asarray(result.signals[signal], dtype=float)
        out[f"{name}/slack_droppers"] = np.nansum(np.asarray(result.dropper_slack, dtype=float), axis=1)  # moving frame: NaN-padded
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(args.out, **histories())
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
