"""Plans never enter a keep-out polygon, whichever planner and cost made them (exact test)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from clearnav.grid import (
    ClearanceParams,
    KeepoutZone,
    NavigationMap,
    OccupancyGrid,
    Polygon,
    Zones,
    path_enters_keepout,
)
from clearnav.planning import GridPlanner

RES = 0.1
PLANNERS: list[tuple[str, dict[str, object]]] = [
    ("astar", {}),
    ("dijkstra", {}),
    ("clearance-astar", {"penalty": "path"}),
    ("clearance-astar", {"penalty": "band", "preferred_clearance": 0.5}),
    ("clearance-astar", {"penalty": "centre"}),
]


def _polygon(rng: np.random.Generator, w_m: float, h_m: float) -> Polygon:
    """A random star-shaped (so simple) polygon of 3-9 vertices inside the map."""
    n = int(rng.integers(3, 10))
    # One vertex per sector of the circle: every gap is under pi, so the polygon is star-shaped.
    angles = (np.arange(n) + rng.uniform(0.0, 0.8, n)) * (2 * np.pi / n)
    radii = rng.uniform(0.1, 0.25, n) * min(w_m, h_m)
    cx, cy = rng.uniform(0.2, 0.8) * w_m, rng.uniform(0.2, 0.8) * h_m
    return Polygon(np.column_stack([cx + radii * np.cos(angles), cy + radii * np.sin(angles)]))


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([0.0, 0.1, 0.2]), st.booleans(), st.booleans())
def test_no_planner_enters_a_random_keepout_polygon(
    seed: int, radius_m: float, margin: bool, cut: bool
) -> None:
    rng = np.random.default_rng(seed)
    h, w = (int(v) for v in rng.integers(12, 40, 2))
    occ = rng.random((h, w)) < rng.uniform(0.0, 0.15)
    zones = Zones(keepout=tuple(KeepoutZone(_polygon(rng, w * RES, h * RES), name=f"k{i}")
                                for i in range(int(rng.integers(1, 4)))))  # fmt: skip
    policy = ClearanceParams(safety_margin_m=0.1 if margin else 0.0)
    nav = NavigationMap.build(OccupancyGrid(occ, resolution_m=RES), policy,
                              robot_radius_m=radius_m, zones=zones)  # fmt: skip
    free = np.argwhere(nav.passable)
    if free.shape[0] < 2:
        return
    for _ in range(3):
        (sy, sx), (gy, gx) = free[rng.choice(free.shape[0], 2, replace=False)]
        for name, kw in PLANNERS:
            planner = GridPlanner(nav, name, corner_cutting=cut, **kw)  # type: ignore[arg-type]
            result = planner.plan((int(sx), int(sy)), (int(gx), int(gy)))
            if result.found:
                assert not path_enters_keepout(zones, result.path_world_m), (name, kw)


def test_a_wall_of_keepout_forces_the_detour_a_wall_would() -> None:
    occ = np.zeros((30, 40), dtype=bool)
    grid = OccupancyGrid(occ, resolution_m=RES)
    band = KeepoutZone([[1.95, 0.0], [2.05, 0.0], [2.05, 1.6], [1.95, 1.6]], name="barrier")
    zones = Zones(keepout=(band,))
    nav = NavigationMap.build(grid, robot_radius_m=0.1, zones=zones)
    walled = occ.copy()
    walled[:16, 19:21] = True  # the cells the thin polygon overlaps
    assert np.array_equal(nav.keepout, walled)
    wall = NavigationMap.build(OccupancyGrid(walled, resolution_m=RES), robot_radius_m=0.1)
    a = GridPlanner(nav, "astar").plan((5, 5), (35, 5))
    b = GridPlanner(wall, "astar").plan((5, 5), (35, 5))
    assert a.found and np.array_equal(a.path_cells, b.path_cells) and a.cost == b.cost
    assert not path_enters_keepout(zones, a.path_world_m)
