"""The finite element the catenary is built from, for checks and teaching: the Hermite beam
element of a tensioned wire in the resting frame (docs/theory.md section 1), as the core
assembles it."""

from __future__ import annotations

import numpy as np

from ._native import core


def beam_element_matrices(
    mass_per_length: float, bending_stiffness: float, tension: float, length: float
) -> tuple[np.ndarray, np.ndarray]:
    """Mass (kg, kg m, kg m^2) and stiffness (N/m, N, N m) matrices, 4 x 4, of one element of
    length ``length`` (m) with rhoA ``mass_per_length`` (kg/m), EI ``bending_stiffness`` (N m^2)
    and tension T ``tension`` (N). DOFs [w1, phi1, w2, phi2] (m, rad)."""
    mass, stiffness = core().beam_element_matrices(mass_per_length, bending_stiffness, tension, length)
    return np.array(mass), np.array(stiffness)
