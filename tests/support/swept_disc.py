"""An independent check that a disc swept along a path touches no obstacle.

It knows nothing of clearance maps: each path segment (world metres) is sampled
finely and every sample's exact distance to every blocked cell square near the
segment, and to the map border, is computed directly.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.typing import NDArray

from clearnav.grid import OccupancyGrid


def swept_disc_margin_m(
    grid: OccupancyGrid,
    blocked: NDArray[np.bool_],
    path_world_m: NDArray[np.float64],
    radius_m: float,
    *,
    samples_per_cell: int = 16,
    border: bool = True,
) -> float:
    """Smallest (distance to a blocked square or the border) − radius over the swept path, m."""
    res = grid.resolution_m
    ox, oy = grid.origin_x_m, grid.origin_y_m
    x_max, y_max = ox + grid.width * res, oy + grid.height * res
    worst = math.inf
    pts = np.asarray(path_world_m, dtype=np.float64)
    if len(pts) == 1:
        pts = np.vstack([pts, pts])
    for a, b in itertools.pairwise(pts):
        n = max(2, math.ceil(np.hypot(*(b - a)) / res * samples_per_cell) + 1)
        t = np.linspace(0.0, 1.0, n)[:, None]
        p = a[None, :] * (1 - t) + b[None, :] * t
        reach = radius_m + res
        lo = np.minimum(a, b) - reach
        hi = np.maximum(a, b) + reach
        i0 = max(math.floor((lo[0] - ox) / res), 0)
        i1 = min(math.floor((hi[0] - ox) / res), grid.width - 1)
        j0 = max(math.floor((lo[1] - oy) / res), 0)
        j1 = min(math.floor((hi[1] - oy) / res), grid.height - 1)
        d = np.full(len(p), math.inf)
        if i0 <= i1 and j0 <= j1:
            jj, ii = np.nonzero(blocked[j0 : j1 + 1, i0 : i1 + 1])
            if len(ii):
                cx0 = ox + (ii + i0) * res
                cy0 = oy + (jj + j0) * res
                dx = np.maximum(
                    np.maximum(cx0[None, :] - p[:, :1], p[:, :1] - (cx0[None, :] + res)), 0
                )
                dy = np.maximum(
                    np.maximum(cy0[None, :] - p[:, 1:], p[:, 1:] - (cy0[None, :] + res)), 0
                )
                d = np.sqrt(dx**2 + dy**2).min(axis=1)
        if border:
            edge = np.minimum.reduce([p[:, 0] - ox, x_max - p[:, 0], p[:, 1] - oy, y_max - p[:, 1]])
            d = np.minimum(d, edge)
        worst = min(worst, float(d.min()) - radius_m)
    return worst
