"""Examples are tests: each examples/exNN_*.py runs (quick mode) and reproduces its golden number.

Golden numbers were measured with the full runs documented in docs/; the tolerances cover the
quick modes' shorter runs and nothing more (a change in the physics moves them far more)."""

import importlib.util
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def load(name: str):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_ex03_moving_vs_resting():
    figures = load("ex03_moving_vs_resting").main(quick=True)
    # docs/moving-frame.md: 0.82 % (linear) and 0.97 % (slack) with the three-span interior.
    assert figures["linear_180m"] == pytest.approx(0.0082, abs=0.0005)
    assert figures["nonlinear_180m"] == pytest.approx(0.0097, abs=0.0005)


def test_ex04_dropper_slackening():
    rows = load("ex04_dropper_slackening").main(quick=True)
    calm = rows["moving frame, generalized-alpha 0.7 (default)"]
    chattering = rows["moving frame, average acceleration"]
    resting = rows["resting frame, average acceleration (reference)"]
    assert calm["status"] == "complete"
    # The moving model is as calm as the resting one; average acceleration chatters by > 10x.
    assert calm["switches_per_s"] < 1.5 * resting["switches_per_s"]
    assert chattering["switches_per_s"] > 10 * calm["switches_per_s"]


def test_ex05_sponge_reflection():
    summary = load("ex05_sponge_reflection").main(quick=True)
    default = summary["L=24 m, beta_max=40, n=1.5 + leading beta_max=90, n=3.5, frame"]
    # docs/moving-frame.md: at most 0.79 % over 2-20 Hz (the bar: 1 %).
    assert default["max_2_20_Hz"] == pytest.approx(0.0079, abs=0.0005)
    assert default["max_2_20_Hz"] < 0.01
