"""The curated public API: what `import clearnav` offers, and that the core stays light."""

from __future__ import annotations

import subprocess
import sys

import clearnav

EXPECTED = {
    "CellBlockedError", "ClearanceMap", "ClearnavError", "InsufficientClearanceError",
    "MapError", "MapFormatError", "OccupancyGrid", "OutOfBoundsError", "ParameterError",
    "PlanResult", "PlanStatus", "RequestError", "__version__", "astar", "bfs",
    "clearance_astar", "clearance_map", "d_min_from_radius", "dijkstra",
    "euclidean_distance_transform", "get_scenario", "greedy_best_first", "load_map",
    "path_metrics", "read_movingai_map", "read_rosmap", "seed_clearance_astar", "write_rosmap",
}  # fmt: skip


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
