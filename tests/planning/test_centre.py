"""Width-aware centring (``penalty="centre"``): every passage crossed down its middle.

The same scenes as tests/planning/test_band.py (0.05 m/cell, a 0.2 m robot, the
0.3 m floor: 6 cells to obstacle edges, so 13 cells is the narrowest passage it
fits through), with corridors up to 60 cells (3 m) wide, far beyond any band.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clearnav.errors import ParameterError
from clearnav.grid import ClearanceParams, NavigationMap, OccupancyGrid
from clearnav.planning import GridPlanner
from clearnav.planning.search import centre_multiplier
from tests.planning.test_band import corridor

RES = 0.05


def _nav(occ: np.ndarray) -> NavigationMap:
    return NavigationMap.build(OccupancyGrid(occ, resolution_m=RES), ClearanceParams(),
                               robot_radius_m=0.2)  # fmt: skip


def _centre(nav: NavigationMap, weight: float = 8.0) -> GridPlanner:
    return GridPlanner(nav, "clearance-astar", penalty="centre", weight=weight)


@settings(max_examples=200, deadline=None)
@given(d=st.floats(0.0, 50.0, allow_subnormal=False), e=st.floats(0.0, 50.0, allow_subnormal=False),
       scale=st.floats(0.1, 10.0),
       lam=st.floats(0.0, 100.0), p=st.floats(1.0, 8.0))  # fmt: skip
def test_the_factor_depends_on_the_relative_position_only(
    d: float, e: float, scale: float, lam: float, p: float
) -> None:
    a = float(centre_multiplier(np.array([d]), np.array([e]), weight=lam, exponent=p)[0])
    b = float(centre_multiplier(np.array([d * scale]), np.array([e * scale]), weight=lam,
                                exponent=p)[0])  # fmt: skip
    assert a == pytest.approx(b, rel=1e-9, abs=1e-12)
    assert 1.0 <= a <= 1.0 + lam + 1e-9


@pytest.mark.parametrize("width", [13, 14, 17, 24, 40, 60])
def test_a_corridor_of_any_width_is_crossed_within_a_cell_of_its_centre_line(width: int) -> None:
    nav = _nav(corridor(width, length_cells=200))
    rows = np.flatnonzero(nav.passable[:, 10])
    # Both ends beside one wall: the shortest path hugs it, the centred one leaves it.
    r = _centre(nav).plan((10, int(rows[0])), (189, int(rows[0])))
    assert r.found
    middle = r.path_cells[(r.path_cells[:, 0] > 60) & (r.path_cells[:, 0] < 140)]
    assert np.all(np.abs(middle[:, 1] - (width + 1) / 2.0) <= 1.0)


@pytest.mark.parametrize("door", [13, 14, 16, 18, 20, 24])
def test_every_door_passes_at_its_middle(door: int) -> None:
    occ = np.zeros((80, 120), dtype=bool)
    occ[0, :] = occ[-1, :] = True
    occ[:, 60] = True
    top = 40 - door // 2
    occ[top : top + door, 60] = False
    r = _centre(_nav(occ)).plan((20, 15), (100, 65))
    assert r.found
    at_door = r.path_cells[r.path_cells[:, 0] == 60][:, 1]
    assert np.all(np.abs(at_door - (top + (door - 1) / 2.0)) <= 1.0)


def test_an_l_shaped_corridor_is_centred_round_its_bend() -> None:
    occ = np.ones((120, 120), dtype=bool)
    occ[10:30, 10:110] = False  # along x, rows 10..29
    occ[10:110, 90:110] = False  # down y, columns 90..109
    nav = _nav(occ)
    r = _centre(nav).plan((16, 10 + 6), (90 + 6, 103))
    assert r.found
    along = r.path_cells[(r.path_cells[:, 0] > 25) & (r.path_cells[:, 0] < 75)]
    assert np.all(np.abs(along[:, 1] - 19.5) <= 1.0)
    down = r.path_cells[(r.path_cells[:, 1] > 45) & (r.path_cells[:, 1] < 95)]
    assert np.all(np.abs(down[:, 0] - 99.5) <= 1.0)


def test_a_plain_grid_has_no_medial_axis_to_centre_on() -> None:
    with pytest.raises(ParameterError, match="needs a NavigationMap"):
        GridPlanner(corridor(20), "clearance-astar", penalty="centre")


@settings(max_examples=200, deadline=None)
@given(d=st.floats(0.0, 5.0, allow_subnormal=False), e=st.floats(0.0, 5.0, allow_subnormal=False),
       alpha=st.floats(0.05, 3.0), d_max=st.floats(0.1, 4.0))  # fmt: skip
def test_dolgovs_field_is_as_written(d: float, e: float, alpha: float, d_max: float) -> None:
    from clearnav.planning.search import voronoi_field

    rho = float(voronoi_field(np.array([d]), np.array([e]), alpha_m=alpha, max_m=d_max)[0])
    if d >= d_max or d + e == 0.0:
        assert rho == 0.0
    else:
        want = alpha / (alpha + d) * e / (d + e) * ((d - d_max) / d_max) ** 2
        assert rho == pytest.approx(want, rel=1e-12, abs=1e-15)
    assert 0.0 <= rho <= 1.0


def test_dolgovs_field_plans_on_a_navigation_map_and_not_on_a_plain_grid() -> None:
    nav = _nav(corridor(24, length_cells=200))
    rows = np.flatnonzero(nav.passable[:, 10])
    field = GridPlanner(nav, "clearance-astar", penalty="voronoi", weight=16.0,
                        preferred_clearance=1.0, voronoi_alpha=0.5)  # fmt: skip
    r = field.plan((10, int(rows[0])), (189, int(rows[0])))
    plain = GridPlanner(nav, "astar", tie_break="none").plan((10, int(rows[0])),
                                                             (189, int(rows[0])))  # fmt: skip
    assert r.found and r.optimal
    d = nav.body_clearance.distance_cells
    assert (
        d[r.path_cells[:, 1], r.path_cells[:, 0]].mean()
        > d[plain.path_cells[:, 1], plain.path_cells[:, 0]].mean()
    )
    with pytest.raises(ParameterError, match="needs a NavigationMap"):
        GridPlanner(corridor(20), "clearance-astar", penalty="voronoi")
