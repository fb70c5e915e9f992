"""Edge clearance: distance from each cell centre to the nearest blocked cell *square*.

Cell ``(x, y)`` is the closed unit square centred on ``(x, y)``. The kernel works
in half cells, so squared distances are integers and every value is exact.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray

import clearnav.grid
from clearnav.errors import ParameterError
from clearnav.grid import (
    ClearanceMap,
    OccupancyGrid,
    clearance_map,
    edge_clearance_map,
)
from clearnav.grid import _distance_kernels as kernels

# Compilation (or loading numba's cache) makes the first example slow.
KERNEL_SETTINGS = settings(deadline=None, max_examples=150)


@st.composite
def small_grids(draw: st.DrawFn, *, max_side: int = 20) -> NDArray[np.bool_]:
    """(H, W) blocked masks, sides 1..max_side (the oracles are O(cells²)), density 0..0.6.

    The empty and the fully blocked map are always among the candidates.
    """
    h = draw(st.integers(min_value=1, max_value=max_side))
    w = draw(st.integers(min_value=1, max_value=max_side))
    kind = draw(st.sampled_from(["random", "random", "random", "empty", "full"]))
    if kind != "random":
        return np.full((h, w), kind == "full")
    density = draw(st.floats(min_value=0.0, max_value=0.6))
    seed = draw(st.integers(min_value=0, max_value=2**32 - 1))
    return np.random.default_rng(seed).random((h, w)) < density


def edge_distance_oracle(blocked: NDArray[np.bool_]) -> NDArray[np.float64]:
    """min over blocked cells of the distance to their unit square; inf if none. O(cells²)."""
    h, w = blocked.shape
    out = np.full((h, w), math.inf)
    sources = [(int(x), int(y)) for y, x in zip(*np.nonzero(blocked), strict=True)]
    for y in range(h):
        for x in range(w):
            for sx, sy in sources:
                gap_x = max(abs(x - sx) - 0.5, 0.0)
                gap_y = max(abs(y - sy) - 0.5, 0.0)
                out[y, x] = min(out[y, x], math.hypot(gap_x, gap_y))
    return out


def squared_half_cell_oracle(blocked: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Like :func:`edge_distance_oracle`, squared and in half cells: exact integers."""
    h, w = blocked.shape
    out = np.full((h, w), math.inf)
    sources = [(int(x), int(y)) for y, x in zip(*np.nonzero(blocked), strict=True)]
    for y in range(h):
        for x in range(w):
            for sx, sy in sources:
                gap_x = max(2 * abs(x - sx) - 1, 0)
                gap_y = max(2 * abs(y - sy) - 1, 0)
                out[y, x] = min(out[y, x], gap_x**2 + gap_y**2)
    return out


def point_to_squares(
    points: NDArray[np.float64], blocked: NDArray[np.bool_]
) -> NDArray[np.float64]:
    """Exact distance from each (x, y) point, shape (N, 2), to the union of blocked squares."""
    ys, xs = np.nonzero(blocked)
    out = np.full(points.shape[0], math.inf)
    if xs.size == 0:
        return out
    for start in range(0, points.shape[0], 4096):
        chunk = points[start : start + 4096]
        gap_x = np.maximum(np.abs(chunk[:, :1] - xs[None, :]) - 0.5, 0.0)
        gap_y = np.maximum(np.abs(chunk[:, 1:] - ys[None, :]) - 0.5, 0.0)
        out[start : start + 4096] = np.hypot(gap_x, gap_y).min(axis=1)
    return out


def _outside_distance(h: int, w: int) -> NDArray[np.float64]:
    """Distance from each cell centre to the outside of an (H, W) map, whose edge is at -0.5."""
    ys, xs = np.mgrid[0:h, 0:w]
    out: NDArray[np.float64] = np.minimum.reduce([xs + 0.5, ys + 0.5, w - 0.5 - xs, h - 0.5 - ys])
    return out


def _assert_matches_oracle(got: NDArray[np.float64], expected: NDArray[np.float64]) -> None:
    np.testing.assert_array_equal(np.isposinf(got), np.isposinf(expected))
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)


# -- hand-drawn maps -----------------------------------------------------------

