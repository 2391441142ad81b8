"""Why the moving frame needs numerical dissipation: average-acceleration Newmark (the seed paper's
scheme) against variants of the model and against generalized-alpha, linear Table I catenary,
100 N at 60 m/s, 12 s.

Prints, and with ``--write`` puts into docs/moving-frame.md (between its "stability study"
markers), two tables:
- each variant's largest contact-point uplift per 2 s window, or the time it diverged;
- for each spectral radius rho_inf and domain, the RMS difference of the contact-point
  uplift to the resting-frame reference over 2-12 s (``compare.agreement``).

    python examples/ex06_moving_frame_stability.py           # both tables (seconds)
    python examples/ex06_moving_frame_stability.py --write   # ... and update docs/moving-frame.md
"""

from __future__ import annotations

import argparse
import re
import warnings
import numpy as np

import _generated
import catenary_rt as crt
from catenary_rt.compare import agreement

PAGE = _generated.DOCS / "moving-frame.md"
BLOCK = ("ex06_moving_frame_stability.py", "stability study")
DURATION = 12.0
WINDOW = (2.0, 12.0)
SIGNAL = {"outputs.signals": ["contact_point_displacement"], "integrator.duration": DURATION}
AVERAGE_ACCELERATION = {"integrator.scheme": "average_acceleration", "integrator.spectral_radius": None}
GAMMA = 0.55

#: The variants' base: three spans with Table I's ends (the paper presets' default before their long
#: absorbing layers), where average acceleration fails soonest.
THREE_SPANS = {**crt.TABLE_I_ENDS, "moving_frame.interior_length": 180.0}
GENERALIZED_ALPHA = {"integrator.scheme": "generalized_alpha", "integrator.spectral_radius": 0.7}
#: label -> overrides of paper-linear, average acceleration unless a scheme is named.
VARIANTS: dict[str, dict] = {
    "Table I, average acceleration": THREE_SPANS,
    "element 0.15 m (v dt = h: supports jump node to node)": {**THREE_SPANS, "mesh.target_element_length": 0.15},
    "element 0.29 m (incommensurate with v dt)": {**THREE_SPANS, "mesh.target_element_length": 0.29},
    "dropper stiffness / 10": {**THREE_SPANS, "catenary.droppers.stiffness": 10_000.0},
    "mast stiffness / 10": {**THREE_SPANS, "catenary.masts.stiffness": 5_000.0},
    "no sponge damping": {**THREE_SPANS, "moving_frame.trailing_sponge_damping": 0.0, "moving_frame.leading_sponge_damping": 0.0},
    "dt = 1 ms (the paper's workaround)": {**THREE_SPANS, "integrator.time_step": 0.001},
    f"Newmark gamma = {GAMMA}": {
        **THREE_SPANS, "integrator.scheme": "custom", "integrator.gamma": GAMMA, "integrator.beta": (GAMMA + 0.5) ** 2 / 4,
    },
    "generalized-alpha, rho_inf = 0.7": {**THREE_SPANS, **GENERALIZED_ALPHA},
    "the preset's domain (one span, 120 m layers of 0.5 m), average acceleration": {},
    "the preset's domain, generalized-alpha, rho_inf = 0.7 (the default)": GENERALIZED_ALPHA,
}
#: Columns of the spectral-radius table: Table I's ends at one to three spans, and the preset's domain.
DOMAINS = {f"{interior:g} m interior, Table I's ends": {**crt.TABLE_I_ENDS, "moving_frame.interior_length": interior}
           for interior in (60.0, 120.0, 180.0)} | {"the preset's domain": {}}
SPECTRAL_RADII = (1.0, 0.9, 0.8, 0.7, 0.6)


def run(overrides: dict) -> crt.Result:
    scenario = crt.Scenario.builtin("paper-linear").with_overrides({**SIGNAL, **overrides})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", crt.CatenaryWarning)  # the warning is what is being studied
        return crt.simulate(scenario, check=False, progress=False)


def windows_mm(result: crt.Result) -> list[float]:
    """Largest |uplift| (mm) in each 2 s window the run completed."""
    t, z = result.time, result.contact_point_displacement
    out = []
    for start in np.arange(0.0, DURATION, 2.0):
        inside = (t >= start) & (t < start + 2.0)
        if result.status == "complete" or (t.size and t[-1] >= start + 2.0):
            out.append(float(1e3 * np.max(np.abs(z[inside]))))
    return out


def diverged_at(result: crt.Result) -> float | None:
    if result.status != "diverged":
        return None
    return float(re.search(r"t = ([\d.]+) s", result.failure).group(1))


def study() -> dict:
    variants = {}
    for label, overrides in VARIANTS.items():
        r = run({**AVERAGE_ACCELERATION, **overrides} if "scheme" not in overrides else {**overrides})
        variants[label] = {"windows_mm": windows_mm(r), "diverged_at_s": diverged_at(r)}
    reference = crt.simulate(
        crt.Scenario.builtin("paper-linear-resting").with_overrides(SIGNAL), progress=False
    )
    radii = {}
    for rho in SPECTRAL_RADII:
        scheme = AVERAGE_ACCELERATION if rho == 1.0 else {"integrator.scheme": "generalized_alpha", "integrator.spectral_radius": rho}
        for domain, overrides in DOMAINS.items():
            r = run({**overrides, **scheme})
            cell = {"diverged_at_s": diverged_at(r)}
            if r.status == "complete":
                a = agreement(reference.time, reference.contact_point_displacement, r.contact_point_displacement, WINDOW)
                cell["rms_difference"] = a.relative_rms_difference
            radii[f"{rho:g} {domain}"] = cell
    return {"variants": variants, "spectral_radius": radii}


def markdown(results: dict) -> str:
    lines = [
        "| variant (linear, three-span interior with Table I's ends, average acceleration unless named) "
        "| max uplift per 2 s window (mm) |",
        "|---|---|",
    ]
    for label, row in results["variants"].items():
        cells = ", ".join(f"{w:.0f}" for w in row["windows_mm"])
        if row["diverged_at_s"] is not None:
            cells += f"{', ' if cells else ''}diverged at {row['diverged_at_s']:.2f} s"
        lines.append(f"| {label} | {cells} |")
    lines += [
        "",
        "| rho_inf | " + " | ".join(DOMAINS) + " |",
        "|---|" + "---|" * len(DOMAINS),
    ]
    for rho in SPECTRAL_RADII:
        cells = []
        for domain in DOMAINS:
            cell = results["spectral_radius"][f"{rho:g} {domain}"]
            if cell["diverged_at_s"] is not None:
                cells.append(f"diverged at {cell['diverged_at_s']:.2f} s")
            else:
                cells.append(f"{100 * cell['rms_difference']:.2f} %")
        name = f"{rho:g} (= average acceleration)" if rho == 1.0 else f"{rho:g}"
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines += [
        "",
        "(RMS difference of the contact-point uplift to the 34-span resting-frame reference over 2-12 s;",
        "divergence as detected by docs/theory.md section 8.)",
    ]
    return "\n".join(lines)


def main(write_page: bool = False) -> dict:
    results = study()
    table = markdown(results)
    print(table)
    if write_page:
        _generated.write(PAGE, *BLOCK, table)
    return results


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="update the generated block of docs/moving-frame.md")
    main(parser.parse_args().write)
