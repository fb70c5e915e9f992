"""The curated public API: what `import clearnav` and its subpackages offer; light imports."""

from __future__ import annotations

import importlib
import re
import subprocess
import sys

import pytest

import clearnav

EXPECTED = {
    "CellBlockedError", "ClearanceMap", "ClearnavError", "InsufficientClearanceError",
    "MapError", "MapFormatError", "MemoryLimitError", "OccupancyGrid", "OutOfBoundsError", "ParameterError",
    "PlanResult", "PlanStatus", "RequestError", "__version__", "astar", "bfs",
    "clearance_astar", "clearance_map", "d_min_from_radius", "dijkstra",
    "euclidean_distance_transform", "get_scenario", "greedy_best_first", "load_map",
    "path_metrics", "read_movingai_map", "read_rosmap", "seed_clearance_astar", "write_rosmap",
}  # fmt: skip

# Each subpackage's face, and the third-party package its names need (None: none).
SUBPACKAGES = {
    "clearnav.grid": None, "clearnav.maps": None, "clearnav.planning": None,
    "clearnav.robot": None, "clearnav.control": None, "clearnav.sim": None,
    "clearnav.bench": None, "clearnav.viz": "matplotlib", "clearnav.record": "rosbags",
    "clearnav.messages": None,
}  # fmt: skip

# The curated faces of the benchmark and figure packages.
BENCH = {
    "BenchRow", "BenchTable", "ComparisonToAstar", "ControllerRow", "MovingAIMapSummary",
    "MovingAIReport", "MovingAIRow", "PairResult", "PlannerSummary", "PlanningPair",
    "RosmapBenchConfig", "RosmapReport", "ScenarioInfo", "SweepPoint", "Timing",
    "controller_table", "lambda_sweep", "paper_table", "run_movingai", "run_rosmap_bench",
    "sample_pairs", "scenario_table", "time_repeated",
}  # fmt: skip
VIZ = {
    "PATH_COLOURS", "animate_run", "plot_movingai_summary", "plot_pareto", "plot_plan", "plot_run",
    "plot_runs", "plot_tradeoff",
}  # fmt: skip


def _isort_key(name: str) -> tuple[int, str]:
    """Constants, then classes, then the rest, each alphabetical (ruff's RUF022 order)."""
    kind = 0 if re.fullmatch(r"[A-Z0-9_]+", name) else 1 if name[0].isupper() else 2
    return kind, name


def test_all_is_the_curated_list() -> None:
    assert set(clearnav.__all__) == EXPECTED
    for name in clearnav.__all__:
        assert hasattr(clearnav, name), name


def test_every_error_derives_from_the_base() -> None:
    for name in EXPECTED:
        obj = getattr(clearnav, name)
        if isinstance(obj, type) and issubclass(obj, Exception):
            assert issubclass(obj, clearnav.ClearnavError)


def test_core_imports_no_plotting_and_no_middleware() -> None:
    code = (
        "import sys, clearnav, clearnav.planning, clearnav.maps, clearnav.grid\n"
        "bad = [m for m in ('matplotlib', 'rclpy', 'rosbags') if m in sys.modules]\n"
        "print(','.join(bad))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    ).stdout.strip()
    assert out == ""


def test_layers_point_one_way() -> None:
    # grid → maps → planning → robot → control → sim → bench; viz, record, cli on top.
    code = (
        "import sys, clearnav.control\n"
        "print(','.join(m for m in ('clearnav.sim', 'clearnav.bench', 'clearnav.viz',"
        " 'clearnav.record', 'clearnav.cli') if m in sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    ).stdout.strip()
    assert out == ""


@pytest.mark.parametrize(
    ("package", "expected"), [("clearnav.bench", BENCH), ("clearnav.viz", VIZ)]
)
def test_bench_and_viz_faces_are_the_curated_lists(package: str, expected: set[str]) -> None:
    assert set(importlib.import_module(package).__all__) == expected


@pytest.mark.parametrize("package", sorted(SUBPACKAGES))
def test_every_subpackage_face_is_public_sorted_and_importable(package: str) -> None:
    needs = SUBPACKAGES[package]
    if needs is not None:
        pytest.importorskip(needs)
    module = importlib.import_module(package)
    assert module.__doc__, f"{package} says what it holds"
    names = list(module.__all__)
    assert names == sorted(names, key=_isort_key)
    assert len(set(names)) == len(names)
    assert not [n for n in names if n.startswith("_")]
    missing = [n for n in names if not hasattr(module, n)]  # lazy names load here
    assert not missing
    assert set(names) <= set(dir(module))


def test_bench_and_viz_import_no_plotting_and_no_middleware() -> None:
    # clearnav.viz loads matplotlib when a figure function is first looked up, not before.
    code = (
        "import sys, clearnav.bench, clearnav.viz\n"
        "bad = [m for m in ('matplotlib', 'rclpy', 'rosbags') if m in sys.modules]\n"
        "print(','.join(bad))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    ).stdout.strip()
    assert out == ""
