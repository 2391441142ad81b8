"""HiL records (a rig's record, a server's per-period log) as HDF5, in the family of the
simulation results (docs/results.md): CF-style ``units`` and ``long_name`` on every dataset, time
as the dimension scale of ``/signals``, provenance and the scenario in the file. Readable with
h5py, xarray or MATLAB alone, without the compiled core."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from .errors import ResultFormatError

#: Layout version of rig records and server logs.
RECORD_FORMAT_VERSION = 1

#: kind -> column -> (units, long_name).
COLUMNS: dict[str, dict[str, tuple[str, str]]] = {
    "rig_record": {
        "contact_force": ("N", "contact force between the rig's pantograph head and the wire, upwards on the wire"),
        "measured_force": ("N", "force the rig's sensor reports to the server (with its noise)"),
        "actuator_position": ("m", "actuator position after its delay and lag"),
        "commanded_height": ("m", "contact-wire height the server answered"),
        "head_displacement": ("m", "pantograph head displacement from its static configuration, upwards"),
    },
    "server_log": {
        "period": ("1", "period index from the start"),
        "wake_latency": ("s", "delay of the loop's wake-up past the period's deadline"),
        "compute_time": ("s", "time the model took for the period"),
        "status": ("1", "status bits of the answer (docs/hil-protocol.md)"),
        "answered_sequence": ("1", "sequence number of the rig frame the period used"),
        "contact_force": ("N", "contact force that drove the period"),
        "height": ("m", "contact-wire height answered, above the reference height"),
    },
}


def provenance() -> dict[str, str]:
    """Attributes every catenary-rt file carries: conventions, software, creation time (UTC)."""
    from . import __version__

    return {
        "Conventions": "CF-1.10",
        "software": f"catenary-rt {__version__}",
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
    }


@dataclass
class Record:
    """A rig record or a server log read back: ``time`` (s) and ``signals`` (units in ``units``)."""

    kind: str
    time: np.ndarray
    signals: dict[str, np.ndarray]
    units: dict[str, str]
    scenario_toml: str
    #: The run's statistics, as the command printed them with --json.
    statistics: dict = field(default_factory=dict)
    attributes: dict = field(default_factory=dict)

    def __getattr__(self, name: str) -> np.ndarray:
        signals = self.__dict__.get("signals", {})
        if name in signals:
            return signals[name]
        raise AttributeError(f"{type(self).__name__} has no attribute or signal {name!r}")


def save_record(path: str | Path, kind: str, time: np.ndarray, signals: dict[str, np.ndarray], scenario_toml: str, statistics: dict) -> Path:
    """Writes a record of ``kind`` (a key of :data:`COLUMNS`) under a temporary name, renamed
    over ``path`` when complete."""
    import h5py

    from .outputs import replaced_when_complete

    columns = COLUMNS[kind]
    path = Path(path)
    with replaced_when_complete(path) as partial, h5py.File(partial, "w") as f:
        f.attrs.update(provenance())
        f.attrs["kind"] = kind
        f.attrs["record_format_version"] = RECORD_FORMAT_VERSION
        f.attrs["statistics_json"] = json.dumps(statistics)
        f.create_dataset("scenario_toml", data=scenario_toml)
        g = f.create_group("signals")
        t = g.create_dataset("time", data=np.asarray(time, dtype=float))
        t.attrs["units"], t.attrs["long_name"] = "s", "time from the start"
        t.make_scale("time")
        for name, (units, long_name) in columns.items():
            d = g.create_dataset(name, data=np.asarray(signals[name]), compression="gzip", compression_opts=4)
            d.attrs["units"], d.attrs["long_name"] = units, long_name
            d.dims[0].attach_scale(t)
    return path


def open_for_reading(path: Path, what: str):
    """The HDF5 file at ``path``, open for reading, or ``ResultFormatError`` saying it is not
    ``what``."""
    import h5py

    try:
        return h5py.File(path, "r")
    except OSError as err:
        raise ResultFormatError(f"{path}: not {what} ({err})") from None


def load_record(path: str | Path) -> Record:
    """Reads a rig record or a server log; ``ResultFormatError`` for anything else."""
    path = Path(path)
    with open_for_reading(path, "an HDF5 file") as f:
        kind = str(f.attrs.get("kind", ""))
        if kind not in COLUMNS:
            hint = " (a simulation result: catenary_rt.Result.load)" if "scenario_name" in f.attrs else ""
            raise ResultFormatError(f"{path}: not a rig record or server log{hint}")
        version = int(f.attrs.get("record_format_version", 0))
        if version > RECORD_FORMAT_VERSION:
            raise ResultFormatError(f"{path}: record format {version} is newer than this catenary-rt reads ({RECORD_FORMAT_VERSION})")
        g = f["signals"]
        signals = {name: g[name][()] for name in COLUMNS[kind] if name in g}
        return Record(
            kind=kind,
            time=g["time"][()],
            signals=signals,
            units={name: str(g[name].attrs["units"]) for name in signals},
            scenario_toml=f["scenario_toml"][()].decode(),
            statistics=json.loads(f.attrs["statistics_json"]),
            attributes={k: (v.item() if hasattr(v, "item") else v) for k, v in f.attrs.items() if k != "statistics_json"},
        )


def server_log_signals(csv_path, rate_hz: float) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The server loop's per-period CSV (written by its non-real-time thread; a path, or its
    lines) as time (s) and signals in SI units."""
    table = np.loadtxt(csv_path, delimiter=",", skiprows=1, ndmin=2)
    if table.size == 0:
        table = np.zeros((0, 7))
    period = table[:, 0].astype(np.int64)
    signals = {
        "period": period,
        "wake_latency": table[:, 1] * 1e-9,
        "compute_time": table[:, 2] * 1e-9,
        "status": table[:, 3].astype(np.uint16),
        "answered_sequence": table[:, 4].astype(np.uint32),
        "contact_force": table[:, 5],
        "height": table[:, 6],
    }
    return period / float(rate_hz), signals
