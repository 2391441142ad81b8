"""Parameter studies (docs/sweeps.md): plans, the real Dask cluster path against a sequential loop,
resuming after a kill, failures recorded, and bad input refused before anything runs."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import catenary_rt as crt
from catenary_rt.sweep import StoreMismatchError, cases, grid, parse_spec, run_plan, samples, sweep
from catenary_rt.sweep.point import CONTACT_FIGURES, run_point

#: What is the same on any machine (the wall and step times are not).
DETERMINISTIC = ("status", "steps", "maximum_support_uplift_m", *CONTACT_FIGURES)
#: 1.6 s of the EN 50318 line at about 300 km/h: one span of run-in, one evaluated (0.2 s of work).
BASE_SET = ["--set", "integrator.duration=1.6"]
VARY = ["--vary", "load.speed=75:83:2", "--vary", "pantograph.static_uplift_force=110,120"]


def base() -> crt.Scenario:
    return crt.Scenario.builtin("en50318-2002-moving").with_overrides({"integrator.duration": 1.6})


def sequential(scenario: crt.Scenario, plan) -> dict[tuple[int, ...], dict]:
    """The same points, one after the other in this process: the reference."""
    return {p.index: run_point(scenario.text, scenario.overrides, p.overrides) for p in plan.points}


def assert_store_equals(store: xr.Dataset, plan, reference: dict) -> None:
    for point in plan.points:
        at = store.isel({d: i for d, i in zip(plan.dimensions, point.index)})
        ref = reference[point.index]
        assert str(at["status"].values) == ref["status"], point
        assert int(at["steps"].values) == ref["steps"]
        assert at["maximum_support_uplift_m"].values.tobytes() == np.float64(ref["maximum_support_uplift_m"]).tobytes()
        for figure in CONTACT_FIGURES:
            assert float(at[figure].values[0]) == ref["contact"][0][figure], (point, figure)


def completed(store: Path) -> int:
    """Points stored as complete so far (0 while the store is still being created)."""
    try:
        return int((xr.open_zarr(store, consolidated=True)["status"].values == "complete").sum())
    except (OSError, ValueError, KeyError):
        return 0


def test_value_specs():
    assert parse_spec("load.speed=55:97:8") == ("load.speed", [55.0, 61.0, 67.0, 73.0, 79.0, 85.0, 91.0, 97.0])
    assert parse_spec("pantograph.count=1,2") == ("pantograph.count", [1, 2])
    assert parse_spec("integrator.scheme=damped,generalized_alpha")[1] == ["damped", "generalized_alpha"]
    assert parse_spec("load.speed=50:90", sampled=True) == ("load.speed", (50.0, 90.0))
    for bad in ("load.speed", "load.speed=1:2", "load.speed=a:b:3", "=1,2"):
        with pytest.raises(ValueError):
            parse_spec(bad)


def test_plans():
    g = grid({"a": [1, 2], "b": [10, 20, 30]})
    assert g.shape == (2, 3) and [p.overrides for p in g.points[:2]] == [{"a": 1, "b": 10}, {"a": 1, "b": 20}]
    s1, s2 = samples({"a": (0.0, 1.0), "b": [1, 2]}, 5, seed=3), samples({"a": (0.0, 1.0), "b": [1, 2]}, 5, seed=3)
    assert [p.overrides for p in s1.points] == [p.overrides for p in s2.points], "a seed gives the same samples"
    assert all(0.0 <= p.overrides["a"] < 1.0 for p in s1.points)
    c = cases({"preset": {}, "stiff masts": {"catenary.masts.stiffness": 1e7}})
    assert c.dimensions == {"case": ["preset", "stiff masts"]}
    with pytest.raises(ValueError, match="repeated"):
        grid({"a": [1, 1]})


@pytest.fixture
def dask_cluster():
    """A real `dask scheduler` and two `dask worker` processes on loopback."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    dask = str(Path(sys.executable).parent / "dask")
    common = dict(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    scheduler = subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                                 **common)
    workers = [subprocess.Popen([dask, "worker", address, "--nworkers", "1", "--nthreads", "1", "--no-dashboard",
                                 "--name", f"w{i}"], **common) for i in range(2)]
    from distributed import Client

    with Client(address, timeout=60) as client:
        client.wait_for_workers(2, timeout=60)
    yield address, workers
    for p in [*workers, scheduler]:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGTERM)
    for p in [*workers, scheduler]:
        try:
            p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)


