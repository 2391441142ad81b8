"""Tried as a hostile or careless user would (issue: security and reliability). Each class of
defect found is reproduced and the new behaviour asserted: the HiL session cannot be taken over,
every run ends, nothing aborts, nothing the user asked to save is lost, physical blow-up is
reported, and every failure is one named line, never a traceback.

No test here depends on wall-clock timing: signals are sent when the run's own output says it
has reached a point, and runs are made far too long to end on their own before then.
"""

from __future__ import annotations

import contextlib
import hashlib
import hmac
import json
import os
import re
import select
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


def cli(*args, timeout=300, **kwargs):
    return subprocess.run(["catenary-rt", *args], capture_output=True, text=True, timeout=timeout, **kwargs)


def one_line_error(out, code=2):
    """A failure the way the CLI promises it: the exit code, an `error:` line last, no traceback."""
    assert out.returncode == code, (out.returncode, out.stderr)
    assert "Traceback" not in out.stderr and "panicked" not in out.stderr, out.stderr
    assert out.stderr.strip().splitlines()[-1].startswith("error: "), out.stderr
    return out.stderr


# --- A wire-protocol client written here from docs/hil-protocol.md (struct + zlib + hmac),
# --- independent of the Rust encoder.

# magic, version, flags, sequence, reserved, rig nonce, server nonce, time, force, head y, head v, reserved
INPUT = struct.Struct("<IHHIIQQQdddI")
# magic, version, status, sequence, answered, rig nonce, server nonce, time, answered time, t, z, z', z'', reserved
OUTPUT = struct.Struct("<IHHIIQQQQddddI")
HELLO, RESET = 1 << 1, 1 << 0
WELCOME, STOPPED, WATCHDOG = 1 << 5, 1 << 4, 1 << 0


def tag(frame: bytes, key: bytes | None) -> bytes:
    """The frame with its HMAC-SHA256 tag (left 16 bytes) when a key is set."""
    return frame if key is None else frame + hmac.new(key, frame, hashlib.sha256).digest()[:16]


def input_frame(sequence: int, force: float, flags: int = 0, rig_nonce: int = 1, server_nonce: int = 0,
                key: bytes | None = None) -> bytes:
    body = INPUT.pack(0x4E495443, 2, flags, sequence, 0, rig_nonce, server_nonce, 0, force, 0.0, 0.0, 0)
    return tag(body + struct.pack("<I", zlib.crc32(body)), key)


def output_frame(datagram: bytes, key: bytes | None = None) -> dict | None:
    """The fields of an answer (None if it does not check out)."""
    size = OUTPUT.size + 4
    if key is not None:
        frame, mac = datagram[:size], datagram[size:]
        if not hmac.compare_digest(mac, hmac.new(key, frame, hashlib.sha256).digest()[:16]):
            return None
        datagram = frame
    if len(datagram) != size or zlib.crc32(datagram[:-4]) != struct.unpack("<I", datagram[-4:])[0]:
        return None
    fields = OUTPUT.unpack(datagram[:-4])
    return {"status": fields[2], "sequence": fields[3], "rig_nonce": fields[5], "server_nonce": fields[6], "height": fields[10]}


