"""`serve` and `rig`: the HiL server and the virtual test rig."""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import Annotated, Optional

import typer

from ..scenario import pantograph_distances
from .common import EXIT_BAD_INPUT, EXIT_DIVERGED, ForceOption, SetOption, _exit_codes, _fail, _output, _print_json, _scenario, app


class ForeignDrop(str, Enum):
    """How the server drops datagrams of other sources once the session has its peer."""

    kernel = "kernel"
    read = "read"


RealtimeOption = Annotated[
    bool, typer.Option("--realtime", metavar="", help="Ask for SCHED_FIFO (priority 80) and locked memory; a warning, not a failure, where refused.")
]
CpuOption = Annotated[Optional[int], typer.Option("--cpu", min=0, max=2**31 - 1, help="Pin the loop thread to this CPU (one this machine has).")]
KeyFileOption = Annotated[
    Optional[Path],
    typer.Option("--key-file", help="Authenticate every frame (HMAC-SHA256) with the hexadecimal key in this file; both ends need it."),
]


def _print_rig_or_server(kind: str, stats: dict) -> None:
    typer.echo(f"{kind}: {stats['periods']} periods at {stats['rate_hz']:g} Hz, {stats['overruns']} overruns, stopped by {stats['stopped_by']}")
    w = stats["wake_latency"]
    typer.echo(f"  wake latency     p50 {w['p50_us']:.0f} us, p99 {w['p99_us']:.0f} us, max {w['max_us']:.0f} us")


def _print_warnings(stats: dict) -> None:
    for warning in stats.get("warnings", []):
        typer.echo(f"warning: {warning}", err=True)


def _with_rig_pantograph(chosen, which: str):
    """The scenario with ``pantograph.external`` set to the rig's pantograph (exit 2 if unknown)."""
    pantograph = chosen.data.get("pantograph")
    if pantograph is None:
        _fail("--rig-pantograph: the scenario has no [pantograph]; the rig's pantograph is its only one", EXIT_BAD_INPUT)
    count = len(pantograph_distances(chosen.data))
    index = {"leading": 0, "trailing": count - 1}.get(which)
    if index is None:
        try:
            index = int(which)
        except ValueError:
            index = -1
    if not 0 <= index < count:
        _fail(f"--rig-pantograph {which!r}: 'leading', 'trailing' or an index 0 ..= {count - 1} of the "
              f"scenario's {count} pantographs", EXIT_BAD_INPUT)
    return chosen.with_overrides({"pantograph.external": index})


