"""A simulation's state as a value from Python, as MuJoCo users expect: snapshot, restore (also
into a fresh simulation, and after pickling), reset; continuation is bit for bit the uninterrupted
run. The moving frame with the EN 50318 pantograph pressing 300 N (droppers slacken) and the
resting frame with a prescribed force on slack-prone droppers."""

import pickle

import numpy as np
import pytest

import catenary_rt as crt

CASES = {
    "moving-pantograph": ("en50318-2002-moving", {"pantograph.static_uplift_force": 300.0}),
    "resting-force": ("paper-nonlinear-resting", {"catenary.spans": 5, "load.start_position": 60.0, "load.force": 300.0,
                                                   "integrator.duration": 2.0}),
}


def simulation(case):
    name, overrides = CASES[case]
    return crt.Simulation(crt.Scenario.builtin(name).with_overrides(overrides))


def trajectory(sim, steps):
    """Every observed signal after each of `steps` steps."""
    out = []
    for _ in range(steps):
        sim.step()
        out.append(np.concatenate([np.atleast_1d(np.asarray(v, dtype=float)) for v in sim.observe().values()]))
    return np.array(out)


@pytest.mark.parametrize("case", sorted(CASES))
def test_restored_and_unpickled_states_continue_bit_for_bit(case):
    sim = simulation(case)
    trajectory(sim, 300)
    state = sim.snapshot()
    assert (state.step_index, state.frame) == (300, sim.frame)
    assert state.time == pytest.approx(300 * sim.time_step)
    reference = trajectory(sim, 300)
    switches = sim.dropper_switches[0]
    assert switches > 0, "the case must switch droppers"
    unpickled = pickle.loads(pickle.dumps(state))
    assert isinstance(unpickled, crt.State) and unpickled == state
    assert np.array_equal(unpickled.displacement, state.displacement)
    fresh = simulation(case)
    fresh.restore(unpickled)
    np.testing.assert_array_equal(trajectory(fresh, 300), reference)
    sim.restore(state)
    np.testing.assert_array_equal(trajectory(sim, 300), reference)
    assert sim.dropper_switches[0] == switches


def test_reset_replays_from_the_start_with_the_initial_force():
    sim = crt.Simulation("paper-linear")
    start = sim.snapshot()
    first = trajectory(sim, 100)
    sim.contact_force = 250.0
    trajectory(sim, 50)
    sim.reset()
    assert sim.time == 0.0 and sim.snapshot() == start
    assert sim.contact_force == start_force(sim)
    np.testing.assert_array_equal(trajectory(sim, 100), first)


def start_force(sim):
    return float(sim.scenario.data["load"]["force"])


def test_a_state_of_another_model_is_refused_by_name():
    moving = crt.Simulation("paper-linear")
    resting = crt.Simulation("paper-linear-resting")
    with pytest.raises(crt.StateError, match="resting-frame state|Resting-frame state"):
        moving.restore(resting.snapshot())
    finer = crt.Simulation(crt.Scenario.builtin("paper-linear").with_overrides({"mesh.target_element_length": 0.25}))
    with pytest.raises(crt.StateError, match="degrees of freedom"):
        finer.restore(moving.snapshot())
    with pytest.raises(crt.StateError, match="not a catenary-rt state"):
        crt.State(b"garbage")
    with pytest.raises(TypeError):
        moving.restore("not a state")