# x = column to the right, y = row downwards as printed:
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
# Squared distances in half cells worked out by hand, e.g. (4, 0) is 5² + 1² = 26
# from the square of (1, 1) and 1² + 5² = 26 from that of (3, 3); (3, 1) is 3 half
# cells from the square of (1, 1) along x and from that of (3, 3) along y.
HAND_DRAWN_HALF_CELLS_SQ = [
    [2, 1, 2, 10, 26],
    [1, 0, 1, 9, 10],
    [1, 0, 1, 1, 2],
    [1, 0, 0, 0, 1],
    [2, 1, 1, 1, 2],
]


def test_hand_drawn_5x5() -> None:
    got = edge_clearance_map(HAND_DRAWN).distance_cells
    expected = np.sqrt(np.array(HAND_DRAWN_HALF_CELLS_SQ, dtype=np.float64)) / 2
    np.testing.assert_array_equal(got, expected)
    _assert_matches_oracle(got, edge_distance_oracle(HAND_DRAWN))


def test_single_obstacle_neighbours() -> None:
    blocked = np.zeros((5, 5), dtype=bool)
    blocked[2, 2] = True
    got = edge_clearance_map(blocked).distance_cells
    assert got[2, 2] == 0.0
    for x, y in [(1, 2), (3, 2), (2, 1), (2, 3)]:
        assert got[y, x] == 0.5
    for x, y in [(1, 1), (3, 1), (1, 3), (3, 3)]:
        assert got[y, x] == math.sqrt(2) / 2
    assert got[0, 2] == 1.5
    assert got[0, 0] == pytest.approx(1.5 * math.sqrt(2), abs=1e-15)


def test_corridor_row() -> None:
    # # . . . . #  : half a cell from the wall squares beside them, 1.5 further in.
    blocked = np.array([[1, 0, 0, 0, 0, 1]], dtype=bool)
    np.testing.assert_array_equal(
        edge_clearance_map(blocked).distance_cells, [[0.0, 0.5, 1.5, 1.5, 0.5, 0.0]]
    )


def test_border_on_an_empty_map() -> None:
    got = edge_clearance_map(np.zeros((3, 4), dtype=bool), border_is_obstacle=True)
    np.testing.assert_array_equal(
        got.distance_cells, [[0.5, 0.5, 0.5, 0.5], [0.5, 1.5, 1.5, 0.5], [0.5, 0.5, 0.5, 0.5]]
    )
    assert got.border_is_obstacle


def test_no_obstacle_is_inf_and_all_blocked_is_zero() -> None:
    assert np.all(np.isposinf(edge_clearance_map(np.zeros((4, 3), dtype=bool)).distance_cells))
    np.testing.assert_array_equal(
        edge_clearance_map(np.ones((3, 5), dtype=bool)).distance_cells, 0.0
    )


# -- against the oracles ---------------------------------------------------------


@KERNEL_SETTINGS
@given(small_grids())
def test_kernel_equals_oracle(blocked: NDArray[np.bool_]) -> None:
    got = kernels.euclidean_edge_distance(blocked)
    assert got.dtype == np.float64
    assert got.shape == blocked.shape
    _assert_matches_oracle(got, edge_distance_oracle(blocked))
    # sqrt is correctly rounded and halving is exact, so the exact integer squares
    # pin the result bit for bit.
    np.testing.assert_array_equal(got, np.sqrt(squared_half_cell_oracle(blocked)) / 2)
    np.testing.assert_array_equal(got[blocked], 0.0)


@KERNEL_SETTINGS
@given(small_grids())
def test_border_is_obstacle_equals_oracle(blocked: NDArray[np.bool_]) -> None:
    got = edge_clearance_map(blocked, border_is_obstacle=True).distance_cells
    h, w = blocked.shape
    expected = np.minimum(edge_distance_oracle(blocked), _outside_distance(h, w))
    _assert_matches_oracle(got, expected)
    assert np.all(got <= 0.5 * min(h, w))


@KERNEL_SETTINGS
@given(small_grids(), st.booleans())
def test_between_centre_distance_bounds(blocked: NDArray[np.bool_], border: bool) -> None:
    # A blocked square lies within sqrt(2)/2 of its centre and reaches 0.5 towards
    # any point, so centre_edt - sqrt(2)/2 <= edge <= centre_edt - 0.5 off obstacles.
    edge = edge_clearance_map(blocked, border_is_obstacle=border).distance_cells
    centre = clearance_map(blocked, border_is_obstacle=border).distance_cells
    free = ~blocked
    assert np.all(edge[free] >= centre[free] - math.sqrt(2) / 2 - 1e-12)
    assert np.all(edge[free] <= np.maximum(centre[free] - 0.5, 0.0) + 1e-12)
    np.testing.assert_array_equal(np.isposinf(edge), np.isposinf(centre))


