"""``clearnav bench rosmap``: the JSON contract, seeded pairs, connectivity, clearance gain, errors.

The shared ROS maps (skipped when absent) carry the claim that matters: on every
one, Clearance A* (λ = 8, path penalty) keeps farther from obstacles than A*.
Small maps written to tmp_path test the rest without the data.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy import ndimage

from clearnav.bench.pairs import sample_pairs
from clearnav.bench.rosmap import NoFreePairError, RosmapBenchConfig, run_rosmap_bench
from clearnav.cli.main import main
from clearnav.errors import ParameterError
from clearnav.grid import ClearanceParams, NavigationMap, OccupancyGrid
from clearnav.grid.components import label_components
from clearnav.maps import read_rosmap, write_rosmap
from clearnav.planning import astar

PAIR_KEYS = {
    "pair", "planner", "lambda", "status", "length_m", "min_clearance_m", "mean_clearance_m",
    "time_ms", "expansions", "safe_pct", "cost", "start", "goal",
}  # fmt: skip
SUMMARY_KEYS = {
    "planner", "lambda", "success_rate", "mean_length_m", "mean_min_clearance_m",
    "mean_clearance_m", "median_time_ms", "mean_safe_pct",
}  # fmt: skip
ROS_MAPS = ["turtlebot3_world", "willow-2010-02-18-0.10", "collection1-cropped"]


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(["bench", "rosmap", *argv])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


Records = dict[str, list[dict[str, Any]]]


def run_json(capsys: pytest.CaptureFixture[str], *argv: str) -> Records:
    code, out, err = run(capsys, *argv, "--json")
    assert code == 0, err
    data: Records = json.loads(out)
    return data


def assert_bad_input(code: int, err: str) -> None:
    assert code == 2, err
    assert err.startswith("clearnav: error: ")
    assert "Traceback" not in err


def by_run(data: Records) -> dict[tuple[str, float | None], dict[str, Any]]:
    return {(s["planner"], s["lambda"]): s for s in data["summary"]}


def room_grid(resolution_m: float = 0.1) -> OccupancyGrid:
    """An 8 m x 4 m walled room with a 1 m x 1 m pillar in the middle and a shelf."""
    w, h = round(8.0 / resolution_m), round(4.0 / resolution_m)
    occupied = np.zeros((h, w), dtype=bool)
    occupied[[0, -1], :] = True
    occupied[:, [0, -1]] = True
    cx, cy, half = w // 2, h // 2, round(0.5 / resolution_m)
    occupied[cy - half : cy + half, cx - half : cx + half] = True
    occupied[h - round(1.0 / resolution_m) : h, round(2.0 / resolution_m)] = True  # a shelf
    return OccupancyGrid(occupied, resolution_m=resolution_m, origin_x_m=-4.0, origin_y_m=-2.0)


@pytest.fixture
def room_yaml(tmp_path: Path) -> Path:
    return write_rosmap(room_grid(), tmp_path / "room.yaml")


# -- hand-made maps ---------------------------------------------------------------------------
def test_synthetic_room_contract_and_gain(
    room_yaml: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    data = run_json(capsys, str(room_yaml), "--pairs", "12", "--lambdas", "2,8")
    assert len(data["pairs"]) == 12 * 3  # astar + two λ
    for record in data["pairs"]:
        assert record.keys() >= PAIR_KEYS
        assert record["status"] == "found"
    assert [(s["planner"], s["lambda"]) for s in data["summary"]] == [
        ("astar", None),
        ("clearance-astar", 2.0),
        ("clearance-astar", 8.0),
    ]
    for s in data["summary"]:
        assert s.keys() >= SUMMARY_KEYS
        assert s["success_rate"] == 1.0
    runs = by_run(data)
    astar_run, lam8 = runs[("astar", None)], runs[("clearance-astar", 8.0)]
    assert lam8["mean_clearance_m"] > astar_run["mean_clearance_m"]
    assert lam8["mean_length_m"] >= astar_run["mean_length_m"] - 1e-9
    # Every path keeps d_min = 0.2 m / 0.1 m = 2 cells.
    assert all(r["min_clearance_m"] >= 0.2 - 1e-9 for r in data["pairs"])
    assert {c["lambda"] for c in data["comparison"]} == {2.0, 8.0}


def test_text_report_ends_with_the_comparison(
    room_yaml: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = run(capsys, str(room_yaml), "--pairs", "8")
    assert code == 0, err
    assert err == ""  # not a TTY: no progress line
    assert "clearance-astar λ=8 vs astar, over the 8 pairs both solved" in out
    assert "farther from obstacles" in out and "longer" in out


def test_pairs_are_seeded_and_reproducible(
    room_yaml: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    def pairs(seed: str) -> list[tuple[Any, Any]]:
        data = run_json(capsys, str(room_yaml), "--pairs", "10", "--seed", seed)
        return [(r["start"], r["goal"]) for r in data["pairs"] if r["planner"] == "astar"]

    first = pairs("7")
    assert first == pairs("7")
    assert first != pairs("8")


def test_pairs_are_connected_far_apart_and_where_the_robot_fits() -> None:
    # Two rooms joined by a doorway 3 cells wide: its middle cell has clearance 2
    # (the door posts are 2 cells away), too little for d_min = 2.5, so every
    # pair must stay on one side.
    occupied = np.zeros((30, 81), dtype=bool)
    occupied[[0, -1], :] = True
    occupied[:, [0, -1, 40]] = True
    occupied[14:17, 40] = False
    grid = OccupancyGrid(occupied, resolution_m=0.1)
    nav = NavigationMap.build(grid, ClearanceParams(d_min=2.5))
    cmap = nav.clearance
    assert cmap.at(40, 15) == 2.0
    pairs = sample_pairs(nav, count=40, seed=3, min_distance_m=2.0)
    assert len(pairs) == 40
    sides = set()
    for p in pairs:
        (sx, sy), (gx, gy) = p.start, p.goal
        assert p.distance_m >= 2.0
        assert cmap.at(sx, sy) >= 2.5 and cmap.at(gx, gy) >= 2.5
        assert (sx < 40) == (gx < 40), "a pair crosses the doorway the robot does not fit"
        sides.add(sx < 40)
        blocked = occupied | (cmap.distance_cells < 2.5)
        assert astar(blocked, p.start, p.goal).found
    assert sides == {True, False}


def test_no_pair_three_metres_apart_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    occupied = np.zeros((40, 40), dtype=bool)  # 2 m x 2 m at 0.05 m/cell
    occupied[[0, -1], :] = True
    occupied[:, [0, -1]] = True
    path = write_rosmap(OccupancyGrid(occupied, resolution_m=0.05), tmp_path / "small.yaml")
    code, out, err = run(capsys, str(path))
    assert_bad_input(code, err)
    assert "at least 3 m apart" in err and out == ""


def test_all_occupied_map_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    grid = OccupancyGrid(np.ones((50, 50), dtype=bool), resolution_m=0.1)
    code, _, err = run(capsys, str(write_rosmap(grid, tmp_path / "full.yaml")))
    assert_bad_input(code, err)
    assert "no free cell" in err


def test_unknown_cells_are_obstacles(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # Free only through a band of unknown cells: no known-free pair 3 m apart.
    occupied = np.zeros((20, 80), dtype=bool)
    unknown = np.zeros_like(occupied)
    unknown[:, 10:] = True
    grid = OccupancyGrid(occupied, resolution_m=0.1, unknown=unknown)
    code, _, err = run(capsys, str(write_rosmap(grid, tmp_path / "unknown.yaml")))
    assert_bad_input(code, err)


def test_scale_mode_yaml_works(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = write_rosmap(room_grid(0.05), tmp_path / "scale.yaml")
    path.write_text(path.read_text().replace("mode: trinary", "mode: scale"))
    assert "mode: scale" in path.read_text()
    data = run_json(capsys, str(path), "--pairs", "6")
    runs = by_run(data)
    assert runs[("astar", None)]["success_rate"] == 1.0
    assert runs[("clearance-astar", 8.0)]["success_rate"] == 1.0


def test_every_planner_runs_with_the_same_d_min(
    room_yaml: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    data = run_json(
        capsys, str(room_yaml), "--pairs", "5", "--planners", "astar,dijkstra,bfs,gbfs",
        "--robot-radius", "0.3",
    )  # fmt: skip
    runs = by_run(data)
    assert set(runs) == {("astar", None), ("dijkstra", None), ("bfs", None), ("gbfs", None)}
    assert all(s["success_rate"] == 1.0 for s in runs.values())
    assert runs[("dijkstra", None)]["mean_length_m"] == pytest.approx(
        runs[("astar", None)]["mean_length_m"]
    )
    assert all(r["min_clearance_m"] >= 0.3 - 1e-9 for r in data["pairs"])
    assert data["comparison"] == []


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (["--planners", "astar,teleport"], "unknown planner 'teleport'"),
        (["--planners", ""], "comma-separated"),
        (["--lambdas", "2,x"], "not a number"),
        (["--lambdas", "-1"], ">= 0"),
        (["--lambdas", "nan"], "finite"),
        (["--pairs", "0"], "--pairs"),
        (["--pairs", "-3"], "--pairs"),
        (["--robot-radius", "-0.1"], "--robot-radius"),
    ],
)
def test_bad_flags_exit_2(
    room_yaml: Path, capsys: pytest.CaptureFixture[str], flags: list[str], message: str
) -> None:
    code, _, err = run(capsys, str(room_yaml), *flags)
    assert_bad_input(code, err)
    assert message in err


def test_unreadable_map_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, str(tmp_path / "missing.yaml"))
    assert_bad_input(code, err)
    broken = tmp_path / "broken.yaml"
    broken.write_text("image: nowhere.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")
    code, _, err = run(capsys, str(broken))
    assert_bad_input(code, err)


def test_config_validates_its_fields() -> None:
    with pytest.raises(ParameterError, match="pairs"):
        RosmapBenchConfig(pairs=0)
    with pytest.raises(ParameterError, match="planners"):
        RosmapBenchConfig(planners=("astar", "astar"))
    with pytest.raises(ParameterError, match="lambdas"):
        RosmapBenchConfig(lambdas=())
    with pytest.raises(NoFreePairError):
        run_rosmap_bench(OccupancyGrid(np.ones((5, 5), dtype=bool)))


@pytest.mark.parametrize("seed", range(6))
def test_label_components_matches_scipy(seed: int) -> None:
    rng = np.random.default_rng(seed)
    mask = rng.random((37, 53)) < [0.3, 0.45, 0.55, 0.6, 0.7, 0.9][seed]
    labels, n = label_components(mask)
    expected, n_expected = ndimage.label(mask)  # 4-connectivity by default
    assert n == n_expected
    assert np.array_equal(labels > 0, mask)
    # Same partition: the label pairs correspond one to one.
    pairs = set(zip(labels[mask].tolist(), expected[mask].tolist(), strict=True))
    assert len(pairs) == n


def test_label_components_edge_cases() -> None:
    assert label_components(np.zeros((3, 4), dtype=bool))[1] == 0
    labels, n = label_components(np.ones((3, 4), dtype=bool))
    assert n == 1 and np.all(labels == 1)
    # A diagonal touch is not a connection (no corner cutting).
    labels, n = label_components(np.eye(3, dtype=bool))
    assert n == 3


# -- the shared ROS maps ----------------------------------------------------------------------
def test_turtlebot3_world_contract(rosmaps_dir: Path, capsys: pytest.CaptureFixture[str]) -> None:
    yaml = rosmaps_dir / "turtlebot3_world.yaml"
    data = run_json(capsys, str(yaml), "--pairs", "15")
    assert set(data) >= {"pairs", "summary"}
    assert len(data["pairs"]) == 30
    assert all(r.keys() >= PAIR_KEYS for r in data["pairs"])
    assert all(s.keys() >= SUMMARY_KEYS for s in data["summary"])
    runs = by_run(data)
    assert runs[("astar", None)]["success_rate"] == 1.0
    assert runs[("clearance-astar", 8.0)]["success_rate"] == 1.0
    assert (
        runs[("clearance-astar", 8.0)]["mean_clearance_m"]
        > runs[("astar", None)]["mean_clearance_m"]
    )
    again = run_json(capsys, str(yaml), "--pairs", "15")
    assert [(r["start"], r["goal"]) for r in again["pairs"]] == [
        (r["start"], r["goal"]) for r in data["pairs"]
    ]


@pytest.mark.parametrize("name", ROS_MAPS)
def test_clearance_astar_keeps_farther_from_obstacles_on_every_map(
    rosmaps_dir: Path, capsys: pytest.CaptureFixture[str], name: str
) -> None:
    data = run_json(capsys, str(rosmaps_dir / f"{name}.yaml"), "--pairs", "25")
    runs = by_run(data)
    astar_run, lam8 = runs[("astar", None)], runs[("clearance-astar", 8.0)]
    assert astar_run["success_rate"] == lam8["success_rate"] == 1.0
    assert lam8["mean_clearance_m"] > astar_run["mean_clearance_m"]
    assert lam8["mean_safe_pct"] >= astar_run["mean_safe_pct"]
    grid = read_rosmap(rosmaps_dir / f"{name}.yaml")
    for r in data["pairs"]:
        for key in ("start", "goal"):
            x, y = r[key]
            assert grid.free[y, x], f"{key} {r[key]} is not known free"


def test_full_default_run_on_the_largest_map(
    rosmaps_dir: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # The default 100 pairs on the largest map: a few seconds, well under the budget.
    data = run_json(capsys, str(rosmaps_dir / "collection1-cropped.yaml"))
    [comparison] = data["comparison"]
    assert comparison["common_pairs"] == 100
    assert comparison["clearance_gain_m"] > 0


def test_a_map_without_obstacles_still_reports(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    grid = OccupancyGrid(np.zeros((20, 20), dtype=bool), resolution_m=0.5)
    path = str(write_rosmap(grid, tmp_path / "open.yaml"))
    # The map edge is a wall by default, so even an empty map has finite clearance.
    code, out, err = run(capsys, path, "--pairs", "4")
    assert code == 0, err
    assert "paths keep on average" in out
    code, out, err = run(capsys, path, "--pairs", "4", "--border", "open")
    assert code == 0, err
    assert "clearance cannot be compared" in out
