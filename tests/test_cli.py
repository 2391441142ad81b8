"""The command line: output, exit codes, errors without tracebacks, saving on failure."""

import json
import os
import signal
import subprocess
import sys

import pytest

SHORT = ["--set", "catenary.spans=5", "--set", "load.start_position=60", "--set", "integrator.duration=0.5"]


def cli(*args, **kwargs):
    return subprocess.run(["catenary-rt", *args], capture_output=True, text=True, timeout=120, **kwargs)


def test_scenarios_lists_builtins():
    out = cli("scenarios")
    assert out.returncode == 0
    assert "paper-linear-resting" in out.stdout and "paper-nonlinear-resting" in out.stdout
    assert set(json.loads(cli("scenarios", "--json").stdout)) >= {"paper-linear-resting"}


def test_simulate_json_is_the_only_stdout(tmp_path):
    out = cli("simulate", "paper-linear-resting", *SHORT, "--json", "-o", str(tmp_path / "r.h5"))
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)  # the whole of stdout is one JSON object
    for key in ("dof", "steps", "wall_time_s", "step_time_us_median"):
        assert key in summary
    assert summary["frame"] == "resting" and summary["steps"] == 200
    cp = summary["signals"]["contact_point_displacement"]
    assert cp["unit"] == "m" and cp["min"] <= cp["mean"] <= cp["max"]
    assert (tmp_path / "r.h5").is_file()


def test_simulate_a_scenario_file(tmp_path):
    text = cli("show", "paper-nonlinear-resting", *SHORT).stdout
    path = tmp_path / "mine.toml"
    path.write_text(text)
    out = cli("simulate", str(path), "--json")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["scenario"] == "paper-nonlinear-resting"


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--set", "catenary.contact_wire.tension=-5"], "catenary.contact_wire.tension = -5 is out of range"),
        (["--set", "catenary.masts.stifness=1e6"], "catenary.masts.stifness: unknown field"),
        (["--set", "integrator.time_step=0"], "integrator.time_step = 0"),
        (["--set", "catenary.contact_wire.tension=high"], "catenary.contact_wire.tension: invalid type"),
        (["--set", "mesh.target_element_length=9"], "mesh.target_element_length = 9"),
        (["--set", "nonsense"], "expected KEY=VALUE"),
    ],
)
def test_bad_input_exits_2_naming_the_key(args, needle):
    out = cli("simulate", "paper-linear-resting", *args)
    assert out.returncode == 2
    assert needle in out.stderr
    assert "Traceback" not in out.stderr and "panicked" not in out.stderr


def test_unknown_scenario_and_missing_file(tmp_path):
    out = cli("simulate", "no-such-scenario")
    assert out.returncode == 2 and "paper-linear-resting" in out.stderr
    bad = tmp_path / "bad.toml"
    bad.write_text("frame = 'resting'\n[catenary\n")
    out = cli("simulate", str(bad))
    assert out.returncode == 2 and "toml syntax" in out.stderr and "Traceback" not in out.stderr


def test_blow_up_exits_1_and_keeps_results(tmp_path):
    path = tmp_path / "diverged.h5"
    out = cli("simulate", "paper-linear-resting", *SHORT, "--set", "integrator.scheme=linear_acceleration", "-o", str(path), "--json")
    assert out.returncode == 1
    assert "blow-up at step" in out.stderr and "Traceback" not in out.stderr
    assert json.loads(out.stdout)["status"] == "diverged"
    import catenary_rt as crt

    saved = crt.Result.load(path)
    assert saved.status == "diverged" and saved.time.size > 1


def test_interrupt_saves_results_so_far(tmp_path):
    """SIGINT mid-run: partial results saved, status interrupted, exit 130. No timing: the signal
    is sent once the run's own progress line says it is a tenth through, and the run is far too
    long to finish before the signal lands."""
    from test_hostile import interrupt_mid_run

    path, proc, err = interrupt_mid_run(tmp_path, signal.SIGINT)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err
    import catenary_rt as crt

    saved = crt.Result.load(path)
    assert saved.status == "interrupted" and 1 < saved.time.size < saved.statistics["planned_steps"]


def test_changing_the_scheme_says_what_else_to_set():
    out = cli("simulate", "paper-linear", "--set", "integrator.scheme=custom")
    assert out.returncode == 2 and "--set integrator.spectral_radius=" in out.stderr
    out = cli("simulate", "paper-linear", "--set", "integrator.scheme=custom", "--set", "integrator.spectral_radius=")
    assert out.returncode == 2 and "--set integrator.gamma=0.5 --set integrator.beta=0.25" in out.stderr


def test_flags_show_no_value_placeholder_in_help():
    out = cli("simulate", "--help")
    ours = [line for line in out.stdout.splitlines() if any(f in line for f in ("--json", "--quiet", "--force"))]
    assert out.returncode == 0 and len(ours) == 3 and not any("<bool>" in line for line in ours), ours
