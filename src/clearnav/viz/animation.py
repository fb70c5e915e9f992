"""Animated runs and run figures: the robot's footprint following a path over the map.

The animation shows the map and clearance heat map (metres, y up), the planned
path, the executed trail, the footprint circle with a heading tick and the
controller's lookahead point. GIFs use Pillow; MP4 needs ffmpeg, taken from the
``video`` extra (imageio-ffmpeg ships the binary) or the PATH.
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.patches import Circle
from numpy.typing import NDArray

from clearnav import _validate
from clearnav._progress import Progress
from clearnav.errors import ClearnavError, ParameterError
from clearnav.grid.clearance import ClearanceMap
from clearnav.grid.navmap import NavigationMap
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.sim.trace import SimTrace
from clearnav.viz import figures as _figures

__all__ = ["animate_run", "ffmpeg_path", "frame_indices", "plot_run"]

MAX_FRAMES = 240  # size cap: a run longer than this is shown with frames skipped
FPS = 20


def frame_indices(n_steps: int, *, max_frames: int = MAX_FRAMES) -> NDArray[np.int64]:
    """Indices of the steps drawn: evenly spread, always the first and the last.

    >>> frame_indices(10, max_frames=4).tolist()
    [0, 3, 6, 9]
    """
    n = _validate.count("n_steps", n_steps)
    m = _validate.count("max_frames", max_frames, minimum=2)
    if n <= m:
        return np.arange(n, dtype=np.int64)
    return np.unique(np.round(np.linspace(0, n - 1, m)).astype(np.int64))


def ffmpeg_path() -> str | None:
    """An ffmpeg executable: the ``video`` extra's bundled one, else the PATH's, else None."""
    try:
        import imageio_ffmpeg

        exe: str = imageio_ffmpeg.get_ffmpeg_exe()
        return exe
    except (ImportError, RuntimeError):
        return shutil.which("ffmpeg")


def _map_axes(ax: Axes, grid: OccupancyGrid, clearance: ClearanceMap, *, zoom: bool = True) -> None:
    res = grid.resolution_m
    extent = _figures.map_extent(grid)
    heat = np.where(np.isfinite(clearance.distance_cells), clearance.distance_cells * res, np.nan)
    heat = np.ma.masked_where(grid.occupied | grid.unknown_mask, heat)
    ax.imshow(heat, origin="lower", extent=extent, cmap="viridis", alpha=0.85)
    _figures.draw_obstacles(ax, grid)
    x0, x1, y0, y1 = _figures.known_view(grid) if zoom else extent
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")


def _write_gif(out: Path, images: list[NDArray[np.uint8]]) -> None:
    from PIL import Image

    frames = [Image.fromarray(img).quantize(colors=128, method=Image.Quantize.MEDIANCUT)
              for img in images]  # fmt: skip
    frames[0].save(out, save_all=True, append_images=frames[1:], duration=round(1000 / FPS),
                   loop=0, optimize=True)  # fmt: skip


def _write_mp4(out: Path, images: list[NDArray[np.uint8]], ffmpeg: str) -> None:
    h, w = images[0].shape[:2]
    even_h, even_w = h - h % 2, w - w % 2  # yuv420p wants even sizes
    cmd = [ffmpeg, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24",
           "-s", f"{even_w}x{even_h}", "-r", str(FPS), "-i", "-", "-an", "-vcodec", "libx264",
           "-pix_fmt", "yuv420p", str(out)]  # fmt: skip
    data = b"".join(np.ascontiguousarray(img[:even_h, :even_w]).tobytes() for img in images)
    subprocess.run(cmd, input=data, check=True, capture_output=True, timeout=300)


def animate_run(
    world: NavigationMap,
    trace: SimTrace,
    out_path: str | os.PathLike[str],
    *,
    robot_radius_m: float | None = None,
    title: str = "",
    max_frames: int = MAX_FRAMES,
    max_pixels: int = 640,
) -> Path:
    """Write the run as an animated GIF (``.gif``) or an MP4 (``.mp4``).

    At most ``max_frames`` frames (steps skipped evenly) at 20 frames per second,
    and at most ``max_pixels`` on the longer side, keep GIFs small. The footprint
    drawn is ``robot_radius_m``, by default the navigation map's robot.
    """
    grid, clearance = world.grid, world.clearance
    out = Path(out_path)
    suffix = out.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ParameterError(f"animation must be a .gif or .mp4 file, got {str(out)!r}")
    if not out.parent.is_dir():
        raise ParameterError(f"animation folder {str(out.parent)!r} does not exist")
    radius = _validate.positive(
        "robot_radius_m", world.robot_radius_m if robot_radius_m is None else robot_radius_m
    )
    if len(trace) == 0:
        raise ParameterError("the trace is empty: nothing to animate")
    ffmpeg = None
    if suffix == ".mp4":
        ffmpeg = ffmpeg_path()
        if ffmpeg is None:
            raise ClearnavError(
                "writing .mp4 needs ffmpeg: install the extra with pip install 'clearnav[video]'"
                " or write a .gif"
            )
    frames = frame_indices(len(trace), max_frames=max_frames)
    aspect = grid.height / grid.width
    dpi = 80
    width_in = max_pixels / dpi if aspect <= 1 else max_pixels / dpi / aspect
    fig, canvas = _figures.agg_figure((width_in, max(2.5, width_in * aspect + 0.6)), dpi)
    ax = fig.subplots()
    _map_axes(ax, grid, clearance)
    path = trace.path_world_m
    ax.plot(path[:, 0], path[:, 1], color="white", linewidth=1.5, linestyle="--", label="plan")
    (trail,) = ax.plot([], [], color="#e69f00", linewidth=2.0, label="executed")
    body = Circle((trace.x_m[0], trace.y_m[0]), radius, facecolor="#d55e00", alpha=0.55,
                  edgecolor="white", linewidth=1.2, zorder=5)  # fmt: skip
    ax.add_patch(body)
    (heading,) = ax.plot([], [], color="white", linewidth=1.5, zorder=6)
    # A fixed-size ring keeps the robot visible on large maps, where the true-size
    # footprint may be only a few pixels across.
    (halo,) = ax.plot([], [], marker="o", markersize=16, markerfacecolor="none",
                      markeredgecolor="#d55e00", markeredgewidth=2.0, linestyle="none",
                      label="robot", zorder=6)  # fmt: skip
    (carrot,) = ax.plot([], [], marker="x", color="#f0e442", markersize=9, linestyle="none",
                        markeredgewidth=2, label="lookahead", zorder=6)  # fmt: skip
    stamp = ax.text(0.01, 0.99, "", transform=ax.transAxes, va="top", fontsize=8,
                    color="white", bbox={"facecolor": "black", "alpha": 0.5, "pad": 2})  # fmt: skip
    ax.legend(loc="lower right", fontsize=7, framealpha=0.7)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    progress = Progress(f"{out.name} frames")

    def draw(i: int) -> tuple[Artist, ...]:
        k = int(frames[i])
        x, y, yaw = trace.x_m[k], trace.y_m[k], trace.yaw_rad[k]
        trail.set_data(trace.x_m[: k + 1], trace.y_m[: k + 1])
        body.center = (x, y)
        halo.set_data([x], [y])
        body.set_facecolor("#cc0000" if trace.contact[k] else "#d55e00")
        heading.set_data([x, x + radius * math.cos(yaw)], [y, y + radius * math.sin(yaw)])
        lx, ly = trace.lookahead_m[k]
        carrot.set_data([lx] if np.isfinite(lx) else [], [ly] if np.isfinite(ly) else [])
        stamp.set_text(f"t = {trace.t_s[k]:5.2f} s   v = {trace.v_mps[k]:4.2f} m/s")
        progress(i + 1, len(frames))
        return trail, body, halo, heading, carrot, stamp

    # Render the static layers once and blit the moving artists onto a copy of
    # them per frame: ~20x faster than a full redraw of the map for each frame.
    moving = (trail, body, halo, heading, carrot, stamp)
    for artist in moving:
        artist.set_animated(True)
    # backend_agg is not annotated: its blitting methods are untyped calls for mypy.
    canvas.draw()  # type: ignore[no-untyped-call]
    background = canvas.copy_from_bbox(fig.bbox)  # type: ignore[no-untyped-call]
    images = []
    for i in range(len(frames)):
        canvas.restore_region(background)  # type: ignore[no-untyped-call]
        for moved in draw(i):
            ax.draw_artist(moved)
        rgba = np.asarray(canvas.buffer_rgba())  # type: ignore[no-untyped-call]
        images.append(rgba[:, :, :3].copy())
    progress.close()
    try:
        if suffix == ".gif":
            _write_gif(out, images)
        else:
            _write_mp4(out, images, str(ffmpeg))
    except (OSError, ValueError, subprocess.SubprocessError) as exc:
        raise ClearnavError(f"cannot write animation {str(out)!r}: {exc}") from None
    return out


def plot_run(
    world: NavigationMap,
    trace: SimTrace,
    out_path: str | os.PathLike[str],
    *,
    robot_radius_m: float | None = None,
    executed_clearance_m: NDArray[np.float64] | None = None,
    title: str = "",
) -> Path:
    """A static figure: planned vs executed path on the map, speed and clearance over time.

    ``executed_clearance_m`` (N,) is the exact clearance of the robot centre at each
    step (``SimResult.clearance_m``); the footprint radius (by default the
    navigation map's robot) is drawn as the contact line.
    """
    grid, clearance = world.grid, world.clearance
    out = Path(out_path)
    if not out.parent.is_dir():
        raise ParameterError(f"plot folder {str(out.parent)!r} does not exist")
    radius = _validate.positive(
        "robot_radius_m", world.robot_radius_m if robot_radius_m is None else robot_radius_m
    )
    fig, _ = _figures.agg_figure((11.0, 5.6), 120)
    grid_spec = fig.add_gridspec(2, 2, width_ratios=(1.25, 1.0))
    ax_map = fig.add_subplot(grid_spec[:, 0])
    ax_v = fig.add_subplot(grid_spec[0, 1])
    ax_c = fig.add_subplot(grid_spec[1, 1], sharex=ax_v)
    _map_axes(ax_map, grid, clearance)
    path = trace.path_world_m
    ax_map.plot(path[:, 0], path[:, 1], color="white", linestyle="--", linewidth=1.6,
                label="planned")  # fmt: skip
    ax_map.plot(trace.x_m, trace.y_m, color="#e69f00", linewidth=2.0, label="executed")
    hits = np.flatnonzero(trace.contact)
    if hits.size:
        ax_map.plot(trace.x_m[hits], trace.y_m[hits], "o", color="#cc0000", markersize=3,
                    label="contact")  # fmt: skip
    ax_map.add_patch(Circle((trace.x_m[-1], trace.y_m[-1]), radius, facecolor="none",
                            edgecolor="#d55e00", linewidth=1.5))  # fmt: skip
    ax_map.legend(loc="lower right", fontsize=8, framealpha=0.8)
    ax_map.set_title(title or "planned vs executed path", fontsize=10)
    ax_v.plot(trace.t_s, trace.v_mps, color="#0072b2", label="v (m/s)")
    ax_v.plot(trace.t_s, trace.omega_radps, color="#cc79a7", label="ω (rad/s)")
    ax_v.set_ylabel("speed")
    ax_v.legend(fontsize=8, loc="upper right")
    ax_v.grid(True, alpha=0.3)
    if executed_clearance_m is not None:
        ax_c.plot(trace.t_s, executed_clearance_m, color="#009e73", label="centre clearance")
    ax_c.axhline(radius, color="#d55e00", linestyle=":", label="robot radius (contact)")
    ax_c.set_xlabel("time (s)")
    ax_c.set_ylabel("clearance (m)")
    ax_c.legend(fontsize=8, loc="upper right")
    ax_c.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out)
    return out