def handshake(sock: socket.socket, address, rig_nonce: int, key: bytes | None = None) -> int:
    """HELLO until the server's WELCOME echoes `rig_nonce`; returns the server's nonce."""
    sock.settimeout(0.05)
    for attempt in range(200):
        sock.sendto(input_frame(attempt + 1, 0.0, HELLO, rig_nonce, 0, key), address)
        try:
            answer = output_frame(sock.recv(256), key)
        except TimeoutError:
            continue
        if answer and answer["status"] & WELCOME and answer["rig_nonce"] == rig_nonce:
            return answer["server_nonce"]
    raise AssertionError("no WELCOME")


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
                s.sendto(input_frame(3_000_000_000 + k, force, flags, 99, 12345), self.address)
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
    server, address = start_server(  # --foreign read: the stranger's frames reach the loop, to be counted
        "en50318-2002-moving", "--rate", "1000", "--duration", str(seconds + 20), "--peer", rig_address, "--foreign", "read"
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


# --- Replay (protocol version 2's handshake) -----------------------------------------------------


def status_of(datagram: bytes) -> int:
    """An answer's status word (read in place: a tagged datagram is the frame, then its tag)."""
    return struct.unpack_from("<H", datagram, 6)[0]


class Relay(threading.Thread):
    """The network between rig and server, as an attacker on it sees it: the rig connects to the
    relay, the server sees the relay's second socket as the rig's address. It forwards both ways
    and records every datagram; once `after` answers have passed it injects `to_server` frames as
    if from the rig's address and `to_rig` frames as if from the server's (one each per answer).
    `broken`: from then on 4 in 10 answers are dropped and replaced by captured ones, and two
    captured input frames follow each of the rig's."""

    def __init__(self, server_address, to_server=(), to_rig=(), after=200, broken=None):
        super().__init__(daemon=True)
        self.server_address = server_address
        self.rig_side = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.rig_side.bind(("127.0.0.1", 0))
        self.server_side = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.server_side.bind(("127.0.0.1", 0))
        self.rig_address = None
        self.from_rig, self.from_server = [], []
        self.to_server, self.to_rig = list(to_server), list(to_rig)
        self.after, self.broken = after, broken
        self.answers = 0
        self.injected = {"server": 0, "rig": 0}
        self.stop = threading.Event()

    def address(self, side) -> str:
        return "127.0.0.1:%d" % side.getsockname()[1]

    def run(self):
        while not self.stop.is_set():
            ready, _, _ = select.select([self.rig_side, self.server_side], [], [], 0.01)
            for side in ready:
                data, source = side.recvfrom(2048)
                if side is self.rig_side:
                    self.rig_address = source
                    self.from_rig.append(data)
                    self.server_side.sendto(data, self.server_address)
                    if self.broken and self.answers >= self.after:
                        for _ in range(2):
                            self.inject("server", self.broken["inputs"][self.injected["server"] % len(self.broken["inputs"])])
                    continue
                self.from_server.append(data)
                if self.rig_address is None:
                    continue
                if status_of(data) & WELCOME:
                    self.rig_side.sendto(data, self.rig_address)
                    continue
                self.answers += 1
                if self.broken and self.answers >= self.after and self.answers % 10 < 4:
                    self.inject("rig", self.broken["answers"][self.injected["rig"] % len(self.broken["answers"])])
                    continue
                self.rig_side.sendto(data, self.rig_address)
                if self.answers >= self.after:
                    if self.to_server:
                        self.inject("server", self.to_server.pop(0))
                    if self.to_rig:
                        self.inject("rig", self.to_rig.pop(0))

    def inject(self, where, data):
        self.injected[where] += 1
        if where == "server":
            self.server_side.sendto(data, self.server_address)
        else:
            self.rig_side.sendto(data, self.rig_address)


def relayed_session(key_file=None, peer=False, seconds=1.5, **relay):
    """One closed-loop session through a relay; returns (rig exit, rig JSON, rig stderr, server
    exit, server JSON, the relay)."""
    keys = ["--key-file", str(key_file)] if key_file else []
    probe = Relay(("127.0.0.1", 9))  # only to reserve the relay's server-side port before the server starts
    extra = ["--peer", probe.address(probe.server_side)] if peer else []
    server, address = start_server("paper-linear", "--rate", "1000", "--duration", "60", *keys, *extra)
    try:
        r = Relay(address, **relay)
        r.server_side.close()
        r.server_side = probe.server_side
        probe.rig_side.close()
        r.start()
        rig = subprocess.run(
            ["catenary-rt", "rig", "--connect", r.address(r.rig_side), "--rate", "1000", "--duration", str(seconds),
             "--settle", "0.5", "--json", *keys],
            capture_output=True, text=True, timeout=120,
        )
        server.send_signal(signal.SIGINT)
        out, err = server.communicate(timeout=60)
        deadline = 200
        while not any(status_of(d) & STOPPED for d in r.from_server[-3:]) and deadline:
            threading.Event().wait(0.01)  # the server's last frame, flagged STOPPED, to the relay
            deadline -= 1
        r.stop.set()
        r.join()
    finally:
        server.kill()
    return rig.returncode, json.loads(rig.stdout), rig.stderr, server.returncode, json.loads(out), r


@pytest.fixture(scope="module", params=["no key", "key"])
def capture(request, tmp_path_factory):
    """Session one, recorded on the wire: the rig's HELLOs and inputs, the server's WELCOMEs,
    answers and its STOPPED notice."""
    key_file = None
    if request.param == "key":
        key_file = tmp_path_factory.mktemp("key") / "rig.key"
        key_file.write_text(os.urandom(32).hex() + "\n")
        key_file.chmod(0o600)
    rig_code, rig, _, server_code, server, r = relayed_session(key_file)
    assert rig_code == 0 and server_code == 0 and rig["stopped_by"] == "duration"
    inputs = [d for d in r.from_rig if not struct.unpack_from("<H", d, 6)[0] & HELLO]
    hellos = [d for d in r.from_rig if struct.unpack_from("<H", d, 6)[0] & HELLO]
    answers = [d for d in r.from_server if not status_of(d) & WELCOME]
    assert hellos and len(inputs) > 1000 and status_of(answers[-1]) & STOPPED
    return {"key_file": key_file, "hellos": hellos, "inputs": inputs, "answers": answers, "rig": rig}


def test_captures_replayed_from_another_socket_never_take_a_new_session(capture):
    """The first finding: one replayed authenticated frame locked a server without --peer to the
    sender. Now every captured frame (HELLOs first) from a stranger's socket, before the rig."""
    replayed = capture["hellos"] + capture["inputs"][:200]
    stranger = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    key_file = capture["key_file"]
    keys = ["--key-file", str(key_file)] if key_file else []
    server, address = start_server("paper-linear", "--rate", "1000", "--duration", "60", *keys)
    try:
        for data in replayed:
            stranger.sendto(data, address)
            threading.Event().wait(0.0005)
        threading.Event().wait(0.05)
        rig = subprocess.run(
            ["catenary-rt", "rig", "--connect", "%s:%d" % address, "--rate", "1000", "--duration", "1.0",
             "--settle", "0.5", "--json", *keys], capture_output=True, text=True, timeout=120,
        )
        server.send_signal(signal.SIGINT)
        out, err = server.communicate(timeout=60)
    finally:
        server.kill()
    stats, rig_stats = json.loads(out), json.loads(rig.stdout)
    assert rig.returncode == 0 and server.returncode == 0, rig.stderr + err
    assert rig_stats["stopped_by"] == "duration" and rig_stats["session_established"]
    # Not one replayed input frame was used or locked the session: the rig's is the session.
    assert stats["frames"]["rejected"]["wrong_session"] == 200, stats["frames"]
    assert stats["peer"] != "127.0.0.1:%d" % stranger.getsockname()[1]
    assert stats["frames"]["used"] + stats["frames"]["superseded"] <= rig_stats["periods"]
    # The stranger was sent WELCOMEs for its replayed HELLOs (as any HELLO is) and nothing else.
    stranger.setblocking(False)
    got = []
    with contextlib.suppress(BlockingIOError):
        while True:
            got.append(stranger.recv(256))
    assert all(status_of(d) & WELCOME for d in got) and len(got) <= len(capture["hellos"])


@pytest.mark.parametrize("peer", [False, True], ids=["first sender", "--peer"])
def test_captures_replayed_as_the_peer_are_rejected_on_both_sides(capture, peer):
    """The second finding: a replayed input frame with a high sequence number, spoofed to the rig's
    address, locked the new rig out; a replayed STOPPED answer ended it at once, and both rigs
    exited 0. Now 20 captured inputs (sequence numbers far ahead) go to the server as the rig's,
    and 20 captured answers ending in the STOPPED notice go to the rig as the server's."""
    old_answers = capture["answers"][-20:]
    rig_code, rig, rig_err, server_code, server, r = relayed_session(
        capture["key_file"], peer, to_server=capture["inputs"][-20:], to_rig=old_answers
    )
    assert r.injected == {"server": 20, "rig": 20}
    assert rig_code == 0 and server_code == 0, rig_err
    assert rig["stopped_by"] == "duration", "a replayed STOPPED ended the rig"
    assert rig["answers_rejected"]["wrong_session"] == 20
    f = server["frames"]
    assert f["rejected"]["wrong_session"] == 20 and f["rejected_from_peer"] == 20
    assert f["lost"] == 0, "a replayed sequence number moved the session's on"
    assert rig["failure"] is None and server["failure"] is None
    calm = capture["rig"]["contact_statistics"]["standard_deviation_N"]
    assert rig["contact_statistics"]["standard_deviation_N"] == pytest.approx(calm, rel=0.03)


def test_a_broken_session_is_a_failure_on_both_sides(capture):
    """An attacker who replaces 4 in 10 answers with captured ones and sends two captured inputs
    for each of the rig's: the rig never takes a captured answer, and both ends exit 1 naming
    why instead of reporting the session's figures as a success."""
    broken = {"inputs": capture["inputs"], "answers": capture["answers"][:-1]}
    rig_code, rig, rig_err, server_code, server, r = relayed_session(capture["key_file"], broken=broken, after=100)
    assert rig_code == 1 and server_code == 1
    assert rig["failure"].startswith("answers_missing") and "the session failed" in rig_err
    # The relay goes on injecting after the rig has stopped: the rig saw a part of them, every one
    # rejected for its session (about 4 for each 6 it took).
    rejected = rig["answers_rejected"]
    assert sum(rejected.values()) == rejected["wrong_session"] > 0.5 * rig["answers_received"], rejected
    assert "were rejected" in server["failure"] and server["frames"]["rejected"]["wrong_session"] == r.injected["server"]


def test_serve_warns_on_a_wildcard_bind_and_ends_without_a_rig():
    out = cli("serve", "paper-linear", "--bind", "0.0.0.0:0", "--duration", "0.3", "--json")
    assert out.returncode == 0, out.stderr
    assert "listening on every interface" in out.stderr
    stats = json.loads(out.stdout)
    assert stats["stopped_by"] == "duration" and stats["periods"] + stats["missed_periods"] == 300


def test_the_duration_holds_after_a_divergence():
    server, address = start_server("paper-linear", "--rate", "1000", "--duration", "1.5", "--max-force", "1e9")
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        server_nonce = handshake(s, address, rig_nonce=7)
        for k in range(1, 60):
            s.sendto(input_frame(1000 + k, 1e8, 0, 7, server_nonce), address)  # lifts the wire metres: a physical blow-up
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
        # Every duration-like option bounded: a huge wait never ends, a huge horizon makes every
        # answer non-finite; an infinite force bound switches the bound off.
        (["rig", "--connect-timeout", "1e300"], "connect_timeout = 1e300 is out of range: allowed 0 ..= 3600 s"),
        (["rig", "--answer-timeout", "1e300"], "answer_timeout = 1e300 is out of range"),
        (["rig", "--delay", "1e6"], "delay = 1000000 is out of range: allowed 0 ..= 1 s"),
        (["serve", "paper-linear", "--compensate", "1e300"], "compensate = 1e300 is out of range: allowed 0 ..= 0.1 s"),
        (["serve", "paper-linear", "--safe-ramp", "1e300"], "safe_ramp = 1e300 is out of range"),
        (["serve", "paper-linear", "--max-force", "inf"], "max_contact_force = inf N is out of range"),
        (["serve", "paper-linear", "--watchdog-periods", str(2**64)], "--watchdog-periods"),
        (["serve", "paper-linear", "--peer", "127.0.0.1:0"], "port 0 is no sender's port"),
        (["serve", "paper-linear", "--peer", "0.0.0.0:5000"], "a wildcard address is no single rig"),
        (["serve", "paper-linear", "--peer", "[::1]:5000"], "the other address family"),
    ],
)
def test_bad_hil_options_are_named_errors(args, needle):
    out = cli(*args)
    assert out.returncode == 2, out.stderr
    assert needle in out.stderr and "Traceback" not in out.stderr and "panicked" not in out.stderr
    assert "serving" not in out.stderr, "refused only after starting"


