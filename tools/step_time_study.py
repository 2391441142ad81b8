"""The step-time study: the production step (`catenary_rt.bench.runner`) against a dense-matrix
variant and the scipy baseline, same model and step, each case's three measured one after the
other on one core (dense: up to ~6000 DOF, where its 4 n^2 doubles stop being sensible, on one
BLAS thread). The baselines, one to three orders slower, are timed over fewer steps."""

from __future__ import annotations

from dense_baseline import DenseBaseline
from scipy_baseline import ScipyBaseline

from catenary_rt.bench import runner

#: case name -> (scipy steps, dense steps (0: not run)), full and quick plans.
BASELINE_STEPS = {
    False: {"coarse-500": (400, 200), "table-i-1444": (400, 100), "default-2724": (400, 60), "three-spans-3044": (200, 40),
            "interior-402m": (150, 20),
            "interior-702m": (100, 0), "interior-2202m": (40, 0), "interior-6000m-h0.25": (10, 0)},
    True: {"coarse-500": (50, 20), "table-i-1444": (50, 10), "default-2724": (50, 10), "interior-702m": (10, 0)},
}


def scipy(case: runner.Case, steps: int) -> dict:
    baseline = ScipyBaseline(runner.scenario(case, steps))
    return runner.row(case, "scipy", baseline.n, steps, baseline.time_steps(steps, warm_up=5))


def dense(case: runner.Case, steps: int) -> dict:
    """The dense variant's step times on one BLAS thread (its set-up, the dense inverse, uses all)."""
    from threadpoolctl import threadpool_limits

    baseline = DenseBaseline(runner.scenario(case, steps))
    with threadpool_limits(limits=1):
        times = baseline.time_steps(steps, warm_up=3)
    return runner.row(case, "dense", baseline.n, steps, times)


def run(quick: bool = False, progress=None) -> dict:
    """Production, scipy and dense rows of every case, as `catenary-rt bench --json` plus baselines."""

    def baselines(case: runner.Case) -> list[dict]:
        scipy_steps, dense_steps = BASELINE_STEPS[quick][case.name]
        rows = [scipy(case, scipy_steps)]
        if dense_steps:
            rows.append(dense(case, dense_steps))
        return rows

    return runner.run(quick=quick, progress=progress, extra=baselines)
