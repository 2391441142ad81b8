"""Exceptions. Every message names the setting, the value and what is allowed. Defined here, in
Python, so that they exist (and can be caught) without the compiled core; the core raises these
very classes.

- ``CatenaryError``: base of all of them.
- ``ScenarioError`` (``.key``): bad scenario syntax, unknown/missing keys, wrong types, out-of-range values.
- ``ModelError``: a valid scenario describing an impossible model (e.g. a dropper design that must push).
  - ``InsufficientMemoryError``: a run estimated to need more memory than the machine has available.
- ``StepError`` (``.step``, ``.time``, ``.result``): numerical blow-up; ``.result`` keeps what was computed.
- ``StateError``: a simulation state restored into a simulation of another model, or bytes that are not a state.
- ``ResultFormatError``: a results file this version cannot read.
"""


class CatenaryError(Exception):
    """Base of every catenary-rt error."""


class ScenarioError(CatenaryError, ValueError):
    """A scenario that cannot be used; ``.key`` names the setting."""

    key: str = ""


class ModelError(CatenaryError):
    """A valid scenario describing a model that cannot be built."""


class InsufficientMemoryError(ModelError, MemoryError):
    """A run that needs more memory than the machine has; the message says what to reduce."""


class StepError(CatenaryError):
    """A time step failed (numerical or physical blow-up); ``.step`` and ``.time`` say where, and
    ``.result`` (set by ``simulate``) holds what was computed up to it."""

    step: int = 0
    time: float = 0.0


class StateError(CatenaryError, ValueError):
    """A state that does not fit the simulation it is restored into (another frame, another mesh,
    another number of pantographs), or bytes that are not a state of this version."""


class ResultFormatError(CatenaryError):
    """A results file this version cannot read: another format version, or a missing part."""


class CatenaryWarning(UserWarning):
    """A valid scenario with a setting worth a second look (speed near the wave speed, ...)."""


__all__ = [
    "CatenaryError",
    "CatenaryWarning",
    "InsufficientMemoryError",
    "ModelError",
    "ResultFormatError",
    "ScenarioError",
    "StateError",
    "StepError",
]
