"""Python API: scenarios, simulate, results, HDF5 files, errors."""

import numpy as np
import pytest

import catenary_rt as crt


def test_builtin_scenarios_are_listed_with_descriptions():
    listing = crt.builtin_scenarios()
    assert {"paper-linear-resting", "paper-nonlinear-resting"} <= set(listing)
    assert all(listing.values())


def test_simulate_returns_arrays_in_si_units(short_linear):
    result = crt.simulate(short_linear)
    n = int(round(0.5 / 0.0025)) + 1
    assert result.complete and result.time.shape == (n,)
    assert result.contact_point_displacement.shape == (n,)
    assert result.support_uplift.shape == (n, 6)
    assert result.dropper_force.shape == (n, 30)
    np.testing.assert_allclose(result.pantograph_position, 60.0 + 60.0 * result.time)
    # 100 N pushes the contact wire up by centimetres, never down at the contact point.
    assert 0.01 < result.contact_point_displacement.max() < 0.2
    assert result.contact_point_displacement.min() > -1e-3
    s = result.summary()
    assert s["dof"] == result.statistics["dof"] and s["steps"] == n - 1


def test_sample_interval_and_signal_selection(short_linear):
    scenario = short_linear.with_overrides(
        {"outputs.sample_interval": 0.01, "outputs.signals": ["contact_point_displacement"]}
    )
    result = crt.simulate(scenario)
    assert set(result.signals) == {"contact_point_displacement"}
    np.testing.assert_allclose(np.diff(result.time), 0.01)


def test_one_sided_droppers_carry_no_compression(short_nonlinear):
    result = crt.simulate(short_nonlinear.with_overrides({"load.force": 300.0}))
    assert result.dropper_slack.max() == 1.0, "300 N must slacken droppers"
    assert result.dropper_force.min() >= 0.0
    assert np.all(result.dropper_force[result.dropper_slack > 0.5] == 0.0)


def test_save_and_load_round_trip(tmp_path, short_linear):
    import h5py

    result = crt.simulate(short_linear)
    path = result.save(tmp_path / "run.h5")
    with h5py.File(path) as f:
        # Format version 2 (docs/results.md): CF-style units and long_name, time beside the signals.
        assert f["signals/time"].attrs["units"] == "s"
        assert f["signals/contact_point_displacement"].attrs["units"] == "m"
        assert f["signals/dropper_force"].attrs["units"] == "N"
        assert "contact-wire" in f["signals/contact_point_displacement"].attrs["long_name"]
        assert f["model/dropper_unstretched_length"].attrs["units"] == "m"
        assert "[catenary.contact_wire]" in f["scenario_toml"][()].decode()
    back = crt.Result.load(path)
    assert back.status == "complete" and back.scenario_name == "paper-linear-resting"
    np.testing.assert_array_equal(back.contact_point_displacement, result.contact_point_displacement)
    # The stored scenario reproduces the run.
    again = crt.simulate(crt.Scenario.from_toml(back.scenario_toml))
    np.testing.assert_array_equal(again.contact_point_displacement, result.contact_point_displacement)


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("catenary.contact_wire.tensoin", 2e4, "unknown field"),
        ("catenary.contact_wire.tension", -1.0, "> 0 N"),
        ("catenary.carrier_wire.mass_per_length", "heavy", "invalid type"),
        ("integrator.time_step", 0.0, "out of range"),
        ("mesh.target_element_length", 7.5, "smallest dropper spacing"),
    ],
)
def test_bad_input_raises_scenario_error_naming_the_key(key, value, message):
    with pytest.raises(crt.ScenarioError) as info:
        crt.Scenario.builtin("paper-linear-resting").with_overrides({key: value})
    assert info.value.key == key
    assert message in str(info.value)
    assert isinstance(info.value, crt.CatenaryError)


