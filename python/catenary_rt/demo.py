"""`make demo`: the seed paper's Table I catenary under 100 N at 60 m/s (linear droppers).

Prints the model size, step-time figures and the contact-point response, and writes
``out/demo.png``.
"""

from __future__ import annotations

import sys
from pathlib import Path

from .progress import TerminalProgress
from .scenario import Scenario
from .simulate import simulate

OUT = Path("out")


def main() -> int:
    scenario = Scenario.builtin("paper-linear-resting")
    with TerminalProgress(f"simulating {scenario.name}") as progress:
        result = simulate(scenario, progress=progress)
    s = result.summary()
    uplift = s["signals"]["contact_point_displacement"]
    print(f"scenario         {s['scenario']}: {scenario.description}")
    print(f"model            {s['dof']} DOF ({s['frame']} frame), {s['steps']} steps of {s['time_step_s'] * 1e3:g} ms")
    print(
        f"step time        median {s['step_time_us_median']:.0f} us, p99 {s['step_time_us_p99']:.0f} us "
        f"(budget at 400 Hz: 2500 us); {s['real_time_factor']:.2f}x real time"
    )
    print(f"contact point    uplift max {uplift['max'] * 1e3:.1f} mm, mean {uplift['mean'] * 1e3:.1f} mm")
    path = OUT / "demo.png"
    result.plot(path)
    print(f"plot             {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
