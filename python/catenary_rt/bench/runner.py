"""Step time of the moving-frame model over state dimensions ~500 to ~1e5 (`catenary-rt bench`).

Cases vary the moving-frame domain (interior length) at the paper's 0.3 m elements with Table I's
ends (a 24 m sponge pair on the interior's elements, so the DOF follow the domain's length), plus a
coarse-mesh case for ~500 DOF and a 0.25 m mesh on the longest interior allowed (100 spans) for
~1e5. ``table-i-1444`` is the seed paper's own model (Table I, one-span interior, 1444 DOF),
``default-2724`` the ``paper-linear`` preset as shipped (one span with long absorbing layers) and
``three-spans-3044`` the preset's earlier default (three spans, Table I's ends). Times are per-step
compute times from the Rust loop (no Python in it), over at least 1e4 steps after warm-up. The
comparison with a scipy and a dense baseline is the lab's (tools/step_time_study.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _core
from ..scenario import TABLE_I_ENDS, Scenario


@dataclass(frozen=True)
class Case:
    name: str
    interior_length: float  #: m
    element_length: float  #: m
    table_i_ends: bool = True  #: Table I's domain ends (`TABLE_I_ENDS`); False: the preset's own


#: (case, steps)
FULL = [
    (Case("coarse-500", 60.0, 0.9), 10_000),
    (Case("table-i-1444", 60.0, 0.3), 10_000),
    (Case("default-2724", 60.0, 0.3, table_i_ends=False), 10_000),
    (Case("three-spans-3044", 180.0, 0.3), 10_000),
    (Case("interior-402m", 402.0, 0.3), 10_000),
    (Case("interior-702m", 702.0, 0.3), 10_000),
    (Case("interior-2202m", 2202.0, 0.3), 10_000),
    (Case("interior-6000m-h0.25", 6000.0, 0.25), 10_000),
]
QUICK = [
    (Case("coarse-500", 60.0, 0.9), 2_000),
    (Case("table-i-1444", 60.0, 0.3), 2_000),
    (Case("default-2724", 60.0, 0.3, table_i_ends=False), 2_000),
    (Case("interior-702m", 702.0, 0.3), 1_000),
]
WARM_UP = 200


def scenario(case: Case, steps: int) -> Scenario:
    dt = 0.0025
    return Scenario.builtin("paper-linear").with_overrides(
        {
            **(TABLE_I_ENDS if case.table_i_ends else {}),
            "moving_frame.interior_length": case.interior_length,
            "mesh.target_element_length": case.element_length,
            "integrator.duration": (steps + WARM_UP) * dt,
            "outputs.signals": ["contact_point_displacement"],
            "outputs.sample_interval": 100 * dt,
        }
    )


def row(case: Case, solver: str, dof: int, steps: int, times_us) -> dict:
    t = np.sort(np.asarray(times_us))
    q = lambda p: float(t[min(len(t) - 1, int(round(p * (len(t) - 1))))])
    return {
        "name": case.name,
        "solver": solver,
        "dof": dof,
        "dt_s": 0.0025,
        "steps": steps,
        "median_us": q(0.5),
        "p99_us": q(0.99),
        "p999_us": q(0.999),
        "max_us": float(t[-1]),
    }


def production(case: Case, steps: int) -> dict:
    """Rust step times after WARM_UP steps, from the run's own per-step timer."""
    s = scenario(case, steps)
    run = _core.Run(s.text, list(s.overrides))
    run.advance(WARM_UP + steps)
    stats = run.statistics()
    # The run keeps every step's time: drop the warm-up steps.
    times = run.step_times_us()[WARM_UP:]
    return row(case, "production", stats["dof"], steps, times)


def en50318_wall_time(speed_kmh: int = 300) -> dict:
    """Wall time of the whole EN 50318:2002 resting-frame run (Rust loop, recording every step)."""
    import time

    from ..validation.en50318 import scenario as reference

    s = reference(speed_kmh)
    run = _core.Run(s.text, list(s.overrides))
    started = time.perf_counter()
    run.advance(run.remaining)
    wall = time.perf_counter() - started
    stats = run.statistics()
    simulated = stats["steps"] * s.time_step
    return {
        "name": f"en50318-2002-{speed_kmh}",
        "frame": "resting",
        "dof": stats["dof"],
        "dt_s": s.time_step,
        "steps": stats["steps"],
        "simulated_s": simulated,
        "wall_s": wall,
        "wall_per_simulated": wall / simulated,
        "median_us": stats["step_time_us_median"],
    }


def run(quick: bool = False, progress=None, extra=None) -> dict:
    """Every case of the plan (``quick``: three small ones), the EN 50318 wall time, the machine and
    the date. ``extra(case)``, when given, returns more rows measured right after each case (the
    lab's baselines)."""
    plan = QUICK if quick else FULL
    cases = []
    for k, (case, steps) in enumerate(plan):
        cases.append(production(case, steps))
        if extra is not None:
            cases.extend(extra(case))
        if progress is not None:
            progress(k + 1, len(plan))
    from datetime import date

    from .machine import machine

    return {"cases": cases, "en50318": en50318_wall_time(), "machine": machine(), "date": date.today().isoformat()}
