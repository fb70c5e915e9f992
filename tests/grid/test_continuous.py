"""ClearanceField: exact clearance of points and segments against brute-force oracles."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from clearnav.errors import ParameterError
from clearnav.grid import ClearanceParams, OccupancyGrid, navigation_map
from clearnav.grid.continuous import ClearanceField
from tests.support.strategies import blocked_grids


def _blocked_cells(blocked: np.ndarray, border: bool) -> np.ndarray:
    """(K, 2) cells [i, j] that are blocked, the ring outside the map included when ``border``."""
    h, w = blocked.shape
    pad = np.full((h + 2, w + 2), border)
    pad[1:-1, 1:-1] = blocked
    j, i = np.nonzero(pad)
    return np.column_stack([i - 1, j - 1]).astype(np.float64)


def oracle(points_cells: np.ndarray, cells: np.ndarray, edges: bool) -> np.ndarray:
    """Distance from each point (cell units, centre (i, j) at (i, j)) to the nearest blocked square/centre."""
    if len(cells) == 0:
        return np.full(len(points_cells), np.inf)
    d = np.abs(points_cells[:, None, :] - cells[None, :, :])
    if edges:
        d = np.maximum(d - 0.5, 0.0)
    return np.sqrt((d**2).sum(axis=2)).min(axis=1)


def _nav(blocked: np.ndarray, border: str, res: float = 1.0, d_min: float | None = None):
    grid = OccupancyGrid(blocked, resolution_m=res)
    return navigation_map(grid, ClearanceParams(border=border, safety_margin_m=0.0, d_min=d_min))


@given(blocked_grids(max_side=12), st.sampled_from(["open", "obstacle"]),
       st.sampled_from(["edges", "centres"]), st.integers(0, 2**32 - 1))  # fmt: skip
def test_point_values_equal_the_brute_force_distance(blocked, border, to, seed) -> None:
    nav = _nav(blocked, border)
    field = ClearanceField(nav, to=to)
    h, w = blocked.shape
    rng = np.random.default_rng(seed)
    pts = np.column_stack([rng.uniform(0, w, 20), rng.uniform(0, h, 20)])  # metres, 1 m/cell
    want = oracle(pts - 0.5, _blocked_cells(blocked, border == "obstacle"), to == "edges")
    got = np.array([field.at(x, y) for x, y in pts])
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)


@given(blocked_grids(max_side=12), st.sampled_from(["open", "obstacle"]),
       st.sampled_from(["edges", "centres"]), st.integers(0, 2**32 - 1))  # fmt: skip
def test_segment_minimum_is_bracketed_by_dense_samples(blocked, border, to, seed) -> None:
    nav = _nav(blocked, border)
    field = ClearanceField(nav, to=to)
    h, w = blocked.shape
    rng = np.random.default_rng(seed)
    cells = _blocked_cells(blocked, border == "obstacle")
    for _ in range(5):
        a = np.array([rng.uniform(0, w), rng.uniform(0, h)])
        b = np.array([rng.uniform(0, w), rng.uniform(0, h)])
        exact = field.segment_min(a, b)
        n = 2000
        t = np.linspace(0.0, 1.0, n)[:, None]
        samples = oracle(a + t * (b - a) - 0.5, cells, to == "edges")
        gap = float(np.hypot(*(b - a))) / (n - 1)
        if math.isinf(samples.min()):
            assert math.isinf(exact)
            continue
        # The true minimum is at most the least sample, and at least that minus half a gap.
        assert exact <= samples.min() + 1e-9
        assert exact >= samples.min() - gap / 2 - 1e-9


def test_hand_computed_segments() -> None:
    blocked = np.zeros((5, 5), dtype=bool)
    blocked[2, 2] = True  # the square [2, 3] x [2, 3] m
    field = ClearanceField(_nav(blocked, "open"))
    assert field.segment_min((0.5, 1.5), (4.5, 1.5)) == pytest.approx(0.5)
    assert field.segment_min((0.5, 0.5), (4.5, 4.5)) == 0.0  # crosses the square
    assert field.segment_min((0.5, 4.5), (1.5, 3.5)) == pytest.approx(math.hypot(0.5, 0.5))
    # The corner (3, 3) is nearest to the segment's middle (3.25, 3.25); its ends are 1 m off.
    assert field.segment_min((2.5, 4.0), (4.0, 2.5)) == pytest.approx(0.5 / math.sqrt(2))
    centres = ClearanceField(_nav(blocked, "open"), to="centres")
    assert centres.segment_min((0.5, 1.5), (4.5, 1.5)) == pytest.approx(1.0)


def test_resolution_and_origin_scale_the_answer() -> None:
    blocked = np.zeros((5, 5), dtype=bool)
    blocked[2, 2] = True
    grid = OccupancyGrid(blocked, resolution_m=0.1, origin_x_m=-3.0, origin_y_m=2.0)
    field = ClearanceField(navigation_map(grid, ClearanceParams(border="open")))
    # The square spans x in [-2.8, -2.7], y in [2.2, 2.3].
    assert field.at(-2.75, 2.0) == pytest.approx(0.2)
    assert field.segment_min((-3.0, 2.05), (-2.5, 2.05)) == pytest.approx(0.15)


def test_keeps_is_exact_at_the_floor() -> None:
    blocked = np.zeros((7, 7), dtype=bool)
    blocked[3, 3] = True
    field = ClearanceField(_nav(blocked, "open"))
    line = [(0.5, 2.0), (6.5, 2.0)]  # 1 m below the square's lower edge at y = 3
    assert field.polyline_min(line) == pytest.approx(1.0)
    assert field.keeps(line, 1.0)
    assert not field.keeps(line, 1.0 + 1e-6)
    assert field.keeps([(0.5, 0.5)], 0.0)


def test_polyline_mean_of_a_line_parallel_to_a_wall() -> None:
    blocked = np.zeros((6, 8), dtype=bool)
    blocked[5, :] = True  # the top row: its lower edge at y = 5
    field = ClearanceField(_nav(blocked, "open"))
    assert field.polyline_mean([(0.5, 2.0), (7.5, 2.0)]) == pytest.approx(3.0)
    assert field.polyline_mean([(0.5, 1.0), (0.5, 4.0)]) == pytest.approx(2.5)


def test_bad_input_is_refused() -> None:
    field = ClearanceField(_nav(np.zeros((4, 4), dtype=bool), "open"))
    with pytest.raises(ParameterError, match="outside the map"):
        field.at(5.0, 1.0)
    with pytest.raises(ParameterError, match="outside the map"):
        field.segment_min((0.5, 0.5), (9.0, 0.5))
    with pytest.raises(ParameterError, match="finite"):
        field.at(math.nan, 1.0)
    with pytest.raises(ParameterError, match="at least one point"):
        field.polyline_min(np.zeros((0, 2)))
    with pytest.raises(ParameterError, match="NavigationMap"):
        ClearanceField(np.zeros((3, 3)))  # type: ignore[arg-type]
    assert math.isinf(field.at(1.0, 1.0))  # nothing blocked, border open


def test_floor_follows_the_map() -> None:
    blocked = np.zeros((10, 10), dtype=bool)
    grid = OccupancyGrid(blocked, resolution_m=0.1)
    nav = navigation_map(grid, robot_radius_m=0.2)  # + 0.1 m margin, to edges
    assert ClearanceField(nav).floor_m == pytest.approx(0.3)
    d_min = navigation_map(grid, ClearanceParams(d_min=2.0))
    field = ClearanceField(d_min)
    assert field.to == "centres" and field.floor_m == pytest.approx(0.2)
