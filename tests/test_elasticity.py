"""Static elasticity from Python and the command line (the closed-form check against the string
formula is in crates/catenary-core/tests/elasticity.rs)."""

import csv
import json

import numpy as np
import pytest
from test_cli import cli

import catenary_rt as crt


def test_profile_figures_and_the_symmetry_of_a_symmetric_span():
    p = crt.elasticity("paper-linear", spacing=0.5)
    # Default force: the scenario's prescribed load.force (no pantograph).
    assert p.uplift_force == 100.0 and p.positions.size == 121 and p.masts.tolist() == [0.0, 60.0]
    assert p.elasticity == pytest.approx(p.uplift / 100.0, rel=1e-12)
    assert p.maximum == p.elasticity.max() and p.minimum == p.elasticity.min()
    assert p.uniformity == pytest.approx((p.maximum - p.minimum) / (p.maximum + p.minimum))
    # The Table I span is symmetric (droppers and lengths mirror about mid-span) and its droppers
    # are two-sided (linear): e(x) = e(L - x), to the mesh's symmetry (the mesh is symmetric too).
    assert p.elasticity == pytest.approx(p.elasticity[::-1], rel=1e-6)
    # The pantograph's static uplift is the default force where there is one.
    assert crt.elasticity("en50318-2002").uplift_force == 120.0


def test_bad_arguments_are_value_errors_naming_the_argument():
    with pytest.raises(ValueError, match="uplift force"):
        crt.elasticity("paper-linear", force=-1.0)
    with pytest.raises(ValueError, match="spacing"):
        crt.elasticity("paper-linear", spacing=100.0)
    no_force = crt.Scenario.builtin("paper-linear").with_overrides({"load.force": -50.0})
    with pytest.raises(ValueError, match="uplift force"):
        crt.elasticity(no_force)


def test_the_command_prints_writes_and_plots(tmp_path):
    out = cli("elasticity", "en50318-2002", "--spans", "2", "--plot", str(tmp_path / "e.png"),
              "-o", str(tmp_path / "e.csv"), "--json")
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)  # the whole of stdout
    assert summary["spans"] == 2 and summary["uplift_force_N"] == 120.0
    assert len(summary["positions_m"]) == summary["points"] == 241
    assert summary["elasticity_max_mm_per_N"] == pytest.approx(max(summary["elasticity_mm_per_N"]))
    rows = list(csv.DictReader((tmp_path / "e.csv").open()))
    assert len(rows) == 241
    assert float(rows[0]["position_m"]) == 0.0
    assert np.allclose([float(r["elasticity_mm_per_N"]) for r in rows], summary["elasticity_mm_per_N"], rtol=1e-6)
    assert (tmp_path / "e.png").stat().st_size > 10_000
    text = cli("elasticity", "paper-linear", "--uplift", "150")
    assert text.returncode == 0 and "uniformity" in text.stdout and "150 N" in text.stdout


def test_the_command_refuses_bad_input_with_exit_2():
    for args, words in (
        (["--uplift", "0"], "uplift force"),
        (["--spans", "11"], "catenary.spans"),
        (["--spacing", "0"], "spacing"),
    ):
        out = cli("elasticity", "en50318-2002", *args)
        assert out.returncode == 2 and words in out.stderr and "Traceback" not in out.stderr, (args, out.stderr)