def test_a_cluster_sweep_equals_the_sequential_loop_bit_for_bit(tmp_path, dask_cluster):
    """Through `--scheduler` to two worker processes: the sequential loop's numbers."""
    address, _ = dask_cluster
    store = tmp_path / "study.zarr"
    vary = VARY + ["--vary", "load.start_position=0,60"]
    out = subprocess.run(["catenary-rt", "sweep", "en50318-2002-moving", *BASE_SET, *vary, "--scheduler", address,
                          "-o", str(store), "--json", "--quiet"], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    assert summary["complete"] == summary["points"] == 8 and summary["failed"] == 0
    plan = grid(dict(parse_spec(v) for v in vary[1::2]))
    assert_store_equals(xr.open_zarr(store, consolidated=True).load(), plan, sequential(base(), plan))


def test_a_worker_killed_mid_study_loses_nothing(tmp_path, dask_cluster):
    """Worker 0 is SIGKILLed when the first point is stored (from the study's own progress
    callback, so at that event and not after a guessed time): the scheduler moves its work to the
    other worker, and the study completes with the sequential loop's numbers."""
    from distributed import Client

    address, workers = dask_cluster
    plan = grid({"load.speed": [75.0, 77.0, 79.0, 81.0, 83.0, 85.0]})

    def kill_first_worker(done: int, total: int, failed: int) -> None:
        if done == 1 and workers[0].poll() is None:
            workers[0].kill()

    with Client(address, timeout=60) as client:
        summary = run_plan(base(), plan, tmp_path / "study.zarr", client=client, progress=kill_first_worker)
    assert workers[0].poll() is not None, "the worker was killed"
    assert summary["complete"] == 6 and summary["failed"] == 0
    assert_store_equals(xr.open_zarr(tmp_path / "study.zarr", consolidated=True).load(), plan, sequential(base(), plan))


#: A study that SIGKILLs its own process group (client, scheduler, workers) once `KILL_AFTER`
#: points are stored: an interruption at a known point, whatever the machine's speed.
KILLED_STUDY = """
import os, signal, sys
import catenary_rt as crt
from catenary_rt.sweep import grid, parse_spec, run_plan
base = crt.Scenario.builtin("en50318-2002-moving").with_overrides({"integrator.duration": 1.6})
def progress(done, total, failed):
    if done == int(sys.argv[2]):
        os.killpg(0, signal.SIGKILL)
run_plan(base, grid(dict([parse_spec("load.speed=70:84:6")])), sys.argv[1], workers=1, progress=progress)
"""
KILL_AFTER = 2


def test_an_interrupted_sweep_resumes_with_only_the_missing_points(tmp_path):
    store, whole = tmp_path / "killed.zarr", tmp_path / "whole.zarr"
    vary = ["--vary", "load.speed=70:84:6"]
    command = ["catenary-rt", "sweep", "en50318-2002-moving", *BASE_SET, *vary, "--workers", "1", "--quiet", "--json"]
    killed = subprocess.run([sys.executable, "-c", KILLED_STUDY, str(store), str(KILL_AFTER)], capture_output=True,
                            start_new_session=True, timeout=300)
    assert killed.returncode == -signal.SIGKILL, killed.stderr
    assert completed(store) == KILL_AFTER
    resumed = json.loads(subprocess.run([*command, "-o", str(store)], capture_output=True, text=True,
                                        check=True).stdout)
    assert (resumed["skipped"], resumed["computed"]) == (KILL_AFTER, 6 - KILL_AFTER), "only the missing points ran"
    subprocess.run([*command, "-o", str(whole)], capture_output=True, text=True, check=True)
    a, b = xr.open_zarr(store, consolidated=True).load(), xr.open_zarr(whole, consolidated=True).load()
    for name in DETERMINISTIC:
        assert a[name].values.tobytes() == b[name].values.tobytes(), name
    assert a.attrs == b.attrs


def test_failed_points_are_recorded_and_the_study_goes_on(tmp_path):
    """1e5 N on the paper's line lifts the wire far past any physical state: that point diverges."""
    study = sweep(crt.Scenario.builtin("paper-linear").with_overrides({"integrator.duration": 0.5}),
                  {"load.force": [100.0, 1.0e5]}, store=tmp_path / "s.zarr", workers=1, progress=False)
    assert list(study["status"].values) == ["complete", "diverged"]
    assert "step" in str(study["error"].values[1])
    assert study["steps"].values[0] == 200 and study["steps"].values[1] < 200


def test_bad_input_is_refused_before_anything_runs(tmp_path):
    def cli(*args):
        return subprocess.run(["catenary-rt", "sweep", "paper-linear", *args, "-o", str(tmp_path / "x.zarr")],
                              capture_output=True, text=True, timeout=120)

    unknown = cli("--vary", "load.sped=40,50")
    assert unknown.returncode == 2 and "load.sped" in unknown.stderr and "unknown field" in unknown.stderr
    out_of_range = cli("--vary", "load.speed=40:600:3")
    assert out_of_range.returncode == 2 and "sweep point (load.speed = 320.0)" in out_of_range.stderr
    unreachable = cli("--vary", "load.speed=40,50", "--scheduler", "tcp://127.0.0.1:9")
    assert unreachable.returncode == 2 and "cannot reach the Dask scheduler at tcp://127.0.0.1:9" in unreachable.stderr
    assert not (tmp_path / "x.zarr").exists(), "nothing was written"
    short = ["--set", "integrator.duration=0.05", "--vary", "load.force=90,100", "--workers", "1"]
    assert cli(*short).returncode == 0
    other = subprocess.run(["catenary-rt", "sweep", "paper-nonlinear", *short, "-o", str(tmp_path / "x.zarr")],
                           capture_output=True, text=True, timeout=120)
    assert other.returncode == 2 and "another base scenario: refused" in other.stderr
    with pytest.raises(StoreMismatchError):
        sweep("paper-linear", {"load.force": [90.0, 110.0]}, store=tmp_path / "x.zarr", progress=False)


def test_the_store_reads_with_xarray_alone(tmp_path):
    """Units and the base scenario are attributes; time series on request."""
    scenario = crt.Scenario.builtin("paper-linear").with_overrides({"integrator.duration": 0.1})
    sweep(scenario, {"load.force": [90.0, 110.0]}, store=tmp_path / "s.zarr", series=["contact_point_displacement"],
          workers=1, progress=False)
    code = (f"import xarray as xr; ds = xr.open_zarr({str(tmp_path / 's.zarr')!r}); "
            "print(ds['series_contact_point_displacement'].shape, ds['maximum_support_uplift_m'].attrs['units'], "
            "'name = \"paper-linear\"' in ds.attrs['base_scenario'])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "(2, 41) m True"


def test_random_samples_through_the_command_line(tmp_path):
    """--samples: one dimension `sample`, each varied key a coordinate along it, set by the seed."""
    args = ["catenary-rt", "sweep", "paper-linear", "--set", "integrator.duration=0.05", "--vary", "load.force=80:120",
            "--vary", "load.speed=50,60", "--samples", "3", "--seed", "11", "--workers", "1", "--quiet"]
    for name in ("a", "b"):
        subprocess.run([*args, "-o", str(tmp_path / f"{name}.zarr")], capture_output=True, text=True, check=True)
    a, b = (xr.open_zarr(tmp_path / f"{n}.zarr", consolidated=True).load() for n in "ab")
    assert a.sizes["sample"] == 3 and set(a["load.speed"].values) <= {50, 60}
    assert np.all((a["load.force"].values >= 80) & (a["load.force"].values < 120))
    assert a["load.force"].values.tobytes() == b["load.force"].values.tobytes(), "the seed sets the samples"
    assert list(a["status"].values) == ["complete"] * 3