def test_blow_up_raises_with_time_step_and_partial_result(short_linear):
    # Linear-acceleration Newmark is only conditionally stable: dt = 2.5 ms is far above its limit
    # 2 sqrt(3) / omega_max for 0.3 m elements, so the run must blow up and say when.
    scenario = short_linear.with_overrides({"integrator.scheme": "linear_acceleration"})
    with pytest.raises(crt.StepError) as info:
        crt.simulate(scenario)
    err = info.value
    assert err.step > 0 and err.time == pytest.approx(err.step * 0.0025)
    assert "blow-up" in str(err)
    partial = err.result
    assert partial.status == "diverged" and partial.time.size == err.step  # samples 0 .. step-1
    assert np.all(np.isfinite(partial.contact_point_displacement))


def test_unchecked_run_returns_the_partial_result(short_linear):
    scenario = short_linear.with_overrides({"integrator.scheme": "linear_acceleration"})
    result = crt.simulate(scenario, check=False)
    assert result.status == "diverged" and "blow-up" in result.failure


def test_overrides_take_python_values_including_tables():
    base = crt.Scenario.builtin("en50318-2002")
    stages = [{"mass": 6.0, "stiffness": 7000.0, "damping": 0.0}, {"mass": 15.0, "stiffness": 80.0, "damping": 90.0}]
    s = base.with_overrides(
        {
            "name": "a name, with = and \"quotes\" and é",
            "integrator.scheme": "damped",
            "integrator.spectral_radius": None,
            "outputs.signals": ["contact_force"],
            "catenary.steady_arm": {"mass": 0.5, "stiffness": 0.0},
            "pantograph.stages": stages,
            "load.speed": np.float64(70.0),
            "catenary.droppers.positions": np.array([5.0, 15.0, 25.0, 35.0, 45.0, 55.0]),
        }
    )
    assert s.name == "a name, with = and \"quotes\" and é"
    assert s.data["integrator"]["scheme"] == "damped" and "spectral_radius" not in s.data["integrator"]
    assert s.data["outputs"]["signals"] == ["contact_force"]
    assert s.data["catenary"]["steady_arm"] == {
        "mass": 0.5, "stiffness": 0.0, "preload": "none", "damping": 0.0, "arm_mass_per_length": 0.0, "arm_clamp_mass": 0.0
    }
    assert s.data["pantograph"]["stages"] == stages
    assert s.data["load"]["speed"] == 70.0
    assert s.data["catenary"]["droppers"]["positions"] == [5.0, 15.0, 25.0, 35.0, 45.0, 55.0]


def test_a_string_override_is_a_string_not_toml():
    # "2.0" given as a str is text; the schema then says the key wants a number.
    with pytest.raises(crt.ScenarioError) as info:
        crt.Scenario.builtin("paper-linear").with_overrides({"integrator.duration": "2.0"})
    assert info.value.key == "integrator.duration" and "invalid type: string" in str(info.value)
    toml = crt.Scenario.builtin("paper-linear").with_toml_overrides({"integrator.duration": "2.0"})
    assert toml.duration == 2.0


@pytest.mark.parametrize("value, message", [(float("nan"), "out of range"), (object(), "not a scenario value")])
def test_unusable_override_values_name_the_key(value, message):
    with pytest.raises(crt.ScenarioError) as info:
        crt.Scenario.builtin("paper-linear").with_overrides({"catenary.span_length": value})
    assert info.value.key == "catenary.span_length" and message in str(info.value)


def test_every_public_member_has_a_docstring():
    import inspect

    from catenary_rt import hil, records, schema

    missing = []
    for module, names in ((crt, crt.__all__), (hil, ["serve", "rig", "monolithic", "RigResult", "force_statistics"]),
                          (records, ["save_record", "load_record", "Record", "provenance"]),
                          (schema, ["keys", "json_schema", "markdown", "annotate", "Key"])):
        for name in names:
            obj = getattr(module, name)
            if not inspect.getdoc(obj):
                missing.append(f"{module.__name__}.{name}")
            if inspect.isclass(obj) and not issubclass(obj, BaseException):
                for member, value in vars(obj).items():
                    if member.startswith("_") or not (callable(value) or isinstance(value, (property, classmethod, staticmethod))):
                        continue
                    if not inspect.getdoc(getattr(obj, member)):
                        missing.append(f"{name}.{member}")
    assert missing == []
