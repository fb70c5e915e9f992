"""Edge clearance: distance from each cell centre to the nearest blocked cell *square*.

Cell ``(x, y)`` is the closed unit square centred on ``(x, y)``. Squared distances
are exact multiples of 1/4 cell², so every value is exact. The kernel against its
oracles, on thin and parallel-sized maps and without the JIT, is tested in
``test_distance_kernels.py``; the hand-drawn 5x5 map and the options shared with
:func:`clearance_map` in ``test_clearance.py``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray

from clearnav.grid import clearance_map, edge_clearance_map
from tests.support.oracles import border_distance, brute_force_edge_distance, point_to_squares
from tests.support.strategies import blocked_grids

# Compilation (or loading numba's cache) makes the first example slow.
KERNEL_SETTINGS = settings(deadline=None, max_examples=150)


# -- hand-drawn maps -----------------------------------------------------------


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
@given(blocked_grids(max_side=20))
def test_border_is_obstacle_equals_oracle(blocked: NDArray[np.bool_]) -> None:
    got = edge_clearance_map(blocked, border_is_obstacle=True).distance_cells
    h, w = blocked.shape
    # The outside's edge is half a cell nearer than the centres of the ring beyond it.
    expected = np.minimum(brute_force_edge_distance(blocked), border_distance(h, w) - 0.5)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)
    assert np.all(got <= 0.5 * min(h, w))


@KERNEL_SETTINGS
@given(blocked_grids(max_side=20), st.booleans())
def test_between_centre_distance_bounds(blocked: NDArray[np.bool_], border: bool) -> None:
    # A blocked square lies within sqrt(2)/2 of its centre and reaches 0.5 towards
    # any point, so centre_edt - sqrt(2)/2 <= edge <= centre_edt - 0.5 off obstacles.
    edge = edge_clearance_map(blocked, border_is_obstacle=border).distance_cells
    centre = clearance_map(blocked, border_is_obstacle=border).distance_cells
    free = ~blocked
    assert np.all(edge[free] >= centre[free] - math.sqrt(2) / 2 - 1e-12)
    assert np.all(edge[free] <= np.maximum(centre[free] - 0.5, 0.0) + 1e-12)
    np.testing.assert_array_equal(np.isposinf(edge), np.isposinf(centre))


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
@given(blocked_grids(max_side=12), _RADII, st.booleans())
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
