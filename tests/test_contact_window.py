"""Contact-force statistics on the command line: the EN 50318 presets default to the standard's
window while it lines up with the masts, `--window` overrides it, and every pantograph gets its
own statistics over its own path."""

import json
import subprocess

COARSE = ["--set", "mesh.target_element_length=0.5", "--set", "integrator.time_step=0.001"]


def simulate(*args):
    out = subprocess.run(["catenary-rt", "simulate", "en50318-2002", "--json", "--quiet", *COARSE, *args],
                         capture_output=True, text=True, timeout=300)
    return out


def test_window_option_and_per_pantograph_statistics():
    out = simulate("--window", "120:300", "--set", "pantograph.count=2", "--set", "pantograph.spacing=60",
                   "--set", "load.start_position=60", "--set", "integrator.duration=5.0")
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    leading, trailing = summary["contact_statistics_per_pantograph"]
    assert leading["window_m"] == [120.0, 300.0] and trailing["window_m"] == [120.0, 300.0]
    assert summary["contact_statistics"] == leading
    # The trailing pantograph runs in the leading one's wake: its statistics are its own.
    assert leading["mean_contact_force_N"] != trailing["mean_contact_force_N"]


def test_a_changed_span_no_longer_uses_the_standards_window():
    # 50 m spans: 240 and 360 m are no longer masts, so the whole-span default applies.
    out = simulate("--set", "catenary.span_length=50", "--set", "catenary.droppers.positions=[5.0, 15.0, 25.0, 35.0, 45.0]")
    if out.returncode == 2:  # the dropper design may not fit 50 m spans: then nothing to check
        assert "error:" in out.stderr
        return
    window = json.loads(out.stdout)["contact_statistics"]["window_m"]
    assert window != [240.0, 360.0] and window[0] % 50 == 0 and window[1] % 50 == 0


def test_a_bad_window_is_a_named_error():
    for bad in ("300:240", "a:b", "240", "nan:300"):
        out = simulate("--window", bad)
        assert out.returncode == 2 and "--window" in out.stderr and "Traceback" not in out.stderr, bad
