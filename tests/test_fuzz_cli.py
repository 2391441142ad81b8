"""The command line fuzzed (issue: security and reliability, second pass), beside the scenario
fuzzer: every option of every command, read from the app itself so that a new option is fuzzed
too, with boundary, huge, non-finite and wrong-type values, and every output and input path kind
(symbolic link, dangling link, directory, FIFO, read-only folder, missing parent, /proc, below a
regular file). Each case must end within its time limit, under a memory limit, with exit 0, 1 or
2; a failure is exactly one `error:` line, last, and never a traceback or a panic; `--json` output
that exits 0 is one JSON object.

Each command runs from a base invocation that makes an accepted value cheap (a 10 ms simulation,
a 50 ms server, a rig with no server, a sweep whose "scheduler" answers garbage), so the counts
say what each value did, not how long a run takes.
"""

from __future__ import annotations

import collections
import concurrent.futures
import json
import os
import resource
import socket
import subprocess
import threading
import typing
from enum import Enum
from pathlib import Path

import pytest
import typer

from catenary_rt.cli import app

#: Wall time (s) and address space (bytes) one case may take: far above what any case needs
#: (the slowest, a sweep reaching its scheduler, takes 2 s); a hang or a runaway allocation
#: fails the case instead of the suite.
CASE_SECONDS = 120
CASE_ADDRESS_SPACE = 8 << 30

NUMBERS = ["0", "-1", "1e300", "inf", "nan", "abc"]
INTEGERS = ["0", "-1", str(2**64), "1.5", "abc"]
TEXTS = ["", "nonsense", "1e300", "[[[[", "[::1]:0", "x" * 5000]

#: Commands whose options are all flags and whose only run is minutes long: nothing to fuzz.
SKIPPED = {"bench"}


def commands():
    """(command words, click command) for every command, subcommands included."""
    root = typer.main.get_command(app)
    out = []

    def walk(words, group):
        for name, command in group.commands.items():
            if hasattr(command, "commands"):
                walk([*words, name], command)
            else:
                out.append(([*words, name], command))

    walk([], root)
    return out


@pytest.fixture(scope="module")
def world(tmp_path_factory):
    """The path kinds, a valid server record, and a listener that answers Dask with garbage."""
    root = tmp_path_factory.mktemp("fuzz")
    (root / "file").write_text("regular")
    (root / "link").symlink_to(root / "file")
    (root / "dangling").symlink_to(root / "nowhere")
    (root / "folder").mkdir()
    os.mkfifo(root / "fifo")
    readonly = root / "readonly"
    readonly.mkdir()
    readonly.chmod(0o555)
    (root / "binary").write_bytes(bytes(range(256)) * 4)
    (root / "deep.toml").write_text("x = " + "[" * 20000 + "]" * 20000 + "\n")
    record = root / ".session.h5.periods.csv"
    record.write_text("period,wake_latency_ns,compute_ns,status,answered_sequence,contact_force_N,height_m\n"
                      + "".join(f"{k},1000,20000,0,{k},100.0,0.001\n" for k in range(1, 50)))
    paths = {
        "link": root / "link", "dangling link": root / "dangling", "directory": root / "folder",
        "fifo": root / "fifo", "read-only folder": readonly / "out.h5", "missing parent": root / "new" / "deeper" / "out.h5",
        "proc": Path("/proc/catenary-out.h5"), "below a file": root / "file" / "out.h5", "binary": root / "binary",
        "deep toml": root / "deep.toml", "empty": "",
    }
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen(64)

    def garbage():
        while True:
            try:
                connection, _ = listener.accept()
            except OSError:
                return
            try:
                connection.send(b"\xff" * 64)
            except OSError:
                pass
            connection.close()

    threading.Thread(target=garbage, daemon=True).start()
    yield {"root": root, "paths": paths, "record": record, "scheduler": "tcp://127.0.0.1:%d" % listener.getsockname()[1]}
    listener.close()


