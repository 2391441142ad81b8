"""Contact-wire irregularities from Python: profile files (CSV, HDF5) and the generated profile's
spectrum against its density (scipy's Welch estimate, independent of ours)."""

import h5py
import numpy as np
import pytest
from scipy.signal import welch

import catenary_rt as crt
from catenary_rt._native import core

SPECTRUM = {"wavelengths": [50.0, 10.0, 2.0], "densities": [2e-5, 8e-5, 8e-5], "seed": 3, "harmonics": 1024}


def _deviation(scenario: crt.Scenario, x: np.ndarray) -> np.ndarray:
    return core().contact_wire_deviation(scenario.toml, x.tolist())[0]


def test_the_generated_profile_has_the_density_it_was_given():
    scenario = crt.Scenario.builtin("en50318-2002").with_overrides({"catenary.irregularity": {"spectrum": SPECTRUM}})
    dx = 0.1
    x = np.arange(0.0, 40000.0, dx)
    d = _deviation(scenario, x)
    f, density = welch(d, fs=1.0 / dx, nperseg=4096)  # one-sided, m^2 per 1/m
    # The table: linear in spatial frequency between (1/50, 2e-5), (1/10, 8e-5), (1/2, 8e-5).
    expected = np.interp(f, [1 / 50, 1 / 10, 1 / 2], [2e-5, 8e-5, 8e-5], left=0.0, right=0.0)
    # Welch over 97 segments of 410 m: each estimate's scatter ~1/sqrt(97) = 10 %; averaged over
    # the bands below (each ~100 bins) ~1 %. Bound 5 % per band; outside the band, nothing.
    for lo, hi in ((0.03, 0.09), (0.12, 0.3), (0.3, 0.48)):
        band = (f > lo) & (f < hi)
        assert density[band].mean() == pytest.approx(expected[band].mean(), rel=0.05), (lo, hi)
    assert density[f > 0.7].max() < 1e-3 * 8e-5
    # Mean square = the density's integral (2.52e-5 m^2: 5.0 mm RMS), 2 %.
    integral = np.trapezoid([2e-5, 8e-5, 8e-5], [1 / 50, 1 / 10, 1 / 2])
    assert np.mean(d**2) == pytest.approx(integral, rel=0.02)


def _scenario_with_profile(tmp_path, name: str) -> crt.Scenario:
    text = crt.Scenario.builtin("en50318-2002").toml
    path = tmp_path / "line.toml"
    path.write_text(text + f'\n[catenary.irregularity]\nfile = "{name}"\n')
    return crt.Scenario.load(path)


def test_profile_files_are_read_beside_the_scenario(tmp_path):
    x = np.linspace(0.0, 600.0, 6001)
    d = 0.004 * np.sin(2 * np.pi * x / 12.0)
    np.savetxt(tmp_path / "profile.csv", np.column_stack([x, d, x * 0]), delimiter=",",
               header="position,deviation,note", comments="")
    with h5py.File(tmp_path / "profile.h5", "w") as f:
        f["position"], f["deviation"] = x, d
    probe = np.array([100.05, 250.0, 333.3])
    for name in ("profile.csv", "profile.h5"):
        scenario = _scenario_with_profile(tmp_path, name)
        assert "file" not in scenario.data["catenary"]["irregularity"]
        # Linear resampling on the file's own grid, then Catmull-Rom: (k h)^2-small errors.
        assert _deviation(scenario, probe) == pytest.approx(0.004 * np.sin(2 * np.pi * probe / 12.0), abs=1e-6)


def test_bad_profile_files_are_named(tmp_path):
    (tmp_path / "unsorted.csv").write_text("position,deviation\n0,0\n2,0.001\n1,0\n")
    with pytest.raises(crt.ScenarioError, match=r"positions\[2\]"):
        _scenario_with_profile(tmp_path, "unsorted.csv")
    (tmp_path / "hole.csv").write_text("position,deviation\n0,0\n1,\n2,0\n")
    with pytest.raises(crt.ScenarioError, match="point 1 is nan"):
        _scenario_with_profile(tmp_path, "hole.csv")
    (tmp_path / "columns.csv").write_text("x,y\n0,0\n1,0\n")
    with pytest.raises(crt.ScenarioError, match="no column position, deviation"):
        _scenario_with_profile(tmp_path, "columns.csv")
    with pytest.raises(crt.ScenarioError, match="does not exist"):
        _scenario_with_profile(tmp_path, "missing.csv")


# Both frames with an irregularity: tests/test_examples.py (ex09's generated table).
