"""catenary-rt: real-time finite-element railway catenary model.

    import catenary_rt as crt
    scenario = crt.Scenario.builtin("paper-linear-resting")
    result = crt.simulate(scenario)
    result.contact_point_displacement, result.time       # numpy arrays, SI units
"""

from importlib.metadata import PackageNotFoundError, version

from .contact import ContactStatistics, contact_statistics
from .elasticity import Elasticity, elasticity
from .errors import (
    CatenaryError,
    CatenaryWarning,
    InsufficientMemoryError,
    ModelError,
    ResultFormatError,
    ScenarioError,
    StateError,
    StepError,
)
from .records import Record, load_record
from .result import Result
from .scenario import TABLE_I_ENDS, Scenario, builtin_scenarios
from .simulate import simulate
from .stepping import ContactPoint, Simulation

try:
    __version__ = version("catenary-rt")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0"

__all__ = [
    "TABLE_I_ENDS",
    "CatenaryError",
    "CatenaryWarning",
    "ContactStatistics",
    "ContactPoint",
    "Elasticity",
    "InsufficientMemoryError",
    "ModelError",
    "Record",
    "ResultFormatError",
    "Result",
    "Scenario",
    "ScenarioError",
    "Simulation",
    "StateError",
    "StepError",
    "builtin_scenarios",
    "contact_statistics",
    "elasticity",
    "load_record",
    "simulate",
    "State",
]


def __getattr__(name: str):
    # The state type of Simulation.snapshot(), from the compiled core on first use (the package
    # imports without it).
    if name == "State":
        from ._native import core

        return core().State
    raise AttributeError(f"module 'catenary_rt' has no attribute {name!r}")
