"""The preferred-clearance band: corridors crossed down the middle, open space flat, doors open.

Scenes are hand-built at 0.05 m/cell for a 0.2 m robot with the default 0.1 m
safety margin: the floor F is 0.3 m (6 cells) to obstacle edges, so the
narrowest passage the robot fits through is 2F = 12 cells plus the one cell its
centre needs, 13 cells.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clearnav.errors import ParameterError
from clearnav.grid import ClearanceParams, NavigationMap, OccupancyGrid
from clearnav.planning import GridPlanner, PenaltyParams, fit_inflation
from clearnav.planning.search import band_multiplier
from tests.support.oracles import dijkstra_cost

RES = 0.05
RADIUS = 0.2
FLOOR_CELLS = 6  # (0.2 + 0.1) / 0.05


def _nav(occ: np.ndarray) -> NavigationMap:
    return NavigationMap.build(OccupancyGrid(occ, resolution_m=RES), ClearanceParams(),
                               robot_radius_m=RADIUS)  # fmt: skip


def _band(nav: NavigationMap, **kw: float) -> GridPlanner:
    return GridPlanner(nav, "clearance-astar", penalty="band", **kw)  # type: ignore[arg-type]


@settings(max_examples=200, deadline=None)
@given(d=st.floats(0.0, 40.0), floor=st.floats(0.0, 10.0), span=st.floats(0.1, 20.0),
       lam=st.floats(0.0, 100.0), p=st.floats(1.0, 8.0))  # fmt: skip
def test_the_multiplier_rises_from_one_at_the_preferred_clearance_to_one_plus_lambda(
    d: float, floor: float, span: float, lam: float, p: float
) -> None:
    preferred = floor + span
    m = float(band_multiplier(d, floor_cells=floor, preferred_cells=preferred, weight=lam,
                              exponent=p))  # fmt: skip
    if d >= preferred:
        assert m == 1.0
    elif d <= floor:
        assert m == pytest.approx(1.0 + lam)
    else:
        assert m == pytest.approx(1.0 + lam * ((preferred - d) / span) ** p)
    nearer = float(band_multiplier(d * 0.5, floor_cells=floor, preferred_cells=preferred,
                                   weight=lam, exponent=p))  # fmt: skip
    assert nearer >= m  # closer to the wall never costs less


def corridor(width_cells: int, length_cells: int = 120) -> np.ndarray:
    """Two walls along x with ``width_cells`` free rows between them (rows 1..width)."""
    occ = np.zeros((width_cells + 2, length_cells), dtype=bool)
    occ[0, :] = occ[-1, :] = True
    return occ


@pytest.mark.parametrize("width", [13, 14, 17, 20, 24])
def test_a_corridor_narrower_than_twice_the_preferred_clearance_is_crossed_in_its_middle(
    width: int,
) -> None:
    occ = corridor(width)
    nav = _nav(occ)
    rows = np.flatnonzero(nav.passable[:, 10])
    # Both ends on the passable row nearest one wall: the shortest path runs along
    # that row, the band's leaves it for the middle.
    r = _band(nav, preferred_clearance=0.6).plan((10, int(rows[0])), (109, int(rows[0])))
    assert r.found
    centre = (width + 1) / 2.0  # rows 1..width, the walls on 0 and width + 1
    middle = r.path_cells[(r.path_cells[:, 0] > 30) & (r.path_cells[:, 0] < 90)]
    assert np.all(np.abs(middle[:, 1] - centre) <= 1.0)


@pytest.mark.parametrize("door", [13, 14, 16, 18, 20, 24])
def test_every_door_from_the_narrowest_the_robot_fits_to_six_radii_passes_at_its_middle(
    door: int,
) -> None:
    occ = np.zeros((80, 120), dtype=bool)
    occ[0, :] = occ[-1, :] = True
    occ[:, 0] = occ[:, -1] = True
    occ[:, 60] = True
    top = 40 - door // 2
    occ[top : top + door, 60] = False
    nav = _nav(occ)
    r = _band(nav).plan((20, 15), (100, 65))
    assert r.found
    at_door = r.path_cells[r.path_cells[:, 0] == 60][:, 1]
    centre = top + (door - 1) / 2.0
    assert np.all(np.abs(at_door - centre) <= 1.0)


def test_open_space_beyond_the_preferred_clearance_costs_length_alone() -> None:
    # A hall with a pillar: every shortest path between the two points keeps far
    # more than P, so the band plan is as short as A*'s and costs exactly that.
    occ = np.zeros((120, 160), dtype=bool)
    occ[0, :] = occ[-1, :] = True
    occ[:, 0] = occ[:, -1] = True
    occ[90:100, 20:30] = True
    nav = _nav(occ)
    r = _band(nav, preferred_clearance=0.6).plan((30, 30), (130, 70))
    shortest = dijkstra_cost(~nav.passable, (30, 30), (130, 70))
    assert r.found
    assert r.length_cells == pytest.approx(shortest, abs=1e-9)
    # Length alone, but for the tie-break between equally cheap paths (a millionth).
    assert r.cost == pytest.approx(shortest, rel=1e-6)


def test_a_preferred_clearance_not_above_the_floor_is_refused() -> None:
    nav = _nav(corridor(20))
    with pytest.raises(ParameterError, match=r"preferred_clearance 0.3 m must exceed"):
        _band(nav, preferred_clearance=0.3)
    with pytest.raises(ParameterError, match="preferred_clearance"):
        PenaltyParams(penalty="band", preferred_clearance=math.nan)
    with pytest.raises(ParameterError, match="penalty_exponent"):
        PenaltyParams(penalty="band", penalty_exponent=0.5)


def test_the_nav2_fit_imitates_the_band_and_reports_its_error() -> None:
    occ = np.zeros((100, 160), dtype=bool)
    occ[0, :] = occ[-1, :] = True
    occ[30:70, 50:60] = True
    nav = _nav(occ)
    pen = PenaltyParams(penalty="band", preferred_clearance=0.8, weight=8.0)
    fit = fit_inflation(nav, pen)
    assert fit.cells > 0
    assert 0.3 <= fit.inflation_radius_m <= 1.6
    assert fit.cost_travel_multiplier > 0.0
    # The fit is far better than no inflation at all (factor 1 everywhere).
    body = nav.body_clearance.distance_cells
    keep = nav.passable & (body < 2 * 0.8 / RES)
    band = band_multiplier(body[keep], floor_cells=FLOOR_CELLS, preferred_cells=0.8 / RES,
                           weight=8.0, exponent=2.0)  # fmt: skip
    flat_rms = float(np.sqrt(np.mean((band - 1.0) ** 2)))
    assert fit.rms_error < 0.5 * flat_rms
    assert fit.max_error >= fit.rms_error
    with pytest.raises(ParameterError, match="band"):
        fit_inflation(nav, PenaltyParams())
