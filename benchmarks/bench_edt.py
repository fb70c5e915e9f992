"""Time clearnav's exact Euclidean distance transform against scipy's, in one process.

Run::

    .venv/bin/python benchmarks/bench_edt.py            # 4096x4096, 3 warm runs each
    .venv/bin/python benchmarks/bench_edt.py --fresh-compile --repeats 5

Two seeded maps: 20 % random obstacles, and a room-like map (walls with doors
every 512 cells plus a few sparse boxes, so distances are large). The first
clearnav call on a tiny grid is timed on its own (JIT compile, or loading numba's
on-disk cache); then each implementation gets one untimed warm-up run and the
median of ``--repeats`` timed runs is reported. Results are checked to be equal.
Target: clearnav / scipy <= 0.4.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from functools import partial

import numpy as np
from numpy.typing import NDArray

TARGET_RATIO = 0.4


def random_map(n: int, density: float, seed: int) -> NDArray[np.bool_]:
    """(n, n) bool, each cell blocked with probability ``density``."""
    return np.random.default_rng(seed).random((n, n)) < density


def room_map(
    n: int, seed: int, room: int = 512, door: int = 24, boxes: int = 40
) -> NDArray[np.bool_]:
    """(n, n) bool: walls every ``room`` cells with a door per wall segment, sparse boxes."""
    rng = np.random.default_rng(seed)
    blocked = np.zeros((n, n), dtype=bool)
    blocked[::room, :] = True
    blocked[:, ::room] = True
    blocked[-1, :] = True
    blocked[:, -1] = True
    for wall in range(0, n, room):
        for start in range(0, n, room):
            a = start + room // 2 - door // 2
            blocked[wall, a : a + door] = False
            blocked[a : a + door, wall] = False
    for _ in range(boxes):
        x, y = rng.integers(0, n - 16, size=2)
        w, h = rng.integers(2, 16, size=2)
        blocked[y : y + h, x : x + w] = True
    return blocked


def median_time(fn: Callable[[], object], repeats: int) -> float:
    """Median wall time (s) of ``repeats`` runs after one untimed warm-up run."""
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=4096, help="map side in cells")
    parser.add_argument("--repeats", type=int, default=3, help="timed warm runs (>= 3)")
    parser.add_argument("--seed", type=int, default=2024)
    parser.add_argument(
        "--fresh-compile",
        action="store_true",
        help="use an empty numba cache so the first call really compiles",
    )
    args = parser.parse_args(argv)
    if args.repeats < 3:
        parser.error("--repeats must be >= 3")
    if not args.fresh_compile:
        return run(args)
    # Must be set before numba is imported.
    cache_dir = tempfile.mkdtemp(prefix="clearnav-numba-")
    os.environ["NUMBA_CACHE_DIR"] = cache_dir
    try:
        return run(args)
    finally:
        shutil.rmtree(cache_dir, ignore_errors=True)


def _threading_layer(numba: object) -> str:
    """numba's threading layer, or why it is not known yet.

    The layer starts with the first threaded kernel call, and a warm process may
    not have made one (the tiny grid above runs the serial passes).
    """
    try:
        # numba defines threading_layer without listing it in an __all__ mypy can see.
        return str(numba.threading_layer())  # type: ignore[attr-defined]
    except ValueError:
        return "not started yet"


def run(args: argparse.Namespace) -> int:
    """Compile, check and time both implementations; 0 if the target is met, 2 if not."""

    import numba
    import scipy
    import scipy.ndimage as ndi

    from clearnav.grid import _distance_kernels as kernels
    from clearnav.grid import euclidean_distance_transform

    t0 = time.perf_counter()
    euclidean_distance_transform(np.eye(8, dtype=bool))
    first_call_s = time.perf_counter() - t0
    hits = sum(kernels._row_pass.stats.cache_hits.values())
    layer = _threading_layer(numba)
    print(
        f"numba {numba.__version__} ({numba.get_num_threads()} threads, "
        f"layer {layer}), scipy {scipy.__version__}, "
        f"{os.cpu_count()} CPUs"
    )
    print(
        f"first clearnav call: {first_call_s * 1e3:.0f} ms "
        f"({'numba cache load' if hits else 'JIT compile'})"
    )

    n = args.size
    maps = {
        "random 20%": random_map(n, 0.20, args.seed),
        "rooms, sparse": room_map(n, args.seed),
    }
    rows = []
    for name, blocked in maps.items():
        ours = euclidean_distance_transform(blocked)
        theirs = ndi.distance_transform_edt(~blocked)
        if not np.array_equal(ours, theirs):
            print(f"MISMATCH on {name}: max |diff| {np.max(np.abs(ours - theirs))}")
            return 1
        del ours, theirs
        free = ~blocked
        t_ours = median_time(partial(euclidean_distance_transform, blocked), args.repeats)
        # scipy measures distance to zeros, so it gets the free mask, inverted outside the timer.
        t_scipy = median_time(partial(ndi.distance_transform_edt, free), args.repeats)
        ratio = t_ours / t_scipy
        rows.append((name, blocked.mean(), t_ours, t_scipy, ratio))
        print(
            f"{name:14s} {n}x{n} ({blocked.mean():.1%} blocked): clearnav {t_ours * 1e3:7.1f} ms, "
            f"scipy {t_scipy * 1e3:7.1f} ms, ratio {ratio:.3f} (median of {args.repeats})"
        )

    print()
    print("| map | size | clearnav EDT (ms) | scipy EDT (ms) | clearnav/scipy |")
    print("|---|---|---|---|---|")
    for name, _, t_ours, t_scipy, ratio in rows:
        print(f"| {name} | {n}x{n} | {t_ours * 1e3:.1f} | {t_scipy * 1e3:.1f} | {ratio:.3f} |")
    worst = max(r[4] for r in rows)
    verdict = "meets" if worst <= TARGET_RATIO else "MISSES"
    print(
        f"\n**EDT {n}x{n}: clearnav/scipy worst ratio {worst:.3f} "
        f"({verdict} target <= {TARGET_RATIO}); first call {first_call_s * 1e3:.0f} ms**"
    )
    return 0 if worst <= TARGET_RATIO else 2


if __name__ == "__main__":
    sys.exit(main())
