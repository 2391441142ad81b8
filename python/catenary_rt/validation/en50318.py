"""EN 50318:2002 reference model: runs at 250 and 300 km/h and the acceptance ranges.

The ranges are those of ``shared/reference/en50318.md`` (two independent sources agree). The
reference model's inputs are NOT verified (see the preset ``en50318-2002``); nothing here adjusts an
input to make a range pass.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..contact import EN50318_WINDOW_M, ContactStatistics, contact_statistics
from ..result import Result
from ..scenario import Scenario
from ..simulate import ProgressCallback, simulate

__all__ = ["RANGES", "Row", "rows", "run", "scenario", "simulate"]

PRESET = "en50318-2002"
#: The standard's two speeds (km/h).
SPEEDS_KMH = (250, 300)
#: Evaluated spans: the central two of the ten (spans 5 and 6, masts 4 to 6), in m.
EVALUATION_WINDOW_M = EN50318_WINDOW_M
#: Where each run ends: one span past the window, so the filter and the pantograph see no end effects.
RUN_END_M = 420.0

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


def scenario(speed_kmh: float, base: Scenario | None = None, **overrides) -> Scenario:
    """The reference model at `speed_kmh`, running from the first mast to ``RUN_END_M``."""
    base = base if base is not None else Scenario.builtin(PRESET)
    speed = speed_kmh / 3.6
    start = float(base.data["load"]["start_position"])
    settings = {"load.speed": speed, "integrator.duration": (RUN_END_M - start) / speed}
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
) -> tuple[Result, ContactStatistics]:
    """Simulates the reference model at one speed; returns the result and its statistics."""
    result = simulate(scenario(speed_kmh, base, **overrides), progress=progress)
    return result, contact_statistics(result, EVALUATION_WINDOW_M)
