"""Examples are tests: each examples/exNN_*.py runs (quick mode) and reproduces its golden number.

Golden numbers were measured with the full runs documented in docs/; the tolerances cover the
quick modes' shorter runs and nothing more (a change in the physics moves them far more)."""

import importlib.util
import re
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
sys.path.insert(0, str(EXAMPLES))  # the examples' shared helper, as when they run as scripts

import _generated  # noqa: E402


def load(name: str):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# Figures go to the test's own folder: the tracked ones in docs/figures are the full runs'.


def test_ex03_moving_vs_resting(tmp_path):
    ex03 = load("ex03_moving_vs_resting")
    figures = ex03.main(quick=True, figure_dir=tmp_path)
    # The targets (docs/moving-frame.md): within 5 % (linear) and 10 % (slack) of the reference;
    # measured 0.64 % and 0.85 % with the presets' one-span domain and its long layers (three spans
    # with Table I's 24 m layers: 0.82 % and 0.97 %).
    assert figures["linear_default"] == pytest.approx(0.0064, abs=0.0005)
    assert figures["nonlinear_default"] == pytest.approx(0.0085, abs=0.0005)
    # The quick run's rows (the preset's) are the page's (0.02 %: the last printed digit; switch
    # counts 2 %).
    page = _generated.published(_generated.DOCS / "moving-frame.md", *ex03.BLOCK)
    published = "\n".join(line for line in page.splitlines() if line.startswith("| ") and ex03.DEFAULT in line)
    fresh = "\n".join(line for line in figures["table"].splitlines() if ex03.DEFAULT in line)
    assert len(fresh.splitlines()) == 2
    assert_same_table(fresh, published, lambda cell, value: 0.02 if "%" in cell else max(1.0, 0.02 * value))


def test_ex05_sponge_reflection_matches_the_page(tmp_path):
    ex05 = load("ex05_sponge_reflection")
    summary = ex05.main(figure_dir=tmp_path)
    default = summary["L=24 m, beta_max=40, n=1.5 + leading beta_max=90, n=3.5, frame"]
    # At most 0.79 % over 2-20 Hz (the bar: 1 %).
    assert default["max_2_20_Hz"] == pytest.approx(0.0079, abs=0.0005)
    assert default["max_2_20_Hz"] < 0.01
    # The page's table is this run's (0.02 %: the last printed digit; 0.05 Hz: one FFT bin).
    page = _generated.published(_generated.DOCS / "moving-frame.md", *ex05.BLOCK)
    assert_same_table(summary["table"], page, lambda cell, value: 0.02 if value < 50 or "%" in cell else 0.05)


def test_ex01_runtime_scaling(tmp_path):
    # Timings are never asserted (benchmarks, not tests): the study runs, covers the paper case and
    # every solver, and writes its figure. The dense variant's equality with production is tested
    # in test_bench.py.
    out = load("ex01_runtime_scaling").main(quick=True, figure_dir=tmp_path)
    assert {c["solver"] for c in out["cases"]} == {"production", "dense", "scipy"}
    assert 1444 in {c["dof"] for c in out["cases"] if c["solver"] == "dense"}
    assert (tmp_path / "runtime_vs_dof.png").exists()


def test_ex02_fe_vs_fd():
    rows = load("ex02_fe_vs_fd").main(plot=False)
    fe20, fe200 = rows["FE 20 elements"], rows["FE 200 elements"]
    fd40, fd400 = rows["FD 40 points (DOF of FE 20)"], rows["FD 400 points (DOF of FE 200)"]
    # Golden numbers (docs/paper-comparison.md); deterministic, so tight: 1 %.
    assert fe20["error"] == pytest.approx(8.56e-3, rel=0.01)
    assert rows["FD 20 points"]["error"] == pytest.approx(7.09e-2, rel=0.01)
    assert fe20["cond_stiffness"] == pytest.approx(313, rel=0.01)  # the paper: "about 320"
    # The claims: at equal DOF, FE is more accurate and its stiffness matrix better conditioned.
    assert fe20["dof"] == fd40["dof"] and fe200["dof"] == fd400["dof"]
    assert fe20["error"] < fd40["error"] / 3 and fe200["error"] < fd400["error"] / 10
    assert fe20["cond_stiffness"] < fd40["cond_stiffness"] and fe200["cond_stiffness"] < fd400["cond_stiffness"]


def _cells(block: str) -> list[list[str]]:
    return [[c.strip() for c in line.strip("|").split("|")] for line in block.splitlines() if line.startswith("| ") and "---" not in line]


NUMBER = re.compile(r"-?\d+(?:\.\d+)?")


