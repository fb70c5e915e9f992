"""The public clearance-map API: numbers, options and validation."""

from __future__ import annotations

import doctest
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import scipy.ndimage as ndi
from hypothesis import given, settings
from numpy.typing import NDArray

import clearnav.grid
from clearnav.errors import MapError, OutOfBoundsError, ParameterError
from clearnav.grid import (
    METRICS,
    ClearanceMap,
    OccupancyGrid,
    clearance_map,
    d_min_from_radius,
    edge_clearance_map,
    euclidean_distance_transform,
)
from clearnav.grid import clearance as clearance_module
from tests.support.oracles import bfs_obstacle_steps, border_distance, brute_force_edge_distance
from tests.support.strategies import blocked_grids

# Hand-drawn map, x = column to the right, y = row downwards as printed:
#
#     x 0 1 2 3 4
#  y 0  . . . . .
#    1  . # . . .
#    2  . # . . .
#    3  . # # # .
#    4  . . . . .
HAND_DRAWN = np.array(
    [
        [0, 0, 0, 0, 0],
        [0, 1, 0, 0, 0],
        [0, 1, 0, 0, 0],
        [0, 1, 1, 1, 0],
        [0, 0, 0, 0, 0],
    ],
    dtype=bool,
)
# Squared Euclidean distances worked out by hand, e.g. (4, 0) is 3² + 1² = 10 from
# (1, 1) and 1² + 3² = 10 from (3, 3).
HAND_DRAWN_EUCLIDEAN_SQ = [
    [2, 1, 2, 5, 10],
    [1, 0, 1, 4, 5],
    [1, 0, 1, 1, 2],
    [1, 0, 0, 0, 1],
    [2, 1, 1, 1, 2],
]
HAND_DRAWN_MANHATTAN = [
    [2, 1, 2, 3, 4],
    [1, 0, 1, 2, 3],
    [1, 0, 1, 1, 2],
    [1, 0, 0, 0, 1],
    [2, 1, 1, 1, 2],
]
HAND_DRAWN_CHESSBOARD = [
    [1, 1, 1, 2, 3],
    [1, 0, 1, 2, 2],
    [1, 0, 1, 1, 1],
    [1, 0, 0, 0, 1],
    [1, 1, 1, 1, 1],
]
# Squared distances in half cells to the nearest blocked *square* (edge clearance),
# e.g. (4, 0) is 5² + 1² = 26 from the square of (1, 1) and 1² + 5² = 26 from that
# of (3, 3); (3, 1) is 3 half cells from the square of (1, 1) along x and from that
# of (3, 3) along y.
HAND_DRAWN_EDGE_HALF_CELLS_SQ = [
    [2, 1, 2, 10, 26],
    [1, 0, 1, 9, 10],
    [1, 0, 1, 1, 2],
    [1, 0, 0, 0, 1],
    [2, 1, 1, 1, 2],
]
# The same map with the outside ring as an obstacle: the border caps every cell
# at min(x + 1, y + 1, 5 - x, 5 - y).
HAND_DRAWN_MANHATTAN_BORDER = [
    [1, 1, 1, 1, 1],
    [1, 0, 1, 2, 1],
    [1, 0, 1, 1, 1],
    [1, 0, 0, 0, 1],
    [1, 1, 1, 1, 1],
]


