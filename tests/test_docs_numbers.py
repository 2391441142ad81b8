"""A number in the docs is a claim: the step times and ratios the README and the paper comparison
quote must be those of the generated step-time study (docs/benchmarks/step-time-study.md, written
by `make bench`). Regenerating the study without updating the pages fails here.

Covers the README and docs/paper-comparison.md's real-time row; the other pages' figures are not
yet checked (issue: first use)."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
STUDY = ROOT / "docs" / "benchmarks" / "step-time-study.md"


def study_rows() -> dict[str, dict]:
    """case name -> DOF, median / p99.9 (us) and scipy speed-up, from the generated table."""
    rows = {}
    for line in STUDY.read_text().splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) < 6 or not cells[1].isdigit():
            continue
        median, _p99, p999, _max = (float(v) for v in re.findall(r"[\d.]+", cells[2])[:4])
        rows[cells[0]] = {"dof": int(cells[1]), "median_us": median, "p999_us": p999, "speedup": cells[5]}
    return rows


def test_the_readme_quotes_the_study():
    rows = study_rows()
    readme = (ROOT / "README.md").read_text()
    paper, default = rows["paper-linear"], rows["default-3044"]
    assert paper["dof"] == 1444 and default["dof"] == 3044
    assert f"at {paper['median_us']:.1f} us median per step" in readme
    assert f"{2500 / paper['median_us']:.0f}x inside its 400 Hz budget" in readme
    assert f"(3044 DOF) at {default['median_us']:.1f} us" in readme


def test_the_paper_comparison_quotes_the_study():
    rows = study_rows()
    text = (ROOT / "docs" / "paper-comparison.md").read_text()
    row5 = next(line for line in text.splitlines() if line.startswith("| 5 |"))
    paper = rows["paper-linear"]
    assert f"**{paper['median_us']:.1f} us median per step** (p99.9 {paper['p999_us']:.1f} us)" in row5
    assert f"{2500 / paper['median_us']:.0f}x inside the 400 Hz budget" in row5
    assert f"{paper['speedup']} faster than scipy" in row5
    assert f"{rows['interior-402m']['median_us']:.1f} us median at {rows['interior-402m']['dof']}" in row5
    largest = rows["interior-6000m-h0.25"]
    assert f"{largest['median_us'] / 1000:.2f} ms at {largest['dof']:,}".replace(",", " ") in row5
