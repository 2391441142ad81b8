"""The benchmark harness: output shape, and the lab's baselines computing the same model and step
(timings are not tested)."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import catenary_rt as crt

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))  # the lab, not installed
from dense_baseline import DenseBaseline  # noqa: E402
from scipy_baseline import ScipyBaseline  # noqa: E402
import step_time_study  # noqa: E402


@pytest.mark.parametrize("baseline", [ScipyBaseline, DenseBaseline])
def test_baselines_are_the_same_model_and_step(baseline):
    # A baseline that computed something else would make the speed-up meaningless. scipy.sparse
    # with splu every step, and dense matrices with a Woodbury update of a constant inverse: the
    # same arithmetic up to summation order, so the same history to 1e-12 of the 43 mm response
    # (measured 4e-16 m).
    s = crt.Scenario.builtin("paper-linear").with_overrides({"moving_frame.interior_length": 60.0})
    base = baseline(s)
    sim = crt.Simulation(s)
    for _ in range(60):
        base.step()
        sim.step()
        assert abs(base.contact_point_displacement() - sim.contact_point().displacement) < 1e-12


def test_the_study_adds_both_baselines_to_every_case():
    result = step_time_study.run(quick=True)
    solvers = {(c["name"], c["solver"]) for c in result["cases"]}
    for name, (scipy_steps, dense_steps) in step_time_study.BASELINE_STEPS[True].items():
        assert {(name, "production"), (name, "scipy")} <= solvers and ((name, "dense") in solvers) == bool(dense_steps)


def test_bench_json_lists_every_case():
    out = subprocess.run(["catenary-rt", "bench", "--quick", "--json"], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    cases = result["cases"]
    assert {c["solver"] for c in cases} == {"production"}
    assert result["machine"] and result["date"]
    dof = {c["name"]: c["dof"] for c in cases}
    assert dof["table-i-1444"] == 1444 and dof["default-2724"] == 2724
    for c in cases:
        assert set(c) == {"name", "solver", "dof", "dt_s", "steps", "median_us", "p99_us", "p999_us", "max_us"}
        assert 0 < c["median_us"] <= c["p99_us"] <= c["p999_us"] <= c["max_us"]
    assert np.all([c["steps"] >= 1000 for c in cases if c["solver"] == "production"])
    # The EN 50318 300 km/h resting-frame run: its wall time against the simulated time (a figure,
    # not a bound: timings are never asserted).
    e = result["en50318"]
    assert e["name"] == "en50318-2002-300" and e["frame"] == "resting"
    assert e["simulated_s"] == np.float64(e["steps"] * e["dt_s"])
    assert e["wall_s"] > 0 and e["wall_per_simulated"] == e["wall_s"] / e["simulated_s"]
