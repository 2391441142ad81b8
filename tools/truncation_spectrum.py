"""Where in frequency the moving frame's truncation error sits (the evidence behind the choice of a
better domain end): the contact-point displacement of the paper's linear case in the moving frame,
for a one-span and a three-span interior with Table I's ends, minus the resting-frame reference (examples/ex03's runs,
2-12 s), low-passed at a few cut-offs (zero-phase Butterworth, 4th order) and given as RMS relative
to the reference's RMS. A static condensation of the line beyond the ends would only remove the
part below the span-passing frequency (speed / span = 1 Hz here); the rest needs an end that is
right at 1-2 Hz.

    python tools/truncation_spectrum.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))
import ex03_moving_vs_resting as ex03  # noqa: E402

CUTOFFS_HZ = (0.5, 1.0, 2.0, 5.0)
INTERIORS_M = (60.0, 180.0)


def main() -> None:
    from scipy import signal

    reference = ex03.reference("linear")
    t = reference.time
    a = np.asarray(reference.contact_point_displacement, dtype=float).ravel()
    lines = ["| interior (m) | RMS difference | mean difference | " + " | ".join(f"below {c:g} Hz" for c in CUTOFFS_HZ) + " |",
             "|---:|---:|---:|" + "---:|" * len(CUTOFFS_HZ)]
    for interior in INTERIORS_M:
        table_i = {**ex03.crt.TABLE_I_ENDS, "moving_frame.interior_length": interior}
        b = np.asarray(ex03.moving("linear", table_i).contact_point_displacement, dtype=float).ravel()
        n = min(a.size, b.size)
        d = b[:n] - a[:n]
        window = (t[:n] >= ex03.WINDOW[0]) & (t[:n] <= ex03.WINDOW[1])
        scale = float(np.sqrt(np.mean(a[:n][window] ** 2)))

        def rms(x: np.ndarray) -> float:
            return float(np.sqrt(np.mean(x[window] ** 2))) / scale

        fs = 1.0 / float(t[1] - t[0])
        low = [rms(signal.sosfiltfilt(signal.butter(4, c, fs=fs, output="sos"), d)) for c in CUTOFFS_HZ]
        lines.append(f"| {interior:.0f} | {100 * rms(d):.2f} % | {100 * float(np.mean(d[window])) / scale:+.2f} % | "
                     + " | ".join(f"{100 * v:.2f} %" for v in low) + " |")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
