"""Bottlenecks on hand-built maps of known passage widths, on a path, and on the shared ROS maps."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray

from clearnav.errors import ParameterError
from clearnav.grid import ClearanceParams, NavigationMap, OccupancyGrid
from clearnav.grid.passages import Passage, bottlenecks, plan_bottlenecks
from clearnav.maps import load_map

RES = 0.1  # metres per cell: a width of w cells is w / 10 m
NO_MARGIN = ClearanceParams(safety_margin_m=0.0)


def nav_of(occupied: NDArray[np.bool_], radius_m: float = 0.1,
           params: ClearanceParams = NO_MARGIN) -> NavigationMap:  # fmt: skip
    return NavigationMap.build(OccupancyGrid(occupied, resolution_m=RES), params,
                               robot_radius_m=radius_m)  # fmt: skip


def rooms_with_corridor(width: int, length: int = 20, room: int = 30) -> NDArray[np.bool_]:
    """Two square rooms joined by a horizontal corridor of ``width`` free rows."""
    h = room
    occ = np.ones((h, 2 * room + length), dtype=bool)
    occ[:, :room] = False
    occ[:, room + length :] = False
    y0 = (h - width) // 2
    occ[y0 : y0 + width, room : room + length] = False
    return occ


def wall_with_doors(doors: list[tuple[int, int]], h: int = 60, w: int = 50,
                    thickness: int = 2) -> NDArray[np.bool_]:  # fmt: skip
    """Two rooms split by a vertical wall at x = 25 with doors (first free row, width)."""
    occ = np.zeros((h, w), dtype=bool)
    occ[:, 25 : 25 + thickness] = True
    for y0, width in doors:
        occ[y0 : y0 + width, 25 : 25 + thickness] = False
    return occ


@pytest.mark.parametrize("width", [2, 3, 4, 5, 7, 8, 12, 13, 20])
def test_a_corridor_between_two_rooms_is_one_passage_of_its_width(width: int) -> None:
    occ = rooms_with_corridor(width)
    (p,) = bottlenecks(nav_of(occ), max_width_m=(width + 1.5) * RES)
    assert p.width_m == pytest.approx(width * RES)
    x, y = p.cell
    assert 30 <= x < 50  # inside the corridor
    middle = (30 - width) // 2 + (width - 1) / 2
    assert abs(y - middle) <= 0.5
    assert p.length_m >= 20 * RES  # the corridor and a little of its mouths
    assert p.clearance_m == pytest.approx(math.floor((width + 1) / 2 - 0.5) * RES + 0.5 * RES
                                          if width % 2 else (width / 2 - 0.5) * RES)  # fmt: skip
    assert not p.cells.flags.writeable


def test_a_corridor_wider_than_the_threshold_is_not_reported() -> None:
    assert bottlenecks(nav_of(rooms_with_corridor(8)), max_width_m=7.5 * RES) == ()


@pytest.mark.parametrize("door", [(10, 3), (28, 6), (40, 11)])
def test_a_doorway_is_found_at_the_door_with_its_width(door: tuple[int, int]) -> None:
    y0, width = door
    (p,) = bottlenecks(nav_of(wall_with_doors([door])), max_width_m=(width + 2) * RES)
    assert p.width_m == pytest.approx(width * RES, abs=RES)
    assert 24 <= p.cell[0] <= 27  # in the wall, two cells thick at x = 25, 26
    assert abs(p.cell[1] - (y0 + (width - 1) / 2)) <= 1.0


def test_a_room_with_two_doors_reports_both_narrowest_first() -> None:
    occ = wall_with_doors([(8, 9), (40, 4)])
    narrow, wide = bottlenecks(nav_of(occ), max_width_m=12 * RES)
    assert (narrow.width_m, wide.width_m) == (pytest.approx(0.4), pytest.approx(0.9))
    assert abs(narrow.cell[1] - 41.5) <= 1 and abs(wide.cell[1] - 12) <= 1
    # The threshold between them keeps the narrow one only.
    assert [p.cell for p in bottlenecks(nav_of(occ), max_width_m=6 * RES)] == [narrow.cell]


def test_a_diagonal_corridor_reports_its_perpendicular_width() -> None:
    ys, xs = np.mgrid[:80, :80]
    free = (np.abs(xs - ys) <= 4) | (xs + ys < 30) | (xs + ys > 128)
    (p,) = bottlenecks(nav_of(~free), max_width_m=0.8)
    # Blocked squares on the lines |x - y| = 5 reach |x - y| = 4 with their corners.
    assert p.width_m == pytest.approx(8 / math.sqrt(2) * RES, abs=RES)
    assert 20 <= p.cell[0] <= 60 and abs(p.cell[0] - p.cell[1]) <= 1


def test_an_l_shaped_corridor_is_one_passage_along_both_legs() -> None:
    occ = np.ones((60, 60), dtype=bool)
    occ[:20, :20] = False  # room A, bottom left
    occ[40:, 40:] = False  # room B, top right
    occ[8:13, 20:50] = False  # a corridor 5 wide to the right
    occ[8:40, 45:50] = False  # then up into room B
    (p,) = bottlenecks(nav_of(occ), max_width_m=0.8)
    assert p.width_m == pytest.approx(0.5)
    xs, ys = p.cells[:, 0], p.cells[:, 1]
    assert xs.min() <= 25 and ys.max() >= 35  # both legs
    assert p.length_m >= 4.0  # about 25 + 28 cells along the bend


def test_an_open_hall_and_degenerate_maps_have_no_passage() -> None:
    hall = np.zeros((40, 60), dtype=bool)
    hall[18:22, 28:32] = True  # a pillar in the middle, 18 cells from every wall
    assert bottlenecks(nav_of(hall), max_width_m=1.5) == ()
    assert bottlenecks(nav_of(np.zeros((10, 10), dtype=bool), params=ClearanceParams(
        border="open")), max_width_m=5.0) == ()  # fmt: skip
    assert bottlenecks(nav_of(np.ones((10, 10), dtype=bool)), max_width_m=5.0) == ()


def test_a_dead_end_niche_is_not_a_passage() -> None:
    occ = np.zeros((40, 40), dtype=bool)
    occ[20:, 18:22] = True
    occ[20:35, 19:21] = False  # a niche two cells wide, open at the bottom only
    assert bottlenecks(nav_of(occ), max_width_m=0.5) == ()


@pytest.mark.parametrize(("width", "floor_cells", "fits"), [
    (5, 2.5, True),  # exactly 2R wide, its middle a cell centre: fits
    (4, 1.5, True),
    (4, 2.0, False),  # exactly 2R wide, its middle between two cells: the grid cannot
    (3, 2.0, False),  # narrower than 2R
    (6, 2.5, True),  # 2R + 1 cell always fits
])  # fmt: skip
def test_fits_is_whether_the_robot_passes_the_narrowest_point(
    width: int, floor_cells: float, fits: bool
) -> None:
    nav = nav_of(rooms_with_corridor(width), radius_m=floor_cells * RES)
    (p,) = bottlenecks(nav, max_width_m=(width + 1.5) * RES)
    assert p.fits is fits
    assert p.width_m == pytest.approx(width * RES)
    if p.fits:
        assert p.width_m >= 2 * floor_cells * RES - 1e-12
    # The robot's own planner agrees: the passable cells join the two rooms or not.
    from clearnav.grid.components import label_components

    labels, _ = label_components(nav.passable)
    left, right = labels[15, 5], labels[15, 75]
    assert bool(left != 0 and left == right) is fits


def test_the_width_factor_is_a_multiple_of_the_robot_width() -> None:
    occ = wall_with_doors([(10, 6)])
    nav = nav_of(occ, radius_m=0.1)  # robot 0.2 m wide, door 0.6 m
    assert len(bottlenecks(nav, width_factor=3.5)) == 1  # below 0.7 m
    assert bottlenecks(nav, width_factor=2.5) == ()  # below 0.5 m
    assert len(bottlenecks(nav.with_radius(0.2))) == 1  # the default: 2 widths = 0.8 m


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"width_factor": math.nan}, "width_factor must be a finite number"),
    ({"width_factor": -1.0}, "width_factor must be > 0"),
    ({"width_factor": 0.0}, "width_factor must be > 0"),
    ({"max_width_m": -0.5}, "max_width_m must be >= 0"),
    ({"max_width_m": math.inf}, "max_width_m must be a finite number"),
    ({"max_width_m": 1.0, "width_factor": 2.0}, "not both"),
])  # fmt: skip
def test_bad_thresholds_are_refused_naming_the_value(kwargs: dict[str, float],
                                                     message: str) -> None:  # fmt: skip
    nav = nav_of(wall_with_doors([(10, 6)]))
    with pytest.raises(ParameterError, match=message):
        bottlenecks(nav, **kwargs)
    with pytest.raises(ParameterError, match=message):
        plan_bottlenecks(nav, [[1, 1]], **kwargs)


def test_a_point_robot_needs_a_width_in_metres() -> None:
    nav = nav_of(wall_with_doors([(10, 6)]), radius_m=0.0)
    with pytest.raises(ParameterError, match="give max_width_m"):
        bottlenecks(nav)
    assert len(bottlenecks(nav, max_width_m=0.7)) == 1
    with pytest.raises(ParameterError, match="nav must be a NavigationMap"):
        bottlenecks("map.yaml")  # type: ignore[arg-type]  # the point of the test


def test_a_path_through_a_door_crosses_it_and_keeps_its_clearance_there() -> None:
    occ = wall_with_doors([(10, 6), (40, 4)])
    nav = nav_of(occ)
    path = np.array([[x, 13] for x in range(5, 45)])  # through the 6-wide door, 1 off centre
    report = plan_bottlenecks(nav, path, max_width_m=0.8)
    (crossing,) = report.crossings
    assert crossing.passage.width_m == pytest.approx(0.6)
    assert crossing.path_cell[1] == 13 and crossing.offset_m == pytest.approx(
        abs(13 - crossing.passage.cell[1]) * RES)  # fmt: skip
    # Row 13 in a door of rows 10..15: 2.5 cells to the nearer jamb edge.
    assert crossing.path_clearance_m == pytest.approx(0.25)
    assert path[crossing.path_index].tolist() == list(crossing.path_cell)
    assert report.tightest_clearance_m == pytest.approx(0.25)
    assert 25 <= report.tightest_cell[0] <= 26 and report.tightest_cell[1] == 13
    # A path that stays in one room crosses nothing, and still has a tightest point.
    stay = plan_bottlenecks(nav, [[5, y] for y in range(5, 50)], max_width_m=0.8)
    assert stay.crossings == () and stay.tightest_clearance_m == pytest.approx(0.55)


@pytest.mark.parametrize(("path", "message"), [
    (np.zeros((0, 2), dtype=np.int64), "N >= 1"),
    (np.zeros((3,), dtype=np.int64), r"\(N, 2\)"),
    (np.array([[1.5, 2.0]]), "integer cells"),
    (np.array([[1, 1], [60, 1]]), r"path_cells\[1\] = \[60, 1\] is outside the 50x60 map"),
])  # fmt: skip
def test_bad_paths_are_refused(path: NDArray[np.generic], message: str) -> None:
    with pytest.raises(ParameterError, match=message):
        plan_bottlenecks(nav_of(wall_with_doors([(10, 6)])), path)


def _check_map_passages(nav: NavigationMap, passages: tuple[Passage, ...]) -> None:
    res = nav.grid.resolution_m
    widths = [p.width_m for p in passages]
    assert widths == sorted(widths)
    for p in passages:
        x, y = p.cell
        assert [x, y] in p.cells.tolist() and not nav.blocked[y, x]
        body = nav.body_clearance.distance_cells[y, x] * res
        assert p.clearance_m == pytest.approx(body)
        assert 2 * body - 1e-9 <= p.width_m <= 2 * body + res + 1e-9
        assert p.fits == bool(nav.passable[y, x])


def test_the_shared_turtlebot3_world_has_its_pillar_gaps(rosmaps_dir: Path) -> None:
    grid = load_map(str(rosmaps_dir / "turtlebot3_world.yaml"))
    nav = NavigationMap.build(grid, ClearanceParams(), robot_radius_m=0.2)
    passages = bottlenecks(nav)  # narrower than 0.8 m
    _check_map_passages(nav, passages)
    # The 3 x 3 pillars leave 12 gaps between neighbours, each about 0.75 m: a 0.2 m
    # robot with a 0.1 m margin fits through every one.
    inner = [p for p in passages if abs(p.world_m[0]) < 1.5 and abs(p.world_m[1]) < 1.5]
    assert len(inner) >= 12
    assert all(0.6 <= p.width_m < 0.8 and p.fits for p in passages)


@pytest.mark.parametrize("name", ["willow-2010-02-18-0.10", "collection1-cropped"])
def test_passages_on_the_shared_ros_maps_are_consistent(rosmaps_dir: Path, name: str) -> None:
    grid = load_map(str(rosmaps_dir / f"{name}.yaml"))
    nav = NavigationMap.build(grid, ClearanceParams(), robot_radius_m=0.2)
    passages = bottlenecks(nav)
    assert passages  # SLAM maps have doors and gaps narrower than two robot widths
    _check_map_passages(nav, passages)
    assert any(p.fits for p in passages) and any(not p.fits for p in passages)
