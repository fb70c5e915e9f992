"""Zones: exact rasterisation, point and segment tests, against exact rational oracles.

The oracles work in :class:`fractions.Fraction`: the area a polygon (outer ring
less its holes) shares with a cell square, by Sutherland-Hodgman clipping of each
ring against the square (exact for any simple ring and a convex window); the
closed point-in-polygon test; and the segment test (cut the segment where it meets
a ring, test each open piece's midpoint). Random polygons have vertices on a
lattice of 1/4 cell, so that the float code has exact inputs and every boundary
case (an edge on a grid line, a vertex on a corner) is hit often.
"""

from __future__ import annotations

import itertools
import json
import math
import os
import subprocess
import sys
import textwrap
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from clearnav.errors import MapError, ParameterError
from clearnav.grid import OccupancyGrid
from clearnav.grid import _zones_kernels as kernels
from clearnav.grid.zones import (
    KeepoutZone,
    Polygon,
    SpeedZone,
    ZoneMask,
    Zones,
    keepout_mask,
    path_enters_keepout,
    segment_enters_polygon,
    speed_cap_at,
    speed_limit_map,
)

F = Fraction
Point = tuple[Fraction, Fraction]
Ring = list[Point]

# A grid with a dyadic resolution and origin: world -> cell is exact in floats.
RES = 0.25
ORIGIN = (-1.5, 0.75)


# -- exact oracles -------------------------------------------------------------------
def _clip(ring: Ring, inside, cut) -> Ring:  # type: ignore[no-untyped-def]
    out: Ring = []
    for k, cur in enumerate(ring):
        prev = ring[k - 1]
        if inside(cur):
            if not inside(prev):
                out.append(cut(prev, cur))
            out.append(cur)
        elif inside(prev):
            out.append(cut(prev, cur))
    return out


def _clip_square(ring: Ring, x0: Fraction, y0: Fraction, x1: Fraction, y1: Fraction) -> Ring:
    def at_x(x: Fraction):  # type: ignore[no-untyped-def]
        return lambda p, q: (x, p[1] + (q[1] - p[1]) * (x - p[0]) / (q[0] - p[0]))

    def at_y(y: Fraction):  # type: ignore[no-untyped-def]
        return lambda p, q: (p[0] + (q[0] - p[0]) * (y - p[1]) / (q[1] - p[1]), y)

    for inside, cut in (
        (lambda p: p[0] >= x0, at_x(x0)),
        (lambda p: p[0] <= x1, at_x(x1)),
        (lambda p: p[1] >= y0, at_y(y0)),
        (lambda p: p[1] <= y1, at_y(y1)),
    ):
        if not ring:
            return ring
        ring = _clip(ring, inside, cut)
    return ring


def _area(ring: Ring) -> Fraction:
    s = F(0)
    for k, (x, y) in enumerate(ring):
        px, py = ring[k - 1]
        s += px * y - x * py
    return abs(s) / 2


def overlap_area(
    rings: list[Ring], x0: Fraction, y0: Fraction, x1: Fraction, y1: Fraction
) -> Fraction:
    outer, *holes = rings
    area = _area(_clip_square(outer, x0, y0, x1, y1))
    for hole in holes:
        area -= _area(_clip_square(hole, x0, y0, x1, y1))
    return area


def oracle_mask(polygons: list[list[Ring]], h: int, w: int) -> np.ndarray:
    """Cells (in cell units, square [i, i+1] x [j, j+1]) sharing positive area with a polygon."""
    out = np.zeros((h, w), dtype=bool)
    for rings in polygons:
        for j in range(h):
            for i in range(w):
                if not out[j, i] and overlap_area(rings, F(i), F(j), F(i + 1), F(j + 1)) > 0:
                    out[j, i] = True
    return out


def _orient(a: Point, b: Point, c: Point) -> Fraction:
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def _on_segment(p: Point, a: Point, b: Point) -> bool:
    return (
        _orient(a, b, p) == 0
        and min(a[0], b[0]) <= p[0] <= max(a[0], b[0])
        and min(a[1], b[1]) <= p[1] <= max(a[1], b[1])
    )


