"""Step times of two builds side by side: the same benchmark program (crates/catenary-bench/
examples/frame_median.rs) built from an old and a new commit, run one after the other on one
machine, interleaved (old, new, old, new, ...) so that drift of a shared machine falls on both.
Writes a Markdown table (and JSON) of each case's median step time per build (the median of the
runs' medians) and the ratio new/old. Each run has address-space randomisation off (`setarch -R`,
where it exists): with it on, the heap's placement varies per process and the same binary's
median moved between two modes 30 % apart on the 2-core VM this was written on.

    git worktree add /tmp/old OLD && cp crates/catenary-bench/examples/frame_median.rs /tmp/old/crates/catenary-bench/examples/
    (cd /tmp/old && CARGO_TARGET_DIR=/tmp/old-target cargo build --release --example frame_median -p catenary-bench)
    cargo build --release --example frame_median -p catenary-bench
    python tools/step_time_ab.py --old /tmp/old-target/release/examples/frame_median \\
        --new target/release/examples/frame_median --old-label OLD --new-label NEW --out docs/benchmarks/architecture-step-time.md
"""

from __future__ import annotations

import argparse
import json
import re
import platform
import shutil
import statistics
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "python"))
from catenary_rt.bench.machine import machine  # noqa: E402

# (label, built-in, steps, overrides): the paper case, the default, ~1e5 DOF, and the paths the
# step loop serves (slack droppers, a pantograph, the resting frame).
CASES = [
    ("moving, paper case", "paper-linear", 20000, ["moving_frame.interior_length=60.0"]),
    ("moving, default", "paper-linear", 20000, []),
    (
        "moving, ~1e5 DOF",
        "paper-linear",
        1500,
        ["moving_frame.interior_length=6000.0", "mesh.target_element_length=0.25", "integrator.duration=1000.0"],
    ),
    ("moving, slack droppers (200 N)", "paper-nonlinear", 20000, []),
    ("moving, EN 50318 pantograph", "en50318-2002-moving", 20000, ["integrator.duration=100.0"]),
    ("resting, paper section", "paper-linear-resting", 2000, []),
    (
        "resting, EN 50318, 2 pantographs",
        "en50318-2002",
        2000,
        ["pantograph.count=2", "pantograph.spacing=40.0", "load.start_position=120.0", "integrator.duration=3.0"],
    ),
]


FIXED_LAYOUT = ["setarch", platform.machine(), "-R"] if shutil.which("setarch") else []


def run(binary: str, name: str, steps: int, overrides: list[str]) -> dict:
    command = [*FIXED_LAYOUT, binary, name, str(steps), *overrides]
    out = subprocess.run(command, check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def instructions_per_step(binary: str, name: str, steps: int, overrides: list[str]) -> float:
    """Instructions one step executes (callgrind, deterministic): runs of `steps` and `2 steps`
    (each after a tenth as warm-up) differ by 1.1 steps' worth, set-up cancelling."""
    counts = []
    for n in (steps, 2 * steps):
        out = subprocess.run(
            ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", binary, name, str(n), *overrides],
            check=True, capture_output=True, text=True,
        )
        counts.append(int(re.search(r"Collected : (\d+)", out.stderr).group(1)))
    return (counts[1] - counts[0]) / (steps + steps // 10)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--old", required=True, help="frame_median built from the old commit")
    ap.add_argument("--new", required=True, help="frame_median built from the new commit")
    ap.add_argument("--old-label", default="old")
    ap.add_argument("--new-label", default="new")
    ap.add_argument("--repeats", type=int, default=9, help="interleaved pairs per case")
    ap.add_argument("--instructions", action="store_true",
                    help="also count each build's instructions per step under callgrind (deterministic)")
    ap.add_argument("--out", type=Path, required=True, help="Markdown table to write (and .json beside it)")
    a = ap.parse_args()
    rows = []
    for label, name, steps, overrides in CASES:
        medians = {"old": [], "new": []}
        dof = None
        for _ in range(a.repeats):
            for build, binary in (("old", a.old), ("new", a.new)):
                r = run(binary, name, steps, overrides)
                medians[build].append(r["median_us"])
                dof = r["dof"]
        old, new = statistics.median(medians["old"]), statistics.median(medians["new"])
        best_old, best_new = min(medians["old"]), min(medians["new"])
        row = {"case": label, "scenario": name, "overrides": overrides, "dof": dof, "steps": steps,
               "old_median_us": old, "new_median_us": new, "ratio": new / old,
               "old_best_us": best_old, "new_best_us": best_new, "best_ratio": best_new / best_old, "runs": medians}
        if a.instructions:
            n = max(20, steps // 50)
            row["old_instructions"] = instructions_per_step(a.old, name, n, overrides)
            row["new_instructions"] = instructions_per_step(a.new, name, n, overrides)
        rows.append(row)
        print(f"{label:36s} {dof:6d} DOF  old {old:9.2f} us  new {new:9.2f} us  ratio {new / old:.3f}"
              + (f"  instructions {row['new_instructions'] / row['old_instructions']:.4f}" if a.instructions else ""),
              flush=True)
    lines = [
        "# Step time before and after the architecture step",
        "",
        f"Generated by `python tools/step_time_ab.py` (command in its docstring) on {machine()}:",
        f"the old build is {a.old_label}, the new one {a.new_label}. Each case ran {a.repeats} times per build,",
        "interleaved (old, new, old, new, ...), with address-space randomisation off; each run's median",
        "over its steps after a tenth as warm-up. The table gives the median of those medians, and the",
        "best (smallest) of them: a shared machine's interference only ever slows a run, so the best",
        "run is the closest to the code's own speed. Release profile.",
        "",
    ]
    if a.instructions:
        lines += [
            "The instruction columns count what one step executes, under callgrind (`--instructions`): the",
            "same on every run, so they show a change in the work done that the shared machine's noise hides.",
            "",
        ]
    extra = " | instructions per step, old | new / old" if a.instructions else ""
    lines += [
        f"| case | DOF | steps per run | {a.old_label} median (us) | {a.new_label} median (us) | new / old "
        f"| best, old / new (us) | new / old{extra} |",
        "|---|---:|---:|---:|---:|---:|---:|---:|" + ("---:|---:|" if a.instructions else ""),
    ]
    for r in rows:
        cells = f" | {r['old_instructions']:.0f} | {r['new_instructions'] / r['old_instructions']:.4f}" if a.instructions else ""
        lines.append(f"| {r['case']} | {r['dof']} | {r['steps']} | {r['old_median_us']:.2f} | {r['new_median_us']:.2f} "
                     f"| {r['ratio']:.3f} | {r['old_best_us']:.2f} / {r['new_best_us']:.2f} | {r['best_ratio']:.3f}{cells} |")
    a.out.write_text("\n".join(lines) + "\n")
    a.out.with_suffix(".json").write_text(json.dumps({"machine": machine(), "old": a.old_label, "new": a.new_label,
                                                       "rows": rows}, indent=1) + "\n")


if __name__ == "__main__":
    main()
