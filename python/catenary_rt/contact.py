"""Contact-force statistics as EN 50318 / EN 50317 define them.

The contact force is low-pass filtered at 20 Hz with a 4th-order Butterworth filter applied forward
and backward (``scipy.signal.sosfiltfilt``): the 0-20 Hz band the standards evaluate passes with
unit gain, and the zero-phase filter leaves the positions of maxima and minima where they are (a
causal filter would shift them by its group delay, about 10 ms or 0.8 m at 300 km/h). The whole
record is filtered and then cut to the evaluation window, so the window sees no filter start-up.

Statistics over the evaluation window (line positions ``window`` of the leading pantograph):
mean ``Fm``, standard deviation ``sigma`` (population), statistical maximum and minimum
``Fm +- 3 sigma``, actual maximum and minimum of the filtered force, the largest contact-wire
uplift at the supports inside the window (resting frame: every mast in the window; moving frame:
the mast nearest the pantograph), and the loss of contact: the share of samples in the window with
zero raw (unfiltered) contact force, in percent of time (= of distance at constant speed).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from .result import Result
from .scenario import pantograph_distances

#: Cut-off of the contact-force low-pass filter (Hz), EN 50317 / EN 50318.
CUTOFF_HZ = 20.0
#: Order of the Butterworth filter (applied twice: 8th-order magnitude, zero phase).
FILTER_ORDER = 4


@dataclass(frozen=True)
class ContactStatistics:
    """Contact-force statistics of one pantograph over an evaluation window (N, mm, %)."""

    mean_contact_force_N: float
    standard_deviation_N: float
    statistical_maximum_N: float
    statistical_minimum_N: float
    actual_maximum_N: float
    actual_minimum_N: float
    maximum_support_uplift_mm: float
    loss_of_contact_percent: float
    #: Evaluation window (line positions, m) and the samples in it.
    window_m: tuple[float, float]
    samples: int

    def as_dict(self) -> dict:
        """The figures as a plain dict (JSON-ready), keyed by the field names with their units."""
        return asdict(self)


def lowpass(force: np.ndarray, time_step: float, cutoff_hz: float = CUTOFF_HZ) -> np.ndarray:
    """Zero-phase Butterworth low-pass of a uniformly sampled signal (same units)."""
    sampling = 1.0 / time_step
    if cutoff_hz >= 0.5 * sampling:
        raise ValueError(f"cutoff {cutoff_hz} Hz must be below the Nyquist frequency {0.5 * sampling} Hz")
    from scipy import signal  # imported here: scipy.signal takes about a second to import

    sos = signal.butter(FILTER_ORDER, cutoff_hz, fs=sampling, output="sos")
    return signal.sosfiltfilt(sos, force)


#: EN 50318:2002's evaluation window (line positions, m): the two central spans of its ten-span
#: reference section, supports at 240, 300 and 360 m.
EN50318_WINDOW_M = (240.0, 360.0)


def _distance(data: dict, pantograph: int) -> float:
    """Pantograph ``pantograph``'s distance behind the leading one (m; 0 for the leading one)."""
    distances = pantograph_distances(data)
    return distances[pantograph] if pantograph < len(distances) else 0.0


def default_window(result: Result, pantograph: int = 0) -> tuple[float, float]:
    """The window used when none is given (line positions of the pantograph's path, m): for the
    EN 50318 presets the standard's, while it still lines up with the masts; otherwise the whole
    spans travelled after a first span of run-in."""
    data = result.scenario_data()
    span = float(data["catenary"]["span_length"])
    x = np.asarray(result.pantograph_position, dtype=float) - _distance(data, pantograph)
    if str(data.get("name", "")).startswith("en50318-2002"):
        lo, hi = EN50318_WINDOW_M
        aligned = all(abs(v / span - round(v / span)) < 1e-9 for v in (lo, hi))
        if aligned and x[0] <= lo and x[-1] >= hi:
            return lo, hi
    first = (np.ceil(x[0] / span - 1e-9) + 1.0) * span  # the first whole span is the run-in
    last = np.floor(x[-1] / span) * span
    if last <= first:
        raise ValueError(
            f"the pantograph travels {x[0]:.1f}..{x[-1]:.1f} m: not a whole span after a span of run-in; "
            "give the evaluation window explicitly"
        )
    return float(first), float(last)


def contact_statistics(
    result: Result, window: tuple[float, float] | None = None, pantograph: int = 0
) -> ContactStatistics:
    """Statistics of pantograph ``pantograph``'s contact force over line positions ``window`` (m)."""
    if "contact_force" not in result.signals:
        raise ValueError("the result has no contact_force signal (record it in outputs.signals)")
    lo, hi = window if window is not None else default_window(result, pantograph)
    time = np.asarray(result.time, dtype=float)
    force = np.asarray(result.contact_force, dtype=float)
    force = force[:, pantograph] if force.ndim > 1 else force
    position = np.asarray(result.pantograph_position, dtype=float) - _distance(result.scenario_data(), pantograph)
    inside = (position >= lo) & (position <= hi)
    if inside.sum() < 10:
        raise ValueError(f"evaluation window {lo}..{hi} m holds {inside.sum()} samples; the run does not cover it")
    figures = force_figures(time, force, inside)
    mean, sigma = figures["mean_contact_force_N"], figures["standard_deviation_N"]
    return ContactStatistics(
        **figures,
        statistical_maximum_N=mean + 3.0 * sigma,
        statistical_minimum_N=mean - 3.0 * sigma,
        maximum_support_uplift_mm=1e3 * _support_uplift(result, inside, lo, hi),
        window_m=(float(lo), float(hi)),
        samples=int(inside.sum()),
    )


def force_figures(time: np.ndarray, force: np.ndarray, inside: np.ndarray) -> dict[str, float]:
    """Mean, sigma, extremes (N) of the 20 Hz low-passed force, and the loss of contact (%, raw
    force), over the samples ``inside`` (a boolean mask) of a uniformly sampled record."""
    filtered = lowpass(force, float(np.median(np.diff(time))))[inside]
    return {
        "mean_contact_force_N": float(filtered.mean()),
        "standard_deviation_N": float(filtered.std()),
        "actual_maximum_N": float(filtered.max()),
        "actual_minimum_N": float(filtered.min()),
        "loss_of_contact_percent": 100.0 * float(np.mean(force[inside] <= 0.0)),
    }


def _support_uplift(result: Result, inside: np.ndarray, lo: float, hi: float) -> float:
    """Largest contact-wire uplift at the supports in the window (m); NaN when not recorded."""
    if "support_uplift" not in result.signals:
        return float("nan")
    uplift = np.asarray(result.support_uplift, dtype=float)
    if result.frame == "moving":
        return float(np.nanmax(uplift.reshape(len(uplift), -1)[inside]))
    masts = np.asarray(result.model["mast_positions"], dtype=float)
    chosen = (masts >= lo - 1e-9) & (masts <= hi + 1e-9)
    return float(np.nanmax(uplift.reshape(len(uplift), -1)[:, chosen]))
