"""Tried as a hostile or careless user would (issue: security and reliability). Each class of
defect found is reproduced and the new behaviour asserted: the HiL session cannot be taken over,
every run ends, nothing aborts, nothing the user asked to save is lost, physical blow-up is
reported, and every failure is one named line, never a traceback.

No test here depends on wall-clock timing: signals are sent when the run's own output says it
has reached a point, and runs are made far too long to end on their own before then.
"""

from __future__ import annotations

import json
import os
import re
import signal
import socket
import struct
import subprocess
import sys
import threading
import zlib
from pathlib import Path

import numpy as np
import pytest

import catenary_rt as crt

SHORT = ["--set", "catenary.spans=5", "--set", "load.start_position=60", "--set", "integrator.duration=0.2"]


def cli(*args, **kwargs):
    return subprocess.run(["catenary-rt", *args], capture_output=True, text=True, timeout=300, **kwargs)


def one_line_error(out, code=2):
    """A failure the way the CLI promises it: the exit code, an `error:` line last, no traceback."""
    assert out.returncode == code, (out.returncode, out.stderr)
    assert "Traceback" not in out.stderr and "panicked" not in out.stderr, out.stderr
    assert out.stderr.strip().splitlines()[-1].startswith("error: "), out.stderr
    return out.stderr


# --- A wire-protocol client written here from docs/hil-protocol.md (struct + zlib), independent of
# --- the Rust encoder.

INPUT = struct.Struct("<IHHIIQdddI")  # magic, version, flags, sequence, reserved, time, force, head y, head v, reserved
OUTPUT = struct.Struct("<IHHIIQQddddI")


def input_frame(sequence: int, force: float, flags: int = 0) -> bytes:
    body = INPUT.pack(0x4E495443, 1, flags, sequence, 0, 0, force, 0.0, 0.0, 0)
    return body + struct.pack("<I", zlib.crc32(body))


