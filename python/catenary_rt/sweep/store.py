"""A study's results as an xarray Dataset in a Zarr store (format 2: a stable specification that
xarray, zarr-python and other Zarr readers open): one dimension per varied key (or ``case``, or
``sample``), ``pantograph`` for the contact statistics, and per point its ``status`` ("pending",
"complete", "diverged", "failed") and ``error``. Created whole before anything runs, all values
pending; each finished point is written into its own chunks (one per point), figures first and
its status last, so an interrupted study keeps every point it finished and a re-run computes only
the pending ones. The base scenario and the plan are attributes: a store of another study is
refused, never mixed.
"""

from __future__ import annotations

import os

import json
from pathlib import Path
from typing import Any

import numpy as np

from .. import __version__
from .plan import Plan
from .point import CONTACT_FIGURES

#: Per-point figures besides the contact statistics: name -> (unit, meaning).
POINT_FIGURES = {
    "steps": ("1", "time steps taken"),
    "wall_time_s": ("s", "wall time of the point's run on its worker"),
    "step_time_us_median": ("us", "median wall time of one step"),
    "maximum_support_uplift_m": ("m", "largest dynamic contact-wire uplift at the supports recorded"),
}
CONTACT_UNITS = {"N": "N", "mm": "mm", "percent": "%"}
STATUS_WIDTH, ERROR_WIDTH = 10, 500
PENDING = "pending"


class StoreMismatchError(ValueError):
    """A store that holds another study (another base scenario, plan or series)."""


def _coordinate(values: list) -> np.ndarray:
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return np.asarray(values, dtype=float if any(isinstance(v, float) for v in values) else np.int64)
    return np.asarray([v if isinstance(v, str) else json.dumps(v) for v in values], dtype=str)


def _unit(figure: str) -> str:
    return CONTACT_UNITS[figure.rsplit("_", 1)[1]]


def skeleton(plan: Plan, base_toml: str, pantographs: int, series: dict[str, tuple[int, ...]]) -> Any:
    """The whole study, every point pending."""
    import xarray as xr

    dims = tuple(plan.dimensions)
    shape = plan.shape
    data: dict[str, Any] = {
        "status": (dims, np.full(shape, PENDING, dtype=f"<U{STATUS_WIDTH}"), {"long_name": "point status"}),
        "error": (dims, np.full(shape, "", dtype=f"<U{ERROR_WIDTH}"), {"long_name": "why the point failed"}),
        "warnings": (dims, np.full(shape, "", dtype=f"<U{ERROR_WIDTH}"), {"long_name": "the point's scenario warnings"}),
    }
    for name, (unit, meaning) in POINT_FIGURES.items():
        fill = np.zeros(shape, dtype=np.int64) if name == "steps" else np.full(shape, np.nan)
        data[name] = (dims, fill, {"units": unit, "long_name": meaning})
    for figure in CONTACT_FIGURES:
        data[figure] = (dims + ("pantograph",), np.full(shape + (pantographs,), np.nan),
                        {"units": _unit(figure), "long_name": f"contact force statistic {figure} per pantograph"})
    for name, sample_shape in series.items():
        extra = tuple(f"{name}_{axis}" for axis in ("sample", "channel")[: len(sample_shape)])
        data[f"series_{name}"] = (dims + extra, np.full(shape + sample_shape, np.nan), {"long_name": f"time series {name}"})
    coords: dict[str, Any] = {d: _coordinate(v) for d, v in plan.dimensions.items()}
    coords["pantograph"] = np.arange(pantographs)
    for name, (dim, values) in plan.coordinates.items():
        coords[name] = ((dim,), _coordinate(values))
    attrs = {"base_scenario": base_toml, "plan": plan.describe(), "series": json.dumps(sorted(series)),
             "catenary_rt_version": __version__,
             "description": "catenary-rt parameter study (docs/sweeps.md): one point per combination"}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def pending_points(path: Path, plan: Plan, base_toml: str, series: dict[str, tuple[int, ...]]) -> list[int]:
    """The flat indices (C order) of the points still pending: all of them without a store; an
    existing store must hold this study."""
    import xarray as xr

    if path.exists():
        try:
            existing = xr.open_zarr(path, consolidated=True)
        except Exception as err:  # noqa: BLE001 - any unreadable store is refused alike
            raise StoreMismatchError(f"{path} exists but is not a study store ({err}); choose another -o") from err
        for attr, expected, what in (("base_scenario", base_toml, "base scenario"),
                                     ("plan", plan.describe(), "varied keys and values"),
                                     ("series", json.dumps(sorted(series)), "stored time series")):
            if existing.attrs.get(attr) != expected:
                raise StoreMismatchError(
                    f"{path} holds a study with another {what}: refused, not mixed (choose another -o, or "
                    "delete the store to start over)")
        status = existing["status"].values.reshape(-1)
        return [int(i) for i in np.flatnonzero(status == PENDING)]
    return list(range(len(plan.points)))


def create(path: Path, plan: Plan, base_toml: str, pantographs: int, series: dict[str, tuple[int, ...]]) -> None:
    """Writes the whole study, every point pending, unless the store exists."""
    if not path.exists():
        skeleton(plan, base_toml, pantographs, series).to_zarr(path, mode="w-", zarr_format=2, consolidated=True)


class Writer:
    """Writes finished points into an existing store, through zarr directly (each point its own
    chunks: nothing to merge, nothing rewritten); its figures first, its status last."""

    def __init__(self, path: Path, pantographs: int, series: dict[str, tuple[int, ...]]) -> None:
        import zarr

        group = zarr.open_group(str(path), mode="r+", zarr_format=2)
        # The arrays opened once (each opening reads its metadata).
        self.arrays = {name: array for name, array in group.arrays()}
        self.pantographs, self.series = pantographs, series

    def write(self, index: tuple[int, ...], result: dict[str, Any]) -> None:
        g = self.arrays
        for name in POINT_FIGURES:
            g[name][index] = result[name]
        contact = result["contact"]
        for figure in CONTACT_FIGURES:
            values = np.full(self.pantographs, np.nan)
            for j, stats in enumerate(contact[: self.pantographs]):
                values[j] = stats.get(figure, np.nan)
            g[figure][index] = values
        for name, sample_shape in self.series.items():
            values = np.full(sample_shape, np.nan)
            got = result["series"].get(name)
            if got is not None:
                got = got.reshape((got.shape[0],) + sample_shape[1:])[: sample_shape[0]]
                values[: got.shape[0]] = got
            g[f"series_{name}"][index] = values
        g["warnings"][index] = result.get("warnings", "")[:ERROR_WIDTH]
        g["error"][index] = result["error"][:ERROR_WIDTH]
        g["status"][index] = result["status"]


class StoreBusyError(ValueError):
    """Another study is writing the same store."""


def store_lock(path: Path):
    """An exclusive lock on the store at ``path`` for the whole run (a hidden file beside it,
    ``.NAME.lock``, kept afterwards: removing it would let two studies lock two files); a second
    study on the same store is refused at once, never left to write the same points."""
    import fcntl

    lock_path = path.with_name(f".{path.name}.lock")
    handle = open(lock_path, "a+")
    try:
        fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        handle.seek(0)
        holder = handle.read().strip() or "another process"
        handle.close()
        raise StoreBusyError(f"{path}: another study is writing this store ({holder}); wait for it, or name "
                             f"another store") from None
    handle.seek(0)
    handle.truncate()
    handle.write(f"pid {os.getpid()}\n")
    handle.flush()
    return handle
