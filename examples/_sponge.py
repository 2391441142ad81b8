"""Sponge-layer reflection study in the moving frame.

A narrow-band force burst at the pantograph sends waves towards both sponges. The same burst on a
domain long enough that nothing returns within the record is the reference; the difference of the
contact-point histories is what the sponges reflect. The energy reflection coefficient at the
burst's centre frequency is ``sum(diff^2) / sum(reference^2)`` of the contact-point *velocity*:
on a string the velocity at a point force follows the force (``w_t = F / 2Z``), so it stays in the
burst's band, while the displacement integrates the force and carries a low-frequency tail
(which reflects strongly and would contaminate every band). The wires are decoupled (droppers
and masts of negligible stiffness) so that only the sponge, not the catenary's own scattering, is
measured; gravity is off (the dynamics are linear).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from catenary_rt import TABLE_I_ENDS, Scenario, Simulation

#: Interior of the reference domain (m): the far sponges' echo returns after
#: 774 m / 58.5 m/s + 774 m / 178.5 m/s = 17.6 s, after every record used here.
REFERENCE_INTERIOR = 1500.0
#: Cycles in the Gaussian envelope's 1/e half-width.
CYCLES = 1.5
#: Echo return time from the default domain (s): 84 m at 58.5 m/s plus 84 m at 178.5 m/s, rounded up.
ECHO_MARGIN = 2.5


@dataclass(frozen=True)
class Sponge:
    """A pair of sponge layers; the leading one equals the trailing one unless given."""

    length: float = 24.0  #: L_sponge (m)
    damping: float = 20.0  #: trailing beta_max (kg/(s m))
    exponent: float = 2.0  #: trailing n
    variant: str = "frame"
    leading_damping: float | None = None  #: leading beta_max (kg/(s m))
    leading_exponent: float | None = None  #: leading n
    end_condition: str = "clamped"  #: the domain ends beyond the layers (moving_frame.end_condition)
    element_length: float | None = None  #: the layers' element length (m); None: the interior's

    @property
    def leading(self) -> tuple[float, float]:
        return (
            self.damping if self.leading_damping is None else self.leading_damping,
            self.exponent if self.leading_exponent is None else self.leading_exponent,
        )

    @property
    def label(self) -> str:
        lead = self.leading
        both = "" if lead == (self.damping, self.exponent) else f" + leading beta_max={lead[0]:g}, n={lead[1]:g}"
        ends = "" if self.end_condition == "clamped" else f", {self.end_condition.replace('_', '-')} ends"
        mesh = "" if self.element_length is None else f", {self.element_length:g} m elements"
        return f"L={self.length:g} m{mesh}, beta_max={self.damping:g}, n={self.exponent:g}{both}, {self.variant}{ends}"


def _scenario(interior: float, sponge: Sponge, duration: float) -> Scenario:
    return Scenario.builtin("paper-linear").with_overrides(
        {
            **TABLE_I_ENDS,  # the layers below on Table I's ends: the preset's own are one such pair
            "catenary.droppers.stiffness": 1e-9,
            "catenary.masts.stiffness": 1e-9,
            "load.gravity": False,
            "load.force": 0.0,
            "integrator.duration": duration,
            "moving_frame.interior_length": interior,
            "moving_frame.sponge_length": sponge.length,
            "moving_frame.trailing_sponge_damping": sponge.damping,
            "moving_frame.trailing_sponge_exponent": sponge.exponent,
            "moving_frame.leading_sponge_damping": sponge.leading[0],
            "moving_frame.leading_sponge_exponent": sponge.leading[1],
            "moving_frame.sponge_variant": sponge.variant,
            "moving_frame.end_condition": sponge.end_condition,
        }
        | ({} if sponge.element_length is None else {"moving_frame.sponge_element_length": sponge.element_length})
    )


def burst(frequency: float, t: np.ndarray) -> np.ndarray:
    """Gaussian-windowed sine (N), centred at 2 tau, tau = CYCLES / f."""
    tau = CYCLES / frequency
    return 100.0 * np.sin(2 * np.pi * frequency * (t - 2 * tau)) * np.exp(-(((t - 2 * tau) / tau) ** 2))


def response(frequency: float, interior: float, sponge: Sponge) -> tuple[np.ndarray, np.ndarray]:
    """Contact-point history under the burst: (time s, velocity m/s)."""
    tau = CYCLES / frequency
    duration = 4 * tau + ECHO_MARGIN
    sim = Simulation(_scenario(interior, sponge, duration))
    n = int(round(duration / sim.time_step))
    t = np.arange(n + 1) * sim.time_step
    force = burst(frequency, t)
    w = np.empty(n + 1)
    w[0] = sim.contact_point().velocity
    for k in range(1, n + 1):
        w[k] = sim.step(contact_force=force[k]).velocity
    return t, w


def reflection(frequencies, sponges, interior: float = 120.0) -> dict[str, list[float]]:
    """Energy reflection coefficient per sponge (label) and frequency."""
    out: dict[str, list[float]] = {s.label: [] for s in sponges}
    for f in frequencies:
        _, reference = response(f, REFERENCE_INTERIOR, sponges[0])
        for s in sponges:
            _, w = response(f, interior, s)
            out[s.label].append(float(np.sum((w - reference) ** 2) / np.sum(reference**2)))
    return out


#: Broadband pulse: Gaussian force of this 1/e half-width (s); its spectrum falls to 0.67 at 20 Hz.
PULSE_WIDTH = 0.01
#: Record length of the spectral study (s): frequency resolution 1/12 Hz, before the reference
#: domain's far echo (17.6 s).
SPECTRAL_RECORD = 12.0


def pulse_response(interior: float, sponge: Sponge, duration: float = SPECTRAL_RECORD) -> tuple[np.ndarray, np.ndarray]:
    """Contact-point velocity (m/s) under a 100 N Gaussian force pulse centred at 0.05 s."""
    sim = Simulation(_scenario(interior, sponge, duration))
    n = int(round(duration / sim.time_step))
    t = np.arange(n + 1) * sim.time_step
    force = 100.0 * np.exp(-(((t - 0.05) / PULSE_WIDTH) ** 2))
    v = np.empty(n + 1)
    v[0] = sim.contact_point().velocity
    for k in range(1, n + 1):
        v[k] = sim.step(contact_force=force[k]).velocity
    return t, v


def reflection_spectrum(sponges, interior: float = 120.0, duration: float = SPECTRAL_RECORD):
    """Energy reflection coefficient |D(f)|^2 / |V_ref(f)|^2 at every frequency of the record:
    returns (frequencies Hz, {label: coefficients})."""
    t, reference = pulse_response(REFERENCE_INTERIOR, sponges[0], duration)
    dt = t[1] - t[0]
    freq = np.fft.rfftfreq(len(t), dt)
    ref_spectrum = np.abs(np.fft.rfft(reference)) ** 2
    out = {}
    for s in sponges:
        _, v = pulse_response(interior, s, duration)
        out[s.label] = np.abs(np.fft.rfft(v - reference)) ** 2 / ref_spectrum
    return freq, out