def start_server(*args):
    server = subprocess.Popen(
        ["catenary-rt", "serve", *args, "--bind", "127.0.0.1:0", "--json"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    line = server.stderr.readline()
    match = re.search(r"on (\S+):(\d+)", line)
    assert match, line + server.stderr.read()
    return server, (match.group(1), int(match.group(2)))


class Stranger(threading.Thread):
    """Sends valid frames from its own socket, sequence numbers far ahead, every other one a RESET
    or a 1e12 N force, until stopped; counts what it sent and what it was answered."""

    def __init__(self, address):
        super().__init__(daemon=True)
        self.address = address
        self.sent = 0
        self.answered = 0
        self.stop = threading.Event()

    def run(self):
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.setblocking(False)
            while not self.stop.wait(0.002):
                k = self.sent
                force = 1e12 if k % 3 == 1 else 150.0
                flags = 1 if k % 3 == 2 else 0
                s.sendto(input_frame(3_000_000_000 + k, force, flags), self.address)
                self.sent += 1
                try:
                    while s.recv(256):
                        self.answered += 1
                except BlockingIOError:
                    pass


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def closed_loop(stranger: bool, seconds=4.0):
    """The rig sends from a fixed port named as the server's --peer, so that the stranger can be
    running before the rig's first frame."""
    rig_address = f"127.0.0.1:{free_port()}"
    server, address = start_server(
        "en50318-2002-moving", "--rate", "1000", "--duration", str(seconds + 20), "--peer", rig_address
    )
    intruder = None
    try:
        if stranger:
            intruder = Stranger(address)
            intruder.start()
        rig = subprocess.Popen(
            ["catenary-rt", "rig", "--connect", f"{address[0]}:{address[1]}", "--bind", rig_address, "--rate", "1000",
             "--duration", str(seconds), "--settle", "1.0", "--json"],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        )
        rig_out, rig_err = rig.communicate(timeout=120)
        if intruder:
            intruder.stop.set()
            intruder.join()
        server.send_signal(signal.SIGINT)  # the rig is done: end the session
        out, err = server.communicate(timeout=60)
    finally:
        server.kill()
    assert rig.returncode == 0, rig_err
    return json.loads(rig_out), json.loads(out), intruder


def test_a_stranger_cannot_take_over_the_hil_session():
    calm_rig, calm_server, _ = closed_loop(stranger=False)
    rig, server, intruder = closed_loop(stranger=True)
    print("calm", calm_rig["contact_statistics"], "attacked", rig["contact_statistics"], "stranger sent", intruder.sent)
    # The stranger's frames: every one counted foreign and dropped, none answered, no reset.
    assert intruder.sent > 500
    assert server["frames"]["foreign"] == intruder.sent
    assert intruder.answered == 0
    assert server["resets"] == 0 and server["divergences"] == 0
    # The legitimate session's contact-force statistics within 1 % of an undisturbed run (the
    # issue's bound; the frames' timing over loopback varies from run to run), and every rig frame
    # accounted for as in the calm run: used, or superseded by a newer one in the same period (the
    # stranger's traffic costs the shared 2 CPUs periods, not frames).
    for key in ("mean_contact_force_N", "standard_deviation_N"):
        assert rig["contact_statistics"][key] == pytest.approx(calm_rig["contact_statistics"][key], rel=0.01)
    print("calm frames", calm_server["frames"], "attacked frames", server["frames"])
    accounted = lambda f: f["used"] + f["superseded"] + f["unread_at_stop"]
    assert accounted(server["frames"]) == pytest.approx(accounted(calm_server["frames"]), rel=0.01)
    assert sum(server["frames"]["rejected"].values()) == 0


def test_serve_warns_on_a_wildcard_bind_and_ends_without_a_rig():
    out = cli("serve", "paper-linear", "--bind", "0.0.0.0:0", "--duration", "0.3", "--json")
    assert out.returncode == 0, out.stderr
    assert "listening on every interface" in out.stderr
    stats = json.loads(out.stdout)
    assert stats["stopped_by"] == "duration" and stats["periods"] + stats["missed_periods"] == 300


def test_the_duration_holds_after_a_divergence():
    server, address = start_server("paper-linear", "--rate", "1000", "--duration", "1.5", "--max-force", "1e9")
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        for k in range(1, 60):
            s.sendto(input_frame(k, 1e8), address)  # lifts the wire metres: a physical blow-up
    out, err = server.communicate(timeout=60)
    stats = json.loads(out)
    assert server.returncode == 1, err  # a diverged session is a failed one
    assert stats["divergences"] == 1 and "blow-up at step 1 " in stats["divergence"]
    assert stats["stopped_by"] == "duration" and stats["periods"] + stats["missed_periods"] == 1500


def test_a_rig_without_a_server_gives_up_with_a_named_error():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))  # a port nobody answers on
        port = s.getsockname()[1]
        out = cli("rig", "--connect", f"127.0.0.1:{port}", "--connect-timeout", "0.3", "--json")
    err = one_line_error(out, code=1)
    assert "no answer from the server" in err and json.loads(out.stdout)["stopped_by"] == "no_server"


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["rig", "--duration", "1e15"], "duration = 1000000000000000 s is out of range"),
        (["rig", "--seed", "-1"], "--seed"),
        (["serve", "paper-linear", "--watchdog-periods", "-1"], "--watchdog-periods"),
        (["serve", "paper-linear", "--cpu", "-1"], "--cpu"),
        (["serve", "paper-linear", "--cpu", "100000", "--duration", "0.1"], "cpu = 100000 is out of range"),
        (["serve", "paper-linear", "--duration", "1e15"], "duration = 1000000000000000 s is out of range"),
        (["serve", "paper-linear", "--log", "/proc/catenary.csv", "--duration", "0.1"], "--log /proc/catenary.csv"),
        (["serve", "paper-linear", "--key-file", "/nonexistent.key"], "key file /nonexistent.key"),
        (["serve", "paper-linear", "--peer", "nonsense"], "peer = \"nonsense\""),
    ],
)
def test_bad_hil_options_are_named_errors(args, needle):
    out = cli(*args)
    assert out.returncode == 2, out.stderr
    assert needle in out.stderr and "Traceback" not in out.stderr and "panicked" not in out.stderr
    assert "serving" not in out.stderr, "refused only after starting"


def test_a_short_key_file_is_refused(tmp_path):
    key = tmp_path / "rig.key"
    key.write_text("00ff" * 4 + "\n")
    out = cli("serve", "paper-linear", "--key-file", str(key), "--duration", "0.1")
    assert out.returncode == 2 and "too short" in out.stderr


def test_runs_too_large_for_the_memory_are_refused_before_they_start():
    out = cli("simulate", "paper-linear", "--set", "integrator.duration=3e5")
    err = one_line_error(out)
    assert "GB of memory" in err and "outputs.sample_interval" in err and "started" not in err
    scenario = crt.Scenario.builtin("paper-linear").with_overrides({"integrator.duration": 3e5})
    with pytest.raises(crt.InsufficientMemoryError, match="GB"):
        crt.simulate(scenario)


