"""The medial axis of the free space: the cells midway between two walls.

The medial axis (Blum's skeleton; for obstacles in the plane, the generalized
Voronoi diagram of their boundary points) is where the largest disc centred on a
cell touches the obstacles in two places at once. It is the ridge of the
clearance map: along it a robot keeps the most clearance, and its narrowest points
are the passages (:mod:`clearnav.grid.passages`). Dolgov et al.'s Voronoi field
(IJRR 2010) is built from the distance to the nearest obstacle and the distance to
this axis.

How it is found, in time linear in the number of cells:

1. An exact Euclidean *feature transform* gives each cell its nearest blocked cell
   (Felzenszwalb-Huttenlocher's transform keeping the argmin), with the map edge
   as a ring of blocked cells when the border is an obstacle.
2. Every pair of 4-adjacent cells p, q (one free at least; a blocked cell is its
   own nearest obstacle) with nearest obstacle cells a, b is a *discontinuity* of
   the transform when ``|a - b|^2 > 2`` (a and b are not neighbours along one wall:
   a straight wall moves the feature by 1, a 45-degree staircase by sqrt(2)) and
   a and b are on *opposite sides* or on *separate walls*:

   - opposite: the angle a-m-b at the pair's midpoint m is wider than
     :data:`OPPOSITE_DEG` (100 degrees);
   - separate: a and b are not joined by blocked cells within two cells of their
     bounding box (or are more than 12 cells apart on an axis).

   The bisector of a and b then passes between p and q, and Hesselink and
   Roerdink's integer-medial-axis rule marks the free cell(s) nearer it: p when
   ``(a - b) . (a + b - p - q) >= 0``, q when it is <= 0.

Why this rule: a digitized slanted wall is a staircase whose exposed cells are a
few cells apart (sqrt(5) for a slope of 1/2), so a plain "features far apart" rule
grows a spur out of every step. Seen from a spur's cells two steps of one wall
subtend an angle that shrinks as 1/distance (at most 90 degrees from 1.6 cells
out), and the steps are joined by the wall's own cells: neither test passes, so
no spur is marked (a plain obtuse-angle rule alone still grows a few). Between two walls the angle is near 180 degrees. Past a
doorway, the bisector of its two jambs (which meets the rooms' axes) sees them at
an acute angle, but they are joined only the long way round: the second test
keeps it, so the axis runs through every door and on into the rooms. A concave
corner of one wall with an inner angle alpha is seen at 180 - alpha degrees along
its bisector: a right-angled room corner (90, on the edge of an obtuse-angle rule,
which would draw it dotted) keeps only a stub of a few cells, a sharp wedge (alpha
< 80 degrees) keeps its bisector; these are dead ends, which
:mod:`clearnav.grid.passages` does not report. Where two walls meet only far away
(a T or X junction, the jambs of a door) the second test decides, so junctions stay
joined. The axis is one or two cells wide (two where a passage's middle falls
between two rows of cells) and connected along corridors, through doors and at
junctions, like the generalized Voronoi diagram of the obstacles.

Cost: the feature transform and the marking are linear in the cells; the join test
floods at most (12 + 5)^2 cells, and runs only on the few pairs that pass the
first test but see their obstacle points at an acute angle.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from clearnav._memory import MemoryEstimate, check_memory
from clearnav.errors import ParameterError
from clearnav.grid import _distance_kernels, _medial_kernels
from clearnav.grid.navmap import NavigationMap

__all__ = ["MedialAxis", "medial_axis"]

# The angle (degrees) wider than which two obstacle points, seen from between them,
# are on opposite sides.
OPPOSITE_DEG = 100.0
_COS_OPPOSITE = math.cos(math.radians(OPPOSITE_DEG))

# Per cell: the feature transform (2 x int32), the mask, the squared gap (int64),
# the width (float64), the distance to the axis and its column pass (2 x float64),
# a padded copy of the blocked mask.
_BYTES_PER_CELL = 8 + 1 + 8 + 8 + 16 + 1


@dataclass(frozen=True, eq=False)
class MedialAxis:
    """The medial axis of a navigation map's free space, and the distance to it.

    All arrays are (H, W), indexed ``[y, x]``, read-only.

    Attributes
    ----------
    mask : (H, W) bool
        True on the free cells of the medial axis.
    width_cells : (H, W) float64
        The free width across the axis at each axis cell, cells: the diameter of
        the largest disc centred there (twice its ``body_clearance``), raised to
        the gap between the two obstacle squares it lies between, by at most one
        cell (a passage's middle may lie up to half a cell from the nearest cell
        centre). Exact for axis-aligned passages of any width: a corridor of ``w``
        free cells has width ``w``. ``inf`` off the axis.
    distance_to_axis_cells : (H, W) float64
        Euclidean distance from each cell centre to the nearest axis cell centre,
        cells (straight, through obstacles; read it on free cells); 0 on the axis,
        ``inf`` everywhere when the axis is empty.
    resolution_m : float
        Metres per cell, the grid's.

    Examples
    --------
    >>> from clearnav.grid import ClearanceParams, NavigationMap, OccupancyGrid
    >>> occ = np.zeros((5, 7), dtype=bool); occ[[0, 4], :] = True
    >>> nav = NavigationMap.build(OccupancyGrid(occ), ClearanceParams(border="open"))
    >>> axis = medial_axis(nav)
    >>> axis.mask.astype(int)
    array([[0, 0, 0, 0, 0, 0, 0],
           [0, 0, 0, 0, 0, 0, 0],
           [1, 1, 1, 1, 1, 1, 1],
           [0, 0, 0, 0, 0, 0, 0],
           [0, 0, 0, 0, 0, 0, 0]])
    >>> float(axis.width_cells[2, 3]), float(axis.distance_to_axis_cells[0, 0])
    (3.0, 2.0)
    """

    mask: NDArray[np.bool_]
    width_cells: NDArray[np.float64]
    distance_to_axis_cells: NDArray[np.float64]
    resolution_m: float

    @property
    def cells(self) -> NDArray[np.int64]:
        """(N, 2) int64: the axis cells ``[x, y]`` in row-major order (a new array)."""
        ys, xs = np.nonzero(self.mask)
        return np.column_stack([xs, ys]).astype(np.int64)

    @property
    def width_m(self) -> NDArray[np.float64]:
        """(H, W) float64: :attr:`width_cells` in metres (a new array)."""
        return self.width_cells * self.resolution_m

    def __repr__(self) -> str:
        h, w = self.mask.shape
        return f"MedialAxis({w}x{h} cells, {int(self.mask.sum())} on the axis)"


# One axis per world: the axis depends only on what is blocked and on the border, which
# the body clearance map stands for (maps of other radii share it, see with_radius).
_CACHE: weakref.WeakKeyDictionary[object, MedialAxis] = weakref.WeakKeyDictionary()


def medial_axis(nav: NavigationMap) -> MedialAxis:
    """The medial axis of ``nav``'s free space, its width and the distance to it.

    Blocked cells are ``nav.blocked`` (unknown cells too under the map's policy);
    when the map's border is an obstacle, the map edge is a wall like any other.
    The robot's radius plays no part: maps of one grid and policy share one axis,
    computed once (later calls return it).

    Parameters
    ----------
    nav : NavigationMap
        The world.

    Returns
    -------
    MedialAxis
        The axis mask, the width across it (cells) and the distance from every
        cell to it (cells), read-only. With no blocked cell (and an open border)
        the axis is empty; on a fully blocked map too.

    Raises
    ------
    ParameterError
        ``nav`` is not a :class:`NavigationMap`.
    MemoryLimitError
        The work arrays would not fit the memory limit (:mod:`clearnav.memory`);
        raised before computing anything.

    Examples
    --------
    >>> from clearnav.grid import NavigationMap, OccupancyGrid
    >>> nav = NavigationMap.build(OccupancyGrid(np.zeros((5, 5), dtype=bool)))
    >>> medial_axis(nav).mask.astype(int)  # the walls are the map's edge
    array([[1, 0, 0, 0, 1],
           [0, 1, 0, 1, 0],
           [0, 0, 1, 0, 0],
           [0, 1, 0, 1, 0],
           [1, 0, 0, 0, 1]])
    """
    if not isinstance(nav, NavigationMap):
        raise ParameterError(f"nav must be a NavigationMap, got {type(nav).__name__}")
    cached = _CACHE.get(nav.body_clearance)
    if cached is not None:
        return cached
    h, w = nav.blocked.shape
    check_memory(MemoryEstimate(f"the medial axis of a {w}x{h} grid", h * w,
                                (h + 2) * (w + 2) * _BYTES_PER_CELL))  # fmt: skip
    axis = _compute(nav)
    _CACHE[nav.body_clearance] = axis
    return axis


def _compute(nav: NavigationMap) -> MedialAxis:
    ring = 1 if nav.border_is_obstacle else 0
    blocked = np.pad(nav.blocked, ring, mode="constant", constant_values=True)
    blocked = np.ascontiguousarray(blocked)
    if blocked.any() and not blocked.all():
        fx, fy = _medial_kernels.feature_transform(blocked)
        padded_mask, padded_gap2 = _medial_kernels.mark_axis(blocked, fx, fy, _COS_OPPOSITE)
        del fx, fy
        inside = np.s_[ring : ring + nav.blocked.shape[0], ring : ring + nav.blocked.shape[1]]
        mask = np.ascontiguousarray(padded_mask[inside])
        gap2 = padded_gap2[inside]
    else:
        mask = np.zeros(nav.blocked.shape, dtype=np.bool_)
        gap2 = np.full(nav.blocked.shape, -1, dtype=np.int64)
    width = np.full(mask.shape, np.inf)
    body = nav.body_clearance.distance_cells[mask]
    width[mask] = np.clip(np.sqrt(gap2[mask].astype(np.float64)), 2.0 * body, 2.0 * body + 1.0)
    distance = _distance_kernels.euclidean_distance(mask)
    for array in (mask, width, distance):
        array.setflags(write=False)
    return MedialAxis(mask, width, distance, nav.grid.resolution_m)
