"""``clearnav plan``: start/goal escape (``--escape-start``, ``--escape-goal``) and the plan's bottlenecks."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from clearnav.cli.main import main
from clearnav.grid import ClearanceParams, OccupancyGrid, navigation_map
from tests.support.oracles import brute_force_escape

RES = 0.05
# A point robot of radius 0.1 m, no margin: the floor is 0.1 m (2 cells) to obstacle edges.
ROBOT = ("--resolution", str(RES), "--robot-radius", "0.1", "--safety-margin", "0")


def _door_map() -> np.ndarray:
    """Two rooms (60 x 40 cells, walls all round) joined by a door 7 cells (0.35 m) wide."""
    occ = np.zeros((40, 60), dtype=bool)
    occ[:, 30] = True
    occ[0, :] = occ[-1, :] = True
    occ[:, 0] = occ[:, -1] = True
    occ[17:24, 30] = False
    return occ


@pytest.fixture
def door(tmp_path: Path) -> Path:
    path = tmp_path / "door.npy"
    np.save(path, _door_map())
    return path


def _plan(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, dict[str, object], str]:
    code = main(["plan", *argv, "--json"])
    captured = capsys.readouterr()
    return code, json.loads(captured.out) if captured.out else {}, captured.err


def _refused(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    code = main(["plan", *argv])
    captured = capsys.readouterr()
    assert code == 2, captured
    assert captured.err.startswith("clearnav: error: ") and "Traceback" not in captured.err
    return captured.err


def _oracle(cell: tuple[int, int], bound_m: float) -> tuple[int, int] | None:
    nav = navigation_map(OccupancyGrid(_door_map(), resolution_m=RES),
                         ClearanceParams(safety_margin_m=0.0), robot_radius_m=0.1)  # fmt: skip
    return brute_force_escape(nav.blocked, nav.floor_distance, nav.min_clearance_cells, RES,
                              cell, bound_m)  # fmt: skip


@pytest.mark.parametrize("start", [(29, 5), (31, 2), (1, 1), (2, 38), (29, 17), (31, 23)])
def test_a_start_inside_the_floor_moves_to_the_cell_a_brute_force_search_finds(
    capsys: pytest.CaptureFixture[str], door: Path, start: tuple[int, int]
) -> None:
    want = _oracle(start, 0.5)
    assert want is not None and want != start
    code, data, _ = _plan(capsys, str(door), *ROBOT, "--start", *map(str, start),
                          "--goal", "45", "20", "--escape-start")  # fmt: skip
    assert code == 0 and data["status"] == "found"
    escape = data["escape"]
    assert isinstance(escape, dict) and set(escape) == {"start"}
    moved = escape["start"]
    assert moved["original"] == list(start) and moved["cell"] == list(want)
    assert data["start"] == list(want) and data["path"][0] == list(want)  # type: ignore[index]
    assert moved["original_world"] == pytest.approx(
        [(start[0] + 0.5) * RES, (start[1] + 0.5) * RES]
    )
    assert moved["world"] == pytest.approx([(want[0] + 0.5) * RES, (want[1] + 0.5) * RES])
    assert moved["moved_m"] == pytest.approx(np.hypot(want[0] - start[0], want[1] - start[1]) * RES)
    assert moved["reason"].startswith(f"start cell ({start[0]}, {start[1]}) has clearance")
    assert "below the robot's floor of 0.1 m" in moved["reason"]


def test_the_text_says_where_the_start_moved_and_why(
    capsys: pytest.CaptureFixture[str], door: Path
) -> None:
    assert main(["plan", str(door), *ROBOT, "--start", "29", "5", "--goal", "45", "20",
                 "--escape-start"]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert (
        "  start moved 0.10 m from (1.475, 0.275) to (1.375, 0.275): start cell (29, 5) has "
        "clearance 0.025 m to the nearest obstacle, below the robot's floor of 0.1 m\n" in out
    )


def test_a_goal_escapes_with_escape_goal_only(
    capsys: pytest.CaptureFixture[str], door: Path
) -> None:
    goal = ("58", "20")  # beside the right wall
    err = _refused(capsys, str(door), *ROBOT, "--start", "10", "20", "--goal", *goal)
    assert "goal cell (58, 20)" in err and "--escape-goal moves it" in err
    code, data, _ = _plan(capsys, str(door), *ROBOT, "--start", "10", "20", "--goal", *goal,
                          "--escape-goal")  # fmt: skip
    assert code == 0
    assert set(data["escape"]) == {"goal"}  # type: ignore[arg-type]
    assert data["goal"] == list(_oracle((58, 20), 0.5) or ()) == data["path"][-1]  # type: ignore[index]
    # A start that fits is not listed, with escape on or off.
    code, data, _ = _plan(capsys, str(door), *ROBOT, "--start", "10", "20", "--goal", "45", "20",
                          "--escape-start", "--escape-goal")  # fmt: skip
    assert code == 0 and data["escape"] == {}


def test_without_escape_the_refusal_suggests_the_flag(
    capsys: pytest.CaptureFixture[str], door: Path
) -> None:
    err = _refused(capsys, str(door), *ROBOT, "--start", "29", "5", "--goal", "45", "20")
    assert "start cell (29, 5) has clearance" in err
    assert "--escape-start moves it to the nearest cell where the robot fits" in err
    assert "--robot-radius 0 --safety-margin 0" in err


def test_nothing_within_the_bound_is_refused_naming_it(
    capsys: pytest.CaptureFixture[str], door: Path
) -> None:
    assert _oracle((29, 5), 0.05) is None
    err = _refused(capsys, str(door), *ROBOT, "--start", "29", "5", "--goal", "45", "20",
                   "--escape-start", "--escape-distance", "0.05")  # fmt: skip
    assert "no cell within 0.05 m where the robot fits" in err and "--escape-distance" in err


def test_an_occupied_start_stays_an_error_with_escape(
    capsys: pytest.CaptureFixture[str], door: Path
) -> None:
    err = _refused(capsys, str(door), *ROBOT, "--start", "30", "5", "--goal", "45", "20",
                   "--escape-start")  # fmt: skip
    assert "start cell (30, 5)" in err and "obstacle" in err


@pytest.mark.parametrize("value", ["nan", "-1", "0", "inf"])
def test_a_bad_escape_distance_names_the_flag(
    capsys: pytest.CaptureFixture[str], door: Path, value: str
) -> None:
    err = _refused(capsys, str(door), *ROBOT, "--start", "29", "5", "--goal", "45", "20",
                   "--escape-start", "--escape-distance", value)  # fmt: skip
    assert "--escape-distance must be" in err


def test_escape_from_a_params_file(
    capsys: pytest.CaptureFixture[str], door: Path, tmp_path: Path
) -> None:
    params = tmp_path / "p.yaml"
    params.write_text("escape_start: true\nescape_distance: 0.3\n", encoding="utf-8")
    code, data, _ = _plan(capsys, str(door), *ROBOT, "--start", "29", "5", "--goal", "45", "20",
                          "--params", str(params))  # fmt: skip
    assert code == 0 and data["escape"]["start"]["cell"] == list(_oracle((29, 5), 0.3) or ())  # type: ignore[index]


def test_the_help_lists_the_escape_flags(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["plan", "--help"])
    out = capsys.readouterr().out
    for flag in ("--escape-start", "--escape-goal", "--escape-distance M"):
        assert flag in out


def test_the_bottleneck_report_finds_the_door_and_its_width(
    capsys: pytest.CaptureFixture[str], door: Path
) -> None:
    code, data, _ = _plan(capsys, str(door), *ROBOT, "--start", "10", "20", "--goal", "50", "20")
    assert code == 0
    report = data["bottlenecks"]
    assert isinstance(report, dict)
    assert report["max_width_m"] == pytest.approx(0.4)  # two robot widths
    (door_crossing,) = report["crossings"]
    assert door_crossing["number"] == 1
    assert door_crossing["cell"] == [30, 20]  # the door's middle
    assert door_crossing["world"] == pytest.approx([30.5 * RES, 20.5 * RES])
    assert door_crossing["width_m"] == pytest.approx(0.35) and door_crossing["fits"] is True
    # The path goes through the middle: 3.5 cells to each jamb's edge.
    assert door_crossing["offset_m"] == 0.0
    assert door_crossing["path_clearance_m"] == pytest.approx(0.175)
    path = data["path"]
    assert isinstance(path, list) and path[door_crossing["path_index"]] == [30, 20]
    tightest = report["tightest"]
    assert tightest["clearance_m"] == pytest.approx(0.175) and tightest["cell"] == [30, 20]


def test_no_bottlenecks_skips_the_report(capsys: pytest.CaptureFixture[str], door: Path) -> None:
    code, data, _ = _plan(capsys, str(door), *ROBOT, "--start", "10", "20", "--goal", "50", "20",
                          "--no-bottlenecks")  # fmt: skip
    assert code == 0 and data["bottlenecks"] is None


def test_the_bottleneck_block_of_the_text(capsys: pytest.CaptureFixture[str], door: Path) -> None:
    assert main(["plan", str(door), *ROBOT, "--start", "10", "20", "--goal", "50", "20"]) == 0
    out = capsys.readouterr().out
    assert "  bottlenecks: 1 passage narrower than 0.40 m on the path, narrowest first\n" in out
    assert (
        "    1. width 0.35 m at (1.525, 1.025) (cell (30, 20), robot fits): the path keeps "
        "0.175 m, 0.00 m off its middle\n" in out
    )
    assert "  tightest point: 0.175 m to obstacle edges at (1.525, 1.025) (cell (30, 20))" in out


def test_no_path_has_no_bottleneck_report(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    occ = _door_map()
    occ[17:24, 30] = True  # the door shut
    np.save(tmp_path / "shut.npy", occ)
    code, data, _ = _plan(capsys, str(tmp_path / "shut.npy"), *ROBOT, "--start", "10", "20",
                          "--goal", "50", "20")  # fmt: skip
    assert code == 1 and data["bottlenecks"] is None and data["escape"] == {}


def test_a_point_robot_reports_passages_under_twice_its_floor(
    capsys: pytest.CaptureFixture[str], door: Path
) -> None:
    code, data, _ = _plan(capsys, str(door), "--resolution", str(RES), "--robot-radius", "0",
                          "--safety-margin", "0", "--start", "10", "20", "--goal", "50", "20")  # fmt: skip
    assert code == 0 and data["bottlenecks"]["crossings"] == []  # type: ignore[index]


def test_the_plan_figure_marks_the_door_and_the_moved_start(
    capsys: pytest.CaptureFixture[str], door: Path, tmp_path: Path
) -> None:
    out = tmp_path / "plan.png"
    assert main(["plan", str(door), *ROBOT, "--start", "29", "5", "--goal", "55", "20",
                 "--escape-start", "--plot", str(out), "--quiet"]) == 0  # fmt: skip
    capsys.readouterr()
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10_000
