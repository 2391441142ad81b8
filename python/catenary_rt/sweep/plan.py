"""What a study runs: its dimensions and points, from a grid of varied keys, named cases, or random
samples, each point validated as a scenario before anything runs.

Value specs (the command line's ``--vary KEY=SPEC``, or Python values):
- ``55:97:8``: 8 values evenly from 55 to 97, both ends included (``numpy.linspace``);
- ``110,120``: these values (numbers, or TOML values such as ``true`` or ``"two_sided"``);
- with ``--samples N``, ``a:b`` is the uniform range ``[a, b)`` each sample draws from, and a list
  the values it draws among.
"""

from __future__ import annotations

import itertools
import json
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import ScenarioError
from ..scenario import Scenario

#: Most points one study may have: each point is a simulation and a row of the store, and every
#: point's scenario is built and validated in memory before anything runs: about 9 kB and 0.25 ms
#: a point (2000 points of paper-linear: 18 MB, 0.5 s), so 20 000 hold under 200 MB for 5 s, where
#: 10^8 took gigabytes and minutes with no output. A larger study is several stores.
MAX_POINTS = 20_000

#: The dimension of a study of random samples, or of named cases.
SAMPLE_DIMENSION = "sample"
CASE_DIMENSION = "case"


@dataclass(frozen=True)
class Point:
    """One run of the study: its index along every dimension and its scenario overrides."""

    index: tuple[int, ...]
    overrides: dict[str, Any]


@dataclass
class Plan:
    """The study's dimensions (name -> coordinate values) and its points, in C order."""

    dimensions: dict[str, list]
    points: list[Point]
    #: Coordinates along a dimension that are not dimensions themselves (random samples: each
    #: varied key's value per sample), name -> (dimension, values).
    coordinates: dict[str, tuple[str, list]] = field(default_factory=dict)

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(v) for v in self.dimensions.values())

    def describe(self) -> str:
        """The plan as JSON text: equal plans, equal text (what a store is checked against)."""
        return json.dumps({"dimensions": self.dimensions, "coordinates": self.coordinates}, sort_keys=True)


def _toml_scalar(text: str) -> Any:
    """A value of a spec list: a number if it reads as one, else a TOML value, else the text."""
    text = text.strip()
    try:
        number = float(text)
        return int(number) if number.is_integer() and "." not in text and "e" not in text.lower() else number
    except ValueError:
        pass
    import tomllib

    try:
        return tomllib.loads(f"v = {text}")["v"]
    except (tomllib.TOMLDecodeError, RecursionError):  # the scenario's own check then names the key
        return text


def parse_spec(spec: str, sampled: bool = False) -> tuple[str, Any]:
    """``KEY=SPEC`` -> (key, values): a list of values, or with ``sampled`` a (low, high) range."""
    key, sep, values = spec.partition("=")
    key = key.strip()
    if not sep or not key or not values.strip():
        raise ValueError(f"--vary {spec!r}: expected KEY=SPEC, like load.speed=55:97:8 or pantograph.count=1,2")
    if len(values) > 1_000_000:
        raise ValueError(f"--vary {key}: {len(values)} characters of values: allowed <= 1000000")
    if ":" in values and not values.strip().startswith(("[", '"', "'")):
        parts = values.split(":")
        try:
            numbers = [float(p) for p in parts]
        except ValueError:
            raise ValueError(f"--vary {spec!r}: a range is START:STOP:COUNT with numbers") from None
        if sampled:
            if len(numbers) != 2 or not numbers[0] < numbers[1] or not all(np.isfinite(numbers)):
                raise ValueError(f"--vary {spec!r}: with --samples a range is LOW:HIGH with LOW < HIGH")
            return key, (numbers[0], numbers[1])
        if len(numbers) != 3 or numbers[2] < 1 or not float(numbers[2]).is_integer():
            raise ValueError(f"--vary {spec!r}: a range is START:STOP:COUNT, COUNT a whole number >= 1")
        if not all(np.isfinite(numbers)) or numbers[2] > MAX_POINTS:
            raise ValueError(f"--vary {spec!r}: START and STOP finite, COUNT 1 ..= {MAX_POINTS} (the most points a study has)")
        return key, [float(v) for v in np.linspace(numbers[0], numbers[1], int(numbers[2]))]
    return key, [_toml_scalar(v) for v in values.split(",")]


def grid(vary: dict[str, list]) -> Plan:
    """Every combination of the values of every key (the first key varies slowest)."""
    if not vary:
        raise ValueError("nothing to vary: give at least one key and its values")
    dimensions = {key: list(values) for key, values in vary.items()}
    for key, values in dimensions.items():
        if not values:
            raise ValueError(f"{key}: no values to vary over")
        if len(set(map(repr, values))) != len(values):
            raise ValueError(f"{key}: a value is repeated in {values}")
    count = int(np.prod([len(v) for v in dimensions.values()], dtype=object))
    if count > MAX_POINTS:
        raise ValueError(f"the grid has {count} points: allowed <= {MAX_POINTS}; split the study into several stores")
    points = [
        Point(index, {key: dimensions[key][i] for key, i in zip(dimensions, index)})
        for index in itertools.product(*(range(len(v)) for v in dimensions.values()))
    ]
    return Plan(dimensions, points)


def cases(named: dict[str, dict[str, Any]]) -> Plan:
    """Named sets of overrides, one point each, along the dimension ``case``."""
    if not named:
        raise ValueError("no cases given")
    labels = list(named)
    return Plan({CASE_DIMENSION: labels}, [Point((i,), dict(named[label])) for i, label in enumerate(labels)])


def samples(vary: dict[str, Any], count: int, seed: int) -> Plan:
    """``count`` random points: each key uniform in its (low, high) range, or drawn among its list
    of values, with numpy's PCG64 seeded by ``seed`` (the same seed, the same points)."""
    if not 1 <= count <= MAX_POINTS:
        raise ValueError(f"--samples {count} is out of range: allowed 1 ..= {MAX_POINTS}")
    if not vary:
        raise ValueError("nothing to vary: give at least one key and its range or values")
    rng = np.random.default_rng(seed)
    drawn: dict[str, list] = {}
    for key, spec in vary.items():
        if isinstance(spec, tuple):
            drawn[key] = [float(v) for v in rng.uniform(spec[0], spec[1], count)]
        else:
            drawn[key] = [spec[int(i)] for i in rng.integers(0, len(spec), count)]
    points = [Point((i,), {key: drawn[key][i] for key in drawn}) for i in range(count)]
    coordinates = {key: (SAMPLE_DIMENSION, values) for key, values in drawn.items()}
    return Plan({SAMPLE_DIMENSION: list(range(count))}, points, coordinates)


def validate(base: Scenario, plan: Plan) -> list[Scenario]:
    """Every point's scenario, or a ScenarioError naming the first bad point and its key."""
    scenarios = []
    for point in plan.points:
        try:
            scenarios.append(base.with_overrides(point.overrides))
        except ScenarioError as err:
            where = ", ".join(f"{k} = {v!r}" for k, v in point.overrides.items())
            named = ScenarioError(f"sweep point ({where}): {err}")
            named.key = getattr(err, "key", "")
            raise named from err
    return scenarios


def parse_specs(specs: list[str], sampled: bool = False) -> dict[str, Any]:
    """Every ``--vary KEY=SPEC``, key -> values; a key varied twice is refused (not dropped)."""
    vary: dict[str, Any] = {}
    for spec in specs:
        key, values = parse_spec(spec, sampled)
        if key in vary:
            raise ValueError(f"--vary {key}: the key is varied twice; give all its values in one --vary")
        vary[key] = values
    return vary
