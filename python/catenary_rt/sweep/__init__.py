"""Parameter studies on Dask (docs/sweeps.md): a grid, named cases or random samples of any
scenario keys, each point a simulation on a Dask worker, the results an xarray Dataset in a Zarr
store that an interrupted study resumes from.

>>> study = sweep("en50318-2002-moving", {"load.speed": [69.4, 83.3], "pantograph.static_uplift_force": [110, 120]},
...               store="study.zarr")
>>> study["standard_deviation_N"].sel(pantograph=0)
"""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any

from ..scenario import Scenario, pantograph_distances
from . import plan as plans
from .plan import Plan, cases, grid, parse_spec, samples
from .point import WindowRule, failed_result, run_point
from .store import StoreBusyError, StoreMismatchError, Writer, create, pending_points, store_lock

__all__ = ["Plan", "StoreBusyError", "StoreMismatchError", "SweepSummary", "cases", "grid", "parse_spec", "run_plan", "samples", "sweep"]

#: How long connecting to a scheduler may take before the study gives up (s).
CONNECT_TIMEOUT_S = 5.0


class SweepSummary(dict):
    """What a run of a study did: ``points``, ``computed`` (this run), ``skipped`` (stored
    before), ``complete``, ``failed`` (failed or diverged, over the whole store), ``store``."""


def _series_shapes(scenarios: list[Scenario], series: tuple[str, ...]) -> dict[str, tuple[int, ...]]:
    """Samples (and channels) of each stored time series: equal for every point, or an error."""
    if not series:
        return {}
    from .._native import core

    steps = {round(s.duration / s.time_step) for s in scenarios}
    if len(steps) != 1:
        raise ValueError("--series needs the same number of time steps at every point (duration / time_step)")
    samples_count = steps.pop() + 1
    widths = {name: None for name in series}
    known = {name for name, _, _ in core().signal_info()}
    for name in series:
        if name not in known:
            raise ValueError(f"--series {name}: not a signal; one of {', '.join(sorted(known))}")
    shapes = {}
    for name in widths:
        if name in ("contact_force", "pantograph_head_displacement"):
            width = max(max(1, len(pantograph_distances(s.data))) for s in scenarios)
            shapes[name] = (samples_count, width)
        elif name in ("support_uplift", "dropper_force", "dropper_slack", "dropper_position"):
            raise ValueError(f"--series {name}: only signals with one value (or one per pantograph) per sample")
        else:
            shapes[name] = (samples_count,)
    return shapes


def _windows(window: WindowRule | None, plan: Plan, scenarios: list[Scenario]) -> list[tuple[float, float] | None]:
    """Each point's contact-statistics window, resolved here (the workers get numbers)."""
    if window is None or isinstance(window, tuple):
        return [window] * len(plan.points)
    if isinstance(window, dict):
        labels = plan.dimensions.get(plans.CASE_DIMENSION)
        if labels is None or set(window) != set(labels):
            raise ValueError("a window per case needs a study of cases and one window for every case label")
        return [tuple(window[labels[p.index[0]]]) for p in plan.points]
    return [tuple(window(s.data)) for s in scenarios]


def _client(client: Any, scheduler: str | None, workers: int | None):
    """(client, whether we own it): the given one, one connected to ``scheduler``, or a
    LocalCluster of worker processes, one per core (or ``workers``), one thread each."""
    from distributed import Client, LocalCluster

    if client is not None:
        return client, False
    if scheduler:
        return _connect(scheduler), True
    cores = os.cpu_count() or 1
    if workers is not None and not 1 <= workers <= cores:
        raise ValueError(f"--workers {workers} is out of range: allowed 1 ..= {cores} (this machine's cores; each "
                         f"worker runs one simulation at a time)")
    n = workers or cores
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None)
    return Client(cluster), True


def _connect(scheduler: str):
    """A client of the Dask scheduler at ``scheduler``, or a ConnectionError within
    ``CONNECT_TIMEOUT_S`` (+1 s): the connection and handshake run in a thread the study waits for,
    since a listener that is not Dask can stall the handshake or answer it with a garbage length
    (a 3 EiB MemoryError)."""
    import threading

    from distributed import Client

    outcome: dict[str, Any] = {}

    def connect():
        try:
            outcome["client"] = Client(scheduler, timeout=CONNECT_TIMEOUT_S)
        except BaseException as err:  # anything a non-Dask peer provokes, MemoryError included
            outcome["error"] = err

    thread = threading.Thread(target=connect, daemon=True, name="catenary-dask-connect")
    thread.start()
    thread.join(CONNECT_TIMEOUT_S + 1.0)
    if "client" in outcome:
        return outcome["client"]
    why = "no Dask handshake" if thread.is_alive() else f"{type(outcome['error']).__name__}: {outcome['error']}"
    raise ConnectionError(f"cannot reach the Dask scheduler at {scheduler} within {CONNECT_TIMEOUT_S:.0f} s ({why}); "
                          f"is `dask scheduler` running there?")