@pytest.mark.parametrize("command", [["serve", "paper-linear", "--duration", "0.1"], ["rig", "--connect-timeout", "0.1"]])
def test_key_files_are_regular_bounded_and_private(tmp_path, command):
    """/dev/zero grew `serve` to the whole memory, a FIFO blocked in open() for ever: both refused
    before anything is read; a key file others can read is a warning."""
    fifo = tmp_path / "key.fifo"
    os.mkfifo(fifo)
    huge = tmp_path / "huge.key"
    huge.write_text("ab" * 10_000)
    for path, needle in [("/dev/zero", "not a regular file"), (fifo, "not a regular file"), (tmp_path, "not a regular file"),
                         (huge, "20000 bytes is too large for a key file: allowed <= 4096 bytes")]:
        out = subprocess.run(["catenary-rt", *command, "--key-file", str(path)], capture_output=True, text=True, timeout=30)
        assert needle in one_line_error(out), (path, out.stderr)
    key = tmp_path / "shared.key"
    key.write_text(os.urandom(32).hex())
    key.chmod(0o644)
    out = cli(*command, "--key-file", str(key))
    assert "readable or writable by others than its owner (mode 644): chmod 600 it" in out.stderr, out.stderr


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


# --- Sweeps: bounded plans, one study per store, a scheduler that is not Dask ----------------------


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--vary", "load.speed=40:80:100000000"], "COUNT 1 ..= 20000"),
        (["--vary", "load.speed=40:80", "--samples", "100000000"], "--samples 100000000 is out of range"),
        (["--vary", "load.speed=40:80:400", "--vary", "load.force=1:2:400"], "the grid has 160000 points: allowed <= 20000"),
        (["--vary", "load.speed=40,50", "--vary", "load.speed=60"], "the key is varied twice"),
        (["--vary", "load.speed=40,50", "--workers", "100000"], "--workers 100000 is out of range"),
        (["--vary", "load.speed=nan:80:3"], "START and STOP finite"),
    ],
)
def test_sweep_plans_are_bounded_and_keys_never_dropped(tmp_path, args, needle):
    out = cli("sweep", "paper-linear", *args, "-o", str(tmp_path / "study.zarr"), timeout=60)
    assert needle in one_line_error(out)
    assert not (tmp_path / "study.zarr").exists()


