"""Matplotlib figures (imported lazily: plotting is optional for a run)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .elasticity import Elasticity
    from .result import Result


def _figure(rows: int, to_file: bool):
    """Figure and axes. For a file, a bare Figure (no pyplot, the user's backend untouched); else
    through pyplot, so it shows wherever the user's backend shows figures (Jupyter, a window)."""
    size = (9, 3.2 * rows)
    if to_file:
        from matplotlib.figure import Figure

        fig = Figure(figsize=size)
        return fig, fig.subplots(rows, 1, sharex=True, squeeze=False)
    import matplotlib.pyplot as plt

    return plt.subplots(rows, 1, figsize=size, sharex=True, squeeze=False)


def _has_pantograph(result: Result) -> bool:
    try:
        return "pantograph" in result.scenario_data()
    except Exception:  # a result without a readable scenario: no contact panel
        return False


def plot_result(result: Result, path: str | Path | None = None):
    """Contact force first when a pantograph is in contact (raw and 20 Hz low-pass, per
    pantograph), then the contact-point uplift, then the slack droppers if recorded."""
    has_slack = "dropper_slack" in result.signals and result.signals["dropper_slack"].size > 0
    has_contact = "contact_force" in result.signals and _has_pantograph(result)
    fig, axes = _figure(1 + has_slack + has_contact, to_file=path is not None)
    x = result.signals.get("pantograph_position", result.time)
    if has_contact:
        from .contact import lowpass

        ax = axes[0, 0]
        force = np.asarray(result.signals["contact_force"], dtype=float).reshape(len(result.time), -1)
        for j in range(force.shape[1]):
            label = f"pantograph {j + 1}" if force.shape[1] > 1 else "contact force"
            ax.plot(x, force[:, j], lw=0.5, alpha=0.45, label=f"{label}, raw")
            if result.time.size > 20 and 1.0 / (result.time[1] - result.time[0]) > 40.0:
                filtered = lowpass(force[:, j], float(result.time[1] - result.time[0]))
                ax.plot(x, filtered, lw=1.0, label=f"{label}, 20 Hz low-pass")
        ax.set_ylabel("contact force (N)")
        ax.legend(fontsize=7, loc="upper right")
        ax.grid(alpha=0.3)
    ax = axes[int(has_contact), 0]
    xlabel = "load position (m)" if "pantograph_position" in result.signals else "time (s)"
    if "contact_point_displacement" in result.signals:
        ax.plot(x, 1e3 * result.signals["contact_point_displacement"], lw=0.9)
        ax.set_ylabel("contact-point uplift (mm)")
    for mast in np.asarray(result.model.get("mast_positions", [])):
        if x[0] <= mast <= x[-1]:
            ax.axvline(mast, color="0.8", lw=0.6, zorder=0)
    axes[0, 0].set_title(f"{result.scenario_name} ({result.frame} frame)")
    ax.grid(alpha=0.3)
    if has_slack:
        slack = result.signals["dropper_slack"]
        ax2 = axes[-1, 0]
        rows, cols = np.nonzero(slack > 0.5)
        fixed = np.asarray(result.model.get("dropper_positions", []))
        if "dropper_position" in result.signals:
            # Per sample: the moving frame's columns are the droppers now in the domain.
            where = np.asarray(result.signals["dropper_position"]).reshape(slack.shape)[rows, cols]
        elif fixed.size == slack.shape[1]:
            where = fixed[cols]
        else:
            where = cols.astype(float)
        ax2.scatter(x[rows], where, s=1, color="tab:red")
        ax2.set_ylabel("slack dropper position (m)")
        ax2.grid(alpha=0.3)
    axes[-1, 0].set_xlabel(xlabel)
    fig.tight_layout()
    if path is not None:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=120)
    return fig


#: Step-time budgets of the real-time rates (us).
STEP_BUDGETS_US = {"400 Hz": 2500.0, "1 kHz": 1000.0, "10 kHz": 100.0}


def save_step_time_plot(result: dict, path: str | Path) -> Path:
    """Time per step against DOF for each solver of a ``catenary-rt bench --json`` result, with the
    real-time budgets, written to ``path``."""
    fig, axes = _figure(1, to_file=True)
    ax = axes[0, 0]
    fig.set_size_inches(8, 5)
    for solver, style in (("production", "o-"), ("dense", "^-."), ("scipy", "s--")):
        rows = sorted((c for c in result["cases"] if c["solver"] == solver), key=lambda c: c["dof"])
        dof = [c["dof"] for c in rows]
        ax.loglog(dof, [c["median_us"] for c in rows], style, label=f"{solver}: median")
        if solver == "production":
            ax.loglog(dof, [c["p999_us"] for c in rows], ":", color="tab:blue", label="production: p99.9")
    for label, budget in STEP_BUDGETS_US.items():
        ax.axhline(budget, color="0.5", lw=0.8)
        ax.text(ax.get_xlim()[0] * 1.05, budget * 1.08, f"budget {label}", fontsize=8, color="0.3")
    ax.set_xlabel("state dimension (DOF)")
    ax.set_ylabel("time per step (us)")
    ax.set_title("Moving-frame Newmark step (generalized-alpha, dt = 2.5 ms)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    return path


def plot_elasticity(profile: Elasticity, path: str | Path | None = None):
    """Elasticity (mm/N) along the spans with the masts marked, and its figures in the title."""
    fig, axes = _figure(1, to_file=path is not None)
    ax = axes[0, 0]
    ax.plot(profile.positions, 1e3 * profile.elasticity, lw=1.2)
    for x in profile.masts:
        ax.axvline(x, color="0.5", lw=0.8, ls=":")
    ax.set_xlabel("position from the first mast (m)")
    ax.set_ylabel("elasticity (mm/N)")
    ax.set_ylim(bottom=0.0)
    ax.set_title(
        f"{profile.scenario.name or 'scenario'}: static elasticity under {profile.uplift_force:g} N; "
        f"max {1e3 * profile.maximum:.3f}, min {1e3 * profile.minimum:.3f} mm/N, "
        f"uniformity {100 * profile.uniformity:.1f} %",
        fontsize=9,
    )
    ax.grid(alpha=0.3)
    fig.tight_layout()
    if path is not None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=120)
    return fig