def run_plan(base: Scenario, plan: Plan, store: str | Path, *, series: tuple[str, ...] = (),
             window: WindowRule | None = None, client: Any = None, scheduler: str | None = None,
             workers: int | None = None, progress: Any = True) -> SweepSummary:
    """Runs the pending points of ``plan`` into ``store``; see :func:`sweep`."""
    store = Path(store)
    scenarios = plans.validate(base, plan)  # every point's errors, before anything runs
    shapes = _series_shapes(scenarios, tuple(series))
    windows = _windows(window, plan, scenarios)
    with store_lock(store):  # two studies on one store would write the same points
        pantographs = max(len(pantograph_distances(s.data)) for s in scenarios)
        pending = pending_points(store, plan, base.toml, shapes)
        # The engine before the store: an unreachable scheduler leaves nothing behind.
        engine, owned = _client(client, scheduler, workers) if pending else (None, False)
        create(store, plan, base.toml, max(pantographs, 1), shapes)
        summary = SweepSummary(points=len(plan.points), computed=0, skipped=len(plan.points) - len(pending),
                               store=str(store))
        bar = _progress(progress, len(plan.points))
        done, failed = summary["skipped"], 0
        if bar:
            bar(done, len(plan.points), failed)
        if pending:
            owner = engine if owned else None
            writer = Writer(store, max(pantographs, 1), shapes)
            try:
                from distributed import as_completed

                futures = {}
                for i in pending:
                    point = plan.points[i]
                    future = engine.submit(run_point, base.text, base.overrides, point.overrides, tuple(series), windows[i],
                                           pure=False, key=f"catenary-point-{i}-{time.time_ns()}")
                    futures[future] = point
                for future in as_completed(futures):
                    point = futures[future]
                    if future.status == "error":
                        result = failed_result(f"worker: {future.exception()!r}")
                    else:
                        result = future.result()
                    writer.write(point.index, result)
                    summary["computed"] += 1
                    done += 1
                    failed += result["status"] != "complete"
                    if bar:
                        bar(done, len(plan.points), failed)
                    future.release()
            finally:
                if owner is not None:
                    cluster = getattr(owner, "cluster", None)
                    owner.close()
                    if cluster is not None:
                        cluster.close()
        if bar:
            bar.close()
        import xarray as xr

        status = xr.open_zarr(store, consolidated=True)["status"].values
        summary["complete"] = int((status == "complete").sum())
        summary["failed"] = int(((status == "failed") | (status == "diverged")).sum())
        return summary


def sweep(base: Scenario | str, vary: dict[str, Any] | None = None, *, store: str | Path,
          cases: dict[str, dict[str, Any]] | None = None, samples: int | None = None, seed: int = 0,
          series: tuple[str, ...] | list[str] = (), window: WindowRule | None = None, client: Any = None,
          scheduler: str | None = None, workers: int | None = None, progress: Any = True):
    """Runs a study and returns its results as an xarray Dataset (read back from ``store``).

    - ``vary``: scenario key -> values (a grid: every combination); with ``samples=N``, key ->
      ``(low, high)`` (uniform) or a list (drawn among), N points seeded by ``seed``.
    - ``cases``: instead, label -> overrides, one point per label (dimension ``case``).
    - ``store``: the Zarr store; an existing one of the same study is resumed (only pending points
      run), one of another study refused (``StoreMismatchError``).
    - ``series``: signals to keep as time series (same number of steps at every point).
    - ``window``: the contact statistics' window (line positions, m): a pair for every point, a
      function of a point's scenario data, or (with ``cases``) a dict label -> pair; default
      ``contact.default_window``.
    - ``client``: a ``distributed.Client``; or ``scheduler="tcp://HOST:PORT"``; or neither, for a
      LocalCluster of ``workers`` processes (default: one per core).

    Every point is validated before anything runs (``ScenarioError`` naming the point and the key).
    A point that fails or diverges is recorded with its error, and the study goes on."""
    if not isinstance(base, Scenario):
        base = Scenario.resolve(base)
    if cases is not None:
        if vary:
            raise ValueError("give vary or cases, not both")
        plan = plans.cases(cases)
    elif samples is not None:
        plan = plans.samples(vary or {}, samples, seed)
    else:
        plan = plans.grid(vary or {})
    run_plan(base, plan, store, series=tuple(series), window=window, client=client, scheduler=scheduler,
             workers=workers, progress=progress)
    import xarray as xr

    return xr.open_zarr(store, consolidated=True).load()


def _progress(progress: Any, total: int):
    """A callable (done, total, failed) with .close(), or None."""
    if progress is False or progress is None:
        return None
    if progress == "lines":  # the command line: lines on stderr when it is not a terminal
        from ..progress import points_progress

        return points_progress("sweep", enabled=True)
    if callable(progress) and progress is not True:
        class Wrapped:
            def __call__(self, done, total, failed):
                progress(done, total, failed)

            def close(self):
                pass
        return Wrapped()
    from ..progress import points_progress

    return points_progress("sweep")
