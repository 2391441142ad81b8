"""The loop closed in FMPy: the head-motion FMU of the EN 50318 catenary (300 km/h) against the
EN 50318 two-mass pantograph integrated here, in Python, at the model's step; the contact force's
mean and standard deviation must match the monolithic run (the pantograph inside the core) within
0.5 % and 1 % (issue 16's bar).

The pantograph below is an independent implementation: Newmark's average acceleration on the
two-mass chain, written from EN 50318's model, not from the core. The coupling is explicit: the
FMU moves the head over each step with the velocity given at its start and returns the contact
force at the end, which drives the pantograph's step. Its error is first order in dt through the
head's acceleration, about 0.5 a dt^2 k_c = 0.5 * 20 m/s^2 * (0.5 ms)^2 * 50 kN/m = 0.1 N against
a standard deviation near 30 N, so the statistics agree far inside the bar.
"""

from __future__ import annotations

import numpy as np
import pytest
from fmu_driver import Driver

import catenary_rt as crt
from catenary_rt.fmu import export_fmu

DURATION = 3.0  # s: 250 m of travel, almost four spans
SETTLED = 1.0  # s: the statistics leave out the start, where the pantograph settles on the line


class TwoMassPantograph:
    """EN 50318's pantograph: head (m1) on the frame through k1, c1; frame (m2) on the roof through
    k2, c2; displacements from the static configuration, upwards; constant uplift F_u."""

    def __init__(self, stages: list[dict], uplift: float, dt: float) -> None:
        (m1, k1, c1), (m2, k2, c2) = ((s["mass"], s["stiffness"], s["damping"]) for s in stages)
        self.mass = np.diag([m1, m2])
        self.damping = np.array([[c1, -c1], [-c1, c1 + c2]])
        self.stiffness = np.array([[k1, -k1], [-k1, k1 + k2]])
        self.effective = np.linalg.inv(self.mass + dt / 2 * self.damping + dt * dt / 4 * self.stiffness)
        self.uplift, self.dt = uplift, dt
        self.y, self.v, self.a = np.zeros(2), np.zeros(2), np.zeros(2)  # at rest, pressing F_u

    def step(self, contact_force: float) -> None:
        dt = self.dt
        y_pred = self.y + dt * self.v + dt * dt / 4 * self.a
        v_pred = self.v + dt / 2 * self.a
        force = np.array([self.uplift - contact_force, 0.0])
        self.a = self.effective @ (force - self.damping @ v_pred - self.stiffness @ y_pred)
        self.y = y_pred + dt * dt / 4 * self.a
        self.v = v_pred + dt / 2 * self.a


def statistics(force: np.ndarray, dt: float) -> tuple[float, float]:
    settled = force[int(round(SETTLED / dt)):]
    return float(settled.mean()), float(settled.std())


@pytest.mark.parametrize("fmi", [3, 2])
def test_closed_loop_matches_the_monolithic_run(tmp_path, fmi):
    scenario = crt.Scenario.builtin("en50318-2002-moving").with_overrides({"integrator.duration": DURATION})
    dt = scenario.time_step
    steps = int(round(DURATION / dt))

    monolithic = crt.Simulation(scenario)
    reference = np.empty(steps)
    for n in range(steps):
        monolithic.step()
        reference[n] = monolithic.contact_force

    fmu = Driver(export_fmu(scenario, tmp_path / "line.fmu", fmi=fmi, inputs="head_motion"))
    fmu.initialize()
    data = scenario.data["pantograph"]
    pantograph = TwoMassPantograph(data["stages"], data["static_uplift_force"], dt)
    cosimulated = np.empty(steps)
    for n in range(steps):
        fmu.set("pantograph.head_displacement", float(pantograph.y[0]))
        fmu.set("pantograph.head_velocity", float(pantograph.v[0]))
        fmu.step(n * dt, dt)
        (cosimulated[n],) = fmu.get("contact_point.force")
        pantograph.step(cosimulated[n])
    fmu.close()

    mean, sigma = statistics(reference, dt)
    co_mean, co_sigma = statistics(cosimulated, dt)
    print(f"FMI {fmi}: monolithic mean {mean:.3f} N sigma {sigma:.3f} N; "
          f"co-simulated {co_mean:.3f} N {co_sigma:.3f} N")
    assert sigma > 10.0, "the line excites the pantograph"
    assert abs(co_mean - mean) <= 0.005 * mean
    assert abs(co_sigma - sigma) <= 0.01 * sigma
