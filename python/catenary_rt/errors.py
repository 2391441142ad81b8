"""Exceptions. Every message names the setting, the value and what is allowed.

- ``CatenaryError``: base of all of them.
- ``ScenarioError`` (``.key``): bad scenario syntax, unknown/missing keys, wrong types, out-of-range values.
- ``ModelError``: a valid scenario describing an impossible model (e.g. a dropper design that must push).
- ``StepError`` (``.step``, ``.time``, ``.result``): numerical blow-up; ``.result`` keeps what was computed.
"""

from ._core import CatenaryError, ModelError, ScenarioError, StepError

__all__ = ["CatenaryError", "ModelError", "ScenarioError", "StepError"]
