"""Animations and run figures from a hand-made trace."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from clearnav.errors import ParameterError
from clearnav.grid import OccupancyGrid, navigation_map
from clearnav.sim import SimTrace
from clearnav.viz.animation import animate_run, ffmpeg_path, frame_indices, plot_run


def _scene(n: int = 120) -> tuple[OccupancyGrid, SimTrace]:
    occupied = np.zeros((40, 60), dtype=bool)
    occupied[25:40, 20:24] = True  # a wall in the top half: the map is not symmetric
    grid = OccupancyGrid(occupied, resolution_m=0.1, origin_x_m=-1.0, origin_y_m=-2.0)
    t = np.arange(n) * 0.05
    x = -0.5 + 0.04 * np.arange(n)
    y = np.full(n, -1.0) + 0.3 * np.sin(t)
    yaw = np.arctan2(np.gradient(y), np.gradient(x))
    look = np.column_stack([x + 0.5, y])
    look[-5:] = np.nan
    contact = np.zeros(n, dtype=bool)
    contact[50:53] = True
    trace = SimTrace(
        t_s=t, x_m=x, y_m=y, yaw_rad=yaw, v_mps=np.full(n, 0.8), omega_radps=np.gradient(yaw) / 0.05,
        cmd_v_mps=np.full(n, 0.8), cmd_omega_radps=np.zeros(n), contact=contact, lookahead_m=look,
        path_world_m=np.column_stack([x, np.full(n, -1.0)]), dt_s=0.05,
    )  # fmt: skip
    return grid, trace


def test_frame_indices_cap_and_ends() -> None:
    idx = frame_indices(1000, max_frames=100)
    assert len(idx) <= 100 and idx[0] == 0 and idx[-1] == 999
    assert frame_indices(5).tolist() == [0, 1, 2, 3, 4]


def test_gif_is_small_and_capped(tmp_path: Path) -> None:
    grid, trace = _scene()
    out = animate_run(navigation_map(grid), trace, tmp_path / "run.gif", robot_radius_m=0.2,
                      max_frames=30, max_pixels=320)  # fmt: skip
    with Image.open(out) as gif:
        assert gif.n_frames <= 30
        assert max(gif.size) <= 340
    assert out.stat().st_size < 2_000_000


@pytest.mark.skipif(ffmpeg_path() is None, reason="no ffmpeg: install the video extra")
def test_mp4(tmp_path: Path) -> None:
    grid, trace = _scene(40)
    out = animate_run(navigation_map(grid), trace, tmp_path / "run.mp4", robot_radius_m=0.2)
    assert out.read_bytes()[4:8] == b"ftyp"


def test_run_figure(tmp_path: Path) -> None:
    grid, trace = _scene()
    clear = np.linspace(1.0, 0.3, len(trace))
    out = plot_run(navigation_map(grid), trace, tmp_path / "run.png", robot_radius_m=0.2,
                   executed_clearance_m=clear)  # fmt: skip
    assert out.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(
    ("name", "fragment"), [("missing/run.gif", "does not exist"), ("run.avi", ".gif or .mp4")]
)
def test_bad_animation_paths(tmp_path: Path, name: str, fragment: str) -> None:
    grid, trace = _scene(10)
    with pytest.raises(ParameterError, match=fragment):
        animate_run(navigation_map(grid), trace, tmp_path / name, robot_radius_m=0.2)


def test_bad_radius(tmp_path: Path) -> None:
    grid, trace = _scene(10)
    with pytest.raises(ParameterError, match="robot_radius_m"):
        animate_run(navigation_map(grid), trace, tmp_path / "a.gif", robot_radius_m=-math.inf)