def test_sweep_output_paths_are_checked_before_the_cluster(tmp_path):
    (tmp_path / "file").write_text("keep")
    (tmp_path / "dangling.zarr").symlink_to(tmp_path / "nowhere")
    readonly = tmp_path / "readonly"
    readonly.mkdir()
    readonly.chmod(0o555)
    cases = [
        (tmp_path / "dangling.zarr", "is a symbolic link"),
        (tmp_path / "file", "is not a folder"),
        (tmp_path / "file" / "study.zarr", "cannot be examined"),
        ("/proc/study.zarr", "is not writable"),
    ]
    if os.geteuid() != 0:  # root writes into a read-only folder
        cases.append((readonly / "study.zarr", "is not writable"))
    for path, needle in cases:
        out = cli("sweep", "paper-linear", "--vary", "load.speed=40,50", "-o", str(path), timeout=60)
        assert needle in one_line_error(out), path
    assert (tmp_path / "file").read_text() == "keep"


def test_two_sweeps_on_one_store_are_locked_out_of_each_other(tmp_path):
    from catenary_rt.sweep.store import StoreBusyError, store_lock

    store = tmp_path / "study.zarr"
    held = store_lock(store)  # as a running study holds it
    try:
        out = cli("sweep", "paper-linear", "--vary", "load.speed=40,50", "-o", str(store), timeout=60)
        assert f"pid {os.getpid()}" in one_line_error(out) and "another study is writing this store" in out.stderr
        with pytest.raises(StoreBusyError):
            store_lock(store)
    finally:
        held.close()
    store_lock(store).close()  # free again once the first study ends