@pytest.mark.parametrize(
    "shape",
    [(1, 1), (1, 2), (2, 1), (1, 97), (97, 1), (3, 300), (300, 3)],
)
@pytest.mark.parametrize("density", [0.0, 0.01, 0.2, 0.6, 1.0])
def test_thin_shapes(shape: tuple[int, int], density: float) -> None:
    blocked = np.random.default_rng(7).random(shape) < density
    if density == 1.0:
        blocked[:] = True
    _assert_matches_oracle(kernels.euclidean_edge_distance(blocked), edge_distance_oracle(blocked))


# -- the planning claim ------------------------------------------------------------

_STEPS = [(1, 0), (0, 1), (1, 1), (1, -1)]  # each unordered 8-neighbour pair once
_RADII = st.one_of(
    st.sampled_from([0.0, 0.5, math.sqrt(2) / 2, 1.0, 1.5]),
    st.floats(min_value=0.0, max_value=3.0),
)


def _clear_steps(edge: NDArray[np.float64], radius: float) -> list[tuple[int, int, int, int]]:
    """8-neighbour steps (ax, ay, bx, by) a disc of ``radius`` may take by edge clearance."""
    h, w = edge.shape
    steps = []
    for ay in range(h):
        for ax in range(w):
            for dx, dy in _STEPS:
                bx, by = ax + dx, ay + dy
                if not (0 <= bx < w and 0 <= by < h):
                    continue
                ends_clear = edge[ay, ax] >= radius and edge[by, bx] >= radius
                # A diagonal step passes the corner shared by the two cells beside it.
                sides_clear = dx == 0 or dy == 0 or min(edge[ay, bx], edge[by, ax]) >= radius
                if ends_clear and sides_clear:
                    steps.append((ax, ay, bx, by))
    return steps


