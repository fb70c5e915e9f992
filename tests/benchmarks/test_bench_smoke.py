"""Smoke tests of the benchmark helpers: the baselines must solve the same problem as clearnav.

No timing here; the benchmarks themselves live in ``benchmarks/`` (``make bench``).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

from _common import far_apart_query, path_length_cells, random_grid
from bench_heapq_baseline import heapq_astar
from clearnav.planning import astar


def test_heapq_baseline_matches_clearnav_cost() -> None:
    blocked = random_grid(64, 0.2, 7)
    query = far_apart_query(blocked)
    base = heapq_astar(blocked.tolist(), query.start, query.goal)
    plan = astar(blocked, query.start, query.goal)
    assert plan.found
    assert base.cost == pytest.approx(plan.cost, rel=1e-12)
    assert path_length_cells(np.array(base.path)) == pytest.approx(plan.cost, rel=1e-12)


def test_same_cost_peers_agree_on_a_small_map() -> None:
    pytest.importorskip("tcod")
    pytest.importorskip("skimage")
    pytest.importorskip("pyastar2d")
    from bench_astar_peers import PeersConfig, corner_cutting_probe, run

    cut = corner_cutting_probe()
    assert not cut["clearnav"]
    assert not cut["tcod CustomGraph (condition)"]
    assert not cut["scipy csgraph"]
    result = run(PeersConfig(size_cells=48, repeats=1))
    assert result["peers"]["tcod"]["rel_diff_path_length"] < 1e-9
    assert result["peers"]["csgraph"]["rel_diff_cost"] < 1e-9


def test_jps_benchmark_runs_without_data_and_checks_costs(tmp_path: Path) -> None:
    pytest.importorskip("pyastar2d")
    from bench_jps import JpsConfig, run

    result = run(JpsConfig(data=tmp_path / "absent", random_size_cells=64, random_repeats=1))
    assert result["suites"] == [] and result["data"].startswith("absent")
    r = result["random"]
    assert r["cost_difference"] < 1e-9 and r["expansions_jps"] <= r["expansions_cells"]
    assert [c["target"] for c in result["checks"]] == [
        "2048² random: A* (auto) time / cell-by-cell time"
    ]


def test_landmark_benchmark_compares_like_with_like() -> None:
    from bench_landmarks import _compare

    blocked = random_grid(48, 0.15, 3)
    q = far_apart_query(blocked)
    r = _compare(blocked, [(q.start, q.goal)], 1, weight=8.0)
    assert r["max_rel_cost_difference"] < 1e-9 and r["queries"] == 1
    assert r["mean_expansions"]["clr_lm"] <= r["mean_expansions"]["clr"]
