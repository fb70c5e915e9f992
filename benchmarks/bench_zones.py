"""Zone rasterisation and look-ups on a 4000 x 4000 map (0.05 m cells, 200 m x 200 m).

Run::

    .venv/bin/python benchmarks/bench_zones.py [--size 4000] [--repeats 3]

Four star-shaped keep-out polygons of 64 vertices and one concave polygon of 2000
vertices spanning most of the map, plus one speed zone; a keep-out mask with 1 %
of its cells set, laid on a grid of its own geometry and on a coarser, shifted
grid; a 5000-point path checked against the polygons; one speed look-up on a
percent-capped mask of the map's size. Compilation (or loading numba's cache) is
paid by an untimed warm-up; the best of ``repeats`` runs is reported.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

from clearnav.grid import OccupancyGrid
from clearnav.grid.zones import (
    KeepoutZone,
    SpeedZone,
    ZoneMask,
    Zones,
    keepout_mask,
    path_enters_keepout,
    speed_cap_at,
    speed_limit_map,
)


def _star(rng: np.random.Generator, n: int, centre: np.ndarray, r0: float, r1: float) -> np.ndarray:
    angles = np.sort(rng.uniform(0, 2 * np.pi, n))
    radii = rng.uniform(r0, r1, n)
    return np.column_stack([centre[0] + radii * np.cos(angles), centre[1] + radii * np.sin(angles)])


def _best_ms(func: Callable[[], object], repeats: int) -> float:
    func()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return 1e3 * min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=4000)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    n = args.size
    res = 0.05
    side = n * res
    rng = np.random.default_rng(0)
    grid = OccupancyGrid(np.zeros((n, n), dtype=bool), resolution_m=res)
    start = time.perf_counter()
    keepout = [
        KeepoutZone(_star(rng, 64, rng.uniform(0.15, 0.85, 2) * side, 0.025 * side, 0.125 * side))
        for _ in range(4)
    ]
    keepout.append(
        KeepoutZone(_star(rng, 2000, np.array([side / 2] * 2), 0.3 * side, 0.495 * side))
    )
    build_ms = 1e3 * (time.perf_counter() - start)
    speed = [
        SpeedZone(
            _star(rng, 64, np.array([side / 2] * 2), 0.05 * side, 0.2 * side), max_speed_m_s=0.3
        )
    ]
    zones = Zones(keepout=tuple(keepout), speed=tuple(speed))
    mask = ZoneMask(rng.random((n, n)) < 0.01, resolution_m=res)
    masks = Zones(masks=(mask,))
    coarse = OccupancyGrid(
        np.zeros((n // 3, n // 3), dtype=bool), resolution_m=3 * res, origin_x_m=0.01
    )
    pct = np.full((n, n), np.inf)
    pct[n // 4 : n // 2, n // 4 : n // 2] = 50.0
    capped = Zones(
        masks=(ZoneMask(np.zeros((n, n), dtype=bool), speed_cap_percent=pct, resolution_m=res),)
    )
    path = np.cumsum(rng.normal(0, 0.05, (5000, 2)), axis=0) + side / 2
    rows = [
        ("polygon validation (5 keep-out zones, 2256 vertices)", build_ms),
        (
            f"keepout_mask, {n} x {n}, 5 polygons",
            _best_ms(lambda: keepout_mask(zones, grid), args.repeats),
        ),
        (
            f"speed_limit_map, {n} x {n}, 1 zone",
            _best_ms(lambda: speed_limit_map(zones, grid), args.repeats),
        ),
        (
            "keepout_mask of a mask, same geometry",
            _best_ms(lambda: keepout_mask(masks, grid), args.repeats),
        ),
        (
            "keepout_mask of a mask, 3x coarser shifted grid",
            _best_ms(lambda: keepout_mask(masks, coarse), args.repeats),
        ),
        (
            "path_enters_keepout, 5000 points",
            _best_ms(lambda: path_enters_keepout(zones, path), args.repeats),
        ),
        (
            "speed_cap_at on the percent mask, one look-up",
            _best_ms(
                lambda: speed_cap_at(capped, side / 3, side / 3, max_speed_m_s=1.0), args.repeats
            ),
        ),
    ]
    for label, ms in rows:
        print(f"{label:55s} {ms:9.2f} ms")


if __name__ == "__main__":
    main()
