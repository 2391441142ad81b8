"""Shared fixtures: short versions of the paper scenarios that run in well under a second."""

import os
import sys
from pathlib import Path

import pytest

import catenary_rt as crt

# The command line under test is the one installed beside this interpreter (the project's virtual
# environment), whether or not that environment is activated.
os.environ["PATH"] = str(Path(sys.executable).parent) + os.pathsep + os.environ.get("PATH", "")

#: 5 spans (about 4000 DOF), load from the second mast, 0.5 s (200 steps).
SHORT = {"catenary.spans": 5, "load.start_position": 60.0, "integrator.duration": 0.5}


@pytest.fixture
def short_linear() -> crt.Scenario:
    return crt.Scenario.builtin("paper-linear-resting").with_overrides(SHORT)


@pytest.fixture
def short_nonlinear() -> crt.Scenario:
    return crt.Scenario.builtin("paper-nonlinear-resting").with_overrides(SHORT)
