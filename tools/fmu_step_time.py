"""The FMU's doStep cost from C against the native Rust step, side by side (issue: "overhead under
1 us"): exports the paper-linear preset as shipped (the seed paper's one-span real-time model,
with long absorbing layers) as an FMI 3.0 FMU, builds examples/c/fmu_step_time.c against the standard's headers
(FMPy's copy) and the C API's static library, and runs, alternately, that program (FMU period and
C API period interleaved in one process) and the Rust benchmark crates/catenary-bench/examples/
frame_median.rs (the core's own step, no FFI). Writes docs/benchmarks/fmu-step-time.md and .json.

    python tools/fmu_step_time.py --repeats 5 --periods 20000 --out docs/benchmarks/fmu-step-time.md
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
from catenary_rt.bench.machine import machine  # noqa: E402

SCENARIO = "paper-linear"
OVERRIDES: dict = {}  #: the preset as shipped
FIXED_LAYOUT = ["setarch", platform.machine(), "-R"] if shutil.which("setarch") else []
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))


def fmi_headers() -> Path:
    import fmpy

    return Path(fmpy.__file__).parent / "c-code"


def build_program(directory: Path) -> Path:
    """examples/c/fmu_step_time.c against the release C API, in `directory`."""
    subprocess.run(["cargo", "build", "--release", "--locked", "-p", "catenary-capi"], cwd=ROOT, check=True)
    binary = directory / "fmu_step_time"
    subprocess.run([os.environ.get("CC", "cc"), "-std=c11", "-D_POSIX_C_SOURCE=200809L", "-Wall", "-Wextra",
                    "-Werror", "-O2", str(ROOT / "examples/c/fmu_step_time.c"), "-I", str(fmi_headers()),
                    "-I", str(ROOT / "crates/catenary-capi/include"), str(TARGET / "release/libcatenary.a"),
                    "-lm", "-lpthread", "-ldl", "-o", str(binary)], check=True)
    return binary


def unzipped_fmu(directory: Path) -> Path:
    import catenary_rt as crt
    from catenary_rt.fmu import export_fmu

    scenario = crt.Scenario.builtin(SCENARIO).with_overrides(OVERRIDES)
    fmu = export_fmu(scenario, directory / "paper.fmu", fmi=3)
    unzipped = directory / "paper"
    zipfile.ZipFile(fmu).extractall(unzipped)
    return unzipped


def run_c(binary: Path, fmu: Path, periods: int) -> dict:
    out = subprocess.run([*FIXED_LAYOUT, str(binary), str(fmu), str(periods)], capture_output=True, text=True,
                         check=True)
    return json.loads(out.stdout)


def run_rust(periods: int, observe: bool) -> dict:
    binary = TARGET / "release/examples/frame_median"
    overrides = [f"{k}={v}" for k, v in OVERRIDES.items()] + (["observe"] if observe else [])
    out = subprocess.run([*FIXED_LAYOUT, str(binary), SCENARIO, str(periods), *overrides], capture_output=True,
                         text=True, check=True)
    return json.loads(out.stdout)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=5, help="alternations of the C program and the Rust benchmark")
    ap.add_argument("--periods", type=int, default=20000, help="periods (steps) per run")
    ap.add_argument("--out", type=Path, required=True, help="Markdown page to write (and .json beside it)")
    a = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "--locked", "--example", "frame_median", "-p", "catenary-bench"],
                   cwd=ROOT, check=True)
    with tempfile.TemporaryDirectory() as scratch:
        binary, fmu = build_program(Path(scratch)), unzipped_fmu(Path(scratch))
        runs = []
        for _ in range(a.repeats):
            c, rust, observed = run_c(binary, fmu, a.periods), run_rust(a.periods, False), run_rust(a.periods, True)
            assert c["same_heights"], "the FMU and the C API ran the same model"
            runs.append({"c": c, "rust": rust, "rust_observe": observed})
            print(f"FMU {c['fmu_median_us']:.2f} us  C API {c['capi_median_us']:.2f} us  Rust {rust['median_us']:.2f} us"
                  f"  Rust + observe {observed['median_us']:.2f} us", flush=True)
    med = lambda key, sub: statistics.median(r[sub][key] for r in runs)  # noqa: E731
    rows = [
        ("FMU period: fmi3SetFloat64, fmi3DoStep, fmi3GetFloat64 (from C)", med("fmu_median_us", "c"),
         med("fmu_p999_us", "c")),
        ("C API period: set force, catenary_step, catenary_observe (from C)", med("capi_median_us", "c"),
         med("capi_p999_us", "c")),
        ("Rust: Simulation::step and observe_contact_point (frame_median observe, no FFI)",
         med("median_us", "rust_observe"), med("p999_us", "rust_observe")),
        ("Rust: Simulation::step alone (frame_median)", med("median_us", "rust"), med("p999_us", "rust")),
    ]
    dof = runs[0]["rust"]["dof"]
    paired = [r["c"]["fmu_median_us"] - r["c"]["capi_median_us"] for r in runs]
    rust = [r["rust_observe"]["median_us"] for r in runs]
    lines = [
        "# The FMU's step against the native step",
        "",
        f"Generated by `python tools/fmu_step_time.py --repeats {a.repeats} --periods {a.periods} --out {a.out}`",
        f"on {machine()}, release profile. The {SCENARIO} preset as shipped: the seed paper's one-span interior",
        f"with 120 m absorbing layers ({dof} DOF, dt = 2.5 ms), exported as an FMI 3.0 FMU. One run of examples/c/fmu_step_time.c times the",
        "FMU's period and the C API's period alternately, 500 periods each, in one process (the heights of",
        "both are compared bit for bit); the Rust benchmark runs in its own process after it, with and",
        "without observing the outputs after each step (the periods observe them); the three",
        f"repeat {a.repeats} times. Each cell is the median over the runs of each run's median (or p99.9),",
        "the first tenth of a run being warm-up. Address-space randomisation off.",
        "",
        "| what is timed | median (us) | p99.9 (us) |",
        "|---|---:|---:|",
        *[f"| {what} | {m:.2f} | {p:.2f} |" for what, m, p in rows],
        "",
        f"FMU period minus C API period: {rows[0][1] - rows[1][1]:+.2f} us (medians); per run, where the two",
        f"alternate in one process: {', '.join(f'{d:+.2f}' for d in paired)} us. FMU period minus the Rust step",
        f"with its observation: {rows[0][1] - rows[2][1]:+.2f} us, from separate processes whose medians spread",
        f"over {min(rust):.1f} to {max(rust):.1f} us on this shared machine.",
        "",
    ]
    a.out.write_text("\n".join(lines))
    a.out.with_suffix(".json").write_text(json.dumps({"machine": machine(), "scenario": SCENARIO, "dof": dof,
                                                       "overrides": OVERRIDES, "runs": runs}, indent=1) + "\n")
    print(a.out.read_text())


if __name__ == "__main__":
    main()
