"""The moving-frame (real-time) model against the resting-frame reference, and its stability.

The reference is the foundation solver on a section long enough that no wave reflected at its
ends reaches the load in the window: 20 spans from the 6th mast, 6 s (backwards the fastest wave,
158 m/s, needs 2 * 360 / (158 - 60) = 7.3 s; forwards 2 * 840 / (158 + 60) = 7.7 s). The full
12 s comparison on 34 spans is in docs/moving-frame.md (examples/ex03_moving_vs_resting.py).
"""

import numpy as np
import pytest

import catenary_rt as crt
from catenary_rt.compare import agreement

WINDOW = (2.0, 6.0)
SIGNAL = {"outputs.signals": ["contact_point_displacement"]}
REFERENCE = {"catenary.spans": 20, "load.start_position": 360.0, "integrator.duration": 6.0, **SIGNAL}


def compare(kind: str):
    ref = crt.simulate(crt.Scenario.builtin(f"paper-{kind}-resting").with_overrides(REFERENCE))
    mov = crt.simulate(crt.Scenario.builtin(f"paper-{kind}").with_overrides({"integrator.duration": 6.0, **SIGNAL}))
    assert mov.frame == "moving" and mov.summary()["dof"] == 2724
    return agreement(ref.time, ref.contact_point_displacement, mov.contact_point_displacement, WINDOW), mov


def test_linear_moving_frame_tracks_the_resting_reference_without_delay():
    a, _ = compare("linear")
    # Issue targets: RMS difference <= 5 % of the reference RMS, lag <= 1 step (12 s run: 0.64 %, 0;
    # docs/moving-frame.md).
    assert a.relative_rms_difference <= 0.05, a
    assert abs(a.lag_samples) <= 1, a


def test_nonlinear_moving_frame_tracks_the_resting_reference_without_delay():
    a, mov = compare("nonlinear")
    assert a.relative_rms_difference <= 0.10, a
    assert abs(a.lag_samples) <= 1, a
    assert mov.summary()["active_set"]["dropper_switches"] > 0, "200 N must slacken droppers"


def test_contact_point_history_is_periodic_with_the_span():
    # After the start-up transient, every span passage (60 m at 60 m/s: 1 s, 400 samples) repeats.
    # The transient decays with the wires' small damping: span-to-span differences measured
    # 16 %, 4.6 %, 3.5 %, 1.6 %, 1.0 %, 0.8 %, then 0.33 % from the 7th span on.
    r = crt.simulate(crt.Scenario.builtin("paper-linear").with_overrides({"integrator.duration": 12.0, **SIGNAL}))
    w = r.contact_point_displacement
    spans = [w[400 * k : 400 * (k + 1)] for k in range(7, 12)]
    for a, b in zip(spans, spans[1:]):
        rel = np.sqrt(np.mean((a - b) ** 2)) / np.sqrt(np.mean(a**2))
        assert rel < 0.01, rel


def test_nonlinear_runs_60_s_at_paper_step_and_damping_without_chattering():
    # Table I damping, dt = 2.5 ms (the paper needed 1 ms and raised damping).
    r = crt.simulate(crt.Scenario.builtin("paper-nonlinear").with_overrides({"integrator.duration": 60.0, **SIGNAL}))
    s = r.summary()
    assert r.complete and np.all(np.isfinite(r.contact_point_displacement))
    passages = 6 * 60  # droppers passing the pantograph: 6 per span, 60 spans
    a = s["active_set"]
    # Measured: 35 switches/s and 0.68 reversals per dropper passage (resting frame: 52/s, 1.2); on
    # 1.5 m layer elements the preset's droppers chattered, 11 reversals per passage.
    assert a["dropper_switch_reversals"] / passages < 2.0, a
    assert a["dropper_switches"] / 60.0 < 100.0, a
    assert a["unsettled_steps"] == 0, a


def test_step_wise_api_matches_the_batch_run():
    scenario = crt.Scenario.builtin("paper-nonlinear").with_overrides({"integrator.duration": 1.0, **SIGNAL})
    batch = crt.simulate(scenario)
    sim = crt.Simulation(scenario)
    history = [sim.contact_point().displacement]
    for _ in range(400):
        history.append(sim.step(contact_force=200.0).displacement)
    np.testing.assert_array_equal(np.array(history), batch.contact_point_displacement)
    assert sim.time == pytest.approx(1.0)


def test_step_wise_contact_force_is_an_input():
    sim = crt.Simulation("paper-linear")
    low = sim.step(contact_force=50.0, steps=200).displacement
    sim2 = crt.Simulation("paper-linear")
    high = sim2.step(contact_force=150.0, steps=200).displacement
    # Linear model from rest: the response scales with the force (apart from the first step's 100 N).
    assert high > 2.0 * low > 0
    with pytest.raises(ValueError, match="finite"):
        sim.contact_force = float("nan")


def test_moving_frame_json_reports_the_frame():
    import json
    import subprocess

    out = subprocess.run(
        ["catenary-rt", "simulate", "paper-linear", "--set", "integrator.duration=0.5", "--json"],
        capture_output=True, text=True, timeout=120,
    )
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    assert summary["frame"] == "moving" and summary["dof"] == 2724
    for key in ("steps", "wall_time_s", "step_time_us_median", "signals"):
        assert key in summary


def test_warning_for_a_non_dissipative_scheme_in_the_moving_frame():
    scenario = crt.Scenario.builtin("paper-linear").with_overrides(
        {"integrator.scheme": "average_acceleration", "integrator.spectral_radius": None, "integrator.duration": 0.1}
    )
    with pytest.warns(crt.CatenaryWarning, match="parametrically"):
        crt.simulate(scenario)
