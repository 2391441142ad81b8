"""Simulation results: numpy arrays in SI units, HDF5 files, summaries and plots."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .scenario import pantograph_distances
from .signals import MODEL_UNITS, signal_table

#: File format version of the HDF5 results layout (docs/results.md). 2: CF-style ``units`` and
#: ``long_name``, time and the column indices as dimension scales in /signals, provenance.
#: 1: ``/time`` apart, ``unit`` and ``description``; still read.
FORMAT_VERSION = 2

#: The column dimension of each vector signal, named for what its columns are.
COLUMN_DIMENSIONS = {
    "support_uplift": "support",
    "dropper_force": "dropper",
    "dropper_slack": "dropper",
    "dropper_position": "dropper",
    "contact_force": "pantograph",
    "pantograph_head_displacement": "pantograph",
    "contact_force_by_section": "pantograph_section",
}


def _signal_info(name: str) -> tuple[str, str]:
    """(unit, description) of a signal from the core's table; ("", "") without the core or the name."""
    try:
        return signal_table().get(name, ("", ""))
    except ImportError:
        return ("", "")


@dataclass
class Result:
    """Recorded signals of one run.

    ``time`` (s) and ``signals[name]`` (units in ``catenary_rt.signals.SIGNALS``) are numpy arrays;
    signals are also attributes (``result.contact_point_displacement``). ``status`` is
    ``"complete"``, ``"diverged"`` or ``"interrupted"``; ``failure`` says why a run stopped early.
    """

    scenario_name: str
    """The scenario's ``name``."""
    frame: str
    """``"resting"`` or ``"moving"``."""
    scenario_toml: str
    """The normalised scenario (every default filled in): the run is reproducible from it."""
    time: np.ndarray
    """Sample times (s)."""
    signals: dict[str, np.ndarray]
    """Recorded signals by name; (samples,) or (samples, columns) arrays in SI units."""
    model: dict[str, Any] = field(default_factory=dict)
    """The model's geometry and static state: mesh, mast and dropper positions (m), DOF count."""
    statistics: dict[str, Any] = field(default_factory=dict)
    """Run figures: DOF, steps, step times (us), active-set counters, wall time (s)."""
    status: str = "complete"
    """``"complete"``, ``"diverged"`` or ``"interrupted"``."""
    failure: str | None = None
    """Why the run stopped early (the blow-up's time, step and bound), or None."""
    #: Units read from a file (signal -> unit); the core's table is used where absent.
    units: dict[str, str] = field(default_factory=dict, repr=False)
    saved_contact_statistics: list[dict] = field(default_factory=list, repr=False)
    """Contact-force statistics per pantograph (leading first) as a file stores them: the figures
    with their units in the names and ``window_m``, or ``unavailable`` saying why; empty for a run
    without a pantograph."""

    def __getattr__(self, name: str) -> np.ndarray:
        signals = self.__dict__.get("signals", {})
        if name in signals:
            return signals[name]
        raise AttributeError(name)

    def __repr__(self) -> str:
        span = f"{self.time[0]:.3f} to {self.time[-1]:.3f} s" if self.time.size else "no samples"
        return (
            f"Result({self.scenario_name!r}, {self.frame} frame, {self.status}, {self.time.size} samples, {span}, "
            f"signals: {', '.join(self.signals)})"
        )

    def signal_unit(self, name: str) -> str:
        """Unit of a signal: as the file stored it, else as the core defines it ("" if unknown)."""
        return self.units.get(name) or _signal_info(name)[0]

    def scenario_data(self) -> dict[str, Any]:
        """The normalised scenario as a dict (every default filled in)."""
        import tomllib

        return tomllib.loads(self.scenario_toml)

    @property
    def complete(self) -> bool:
        """True when the run reached its planned end (not diverged, not interrupted)."""
        return self.status == "complete"

    def summary(self) -> dict[str, Any]:
        """Run figures and, per signal, unit, min, max and mean (as in ``--json``)."""
        stats = self.statistics
        simulated = float(stats.get("simulated_time_s", 0.0))
        wall = float(stats.get("wall_time_s", 0.0))
        per_signal = {}
        for name, values in self.signals.items():
            v = np.asarray(values, dtype=float)
            finite = v[np.isfinite(v)]
            per_signal[name] = {
                "unit": self.signal_unit(name),
                "min": float(finite.min()) if finite.size else None,
                "max": float(finite.max()) if finite.size else None,
                "mean": float(finite.mean()) if finite.size else None,
            }
        return {
            "scenario": self.scenario_name,
            "frame": self.frame,
            "status": self.status,
            "failure": self.failure,
            "dof": int(stats.get("dof", 0)),
            "steps": int(stats.get("steps", 0)),
            "planned_steps": int(stats.get("planned_steps", 0)),
            "time_step_s": float(self.model.get("time_step", 0.0)),
            "simulated_time_s": simulated,
            "wall_time_s": wall,
            "real_time_factor": simulated / wall if wall > 0 else None,
            "step_time_us_median": float(stats.get("step_time_us_median", 0.0)),
            "step_time_us_p99": float(stats.get("step_time_us_p99", 0.0)),
            "step_time_us_max": float(stats.get("step_time_us_max", 0.0)),
            "active_set": {
                "dropper_switches": int(stats.get("dropper_switches", 0)),
                "dropper_switch_reversals": int(stats.get("dropper_switch_reversals", 0)),
                "extra_iterations": int(stats.get("active_set_extra_iterations", 0)),
                "unsettled_steps": int(stats.get("active_set_unsettled_steps", 0)),
                "factorizations": int(stats.get("factorizations", 0)),
            },
            "signals": per_signal,
        }

    def pantograph_contact_statistics(self, window: tuple[float, float] | None = None) -> list[dict]:
        """Contact-force statistics of every pantograph over ``window`` (line positions, m; default:
        ``contact.default_window``), leading first, each as a dict (``unavailable`` says why a
        pantograph has none); empty without a pantograph in contact."""
        from .contact import contact_statistics

        data = self.scenario_data()
        if "pantograph" not in data or "contact_force" not in self.signals or self.time.size < 2:
            return []
        out = []
        for j in range(len(pantograph_distances(data))):
            try:
                out.append(contact_statistics(self, window, j).as_dict())
            except ValueError as err:
                out.append({"unavailable": str(err)})
        return out

    def save(self, path: str | Path, contact_statistics: list[dict] | None = None) -> Path:
        """Writes an HDF5 file (layout in docs/results.md): ``/signals/<name>`` with ``/signals/time``
        (s) as the dimension scale of their first axis and ``support``, ``dropper`` or ``pantograph``
        of their second, ``/model/<name>``, every dataset with CF-style ``units`` and ``long_name``,
        the normalised scenario as ``/scenario_toml``, run statistics and provenance as attributes,
        and ``/contact_statistics/pantograph_<k>`` with each pantograph's contact-force statistics
        (``contact_statistics``, default: :meth:`pantograph_contact_statistics`). Written under a
        temporary name and renamed when complete."""
        if contact_statistics is None:
            contact_statistics = self.pantograph_contact_statistics()
        import h5py

        from .outputs import replaced_when_complete
        from .records import provenance

        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with replaced_when_complete(path) as tmp, h5py.File(tmp, "w") as f:
            f.attrs["format_version"] = FORMAT_VERSION
            f.attrs.update(provenance())
            f.attrs["scenario_name"] = self.scenario_name
            f.attrs["frame"] = self.frame
            f.attrs["status"] = self.status
            f.attrs["failure"] = self.failure or ""
            f.create_dataset("scenario_toml", data=self.scenario_toml)
            g = f.create_group("signals")
            t = g.create_dataset("time", data=self.time)
            t.attrs["units"], t.attrs["long_name"] = "s", "sample time"
            t.make_scale("time")
            for name, values in self.signals.items():
                values = np.asarray(values)
                column = COLUMN_DIMENSIONS.get(name)
                if column is not None and values.ndim == 1:
                    values = values.reshape(-1, 1)  # one support or pantograph: still (samples, columns)
                d = g.create_dataset(name, data=values, compression="gzip", compression_opts=4)
                d.attrs["units"], d.attrs["long_name"] = self.signal_unit(name), _signal_info(name)[1]
                d.dims[0].attach_scale(t)
                if values.ndim == 2 and column is not None:
                    if column not in g:
                        scale = g.create_dataset(column, data=np.arange(values.shape[1]))
                        scale.attrs["long_name"] = f"{column} index"
                        scale.make_scale(column)
                    d.dims[1].attach_scale(g[column])
            m = f.create_group("model")
            for name, values in self.model.items():
                if isinstance(values, np.ndarray):
                    d = m.create_dataset(name, data=values)
                    d.attrs["units"], d.attrs["long_name"] = MODEL_UNITS.get(name, ("", ""))
                else:
                    m.attrs[name] = values
            st = f.create_group("statistics")
            for key, value in self.statistics.items():
                st.attrs[key] = value
            cs = f.create_group("contact_statistics")
            for k, figures in enumerate(contact_statistics, start=1):
                g = cs.create_group(f"pantograph_{k}")
                for key, value in figures.items():
                    g.attrs[key] = np.asarray(value) if isinstance(value, (list, tuple)) else value
        return path

    @classmethod
    def load(cls, path: str | Path) -> Result:
        """Reads a file written by :meth:`save` (this format version or an older one). A file that
        is not one, of a newer format version, or with a part missing raises ``ResultFormatError``
        naming what it cannot read, and so does a damaged file or one whose parts do not fit
        together (see :meth:`_check_consistent`)."""
        from .errors import ResultFormatError

        path = Path(path)
        try:
            result = cls._open(path)
        except ResultFormatError:
            raise
        except (OSError, KeyError, ValueError, TypeError, RuntimeError, UnicodeDecodeError) as err:
            # h5py's own errors for a truncated or overwritten file, a dataset of another type
            raise ResultFormatError(f"{path}: a damaged results file ({type(err).__name__}: {err})") from None
        result._check_consistent(path)
        return result

    @classmethod
    def _open(cls, path: Path) -> Result:
        """The file's format checks and parts (h5py's own errors pass up to :meth:`load`)."""
        from .errors import ResultFormatError
        from .records import open_for_reading

        with open_for_reading(path, "a readable HDF5 results file") as f:
            version = f.attrs.get("format_version")
            version = None if version is None else int(version)
            if version is None and "kind" in f.attrs:
                raise ResultFormatError(f"{path}: a HiL {f.attrs['kind']}, not a simulation result: read it with catenary_rt.load_record")
            if version is None:
                raise ResultFormatError(f"{path}: no format_version attribute: not a catenary-rt results file")
            if version > FORMAT_VERSION:
                raise ResultFormatError(
                    f"{path}: results format version {version}, newer than this catenary-rt reads "
                    f"(up to {FORMAT_VERSION}): upgrade catenary-rt to read it"
                )
            time_path = "time" if version == 1 else "signals/time"
            for part in ("scenario_toml", time_path, "signals", "model", "statistics"):
                if part not in f:
                    raise ResultFormatError(f"{path}: the results file has no /{part}")
            scales = {"time", *COLUMN_DIMENSIONS.values()}
            signal_names = [n for n in f["signals"] if not (version >= 2 and n in scales)]
            unit_key = "unit" if version == 1 else "units"
            for attribute in ("scenario_name", "frame", "status"):
                if attribute not in f.attrs:
                    raise ResultFormatError(f"{path}: the results file has no {attribute!r} attribute")
            model = {name: f["model"][name][()] for name in f["model"]}
            model.update({k: v.item() if hasattr(v, "item") else v for k, v in f["model"].attrs.items()})
            toml = f["scenario_toml"][()]
            return cls(
                scenario_name=str(f.attrs["scenario_name"]),
                frame=str(f.attrs["frame"]),
                scenario_toml=toml.decode() if isinstance(toml, bytes) else str(toml),
                time=f[time_path][()],
                signals={name: f["signals"][name][()] for name in signal_names},
                units={name: str(f["signals"][name].attrs.get(unit_key, "")) for name in signal_names},
                model=model,
                statistics={k: v.item() if hasattr(v, "item") else v for k, v in f["statistics"].attrs.items()},
                status=str(f.attrs["status"]),
                failure=str(f.attrs.get("failure", "")) or None,
                saved_contact_statistics=_saved_contact_statistics(f),
            )

    def _check_consistent(self, path: Path) -> None:
        """A file whose parts do not fit together is refused, never read as ``complete``: the time
        a finite, increasing 1-D series, every signal one row per sample, a known status."""
        from .errors import ResultFormatError

        time = np.asarray(self.time)
        if time.ndim != 1 or not np.issubdtype(time.dtype, np.number):
            raise ResultFormatError(f"{path}: the time is not a 1-D series of numbers (shape {time.shape})")
        if not np.isfinite(time).all():
            raise ResultFormatError(f"{path}: the time has a non-finite value at sample {int(np.flatnonzero(~np.isfinite(time))[0])}")
        if time.size > 1 and not (np.diff(time) > 0).all():
            raise ResultFormatError(f"{path}: the time is not increasing at sample {int(np.flatnonzero(np.diff(time) <= 0)[0]) + 1}")
        for name, values in self.signals.items():
            rows = np.shape(values)[0] if np.ndim(values) else 0
            if rows != time.size:
                raise ResultFormatError(f"{path}: the signal {name!r} has {rows} samples, the time {time.size}")
        if self.status not in ("complete", "diverged", "interrupted", "failed"):
            raise ResultFormatError(f"{path}: the status {self.status!r} is not one a run ends with")

    def plot(self, path: str | Path | None = None):
        """Contact-point displacement over load position (and dropper slack, if recorded).
        Writes a PNG when ``path`` is given; returns the matplotlib figure."""
        from .plots import plot_result

        return plot_result(self, path)


def _saved_contact_statistics(f) -> list[dict]:
    """``/contact_statistics`` of a results file (none before it existed: an empty list)."""
    if "contact_statistics" not in f:
        return []
    groups = sorted(f["contact_statistics"], key=lambda name: int(name.rsplit("_", 1)[1]))
    out = []
    for name in groups:
        attrs = f["contact_statistics"][name].attrs
        out.append({k: (v.tolist() if hasattr(v, "tolist") else v) for k, v in attrs.items()})
    return out
