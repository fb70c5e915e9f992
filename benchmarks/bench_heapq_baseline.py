"""clearnav A* against a plain pure-Python heapq A* in the paper's style, in one process.

Run::

    .venv/bin/python benchmarks/bench_heapq_baseline.py [--size 1024] [--repeats 5]

The baseline (:func:`heapq_astar`) is ours, written the way the paper describes
its planner (PAPER.md §2): a dict of g-scores, a ``heapq`` of ``(f, (x, y))``,
a closed set with lazy deletion, 8 neighbours with straight cost 1 and diagonal
√2, no corner cutting, and the Euclidean heuristic. The grid is a list of lists
read as ``grid[y][x]`` (converted outside the timer; it is faster than indexing
a numpy array from Python, so the baseline is not handicapped).

clearnav is timed twice on the same query: with its default octile heuristic
(what users get) and with ``heuristic="euclidean"`` (the baseline's heuristic,
so both expand comparable node sets). The target uses the Euclidean run.
"""

from __future__ import annotations

import argparse
import heapq
import math
from dataclasses import asdict, dataclass
from typing import Any

from _common import (
    SQRT2,
    Cell,
    Check,
    far_apart_query,
    median_ms,
    print_report,
    random_grid,
    relative_difference,
    time_interleaved,
)
from clearnav.planning import astar, warm_up

# (dx, dy, step cost), straight moves first as in the paper.
_STEPS = (
    (0, 1, 1.0),
    (0, -1, 1.0),
    (1, 0, 1.0),
    (-1, 0, 1.0),
    (1, 1, SQRT2),
    (1, -1, SQRT2),
    (-1, 1, SQRT2),
    (-1, -1, SQRT2),
)


@dataclass(frozen=True, kw_only=True)
class BaselineConfig:
    """Parameters of the heapq baseline comparison."""

    size_cells: int = 1024
    density: float = 0.2
    seed: int = 2024
    repeats: int = 5
    min_speedup: float = 50.0


@dataclass(frozen=True, kw_only=True)
class BaselineResult:
    """Outcome of :func:`heapq_astar`: cost ``inf`` and an empty path when none exists."""

    cost: float
    path: list[Cell]
    expansions: int


def heapq_astar(blocked: list[list[bool]], start: Cell, goal: Cell) -> BaselineResult:
    """Pure-Python A*: 8-connected, no corner cutting, Euclidean heuristic.

    ``blocked[y][x]`` is True for an obstacle; cells are ``(x, y)``.

    >>> heapq_astar([[False, True], [False, False]], (0, 0), (1, 1)).path
    [(0, 0), (0, 1), (1, 1)]
    """
    height, width = len(blocked), len(blocked[0])
    gx, gy = goal
    g: dict[Cell, float] = {start: 0.0}
    parent: dict[Cell, Cell] = {}
    closed: set[Cell] = set()
    open_list: list[tuple[float, Cell]] = [(math.hypot(start[0] - gx, start[1] - gy), start)]
    expansions = 0
    while open_list:
        _, node = heapq.heappop(open_list)
        if node in closed:
            continue
        if node == goal:
            path = [node]
            while path[-1] in parent:
                path.append(parent[path[-1]])
            return BaselineResult(cost=g[goal], path=path[::-1], expansions=expansions)
        closed.add(node)
        expansions += 1
        x, y = node
        g_node = g[node]
        for dx, dy, step in _STEPS:
            nx, ny = x + dx, y + dy
            if not (0 <= nx < width and 0 <= ny < height) or blocked[ny][nx]:
                continue
            if dx and dy and (blocked[y][nx] or blocked[ny][x]):
                continue
            tentative = g_node + step
            if tentative < g.get((nx, ny), math.inf):
                g[(nx, ny)] = tentative
                parent[(nx, ny)] = node
                f = tentative + math.hypot(nx - gx, ny - gy)
                heapq.heappush(open_list, (f, (nx, ny)))
    return BaselineResult(cost=math.inf, path=[], expansions=expansions)


def run(config: BaselineConfig | None = None) -> dict[str, Any]:
    """Time the baseline and clearnav on one query; returns results and checks."""
    cfg = config or BaselineConfig()
    blocked = random_grid(cfg.size_cells, cfg.density, cfg.seed)
    query = far_apart_query(blocked)
    as_lists = blocked.tolist()
    warm_up()
    out: dict[str, Any] = {}

    def run_baseline() -> None:
        out["baseline"] = heapq_astar(as_lists, query.start, query.goal)

    def run_octile() -> None:
        out["octile"] = astar(blocked, query.start, query.goal, tie_break="none")

    def run_euclidean() -> None:
        out["euclidean"] = astar(
            blocked, query.start, query.goal, heuristic="euclidean", tie_break="none"
        )

    times = time_interleaved(
        {"heapq": run_baseline, "clearnav_octile": run_octile, "clearnav_euclid": run_euclidean},
        cfg.repeats,
    )
    ms = {name: median_ms(t) for name, t in times.items()}
    base: BaselineResult = out["baseline"]
    octile, euclid = out["octile"], out["euclidean"]
    speedup = ms["heapq"] / ms["clearnav_euclid"]
    # Two readings of the target, both reported: clearnav's A* as shipped (octile
    # heuristic, its default) against the paper-style baseline, and the strict
    # like-for-like one with the baseline's Euclidean heuristic.
    checks = [
        Check(
            target=f"A* {cfg.size_cells}² speed-up vs pure-Python heapq A* (clearnav defaults)",
            value=ms["heapq"] / ms["clearnav_octile"],
            unit="x",
            op=">=",
            threshold=cfg.min_speedup,
        ),
        Check(
            target=f"A* {cfg.size_cells}² speed-up vs pure-Python heapq A* (same Euclidean h)",
            value=speedup,
            unit="x",
            op=">=",
            threshold=cfg.min_speedup,
        ),
    ]
    return {
        "config": asdict(cfg),
        "query": asdict(query),
        "heapq": {
            "median_ms": ms["heapq"],
            "cost": base.cost,
            "expansions": base.expansions,
            "us_per_expansion": ms["heapq"] * 1e3 / base.expansions,
        },
        "clearnav_euclidean": {
            "median_ms": ms["clearnav_euclid"],
            "cost": euclid.cost,
            "expansions": euclid.expansions,
            "us_per_expansion": ms["clearnav_euclid"] * 1e3 / euclid.expansions,
            "speedup": speedup,
        },
        "clearnav_octile": {
            "median_ms": ms["clearnav_octile"],
            "cost": octile.cost,
            "expansions": octile.expansions,
            "us_per_expansion": ms["clearnav_octile"] * 1e3 / octile.expansions,
            "speedup": ms["heapq"] / ms["clearnav_octile"],
        },
        "max_rel_cost_diff": max(
            relative_difference(base.cost, euclid.cost),
            relative_difference(base.cost, octile.cost),
        ),
        "times_ms": {name: [t * 1e3 for t in ts] for name, ts in times.items()},
        "checks": [c.as_dict() for c in checks],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=BaselineConfig.size_cells)
    parser.add_argument("--repeats", type=int, default=BaselineConfig.repeats)
    parser.add_argument("--seed", type=int, default=BaselineConfig.seed)
    args = parser.parse_args()
    config = BaselineConfig(size_cells=args.size, repeats=args.repeats, seed=args.seed)
    print_report("A* vs pure-Python heapq A*", run(config))


if __name__ == "__main__":
    main()
