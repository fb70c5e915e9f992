"""Footprints: exact disc vs blocked squares (against a brute-force oracle), the paper's samples."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clearnav.errors import ParameterError
from clearnav.grid import ClearanceParams, OccupancyGrid, navigation_map
from clearnav.robot import ExactFootprint, SampledFootprint, make_footprint


def brute_clearance(grid: OccupancyGrid, x: float, y: float) -> float:
    """Distance to every blocked square and to the map border, the slow obvious way."""
    res, ox, oy = grid.resolution_m, grid.origin_x_m, grid.origin_y_m
    border = min(x - ox, ox + grid.width * res - x, y - oy, oy + grid.height * res - y)
    if border <= 0:
        return 0.0
    best = border
    for j, i in zip(*np.nonzero(grid.blocked("obstacle")), strict=True):
        x0, y0 = ox + i * res, oy + j * res
        dx = max(x0 - x, 0.0, x - (x0 + res))
        dy = max(y0 - y, 0.0, y - (y0 + res))
        best = min(best, math.hypot(dx, dy))
    return best


def room(res: float = 0.05, size: int = 40) -> OccupancyGrid:
    occ = np.zeros((size, size), dtype=bool)
    occ[:, 30] = True  # a wall: column 30 spans x in [1.5, 1.55) m at 5 cm cells
    return OccupancyGrid(occ, resolution_m=res)


@settings(max_examples=60)
@given(
    st.integers(0, 2**32 - 1),
    st.floats(0.0, 0.5),
    st.floats(0.05, 1.5),
    st.lists(st.tuples(st.floats(-0.2, 2.2), st.floats(-0.2, 2.2)), min_size=1, max_size=10),
)
def test_exact_footprint_matches_the_oracle(
    seed: int, density: float, radius: float, points: list[tuple[float, float]]
) -> None:
    rng = np.random.default_rng(seed)
    occ = rng.random((10, 12)) < density
    unknown = rng.random((10, 12)) < 0.05
    grid = OccupancyGrid(occ, resolution_m=0.2, origin_x_m=-0.1, origin_y_m=0.05, unknown=unknown)
    fp = ExactFootprint(grid, radius)
    for x, y in points:
        want = brute_clearance(grid, x, y)
        assert fp.clearance_m(x, y) == pytest.approx(want, abs=1e-12)
        if abs(want - radius) > 1e-9:  # away from the exact tie
            assert fp.collides(x, y, 0.0) == (want < radius)


def test_quick_accept_needs_a_full_cell_diagonal() -> None:
    # The robot centre at the corner it shares with a diagonal blocked cell: the EDT
    # of its own cell is √2 cells, so "EDT − half a diagonal >= radius" would accept.
    occ = np.zeros((4, 4), dtype=bool)
    occ[1, 1] = True
    fp = ExactFootprint(OccupancyGrid(occ, resolution_m=1.0), 0.5)
    assert fp.clearance_m(2.0, 2.0) == 0.0
    assert fp.collides(2.0, 2.0 + 1e-9, 0.0)


def test_both_models_agree_on_hand_made_cases() -> None:
    grid = room()
    models = [ExactFootprint(grid, 0.2), SampledFootprint(grid, 0.2, 8)]
    for fp in models:
        assert not fp.collides(1.0, 1.0, 0.0)  # 0.5 m from the wall
        assert fp.collides(1.52, 1.0, 0.0)  # centre inside the wall
        assert fp.collides(1.33, 1.0, 0.0)  # rim sample at yaw 0 lands in the wall (1.53 m)
        assert fp.collides(0.1, 1.0, 0.0)  # the disc pokes out of the map
        assert not fp.collides(1.29, 1.0, 0.0)  # 0.21 m from the wall face
        assert fp.clearance_m(1.0, 1.0) == pytest.approx(0.5)


def test_exact_model_catches_a_one_cell_obstacle_between_the_samples() -> None:
    occ = np.zeros((40, 40), dtype=bool)
    occ[20, 22] = True  # cell spans x [1.10, 1.15), y [1.00, 1.05): 0.1 m from the centre
    grid = OccupancyGrid(occ, resolution_m=0.05)
    sampled = SampledFootprint(grid, 0.2, 8)
    exact = ExactFootprint(grid, 0.2)
    pose = (1.0, 0.99, 0.3)  # rotated so that no rim sample lands on the cell
    assert not sampled.collides(*pose)
    assert exact.collides(*pose)
    assert exact.clearance_m(1.0, 0.99) == pytest.approx(math.hypot(0.1, 0.01))


def test_sampled_points_rotate_with_yaw() -> None:
    fp = SampledFootprint(room(), 0.2, 4)
    pts = fp.sample_points(1.0, 1.0, math.pi / 2)
    assert len(pts) == 5 and pts[0] == (1.0, 1.0)
    assert pts[1] == pytest.approx((1.0, 1.2))


def test_make_footprint_and_bad_input() -> None:
    grid = room()
    assert isinstance(make_footprint("exact", grid, 0.2), ExactFootprint)
    assert make_footprint("sampled", grid, 0.2, rim_points=16).rim_points == 16  # type: ignore[attr-defined]
    with pytest.raises(ParameterError, match="footprint"):
        make_footprint("polygon", grid, 0.2)  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="radius_m"):
        ExactFootprint(grid, 0.0)
    with pytest.raises(ParameterError, match="radius_m"):
        SampledFootprint(grid, -0.2)
    with pytest.raises(ParameterError, match="rim_points"):
        SampledFootprint(grid, 0.2, 0)
    with pytest.raises(ParameterError, match="radius_m is required"):
        ExactFootprint(grid)
    assert ExactFootprint(navigation_map(grid, robot_radius_m=0.3)).radius_m == 0.3


def test_the_footprint_sees_the_navigation_maps_unknown_policy() -> None:
    grid = room()
    unknown = np.zeros(grid.shape, dtype=bool)
    unknown[5, 5] = True
    g2 = OccupancyGrid(grid.occupied, resolution_m=0.05, unknown=unknown)
    x, y = g2.cell_to_world(5, 5)
    assert ExactFootprint(g2, 0.05).collides(x, y)
    free = navigation_map(g2, ClearanceParams(unknown="free"), robot_radius_m=0.05)
    assert not ExactFootprint(free).collides(x, y)
