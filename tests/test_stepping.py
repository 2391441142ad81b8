"""Step-wise simulation: what a co-simulated pantograph reads from the wire."""

import numpy as np
import pytest

import catenary_rt as crt


def pre_sag_scenario(start):
    # Table I resting catenary with its dropper lengths designed for a 30 mm parabolic pre-sag.
    return crt.Scenario.builtin("paper-linear-resting").with_overrides(
        {
            "catenary.droppers.unstretched_lengths": None,
            "catenary.droppers.pre_sag": 0.03,
            "load.start_position": start,
            "integrator.duration": 0.05,
        }
    )


def test_contact_point_height_is_the_designed_sag_before_any_motion():
    # At a dropper the pre-sag design puts the static contact wire on the parabola
    # -4 s0 (x/L)(1 - x/L) (docs/theory.md section 1, the pre-sag design); dynamic displacement is zero at t = 0.
    # 1e-9 m: the design is solved exactly, only the banded solve's round-off remains.
    sim = crt.Simulation(pre_sag_scenario(600.0 + 25.0))
    point = sim.contact_point()
    assert point.position == 625.0 and point.displacement == 0.0
    assert point.height == pytest.approx(-4 * 0.03 * (25 / 60) * (1 - 25 / 60), abs=1e-9)


def test_step_returns_height_and_position_consistent_with_observe():
    sim = crt.Simulation(pre_sag_scenario(610.0))
    for _ in range(5):
        point = sim.step(steps=3)
        observed = sim.observe()
        assert point.height == observed["contact_point_height"]
        assert point.displacement == observed["contact_point_displacement"]
        assert point.position == pytest.approx(610.0 + sim.scenario.data["load"]["speed"] * sim.time, abs=1e-9)
        # The upward force lifts the wire: the dynamic part raises the height over the static sag.
        assert point.displacement > 0
    assert np.isfinite(point.height)


@pytest.mark.parametrize("name", ["paper-linear", "paper-linear-resting"])
def test_height_rates_are_the_derivatives_of_the_height_along_the_path(name):
    """contact_point_height_rate and _acceleration (the FMU's contact_point.velocity and
    .acceleration) against central differences of the height itself, on a wire moving only
    through its static sag (no force: the dynamic part stays zero, the height follows the sag's
    shape at 60 m/s). Central differences err by h''' (v dt)^2 / 6 relative to the rate: with the
    sag's 60 m span and 2.5 ms steps (0.15 m of travel), about 1e-3 of the scale; 2 % leaves room
    for the droppers' kinks in the sag."""
    sim = crt.Simulation(crt.Scenario.builtin(name).with_overrides({"load.force": 0.0}))
    rows = []
    for _ in range(400):
        sim.step()
        o = sim.observe()
        rows.append((o["contact_point_height"], o["contact_point_height_rate"], o["contact_point_height_acceleration"]))
    h, rate, accel = (np.array(c) for c in zip(*rows))
    dt = sim.time_step
    # At a dropper the sag has a kink, which the cubic elements spread over the element holding it
    # (curvature spikes near 90 m/s^2 against 2.5 between droppers); central differences across it
    # mean nothing, nor in the elements beside it, whose curvature the kink bends. Away from the
    # droppers (six samples, 0.9 m or three elements, either side of a spike) and the run's ends:
    kink = np.abs(accel) > 5 * np.median(np.abs(accel))
    kink[[0, -1]] = True
    near = np.convolve(kink, np.ones(13), mode="same") > 0
    inner = ~near[1:-1]
    assert inner.sum() > 200, "most of the path is between droppers"
    fd_rate = (h[2:] - h[:-2]) / (2 * dt)
    fd_accel = (rate[2:] - rate[:-2]) / (2 * dt)
    assert np.abs(rate).max() > 1e-3 and np.abs(accel[1:-1][inner]).max() > 1.0, "the sag slopes and curves"
    assert np.abs(fd_rate - rate[1:-1])[inner].max() <= 0.02 * np.abs(rate).max()
    assert np.abs(fd_accel - accel[1:-1])[inner].max() <= 0.02 * np.abs(accel[1:-1][inner]).max()