def _room_map(h: int = 120, w: int = 160) -> NDArray[np.bool_]:
    """Walls around, a 3x2 grid of rooms with door gaps, and a few box obstacles."""
    blocked = np.zeros((h, w), dtype=bool)
    blocked[[0, -1], :] = True
    blocked[:, [0, -1]] = True
    blocked[h // 2, :] = True
    blocked[:, w // 3] = True
    blocked[:, 2 * w // 3] = True
    for x in (w // 6, w // 2, 5 * w // 6):
        blocked[h // 2, x - 4 : x + 4] = False
    for y in (h // 4, 3 * h // 4):
        blocked[y - 4 : y + 4, [w // 3, 2 * w // 3]] = False
    blocked[20:28, 20:34] = True
    blocked[80:90, 120:126] = True
    return blocked


def _read_movingai(path: Path) -> NDArray[np.bool_]:
    """Blocked mask of a MovingAI .map ('.', 'G', 'S' passable); row 0 of the file is y = 0."""
    lines = path.read_text().splitlines()
    start = lines.index("map") + 1
    rows = [line for line in lines[start:] if line]
    return np.array([[c not in ".GS" for c in row] for row in rows], dtype=bool)


# -- numbers -------------------------------------------------------------------


def test_hand_drawn_5x5_all_metrics() -> None:
    euclid = clearance_map(HAND_DRAWN)
    np.testing.assert_array_equal(euclid.distance_cells, np.sqrt(HAND_DRAWN_EUCLIDEAN_SQ))
    assert euclid.at(4, 0) == pytest.approx(math.sqrt(10))
    assert euclid.at(3, 0) == pytest.approx(math.sqrt(5))
    np.testing.assert_array_equal(
        clearance_map(HAND_DRAWN, metric="manhattan").distance_cells, HAND_DRAWN_MANHATTAN
    )
    np.testing.assert_array_equal(
        clearance_map(HAND_DRAWN, metric="chessboard").distance_cells, HAND_DRAWN_CHESSBOARD
    )
    np.testing.assert_array_equal(
        clearance_map(HAND_DRAWN, metric="manhattan", border_is_obstacle=True).distance_cells,
        HAND_DRAWN_MANHATTAN_BORDER,
    )
    edge = np.sqrt(np.array(HAND_DRAWN_EDGE_HALF_CELLS_SQ, dtype=np.float64)) / 2
    np.testing.assert_array_equal(edge_clearance_map(HAND_DRAWN).distance_cells, edge)
    np.testing.assert_allclose(brute_force_edge_distance(HAND_DRAWN), edge, rtol=0, atol=1e-12)


def test_euclidean_distance_transform_wrapper() -> None:
    got = euclidean_distance_transform(HAND_DRAWN.astype(np.uint8))
    np.testing.assert_array_equal(got, np.sqrt(HAND_DRAWN_EUCLIDEAN_SQ))
    assert got.flags.writeable  # the caller owns it
    assert np.all(np.isposinf(euclidean_distance_transform(np.zeros((3, 2), dtype=bool))))


@pytest.mark.parametrize("metric", METRICS)
def test_border_on_empty_map_agrees_for_all_metrics(metric: str) -> None:
    empty = np.zeros((6, 9), dtype=bool)
    cmap = clearance_map(empty, metric=metric, border_is_obstacle=True)  # type: ignore[arg-type]
    np.testing.assert_array_equal(cmap.distance_cells, border_distance(6, 9))
    assert cmap.at(0, 3) == 1.0
    assert cmap.border_is_obstacle
    assert np.all(np.isposinf(clearance_map(empty, metric=metric).distance_cells))  # type: ignore[arg-type]


@settings(deadline=None, max_examples=60)
@given(blocked_grids(max_side=30))
def test_border_option_equals_padded_scipy(blocked: NDArray[np.bool_]) -> None:
    # Obstacles are the zeros for scipy; a False ring around the map is the border.
    free_padded = np.pad(~blocked, 1, mode="constant", constant_values=False)
    expected = {
        "euclidean": ndi.distance_transform_edt(free_padded)[1:-1, 1:-1],
        "manhattan": ndi.distance_transform_cdt(free_padded, metric="taxicab")[1:-1, 1:-1],
        "chessboard": ndi.distance_transform_cdt(free_padded, metric="chessboard")[1:-1, 1:-1],
    }
    for metric in METRICS:
        got = clearance_map(blocked, metric=metric, border_is_obstacle=True).distance_cells
        np.testing.assert_array_equal(got, expected[metric])


@settings(deadline=None, max_examples=60)
@given(blocked_grids(max_side=20))
def test_metrics_are_ordered(blocked: NDArray[np.bool_]) -> None:
    # L-inf <= L2 <= L1 everywhere, and the BFS maps match the Python oracle.
    euclid = clearance_map(blocked).distance_cells
    manhattan = clearance_map(blocked, metric="manhattan").distance_cells
    chess = clearance_map(blocked, metric="chessboard").distance_cells
    assert np.all(chess <= euclid)
    assert np.all(euclid <= manhattan)
    np.testing.assert_array_equal(manhattan, bfs_obstacle_steps(blocked, 4))
    np.testing.assert_array_equal(chess, bfs_obstacle_steps(blocked, 8))


def _overestimate_stats(blocked: NDArray[np.bool_]) -> tuple[int, int, int, float, float]:
    """(free cells, cells where L1 > L2, cells off by >= 1 cell, max error, max ratio)."""
    euclid = clearance_map(blocked).distance_cells
    manhattan = clearance_map(blocked, metric="manhattan").distance_cells
    free = ~blocked
    error = manhattan[free] - euclid[free]
    return (
        int(np.count_nonzero(free)),
        int(np.count_nonzero(error > 1e-9)),
        int(np.count_nonzero(error >= 1.0)),
        float(error.max()),
        float(np.max(manhattan[free] / euclid[free])),
    )


def test_manhattan_overestimates_euclidean_on_a_room_map() -> None:
    # PAPER.md section 3 weakness 2: the paper's 4-connected BFS is L1, not Euclidean.
    # Golden numbers: 3136 of the 18136 free cells are overestimated, 2220 of them
    # by a whole cell or more, the worst by 6 cells, never by more than sqrt(2)x.
    n_free, differ, whole_cell, max_error, ratio = _overestimate_stats(_room_map())
    assert (n_free, differ, whole_cell) == (18136, 3136, 2220)
    assert max_error == pytest.approx(6.0)
    assert ratio == pytest.approx(math.sqrt(2))


def test_manhattan_overestimates_euclidean_on_movingai_room(movingai_dir: Path) -> None:
    # Small 8-cell rooms keep clearances low, so the error stays below one cell.
    blocked = _read_movingai(movingai_dir / "room-64-64-8.map")
    n_free, differ, whole_cell, max_error, ratio = _overestimate_stats(blocked)
    assert (n_free, differ, whole_cell) == (3232, 234, 0)
    assert max_error == pytest.approx(0.8377, abs=1e-4)
    assert ratio <= math.sqrt(2) + 1e-12


# -- occupancy grids -----------------------------------------------------------


def _grid_with_unknown() -> OccupancyGrid:
    """5x5 cells of 0.05 m, cell (0, 2) occupied and cell (4, 2) unknown."""
    occupied = np.zeros((5, 5), dtype=bool)
    occupied[2, 0] = True
    unknown = np.zeros((5, 5), dtype=bool)
    unknown[2, 4] = True
    return OccupancyGrid(occupied, resolution_m=0.05, unknown=unknown)


def test_occupancy_grid_unknown_policy_and_resolution() -> None:
    grid = _grid_with_unknown()
    safe = clearance_map(grid, metric="manhattan")
    paper = clearance_map(grid, metric="manhattan", unknown="free")
    assert safe.at(4, 2) == 0.0
    assert paper.at(4, 2) == 4.0
    assert safe.resolution_m == 0.05
    np.testing.assert_allclose(safe.distance_m, safe.distance_cells * 0.05)
    assert safe.distance_m[2, 3] == pytest.approx(0.05)
    assert not safe.to_edges
    assert "to cell edges" not in repr(safe)


def test_edge_clearance_map_fields_and_unknown_policy() -> None:
    grid = _grid_with_unknown()
    safe = edge_clearance_map(grid)
    free = edge_clearance_map(grid, unknown="free")
    assert safe.to_edges and safe.metric == "euclidean" and not safe.border_is_obstacle
    assert safe.resolution_m == 0.05
    assert safe.at(4, 2) == 0.0
    assert free.at(4, 2) == 3.5
    assert safe.distance_m[2, 3] == pytest.approx(0.025)
    assert not safe.distance_cells.flags.writeable
    assert "euclidean to cell edges" in repr(safe)


def test_clearance_map_fields_and_helpers() -> None:
    cmap = clearance_map(HAND_DRAWN, metric="chessboard")
    assert cmap.metric == "chessboard"
    assert cmap.resolution_m == 1.0
    assert not cmap.border_is_obstacle
    assert cmap.shape == (5, 5)
    assert cmap.max_finite() == 3.0
    assert clearance_map(np.zeros((2, 2), dtype=bool)).max_finite() == 0.0
    assert "5x5 cells" in repr(cmap)
    # A numpy bool is accepted and stored as a bool; the annotation says bool.
    edges = ClearanceMap(np.zeros((2, 2)), to_edges=np.bool_(True))  # type: ignore[arg-type]
    assert edges.to_edges is True


def test_distance_cells_is_read_only() -> None:
    cmap = clearance_map(HAND_DRAWN)
    assert not cmap.distance_cells.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        cmap.distance_cells[0, 0] = 99.0


def test_clearance_map_copies_writable_input() -> None:
    source = np.ones((3, 3))
    cmap = ClearanceMap(source, metric="manhattan")
    source[0, 0] = 5.0
    assert cmap.at(0, 0) == 1.0
    assert not cmap.distance_cells.flags.writeable
    assert cmap.distance_cells.dtype == np.float64


# -- validation ----------------------------------------------------------------


@pytest.mark.parametrize(
    ("value", "match"),
    [
        (np.array([[0.0, np.nan]]), "NaN"),
        (np.array([[0.0, np.inf]]), "infinite"),
        (np.zeros(5, dtype=bool), "2-D"),
        (np.zeros((2, 2, 2), dtype=bool), "2-D"),
        (np.zeros((0, 4), dtype=bool), "at least one cell"),
        (np.array([["a", "b"]]), "dtype"),
    ],
)
def test_bad_arrays_raise_map_error(value: NDArray[np.generic], match: str) -> None:
    for build in (clearance_map, edge_clearance_map, euclidean_distance_transform):
        with pytest.raises(MapError, match=match):
            build(value)


def test_unknown_metric_lists_valid_ones() -> None:
    with pytest.raises(ParameterError) as info:
        clearance_map(HAND_DRAWN, metric="l2")  # type: ignore[arg-type]
    message = str(info.value)
    assert "'l2'" in message
    for metric in METRICS:
        assert repr(metric) in message


@pytest.mark.parametrize("build", [clearance_map, edge_clearance_map])
def test_bad_options_raise_parameter_error(build: Callable[..., ClearanceMap]) -> None:
    with pytest.raises(ParameterError, match="unknown"):
        build(HAND_DRAWN, unknown="maybe")
    with pytest.raises(ParameterError, match="border_is_obstacle must be a bool"):
        build(HAND_DRAWN, border_is_obstacle="yes")


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"distance_cells": np.array([[-1.0]])}, MapError, "negative or NaN"),
        ({"distance_cells": np.array([[np.nan]])}, MapError, "negative or NaN"),
        ({"distance_cells": np.zeros((0, 0))}, MapError, "non-empty 2-D"),
        ({"distance_cells": np.ones((2, 2)), "resolution_m": 0.0}, ParameterError, "resolution_m"),
        ({"distance_cells": np.ones((2, 2)), "metric": "l1"}, ParameterError, "metric"),
        (
            {"distance_cells": np.ones((2, 2)), "to_edges": 1},
            ParameterError,
            "to_edges must be a bool, got 1",
        ),
    ],
)
def test_clearance_map_dataclass_validates(
    kwargs: dict[str, object], error: type[Exception], match: str
) -> None:
    with pytest.raises(error, match=match):
        ClearanceMap(**kwargs)  # type: ignore[arg-type]


def test_at_out_of_bounds_names_cell_and_size() -> None:
    cmap = clearance_map(np.zeros((4, 7), dtype=bool))
    with pytest.raises(OutOfBoundsError, match=r"cell \(7, 0\) is outside the 7x4"):
        cmap.at(7, 0)
    with pytest.raises(OutOfBoundsError, match=r"\(0, -1\)"):
        cmap.at(0, -1)
    with pytest.raises(ParameterError, match="x must be an integer"):
        cmap.at(1.5, 0)  # type: ignore[arg-type]
    assert cmap.at(np.int64(6), np.int32(3)) == math.inf


# -- d_min ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ("radius_m", "resolution_m", "expected"),
    [(0.2, 0.05, 4.0), (0.0, 0.05, 0.0), (0.5, 0.1, 5.0), (1.0, 2.0, 0.5)],
)
def test_d_min_from_radius(radius_m: float, resolution_m: float, expected: float) -> None:
    assert d_min_from_radius(radius_m, resolution_m) == pytest.approx(expected)


def test_d_min_paper_value_is_exact() -> None:
    assert d_min_from_radius(0.2, 0.05) == 4.0


@pytest.mark.parametrize(
    ("radius_m", "resolution_m", "match"),
    [
        (-0.1, 0.05, r"radius_m must be >= 0, got -0.1"),
        (math.nan, 0.05, "radius_m must be a finite number"),
        (math.inf, 0.05, "radius_m must be a finite number"),
        (0.2, 0.0, r"resolution_m must be > 0, got 0.0"),
        (0.2, -1.0, "resolution_m must be > 0"),
        (0.2, math.nan, "resolution_m must be a finite number"),
        ("wide", 0.05, "radius_m must be a number"),
    ],
)
def test_d_min_from_radius_rejects(radius_m: float, resolution_m: float, match: str) -> None:
    with pytest.raises(ParameterError, match=match):
        d_min_from_radius(radius_m, resolution_m)


# -- module surface ------------------------------------------------------------


def test_public_names() -> None:
    for name in (
        "METRICS",
        "ClearanceMap",
        "Metric",
        "clearance_map",
        "d_min_from_radius",
        "edge_clearance_map",
        "euclidean_distance_transform",
    ):
        assert name in clearnav.grid.__all__
        assert getattr(clearnav.grid, name) is getattr(clearance_module, name)
    assert set(clearance_module.__all__) <= set(clearnav.grid.__all__)
    assert METRICS == ("euclidean", "manhattan", "chessboard")


def test_docstring_examples() -> None:
    result = doctest.testmod(clearance_module, extraglobs={"np": np}, raise_on_error=False)
    assert result.attempted >= 5
    assert result.failed == 0
