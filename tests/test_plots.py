"""Plots: contact force first for pantograph scenarios (raw and 20 Hz low-pass), every frame's
slack droppers, and the user's matplotlib backend left as it was."""

import matplotlib

import catenary_rt as crt


def test_pantograph_plots_show_the_contact_force_first(tmp_path):
    backend = matplotlib.get_backend()
    result = crt.simulate(crt.Scenario.builtin("en50318-2002-moving").with_overrides({"integrator.duration": 0.5}))
    fig = result.plot(tmp_path / "run.png")
    assert (tmp_path / "run.png").stat().st_size > 10_000
    axes = fig.get_axes()
    assert axes[0].get_ylabel() == "contact force (N)"
    assert [line.get_label() for line in axes[0].get_lines()] == ["contact force, raw", "contact force, 20 Hz low-pass"]
    assert axes[-1].get_ylabel() == "slack dropper position (m)"  # moving-frame droppers: per-sample positions
    assert matplotlib.get_backend() == backend


def test_prescribed_force_plots_have_no_contact_panel(tmp_path):
    result = crt.simulate(crt.Scenario.builtin("paper-linear").with_overrides({"integrator.duration": 0.2}))
    fig = result.plot(tmp_path / "run.png")
    assert fig.get_axes()[0].get_ylabel() == "contact-point uplift (mm)"
