"""Lines with supports in both frames: the real-time moving frame against the resting section."""

import pytest

import catenary_rt as crt

WINDOW = (275.0, 385.0)  # m: the 55 m line's central spans 5 and 6


def _statistics(name: str, overrides: dict) -> dict:
    result = crt.simulate(crt.Scenario.builtin(name).with_overrides(overrides), progress=False)
    return crt.contact_statistics(result, WINDOW).as_dict()


def test_support_dampers_and_a_hinged_arm_agree_in_both_frames():
    # Dampers at the masts and steady arms travel through the moving frame resisting the material
    # rate Dw/Dt = w_t - v w'; without the convective part -v c w' the moving frame's sigma falls
    # 12 % short (46.3 -> 40.7 N, checked by removing it). The arm's weight beyond its inertia is
    # static only, so it enters the periodic statics and not the travelling supports.
    supports = {
        "catenary.masts.damping": 500.0,
        "catenary.steady_arm.damping": 200.0,
        "catenary.steady_arm.arm_length": 1.2,
        "catenary.steady_arm.arm_mass_per_length": 1.0,
        "catenary.steady_arm.arm_clamp_mass": 0.3,
    }
    resting = _statistics("simple-55m", supports)
    moving = _statistics("simple-55m-moving", supports)
    # The bars: mean within 2 N, sigma within 5 % (seen: 0.2 N and 0.3 %).
    assert moving["mean_contact_force_N"] == pytest.approx(resting["mean_contact_force_N"], abs=2.0)
    assert moving["standard_deviation_N"] == pytest.approx(resting["standard_deviation_N"], rel=0.05)
    # The dampers matter: they change the resting frame's sigma by far more than the frames differ.
    plain = _statistics("simple-55m", {})
    assert abs(plain["standard_deviation_N"] - resting["standard_deviation_N"]) > 0.05 * resting["standard_deviation_N"]
