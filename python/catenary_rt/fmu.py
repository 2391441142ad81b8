"""The real-time model as a co-simulation FMU for Linux x86-64, FMI 3.0 or 2.0 (docs/fmu.md).

``export_fmu(scenario, "line.fmu")`` writes ``modelDescription.xml`` (generated in Rust from the
FMU's variable table), the FMU binary (``catenary_rt.so``, built by ``make install`` from
``crates/catenary-fmu``) and the scenario in ``resources/``. The inputs are chosen at export: the
pantograph's contact force (``inputs="force"``), or its head displacement and velocity
(``inputs="head_motion"``, the model computing the contact force with the scenario's contact
stiffness).
"""

from __future__ import annotations

import os
import zipfile
from pathlib import Path
from typing import Literal

from ._native import core
from .outputs import new_file_beside
from .scenario import Scenario

#: The FMU binary inside the installed package (copied there by ``make install`` / ``make wheel``).
BINARY = Path(__file__).parent / "_fmu" / "catenary_rt.so"
#: Where each FMI version looks for the Linux x86-64 binary inside the FMU.
PLATFORM_DIRECTORY = {3: "binaries/x86_64-linux", 2: "binaries/linux64"}

Inputs = Literal["force", "head_motion"]


def export_fmu(
    scenario: Scenario | str,
    path: str | Path,
    *,
    fmi: Literal[2, 3] = 3,
    inputs: Inputs = "force",
    overwrite: bool = False,
) -> Path:
    """Writes a co-simulation FMU of ``scenario`` (a Scenario, a file or a built-in name) to ``path``.

    Raises ValueError for a scenario the FMU cannot run (head-motion inputs without a
    ``[pantograph]``; ScenarioError, a ValueError, for the scenario's own checks) and for an
    unknown ``fmi`` or ``inputs``,
    FileExistsError for an existing ``path`` without ``overwrite``, and FileNotFoundError when the
    package was built without the FMU binary.
    """
    if isinstance(scenario, str):
        scenario = Scenario.resolve(scenario)
    if fmi not in PLATFORM_DIRECTORY:
        raise ValueError(f"fmi = {fmi!r}: 3 (FMI 3.0) or 2 (FMI 2.0)")
    if inputs not in ("force", "head_motion"):
        raise ValueError(f"inputs = {inputs!r}: 'force' or 'head_motion'")
    path = Path(path)
    if path.exists() and not overwrite:
        raise FileExistsError(f"{path} exists (overwrite=True, or --force on the command line, replaces it)")
    if not BINARY.is_file():
        raise FileNotFoundError(
            f"the FMU binary {BINARY} is missing: `make install` builds it (crates/catenary-fmu), "
            "and wheels made by `make wheel` carry it"
        )
    description, scenario_toml, options = core().fmu_files(scenario.toml, inputs, fmi)
    # Written next to the target and renamed into place: a failed export leaves no partial FMU. The
    # scratch file is created as any file is (the umask's permissions: mkstemp's 0600 made the FMU
    # unreadable to a colleague or a co-simulation server running as another user).
    scratch = new_file_beside(path, ".tmp")
    try:
        with zipfile.ZipFile(scratch, "w", compression=zipfile.ZIP_DEFLATED) as fmu:
            fmu.writestr("modelDescription.xml", description)
            fmu.write(BINARY, f"{PLATFORM_DIRECTORY[fmi]}/catenary_rt.so")
            fmu.writestr("resources/scenario.toml", scenario_toml)
            fmu.writestr("resources/export.toml", options)
        os.replace(scratch, path)
    finally:
        if os.path.exists(scratch):
            os.unlink(scratch)
    return path


def variables_markdown() -> str:
    """The FMU's variables as the Markdown table of docs/fmu.md (generated from the Rust table the
    FMU and its modelDescription.xml are made from)."""
    lines = ["| value reference | name | causality | unit | inputs | meaning |", "|---:|---|---|---|---|---|"]
    for reference, name, causality, unit, description, mode in core().fmu_variables():
        carried = {"": "both", "force": "force", "head_motion": "head motion"}[mode]
        if name == "time":
            carried = "both (FMI 3.0 only)"
        lines.append(f"| {reference} | `{name}` | {causality} | {unit or '-'} | {carried} | {description} |")
    return "\n".join(lines) + "\n"
