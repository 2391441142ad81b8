"""Exceptions. Every message names the setting, the value and what is allowed.

- ``CatenaryError``: base of all of them.
- ``ScenarioError`` (``.key``): bad scenario syntax, unknown/missing keys, wrong types, out-of-range values.
- ``ModelError``: a valid scenario describing an impossible model (e.g. a dropper design that must push).
  - ``InsufficientMemoryError``: a run estimated to need more memory than the machine has available.
- ``StepError`` (``.step``, ``.time``, ``.result``): numerical blow-up; ``.result`` keeps what was computed.
"""

from ._core import CatenaryError, ModelError, ScenarioError, StepError
from ._core import MemoryError as InsufficientMemoryError


class CatenaryWarning(UserWarning):
    """A valid scenario with a setting worth a second look (speed near the wave speed, ...)."""


class ResultFormatError(CatenaryError):
    """A results file this version cannot read: another format version, or a missing part."""


__all__ = [
    "CatenaryError",
    "CatenaryWarning",
    "InsufficientMemoryError",
    "ModelError",
    "ResultFormatError",
    "ScenarioError",
    "StepError",
]