def assert_same_table(fresh: str, published: str, tolerance) -> None:
    """Same rows and outcomes; each number within ``tolerance(cell, page_value)`` of the page's, a
    divergence time (the last number of a cell saying "diverged") within 0.25 s: 100 steps, which a
    growing instability moves by when another CPU rounds differently."""
    got_rows, shown_rows = _cells(fresh), _cells(published)
    assert [r[0] for r in got_rows] == [r[0] for r in shown_rows]
    for got, shown in zip(got_rows, shown_rows):
        assert len(got) == len(shown), (got, shown)
        for g, s in zip(got[1:], shown[1:]):
            assert ("diverged" in g) == ("diverged" in s), (got[0], g, s)
            a, b = [float(v) for v in NUMBER.findall(g)], [float(v) for v in NUMBER.findall(s)]
            assert len(a) == len(b), (got[0], g, s)
            for i, (x, y) in enumerate(zip(a, b)):
                allowed = 0.25 if "diverged" in g and i == len(a) - 1 else tolerance(s, y)
                assert abs(x - y) <= allowed, (got[0], g, s)


def test_ex06_moving_frame_stability_matches_the_page():
    ex06 = load("ex06_moving_frame_stability")
    results = ex06.main()
    # 1 mm and 0.02 %: the last printed digit, rounded differently on another CPU.
    assert_same_table(
        ex06.markdown(results), _generated.published(ex06.PAGE, *ex06.BLOCK), lambda cell, _: 0.02 if "%" in cell else 1.0
    )
    # The study's verdicts, independent of the page: the seed paper's scheme diverges with three
    # spans, the default scheme does not and, on the preset's domain, agrees with the reference
    # within 1 %.
    assert results["variants"]["Table I, average acceleration"]["diverged_at_s"] is not None
    assert results["variants"]["the preset's domain, generalized-alpha, rho_inf = 0.7 (the default)"]["diverged_at_s"] is None
    assert results["spectral_radius"]["0.7 the preset's domain"]["rms_difference"] < 0.01


def test_ex04_full_run_matches_the_page(tmp_path):
    ex04 = load("ex04_dropper_slackening")
    rows = ex04.main(figure_dir=tmp_path)
    # Switch counts depend on every step's active set: 2 % (or 1 in the last digit) covers another
    # CPU's rounding; a change of the contact or dropper law moves them by far more.
    page = _generated.published(_generated.DOCS / "moving-frame.md", *ex04.BLOCK)
    assert_same_table(ex04.markdown(rows, 12.0), page, lambda _, value: max(0.01, 0.02 * abs(value)))
    chattering = rows["moving frame, average acceleration"]
    resting = rows["resting frame, average acceleration (reference)"]
    # The moving model is as calm as the resting one, on three spans and on the preset's domain
    # (whose layers' elements are short enough for the droppers in them); average acceleration
    # chatters by > 10x.
    for calm in (rows["moving frame, generalized-alpha 0.7"], rows[ex04.DEFAULT]):
        assert calm["status"] == "complete"
        assert calm["switches_per_s"] < 1.5 * resting["switches_per_s"]
        assert chattering["switches_per_s"] > 10 * calm["switches_per_s"]


def test_ex07_speed_sweep(tmp_path):
    rows = load("ex07_speed_sweep").main(quick=True, figure_dir=tmp_path, store=tmp_path / "study.zarr", workers=2)
    # Golden numbers of the quick study (deterministic: 0.1 %).
    assert rows[(320.0, 130.0)]["sigma_N"] == pytest.approx(44.09, rel=1e-3)
    assert rows[(200.0, 100.0)]["max_N"] == pytest.approx(171.44, rel=1e-3)
    # What the study shows: sigma grows with speed, and a higher uplift raises the maximum.
    for force in (100.0, 130.0):
        assert rows[(200.0, force)]["sigma_N"] < rows[(320.0, force)]["sigma_N"]
    for speed in (200.0, 260.0, 320.0):
        assert rows[(speed, 100.0)]["max_N"] < rows[(speed, 130.0)]["max_N"]
    assert (tmp_path / "speed_sweep.png").exists()


def test_ex08_elasticity_matches_the_page(tmp_path):
    ex08 = load("ex08_elasticity")
    profiles = ex08.main(figure_dir=tmp_path)
    # Static solutions, deterministic: the page's last digit.
    assert_same_table(ex08.markdown(profiles), _generated.published(ex08.PAGE, *ex08.BLOCK),
                      lambda cell, value: 0.1 if "%" in cell else 0.001 if value < 10 else 0.1)
    assert (tmp_path / "elasticity.png").exists()