@app.command()
def serve(
    scenario: Annotated[str, typer.Argument(help="Moving-frame scenario (file or built-in); a single \\[pantograph] in it is the rig's and is removed; of several, the server simulates all but the rig's (--rig-pantograph).")],
    bind: Annotated[str, typer.Option("--bind", help="Address to listen on, HOST:PORT (loopback by default).")] = "127.0.0.1:50000",
    rate: Annotated[float, typer.Option("--rate", help="Loop rate (Hz); the model's time step is one period.")] = 1000.0,
    duration: Annotated[Optional[float], typer.Option("--duration", help="Stop this long (s) after the start, whatever happens; default: until SIGINT/SIGTERM.")] = None,
    as_json: Annotated[bool, typer.Option("--json", metavar="", help="Print the statistics as one JSON object on stdout.")] = False,
    peer: Annotated[Optional[str], typer.Option("--peer", help="Accept frames only from this HOST:PORT (default: the first rig to complete the handshake).")] = None,
    max_force: Annotated[Optional[float], typer.Option("--max-force", help="Reject input forces above this (N); default 10x the scenario's static contact force, at least 1000 N.")] = None,
    key_file: KeyFileOption = None,
    watchdog_periods: Annotated[int, typer.Option("--watchdog-periods", min=1, max=2**40, help="Periods without valid input before the safe behaviour.")] = 50,
    safe_ramp: Annotated[float, typer.Option("--safe-ramp", min=0.0, help="Safe behaviour: contact force ramps to zero over this time (s).")] = 0.5,
    compensate: Annotated[float, typer.Option("--compensate", min=0.0, help="Predict the outputs over this loop delay (s).")] = 0.0,
    foreign: Annotated[ForeignDrop, typer.Option("--foreign", help="Once the session has its peer, drop other sources' datagrams in the kernel (kernel: a connected socket, no cost to the loop, not counted) or read and count them (read).")] = ForeignDrop.kernel,
    busy_poll: Annotated[bool, typer.Option("--busy-poll", metavar="", help="Spin to each deadline instead of sleeping (a dedicated core; uses all of it).")] = False,
    realtime: RealtimeOption = False,
    cpu: CpuOption = None,
    log: Annotated[Optional[Path], typer.Option("--log", help="Per-period log as HDF5, written when the session ends (checked before the start).")] = None,
    rig_pantograph: Annotated[Optional[str], typer.Option("--rig-pantograph", help="With several pantographs: which is the rig's, 'leading', 'trailing' or an index (0: leading); the server simulates the others. Default: leading.")] = None,
    force: ForceOption = False,
    set_: SetOption = None,
) -> None:
    """Fixed-rate UDP server: the moving-frame catenary as a test rig's virtual environment."""
    from .. import hil

    chosen = _scenario(scenario, set_)
    if rig_pantograph is not None:
        chosen = _with_rig_pantograph(chosen, rig_pantograph)
    log = _output(log, force, (scenario,), option="--log")

    def ready(address: str) -> None:
        typer.echo(f"serving {chosen.name} on {address} at {rate:g} Hz", err=True)
        if log is not None:
            typer.echo(f"per-period record: {hil.crash_record_path(log)} (the HDF5 log is written from it at the end; "
                       f"if the server is killed: catenary-rt recover-log)", err=True)

    with _exit_codes():
        try:
            stats = hil.serve(
                chosen, bind, rate, duration, watchdog_periods=watchdog_periods, safe_ramp_s=safe_ramp,
                compensate_delay_s=compensate, fifo_priority=80 if realtime else None, lock_memory=realtime,
                cpu=cpu, log_path=str(log) if log else None, peer=peer, max_contact_force_n=max_force,
                key_file=str(key_file) if key_file else None, busy_poll=busy_poll, foreign=foreign.value,
                ready=ready,
            )
        except (ValueError, OSError) as err:
            _fail(str(err), EXIT_BAD_INPUT)
    _print_warnings(stats)
    if as_json:
        _print_json(stats)
    else:
        _print_rig_or_server("server", stats)
        c, f = stats["compute"], stats["frames"]
        typer.echo(f"  compute          p50 {c['p50_us']:.0f} us, p99 {c['p99_us']:.0f} us, max {c['max_us']:.0f} us ({stats['dof']} DOF)")
        typer.echo(f"  model steps      {stats['model_steps']}, missed periods {stats['missed_periods']}, divergences {stats['divergences']}")
        typer.echo(f"  session          peer {stats['peer'] or 'none'}, authenticated {stats['authenticated']}, force bound {stats['max_contact_force_n']:g} N")
        if stats["pantographs"] > 1:
            typer.echo(f"  pantographs      {stats['pantographs']}: the rig's is {stats['rig_pantograph']} (0: leading), the server simulates the others")
        typer.echo(
            f"  frames           received {f['received']}, foreign {f['foreign']}, used {f['used']}, superseded {f['superseded']}, "
            f"late {f['late']}, lost {f['lost']}"
        )
        typer.echo("  rejected         " + ", ".join(f"{k} {v}" for k, v in f["rejected"].items() if v) or "none")
        typer.echo(f"  watchdog         {stats['watchdog_engagements']} engagements, {stats['watchdog_periods']} periods")
        if stats["divergence"]:
            typer.echo(f"  divergence       {stats['divergence']}")
    if stats["log_error"]:
        _fail(f"the log is incomplete: {stats['log_error']}", EXIT_DIVERGED)
    if stats["failure"]:
        _fail(stats["failure"], EXIT_DIVERGED)


@app.command("recover-log")
def recover_log(
    record: Annotated[Path, typer.Argument(help="The per-period record a killed `serve --log LOG` left: .LOG.periods.csv beside LOG.")],
    rate: Annotated[float, typer.Option("--rate", help="The server's --rate (Hz): the record counts periods.")],
    output: Annotated[Path, typer.Option("-o", "--output", help="The HDF5 server log to write.")],
    force: ForceOption = False,
) -> None:
    """Turn the per-period record of a server that was killed into its HDF5 log."""
    from .. import hil

    output = _output(output, force, (str(record),))
    try:
        path = hil.recover_log(record, rate, output)
    except (ValueError, OSError) as err:
        _fail(str(err), EXIT_BAD_INPUT)
    typer.echo(f"{path}: server log recovered from {record} (kept; remove it once the log is checked)")


#: Why the rig stopped -> (exit code, message) for the ways that are failures.
_RIG_FAILURES = {
    "no_server": "no answer from the server at {connect} within {timeout:g} s: is `catenary-rt serve` running there, "
    "is this rig its session's peer (the first to complete the handshake, or its --peer), and do the --key-file keys "
    "match?",
    "server_silent": "the server at {connect} stopped answering for {answer_timeout:g} s; the record so far is kept",
}


