"""The parameter schema: one description per field, validation, flat mappings."""

from __future__ import annotations

import inspect
import math
from dataclasses import dataclass, field

import pytest

from clearnav.control import CONTROLLER_PARAMS, ControllerChoice
from clearnav.errors import ParameterError
from clearnav.grid import ClearanceParams
from clearnav.params import FLOAT_LIMIT, check, from_mapping, param, specs, to_mapping
from clearnav.planning import GridPlanner, PenaltyParams, SearchParams, astar, clearance_astar
from clearnav.robot import DiffDriveLimits, RobotParams
from clearnav.sim import SimParams

ALL = (SearchParams, PenaltyParams, ClearanceParams, RobotParams, DiffDriveLimits, SimParams,
       ControllerChoice, *CONTROLLER_PARAMS.values())  # fmt: skip


@dataclass(frozen=True, kw_only=True)
class Inner:
    gain: float = param(1.0, gt=0.0, le=2.0, help="a gain")

    def __post_init__(self) -> None:
        check(self)


@dataclass(frozen=True, kw_only=True)
class Outer:
    size_m: float = param(0.5, unit="m", ge=0.0, public="size", help="a size")
    count: int = param(3, ge=1, help="a count")
    on: bool = param(True, help="a switch")
    mode: str = param("a", choices=("a", "b"), help="a mode")
    limit: int | None = param(None, ge=1, help="a limit", none_means="no limit")
    inner: Inner = field(default_factory=Inner)

    def __post_init__(self) -> None:
        check(self)


def test_nested_fields_are_flattened_and_round_trip() -> None:
    assert [s.public for s in specs(Outer)] == ["size", "count", "on", "mode", "limit", "gain"]
    obj = from_mapping(Outer, {"size": 2, "gain": 1.5, "limit": 7})
    assert obj == Outer(size_m=2.0, inner=Inner(gain=1.5), limit=7)
    assert isinstance(obj.size_m, float)
    assert from_mapping(Outer, to_mapping(obj)) == obj


@pytest.mark.parametrize(
    ("values", "fragment"),
    [
        ({"size": -1}, "size (size_m) must be >= 0, got -1"),
        ({"size": math.nan}, "must be a finite number"),
        ({"size": "big"}, "must be a number"),
        ({"size": True}, "must be a number"),
        ({"count": 2.5}, "count must be an integer"),
        ({"count": 0}, "count must be >= 1"),
        ({"on": "yes"}, "on must be true or false"),
        ({"mode": "c"}, "mode must be one of 'a', 'b'"),
        ({"limit": 0}, "limit must be >= 1"),
        ({"gain": 3.0}, "gain must be in (0, 2]"),
        ({"size": 1e300}, "beyond"),
        ({"sise": 1}, "unknown parameter 'sise'"),
    ],
)
def test_bad_values_name_the_field_the_value_and_the_rule(values: dict, fragment: str) -> None:
    with pytest.raises(ParameterError) as info:
        from_mapping(Outer, values, source="robot.yaml")
    assert fragment in str(info.value) and str(info.value).startswith("robot.yaml: ")


@pytest.mark.parametrize("cls", ALL)
def test_every_parameter_class_is_fully_described(cls: type) -> None:
    for spec in specs(cls):
        assert spec.help, spec.name
        assert (
            spec.describe().endswith(f"default: {spec.none_means}" if spec.default is None else "")
            or "default: " in spec.describe()
        )
        if spec.kind == "float":
            # A unit in the name says the unit of the value (radius_m, dt_s, ...).
            suffix = spec.name.rsplit("_", 1)[-1]
            if suffix in ("m", "s", "mps", "radps", "rad", "mps2", "radps2"):
                assert spec.unit, spec.name
    assert from_mapping(cls, {}) == cls()  # the defaults satisfy their own rules
    assert from_mapping(cls, to_mapping(cls())) == cls()


def test_huge_lambda_is_refused_not_turned_into_inf() -> None:
    with pytest.raises(ParameterError, match="lambda"):
        PenaltyParams(weight=1e308)
    with pytest.raises(ParameterError, match="lambda"):
        clearance_astar([[False, False]], (0, 0), (1, 0), weight=1e308)
    assert FLOAT_LIMIT >= 1e6


def test_the_python_api_defaults_are_the_schema_defaults() -> None:
    search, penalty = SearchParams(), PenaltyParams()
    for fn in (astar, clearance_astar, GridPlanner):
        sig = inspect.signature(fn).parameters
        assert sig["connectivity"].default == search.connectivity
        assert sig["corner_cutting"].default == search.corner_cutting
    sig = inspect.signature(clearance_astar).parameters
    assert sig["weight"].default == penalty.weight and sig["penalty"].default == penalty.penalty


def test_a_field_without_a_schema_is_a_programming_error() -> None:
    @dataclass(frozen=True)
    class Bare:
        x: float = 1.0

    with pytest.raises(TypeError, match=r"not declared with clearnav\.params\.param"):
        list(specs(Bare))