def _edges(rings: list[Ring]):  # type: ignore[no-untyped-def]
    for ring in rings:
        for k in range(len(ring)):
            yield ring[k - 1], ring[k]


def oracle_point(rings: list[Ring], p: Point) -> int:
    """1 strictly inside, 0 on a ring, -1 outside (exact)."""
    inside = False
    for a, b in _edges(rings):
        if _on_segment(p, a, b):
            return 0
        if (a[1] > p[1]) != (b[1] > p[1]):
            x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            if p[0] < x:
                inside = not inside
    return 1 if inside else -1


def oracle_segment(rings: list[Ring], a: Point, b: Point) -> bool:
    """Whether the closed segment ab has a point strictly inside (exact)."""
    if a == b:
        return oracle_point(rings, a) == 1
    d = (b[0] - a[0], b[1] - a[1])
    ts = {F(0), F(1)}

    def param(p: Point) -> Fraction:
        return ((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / (d[0] ** 2 + d[1] ** 2)

    for c, e in _edges(rings):
        for v in (c, e):
            if _on_segment(v, a, b):
                ts.add(param(v))
        for v in (a, b):
            if _on_segment(v, c, e):
                ts.add(param(v))
        d1, d2 = _orient(a, b, c), _orient(a, b, e)
        d3, d4 = _orient(c, e, a), _orient(c, e, b)
        if d1 * d2 < 0 and d3 * d4 < 0:
            ts.add(d3 / (d3 - d4))
    cuts = sorted(t for t in ts if 0 <= t <= 1)
    for t0, t1 in itertools.pairwise(cuts):
        tm = (t0 + t1) / 2
        if oracle_point(rings, (a[0] + tm * d[0], a[1] + tm * d[1])) == 1:
            return True
    return False


# -- conversions ---------------------------------------------------------------------
def to_world(rings: list[Ring]) -> Polygon:
    """A Polygon in metres from rings in cell units of the test grid."""
    world = [
        np.array([[ORIGIN[0] + float(x) * RES, ORIGIN[1] + float(y) * RES] for x, y in ring])
        for ring in rings
    ]
    return Polygon(world[0], holes=tuple(world[1:]))


def grid_of(h: int, w: int) -> OccupancyGrid:
    return OccupancyGrid(
        np.zeros((h, w), dtype=bool), resolution_m=RES, origin_x_m=ORIGIN[0], origin_y_m=ORIGIN[1]
    )


def cell_point_to_world(p: Point) -> tuple[float, float]:
    return (ORIGIN[0] + float(p[0]) * RES, ORIGIN[1] + float(p[1]) * RES)


# -- strategies ----------------------------------------------------------------------
QUARTER = st.integers(-8, 56).map(lambda n: F(n, 4))


@st.composite
def star_rings(draw: st.DrawFn, *, max_radius: int = 24) -> Ring:
    """Star-shaped (often concave) rings around a lattice centre, vertices on a 1/4 lattice."""
    cx = draw(st.integers(0, 48))
    cy = draw(st.integers(0, 48))
    n = draw(st.integers(3, 9))
    angles = sorted(
        draw(
            st.lists(
                st.floats(0, 2 * math.pi, exclude_max=True), min_size=n, max_size=n, unique=True
            )
        )
    )
    radii = draw(st.lists(st.integers(1, max_radius), min_size=n, max_size=n))
    ring = [
        (F(cx, 4) + F(round(r * math.cos(t))), F(cy, 4) + F(round(r * math.sin(t))))
        for t, r in zip(angles, radii, strict=True)
    ]
    return [(F(round(x * 4), 4), F(round(y * 4), 4)) for x, y in ring]


@st.composite
def convex_rings(draw: st.DrawFn) -> Ring:
    pts = draw(st.lists(st.tuples(QUARTER, QUARTER), min_size=3, max_size=10, unique=True))
    pts = sorted(pts)

    def half(seq: list[Point]) -> Ring:
        out: Ring = []
        for p in seq:
            while len(out) >= 2 and _orient(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(pts[::-1])
    return lower[:-1] + upper[:-1]


@st.composite
def polygons(draw: st.DrawFn) -> list[Ring]:
    """Rings (outer first) of a valid polygon: convex, star-shaped, or a square with a hole."""
    kind = draw(st.sampled_from(["convex", "star", "holed"]))
    if kind == "convex":
        rings = [draw(convex_rings())]
    elif kind == "star":
        rings = [draw(star_rings())]
    else:
        x0 = F(draw(st.integers(-4, 20)), 4)
        y0 = F(draw(st.integers(-4, 20)), 4)
        side = F(draw(st.integers(16, 48)), 4)
        outer = [(x0, y0), (x0 + side, y0), (x0 + side, y0 + side), (x0, y0 + side)]
        a = F(draw(st.integers(1, 7)), 4)
        b = side - F(draw(st.integers(1, 7)), 4)
        assume(b - a > F(1, 4))
        hole = [(x0 + a, y0 + a), (x0 + a, y0 + b), (x0 + b, y0 + b), (x0 + b, y0 + a)]
        rings = [outer, hole]
    try:
        to_world(rings)
    except MapError:
        assume(False)
    return rings


# -- rasterisation ---------------------------------------------------------------------
@settings(max_examples=120, deadline=None)
@given(st.lists(polygons(), min_size=1, max_size=2), st.integers(1, 14), st.integers(1, 14))
def test_keepout_mask_is_the_exact_overlap(rings: list[list[Ring]], h: int, w: int) -> None:
    zones = Zones(keepout=tuple(KeepoutZone(to_world(r)) for r in rings))
    got = keepout_mask(zones, grid_of(h, w))
    np.testing.assert_array_equal(got, oracle_mask(rings, h, w))


def test_a_cell_touching_only_along_an_edge_or_at_a_corner_is_not_in_the_zone() -> None:
    # The square [1, 3] x [1, 2] in cells: exactly cells (1, 1) and (2, 1); the
    # neighbours share only an edge or a corner with it.
    zones = Zones(
        keepout=(KeepoutZone(to_world([[(F(1), F(1)), (F(3), F(1)), (F(3), F(2)), (F(1), F(2))]])),)
    )
    got = keepout_mask(zones, grid_of(4, 5))
    want = np.zeros((4, 5), dtype=bool)
    want[1, 1:3] = True
    np.testing.assert_array_equal(got, want)
    # A triangle whose vertex touches the corner of cell (3, 2) only.
    tri = [(F(1), F(1)), (F(3), F(1)), (F(3), F(2))]
    got = keepout_mask(Zones(keepout=(KeepoutZone(to_world([tri])),)), grid_of(4, 5))
    want = np.zeros((4, 5), dtype=bool)
    want[1, 1:3] = True
    np.testing.assert_array_equal(got, want)


def test_decimal_metres_on_cell_boundaries_cover_exactly_the_cells_drawn() -> None:
    grid = OccupancyGrid(np.zeros((50, 50), dtype=bool), resolution_m=0.05)
    zone = KeepoutZone([[0.3, 0.3], [0.7, 0.3], [0.7, 1.1], [0.3, 1.1]])
    got = keepout_mask(Zones(keepout=(zone,)), grid)
    want = np.zeros((50, 50), dtype=bool)
    want[6:22, 6:14] = True
    np.testing.assert_array_equal(got, want)


def test_polygons_partly_or_wholly_outside_the_grid() -> None:
    grid = grid_of(6, 6)
    far = KeepoutZone(to_world([[(F(20), F(20)), (F(30), F(20)), (F(30), F(30))]]))
    assert not keepout_mask(Zones(keepout=(far,)), grid).any()
    around = KeepoutZone(
        to_world([[(F(-5), F(-5)), (F(20), F(-5)), (F(20), F(20)), (F(-5), F(20))]])
    )
    assert keepout_mask(Zones(keepout=(around,)), grid).all()


def test_the_hole_is_free() -> None:
    outer = [(F(0), F(0)), (F(6), F(0)), (F(6), F(6)), (F(0), F(6))]
    hole = [(F(2), F(2)), (F(4), F(2)), (F(4), F(4)), (F(2), F(4))]
    got = keepout_mask(Zones(keepout=(KeepoutZone(to_world([outer, hole])),)), grid_of(6, 6))
    want = np.ones((6, 6), dtype=bool)
    want[2:4, 2:4] = False
    np.testing.assert_array_equal(got, want)


# -- grid paths never enter ----------------------------------------------------------
MOVES = [(1, 0), (0, 1), (1, 1), (1, -1)]


@settings(max_examples=80, deadline=None)
@given(polygons(), st.integers(2, 14), st.integers(2, 14))
def test_moves_between_unmarked_cells_never_enter_the_zone(
    rings: list[Ring], h: int, w: int
) -> None:
    grid = grid_of(h, w)
    zones = Zones(keepout=(KeepoutZone(to_world(rings)),))
    marked = keepout_mask(zones, grid)
    for j in range(h):
        for i in range(w):
            for dx, dy in MOVES:
                u, v = i + dx, j + dy
                if not (0 <= u < w and 0 <= v < h) or marked[j, i] or marked[v, u]:
                    continue
                if dx and dy and (marked[j, u] or marked[v, i]):
                    continue  # a diagonal past a marked side cell is a corner cut
                a = (F(2 * i + 1, 2), F(2 * j + 1, 2))
                b = (F(2 * u + 1, 2), F(2 * v + 1, 2))
                assert not oracle_segment(rings, a, b)
                path = np.array([cell_point_to_world(a), cell_point_to_world(b)])
                assert not path_enters_keepout(zones, path)


# -- the segment and point tests -----------------------------------------------------
SQUARE = [(F(0), F(0)), (F(4), F(0)), (F(4), F(4)), (F(0), F(4))]
HOLE = [(F(1), F(1)), (F(1), F(3)), (F(3), F(3)), (F(3), F(1))]


@pytest.mark.parametrize(
    ("a", "b", "enters"),
    [
        ((-1, 0), (5, 0), False),  # along the bottom edge
        ((-1, -1), (0, 0), False),  # ends on a corner
        ((-1, 1), (1, -1), False),  # grazes the corner (0, 0)
        ((-2, 2), (2, 6), False),  # grazes the corner (0, 4)
        ((-1, 2), (0, 2), False),  # ends on an edge
        ((-1, 0.5), (0.5, 0.5), True),  # crosses into the ring around the hole
        ((2, 2), (2.5, 2.5), False),  # inside the hole
        ((1, 1), (3, 3), False),  # the hole's diagonal, corner to corner
        ((1, 2), (3, 2), False),  # across the hole, edge to edge
        ((0.5, 2), (3.5, 2), True),  # from the solid part across the hole
        ((-1, 4), (5, 4), False),  # along the top edge, beyond both corners
        ((4, 2), (4, 2), False),  # a point on the boundary
        ((3.5, 3.5), (3.5, 3.5), True),  # a point inside
        ((-1, -1), (5, 5), True),  # through two corners and the solid part
        ((0, 0), (1, 1), True),  # corner of the outer ring to corner of the hole
        ((3, 1), (4, 0), True),
    ],
)
def test_segment_enters_polygon_by_hand(
    a: tuple[float, float], b: tuple[float, float], enters: bool
) -> None:
    poly = Polygon(np.array(SQUARE, dtype=float), holes=(np.array(HOLE, dtype=float),))
    assert segment_enters_polygon(poly, a, b) is enters
    exact = oracle_segment([SQUARE, HOLE], (F(a[0]), F(a[1])), (F(b[0]), F(b[1])))
    assert exact is enters


def test_grazing_a_triangles_vertex_and_crossing_its_tip() -> None:
    tri = Polygon([[0, 0], [2, 0], [1, 3]])
    assert not segment_enters_polygon(tri, [-1, 3], [3, 3])  # touches the apex
    assert segment_enters_polygon(tri, [-1, 2.9], [3, 2.9])  # cuts the tip
    assert not segment_enters_polygon(tri, [1, 3], [1, 5])  # leaves from the apex


@settings(max_examples=150, deadline=None)
@given(polygons(), st.tuples(QUARTER, QUARTER), st.tuples(QUARTER, QUARTER))
def test_segment_enters_agrees_with_the_exact_oracle(rings: list[Ring], a: Point, b: Point) -> None:
    poly = to_world(rings)
    want = oracle_segment(rings, a, b)
    assert segment_enters_polygon(poly, cell_point_to_world(a), cell_point_to_world(b)) is want
    zones = Zones(keepout=(KeepoutZone(poly),))
    path = np.array([cell_point_to_world(a), cell_point_to_world(b)])
    assert path_enters_keepout(zones, path) is want


@settings(max_examples=150, deadline=None)
@given(polygons(), st.tuples(QUARTER, QUARTER))
def test_contains_is_the_closed_region(rings: list[Ring], p: Point) -> None:
    poly = to_world(rings)
    assert poly.contains(*cell_point_to_world(p)) is (oracle_point(rings, p) >= 0)


def test_path_enters_keepout_checks_every_segment_and_single_points() -> None:
    zones = Zones(keepout=(KeepoutZone([[2, 2], [4, 2], [4, 4], [2, 4]]),))
    assert not path_enters_keepout(zones, [[0, 0], [2, 2], [2, 5], [5, 5]])
    assert path_enters_keepout(zones, [[0, 0], [1, 0], [3, 5]])
    assert path_enters_keepout(zones, [[3, 3]])
    assert not path_enters_keepout(zones, [[2, 3]])
    assert not path_enters_keepout(Zones(), [[3, 3], [4, 4]])


# -- speed zones ---------------------------------------------------------------------
@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.tuples(polygons(), st.sampled_from([0.2, 0.5, 1.0, 1.5])), min_size=1, max_size=3),
    st.integers(1, 12),
    st.integers(1, 12),
)
def test_speed_limit_map_is_the_lowest_cap_of_the_overlapping_zones(
    zones_caps: list[tuple[list[Ring], float]], h: int, w: int
) -> None:
    zones = Zones(speed=tuple(SpeedZone(to_world(r), max_speed_m_s=c) for r, c in zones_caps))
    got = speed_limit_map(zones, grid_of(h, w))
    want = np.full((h, w), np.inf)
    for rings, cap in zones_caps:
        want[oracle_mask([rings], h, w)] = np.minimum(want[oracle_mask([rings], h, w)], cap)
    np.testing.assert_array_equal(got, want)


def test_speed_caps_in_percent_and_in_metres_per_second() -> None:
    square = [[0, 0], [2, 0], [2, 2], [0, 2]]
    both = SpeedZone(square, max_speed_m_s=0.4, speed_percent=50)
    pct = SpeedZone([[1, 1], [3, 1], [3, 3], [1, 3]], speed_percent=25, name="slow")
    zones = Zones(speed=(both, pct))
    assert speed_cap_at(zones, 0.5, 0.5, max_speed_m_s=1.0) == 0.4
    assert speed_cap_at(zones, 0.5, 0.5, max_speed_m_s=0.6) == 0.3
    assert speed_cap_at(zones, 1.5, 1.5, max_speed_m_s=1.0) == 0.25
    assert speed_cap_at(zones, 2.0, 2.5, max_speed_m_s=1.0) == 0.25  # inside slow only
    assert speed_cap_at(zones, 3.0, 3.0, max_speed_m_s=1.0) == 0.25  # a corner is in the zone
    assert speed_cap_at(zones, 3.5, 3.0, max_speed_m_s=1.0) == math.inf
    grid = OccupancyGrid(np.zeros((4, 4), dtype=bool))
    caps = speed_limit_map(zones, grid, max_speed_m_s=1.0)
    np.testing.assert_array_equal(
        caps,
        [[0.4, 0.4, np.inf, np.inf], [0.4, 0.25, 0.25, np.inf], [np.inf, 0.25, 0.25, np.inf],
         [np.inf] * 4],
    )  # fmt: skip
    with pytest.raises(ParameterError, match="max_speed_m_s"):
        speed_limit_map(zones, grid)
    with pytest.raises(ParameterError, match="slow"):
        speed_cap_at(zones, 2.5, 2.5)


@settings(max_examples=60, deadline=None)
@given(polygons(), st.integers(2, 10), st.integers(2, 10), st.data())
def test_the_cell_cap_never_exceeds_the_cap_anywhere_in_the_cell(
    rings: list[Ring], h: int, w: int, data: st.DataObject
) -> None:
    zones = Zones(speed=(SpeedZone(to_world(rings), max_speed_m_s=0.3),))
    caps = speed_limit_map(zones, grid_of(h, w))
    i = data.draw(st.integers(0, w - 1))
    j = data.draw(st.integers(0, h - 1))
    fx = data.draw(st.integers(1, 7).map(lambda n: F(n, 8)))
    fy = data.draw(st.integers(1, 7).map(lambda n: F(n, 8)))
    x, y = cell_point_to_world((i + fx, j + fy))
    assert caps[j, i] <= speed_cap_at(zones, x, y)


# -- raster masks ---------------------------------------------------------------------
def _brute_mask_overlap(mask: ZoneMask, grid: OccupancyGrid) -> np.ndarray:
    out = np.zeros(grid.shape, dtype=bool)
    r, mr = grid.resolution_m, mask.resolution_m
    for j in range(grid.height):
        for i in range(grid.width):
            x0, x1 = grid.origin_x_m + i * r, grid.origin_x_m + (i + 1) * r
            y0, y1 = grid.origin_y_m + j * r, grid.origin_y_m + (j + 1) * r
            for mj, mi in zip(*np.nonzero(mask.keepout), strict=True):
                mx0, my0 = mask.origin_x_m + mi * mr, mask.origin_y_m + mj * mr
                if min(x1, mx0 + mr) > max(x0, mx0) and min(y1, my0 + mr) > max(y0, my0):
                    out[j, i] = True
                    break
    return out


@pytest.mark.parametrize(
    ("mask_res", "mask_origin"),
    [(0.25, ORIGIN), (0.125, (-1.5, 0.75)), (0.5, (-1.25, 0.5)), (0.375, (-2.0, 1.0))],
)
def test_keepout_masks_are_laid_on_the_grid_by_overlap(
    mask_res: float, mask_origin: tuple[float, float]
) -> None:
    rng = np.random.default_rng(3)
    keep = rng.random((9, 11)) < 0.2
    mask = ZoneMask(
        keep, resolution_m=mask_res, origin_x_m=mask_origin[0], origin_y_m=mask_origin[1]
    )
    grid = grid_of(8, 10)
    got = keepout_mask(Zones(masks=(mask,)), grid)
    np.testing.assert_array_equal(got, _brute_mask_overlap(mask, grid))
    if mask_res == RES and mask_origin == ORIGIN:
        np.testing.assert_array_equal(got, keep[:8, :10])  # the same geometry: cell for cell


def test_mask_speed_caps_and_the_exact_lookup() -> None:
    caps = np.full((3, 4), np.inf)
    caps[1, 2] = 0.5
    pct = np.full((3, 4), np.inf)
    pct[0, 0] = 40.0
    mask = ZoneMask(np.zeros((3, 4), dtype=bool), speed_cap_m_s=caps, speed_cap_percent=pct)
    zones = Zones(masks=(mask,))
    grid = OccupancyGrid(np.zeros((3, 4), dtype=bool))
    got = speed_limit_map(zones, grid, max_speed_m_s=2.0)
    want = np.full((3, 4), np.inf)
    want[1, 2] = 0.5
    want[0, 0] = 0.8
    np.testing.assert_array_equal(got, want)
    assert speed_cap_at(zones, 2.5, 1.5, max_speed_m_s=2.0) == 0.5
    assert speed_cap_at(zones, 2.0, 1.5, max_speed_m_s=2.0) == 0.5  # on the cell's edge
    assert speed_cap_at(zones, 3.5, 1.5, max_speed_m_s=2.0) == math.inf
    assert speed_cap_at(zones, -0.5, 0.5, max_speed_m_s=2.0) == math.inf  # outside the mask


def test_paths_through_mask_keepout_cells() -> None:
    keep = np.zeros((4, 4), dtype=bool)
    keep[1, 1] = True
    zones = Zones(masks=(ZoneMask(keep, resolution_m=0.5),))
    assert path_enters_keepout(zones, [[0.0, 0.0], [1.0, 1.0]])
    assert not path_enters_keepout(zones, [[0.0, 0.5], [1.0, 0.5]])  # along its bottom edge
    assert not path_enters_keepout(zones, [[0.0, 1.0], [1.0, 0.0]])  # through its corner
    assert path_enters_keepout(zones, [[0.0, 1.5], [1.5, 0.0]])  # its anti-diagonal
    assert path_enters_keepout(zones, [[0.75, 0.75]])
    assert not path_enters_keepout(zones, [[0.5, 0.75]])


# -- validation -----------------------------------------------------------------------
@pytest.mark.parametrize(
    ("exterior", "holes", "match"),
    [
        ([[0, 0], [1, 1]], (), "at least 3"),
        ([[0, 0], [1, 1], [2, 2]], (), "no area"),
        ([[0, 0], [1, 0], [float("nan"), 1]], (), "NaN"),
        ([[0, 0], [3, 3], [3, 0], [0, 2]], (), "not simple"),  # a bow-tie
        ([[0, 0], [4, 0], [4, 4], [2, 4], [2, 6], [2, 4], [0, 4]], (), "doubles back"),
        ([[0, 0], [4, 0], [4, 4], [0, 4]], ([[5, 5], [6, 5], [6, 6]],), "inside the outer"),
        ([[0, 0], [4, 0], [4, 4], [0, 4]], ([[0, 0], [1, 1], [1, 0]],), "rings that meet"),
        (
            [[0, 0], [9, 0], [9, 9], [0, 9]],
            ([[1, 1], [8, 1], [8, 8], [1, 8]], [[2, 2], [3, 2], [3, 3]]),
            "nest",
        ),
        ("abc", (), "points"),
    ],
)
def test_invalid_polygons_are_refused(
    exterior: object, holes: tuple[object, ...], match: str
) -> None:
    with pytest.raises(MapError, match=match):
        Polygon(exterior, holes=holes)  # type: ignore[arg-type]


def test_invalid_zones_are_refused() -> None:
    square = [[0, 0], [1, 0], [1, 1]]
    with pytest.raises(MapError, match="max_speed_m_s or speed_percent"):
        SpeedZone(square)
    with pytest.raises(MapError, match="max_speed_m_s must be > 0"):
        SpeedZone(square, max_speed_m_s=0.0)
    with pytest.raises(MapError, match="finite"):
        SpeedZone(square, max_speed_m_s=math.inf)
    with pytest.raises(MapError, match="<= 100"):
        SpeedZone(square, speed_percent=150)
    with pytest.raises(MapError, match="KeepoutZone"):
        Zones(keepout=(SpeedZone(square, max_speed_m_s=1.0),))  # type: ignore[arg-type]
    with pytest.raises(MapError, match="NaN"):
        ZoneMask(np.zeros((2, 2), dtype=bool), speed_cap_m_s=np.full((2, 2), np.nan))
    with pytest.raises(ParameterError, match="OccupancyGrid"):
        keepout_mask(Zones(), np.zeros((2, 2)))  # type: ignore[arg-type]


def test_closing_and_repeated_vertices_are_dropped() -> None:
    poly = Polygon([[0, 0], [1, 0], [1, 0], [1, 1], [0, 0]])
    assert poly.exterior.shape == (3, 2)
    assert poly.area_m2 == 0.5
    assert (
        Zones(keepout=[KeepoutZone(poly)])
        .merged(Zones(speed=[SpeedZone(poly, max_speed_m_s=1)]))
        .speed
    )


# -- large maps and the pure-Python path ---------------------------------------------
def test_a_large_map_rasterises_and_matches_centre_sampling_inside() -> None:
    grid = OccupancyGrid(np.zeros((2000, 2000), dtype=bool), resolution_m=0.05)
    theta = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    ring = np.column_stack(
        [50 + 30 * np.cos(theta), 50 + 20 * np.sin(3 * theta) * 0.5 + 30 * np.sin(theta)]
    )
    zones = Zones(keepout=(KeepoutZone(ring),))
    marked = keepout_mask(zones, grid)
    # Every cell whose centre is inside is marked; marked cells lie within a cell of the ring.
    ys, xs = np.mgrid[0:40:80j, 0:100:200j]
    for x, y in zip(xs.ravel()[::37], ys.ravel()[::37], strict=True):
        i, j = grid.world_to_cell(x, y)
        if 0 <= i < 2000 and 0 <= j < 2000 and zones.keepout[0].polygon.contains(x, y):
            assert marked[j, i]


_PURE_PYTHON_SCRIPT = textwrap.dedent(
    """
    import json
    import numpy as np
    from clearnav.grid import OccupancyGrid
    from clearnav.grid.zones import KeepoutZone, Polygon, Zones, keepout_mask, path_enters_keepout
    poly = Polygon([[0.1, 0.2], [3.3, 0.4], [2.0, 1.3], [3.1, 3.9], [0.3, 2.7]],
                   holes=[[[0.8, 1.2], [1.6, 1.0], [1.2, 2.0]]])
    zones = Zones(keepout=[KeepoutZone(poly)])
    grid = OccupancyGrid(np.zeros((9, 8), dtype=bool), resolution_m=0.5)
    paths = [[[0, 0], [4, 4]], [[1.2, 1.4], [1.25, 1.45]], [[0, 4], [4, 4]]]
    print(json.dumps({"mask": keepout_mask(zones, grid).tolist(),
                      "paths": [path_enters_keepout(zones, p) for p in paths]}))
    """
)


def test_pure_python_path_agrees_with_jit() -> None:
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    proc = subprocess.run(
        [sys.executable, "-c", _PURE_PYTHON_SCRIPT],
        env=env, capture_output=True, text=True, timeout=120, check=False,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    pure = json.loads(proc.stdout)
    assert hasattr(kernels.mark_polygon, "py_func")  # this process is compiled
    poly = Polygon(
        [[0.1, 0.2], [3.3, 0.4], [2.0, 1.3], [3.1, 3.9], [0.3, 2.7]],
        holes=[[[0.8, 1.2], [1.6, 1.0], [1.2, 2.0]]],
    )
    zones = Zones(keepout=(KeepoutZone(poly),))
    grid = OccupancyGrid(np.zeros((9, 8), dtype=bool), resolution_m=0.5)
    paths = [[[0, 0], [4, 4]], [[1.2, 1.4], [1.25, 1.45]], [[0, 4], [4, 4]]]
    assert pure["mask"] == keepout_mask(zones, grid).tolist()
    assert pure["paths"] == [path_enters_keepout(zones, p) for p in paths]
    assert pure["paths"] == [True, False, False]
