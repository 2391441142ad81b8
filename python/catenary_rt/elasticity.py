"""Static elasticity of the contact wire along the span (docs/lines.md, docs/theory.md section 1).

``elasticity(scenario)`` pushes the contact wire up with a static force at points along one or
more spans and returns the uplift per newton there: the curve a catenary designer judges a line
by, with its maximum, minimum and uniformity coefficient (e_max - e_min) / (e_max + e_min). Each
point is a static solution with the droppers' slack set found again (one-sided droppers near the
force unload). A periodic (moving-frame) line is solved on a section with three spans either side
of the reported ones.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ._native import core
from .scenario import Scenario


@dataclass(frozen=True)
class Elasticity:
    """The static elasticity along ``spans`` spans; positions from the first reported mast."""

    scenario: Scenario
    #: Static upward force on the contact wire (N).
    uplift_force: float
    #: Evaluated positions from the first reported span's first mast (m), (n_points).
    positions: np.ndarray
    #: Contact-wire uplift under the force (m), (n_points).
    uplift: np.ndarray
    #: Elasticity, uplift / force (m/N), (n_points).
    elasticity: np.ndarray
    #: Droppers slack under the force at each point, (n_points).
    slack_droppers: np.ndarray
    #: Mast positions of the reported spans (m), (spans + 1).
    masts: np.ndarray

    @property
    def maximum(self) -> float:
        """Largest elasticity (m/N)."""
        return float(self.elasticity.max())

    @property
    def minimum(self) -> float:
        """Smallest elasticity (m/N)."""
        return float(self.elasticity.min())

    @property
    def mean(self) -> float:
        """Mean elasticity over the evaluated points (m/N)."""
        return float(self.elasticity.mean())

    @property
    def uniformity(self) -> float:
        """Uniformity coefficient (e_max - e_min) / (e_max + e_min) (1)."""
        return (self.maximum - self.minimum) / (self.maximum + self.minimum)

    def summary(self) -> dict:
        """The figures in the units designers quote: mm/N, mm, %."""
        return {
            "scenario": self.scenario.name,
            "uplift_force_N": self.uplift_force,
            "spans": len(self.masts) - 1,
            "points": int(self.positions.size),
            "elasticity_max_mm_per_N": 1e3 * self.maximum,
            "elasticity_min_mm_per_N": 1e3 * self.minimum,
            "elasticity_mean_mm_per_N": 1e3 * self.mean,
            "uniformity_percent": 100.0 * self.uniformity,
            "uplift_max_mm": 1e3 * float(self.uplift.max()),
            "position_of_max_m": float(self.positions[int(self.elasticity.argmax())]),
            "position_of_min_m": float(self.positions[int(self.elasticity.argmin())]),
        }

    def plot(self, path: str | Path | None = None):
        """The elasticity (mm/N) along the spans, masts marked; saved to ``path`` if given."""
        from .plots import plot_elasticity

        return plot_elasticity(self, path)


def default_uplift_force(scenario: Scenario) -> float:
    """The force a profile is computed with by default: the pantograph's static uplift, else the
    scenario's prescribed ``load.force`` (N)."""
    if "pantograph" in scenario.data:
        return float(scenario.data["pantograph"]["static_uplift_force"])
    force = scenario.data["load"].get("force")
    if force is None or force <= 0.0:
        raise ValueError("the scenario has no pantograph and no upward load.force: give the uplift force (N)")
    return float(force)


#: Most spans one profile reports: the core's bound (crates/catenary-core/src/elasticity.rs), checked
#: here too, before the count becomes the core's unsigned integer.
MAX_SPANS = 1000


def elasticity(
    scenario: Scenario | str, *, force: float | None = None, spans: int = 1, spacing: float = 0.5
) -> Elasticity:
    """Static elasticity of ``scenario``'s contact wire under ``force`` (N; default: the
    pantograph's static uplift force) along ``spans`` spans in the middle of the line, every
    ``spacing`` metres (rounded to a whole number of points per span).

    Raises ValueError for a force, span count or spacing out of range (the message names it and
    its range) and ModelError when the statics cannot be solved.
    """
    if isinstance(scenario, str):
        scenario = Scenario.resolve(scenario)
    uplift_force = default_uplift_force(scenario) if force is None else float(force)
    if not 1 <= int(spans) <= MAX_SPANS:  # before the conversion to the core's unsigned count
        raise ValueError(f"spans = {spans} is out of range: allowed 1 ..= {MAX_SPANS}")
    d = core().static_elasticity(scenario.toml, uplift_force, int(spans), float(spacing))
    return Elasticity(
        scenario=scenario,
        uplift_force=float(d["uplift_force"]),
        positions=d["positions"],
        uplift=d["uplift"],
        elasticity=d["elasticity"],
        slack_droppers=d["slack_droppers"].astype(int),
        masts=d["masts"],
    )
