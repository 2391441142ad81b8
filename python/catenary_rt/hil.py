"""Hardware-in-the-loop: the fixed-rate UDP server around the moving-frame model and a virtual rig.

Both loops run in Rust (``crates/catenary-hil``) with the GIL released, no Python and no allocation
per period. SIGINT and SIGTERM end them cleanly with their statistics. The wire protocol is in
``docs/hil-protocol.md``.
"""

from __future__ import annotations

import json
import signal
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from ._native import core
from ._memory import available_bytes
from .contact import force_figures
from .records import save_record, server_log_signals
from .scenario import Scenario

#: The rig's default pantograph: the EN 50318 two-mass model of the moving-frame preset.
DEFAULT_SCENARIO = "en50318-2002-moving"


@contextmanager
def _signals_to_rust():
    """Lets SIGINT/SIGTERM reach the Rust loop's stop flag instead of raising in Python."""
    previous = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    for s in previous:
        signal.signal(s, lambda *_: None)
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


def serve(
    scenario: Scenario | str,
    bind: str,
    rate_hz: float,
    duration_s: float | None = None,
    *,
    watchdog_periods: int = 50,
    safe_ramp_s: float = 0.5,
    compensate_delay_s: float = 0.0,
    fifo_priority: int | None = None,
    lock_memory: bool = False,
    cpu: int | None = None,
    log_path: str | None = None,
    ready: Callable[[str], None] | None = None,
    peer: str | None = None,
    max_contact_force_n: float | None = None,
    key_file: str | None = None,
    busy_poll: bool = False,
    foreign: str = "kernel",
) -> dict:
    """Runs the server for ``duration_s`` (s, from its start) or until SIGINT/SIGTERM; returns its
    statistics. The session locks to ``peer`` (HOST:PORT) or the first rig to complete the handshake; see
    docs/hil-protocol.md for the session and threat model. ``log_path``: an HDF5 file of one row per
    period (docs/results.md, "HiL records"), written when the session ends. ``foreign``: how
    datagrams of other sources are dropped once the session has its peer, ``"kernel"`` (the socket
    connected to the peer: no cost, not counted) or ``"read"`` (read and counted)."""
    if not isinstance(scenario, Scenario):
        scenario = Scenario.resolve(scenario)
    # The loop's log thread writes plain lines (cheap, appendable, nothing lost if the process
    # dies); they become the HDF5 log when the session ends.
    periods_csv = None if log_path is None else crash_record_path(log_path)
    if periods_csv is not None and periods_csv.exists():
        raise FileExistsError(
            f"{periods_csv} holds the per-period record of an earlier session that did not end (killed or crashed): "
            f"turn it into an HDF5 log with `catenary-rt recover-log {periods_csv} --rate RATE -o LOG.h5`, or move it "
            f"away; it is never overwritten"
        )
    try:
        with _signals_to_rust():
            text = core().serve(
                scenario.text, list(scenario.overrides), bind, float(rate_hz), duration_s,
                watchdog_periods=watchdog_periods, safe_ramp_s=safe_ramp_s, compensate_delay_s=compensate_delay_s,
                fifo_priority=fifo_priority, lock_memory=lock_memory, cpu=cpu,
                log_path=None if periods_csv is None else str(periods_csv), ready=ready,
                peer=peer, max_contact_force_n=max_contact_force_n, key_file=key_file, busy_poll=busy_poll,
                memory_limit_bytes=available_bytes(), foreign=foreign,
            )
    except BaseException:
        # A start that failed leaves the header alone: nothing to keep. Recorded periods are kept.
        if periods_csv is not None and _header_only(periods_csv):
            periods_csv.unlink(missing_ok=True)
        raise
    statistics = json.loads(text)
    if periods_csv is not None:
        time, signals = server_log_signals(periods_csv, rate_hz)
        save_record(log_path, "server_log", time, signals, scenario.toml, statistics)
        periods_csv.unlink()
    return statistics


def crash_record_path(log_path: str | Path) -> Path:
    """Where the server streams the per-period lines of ``--log LOG`` while it runs:
    ``.LOG.periods.csv`` beside it, removed once the HDF5 log is written, left by a killed server."""
    log_path = Path(log_path)
    return log_path.with_name(f".{log_path.name}.periods.csv")


def _header_only(path: Path) -> bool:
    try:
        with open(path, "rb") as f:
            return f.read(4096).count(b"\n") <= 1
    except OSError:
        return False