@pytest.mark.parametrize("reply", [b"", b"\xff" * 64], ids=["silent listener", "garbage length"])
def test_a_scheduler_that_is_not_dask_is_a_named_error_within_its_timeout(tmp_path, reply):
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen()
    held = []

    def serve():
        with contextlib.suppress(OSError):
            while True:
                connection, _ = listener.accept()
                held.append(connection)  # kept open: a silent peer
                connection.send(reply)

    threading.Thread(target=serve, daemon=True).start()
    address = "tcp://127.0.0.1:%d" % listener.getsockname()[1]
    out = cli("sweep", "paper-linear", "--vary", "load.speed=40,50", "-o", str(tmp_path / "s.zarr"), "--scheduler",
              address, timeout=60)
    err = one_line_error(out)
    assert f"cannot reach the Dask scheduler at {address} within 5 s" in err
    listener.close()


# --- Named errors, second pass ---------------------------------------------------------------------


@pytest.mark.parametrize("command", [["simulate", "paper-linear", *LONG], ["elasticity", "en50318-2002"]])
def test_an_unsupported_plot_suffix_is_refused_before_the_run(tmp_path, command):
    out = cli(*command, "--plot", str(tmp_path / "figure.xyz"), timeout=60)
    err = one_line_error(out)
    assert "the suffix '.xyz' is not a figure format: allowed" in err and ".png" in err
    assert "started" not in err and not (tmp_path / "figure.xyz").exists()


