"""Writes docs/benchmarks/step-time-study.md and step_time_vs_dof.png from a benchmark run.

    python tools/step_time_report.py                 # runs the full study (about 3 minutes)
    python tools/step_time_report.py --from run.json # from a saved `step_time_study.run()` result
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from catenary_rt.bench import runner
from catenary_rt.plots import save_step_time_plot

#: The repository's docs (this script is the lab's, not installed).
DOCS = Path(__file__).resolve().parents[1] / "docs" / "benchmarks"


#: Cases whose mesh is not uniform: the preset's own ends (runner.Case.table_i_ends False).
NOT_UNIFORM = {case.name for case, _ in runner.FULL + runner.QUICK if not case.table_i_ends}


def table(result: dict) -> str:
    prod = {c["name"]: c for c in result["cases"] if c["solver"] == "production"}
    scipy = {c["name"]: c for c in result["cases"] if c["solver"] == "scipy"}
    lines = [
        "| case | DOF | production median / p99 / p99.9 / max (us) | ns per DOF | scipy median (us) | speed-up | dense median (us) | speed-up |",
        "|---|---|---|---|---|---|---|---|",
    ]
    dense = {c["name"]: c for c in result["cases"] if c["solver"] == "dense"}
    for name, p in sorted(prod.items(), key=lambda kv: kv[1]["dof"]):
        s = scipy.get(name)
        d = dense.get(name)
        lines.append(
            f"| {name} | {p['dof']} | {p['median_us']:.1f} / {p['p99_us']:.1f} / {p['p999_us']:.1f} / {p['max_us']:.1f} "
            f"({p['steps']} steps) | {1e3 * p['median_us'] / p['dof']:.1f} | "
            + (f"{s['median_us']:.0f} ({s['steps']} steps) | {s['median_us'] / p['median_us']:.0f}x |" if s else "| |")
            + (f" {d['median_us']:.0f} ({d['steps']} steps) | {d['median_us'] / p['median_us']:.0f}x |" if d else " | |")
        )
    # The scaling claim is over uniform meshes (Table I's ends): the preset's coarser layers make
    # its DOF count less than its domain's length would.
    per_dof = [1e3 * p["median_us"] / p["dof"] for name, p in prod.items() if 1e3 <= p["dof"] <= 1.2e5 and name not in NOT_UNIFORM]
    lines.append("")
    lines.append(f"Time per step per DOF between 1e3 and 1e5 DOF varies by {max(per_dof) / min(per_dof):.2f}x (target <= 1.5x).")
    e = result.get("en50318")
    if e:
        lines += [
            "",
            f"EN 50318:2002 reference model at 300 km/h, resting frame ({e['dof']} DOF, {e['steps']} steps of "
            f"{1e3 * e['dt_s']:g} ms, every step recorded): {e['wall_s']:.2f} s wall for {e['simulated_s']:.2f} s "
            f"simulated, wall / simulated = {e['wall_per_simulated']:.2f} (target < 1), median step {e['median_us']:.0f} us.",
        ]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--from", dest="source", type=Path, help="JSON of a saved study run (production and baseline rows)")
    parser.add_argument("--out", type=Path, default=DOCS, help="folder for the page and the figure (default: docs/benchmarks)")
    args = parser.parse_args()
    if args.source:
        result = json.loads(args.source.read_text())
    else:
        from step_time_study import run

        result = run()
    save_step_time_plot(result, args.out / "step_time_vs_dof.png")
    measured_on = f"{result['machine']}, {result['date']}" if "machine" in result else "a machine the run did not record"
    text = (
        "# Step time vs state dimension\n\n"
        "Regenerate: `python tools/step_time_report.py` (about 3 minutes; `make bench` runs it after the "
        "Criterion benches). Medians on one core of "
        f"{measured_on} (a shared virtual machine: repeated runs differ), production and scipy baseline measured in the same run; the scipy baseline "
        "(`tools/scipy_baseline.py`: scipy.sparse matrices, `splu` every step, same model and "
        "step, equal to the production results to 1e-16 m) is timed over fewer steps. Every case but "
        "`default-2724` (the `paper-linear` preset as shipped: one span with 120 m layers of 0.5 m elements) has "
        "Table I's domain ends (`catenary_rt.TABLE_I_ENDS`) on a uniform mesh; `table-i-1444` is the seed paper's "
        "model and `three-spans-3044` the preset's default before its long layers.\n\n"
        + table(result)
        + "\n\n![step time vs DOF](step_time_vs_dof.png)\n"
    )
    (args.out / "step-time-study.md").write_text(text)
    if not args.source:  # the data behind the page, for --from
        (args.out / "step-time-study.json").write_text(json.dumps(result, indent=1) + "\n")
    print(text)


if __name__ == "__main__":
    main()
