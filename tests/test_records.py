"""clearnav._records: dataclass records as plain, JSON-ready dicts."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from enum import Enum

import numpy as np
import pytest

from clearnav._records import plain, record


class Status(Enum):
    FOUND = "found"
    NO_PATH = "no_path"


@dataclass(frozen=True)
class Pair:
    index: int
    start: tuple[int, int]


@dataclass(frozen=True)
class Shown:
    """A nested record with its own JSON shape."""

    secret: int

    def as_dict(self) -> dict[str, object]:
        return {"shown": True}


@dataclass(frozen=True)
class Row:
    planner: str
    weight: float | None
    status: Status
    pair: Pair
    path: tuple[tuple[int, int], ...] = ((0, 0), (1, 1))
    tags: list[str] = field(default_factory=lambda: ["a"])


ROW = Row("astar", None, Status.FOUND, Pair(3, (4, 5)))


def test_fields_in_declaration_order_with_tuples_as_lists() -> None:
    assert record(ROW) == {
        "planner": "astar",
        "weight": None,
        "status": "found",
        "pair": {"index": 3, "start": [4, 5]},
        "path": [[0, 0], [1, 1]],
        "tags": ["a"],
    }
    assert list(record(ROW)) == ["planner", "weight", "status", "pair", "path", "tags"]


def test_the_result_is_plain_json() -> None:
    assert json.loads(json.dumps(record(ROW))) == record(ROW)


def test_enum_members_become_their_values() -> None:
    assert record(Row("astar", 1.0, Status.NO_PATH, Pair(0, (0, 0))))["status"] == "no_path"


def test_nested_dataclass_uses_its_own_as_dict_when_it_has_one() -> None:
    @dataclass
    class Outer:
        inner: Shown
        many: tuple[Shown, ...]

    assert record(Outer(Shown(1), (Shown(2),))) == {
        "inner": {"shown": True},
        "many": [{"shown": True}],
    }


def test_rename_keeps_the_fields_place() -> None:
    out = record(ROW, rename={"weight": "lambda"})
    assert list(out)[:3] == ["planner", "lambda", "status"]
    assert out["lambda"] is None


def test_drop_leaves_fields_out() -> None:
    assert list(record(ROW, drop=("pair", "path", "tags"))) == ["planner", "weight", "status"]


def test_extra_keys_come_after_the_fields_and_are_made_plain() -> None:
    out = record(ROW, drop=("path", "tags"), extra={"id": "x:0", "goal": (1, 2)})
    assert list(out) == ["planner", "weight", "status", "pair", "id", "goal"]
    assert out["goal"] == [1, 2]


def test_order_moves_keys_to_the_front() -> None:
    out = record(ROW, drop=("tags",), extra={"id": "x:0"}, order=("id", "status"))
    assert list(out) == ["id", "status", "planner", "weight", "pair", "path"]


def test_flattening_a_nested_record_through_extra() -> None:
    pair = record(ROW.pair, rename={"index": "pair"})
    out = record(ROW, drop=("pair", "path", "tags"), extra=pair, order=("pair", "planner"))
    assert out == {
        "pair": 3,
        "planner": "astar",
        "weight": None,
        "status": "found",
        "start": [4, 5],
    }
    assert list(out) == ["pair", "planner", "weight", "status", "start"]


def test_numpy_scalars_and_arrays_become_python_values() -> None:
    @dataclass
    class Numbers:
        count: np.int64
        mean: np.float32
        ok: np.bool_
        cells: np.ndarray

    out = record(Numbers(np.int64(7), np.float32(0.5), np.bool_(True), np.arange(4).reshape(2, 2)))
    assert out == {"count": 7, "mean": 0.5, "ok": True, "cells": [[0, 1], [2, 3]]}
    assert [type(v) for v in out.values()] == [int, float, bool, list]
    assert type(out["cells"][0][0]) is int  # type: ignore[index]  # a list of lists here


def test_plain_converts_containers_recursively() -> None:
    assert plain({"a": (np.float64(1.5), Status.FOUND)}) == {"a": [1.5, "found"]}
    assert plain("text") == "text"


@pytest.mark.parametrize("obj", [{"planner": "astar"}, (1, 2), "row", None, Row])
def test_a_non_dataclass_instance_is_refused(obj: object) -> None:
    with pytest.raises(TypeError, match="dataclass instance"):
        record(obj)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"rename": {"wieght": "lambda"}}, "no field 'wieght'"),
        ({"drop": ("paths",)}, "no field 'paths'"),
        ({"rename": {"weight": "planner"}}, "share the key 'planner'"),
        ({"extra": {"status": "x"}}, "share the key 'status'"),
        ({"order": ("id",)}, "order must name distinct keys"),
        ({"order": ("planner", "planner")}, "order must name distinct keys"),
    ],
)
def test_mistakes_in_the_options_are_refused(options: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        record(ROW, **options)  # type: ignore[arg-type]  # each case passes one option


def test_the_rosmap_config_record_carries_the_clearance_model() -> None:
    from clearnav.bench.rosmap import RosmapBenchConfig
    from clearnav.grid import ClearanceParams

    out = RosmapBenchConfig(pairs=2, clearance=ClearanceParams(border="open")).as_dict()
    assert list(out) == [
        "pairs", "seed", "min_distance_m", "robot_radius_m", "safe_margin_m", "planners",
        "lambdas", "penalty", "clearance", "unknown", "border", "safety_margin", "d_min",
    ]  # fmt: skip
    assert out["border"] == "open"
    assert out["planners"] == ["astar", "clearance-astar"]