def test_deeply_nested_toml_is_a_named_error(tmp_path):
    deep = tmp_path / "deep.toml"
    deep.write_text("x = " + "[" * 100_000 + "]" * 100_000 + "\n")
    err = one_line_error(cli("simulate", str(deep), timeout=60))
    assert "RecursionError" not in err and "TOML parse error at line 1, column" in err and "recursion" in err
    assert len(err) < 1000, "the 200 000-character line is not quoted whole"
    with pytest.raises(crt.ScenarioError):
        crt.Scenario.load(deep)
    out = cli("sweep", "paper-linear", "--vary", "load.speed=" + "[" * 50_000, "-o", str(tmp_path / "s.zarr"), timeout=60)
    assert "RecursionError" not in one_line_error(out)


def test_scenario_load_of_a_binary_file_or_a_directory_is_a_named_error(tmp_path):
    binary = tmp_path / "model.toml"
    binary.write_bytes(bytes(range(256)) * 8)
    with pytest.raises(crt.ScenarioError, match="not UTF-8 text"):
        crt.Scenario.load(binary)
    with pytest.raises(crt.ScenarioError, match="is a directory"):
        crt.Scenario.load(tmp_path)


def test_result_load_refuses_damaged_or_inconsistent_files(tmp_path):
    import h5py

    result = crt.simulate(crt.Scenario.builtin("paper-linear").with_overrides({"integrator.duration": 0.05}))
    good = result.save(tmp_path / "good.h5")
    truncated = tmp_path / "truncated.h5"
    truncated.write_bytes(good.read_bytes()[: good.stat().st_size // 2])
    with pytest.raises(crt.ResultFormatError, match="truncated.h5"):
        crt.Result.load(truncated)
    corrupted = tmp_path / "corrupted.h5"
    data = bytearray(good.read_bytes())
    data[len(data) // 3 : len(data) // 3 + 4096] = os.urandom(4096)
    corrupted.write_bytes(bytes(data))
    try:
        crt.Result.load(corrupted)  # the damage may miss every part read: then it loads whole
    except crt.ResultFormatError:
        pass

    def altered(name, change):
        path = tmp_path / f"{name}.h5"
        path.write_bytes(good.read_bytes())
        with h5py.File(path, "a") as f:
            change(f)
        return path

    def replace(f, where, values):
        attrs = dict(f[where].attrs)
        del f[where]
        f[where] = values
        f[where].attrs.update(attrs)

    signal = next(n for n in result.signals)
    time = result.time.copy()
    cases = {
        "short_signal": (lambda f: replace(f, f"signals/{signal}", result.signals[signal][:-3]), f"the signal {signal!r} has"),
        "nan_time": (lambda f: f["signals/time"].__setitem__(3, np.nan), "non-finite value at sample 3"),
        "backwards_time": (lambda f: f["signals/time"].__setitem__(5, time[2]), "not increasing at sample"),
        "unknown_status": (lambda f: f.attrs.__setitem__("status", "fine"), "the status 'fine'"),
        "text_time": (lambda f: replace(f, "signals/time", np.array([b"a"] * time.size)), "not a 1-D series of numbers"),
    }
    for name, (change, needle) in cases.items():
        with pytest.raises(crt.ResultFormatError, match=re.escape(needle)):
            crt.Result.load(altered(name, change))


@pytest.mark.parametrize(("key", "needle"), [("load.speed=50", "from --speed"), ("integrator.duration=3", "evaluation window")])
def test_validate_refuses_a_value_it_would_overwrite(key, needle):
    err = one_line_error(cli("validate", "en50318", "--set", key, timeout=60))
    assert f"validate en50318 sets {key.split('=')[0]} itself" in err and needle in err


def test_a_killed_servers_record_is_never_overwritten_and_can_be_recovered(tmp_path):
    log = tmp_path / "session.h5"
    server = subprocess.Popen(["catenary-rt", "serve", "paper-linear", "--bind", "127.0.0.1:0", "--log", str(log),
                               "--duration", "600"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    match = re.search(r"on (\S+):(\d+)", server.stderr.readline())
    record_line = server.stderr.readline()
    record = tmp_path / ".session.h5.periods.csv"
    assert str(record) in record_line and "recover-log" in record_line
    address = (match.group(1), int(match.group(2)))
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        nonce = handshake(s, address, rig_nonce=5)
        for k in range(1, 400):
            s.sendto(input_frame(1000 + k, 100.0, 0, 5, nonce), address)
            threading.Event().wait(0.001)
    deadline = 500
    while record.stat().st_size < 2000 and deadline:  # the log thread's buffer reaches the file
        threading.Event().wait(0.01)
        deadline -= 1
    server.kill()  # SIGKILL: no HDF5 log, only the streamed lines
    server.communicate(timeout=60)
    assert record.exists() and not log.exists()
    kept = record.read_bytes()
    for extra in ([], ["--force"]):
        out = cli("serve", "paper-linear", "--log", str(log), "--duration", "0.1", *extra, timeout=60)
        assert "an earlier session that did not end" in one_line_error(out) and "recover-log" in out.stderr
        assert record.read_bytes() == kept
    out = cli("recover-log", str(record), "--rate", "1000", "-o", str(log), timeout=60)
    assert out.returncode == 0, out.stderr
    recovered = crt.load_record(log)
    rows = kept.count(b"\n") - 1  # complete lines less the header (a cut last line is dropped)
    assert recovered.kind == "server_log" and recovered.period.size == rows > 0
    assert np.allclose(recovered.time, recovered.period / 1000.0)


# --- Physically absurd inputs: a check or a warning that names the key and the physics -----------


@pytest.mark.parametrize(
    ("overrides", "needle"),
    [
        # The element, not the interior it spoils, is named.
        (["mesh.target_element_length=100"], "mesh.target_element_length = 100 is out of range: allowed <= the smallest dropper spacing"),
        # No layer at all: the layer's length is named, with the parts that describe one.
        (["moving_frame.sponge_length=0"], "moving_frame.sponge_length: = 0 m leaves no absorbing layer"),
        # A dropper as long as the system height hangs the contact wire below its supports.
        (["catenary.droppers.unstretched_lengths=[1.845, 0.625, 0.515, 0.515, 0.625, 0.845]"],
         "catenary.droppers.unstretched_lengths[0] = 1.845 is out of range"),
        # 37 m a step at 60 m/s: no resolution of the contact force's 20 Hz band at all.
        (["integrator.time_step=0.625"], "integrator.time_step = 0.625 is out of range: allowed 1e-7 ..= 0.01 s (five steps"),
        # Within that bound, droppers 0.5 m apart at 100 m/s still pass between two steps.
        (["catenary.droppers.positions=[5.0, 5.5, 25.0, 35.0, 45.0, 55.0]", "load.speed=100", "integrator.time_step=0.01"],
         "a step moves 1.000 m, more than the smallest dropper spacing 0.5 m"),
        # A bending stiffness that makes the static stiffness singular, a wire with no mass.
        (["catenary.carrier_wire.bending_stiffness=1e30"], "catenary.carrier_wire.bending_stiffness = 1e30 is out of range"),
        (["catenary.contact_wire.mass_per_length=1e-300"], "catenary.contact_wire.mass_per_length = 1e-300 is out of range"),
    ],
)
def test_physically_absurd_inputs_are_refused_naming_the_key(overrides, needle):
    args = [a for o in overrides for a in ("--set", o)]
    err = one_line_error(cli("simulate", "paper-linear", *args, "--set", "integrator.duration=1", timeout=60))
    assert needle in err and "started" not in err


def test_absurd_damping_and_coarse_steps_are_warned_about():
    out = cli("simulate", "paper-linear", "--set", "catenary.contact_wire.damping=1e12", "--set", "integrator.duration=0.05",
              "--quiet", timeout=60)
    assert "catenary.contact_wire.damping = 1000000000000 kg/(s m) damps the span's fundamental mode" in out.stderr
    out = cli("simulate", "paper-linear", "--set", "integrator.time_step=0.01", "--set", "integrator.duration=0.05", "--quiet",
              timeout=60)  # 0.6 m a step: two elements
    assert "the pantograph moves 0.600 m a step" in out.stderr and "mesh.target_element_length = 0.3 m" in out.stderr