@settings(deadline=None, max_examples=80)
@given(small_grids(max_side=12), _RADII, st.booleans())
def test_clear_steps_sweep_a_clear_disc(
    blocked: NDArray[np.bool_], radius: float, border: bool
) -> None:
    edge = edge_clearance_map(blocked, border_is_obstacle=border).distance_cells
    steps = _clear_steps(edge, radius)
    if not steps:
        return
    # With the border as obstacle, the ring of squares just outside the map covers
    # every outside point that is nearest to a point inside it.
    obstacles = np.pad(blocked, 1, constant_values=True) if border else blocked
    offset = 1.0 if border else 0.0
    t = np.linspace(0.0, 1.0, 200)[:, None]
    ends = np.array(steps, dtype=np.float64) + offset
    points = ends[:, None, :2] * (1 - t) + ends[:, None, 2:] * t  # (steps, 200, 2)
    distance = point_to_squares(points.reshape(-1, 2), obstacles)
    assert np.all(distance >= radius - 1e-9), steps[int(np.argmin(distance)) // 200]


def test_diagonal_step_needs_the_side_cells() -> None:
    # . #     (0, 0) -> (1, 1) grazes the corner of the square of (1, 0), although
    # . .     both ends are half a cell from it; the side-cell rule rejects the step.
    blocked = np.array([[0, 1], [0, 0]], dtype=bool)
    edge = edge_clearance_map(blocked).distance_cells
    assert edge[0, 0] == edge[1, 1] == 0.5
    assert (0, 0, 1, 1) not in _clear_steps(edge, 0.5)
    corner = point_to_squares(np.array([[0.5, 0.5]]), blocked)
    assert corner[0] == 0.0


# -- kernel paths ------------------------------------------------------------------

_PURE_PYTHON_SCRIPT = textwrap.dedent(
    """
    import json
    import numpy as np
    from clearnav.grid import _distance_kernels as k
    from clearnav.grid.clearance import edge_clearance_map

    # With the JIT disabled numba hands back the plain Python functions.
    assert not hasattr(k._edge_row_pass, "py_func"), type(k._edge_row_pass)
    assert not hasattr(k._edge_column_pass, "py_func"), type(k._edge_column_pass)
    rng = np.random.default_rng(5)
    grids = [rng.random((9, 13)) < 0.15, np.zeros((4, 3), dtype=bool), np.ones((2, 3), dtype=bool)]
    out = []
    for blocked in grids:
        out.append({
            "edge": k.euclidean_edge_distance(blocked).tolist(),
            "border": edge_clearance_map(blocked, border_is_obstacle=True).distance_cells.tolist(),
        })
    print(json.dumps(out))
    """
)


def test_pure_python_path_agrees_with_jit() -> None:
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    proc = subprocess.run(
        [sys.executable, "-c", _PURE_PYTHON_SCRIPT],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    results = json.loads(proc.stdout)

    assert hasattr(kernels._edge_row_pass, "py_func")  # this process is compiled
    rng = np.random.default_rng(5)
    grids = [
        rng.random((9, 13)) < 0.15,
        np.zeros((4, 3), dtype=bool),
        np.ones((2, 3), dtype=bool),
    ]
    for blocked, pure in zip(grids, results, strict=True):
        np.testing.assert_array_equal(
            np.array(pure["edge"]), kernels.euclidean_edge_distance(blocked)
        )
        np.testing.assert_array_equal(
            np.array(pure["border"]),
            edge_clearance_map(blocked, border_is_obstacle=True).distance_cells,
        )
    assert np.all(np.isposinf(np.array(results[1]["edge"])))


@pytest.mark.parametrize("width", [500, 513])
def test_parallel_and_serial_passes_agree(width: int) -> None:
    # 513 columns and the row count are not multiples of the task blocks (256, 16).
    rng = np.random.default_rng(11)
    blocked = rng.random((kernels.PARALLEL_MIN_CELLS // width + 1, width)) < 0.1
    assert blocked.size >= kernels.PARALLEL_MIN_CELLS
    parallel = kernels.euclidean_edge_distance(blocked)
    serial = np.empty_like(parallel)
    kernels._edge_column_pass_serial(blocked, serial)
    kernels._edge_row_pass_serial(serial)
    np.testing.assert_array_equal(parallel, serial)
    # The full oracle is O(cells²); check a sample of cells against the blocked squares.
    ys = rng.integers(0, blocked.shape[0], 300)
    xs = rng.integers(0, blocked.shape[1], 300)
    expected = point_to_squares(np.stack([xs, ys], axis=1).astype(np.float64), blocked)
    np.testing.assert_allclose(parallel[ys, xs], expected, rtol=0, atol=1e-12)


# -- the ClearanceMap it returns ---------------------------------------------------


def test_fields_resolution_and_unknown_policy() -> None:
    occupied = np.zeros((5, 5), dtype=bool)
    occupied[2, 0] = True
    unknown = np.zeros((5, 5), dtype=bool)
    unknown[2, 4] = True
    grid = OccupancyGrid(occupied, resolution_m=0.05, unknown=unknown)
    safe = edge_clearance_map(grid)
    free = edge_clearance_map(grid, unknown="free")
    assert safe.to_edges and safe.metric == "euclidean" and not safe.border_is_obstacle
    assert safe.resolution_m == 0.05
    assert safe.at(4, 2) == 0.0
    assert free.at(4, 2) == 3.5
    assert safe.distance_m[2, 3] == pytest.approx(0.025)
    assert not safe.distance_cells.flags.writeable
    assert "euclidean to cell edges" in repr(safe)
    assert not clearance_map(grid).to_edges
    assert "to cell edges" not in repr(clearance_map(grid))


def test_to_edges_must_be_a_bool() -> None:
    with pytest.raises(ParameterError, match="to_edges must be a bool, got 1"):
        # The wrong type is the point of the test.
        ClearanceMap(np.zeros((2, 2)), to_edges=1)  # type: ignore[arg-type]
    assert ClearanceMap(np.zeros((2, 2)), to_edges=np.bool_(True)).to_edges is True


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"unknown": "maybe"}, "unknown"),
        ({"border_is_obstacle": "yes"}, "border_is_obstacle must be a bool"),
    ],
)
def test_bad_options_raise_parameter_error(kwargs: dict[str, object], match: str) -> None:
    with pytest.raises(ParameterError, match=match):
        # Wrong option values are the point of the test.
        edge_clearance_map(np.zeros((2, 2), dtype=bool), **kwargs)  # type: ignore[arg-type]


def test_exported_from_grid() -> None:
    assert "edge_clearance_map" in clearnav.grid.__all__
    assert clearnav.grid.edge_clearance_map is clearnav.grid.clearance.edge_clearance_map
    assert "euclidean_edge_distance" in kernels.__all__