def test_ex09_line_frames_matches_the_page(tmp_path):
    ex09 = load("ex09_line_frames")
    out = ex09.main(figure_dir=tmp_path)
    rows = out["frames"]
    # Deterministic runs: the page's last digit (0.02 N, 0.2 %), rounded differently on another CPU.
    assert_same_table(ex09.markdown(rows), _generated.published(ex09.PAGE, *ex09.BLOCK),
                      lambda cell, value: 0.2 if "%" in cell else 0.11)
    assert_same_table(ex09.convergence_markdown(out["convergence"]),
                      _generated.published(ex09.PAGE, *ex09.CONVERGENCE_BLOCK), lambda cell, value: 0.11)
    # Stitch wires even the elasticity, and with it the contact force: sigma falls.
    (_, stitched) = rows["Re330-like, 18 m stitch wires (65 m)"]["resting"]
    (_, plain) = rows["Re330-like, no stitch wires"]["resting"]
    assert stitched["standard_deviation_N"] < 0.95 * plain["standard_deviation_N"]
    # The bars for a line in both frames: mean within 2 N, sigma within 5 %.
    for frames in rows.values():
        (_, resting), (_, moving) = frames["resting"], frames["moving"]
        assert abs(moving["mean_contact_force_N"] - resting["mean_contact_force_N"]) < 2.0
        assert abs(moving["standard_deviation_N"] / resting["standard_deviation_N"] - 1.0) < 0.05
    # The irregularity changes sigma by far more than the frames differ: the comparison sees it.
    (_, smooth), (_, rough) = rows["EN 50318:2002 (60 m)"]["resting"], rows["EN 50318:2002, 5 mm irregularity"]["resting"]
    (_, rough_moving) = rows["EN 50318:2002, 5 mm irregularity"]["moving"]
    frames_differ = abs(rough_moving["standard_deviation_N"] - rough["standard_deviation_N"])
    assert abs(rough["standard_deviation_N"] - smooth["standard_deviation_N"]) > 10 * frames_differ
    # Converged: halving the element length and the step moves mean, sigma and maximum by under 1 %.
    for base, refined in out["convergence"].values():
        for key in ("mean_contact_force_N", "standard_deviation_N", "actual_maximum_N"):
            assert abs(refined[key] / base[key] - 1.0) < 0.01, key
    assert (tmp_path / "line_frames.png").exists()


def test_ex10_irregularity_monte_carlo(tmp_path):
    ex10 = load("ex10_irregularity_monte_carlo")
    rows = ex10.main(quick=True, store=tmp_path / "study.zarr", workers=2)
    # Golden numbers of the quick study (4 seeds; deterministic: the seeds fix the profiles).
    assert rows["standard_deviation_N"]["mean"] == pytest.approx(45.9, abs=0.1)
    assert rows["actual_maximum_N"]["max"] == pytest.approx(260.2, abs=0.1)
    # What the study shows: the irregularity raises sigma above the smooth line's in every
    # realisation, and the realisations differ from each other.
    assert rows["standard_deviation_N"]["min"] > rows["standard_deviation_N"]["smooth"]
    assert rows["standard_deviation_N"]["std"] > 1.0


def test_ex11_multiple_pantographs_matches_the_page():
    ex11 = load("ex11_multiple_pantographs")
    # Two of the page's rows (the full table is 14 runs): 300 km/h at 100 m and 200 m.
    table = ex11.rows(speeds=(300,), spacings=(100.0, 200.0))
    fresh = ex11.markdown(table)
    page = _generated.published(ex11.PAGE, *ex11.BLOCK)
    published = "\n".join(line for line in page.splitlines() if line.startswith(("| 300 | 100 |", "| 300 | 200 |")))
    body = "\n".join(line for line in fresh.splitlines() if line.startswith("| 300 |"))
    # Deterministic runs: the page's last digit (0.11 N, 0.02 in the ratio and the percentages).
    assert_same_table(body, published, lambda cell, value: 0.02 if re.fullmatch(r"-?\d+\.\d\d", cell) else 0.11)
    # The literature's finding at these spacings: the trailing pantograph's sigma is far higher.
    for row in table:
        assert row["trailing"]["standard_deviation_N"] > 1.3 * row["leading"]["standard_deviation_N"]


def test_ex12_overlaps_matches_the_page(tmp_path):
    ex12 = load("ex12_overlaps")
    table = ex12.main(figure_dir=tmp_path)
    # Deterministic: the page's last digit (0.11 N, 0.02 % and 0.2 m).
    assert_same_table(ex12.markdown(table), _generated.published(ex12.PAGE, *ex12.BLOCK),
                      lambda cell, value: 0.02 if re.fullmatch(r"-?\d+\.\d\d", cell) else 0.2)
    # The overlaps lose no contact, and in each middle span both wires carry the head a stretch.
    for row in table:
        if row["window"].startswith("overlap"):
            assert row["loss_percent"] == 0.0 and row["raw_min_N"] > 0.0, row
        if "middle span" in row["window"]:
            assert row["both_wires_m"] > 10.0, row
    assert (tmp_path / "overlap_transfer.png").exists()
