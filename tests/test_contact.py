"""Pantograph contact from Python: the statistics against closed forms, loss of contact, the
moving frame against the resting frame, convergence, and `catenary-rt validate en50318`."""

import json
import subprocess

import numpy as np
import pytest

import catenary_rt as crt
from catenary_rt.contact import contact_statistics, lowpass
from catenary_rt.validation import en50318

#: The reference model on a coarse mesh and step (0.5 m, 1 ms): the CI-sized runs.
COARSE = {"mesh.target_element_length": 0.5, "integrator.time_step": 0.001}


def synthetic(force, dt=5e-4, speed=80.0):
    t = np.arange(force.size) * dt
    toml = crt.Scenario.builtin("en50318-2002").text
    return crt.Result("synthetic", "resting", toml, t, {"pantograph_position": speed * t, "contact_force": force})


def test_statistics_of_a_known_signal():
    # 120 N + 30 N at 5 Hz (inside 0-20 Hz) + 10 N at 80 Hz (removed): mean 120 N, sigma 30/sqrt(2) N.
    dt = 5e-4
    t = np.arange(int(6.0 / dt)) * dt
    force = 120.0 + 30.0 * np.sin(2 * np.pi * 5.0 * t) + 10.0 * np.sin(2 * np.pi * 80.0 * t)
    s = contact_statistics(synthetic(force, dt), window=(80.0, 400.0))
    # Tolerances: the 8th-order zero-phase Butterworth passes 5 Hz with gain 1 - 1e-10 and leaves
    # 80 Hz at (20/80)^8 = 1.5e-5 of its amplitude; the window holds whole 5 Hz periods to 0.1 %.
    assert s.mean_contact_force_N == pytest.approx(120.0, abs=0.05)
    assert s.standard_deviation_N == pytest.approx(30.0 / np.sqrt(2.0), rel=2e-3)
    assert s.actual_maximum_N == pytest.approx(150.0, abs=0.05)
    assert s.actual_minimum_N == pytest.approx(90.0, abs=0.05)
    assert s.statistical_maximum_N == pytest.approx(s.mean_contact_force_N + 3 * s.standard_deviation_N)
    assert s.loss_of_contact_percent == 0.0
    # Zero raw force on 5 % of the window's samples: 5 % loss of contact.
    lost = force.copy()
    inside = np.flatnonzero((80.0 * t >= 80.0) & (80.0 * t <= 400.0))
    lost[inside[: inside.size // 20]] = 0.0
    assert contact_statistics(synthetic(lost, dt), window=(80.0, 400.0)).loss_of_contact_percent == pytest.approx(5.0, abs=0.01)


def test_filter_is_zero_phase():
    dt = 1e-3
    t = np.arange(4000) * dt
    pulse = np.exp(-(((t - 2.0) / 0.05) ** 2))
    filtered = lowpass(pulse, dt)
    assert abs(t[np.argmax(filtered)] - 2.0) <= dt  # a causal filter would delay the peak by ~10 ms


def test_window_outside_the_run_is_an_error():
    with pytest.raises(ValueError, match="does not cover"):
        contact_statistics(synthetic(np.full(100, 120.0)), window=(500.0, 600.0))


def test_low_uplift_at_high_speed_reports_loss_of_contact():
    scenario = en50318.scenario(300, **COARSE, **{"pantograph.static_uplift_force": 20.0})
    s = contact_statistics(crt.simulate(scenario), en50318.EVALUATION_WINDOW_M)
    assert 1.0 < s.loss_of_contact_percent < 90.0


def test_moving_frame_agrees_with_resting_frame():
    """Same pantograph, same catenary (clamp and steady-arm masses travelling through the moving
    frame, fixed in the resting one): mean within 2 N, sigma and maximum within 10 % (the issue's
    targets); docs/validation/en50318.md has the figures."""
    resting = contact_statistics(crt.simulate(en50318.scenario(300, **COARSE)), en50318.EVALUATION_WINDOW_M)
    moving_base = crt.Scenario.builtin("en50318-2002-moving")
    moving = contact_statistics(crt.simulate(en50318.scenario(300, moving_base, **COARSE)), en50318.EVALUATION_WINDOW_M)
    assert abs(moving.mean_contact_force_N - resting.mean_contact_force_N) < 2.0
    assert moving.standard_deviation_N == pytest.approx(resting.standard_deviation_N, rel=0.10)
    assert moving.actual_maximum_N == pytest.approx(resting.actual_maximum_N, rel=0.10)
    # Tighter than the targets, to catch regressions long before they matter: 2 % on sigma.
    assert moving.standard_deviation_N == pytest.approx(resting.standard_deviation_N, rel=0.02)


def test_halving_element_and_step_changes_mean_and_sigma_by_less_than_one_percent():
    coarse = contact_statistics(crt.simulate(en50318.scenario(300, **COARSE)), en50318.EVALUATION_WINDOW_M)
    fine = contact_statistics(crt.simulate(en50318.scenario(300)), en50318.EVALUATION_WINDOW_M)
    assert fine.mean_contact_force_N == pytest.approx(coarse.mean_contact_force_N, rel=0.01)
    assert fine.standard_deviation_N == pytest.approx(coarse.standard_deviation_N, rel=0.01)


def test_validate_cli_json(tmp_path):
    out = subprocess.run(
        ["catenary-rt", "validate", "en50318", "--speed", "300", "--json", "--quiet"],
        capture_output=True, text=True, timeout=300,
    )
    report = json.loads(out.stdout)
    assert report["evaluation_window_m"] == [240.0, 360.0] and report["window_note"] is None
    # A row outside its acceptance range makes validate fail (exit 1); the preset fails one at 300 km/h.
    failing = [name for name, row in report["results"]["300"][0].items() if not row["pass"]]
    assert out.returncode == (1 if failing else 0), out.stderr
    assert list(report["results"]) == ["300"] and len(report["results"]["300"]) == 1
    rows = report["results"]["300"][0]
    assert set(rows) == set(en50318.RANGES)
    for name, row in rows.items():
        lo, hi = row["range"]
        assert (lo, hi) == en50318.RANGES[name][300]
        assert row["pass"] == (lo <= row["value"] <= hi)
    # Golden values of the preset (docs/validation/en50318.md); 0.5 % catches any model change.
    assert rows["mean_contact_force_N"]["value"] == pytest.approx(116.94, rel=5e-3)
    assert rows["standard_deviation_N"]["value"] == pytest.approx(37.32, rel=5e-3)


def test_validate_cli_rejects_other_speeds():
    out = subprocess.run(["catenary-rt", "validate", "en50318", "--speed", "200"], capture_output=True, text=True)
    assert out.returncode == 2
    assert "250 and 300" in out.stderr and "Traceback" not in out.stderr


def test_simulate_json_has_contact_statistics():
    out = subprocess.run(
        ["catenary-rt", "simulate", "en50318-2002", "--json", "--quiet",
         "--set", "mesh.target_element_length=0.5", "--set", "integrator.time_step=0.001"],
        capture_output=True, text=True, timeout=300,
    )
    assert out.returncode == 0, out.stderr
    stats = json.loads(out.stdout)["contact_statistics"]
    assert stats["window_m"] == [240.0, 360.0]  # the EN 50318 presets default to the standard's window
    assert 110.0 < stats["mean_contact_force_N"] < 125.0


def test_pantograph_and_force_are_exclusive():
    with pytest.raises(crt.ScenarioError) as err:
        crt.Scenario.builtin("en50318-2002").with_overrides({"load.force": 100.0})
    assert err.value.key == "load.force"
    # The moving frame holds several pantographs now; two need a spacing, and at most eight fit.
    with pytest.raises(crt.ScenarioError) as err:
        crt.Scenario.builtin("en50318-2002-moving").with_overrides({"pantograph.count": 2})
    assert err.value.key == "pantograph.spacing"
    with pytest.raises(crt.ScenarioError) as err:
        crt.Scenario.builtin("en50318-2002-moving").with_overrides({"pantograph.count": 9})
    assert err.value.key == "pantograph.count"


def test_stepwise_simulation_with_a_pantograph():
    sim = crt.Simulation(crt.Scenario.builtin("en50318-2002-moving"))
    assert sim.has_pantograph
    sim.step(steps=200)
    seen = sim.observe()
    assert seen["contact_force"].shape == (1,) and seen["contact_force"][0] == sim.contact_force > 0.0
    with pytest.raises(ValueError, match="cannot be prescribed"):
        sim.step(contact_force=100.0)


# Coarse mesh and step (as the report's --quick): these tests check the window, not the figures.
QUICK = ["--set", "mesh.target_element_length=0.5", "--set", "integrator.time_step=0.001"]


def test_validate_re_derives_the_window_for_another_span_and_reports_each_pantograph():
    out = subprocess.run(
        ["catenary-rt", "validate", "en50318", "--speed", "250", "--json", "--quiet", *QUICK,
         "--set", "catenary.span_length=62", "--set", "pantograph.count=2", "--set", "pantograph.spacing=31",
         "--set", "load.start_position=31"],
        capture_output=True, text=True, timeout=300,
    )
    assert out.returncode in (0, 1), out.stderr
    report = json.loads(out.stdout)
    # The standard's window is the two central spans of ten: masts 4 to 6, now at 62 m spacing.
    assert report["evaluation_window_m"] == [4 * 62.0, 6 * 62.0]
    assert "re-derived" in report["window_note"] and "re-derived" in out.stderr
    leading, trailing = report["results"]["250"]
    assert set(leading) == set(en50318.RANGES) and all("pass" in row for row in leading.values())
    assert set(trailing) == set(en50318.RANGES) and all(set(row) == {"value"} for row in trailing.values())
    # Momentum balance: over whole spans a pantograph in steady contact pushes with its mean uplift,
    # the static 120 N here (no aerodynamic uplift); 4 %: the motion over two spans is not exactly
    # periodic and the 20 Hz filter trims the ends (the preset's leading pantograph: 116.9 N).
    for table in (leading, trailing):
        assert table["mean_contact_force_N"]["value"] == pytest.approx(120.0, rel=0.04)


@pytest.mark.parametrize(
    "overrides, message",
    [
        (["--set", "catenary.spans=9"], "even number of spans"),
        (["--set", "pantograph.count=2", "--set", "pantograph.spacing=200", "--set", "load.start_position=200"], "past the"),
    ],
)
def test_validate_refuses_a_section_without_the_standards_window(overrides, message):
    out = subprocess.run(["catenary-rt", "validate", "en50318", *overrides], capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and message in out.stderr and "Traceback" not in out.stderr
