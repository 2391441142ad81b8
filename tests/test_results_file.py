"""The results file (docs/results.md): the previous format still loads, and the current one is
self-describing to h5py alone: CF-style units, dimension scales, provenance."""

from pathlib import Path

import h5py
import numpy as np

import catenary_rt as crt

DATA = Path(__file__).with_name("data")


def test_a_file_of_the_previous_format_loads():
    # Written by format version 1 (the layout before this one): en50318-2002-moving, 0.02 s.
    old = crt.Result.load(DATA / "result-format-1.h5")
    assert old.scenario_name == "en50318-2002-moving" and old.complete and old.time.size == 41
    assert old.signal_unit("contact_force") == "N" and old.dropper_force.shape == (41, 54)
    assert old.summary()["signals"]["contact_point_displacement"]["unit"] == "m"


def test_the_current_format_is_read_by_h5py_alone(tmp_path):
    result = crt.simulate(crt.Scenario.builtin("en50318-2002-moving").with_overrides({"integrator.duration": 0.02}))
    # Per-pantograph and per-support signals are (samples, columns), even with one column.
    assert result.contact_force.shape == (41, 1) and result.support_uplift.shape == (41, 1)
    path = result.save(tmp_path / "run.h5")
    with h5py.File(path) as f:
        assert f.attrs["format_version"] == 2 and f.attrs["Conventions"] == "CF-1.10"
        assert f.attrs["software"].startswith("catenary-rt ") and "T" in f.attrs["created"]
        time = f["signals/time"]
        assert time.attrs["units"] == "s" and np.array_equal(time[()], result.time)
        for name, values in result.signals.items():
            d = f["signals"][name]
            assert d.shape == values.shape, name
            assert d.attrs["units"] == crt.signals.SIGNALS[name][0] and d.attrs["long_name"], name
            assert d.dims[0].keys() == ["time"], name
        assert f["signals/dropper_force"].dims[1].keys() == ["dropper"]
        assert f["signals/contact_force"].dims[1].keys() == ["pantograph"]
        assert f["model/static_dropper_force"].attrs["units"] == "N"
    loaded = crt.Result.load(path)
    assert set(loaded.signals) == set(result.signals)
    for name, values in result.signals.items():
        assert np.array_equal(loaded.signals[name], values, equal_nan=True), name
