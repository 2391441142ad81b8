"""Contact-wire irregularity profiles from files (docs/lines.md): the scenario's
``catenary.irregularity.file`` is read here, relative to the scenario file, and replaced by the
``positions`` and ``deviations`` the Rust schema takes.

CSV: a header naming ``position`` and ``deviation`` (metres; other columns ignored), comma
separated. HDF5: datasets ``position`` and ``deviation`` at the file's root. Positions must be
strictly increasing and every value finite; the schema checks that and names the first bad point.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np

from .errors import ScenarioError

KEY = "catenary.irregularity.file"


def _fail(message: str) -> ScenarioError:
    error = ScenarioError(f"{KEY}: {message}")
    error.key = KEY
    return error


def read_profile(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """(positions (m), deviations (m)) of a CSV or HDF5 profile file."""
    if not path.is_file():
        raise _fail(f"{path} does not exist")
    if path.suffix.lower() in (".h5", ".hdf5"):
        import h5py

        with h5py.File(path, "r") as f:
            missing = [name for name in ("position", "deviation") if name not in f]
            if missing:
                raise _fail(f"{path} has no dataset {', '.join(missing)} (needs 'position' and 'deviation', m)")
            return np.asarray(f["position"], dtype=float).ravel(), np.asarray(f["deviation"], dtype=float).ravel()
    try:
        table = np.genfromtxt(path, delimiter=",", names=True, dtype=float, encoding="utf-8")
    except ValueError as err:
        raise _fail(f"{path} is not a CSV table of numbers: {err}") from None
    names = table.dtype.names or ()
    missing = [name for name in ("position", "deviation") if name not in names]
    if missing:
        raise _fail(f"{path} has no column {', '.join(missing)} (header: {', '.join(names) or 'none'})")
    return np.atleast_1d(table["position"]), np.atleast_1d(table["deviation"])


def profile_overrides(text: str, base: Path) -> dict[str, object]:
    """The overrides that put a scenario's profile file inline (empty without one)."""
    try:
        data = tomllib.loads(text)
    except (tomllib.TOMLDecodeError, RecursionError):
        return {}  # the schema reports the syntax error (or the nesting too deep) with its own message
    name = data.get("catenary", {}).get("irregularity", {}).get("file")
    if not isinstance(name, str):
        return {}
    positions, deviations = read_profile(base / name)
    if positions.size != deviations.size:
        raise _fail(f"{name}: {positions.size} positions but {deviations.size} deviations")
    for label, values in (("position", positions), ("deviation", deviations)):
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            raise _fail(f"{name}: the {label} of point {bad[0]} is {values[bad[0]]} (every value must be finite, m)")
    return {KEY: None, "catenary.irregularity.positions": positions, "catenary.irregularity.deviations": deviations}
