"""Animated runs and run figures: the robot's footprint following a path over the map.

The animation shows the map and clearance heat map (metres, y up), the planned
path, the executed trail, the footprint circle with a heading tick and the
controller's lookahead point. It plays in real time by default (``speed`` is a
multiple of real time); a run too long for the frame cap at 20 frames per second
is drawn with steps skipped and each frame held longer, so the speed stays the
one asked for, and every frame states it. GIFs use Pillow; MP4 needs ffmpeg, taken
from the ``video`` extra (imageio-ffmpeg ships the binary) or the PATH.
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
from collections.abc import Sequence
from dataclasses import dataclass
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

__all__ = ["Playback", "animate_run", "ffmpeg_path", "playback", "plot_run"]

MAX_FRAMES = 240  # size cap: a longer run is drawn with steps skipped, each frame held longer
# The shortest frame, 20 frames per second. GIF delays are whole centiseconds and
# browsers slow down delays under 20 ms, so every frame lasts a multiple of 10 ms >= 50.
FRAME_MS = 50
_DELAY_STEP_MS = 10


@dataclass(frozen=True)
class Playback:
    """Which steps an animation draws and how long each frame is shown.

    Attributes
    ----------
    steps : (F,) int64
        Trace index drawn in each frame, non-decreasing; the first and the last step.
    frame_ms : int
        How long each frame is shown, milliseconds (a multiple of 10, >= 50).
    speed : float
        Multiple of real time the animation plays at (simulated seconds per second).
    """

    steps: NDArray[np.int64]
    frame_ms: int
    speed: float

    @property
    def duration_s(self) -> float:
        """Playing time, seconds: frames x frame time."""
        return len(self.steps) * self.frame_ms / 1000.0

    def label(self) -> str:
        """The playback speed as the figure states it, e.g. ``"2.0x real time"``."""
        if self.speed == 1.0:
            return "real time"
        value = f"{self.speed:.1f}" if self.speed >= 0.95 else f"{self.speed:.2g}"
        return f"{value}x real time"


def playback(
    t_s: NDArray[np.float64], *, speed: float = 1.0, max_frames: int = MAX_FRAMES
) -> Playback:
    """The frames of an animation of steps at times ``t_s`` (N,) s, played at ``speed``.

    Frame ``i`` shows the last step at or before ``t_s[0] + i·speed·frame_ms``, and
    the last frame the last step (so a run of two steps or more has two frames or more). Frames last :data:`FRAME_MS` unless more than
    ``max_frames`` would be needed; then each lasts the shortest multiple of 10 ms
    that keeps them within the cap, so the animation still plays at ``speed``.

    >>> p = playback(np.arange(6) * 0.05)  # 6 steps of 50 ms: every step, 50 ms each
    >>> p.steps.tolist(), p.frame_ms, p.label()
    ([0, 1, 2, 3, 4, 5], 50, 'real time')
    >>> p = playback(np.arange(6) * 0.05, speed=2.0)
    >>> p.steps.tolist(), p.frame_ms, p.label()
    ([0, 2, 5], 50, '2.0x real time')
    >>> p = playback(np.arange(1000) * 0.05)  # 50 s: 238 frames of 210 ms, still real time
    >>> len(p.steps), p.frame_ms, round(p.duration_s, 2)
    (238, 210, 49.98)
    """
    t = np.asarray(t_s, dtype=np.float64)
    _validate.count("n_steps", int(t.size))
    rate = _validate.positive("speed", speed)
    cap = _validate.count("max_frames", max_frames, minimum=2)
    span_s = float(t[-1] - t[0])
    frame_ms = FRAME_MS
    while True:
        interval_s = rate * frame_ms / 1000.0  # simulated time per frame
        # Frames cover (span, span + interval]; 1e-9: a span of k intervals is k + 1 frames.
        # A run shorter than one frame still shows its start and its end.
        n_frames = max(math.floor(span_s / interval_s + 1e-9) + 1, min(2, t.size))
        if n_frames <= cap:
            break
        frame_ms += _DELAY_STEP_MS
    times = t[0] + np.arange(n_frames) * interval_s
    steps = np.clip(np.searchsorted(t, times + 1e-9, side="right") - 1, 0, t.size - 1)
    steps[-1] = t.size - 1  # the run's end is always shown
    return Playback(steps=steps.astype(np.int64), frame_ms=frame_ms, speed=rate)


def ffmpeg_path() -> str | None:
    """An ffmpeg executable: the ``video`` extra's bundled one, else the PATH's, else None."""
    try:
        import imageio_ffmpeg

        exe: str = imageio_ffmpeg.get_ffmpeg_exe()
        return exe
    except (ImportError, RuntimeError):
        return shutil.which("ffmpeg")


def _map_axes(ax: Axes, grid: OccupancyGrid, clearance: ClearanceMap, *, zoom: bool = True) -> None:
    _figures.draw_clearance(ax, grid, clearance, alpha=0.85)
    _figures.draw_obstacles(ax, grid)
    x0, x1, y0, y1 = _figures.known_view(grid) if zoom else _figures.map_extent(grid)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    _figures.orient(ax, grid)
    ax.set_aspect("equal")


def _ends(trace: SimTrace) -> tuple[tuple[float, float], tuple[float, float]]:
    """Start (where the robot began) and goal (the plan's last point), metres."""
    goal = trace.path_world_m[-1] if len(trace.path_world_m) else (trace.x_m[-1], trace.y_m[-1])
    return (float(trace.x_m[0]), float(trace.y_m[0])), (float(goal[0]), float(goal[1]))


def _write_gif(out: Path, images: list[NDArray[np.uint8]], frame_ms: int) -> None:
    from PIL import Image

    frames = [Image.fromarray(img).quantize(colors=128, method=Image.Quantize.MEDIANCUT)
              for img in images]  # fmt: skip
    frames[0].save(out, save_all=True, append_images=frames[1:], duration=frame_ms,
                   loop=0, optimize=True)  # fmt: skip


def _write_mp4(out: Path, images: list[NDArray[np.uint8]], ffmpeg: str, frame_ms: int) -> None:
    h, w = images[0].shape[:2]
    even_h, even_w = h - h % 2, w - w % 2  # yuv420p wants even sizes
    cmd = [ffmpeg, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24",
           "-s", f"{even_w}x{even_h}", "-r", f"1000/{frame_ms}", "-i", "-", "-an",
           "-vcodec", "libx264", "-pix_fmt", "yuv420p", str(out)]  # fmt: skip
    data = b"".join(np.ascontiguousarray(img[:even_h, :even_w]).tobytes() for img in images)
    subprocess.run(cmd, input=data, check=True, capture_output=True, timeout=300)


def animate_run(
    world: NavigationMap,
    trace: SimTrace,
    out_path: str | os.PathLike[str],
    *,
    robot_radius_m: float | None = None,
    title: str = "",
    speed: float = 1.0,
    max_frames: int = MAX_FRAMES,
    max_pixels: int = 640,
) -> Path:
    """Write the run as an animated GIF (``.gif``) or an MP4 (``.mp4``).

    Plays at ``speed`` times real time (1.0, the default, is real time; every frame
    states the speed). At most ``max_frames`` frames (steps skipped evenly in time,
    each frame held longer: see :func:`playback`) and at most ``max_pixels`` on the
    longer side keep GIFs small. The footprint drawn is ``robot_radius_m``, by
    default the navigation map's robot; the goal (the plan's end) is marked and the
    key sits below the map. A progress line counts the frames on stderr when it is
    a terminal.

    Parameters
    ----------
    world : NavigationMap
        The world of the run; its grid and centre clearance map are drawn.
    trace : SimTrace
        The run (at least one step), with its plan in ``path_world_m``.
    out_path : path-like
        A ``.gif`` or ``.mp4`` file in a folder that must exist; an existing file
        is replaced.
    robot_radius_m : float, optional
        Radius of the footprint drawn, metres (> 0); default the navigation
        map's robot.
    title : str, default ""
        Title above the map.
    speed : float, default 1.0
        Multiple of real time (> 0).
    max_frames : int, default 240
        Most frames drawn (>= 2).
    max_pixels : int, default 640
        Size of the map in pixels at 80 dpi: the figure's width for a map wider
        than tall, else about the map's height (the key and the title add to the
        height).

    Returns
    -------
    pathlib.Path
        ``out_path``, the file written.

    Raises
    ------
    ParameterError
        The suffix is not ``.gif`` or ``.mp4``, the folder does not exist, the
        radius is not > 0, the trace is empty, ``speed`` is not > 0 or
        ``max_frames`` is below 2.
    ClearnavError
        An ``.mp4`` without ffmpeg (install ``clearnav[video]``), or the file
        cannot be written.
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
    plan = playback(trace.t_s, speed=speed, max_frames=max_frames)
    ffmpeg = None
    if suffix == ".mp4":
        ffmpeg = ffmpeg_path()
        if ffmpeg is None:
            raise ClearnavError(
                "writing .mp4 needs ffmpeg: install the extra with pip install 'clearnav[video]'"
                " or write a .gif"
            )
    frames = plan.steps
    aspect = grid.height / grid.width
    dpi = 80
    width_in = max_pixels / dpi if aspect <= 1 else max_pixels / dpi / aspect
    # The key below the map: as many columns of ~1.5 in as fit, and room for its rows.
    key = _figures.map_key(grid)
    ncol = max(1, min(4, int(width_in / 1.5)))
    key_rows = math.ceil((6 + len(key)) / ncol)
    height_in = width_in * aspect + 0.75 + 0.16 * key_rows
    fig, canvas = _figures.agg_figure((width_in, max(2.5, height_in)), dpi)
    ax = fig.subplots()
    _map_axes(ax, grid, clearance)
    path = trace.path_world_m
    ax.plot(path[:, 0], path[:, 1], color="white", linewidth=1.5, linestyle="--", label="plan",
            path_effects=_figures.PLAN_STROKE)  # fmt: skip
    (trail,) = ax.plot([], [], color="#e69f00", linewidth=2.0, label="executed")
    body = Circle((trace.x_m[0], trace.y_m[0]), radius, facecolor="#d55e00", alpha=0.55,
                  edgecolor="white", linewidth=1.2, zorder=5)  # fmt: skip
    ax.add_patch(body)
    (heading,) = ax.plot([], [], color="white", linewidth=1.5, zorder=6)
    # A fixed-size ring keeps the robot visible on large maps, where the true-size
    # footprint may be only a few pixels across.
    (halo,) = ax.plot([], [], marker="o", markersize=16, markerfacecolor="none",
                      markeredgecolor="#d55e00", markeredgewidth=2.0, linestyle="none",
                      label=f"robot, r = {radius:g} m", zorder=6)  # fmt: skip
    (carrot,) = ax.plot([], [], marker="x", color="#f0e442", markersize=9, linestyle="none",
                        markeredgewidth=2, label="lookahead", zorder=6)  # fmt: skip
    start, goal = _ends(trace)
    _figures.mark_ends(ax, start, goal, markersize=11)
    stamp = ax.text(0.01, 0.99, "", transform=ax.transAxes, va="top", fontsize=8,
                    color="white", bbox={"facecolor": "black", "alpha": 0.5, "pad": 2})  # fmt: skip
    _figures.legend_below(ax, key, ncol=ncol, fontsize=7)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    progress = Progress(f"{out.name} frames")
    speed_text = plan.label()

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
        stamp.set_text(f"t = {trace.t_s[k]:5.2f} s   v = {trace.v_mps[k]:4.2f} m/s   "
                       f"({speed_text})")  # fmt: skip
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
            _write_gif(out, images, plan.frame_ms)
        else:
            _write_mp4(out, images, str(ffmpeg), plan.frame_ms)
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
    speed_cap_m_s: NDArray[np.float64] | None = None,
    replanned_paths_m: Sequence[NDArray[np.float64]] = (),
) -> Path:
    """A static figure: planned vs executed path on the map, speed and clearance over time.

    The footprint radius is drawn at the end of the run and as the contact line
    of the clearance panel. The start and the goal (the plan's end) are marked;
    the key sits below the map.

    Parameters
    ----------
    world : NavigationMap
        The world of the run; its grid and centre clearance map are drawn.
    trace : SimTrace
        The run, with its plan in ``path_world_m``.
    out_path : path-like
        The file to write, in a folder that must exist; an existing file is
        replaced. matplotlib picks the format from the suffix (PNG when there is
        none, or with ``.png``).
    robot_radius_m : float, optional
        Radius of the footprint drawn, metres (> 0); default the navigation
        map's robot.
    executed_clearance_m : (N,) float64 array, optional
        The exact clearance of the robot centre at each step, metres
        (``SimResult.clearance_m``); None leaves the clearance curve out.
    title : str, default ""
        Title of the map panel; empty for "planned vs executed path".
    speed_cap_m_s : (N,) float64 array, optional
        The speed zones' cap at each step, m/s, ``inf`` outside them
        (``SimResult.speed_cap_m_s``); drawn in the speed panel. The map's zones
        are drawn on the map in any case.
    replanned_paths_m : sequence of (M, 2) float64 arrays
        The paths a replanning run switched to (``SimResult.swapped_paths``),
        drawn thin under the executed path, the last one solid.

    Returns
    -------
    pathlib.Path
        ``out_path``, the file written (11 x 6.2 inches at 120 dpi).

    Raises
    ------
    ParameterError
        The output folder does not exist or the radius is not > 0.
    ClearnavError
        The figure file cannot be written.
    """
    grid, clearance = world.grid, world.clearance
    out = Path(out_path)
    if not out.parent.is_dir():
        raise ParameterError(f"plot folder {str(out.parent)!r} does not exist")
    radius = _validate.positive(
        "robot_radius_m", world.robot_radius_m if robot_radius_m is None else robot_radius_m
    )
    fig, _ = _figures.agg_figure((11.0, 6.2), 120)
    grid_spec = fig.add_gridspec(2, 2, width_ratios=(1.25, 1.0))
    ax_map = fig.add_subplot(grid_spec[:, 0])
    ax_v = fig.add_subplot(grid_spec[0, 1])
    ax_c = fig.add_subplot(grid_spec[1, 1], sharex=ax_v)
    _map_axes(ax_map, grid, clearance)
    zone_key = _figures.draw_zones(ax_map, world.zones)
    path = trace.path_world_m
    ax_map.plot(path[:, 0], path[:, 1], color="white", linestyle="--", linewidth=1.6,
                label="planned", path_effects=_figures.PLAN_STROKE)  # fmt: skip
    for i, q in enumerate(replanned_paths_m):
        last = i == len(replanned_paths_m) - 1
        label = f"replanned ({len(replanned_paths_m)}, the last solid)" if last else None
        ax_map.plot(q[:, 0], q[:, 1], color="#56b4e9", linewidth=1.2 if last else 0.6,
                    linestyle="-" if last else ":", alpha=1.0 if last else 0.6,
                    label=label)  # fmt: skip
    ax_map.plot(trace.x_m, trace.y_m, color="#e69f00", linewidth=2.0, label="executed")
    hits = np.flatnonzero(trace.contact)
    if hits.size:
        ax_map.plot(trace.x_m[hits], trace.y_m[hits], "o", color="#cc0000", markersize=3,
                    label="contact")  # fmt: skip
    ax_map.add_patch(Circle((trace.x_m[-1], trace.y_m[-1]), radius, facecolor="none",
                            edgecolor="#d55e00", linewidth=1.5,
                            label=f"robot at the end, r = {radius:g} m"))  # fmt: skip
    start, goal = _ends(trace)
    _figures.mark_ends(ax_map, start, goal, markersize=10)
    _figures.legend_below(ax_map, [*_figures.map_key(grid), *zone_key], ncol=3)
    ax_map.set_title(title or "planned vs executed path", fontsize=10)
    ax_v.plot(trace.t_s, trace.v_mps, color="#0072b2", label="v (m/s)")
    if speed_cap_m_s is not None and np.isfinite(speed_cap_m_s).any():
        cap = np.where(np.isfinite(speed_cap_m_s), speed_cap_m_s, np.nan)
        ax_v.plot(trace.t_s, cap, color=_figures.SPEED_COLOUR, linewidth=2.0, linestyle="--",
                  label="speed zone cap (m/s)")  # fmt: skip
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
    return _figures.save(fig, out)