# --- Nothing lost ---------------------------------------------------------------------------------

LONG = ["--set", "integrator.duration=600", "--set", "outputs.sample_interval=0.05"]


def interrupt_mid_run(tmp_path, signum, extra=()):
    """Starts a run that cannot end for minutes, sends `signum` once its progress line says a tenth
    is done, and returns (output path, process, stderr)."""
    path = tmp_path / "partial.h5"
    proc = subprocess.Popen(
        ["catenary-rt", "simulate", "paper-linear", *LONG, "-o", str(path), *extra],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    lines = []
    for line in proc.stderr:
        lines.append(line)
        if " 10 % " in line:
            break
    proc.send_signal(signum)
    _, rest = proc.communicate(timeout=120)
    return path, proc, "".join(lines) + rest


@pytest.mark.parametrize(("signum", "code", "word"), [(signal.SIGTERM, 143, "terminated"), (signal.SIGINT, 130, "interrupted")])
def test_sigterm_and_sigint_keep_the_results(tmp_path, signum, code, word):
    path, proc, err = interrupt_mid_run(tmp_path, signum)
    assert proc.returncode == code, err
    assert word in err and "Traceback" not in err
    saved = crt.Result.load(path)
    planned = saved.statistics["planned_steps"]
    assert saved.status == "interrupted"
    assert 0.1 * planned <= saved.statistics["steps"] < planned
    assert saved.time.size > 1 and np.isfinite(saved.contact_point_displacement).all()


def test_output_paths_are_checked_before_the_run(tmp_path):
    scenario_file = tmp_path / "mine.toml"
    scenario_file.write_text(cli("show", "paper-linear").stdout)
    existing = tmp_path / "old.h5"
    existing.write_text("precious")
    link = tmp_path / "link.h5"
    link.symlink_to(existing)
    (tmp_path / "folder").mkdir()
    cases = [
        (["-o", str(existing)], "exists; pass --force"),
        (["-o", str(scenario_file), "--force"], "is the input file"),
        (["-o", str(link), "--force"], "symbolic link"),
        (["-o", "/dev/null", "--force"], "not a regular file"),
        (["-o", str(tmp_path / "folder"), "--force"], "is a directory"),
        (["-o", "/proc/run.h5"], "not writable"),
        (["--plot", str(existing)], "exists; pass --force"),
    ]
    for args, needle in cases:
        out = cli("simulate", str(scenario_file), *LONG, *args)
        err = one_line_error(out)
        assert needle in err, (args, err)
        assert "started" not in err, f"{args}: the run started before the path was refused"
    assert existing.read_text() == "precious"
    assert "[catenary]" in scenario_file.read_text()
    out = cli("simulate", "paper-linear-resting", *SHORT, "-o", str(existing), "--force", "--quiet")
    assert out.returncode == 0, out.stderr
    assert crt.Result.load(existing).complete


def test_rig_output_is_checked_before_the_start(tmp_path):
    existing = tmp_path / "record.h5"
    existing.write_bytes(b"keep")
    out = cli("rig", "--connect", "127.0.0.1:9", "--connect-timeout", "0.1", "-o", str(existing))
    assert out.returncode == 2 and "exists; pass --force" in out.stderr
    assert existing.read_bytes() == b"keep"


def test_ctrl_c_interrupts_a_long_python_step():
    script = (
        "import catenary_rt as crt\n"
        "sim = crt.Simulation('paper-linear')\n"
        "sim.step(steps=100)\n"
        "try:\n"  # the signal may land as soon as the line is out: inside the try
        "    print('stepping', flush=True)\n"
        "    sim.step(steps=10**9)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted at', sim.time, flush=True)\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "stepping"
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)  # without the fix: 10^9 steps, hours
    assert proc.returncode == 0, err
    match = re.search(r"interrupted at (\S+)", out)
    assert match and float(match.group(1)) >= 100 * 0.0025, out


def test_a_simulation_can_be_stepped_from_other_threads():
    sim = crt.Simulation("paper-linear")
    errors = []

    def work():
        try:
            for _ in range(20):
                sim.step(contact_force=120.0, steps=5)
        except BaseException as err:  # a Rust panic would surface as BaseException
            errors.append(err)

    threads = [threading.Thread(target=work) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    assert sim.time == pytest.approx(3 * 20 * 5 * sim.time_step)


# --- Physical divergence --------------------------------------------------------------------------


def test_a_physically_blown_up_run_is_reported_as_diverged(tmp_path):
    path = tmp_path / "blown.h5"
    out = cli("simulate", "paper-linear", "--set", "load.force=2e4", "--set", "integrator.duration=1", "-o", str(path), "--json")
    err = one_line_error(out, code=1)
    assert "encumbrance" in err and "blow-up at step" in err
    assert json.loads(out.stdout)["status"] == "diverged"
    assert crt.Result.load(path).status == "diverged"


def test_every_builtin_stays_inside_its_physical_bounds():
    """The bounds must not fire on the shipped scenarios (1 s of each)."""
    for name in crt.builtin_scenarios():
        result = crt.simulate(crt.Scenario.builtin(name).with_overrides({"integrator.duration": 1.0}), check=False)
        assert result.status == "complete", (name, result.failure)


# --- Named errors ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--set", "catenary.masts.stiffness=1e30"], "catenary.masts.stiffness = 1e30 is out of range"),
        (["--set", "integrator.duration=0.5\nload.speed=1"], "integrator.duration: the value"),
        (["--set", 'name="a\\u0000b"'], "name = "),
        (["--set", "integrator.divergence_force_factor=1"], "integrator.divergence_force_factor = 1 is out of range"),
    ],
)
def test_bad_values_are_errors_that_name_the_key(args, needle):
    err = one_line_error(cli("simulate", "paper-linear", *args))
    assert needle in err and "started" not in err


