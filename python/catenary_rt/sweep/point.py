"""One point of a study, as a worker runs it: the scenario (base text plus the point's overrides)
simulated to its end, reduced to the study's per-point figures. Plain data in and out, so that
Dask ships it to worker processes; the same function runs the sequential loop, so a cluster and a
loop give the same numbers."""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np

#: Contact-force statistics per pantograph (contact.ContactStatistics' fields, with their units).
CONTACT_FIGURES = (
    "mean_contact_force_N",
    "standard_deviation_N",
    "statistical_maximum_N",
    "statistical_minimum_N",
    "actual_maximum_N",
    "actual_minimum_N",
    "maximum_support_uplift_mm",
    "loss_of_contact_percent",
)

#: The contact statistics' window (line positions, m): one for every point, a function of a
#: point's scenario data, or (a study of cases) one per case label; None: contact.default_window.
WindowRule = tuple[float, float] | Callable[[dict], tuple[float, float]] | dict[str, tuple[float, float]]


def failed_result(error: str) -> dict[str, Any]:
    """A point that produced nothing but its error (the start of every point's result)."""
    return {"status": "failed", "error": error, "warnings": "", "steps": 0, "wall_time_s": float("nan"),
            "step_time_us_median": float("nan"), "maximum_support_uplift_m": float("nan"), "contact": [],
            "series": {}}


def run_point(
    text: str,
    base_overrides: tuple[tuple[str, str], ...],
    overrides: dict[str, Any],
    series: tuple[str, ...] = (),
    window: tuple[float, float] | None = None,
) -> dict[str, Any]:
    """Simulates one point; never raises for the model's sake: a failure is the result's
    ``status`` ("diverged", "failed") with its ``error``."""
    from ..errors import CatenaryError
    from ..scenario import Scenario
    from ..simulate import simulate

    started = time.perf_counter()
    out = failed_result("")
    try:
        # The scenario's warnings (a speed near the wave speed) are the point's, kept in the store.
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            scenario = Scenario(text, base_overrides).with_overrides(overrides)
            result = simulate(scenario, progress=False, check=False)
        out["warnings"] = "; ".join(sorted({str(w.message) for w in caught}))
    except CatenaryError as err:
        out["error"] = f"{type(err).__name__}: {err}"
        out["wall_time_s"] = time.perf_counter() - started
        return out
    summary = result.summary()
    out["status"] = "complete" if result.complete else result.status
    out["error"] = result.failure or ""
    out["steps"] = summary["steps"]
    out["step_time_us_median"] = summary["step_time_us_median"]
    if "support_uplift" in result.signals and result.time.size:
        uplift = np.asarray(result.signals["support_uplift"], dtype=float)
        finite = uplift[np.isfinite(uplift)]
        out["maximum_support_uplift_m"] = float(finite.max()) if finite.size else float("nan")
    if result.complete:
        statistics = result.pantograph_contact_statistics(window)
        out["contact"] = [{k: float(s[k]) for k in CONTACT_FIGURES} if "unavailable" not in s else {}
                          for s in statistics]
    out["series"] = {name: np.asarray(result.signals[name], dtype=float) for name in series
                     if name in result.signals}
    if series:
        out["series"]["time"] = np.asarray(result.time, dtype=float)
    out["wall_time_s"] = time.perf_counter() - started
    return out
