"""Seeded mutants of the built-in scenarios, each parsed, built and stepped in this process; one
JSON line per mutant on stdout. Run by tests/test_fuzz_scenarios.py in a child process, so that
an abort (which no exception handler sees) fails the test with the mutant that caused it.

    python tests/scenario_mutants.py --seed 2026 --count 300

Each mutant ends as one of: "scenario_error", "model_error", "memory_error" (named errors),
"complete" or "diverged" (runs), or "unexpected" (any other exception: a defect), "not_finite"
(a complete run with a NaN or infinite output: a defect).
"""

from __future__ import annotations

import argparse
import json
import random
import re

import numpy as np

import catenary_rt as crt

#: Steps each valid mutant runs (enough to assemble, factor, step, record, detect divergence).
STEPS = 10

VALUE_LINE = re.compile(r"^(\s*[A-Za-z_][\w.\-]*\s*=\s*)(.+)$")
REPLACEMENTS = [
    "0", "-1", "1", "1e300", "-1e300", "nan", "inf", "-inf", "1e-300", "2147483648", "18446744073709551616",
    '"x"', '""', "true", "[]", "[1, 2]", "{ a = 1 }", '"one_sided"', '"clamped"', "1979-05-27", "[[1], [2]]",
    # Nested deeper than any parser's recursion allows (a RecursionError before the fix).
    "[" * 3000 + "]" * 3000,
]
#: Signals padded with NaN by design (the moving frame's dropper slots not in the domain).
PADDED = {"dropper_force", "dropper_slack", "dropper_position", "pantograph_head_displacement"}


def mutate(text: str, rng: random.Random) -> tuple[str, str]:
    """One random mutation of the TOML text, and its description."""
    lines = text.splitlines()
    values = [i for i, line in enumerate(lines) if VALUE_LINE.match(line)]
    kind = rng.choice(["replace", "replace", "replace", "scale", "scale", "scale", "scale", "scale", "delete", "duplicate", "unknown", "truncate", "byte", "swap"])
    if kind in ("replace", "scale") and values:
        i = rng.choice(values)
        head, value = VALUE_LINE.match(lines[i]).groups()
        if kind == "scale":
            numbers = re.findall(r"-?\d+\.?\d*(?:e-?\d+)?", value)
            if numbers:
                factor = rng.choice([10.0, 0.1, 1e6, 1e-6, -1.0, 2.0, 0.5, 1e3])
                target = rng.choice(numbers)
                value = value.replace(target, repr(float(target) * factor), 1)
        else:
            value = rng.choice(REPLACEMENTS)
        lines[i] = head + value
        return "\n".join(lines), f"{kind} line {i}: {lines[i][:80]}"
    if kind == "delete" and values:
        i = rng.choice(values)
        removed = lines.pop(i)
        return "\n".join(lines), f"delete line {i}: {removed[:80]}"
    if kind == "duplicate" and values:
        i = rng.choice(values)
        lines.insert(i, lines[i])
        return "\n".join(lines), f"duplicate line {i}"
    if kind == "unknown":
        i = rng.randrange(len(lines) + 1)
        lines.insert(i, f"unknown_key_{rng.randrange(100)} = 1")
        return "\n".join(lines), f"unknown key at line {i}"
    if kind == "truncate":
        cut = rng.randrange(len(text))
        return text[:cut], f"truncate at {cut}"
    if kind == "swap" and len(lines) > 2:
        i, j = rng.sample(range(len(lines)), 2)
        lines[i], lines[j] = lines[j], lines[i]
        return "\n".join(lines), f"swap lines {i} and {j}"
    at = rng.randrange(len(text))
    char = rng.choice(["\x00", "=", "[", "]", '"', "\\", "\u00e9", "#", "\n", "9", "-", "."])
    return text[:at] + char + text[at + 1 :], f"character {char!r} at {at}"


def outcome(text: str) -> tuple[str, str]:
    try:
        scenario = crt.Scenario.from_toml(text)
        if scenario.duration > STEPS * scenario.time_step:
            scenario = scenario.with_overrides({"integrator.duration": STEPS * scenario.time_step})
        result = crt.simulate(scenario, check=False)
    except crt.ScenarioError as err:
        return "scenario_error", str(err)
    except crt.InsufficientMemoryError as err:
        return "memory_error", str(err)
    except crt.ModelError as err:
        return "model_error", str(err)
    except BaseException as err:  # a panic surfaces as BaseException: a defect, reported
        return "unexpected", f"{type(err).__name__}: {err}"
    if result.status == "diverged":
        return "diverged", result.failure or ""
    finite = np.isfinite(result.time).all() and all(
        np.isfinite(np.asarray(v, dtype=float)).all() for name, v in result.signals.items() if name not in PADDED
    )
    if result.status != "complete" or not finite:
        return "not_finite", f"status {result.status}"
    return "complete", f"{result.time.size} samples"


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--count", type=int, default=300)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    names = sorted(crt.builtin_scenarios())
    texts = {name: crt.Scenario.builtin(name).toml for name in names}
    for k in range(args.count):
        name = names[k % len(names)]
        text, how = texts[name], ""
        for _ in range(rng.choice([1, 1, 2, 3])):
            text, step = mutate(text, rng)
            how += ("; " if how else "") + step
        print(json.dumps({"begin": k, "scenario": name, "mutation": how}), flush=True)
        kind, message = outcome(text)
        line = {"mutant": k, "scenario": name, "mutation": how, "outcome": kind, "message": message[:300]}
        if kind in ("unexpected", "not_finite"):
            line["text"] = text  # the defect's reproducer
        print(json.dumps(line), flush=True)


if __name__ == "__main__":
    main()
