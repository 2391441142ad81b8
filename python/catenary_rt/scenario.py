"""Scenarios: TOML files or built-in names, validated by the Rust schema (the only definition)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ._native import core
from .errors import ScenarioError


#: Overrides that give a moving-frame scenario the seed paper's Table I domain ends: each key back
#: to the schema's default (a 24 m sponge pair on the interior's elements, supports to the ends,
#: clamped), where the paper presets now have long absorbing layers (docs/moving-frame.md,
#: "Domain ends"). For comparison with the seed paper and with the earlier default.
TABLE_I_ENDS: dict[str, None] = {
    f"moving_frame.{key}": None
    for key in ("sponge_length", "sponge_element_length", "bare_length", "fade_length", "trailing_sponge_damping",
                "trailing_sponge_exponent", "leading_sponge_damping", "leading_sponge_exponent", "sponge_variant",
                "end_condition")
}


def pantograph_distances(data: dict) -> list[float]:
    """Each pantograph's distance behind the leading one (m), leading first, from a scenario's
    data: ``pantograph.trailing``'s distances, or ``count`` of them ``spacing`` apart; empty
    without a ``[pantograph]``."""
    pantograph = data.get("pantograph")
    if pantograph is None:
        return []
    trailing = pantograph.get("trailing") or []
    if trailing:
        return [0.0] + [float(t["distance"]) for t in trailing]
    spacing = float(pantograph.get("spacing", 0.0))
    return [j * spacing for j in range(int(pantograph.get("count", 1)))]


def builtin_scenarios() -> dict[str, str]:
    """Built-in scenario names with their one-line descriptions."""
    return {name: Scenario.builtin(name).description for name in core().builtin_names()}


def _toml_value(key: str, value: Any) -> str:
    """A Python value (number, str, bool, list, dict, numpy scalar or array) as TOML value text."""
    if hasattr(value, "tolist"):  # numpy scalars and arrays
        value = value.tolist()
    if isinstance(value, float) and not math.isfinite(value):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    try:
        text = json.dumps(value, ensure_ascii=False, allow_nan=False)
    except (TypeError, ValueError) as err:
        error = ScenarioError(f"{key}: {value!r} is not a scenario value ({err})")
        error.key = key
        raise error from None
    return core().toml_value_from_json(text)


@dataclass(frozen=True)
class Scenario:
    """A validated scenario. ``text`` is the TOML it came from; ``toml`` the normalised TOML."""

    text: str
    overrides: tuple[tuple[str, str], ...] = ()
    source: str = "<text>"
    toml: str = field(init=False)
    data: dict = field(init=False, repr=False)

    def __post_init__(self) -> None:
        normalized, as_json = core().normalize_scenario(self.text, list(self.overrides))
        object.__setattr__(self, "toml", normalized)
        object.__setattr__(self, "data", json.loads(as_json))

    @classmethod
    def builtin(cls, name: str) -> Scenario:
        """A built-in scenario by name (:func:`builtin_scenarios` lists them); ``ScenarioError`` otherwise."""
        return cls(core().builtin_text(name), source=f"builtin:{name}")

    @classmethod
    def load(cls, path: str | Path) -> Scenario:
        """A scenario TOML file (UTF-8), validated; its keys: docs/scenario-reference.md."""
        from .profile import profile_overrides

        path = Path(path)
        if path.is_dir():
            raise ScenarioError(f"cannot read {path}: is a directory; name a scenario file (TOML)")
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError as err:
            raise ScenarioError(f"cannot read {path}: not UTF-8 text (byte {err.start}: {err.reason}); a scenario is "
                                f"a TOML text file, saved as UTF-8") from None
        inline = profile_overrides(text, path.parent)  # an irregularity profile file, read here
        extra = tuple((k, "" if v is None else _toml_value(k, v)) for k, v in inline.items())
        return cls(text, extra, source=str(path))

    @classmethod
    def from_toml(cls, text: str) -> Scenario:
        """A scenario from TOML text, validated."""
        return cls(text)

    @classmethod
    def resolve(cls, name_or_path: str) -> Scenario:
        """A file path if one exists there, else a built-in scenario name."""
        path = Path(name_or_path)
        if path.is_file():
            return cls.load(path)
        return cls.builtin(name_or_path)

    def with_overrides(self, overrides: dict[str, Any] | None = None, **dotted: Any) -> Scenario:
        """A copy with dotted keys set to Python values: numbers, strings, booleans, lists and dicts
        (a table, or a list of them for ``pantograph.stages``); ``None`` removes the key::

            s.with_overrides({"integrator.duration": 2.0, "integrator.scheme": "damped",
                              "outputs.signals": ["contact_force"],
                              "catenary.steady_arm": {"mass": 0.2, "stiffness": 0.0}})

        Keyword arguments are the same for keys without dots. The command line's ``--set KEY=VALUE``
        takes TOML text instead: :meth:`with_toml_overrides`."""
        items = dict(overrides or {}, **dotted)
        extra = tuple((k, "" if v is None else _toml_value(k, v)) for k, v in items.items())
        return Scenario(self.text, self.overrides + extra, self.source)

    def with_toml_overrides(self, overrides: dict[str, str]) -> Scenario:
        """A copy with dotted keys set to TOML value text (``"2.0"``, ``'"damped"'``, ``"[1, 2]"``;
        a bare word such as ``damped`` is that string; an empty text removes the key), as the
        command line's ``--set`` gives them."""
        return Scenario(self.text, self.overrides + tuple(overrides.items()), self.source)

    def save(self, path: str | Path, *, overwrite: bool = False) -> Path:
        """Writes the normalised TOML (every default filled in) to ``path``; an existing file is
        replaced only with ``overwrite``."""
        path = Path(path)
        if path.exists() and not overwrite:
            raise FileExistsError(f"{path} exists; pass overwrite=True to replace it")
        from .outputs import replaced_when_complete

        with replaced_when_complete(path) as partial:
            partial.write_text(self.toml, encoding="utf-8")
        return path

    @property
    def name(self) -> str:
        """The scenario's short identifier (``name``; empty if not given)."""
        return self.data.get("name", "")

    @property
    def description(self) -> str:
        """The scenario's one-line description."""
        return self.data.get("description", "")

    @property
    def frame(self) -> str:
        """``"resting"`` or ``"moving"``: the coordinates the catenary is simulated in."""
        return self.data["frame"]

    @property
    def time_step(self) -> float:
        """Integrator time step (s)."""
        return float(self.data["integrator"]["time_step"])

    @property
    def duration(self) -> float:
        """Simulated time (s)."""
        return float(self.data["integrator"]["duration"])
