"""The moving frame's domain ends (docs/moving-frame.md, "Domain ends"): the one-span interior of the
seed paper with long, coarse-meshed sponge layers against the converged resting-frame reference,
and named errors for bad end settings.

The bar is the issue's: at most 1.5 % RMS difference of the contact-point displacement over 2-12 s,
lag 0 steps, on the paper mesh (0.3 m) and step (2.5 ms); the clamped 24 m layers give 8.1-8.2 %
here, so the test fails if the layers lose their length, their mesh or their damping profile. The
paper presets ship such layers; the others here are on Table I's ends (`crt.TABLE_I_ENDS`)."""

import functools
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "examples"))

import catenary_rt as crt  # noqa: E402
from catenary_rt.compare import agreement  # noqa: E402

import ex03_moving_vs_resting as ex03  # noqa: E402

#: 144 m layers of 80 elements (1.8 m), beta_max 10 and 20 kg/(s m), n = 3: the one-span domain's
#: 1444 DOF, as with 24 m layers at 0.3 m.
GRADED = {**crt.TABLE_I_ENDS, "moving_frame.interior_length": 60.0, "moving_frame.sponge_length": 144.0,
          "moving_frame.sponge_element_length": 1.8, "moving_frame.trailing_sponge_damping": 10.0,
          "moving_frame.trailing_sponge_exponent": 3.0, "moving_frame.leading_sponge_damping": 20.0,
          "moving_frame.leading_sponge_exponent": 3.0}


#: 120 m layers of 80 elements, their outer 40 m without supports (fading in over 12 m after it).
BARE = {**GRADED, "moving_frame.sponge_length": 120.0, "moving_frame.sponge_element_length": 1.5,
        "moving_frame.bare_length": 40.0, "moving_frame.fade_length": 12.0}


#: The resting reference of each case, once for the module (a 27 748-DOF run of 12 s).
_reference = functools.cache(ex03.reference)

#: The paper presets' own ends: BARE on 0.5 m elements (240 a layer), which keeps the slack
#: droppers from chattering in the layers (tests/test_moving_frame.py); 2724 DOF.
PRESET: dict = {}


@pytest.mark.parametrize(("layers", "dof"), [(GRADED, 1444), (BARE, 1444), (PRESET, 2724)], ids=["coarse", "coarse-bare", "preset"])
@pytest.mark.parametrize("kind", ["linear", "nonlinear"])
def test_one_span_with_graded_layers_meets_the_resting_reference(kind, layers, dof):
    reference = _reference(kind)
    moving = crt.simulate(crt.Scenario.builtin(f"paper-{kind}").with_overrides({**layers, **ex03.SIGNAL}))
    a = agreement(reference.time, reference.contact_point_displacement, moving.contact_point_displacement, ex03.WINDOW)
    assert moving.summary()["dof"] == dof
    assert a.relative_rms_difference <= 0.015, a
    assert a.lag_samples == 0, a


@pytest.mark.parametrize(
    ("key", "value", "needle"),
    [
        ("moving_frame.sponge_element_length", 0.1, "moving_frame.sponge_element_length = 0.1 is out of range"),
        ("moving_frame.sponge_element_length", 130.0, "moving_frame.sponge_element_length = 130"),
        ("moving_frame.end_condition", "absorbing", "moving_frame.end_condition"),
        ("moving_frame.bare_length", 130.0, "moving_frame.bare_length = 130 is out of range"),
        ("moving_frame.bare_length", -1.0, "moving_frame.bare_length = -1 is out of range"),
    ],
)
def test_bad_end_settings_are_named(key, value, needle):
    with pytest.raises(ValueError, match=needle.replace(".", r"\.")):
        crt.simulate(crt.Scenario.builtin("paper-linear").with_overrides({key: value, "integrator.duration": 0.1}))


def test_far_field_ends_with_a_stitch_wire_exit_2_on_the_cli():
    import subprocess

    out = subprocess.run(["catenary-rt", "simulate", "re330-stitched-moving", "--quiet", "--set",
                          'moving_frame.end_condition="far_field"'], capture_output=True, text=True, timeout=120)
    assert out.returncode == 2, out.stderr
    assert "moving_frame.end_condition" in out.stderr and "Traceback" not in out.stderr


def test_far_field_ends_need_their_supports_to_the_end():
    with pytest.raises(ValueError, match=r"moving_frame\.bare_length"):
        crt.simulate(crt.Scenario.builtin("paper-linear").with_overrides(
            {**crt.TABLE_I_ENDS, "moving_frame.end_condition": "far_field", "moving_frame.bare_length": 6.0,
             "integrator.duration": 0.1}))


def test_table_i_ends_name_every_end_setting_of_the_schema():
    # TABLE_I_ENDS resets every [moving_frame] key but the interior's length: a key added to the
    # schema and left out here would leave a preset's value in the "Table I" comparisons.
    from catenary_rt import schema

    moving = {k.key for k in schema.keys() if k.key.startswith("moving_frame.")}
    assert set(crt.TABLE_I_ENDS) == moving - {"moving_frame.interior_length"}
    table_i = crt.simulate(crt.Scenario.builtin("paper-linear").with_overrides(
        {**crt.TABLE_I_ENDS, "moving_frame.interior_length": 180.0, "integrator.duration": 0.01}), progress=False)
    assert table_i.summary()["dof"] == 3044  # 180 m and two 24 m layers at 0.3 m: 760 nodes x 4