def recover_log(record_path: str | Path, rate_hz: float, log_path: str | Path) -> Path:
    """The HDF5 server log (docs/results.md, "HiL records") from the per-period lines a killed
    server left (``.LOG.periods.csv``); ``rate_hz`` is the server's ``--rate`` (the lines count
    periods). The lines are kept: remove them once the log is checked."""
    record_path = Path(record_path)
    if not record_path.is_file():
        raise FileNotFoundError(f"{record_path}: no such per-period record")
    if not (np.isfinite(rate_hz) and rate_hz > 0):  # the server's own --rate was checked when it ran
        raise ValueError(f"--rate = {rate_hz} Hz is out of range: allowed > 0 Hz (the server's --rate)")
    text = record_path.read_text(encoding="utf-8", errors="replace")
    # The kill can land inside a line (the log thread writes in buffered blocks): a line without
    # its end is dropped, the complete ones kept.
    complete = text[: text.rfind("\n") + 1]
    lines = complete.splitlines(keepends=True)
    try:
        time, signals = server_log_signals(lines, rate_hz)
    except ValueError as err:
        raise ValueError(f"{record_path}: not a server's per-period record ({err})") from None
    statistics = {"recovered_from": str(record_path), "model_steps": int(time.size), "rate_hz": float(rate_hz),
                  "partial_line_dropped": len(complete) < len(text)}
    save_record(log_path, "server_log", time, signals, "", statistics)
    return Path(log_path)


@dataclass
class RigResult:
    statistics: dict
    #: time (s), contact_force, measured_force (N), actuator_position, commanded_height,
    #: head_displacement (m), one entry per period after the model's first answer.
    record: dict[str, np.ndarray]

    #: The rig's scenario (its pantograph), normalised TOML.
    scenario_toml: str = ""

    def contact_statistics(self, settle_s: float = 2.0) -> dict:
        """Mean, sigma, max, min (N) of the true contact force, 20 Hz low-pass, after ``settle_s``."""
        return force_statistics(self.record["time"], self.record["contact_force"], settle_s)

    def save(self, path, statistics: dict | None = None) -> Path:
        """Writes the record as HDF5 (docs/results.md, "HiL records"), with ``statistics`` (default:
        the run's) as an attribute; read it back with :func:`catenary_rt.records.load_record`."""
        return save_record(path, "rig_record", self.record["time"], self.record, self.scenario_toml, statistics or self.statistics)


def force_statistics(time: np.ndarray, force: np.ndarray, settle_s: float = 2.0) -> dict:
    """Mean, sigma, extremes (N) of the 20 Hz low-passed ``force`` and its loss of contact (%) after
    ``settle_s`` (s) of a record sampled at ``time`` (s); ``window_s`` says the span evaluated."""
    time, force = np.asarray(time, dtype=float), np.asarray(force, dtype=float)
    if time.size < 10 or time[-1] <= settle_s:
        raise ValueError(f"the record ends at {time[-1] if time.size else 0:.3f} s, before the settling time {settle_s} s")
    return {**force_figures(time, force, time >= settle_s), "window_s": [float(settle_s), float(time[-1])]}


def rig(
    connect: str,
    rate_hz: float,
    duration_s: float,
    scenario: Scenario | str = DEFAULT_SCENARIO,
    *,
    actuator_delay_s: float = 0.0,
    actuator_lag_s: float = 0.0,
    compensate: bool = False,
    sensor_noise_n: float = 0.0,
    seed: int = 1,
    fifo_priority: int | None = None,
    lock_memory: bool = False,
    cpu: int | None = None,
    key_file: str | None = None,
    connect_timeout_s: float = 10.0,
    answer_timeout_s: float = 1.0,
    bind: str | None = None,
) -> RigResult:
    """Runs the virtual rig (the scenario's [pantograph]) against a server at ``connect``. It stops
    after ``duration_s`` of record, when the server says it stopped, when the server has not
    answered within ``connect_timeout_s`` of the start or goes silent for ``answer_timeout_s``
    (``statistics["stopped_by"]`` says which)."""
    if not isinstance(scenario, Scenario):
        scenario = Scenario.resolve(scenario)
    with _signals_to_rust():
        text, record = core().rig(
            scenario.text, list(scenario.overrides), connect, float(rate_hz), float(duration_s),
            actuator_delay_s=actuator_delay_s, actuator_lag_s=actuator_lag_s, compensate=compensate,
            sensor_noise_n=sensor_noise_n,
            seed=seed, fifo_priority=fifo_priority, lock_memory=lock_memory, cpu=cpu, key_file=key_file,
            connect_timeout_s=connect_timeout_s, answer_timeout_s=answer_timeout_s, memory_limit_bytes=available_bytes(),
            bind=bind,
        )
    return RigResult(json.loads(text), dict(record), scenario.toml)


def monolithic(
    scenario: Scenario | str, rate_hz: float, duration_s: float, settle_s: float = 2.0, pantograph: int = 0
) -> dict:
    """The same pantograph and catenary in one simulation at the loop's step: the HiL reference
    (the statistics of pantograph ``pantograph``, 0 the leading one: the rig's)."""
    from .simulate import simulate

    if not isinstance(scenario, Scenario):
        scenario = Scenario.resolve(scenario)
    s = scenario.with_overrides(
        {"integrator.time_step": 1.0 / rate_hz, "integrator.duration": duration_s, "outputs.signals": ["contact_force"]}
    )
    result = simulate(s)
    force = np.asarray(result.contact_force).reshape(len(result.time), -1)[:, pantograph]
    return force_statistics(result.time, force, settle_s)