def test_a_non_utf8_scenario_is_a_one_line_error(tmp_path):
    path = tmp_path / "latin1.toml"
    path.write_bytes(cli("show", "paper-linear").stdout.replace("Table I", "Tabl\u00e9 I").encode("latin-1"))
    err = one_line_error(cli("simulate", str(path)))
    assert "not UTF-8" in err


def test_result_load_checks_the_format_version(tmp_path):
    import h5py

    result = crt.simulate(crt.Scenario.builtin("paper-linear").with_overrides({"integrator.duration": 0.01}))
    path = result.save(tmp_path / "r.h5")
    with h5py.File(path, "a") as f:
        f.attrs["format_version"] = 99
    with pytest.raises(crt.ResultFormatError, match="format version 99"):
        crt.Result.load(path)
    with h5py.File(path, "a") as f:
        f.attrs["format_version"] = crt.result.FORMAT_VERSION
        f["signals"].create_dataset("a_future_signal", data=np.zeros(3))
        del f["model"]
    with pytest.raises(crt.ResultFormatError, match="no /model"):
        crt.Result.load(path)
    (tmp_path / "junk.h5").write_text("not hdf5")
    with pytest.raises(crt.ResultFormatError, match="not a readable HDF5"):
        crt.Result.load(tmp_path / "junk.h5")


def test_a_result_with_an_unknown_signal_still_summarises(tmp_path):
    import h5py

    result = crt.simulate(crt.Scenario.builtin("paper-linear").with_overrides({"integrator.duration": 0.01}))
    path = result.save(tmp_path / "r.h5")
    with h5py.File(path, "a") as f:
        f["signals"].create_dataset("a_future_signal", data=np.zeros(result.time.size))
    loaded = crt.Result.load(path)
    assert loaded.summary()["signals"]["a_future_signal"]["max"] == 0.0


def test_serve_log_that_cannot_be_written_is_an_error_before_the_start():
    out = cli("serve", "paper-linear", "--log", "/proc/self/nonexistent/log.csv", "--duration", "0.1")
    assert out.returncode == 2 and "--log" in out.stderr and "serving" not in out.stderr


def test_existing_log_needs_force(tmp_path):
    log = tmp_path / "log.h5"
    log.write_text("old")
    out = cli("serve", "paper-linear", "--log", str(log), "--duration", "0.1")
    assert out.returncode == 2 and "exists" in out.stderr and log.read_text() == "old"
    out = cli("serve", "paper-linear", "--log", str(log), "--force", "--duration", "0.1", "--json")
    assert out.returncode == 0, out.stderr
    record = crt.load_record(log)
    assert record.kind == "server_log" and record.units["height"] == "m"
    # No rig connected: the model waits at rest, and the log has no model periods (a session with
    # a rig: tests/test_hil.py).
    assert record.period.size == record.statistics["model_steps"] == 0
    assert not list(tmp_path.glob(".*periods.csv")), "the temporary period lines are removed"