@app.command()
def rig(
    connect: Annotated[str, typer.Option("--connect", help="Server address, HOST:PORT.")] = "127.0.0.1:50000",
    bind: Annotated[Optional[str], typer.Option("--bind", help="Send from this HOST:PORT (for a server's --peer); default: an ephemeral port.")] = None,
    rate: Annotated[float, typer.Option("--rate", help="Loop rate (Hz).")] = 1000.0,
    duration: Annotated[float, typer.Option("--duration", min=0.0, help="Recorded time after the model's first answer (s).")] = 10.0,
    as_json: Annotated[bool, typer.Option("--json", metavar="", help="Print statistics and contact-force figures as one JSON object.")] = False,
    scenario: Annotated[str, typer.Option("--scenario", help="Scenario whose \\[pantograph] is on the rig.")] = "en50318-2002-moving",
    delay: Annotated[float, typer.Option("--delay", min=0.0, help="Actuator pure delay (s).")] = 0.0,
    lag: Annotated[float, typer.Option("--lag", min=0.0, help="Actuator first-order lag time constant (s).")] = 0.0,
    compensate: Annotated[bool, typer.Option("--compensate", metavar="", help="Predict the wire height over the answer's age plus the actuator delay.")] = False,
    noise: Annotated[float, typer.Option("--noise", min=0.0, help="Force-sensor noise, standard deviation (N).")] = 0.0,
    seed: Annotated[int, typer.Option("--seed", min=0, max=2**64 - 1, help="Sensor-noise seed.")] = 1,
    settle: Annotated[float, typer.Option("--settle", min=0.0, help="Contact-force statistics start after this time (s).")] = 2.0,
    connect_timeout: Annotated[float, typer.Option("--connect-timeout", min=0.0, help="Give up when the server has not answered within this time (s).")] = 10.0,
    answer_timeout: Annotated[float, typer.Option("--answer-timeout", min=0.0, help="Stop when the server stops answering for this long (s).")] = 1.0,
    key_file: KeyFileOption = None,
    output: Annotated[Optional[Path], typer.Option("-o", "--output", help="Write the record as HDF5, one row per period (checked before the start).")] = None,
    force: ForceOption = False,
    realtime: RealtimeOption = False,
    cpu: CpuOption = None,
) -> None:
    """Virtual pantograph test rig: closes the loop with `catenary-rt serve` over UDP."""

    from .. import hil

    chosen = _scenario(scenario, None)
    output = _output(output, force, (scenario,))
    with _exit_codes():
        try:
            result = hil.rig(
                connect, rate, duration, chosen, actuator_delay_s=delay, actuator_lag_s=lag, compensate=compensate,
                sensor_noise_n=noise, seed=seed, fifo_priority=80 if realtime else None, lock_memory=realtime, cpu=cpu,
                key_file=str(key_file) if key_file else None, connect_timeout_s=connect_timeout,
                answer_timeout_s=answer_timeout, bind=bind,
            )
        except (ValueError, OSError) as err:
            _fail(str(err), EXIT_BAD_INPUT)
    summary = dict(result.statistics)
    try:
        summary["contact_statistics"] = result.contact_statistics(settle)
    except ValueError as err:
        summary["contact_statistics"] = {"unavailable": str(err)}
    if output is not None:
        result.save(output, summary)
    _print_warnings(summary)
    if as_json:
        _print_json(summary)
    else:
        _print_rig_or_server("rig", summary)
        r = summary["round_trip"]
        typer.echo(f"  round trip       p50 {r['p50_us']:.0f} us, p99 {r['p99_us']:.0f} us, max {r['max_us']:.0f} us")
        typer.echo(f"  answers          {summary['answers_received']}, periods without one {summary['periods_without_answer']}, "
                   f"with WATCHDOG {summary['answers_with_watchdog']}, rejected {sum(summary['answers_rejected'].values())}")
        cs = summary["contact_statistics"]
        if "unavailable" in cs:
            typer.echo(f"  contact force    {cs['unavailable']}")
        else:
            typer.echo(
                f"  contact force    20 Hz low-pass after {settle:g} s: mean {cs['mean_contact_force_N']:.1f} N, sigma "
                f"{cs['standard_deviation_N']:.1f} N, max {cs['actual_maximum_N']:.1f} N, min {cs['actual_minimum_N']:.1f} N"
            )
    failure = _RIG_FAILURES.get(summary["stopped_by"])
    if failure:
        _fail(failure.format(connect=connect, timeout=connect_timeout, answer_timeout=answer_timeout), EXIT_DIVERGED)
    if summary["failure"]:
        # A session that ran to its end but was not the rig's (docs/hil-protocol.md, "When a session fails").
        _fail(f"the session failed, {summary['failure']}; the record is kept, but its figures are not the rig's",
              EXIT_DIVERGED)


