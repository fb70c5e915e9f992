"""Batch specs: what is checked on the client before anything runs, and how tasks are cut."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

pytest.importorskip(
    "pyarrow", reason="the batch extra is not installed (pip install clearnav[batch])"
)

from clearnav.batch.spec import load_spec, spec_of  # after the skip guard
from clearnav.errors import ParameterError

BASE: dict[str, Any] = {
    "maps": ["scenario:corridor", "scenario:doorway"],
    "queries": {"random": {"count": 10, "seed": 1}},
    "configurations": [{"id": "a", "planner": "astar"}, {"id": "c", "lambda": 4}],
}


def test_tasks_cover_every_map_configuration_and_chunk_once(tmp_path: Path) -> None:
    spec = spec_of({**BASE, "chunk_size": 4}, base=tmp_path)
    tasks = spec.tasks()
    assert len(tasks) == 2 * 2 * 3  # 10 queries in chunks of 4, 4, 2
    assert [t.size for t in tasks[:3]] == [4, 4, 2] and spec.total_queries == 40
    assert len({t.key for t in tasks}) == len(tasks)
    assert tasks[0].key == "map=corridor/config=a/part-00000.parquet"
    assert spec.digest == spec_of({**BASE, "chunk_size": 4}, base=tmp_path).digest
    assert spec.digest != spec_of({**BASE, "chunk_size": 5}, base=tmp_path).digest


def test_a_query_file_and_scen_files_become_queries(tmp_path: Path) -> None:
    (tmp_path / "q.csv").write_text("map,start_x,start_y,goal_x,goal_y,query_id\n"
                                    "corridor,10,10,20,20,first\ncorridor,5,5,6,6,second\n")  # fmt: skip
    spec = spec_of({**BASE, "maps": ["scenario:corridor"], "queries": {"file": "q.csv"}},
                   base=tmp_path)  # fmt: skip
    assert [(q.id, q.start, q.goal) for q in spec.queries["corridor"]] == [
        ("first", (10, 10), (20, 20)), ("second", (5, 5), (6, 6))]  # fmt: skip
    (tmp_path / "m.map").write_text("type octile\nheight 2\nwidth 3\nmap\n...\n...\n")
    (tmp_path / "m.map.scen").write_text("version 1\n0\tm.map\t3\t2\t0\t0\t2\t1\t2.41421356\n")
    spec = spec_of({**BASE, "maps": ["m.map"], "queries": {"scen": "auto"}}, base=tmp_path)
    (q,) = spec.queries["m"]
    assert (q.id, q.start, q.goal, q.optimal_length) == ("m.map:0", (0, 0), (2, 1), 2.41421356)
    # A .scen list names its maps itself.
    spec = spec_of({k: v for k, v in BASE.items() if k != "maps"} | {"queries": {"scen": ["*.scen"]}},
                   base=tmp_path)  # fmt: skip
    assert [m.id for m in spec.maps] == ["m"]


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"colour": 1}, r"unknown key 'colour'"),
        ({"configurations": [{"id": "x", "lamda": 3}]}, r"configuration 'x': unknown parameter 'lamda'"),
        ({"configurations": [{"id": "x", "lambda": -1}]}, r"configuration 'x'.*lambda"),
        ({"configurations": [{"id": "a"}, {"id": "a"}]}, r"ids must be unique, \['a'\] repeat"),
        ({"configurations": [{"id": "a/b"}]}, r"configuration id 'a/b' must be"),
        ({"configurations": [{"compat": "seed"}]}, r"compat is not supported"),
        ({"chunk_size": 0}, r"chunk_size must be an integer in 1\.\.1000000, got 0"),
        ({"maps": ["scenario:nowhere"]}, r"unknown scenario 'scenario:nowhere'"),
        ({"maps": ["nothing-*.map"]}, r"map entry 'nothing-\*\.map' matches no file"),
        ({"queries": {"random": {"count": 0}}}, r"count must be an integer >= 1, got 0"),
        ({"queries": {"grid": 3}}, r"queries must be scen, file or random, got 'grid'"),
        ({"queries": {"file": "missing.csv"}}, r"query file .*missing\.csv"),
    ],
)  # fmt: skip
def test_bad_specs_are_refused_with_the_place_and_the_rule(
    tmp_path: Path, change: dict[str, Any], message: str
) -> None:
    with pytest.raises(ParameterError, match=message):
        spec_of({**BASE, **change}, base=tmp_path)


def test_a_query_file_without_its_columns_or_with_a_stray_map_is_refused(tmp_path: Path) -> None:
    (tmp_path / "q.csv").write_text("map,start_x,start_y\ncorridor,1,1\n")
    with pytest.raises(ParameterError, match=r"lacks columns \['goal_x', 'goal_y'\]"):
        spec_of({**BASE, "queries": {"file": "q.csv"}}, base=tmp_path)
    (tmp_path / "q.csv").write_text("map,start_x,start_y,goal_x,goal_y\nelsewhere,1,1,2,2\n")
    with pytest.raises(ParameterError, match=r"row 0: map 'elsewhere' is not one of"):
        spec_of({**BASE, "queries": {"file": "q.csv"}}, base=tmp_path)


def test_an_unreadable_or_malformed_file_is_refused(tmp_path: Path) -> None:
    with pytest.raises(ParameterError, match=r"cannot read it"):
        load_spec(tmp_path / "none.yaml")
    (tmp_path / "bad.yaml").write_text("maps: [\n")
    with pytest.raises(ParameterError, match=r"is not valid YAML"):
        load_spec(tmp_path / "bad.yaml")
    (tmp_path / "list.yaml").write_text("- 1\n")
    with pytest.raises(ParameterError, match=r"must be a mapping"):
        load_spec(tmp_path / "list.yaml")


def test_list_values_sweep_every_combination(tmp_path: Path) -> None:
    spec = spec_of({**BASE, "configurations": [
        {"id": "clr", "lambda": [2, 8.5], "penalty": ["path", "inflation"]},
        {"id": "astar", "planner": "astar"}]}, base=tmp_path)  # fmt: skip
    assert [(c.id, c.params.get("lambda"), c.params.get("penalty")) for c in spec.configurations] == [
        ("clr-lambda2-penaltypath", 2, "path"), ("clr-lambda2-penaltyinflation", 2, "inflation"),
        ("clr-lambda8.5-penaltypath", 8.5, "path"),
        ("clr-lambda8.5-penaltyinflation", 8.5, "inflation"), ("astar", None, None)]  # fmt: skip
    with pytest.raises(ParameterError, match=r"configuration 'clr-lambda-1'.*lambda"):
        spec_of({**BASE, "configurations": [{"id": "clr", "lambda": [2, -1]}]}, base=tmp_path)
    with pytest.raises(ParameterError, match=r"lambda lists no value to sweep"):
        spec_of({**BASE, "configurations": [{"id": "clr", "lambda": []}]}, base=tmp_path)


def test_a_configuration_with_escape_moves_a_start_inside_the_floor(tmp_path: Path) -> None:
    from clearnav.batch.worker import _rows

    # 0.2 m from the left room's wall of scenario:corridor, whose floor is 0.3 m.
    (tmp_path / "q.csv").write_text("map,start_x,start_y,goal_x,goal_y,query_id\n"
                                    "corridor,4,104,260,16,near\n")  # fmt: skip
    spec = spec_of({"maps": ["scenario:corridor"], "queries": {"file": "q.csv"},
                    "configurations": [{"id": "plain", "planner": "astar"},
                                       {"id": "escape", "planner": "astar",
                                        "escape_start": True}]}, base=tmp_path)  # fmt: skip
    rows = {t.config.id: _rows(t)[0] for t in spec.tasks()}
    assert rows["plain"]["status"] == "invalid_query"
    assert "less than the robot radius" in rows["plain"]["reason"]
    moved = rows["escape"]
    assert moved["status"] == "found" and (moved["start_x"], moved["start_y"]) == (4, 104)
    assert moved["reason"].startswith("start moved") and "to (8, 104)" in moved["reason"]