def bases(world) -> dict[str, list[str]]:
    root = world["root"]
    return {
        "show": ["paper-linear"],
        "simulate": ["paper-linear", "--set", "integrator.duration=0.01", "--quiet"],
        "serve": ["paper-linear", "--bind", "127.0.0.1:0", "--duration", "0.05"],
        "rig": ["--connect", "127.0.0.1:9", "--connect-timeout", "0.05", "--duration", "0.1"],
        "recover-log": [str(world["record"]), "--rate", "1000", "-o", str(root / "recovered.h5"), "--force"],
        "export-fmu": ["paper-linear", "-o", str(root / "model.fmu"), "--force"],
        "sweep": ["paper-linear", "--vary", "load.speed=40,50", "-o", str(root / "study.zarr"), "--scheduler",
                  world["scheduler"], "--quiet"],
        "elasticity": ["en50318-2002", "--spans", "1"],
    }


def values_for(parameter, world) -> list[str]:
    """The fuzz values of one parameter, by its declared type."""
    annotation = parameter.type_descriptor.annotation
    if typing.get_origin(annotation) is list:
        annotation = typing.get_args(annotation)[0]
    if typing.get_origin(annotation) is typing.Union:  # Optional[X]
        annotation = next(a for a in typing.get_args(annotation) if a is not type(None))
    paths = [str(p) for p in world["paths"].values()]
    if annotation is float:
        return NUMBERS
    if annotation is int:
        return INTEGERS
    if isinstance(annotation, type) and issubclass(annotation, Enum):
        return ["nonsense", ""]
    if annotation is Path:
        return paths
    if parameter.param_type_name == "argument":  # a scenario: a name or a file
        return [*TEXTS[:3], *paths]
    return TEXTS


def cases(world):
    out = []
    base = bases(world)
    for words, command in commands():
        name = " ".join(words)
        if name in SKIPPED:
            continue
        start = base.get(name, [])
        for parameter in command.params:
            if getattr(parameter, "is_flag", False) or parameter.name in ("json",):
                continue
            for value in values_for(parameter, world):
                if parameter.param_type_name == "argument":
                    rest = start[1:] if start and not start[0].startswith("-") else start
                    args = [*words, value, *rest]
                else:
                    args = [*words, *start, parameter.opts[0], value]
                out.append((f"{name} {parameter.opts[0]} {value[:40]!r}", args))
        # With --json where the command has it: stdout must stay one JSON object.
        if any(p.name == "json" for p in command.params):
            out.append((f"{name} --json", [*words, *start, "--json"]))
    return out


def limited():
    resource.setrlimit(resource.RLIMIT_AS, (CASE_ADDRESS_SPACE, CASE_ADDRESS_SPACE))


def run_case(label, args, cwd):
    try:
        out = subprocess.run(["catenary-rt", *args], capture_output=True, text=True, timeout=CASE_SECONDS,
                             preexec_fn=limited, cwd=cwd, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return label, "hang", f"no end within {CASE_SECONDS} s"
    problems = []
    if out.returncode not in (0, 1, 2):
        problems.append(f"exit {out.returncode}")
    if "Traceback" in out.stderr or "panicked" in out.stderr:
        problems.append("traceback or panic")
    errors = [line for line in out.stderr.splitlines() if line.startswith("error:")]
    if out.returncode != 0:
        lines = [line for line in out.stderr.splitlines() if line.strip()]
        if len(errors) != 1 or not lines or not lines[-1].startswith("error: "):
            problems.append(f"{len(errors)} error lines, the last line {lines[-1][:80] if lines else None!r}")
    if out.returncode == 0 and "--json" in args:
        try:
            json.loads(out.stdout)
        except ValueError:
            problems.append("--json output is not one JSON object")
    verdict = "; ".join(problems) or f"exit {out.returncode}"
    return label, verdict, out.stderr[-600:]


def test_every_option_of_every_command_ends_in_a_named_outcome(world):
    every = cases(world)
    assert len(every) > 350, len(every)
    counts = collections.Counter()
    failures = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=3) as pool:
        for label, verdict, stderr in pool.map(lambda c: run_case(*c, world["root"]), every):
            counts[verdict] += 1
            if not verdict.startswith("exit "):
                failures.append(f"{label}: {verdict}\n{stderr}")
    # The counts the issue asks for, in the test log (-s or on failure).
    print(f"{len(every)} cases:", dict(sorted(counts.items())))
    assert not failures, f"{len(failures)} of {len(every)} cases:\n" + "\n".join(failures[:30])
    assert counts["exit 2"] > len(every) / 3, counts  # most fuzz values are bad input, refused
