"""Matplotlib figures (imported lazily: plotting is optional for a run)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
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


def plot_result(result: Result, path: str | Path | None = None):
    has_slack = "dropper_slack" in result.signals and result.signals["dropper_slack"].size
    fig, axes = _figure(2 if has_slack else 1, to_file=path is not None)
    ax = axes[0, 0]
    x = result.signals.get("pantograph_position", result.time)
    xlabel = "load position (m)" if "pantograph_position" in result.signals else "time (s)"
    if "contact_point_displacement" in result.signals:
        ax.plot(x, 1e3 * result.signals["contact_point_displacement"], lw=0.9)
        ax.set_ylabel("contact-point uplift (mm)")
    for mast in np.asarray(result.model.get("mast_positions", [])):
        if x[0] <= mast <= x[-1]:
            ax.axvline(mast, color="0.8", lw=0.6, zorder=0)
    ax.set_title(f"{result.scenario_name} ({result.frame} frame)")
    ax.grid(alpha=0.3)
    if has_slack:
        slack = result.signals["dropper_slack"]
        ax2 = axes[1, 0]
        positions = np.asarray(result.model.get("dropper_positions", np.arange(slack.shape[1])))
        rows, cols = np.nonzero(slack > 0.5)
        ax2.scatter(x[rows], positions[cols], s=1, color="tab:red")
        ax2.set_ylabel("slack dropper position (m)")
        ax2.grid(alpha=0.3)
    axes[-1, 0].set_xlabel(xlabel)
    fig.tight_layout()
    if path is not None:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=120)
    return fig
