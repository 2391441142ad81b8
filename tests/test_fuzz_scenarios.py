"""Mutation fuzzing of the built-in scenarios: every seeded mutant (tests/scenario_mutants.py) is a
named error or a complete (or diverged-and-reported) run: no panic, no abort, no traceback, no
hang, no NaN. The mutants run in a child process so that an abort fails this test naming the
mutant instead of killing the test session."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

WORKER = Path(__file__).with_name("scenario_mutants.py")
COUNT = 1500
NAMED = {"scenario_error", "model_error", "memory_error"}
RUNS = {"complete", "diverged"}


@pytest.fixture(scope="module")
def mutants():
    # Generous bound: the 1500 mutants take a few seconds here; only a hang comes near it.
    out = subprocess.run(
        [sys.executable, str(WORKER), "--seed", "2026", "--count", str(COUNT)],
        capture_output=True, text=True, timeout=600,
    )
    lines = [json.loads(line) for line in out.stdout.splitlines()]
    begun = [line for line in lines if "begin" in line]
    done = [line for line in lines if "outcome" in line]
    assert out.returncode == 0 and len(done) == COUNT, (
        f"the worker died (exit {out.returncode}) at mutant {begun[-1] if begun else None}:\n{out.stderr[-3000:]}"
    )
    return done


def test_every_mutant_is_a_named_error_or_a_run(mutants):
    defects = [m for m in mutants if m["outcome"] not in NAMED | RUNS]
    assert not defects, "\n".join(f"{d['scenario']} [{d['mutation']}]: {d['outcome']}: {d['message']}" for d in defects[:10])
    counts = {kind: sum(m["outcome"] == kind for m in mutants) for kind in NAMED | RUNS}
    print(counts)
    # The mutants reach both the validation and the numerics (else the fuzzer tests nothing).
    assert counts["scenario_error"] > 500 and counts["complete"] > 150, counts


def test_named_errors_say_where(mutants):
    for m in mutants:
        if m["outcome"] == "scenario_error":
            # `key: message`, `key = value is out of range: allowed ...`, or the TOML syntax error.
            assert m["message"] and (":" in m["message"] or " = " in m["message"]), m


def test_mutants_on_the_command_line_give_one_line_errors(mutants, tmp_path):
    """A sample of mutants through the CLI: exit 0 (valid), 1 (diverged) or 2 (bad input) with an
    `error:` message (a TOML syntax error quotes the line under it), never a traceback or a panic."""
    sys.path.insert(0, str(WORKER.parent))
    from scenario_mutants import mutate

    import random

    import catenary_rt as crt

    rng = random.Random(7)
    for k in range(12):
        name = sorted(crt.builtin_scenarios())[k % 6]
        text, how = mutate(crt.Scenario.builtin(name).toml, rng)
        path = tmp_path / f"mutant{k}.toml"
        path.write_text(text, encoding="utf-8")
        out = subprocess.run(
            ["catenary-rt", "simulate", str(path), "--set", "integrator.duration=0.01", "--quiet"],
            capture_output=True, text=True, timeout=300,
        )
        assert out.returncode in (0, 1, 2), (how, out.returncode, out.stderr)
        assert "Traceback" not in out.stderr and "panicked" not in out.stderr, (how, out.stderr)
        if out.returncode:
            assert out.stderr.startswith("error: "), (how, out.stderr)
