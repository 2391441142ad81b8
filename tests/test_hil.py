"""The HiL loop end to end over loopback: `catenary-rt serve` and `catenary-rt rig` as separate
processes at 1 kHz, against the monolithic simulation of the same pantograph and catenary.
Behaviour and statistics only; latency figures are a benchmark (docs/hil-protocol.md)."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from catenary_rt import Scenario, hil, load_record

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))  # the lab's session runner
import hil_session  # noqa: E402

RATE = 1000.0
DURATION = 10.0
SETTLE = 2.0


@pytest.fixture(scope="module")
def monolithic():
    return hil.monolithic("en50318-2002-moving", RATE, DURATION, SETTLE)


def closed_loop(*rig_args, server_args=()):
    # The server's duration counts from its start: a margin for the rig's start-up, then the rig
    # being done, the session is ended by SIGINT.
    server = ["en50318-2002-moving", "--rate", str(RATE), "--duration", str(DURATION + 30), *server_args]
    rig = ["--rate", str(RATE), "--duration", str(DURATION), "--settle", str(SETTLE), *rig_args]
    return hil_session.closed_loop(server, rig, rig_timeout_s=120)


def test_closed_loop_agrees_with_the_monolithic_simulation(monolithic, tmp_path):
    rig, server = closed_loop("-o", str(tmp_path / "rig.h5"), server_args=("--log", str(tmp_path / "server.h5")))
    got = rig["contact_statistics"]
    print("closed loop", got, "monolithic", monolithic, "frames", server["frames"], "overruns", server["overruns"])
    # The bounds: 2 % on the mean, 10 % on sigma (measured: 0.05 % and 0.4 %).
    assert got["mean_contact_force_N"] == pytest.approx(monolithic["mean_contact_force_N"], rel=0.02)
    assert got["standard_deviation_N"] == pytest.approx(monolithic["standard_deviation_N"], rel=0.10)
    # The monolithic run never loses contact. The closed loop runs without real-time guarantees on
    # a shared machine, where a delayed period now and then makes the force jump (seen: 0.09 % of
    # the samples in one of three runs); 0.5 % is far below any physical loss of contact.
    assert monolithic["loss_of_contact_percent"] == 0.0
    assert got["loss_of_contact_percent"] <= 0.5
    assert server["stopped_by"] == "signal" and server["model_steps"] >= int(RATE * DURATION)
    # Every frame the rig sent (one per period) reached the server and was used, or superseded by a
    # newer one in a period the shared machine delayed (a count that depends on the load, not on
    # the protocol): none lost, none rejected.
    f = server["frames"]
    assert f["used"] + f["superseded"] + f["unread_at_stop"] >= rig["periods"] - 5
    assert f["used"] > 0.5 * RATE * DURATION and f["lost"] == 0
    assert sum(server["frames"]["rejected"].values()) == 0 and server["divergences"] == 0
    # The files hold what the commands reported: the rig's statistics recomputed from its record,
    # one server log row per model step (rows the log thread dropped are counted).
    record = load_record(tmp_path / "rig.h5")
    assert record.kind == "rig_record" and record.units["contact_force"] == "N"
    assert record.statistics["contact_statistics"] == got
    recomputed = hil.force_statistics(record.time, record.contact_force, SETTLE)
    assert recomputed.pop("window_s") == got["window_s"]
    assert recomputed == pytest.approx({k: v for k, v in got.items() if k != "window_s"})
    log = load_record(tmp_path / "server.h5")
    assert log.kind == "server_log" and log.units["wake_latency"] == "s"
    assert log.period.size + server["log_records_dropped"] == server["model_steps"]
    assert log.statistics["model_steps"] == server["model_steps"]
    # The heights the server logged are the ones the rig received, to the bit (the log also holds
    # the periods after the rig stopped, answered under the watchdog).
    assert np.isin(record.commanded_height, log.height).all()


#: Two EN 50318 pantographs 200 m apart: the rig drives the trailing one, the server simulates the leading one.
TWO_PANTOGRAPHS = ("--set", "pantograph.count=2", "--set", "pantograph.spacing=200")


def test_the_rig_drives_the_trailing_pantograph_behind_a_virtual_leading_one():
    reference = hil.monolithic(
        Scenario.builtin("en50318-2002-moving").with_overrides({"pantograph.count": 2, "pantograph.spacing": 200.0}),
        RATE, DURATION, SETTLE, pantograph=1,
    )
    leading = hil.monolithic(
        Scenario.builtin("en50318-2002-moving").with_overrides({"pantograph.count": 2, "pantograph.spacing": 200.0}),
        RATE, DURATION, SETTLE, pantograph=0,
    )
    rig, server = closed_loop(server_args=(*TWO_PANTOGRAPHS, "--rig-pantograph", "trailing"))
    got = rig["contact_statistics"]
    print("closed loop", got, "monolithic trailing", reference, "leading", leading)
    assert server["pantographs"] == 2 and server["rig_pantograph"] == 1
    # The bounds of the single-pantograph loop above: the rig's pantograph is the trailing one of
    # the monolithic pair, not the leading one (whose sigma is far lower at 200 m: tests/pantographs.rs).
    assert got["mean_contact_force_N"] == pytest.approx(reference["mean_contact_force_N"], rel=0.02)
    assert got["standard_deviation_N"] == pytest.approx(reference["standard_deviation_N"], rel=0.10)
    assert abs(got["standard_deviation_N"] / leading["standard_deviation_N"] - 1.0) > 0.2
    assert server["divergences"] == 0 and sum(server["frames"]["rejected"].values()) == 0


def test_delay_compensation_reduces_the_sigma_error(monolithic):
    reference = monolithic["standard_deviation_N"]
    plain, _ = closed_loop("--delay", "0.002")
    compensated, _ = closed_loop("--delay", "0.002", "--compensate")
    error = abs(plain["contact_statistics"]["standard_deviation_N"] / reference - 1.0)
    error_compensated = abs(compensated["contact_statistics"]["standard_deviation_N"] / reference - 1.0)
    print(f"sigma error with 2 ms delay: {100 * error:.2f} % plain, {100 * error_compensated:.2f} % compensated")
    assert compensated["compensated"] is False  # the rig predicts; the server's outputs are plain
    assert error_compensated < error


def test_rig_and_server_reject_bad_options():
    out = subprocess.run(["catenary-rt", "serve", "paper-linear-resting", "--duration", "0.1"], capture_output=True, text=True)
    assert out.returncode == 2 and "moving" in out.stderr and "Traceback" not in out.stderr
    out = subprocess.run(["catenary-rt", "serve", "paper-linear", "--bind", "nonsense"], capture_output=True, text=True)
    assert out.returncode == 2 and "HOST:PORT" in out.stderr
    out = subprocess.run(["catenary-rt", "serve", "en50318-2002-moving", *TWO_PANTOGRAPHS, "--rig-pantograph", "third"],
                         capture_output=True, text=True)
    assert out.returncode == 2 and "--rig-pantograph 'third'" in out.stderr and "0 ..= 1" in out.stderr
    out = subprocess.run(["catenary-rt", "serve", "paper-linear", "--rig-pantograph", "trailing"], capture_output=True, text=True)
    assert out.returncode == 2 and "no [pantograph]" in out.stderr
    out = subprocess.run(["catenary-rt", "rig", "--rate", "0"], capture_output=True, text=True)
    assert out.returncode == 2 and "rate" in out.stderr

