"""Every file the project writes gets the permissions the user's umask gives (issue: first use,
second pass): an exported FMU was mode 0600 (``tempfile.mkstemp``, then a rename), unreadable to a
colleague or a co-simulation server running as another user. Each command runs with umask 027, so
that a file must come out 0640 and a folder 0750, never 0600 / 0700."""

from __future__ import annotations

import os
import stat
import subprocess

import pytest

import catenary_rt as crt

UMASK = 0o027
FILE_MODE = 0o666 & ~UMASK
FOLDER_MODE = 0o777 & ~UMASK


def run(*args, cwd):
    out = subprocess.run(["catenary-rt", *args], capture_output=True, text=True, timeout=300, cwd=cwd,
                         preexec_fn=lambda: os.umask(UMASK))
    return out


def modes(root):
    """path -> permission bits of everything below ``root``."""
    found = {}
    for folder, folders, files in os.walk(root):
        for name in folders:
            found[os.path.join(folder, name)] = stat.S_IMODE(os.stat(os.path.join(folder, name)).st_mode)
        for name in files:
            found[os.path.join(folder, name)] = stat.S_IMODE(os.stat(os.path.join(folder, name)).st_mode)
    return found


def test_every_output_gets_the_umasks_permissions(tmp_path):
    short = ["--set", "integrator.duration=0.05"]
    assert run("simulate", "paper-linear", *short, "-o", "run.h5", "--plot", "run.png", "--quiet", cwd=tmp_path).returncode == 0
    assert run("elasticity", "en50318-2002", "-o", "profile.csv", "--plot", "elasticity.png", cwd=tmp_path).returncode == 0
    out = run("export-fmu", "paper-linear", "-o", "model.fmu", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert run("serve", "paper-linear", "--duration", "0.1", "--bind", "127.0.0.1:0", "--log", "server.h5", cwd=tmp_path).returncode == 0
    out = run("rig", "--connect", "127.0.0.1:9", "--connect-timeout", "0.1", "-o", "rig.h5", cwd=tmp_path)
    assert out.returncode == 1 and (tmp_path / "rig.h5").is_file(), out.stderr
    (tmp_path / ".old.h5.periods.csv").write_text("period,wake_latency_ns,compute_ns,status,answered_sequence,contact_force_N,height_m\n1,1,1,0,1,100.0,0.0\n")
    assert run("recover-log", ".old.h5.periods.csv", "--rate", "1000", "-o", "old.h5", cwd=tmp_path).returncode == 0
    out = run("sweep", "paper-linear", *short, "--vary", "load.force=100,120", "--workers", "1", "-o", "study.zarr", "--quiet",
              cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    old = os.umask(UMASK)
    try:
        crt.Scenario.builtin("paper-linear").save(tmp_path / "scenario.toml")
    finally:
        os.umask(old)
    written = {p: m for p, m in modes(tmp_path).items() if not p.endswith(".old.h5.periods.csv")}
    expected = ["run.h5", "run.png", "profile.csv", "elasticity.png", "model.fmu", "server.h5", "rig.h5", "old.h5",
                "scenario.toml", "study.zarr"]
    for name in expected:
        assert str(tmp_path / name) in written, (name, sorted(written))
    wrong = {p: oct(m) for p, m in written.items()
             if m != (FOLDER_MODE if os.path.isdir(p) else FILE_MODE)}
    assert not wrong, f"not the umask's permissions ({oct(FILE_MODE)} files, {oct(FOLDER_MODE)} folders): {wrong}"
    leftovers = [p for p in written if ".partial" in p or p.endswith((".tmp", ".check"))]
    assert not leftovers, leftovers


def test_the_fmu_scratch_name_is_new_each_time(tmp_path):
    from catenary_rt.outputs import new_file_beside

    names = {new_file_beside(tmp_path / "model.fmu", ".tmp") for _ in range(20)}
    assert len(names) == 20 and all(p.is_file() and p.stat().st_size == 0 for p in names)


if __name__ == "__main__":  # pragma: no cover
    pytest.main([__file__])
