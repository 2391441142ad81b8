"""EN 50318:2002 reference model: runs at 250 and 300 km/h and the acceptance ranges.

The ranges are the published acceptance ranges of EN 50318:2002 as two independent secondary sources give them (docs/validation/en50318.md). The
reference model's inputs are NOT verified (see the preset ``en50318-2002``); nothing here adjusts an
input to make a range pass.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..contact import EN50318_WINDOW_M, ContactStatistics, contact_statistics
from ..result import Result
from ..scenario import Scenario, pantograph_distances
from ..simulate import ProgressCallback, simulate

__all__ = ["RANGES", "Evaluation", "Row", "evaluation", "rows", "run", "scenario", "simulate"]

PRESET = "en50318-2002"
#: The standard's two speeds (km/h).
SPEEDS_KMH = (250, 300)
#: Evaluated spans of the preset: the central two of the ten (spans 5 and 6, masts 4 to 6), in m.
EVALUATION_WINDOW_M = EN50318_WINDOW_M
#: Where the preset's run ends: one span past the window, so the filter and the pantograph see no
#: end effects.
RUN_END_M = 420.0


@dataclass(frozen=True)
class Evaluation:
    """Where a reference-model run is evaluated and where it ends (line positions, m)."""

    window_m: tuple[float, float]
    run_end_m: float
    #: Set when the window is not the standard's 240-360 m: what it was derived from.
    note: str | None = None


def evaluation(base: Scenario) -> Evaluation:
    """The standard's evaluation window for this catenary: the two central spans of the section
    (masts N/2 - 1 to N/2 + 1 of N spans), ending the run one span past it, and later by the
    trailing pantographs' spacing so that each of them covers the window too. Equal to 240-360 m
    (ending at 420 m) for the preset; re-derived, with a note, when the span length or the number
    of spans is changed. In the moving frame (an endless line) the section is the one a resting
    twin needs: ten spans, and two more per span between the leading and the trailing pantograph. Raises ValueError for a section without two central spans."""
    catenary = base.data["catenary"]
    span = float(catenary["span_length"])
    behind = max(pantograph_distances(base.data), default=0.0)
    # The moving frame's line is endless: the section its resting twin has, the preset's ten spans
    # and two more per span the trailing pantograph runs behind the leading one, so that the
    # leading one (starting that far ahead of the trailing one) has the standard's four spans of
    # run-in before the window too.
    spans = catenary.get("spans", 10 + 2 * math.ceil(behind / span - 1e-9))
    if spans < 4 or spans % 2:
        raise ValueError(
            f"catenary.spans = {spans}: EN 50318 evaluates the two central spans of the section with a span "
            "of run-in and run-out around them, which needs an even number of spans >= 4"
        )
    centre = spans // 2
    window = ((centre - 1) * span, (centre + 1) * span)
    end = window[1] + span + behind
    if base.frame == "resting" and end > spans * span + 1e-9:
        raise ValueError(
            f"the last pantograph, {behind:g} m behind the first, needs the run to reach {end:g} m, past the "
            f"{spans * span:g} m section; add spans (catenary.spans) or reduce pantograph.spacing"
        )
    note = None
    if any(not math.isclose(a, b) for a, b in zip(window, EVALUATION_WINDOW_M)):
        note = (
            f"evaluation window re-derived for this catenary: spans {centre} and {centre + 1} of {spans} "
            f"({span:g} m each), {window[0]:g}-{window[1]:g} m; the standard's 240-360 m assumes ten 60 m spans"
        )
    return Evaluation(window, end, note)

#: statistic -> {speed km/h: (low, high)}; every row must hold on its own.
RANGES: dict[str, dict[int, tuple[float, float]]] = {
    "mean_contact_force_N": {250: (110.0, 120.0), 300: (110.0, 120.0)},
    "standard_deviation_N": {250: (26.0, 31.0), 300: (32.0, 40.0)},
    "statistical_maximum_N": {250: (190.0, 210.0), 300: (210.0, 230.0)},
    "statistical_minimum_N": {250: (20.0, 40.0), 300: (-5.0, 20.0)},
    "actual_maximum_N": {250: (175.0, 210.0), 300: (190.0, 225.0)},
    "actual_minimum_N": {250: (50.0, 75.0), 300: (30.0, 55.0)},
    "maximum_support_uplift_mm": {250: (48.0, 55.0), 300: (55.0, 65.0)},
    "loss_of_contact_percent": {250: (0.0, 0.0), 300: (0.0, 0.0)},
}

LABELS = {
    "mean_contact_force_N": "mean contact force Fm (N)",
    "standard_deviation_N": "standard deviation sigma (N)",
    "statistical_maximum_N": "statistical maximum Fm + 3 sigma (N)",
    "statistical_minimum_N": "statistical minimum Fm - 3 sigma (N)",
    "actual_maximum_N": "actual maximum (N)",
    "actual_minimum_N": "actual minimum (N)",
    "maximum_support_uplift_mm": "maximum uplift at support (mm)",
    "loss_of_contact_percent": "loss of contact (%)",
}


#: The keys a validation run sets itself, and what it sets them from: a user's value for one would
#: be overwritten, so it is refused (``validate en50318 --set``).
KEYS_SET = {"load.speed": "--speed (km/h: 250 or 300)", "integrator.duration": "the evaluation window's end"}


def scenario(speed_kmh: float, base: Scenario | None = None, **overrides) -> Scenario:
    """The reference model at `speed_kmh`, running from the first mast to ``RUN_END_M``."""
    base = base if base is not None else Scenario.builtin(PRESET)
    speed = speed_kmh / 3.6
    start = float(base.data["load"]["start_position"])
    settings = {"load.speed": speed, "integrator.duration": (evaluation(base).run_end_m - start) / speed}
    settings.update(overrides)
    return base.with_overrides(settings)


@dataclass(frozen=True)
class Row:
    """One statistic against its range."""

    statistic: str
    value: float
    low: float
    high: float

    @property
    def passed(self) -> bool:
        # Loss of contact: 0 % exactly; the others: inside the closed range.
        return self.low <= self.value <= self.high

    def as_dict(self) -> dict:
        return {"value": self.value, "range": [self.low, self.high], "pass": self.passed}


def rows(statistics: ContactStatistics, speed_kmh: int) -> list[Row]:
    values = statistics.as_dict()
    return [Row(name, float(values[name]), *ranges[speed_kmh]) for name, ranges in RANGES.items()]


def run(
    speed_kmh: int, base: Scenario | None = None, progress: ProgressCallback | None = None, **overrides
) -> tuple[Result, list[ContactStatistics]]:
    """Simulates the reference model at one speed over :func:`evaluation`'s window; returns the
    result and the statistics of each pantograph over that window of its own path (leading first;
    the acceptance ranges are the single-pantograph reference's, for the leading one)."""
    run_scenario = scenario(speed_kmh, base, **overrides)
    window = evaluation(run_scenario).window_m
    result = simulate(run_scenario, progress=progress)
    count = max(1, len(pantograph_distances(run_scenario.data)))
    return result, [contact_statistics(result, window, j) for j in range(count)]
