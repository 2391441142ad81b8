"""Step-wise simulation for co-simulation and hardware-in-the-loop: set the contact force, advance,
read the contact point. The same Rust stepping code serves the batch ``simulate``."""

from __future__ import annotations

import threading
from typing import Any, NamedTuple

import numpy as np

from ._native import core
from ._memory import available_bytes
from .scenario import Scenario


class ContactPoint(NamedTuple):
    """The contact wire at the (leading) contact point, upwards positive."""

    displacement: float
    """Dynamic displacement over the static sag (m): the uplift the pantograph causes."""
    velocity: float
    """Rate of the displacement along the pantograph's path, d/dt w(x_p(t), t) (m/s)."""
    acceleration: float
    """Second rate of the displacement along the path (m/s^2)."""
    height: float
    """Wire height, static sag plus dynamic displacement, above the contact wire's reference height
    at the masts (m): what a co-simulated pantograph head follows."""
    position: float
    """Contact point along the line (m from the first mast)."""


class Simulation:
    """A catenary advanced step by step; the contact force is an input.

    >>> sim = Simulation("paper-linear")
    >>> sim.step(contact_force=112.0)      # one step of sim.time_step seconds
    ContactPoint(displacement=..., velocity=..., acceleration=..., height=..., position=...)

    Its carried state is one value, as in MuJoCo: ``state = sim.snapshot()`` copies it out,
    ``sim.restore(state)`` continues from it (bit for bit as the run it was taken from), and
    ``sim.reset()`` goes back to t = 0; a state pickles, and ``state.to_bytes()`` /
    ``catenary_rt.State(data)`` encode and decode it exactly.

    A simulation may be used from any thread; calls from several threads at once are taken one
    after the other. Ctrl-C interrupts a long ``step`` within 0.1 s, keeping the steps done.
    """

    def __init__(self, scenario: Scenario | str) -> None:
        if not isinstance(scenario, Scenario):
            scenario = Scenario.resolve(scenario)
        self.scenario = scenario
        self._lock = threading.RLock()
        self._stepper = core().Stepper(scenario.text, list(scenario.overrides), memory_limit=available_bytes())

    @property
    def time(self) -> float:
        """Simulated time (s)."""
        return self._stepper.time

    @property
    def time_step(self) -> float:
        """Step length (s)."""
        return self._stepper.time_step

    @property
    def dof(self) -> int:
        """Degrees of freedom of the finite-element model (wire deflections and slopes, pantograph masses)."""
        return self._stepper.dof

    @property
    def frame(self) -> str:
        """``"resting"`` (catenary-fixed coordinates) or ``"moving"`` (pantograph-fixed, the real-time model)."""
        return self._stepper.frame

    @property
    def has_pantograph(self) -> bool:
        """True when the scenario's pantograph is in contact with the wire (no prescribed force)."""
        return "pantograph" in self.scenario.data

    @property
    def contact_force(self) -> float:
        """Upward force on the contact wire at the (leading) contact point (N): the prescribed force
        for the coming steps, or the pantograph's contact force of the last step."""
        return self._stepper.contact_force

    @contact_force.setter
    def contact_force(self, value: float) -> None:
        value = float(value)
        if self.has_pantograph:
            raise ValueError(
                f"{self.scenario.name} has a [pantograph]: its contact force follows from the contact and "
                "cannot be prescribed; remove [pantograph] and give load.force to drive the wire with a force"
            )
        with self._lock:
            self._stepper.contact_force = value

    def step(self, contact_force: float | None = None, steps: int = 1) -> ContactPoint:
        """Advances ``steps`` steps (natively, GIL released) with the given or current contact force."""
        if isinstance(steps, bool) or int(steps) != steps or steps < 0:
            raise ValueError(f"steps = {steps!r}: must be a whole number >= 0")
        with self._lock:
            if contact_force is not None:
                self.contact_force = contact_force
            self._stepper.advance(int(steps))
            return self.contact_point()

    def set_head_motion(self, displacement: float, velocity: float) -> None:
        """Commands the pantograph head of a scenario with ``pantograph.head = "prescribed"`` (a
        pantograph simulated elsewhere): its displacement (m, upwards from its position at t = 0,
        where it presses the static uplift force) and velocity (m/s) at the end of the coming
        step. The contact force then follows from the penalty contact, solved with the catenary."""
        pantograph = self.scenario.data.get("pantograph", {})
        if pantograph.get("head") != "prescribed":
            raise ValueError(
                f"{self.scenario.name} does not prescribe its pantograph head: set pantograph.head = "
                "\"prescribed\" to drive the head from outside"
            )
        with self._lock:
            self._stepper.set_head_motion(float(displacement), float(velocity))

    def contact_point(self) -> ContactPoint:
        """The contact wire at the contact point now, without stepping."""
        with self._lock:
            return ContactPoint(*self._stepper.contact_point())

    def observe(self) -> dict[str, float | np.ndarray]:
        """Every output signal now (units as in ``catenary_rt.signals.SIGNALS``)."""
        with self._lock:
            return self._stepper.observe()

    def snapshot(self) -> Any:
        """The carried state now (a ``catenary_rt.State``: ``frame``, ``step_index``, ``time``,
        ``displacement``, ``velocity``, ``acceleration``; picklable)."""
        with self._lock:
            return self._stepper.snapshot()

    def restore(self, state: Any) -> None:
        """Continues from ``state``, a snapshot of a simulation of the same scenario (else
        ``StateError`` says what differs). Allocates nothing."""
        with self._lock:
            self._stepper.restore(state)

    def reset(self) -> None:
        """Back to the state at t = 0 (the prescribed force too). Allocates nothing."""
        with self._lock:
            self._stepper.reset()

    @property
    def dropper_switches(self) -> tuple[int, int]:
        """(dropper state switches, switches undone on the next step) so far."""
        return self._stepper.dropper_switches()
