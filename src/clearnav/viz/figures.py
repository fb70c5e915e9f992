"""Map, clearance heat map and planned paths, drawn in metres in the map frame."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from clearnav.errors import ClearnavError, ParameterError
from clearnav.grid.clearance import ClearanceMap
from clearnav.grid.navmap import NavigationMap
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.grid.passages import Passage
from clearnav.grid.zones import Polygon, Zones
from clearnav.planning.result import PlanResult

try:
    from matplotlib import colormaps, patheffects
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.colors import ListedColormap
    from matplotlib.figure import Figure
    from matplotlib.image import AxesImage
    from matplotlib.legend import Legend
    from matplotlib.patches import Circle, Patch, PathPatch
    from matplotlib.path import Path as MplPath
except ImportError as exc:  # pragma: no cover - exercised only without the extra
    raise ImportError(
        "clearnav.viz needs matplotlib: install the extra with pip install 'clearnav[viz]'"
    ) from exc

__all__ = ["CLEARANCE_CMAP", "PATH_COLOURS", "agg_figure", "draw_zones", "known_view",
           "mark_passages", "plot_plan"]  # fmt: skip

# Colour-blind-safe (Okabe–Ito), readable on the viridis heat map.
PATH_COLOURS = ("#ffffff", "#e69f00", "#56b4e9", "#009e73", "#f0e442", "#d55e00", "#cc79a7")
OCCUPIED_COLOUR = "#000000"
UNKNOWN_COLOUR = "#9e9e9e"
START_COLOUR = "#009e73"
PLAN_STROKE = (patheffects.withStroke(linewidth=3.0, foreground="#202020"),)  # white on white
_DISC_STROKE = (patheffects.withStroke(linewidth=2.6, foreground="#202020"),)
_BELOW_X_LABEL_PT = 34.0
GOAL_COLOUR = "#d55e00"
# Okabe-Ito blue and vermillion: told apart with every common colour-vision deficiency.
FITS_COLOUR = "#0072b2"
NO_FIT_COLOUR = "#d55e00"
_LABEL_STROKE = (patheffects.withStroke(linewidth=2.5, foreground="white"),)
# More labels than this on one map overlap into noise: the rest are marked, not labelled.
MAX_PASSAGE_LABELS = 40

# viridis without its darkest third: zero clearance is a mid blue (contrast 3.7:1
# against the black walls, the WCAG minimum for graphics being 3:1), so a wall
# never reads as a cell next to one.
CLEARANCE_CMAP = ListedColormap(colormaps["viridis"](np.linspace(0.35, 1.0, 256)),
                                name="clearance")  # fmt: skip


def agg_figure(figsize: tuple[float, float], dpi: float) -> tuple[Figure, FigureCanvasAgg]:
    """A figure on its own Agg canvas, and that canvas.

    No pyplot: the caller's matplotlib backend is left as it was, no figure is
    registered globally (so nothing needs closing), and the canvas renders to
    pixels whatever backend the caller chose. ``figsize`` in inches.
    """
    fig = Figure(figsize=figsize, dpi=dpi)
    return fig, FigureCanvasAgg(fig)


def save(fig: Figure, out: Path, *, tight: bool = False) -> Path:
    """Write ``fig`` to ``out``; a file that cannot be written is a :class:`ClearnavError`."""
    try:
        if tight:
            fig.savefig(out, bbox_inches="tight")
        else:
            fig.savefig(out)
    except OSError as exc:
        raise ClearnavError(f"cannot write figure {str(out)!r}: {exc.strerror}") from None
    return out


def map_extent(grid: OccupancyGrid) -> tuple[float, float, float, float]:
    """``(x0, x1, y0, y1)``: the map's outer edges in the world, metres (imshow's extent)."""
    res = grid.resolution_m
    return (grid.origin_x_m, grid.origin_x_m + grid.width * res,
            grid.origin_y_m, grid.origin_y_m + grid.height * res)  # fmt: skip


def draw_clearance(
    ax: Axes, grid: OccupancyGrid, clearance: ClearanceMap, *, alpha: float = 1.0
) -> AxesImage:
    """The clearance heat map of the free cells, metres, in :data:`CLEARANCE_CMAP`."""
    heat = np.where(np.isfinite(clearance.distance_cells),
                    clearance.distance_cells * grid.resolution_m, np.nan)  # fmt: skip
    heat = np.ma.masked_where(grid.occupied | grid.unknown_mask, heat)
    finite = heat.compressed()
    finite = finite[np.isfinite(finite)]
    vmax = float(finite.max()) if finite.size else 1.0
    return ax.imshow(heat, origin="lower", extent=map_extent(grid), cmap=CLEARANCE_CMAP,
                     vmin=0.0, vmax=max(vmax, 1e-9), alpha=alpha)  # fmt: skip


def draw_obstacles(ax: Axes, grid: OccupancyGrid) -> None:
    """Unknown cells grey and occupied cells black over whatever the axes show."""
    layers = np.zeros(grid.shape, dtype=np.int8)
    layers[grid.unknown_mask] = 1
    layers[grid.occupied] = 2
    ax.imshow(
        np.ma.masked_where(layers == 0, layers),
        origin="lower",
        extent=map_extent(grid),
        cmap=ListedColormap([UNKNOWN_COLOUR, OCCUPIED_COLOUR]),
        vmin=1,
        vmax=2,
        interpolation="nearest",
    )


KEEPOUT_COLOUR = "#d00000"
SPEED_COLOUR = "#f0a000"


def _polygon_path(polygon: Polygon) -> MplPath:
    """The polygon as one compound path: the outline anticlockwise, holes clockwise."""
    verts: list[np.ndarray] = []
    codes: list[int] = []
    move, line, close = int(MplPath.MOVETO), int(MplPath.LINETO), int(MplPath.CLOSEPOLY)
    for k, ring in enumerate(polygon.rings):
        x, y = ring[:, 0], ring[:, 1]
        area = 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
        if (area < 0) == (k == 0):  # the outline must turn left, holes right
            ring = ring[::-1]
        verts.append(np.vstack([ring, ring[:1]]))
        codes += [move] + [line] * (len(ring) - 1) + [close]
    return MplPath(np.vstack(verts), codes)


def _cap_label(max_m_s: float | None, percent: float | None) -> str:
    parts = [] if max_m_s is None else [f"{max_m_s:g} m/s"]
    parts += [] if percent is None else [f"{percent:g} %"]
    return "≤ " + " / ".join(parts)


def _mask_centres(
    shape: tuple[int, int], res: float, ox: float, oy: float
) -> tuple[np.ndarray, np.ndarray]:
    """The x of a mask's cell centres by column and their y by row, metres."""
    return ox + (np.arange(shape[1]) + 0.5) * res, oy + (np.arange(shape[0]) + 0.5) * res


def draw_zones(
    ax: Axes, zones: Zones | None, *, max_speed_m_s: float | None = None
) -> list[Artist]:
    """Keep-out zones outlined and hatched, speed zones tinted with their cap written in.

    Parameters
    ----------
    ax : Axes
        Axes in map-frame metres.
    zones : Zones or None
        The zones (None or empty: nothing is drawn).
    max_speed_m_s : float, optional
        The robot's top speed, to label percent caps of masks in m/s.

    Returns
    -------
    list of Artist
        Legend entries for what was drawn.
    """
    if zones is None or zones.is_empty:
        return []
    key: list[Artist] = []
    for z in zones.speed:
        ax.add_patch(PathPatch(_polygon_path(z.polygon), facecolor=SPEED_COLOUR, alpha=0.28,
                               edgecolor="none", zorder=2))  # fmt: skip
        ax.add_patch(PathPatch(_polygon_path(z.polygon), facecolor="none", edgecolor=SPEED_COLOUR,
                               linewidth=1.4, linestyle="--", zorder=2))  # fmt: skip
        x0, y0, x1, y1 = z.polygon.bounds
        text = (f"{z.name}: " if z.name else "") + _cap_label(z.max_speed_m_s, z.speed_percent)
        ax.text(0.5 * (x0 + x1), 0.5 * (y0 + y1), text, ha="center", va="center", fontsize=8,
                color="#202020", zorder=8, path_effects=_LABEL_STROKE)  # fmt: skip
    for k in zones.keepout:
        ax.add_patch(PathPatch(_polygon_path(k.polygon), facecolor="none", hatch="///",
                               edgecolor=KEEPOUT_COLOUR, linewidth=1.8, zorder=2.5))  # fmt: skip
        if k.name:
            x0, y0, x1, y1 = k.polygon.bounds
            # Above the zone: its middle may be a hole, and the hatching hides text.
            ax.text(0.5 * (x0 + x1), y1, k.name, ha="center", va="bottom",
                    fontsize=8, color=KEEPOUT_COLOUR, zorder=8, path_effects=_LABEL_STROKE)  # fmt: skip
    for m in zones.masks:
        xs, ys = _mask_centres(m.shape, m.resolution_m, m.origin_x_m, m.origin_y_m)
        extent = (m.origin_x_m, m.origin_x_m + m.shape[1] * m.resolution_m,
                  m.origin_y_m, m.origin_y_m + m.shape[0] * m.resolution_m)  # fmt: skip
        if m.has_speed_caps:
            try:
                caps = m.caps_m_s(max_speed_m_s)
            except ClearnavError:  # a percent cap and no top speed: tint it, label none
                caps = np.where(np.isfinite(m.caps_m_s(1.0)), np.nan, np.inf)
            tint = np.ma.masked_where(~np.isfinite(caps) | m.keepout, np.ones(m.shape))
            ax.imshow(tint, origin="lower", extent=extent, cmap=ListedColormap([SPEED_COLOUR]),
                      alpha=0.28, interpolation="nearest", zorder=2)  # fmt: skip
            finite = caps[np.isfinite(caps)]
            if finite.size:
                yy, xx = np.nonzero(np.isfinite(caps))
                ax.text(float(xs[xx].mean()), float(ys[yy].mean()),
                        (f"{m.name}: " if m.name else "") + f"≤ {float(finite.min()):.3g} m/s",
                        ha="center", va="center", fontsize=8, zorder=8,
                        path_effects=_LABEL_STROKE)  # fmt: skip
        if m.has_keepout:
            ax.contourf(xs, ys, m.keepout.astype(float), levels=[0.5, 1.5], colors="none",
                        hatches=["xx"], zorder=2.5)  # fmt: skip
            ax.contour(xs, ys, m.keepout.astype(float), levels=[0.5], colors=KEEPOUT_COLOUR,
                       linewidths=1.4, zorder=2.5)  # fmt: skip
    if zones.keepout or any(m.has_keepout for m in zones.masks):
        key.append(Patch(facecolor="none", edgecolor=KEEPOUT_COLOUR, hatch="///",
                         label="keep-out zone"))  # fmt: skip
    if zones.speed or any(m.has_speed_caps for m in zones.masks):
        key.append(Patch(facecolor=SPEED_COLOUR, alpha=0.4, edgecolor=SPEED_COLOUR,
                         linestyle="--", label="speed zone (cap)"))  # fmt: skip
    return key


def map_key(grid: OccupancyGrid) -> list[Artist]:
    """Legend entries for the cell colours drawn by :func:`draw_obstacles`."""
    key: list[Artist] = [Patch(facecolor=OCCUPIED_COLOUR, label="occupied")]
    if grid.unknown_mask.any():
        key.append(Patch(facecolor=UNKNOWN_COLOUR, label="unknown"))
    return key


def mark_ends(
    ax: Axes, start_m: tuple[float, float] | None, goal_m: tuple[float, float] | None,
    *, radius_m: float = 0.0, markersize: float = 12.0,
) -> list[Artist]:  # fmt: skip
    """Start (circle) and goal (star) markers; with ``radius_m`` > 0, the robot's disc at each.

    Returns the legend entry of the disc (none for a point robot), which is not an
    artist of the axes.
    """
    for point, marker, name, colour in ((start_m, "o", "start", START_COLOUR),
                                        (goal_m, "*", "goal", GOAL_COLOUR)):  # fmt: skip
        if point is None:
            continue
        ax.plot(*point, marker=marker, markersize=markersize, color=colour,
                markeredgecolor="white", linestyle="none", label=name, zorder=10)  # fmt: skip
        if radius_m > 0.0:
            # Over the marker: at true scale the disc may be no bigger than the marker.
            ax.add_patch(Circle(point, radius_m, facecolor="none", edgecolor="white",
                                linewidth=1.3, zorder=11, path_effects=_DISC_STROKE))  # fmt: skip
    if radius_m <= 0.0 or (start_m is None and goal_m is None):
        return []
    return [Patch(facecolor="none", edgecolor="white", linewidth=1.3,
                  path_effects=_DISC_STROKE, label=f"robot, r = {radius_m:g} m")]  # fmt: skip


def mark_passages(
    ax: Axes, passages: Sequence[Passage], *, span_m: float, numbers: Sequence[int] | None = None
) -> None:
    """Circle each passage's narrowest point and label it ``N: width m``.

    Blue where the robot fits, vermillion where it does not; ``N`` is ``numbers[k]``
    (default ``k + 1``). The first :data:`MAX_PASSAGE_LABELS` are labelled, the rest
    only circled. ``span_m``, the view's larger side in metres, picks the font size.
    """
    for k, p in enumerate(passages):
        colour = FITS_COLOUR if p.fits else NO_FIT_COLOUR
        ax.plot(*p.world_m, marker="o", markersize=7, markerfacecolor="none",
                markeredgecolor=colour, markeredgewidth=1.6, zorder=12)  # fmt: skip
        if k < MAX_PASSAGE_LABELS:
            n = k + 1 if numbers is None else numbers[k]
            ax.annotate(f"{n}: {p.width_m:.2f} m", p.world_m, xytext=(5, 4),
                        textcoords="offset points", fontsize=7 if span_m > 20 else 8,
                        color=colour, path_effects=_LABEL_STROKE, zorder=13)  # fmt: skip


def orient(ax: Axes, grid: OccupancyGrid) -> None:
    """Label the axes in metres and, for ``grid.row0_at_top`` maps, put row 0 at the top.

    Call after the limits are set. Only the drawing flips: the data stay world metres.
    """
    ax.set_xlabel("x (m)")
    if grid.row0_at_top:
        lo, hi = sorted(ax.get_ylim())
        ax.set_ylim(hi, lo)
        ax.set_ylabel("y (m), downward: row 0 (the file's first line) on top")
    else:
        ax.set_ylabel("y (m)")


def legend_below(
    ax: Axes, extra: Sequence[Artist] = (), *, ncol: int = 3, fontsize: float = 8
) -> Legend:
    """The axes' legend (its labelled artists, then ``extra``) under the x label.

    Below the map, it can cover neither the goal nor any other part of the map.
    """
    handles, _ = ax.get_legend_handles_labels()
    handles = [*handles, *extra]
    # The pad (in font sizes) clears the tick labels and the x label, ~34 pt whatever
    # the axes' height.
    return ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0),
                     borderaxespad=_BELOW_X_LABEL_PT / fontsize, ncol=min(ncol, len(handles)),
                     fontsize=fontsize, frameon=False)  # fmt: skip


def known_view(grid: OccupancyGrid, margin_m: float = 0.5) -> tuple[float, float, float, float]:
    """World bounds of the known part of the map (plus a margin), metres.

    SLAM maps are mostly unknown; the view is cropped to the cells that are known
    (free or occupied), and stays square-ish so nothing is stretched.
    """
    known = ~grid.unknown_mask
    ys, xs = np.nonzero(known)
    res = grid.resolution_m
    if xs.size == 0:
        return map_extent(grid)
    x0 = grid.origin_x_m + xs.min() * res - margin_m
    x1 = grid.origin_x_m + (xs.max() + 1) * res + margin_m
    y0 = grid.origin_y_m + ys.min() * res - margin_m
    y1 = grid.origin_y_m + (ys.max() + 1) * res + margin_m
    return x0, x1, y0, y1


def plot_plan(
    world: NavigationMap,
    paths: Mapping[str, PlanResult],
    out_path: str | os.PathLike[str],
    *,
    title: str = "",
    start_cell: tuple[int, int] | None = None,
    goal_cell: tuple[int, int] | None = None,
    smoothed: Mapping[str, ArrayLike] | None = None,
    passages: Sequence[Passage] = (),
    moved_from: Sequence[tuple[int, int]] = (),
    dpi: int = 150,
) -> Path:
    """Write a PNG of the map, its clearance heat map (m) and the labelled paths.

    Obstacles are black, unknown cells grey (both named in the key), free cells
    coloured by clearance in metres; axes are metres in the map frame, y up (cell
    row 0 at the bottom) unless the grid is drawn row 0 at the top
    (``OccupancyGrid.row0_at_top``, MovingAI maps). The robot's disc
    (``world.robot_radius_m``, when > 0) is drawn at the start and the goal, and
    the key sits below the map.

    Parameters
    ----------
    world : NavigationMap
        The navigation map the paths were planned on; its centre clearance map is
        drawn.
    paths : mapping of str to PlanResult
        Label → result, drawn in :data:`PATH_COLOURS` order, solid and dashed in
        turn, each labelled with its length in metres (or "no path").
    out_path : path-like
        The file to write, in a folder that must exist; an existing file is
        replaced. matplotlib picks the format from the suffix (PNG when there is
        none, or with ``.png``).
    title : str, default ""
        The figure's title; empty for the grid's name (or "plan").
    start_cell, goal_cell : (int, int), optional
        Cells ``(x, y)`` to mark (with the robot's disc); None leaves them
        unmarked.
    smoothed : mapping of str to (N, 2) float array, optional
        Label → a smoothed polyline in metres, drawn over the grid paths in the
        next colours, solid, labelled with its length.
    passages : sequence of Passage, default ()
        Narrow passages to mark (the ones a path goes through,
        :func:`clearnav.grid.passages.plan_bottlenecks`): each narrowest point
        circled and labelled ``N: width m`` as in the bottleneck figure.
    moved_from : sequence of (int, int), default ()
        Cells an endpoint was asked for before it escaped the floor
        (:func:`clearnav.planning.escape_cell`): each drawn hollow and joined by a
        dotted line to the nearer of ``start_cell`` and ``goal_cell``.
    dpi : int, default 150
        Resolution, dots per inch; the figure is 8 inches wide.

    Returns
    -------
    pathlib.Path
        ``out_path``, the file written.

    Raises
    ------
    ParameterError
        The output folder does not exist, or the clearance map's shape differs from
        the grid's.
    ClearnavError
        The file cannot be written (the operating system's reason in the message).
    """
    grid, clearance = world.grid, world.clearance
    out = Path(out_path)
    if not out.parent.is_dir():
        raise ParameterError(f"plot folder {str(out.parent)!r} does not exist")
    if clearance.distance_cells.shape != grid.shape:
        raise ParameterError(
            f"clearance shape {clearance.distance_cells.shape} differs from the grid's {grid.shape}"
        )
    extent = map_extent(grid)
    aspect = grid.height / grid.width
    fig, _ = agg_figure((8.0, max(3.0, min(12.0, 7.0 * aspect))), dpi)
    ax = fig.subplots()
    image = draw_clearance(ax, grid, clearance)
    fig.colorbar(image, ax=ax, label="clearance to nearest obstacle (m)", shrink=0.85)
    draw_obstacles(ax, grid)
    zone_key = draw_zones(ax, world.zones) if isinstance(world, NavigationMap) else []
    for k, (label, result) in enumerate(paths.items()):
        if not result.found:
            ax.plot([], [], color=PATH_COLOURS[k % len(PATH_COLOURS)], label=f"{label}: no path")
            continue
        pts = result.path_world_m
        ax.plot(
            pts[:, 0],
            pts[:, 1],
            color=PATH_COLOURS[k % len(PATH_COLOURS)],
            linewidth=2.2,
            linestyle="-" if k % 2 == 0 else "--",
            label=f"{label}: {result.length_m:.2f} m",
            zorder=3 + k,
            # A dark outline keeps light colours visible on the heat map and legend.
            path_effects=[patheffects.withStroke(linewidth=4.0, foreground="#202020")],
        )
    lines = {label: np.asarray(pts, dtype=np.float64).reshape(-1, 2)
             for label, pts in (smoothed or {}).items()}  # fmt: skip
    for j, (label, pts) in enumerate(lines.items(), start=len(paths)):
        length = float(np.hypot(*np.diff(pts, axis=0).T).sum()) if len(pts) > 1 else 0.0
        # Thinner than the grid paths, so the one it smooths shows beside and under it.
        ax.plot(pts[:, 0], pts[:, 1], color=PATH_COLOURS[j % len(PATH_COLOURS)], linewidth=1.4,
                label=f"{label}: {length:.2f} m", zorder=3 + j,
                path_effects=[patheffects.withStroke(linewidth=2.8, foreground="#202020")])  # fmt: skip
    robot = mark_ends(
        ax,
        None if start_cell is None else grid.cell_to_world(*start_cell),
        None if goal_cell is None else grid.cell_to_world(*goal_cell),
        radius_m=world.robot_radius_m,
    )
    ends = [grid.cell_to_world(*c) for c in (start_cell, goal_cell) if c is not None]
    for cell in moved_from:
        was = grid.cell_to_world(*cell)
        if ends:
            to = min(ends, key=lambda e: (e[0] - was[0]) ** 2 + (e[1] - was[1]) ** 2)
            ax.plot([was[0], to[0]], [was[1], to[1]], color="white", linestyle=":",
                    linewidth=1.5, zorder=9)  # fmt: skip
        ax.plot(*was, marker="o", markersize=8, markerfacecolor="none", markeredgecolor="white",
                markeredgewidth=1.5, linestyle="none", zorder=9)  # fmt: skip
    if moved_from:
        ax.plot([], [], marker="o", markerfacecolor="none", markeredgecolor="#202020",
                linestyle=":", color="#202020", label="asked for, moved out of the floor")  # fmt: skip
    # SLAM maps are mostly unknown: show the known part (and every path).
    x0, x1, y0, y1 = known_view(grid)
    if passages:
        mark_passages(ax, passages, span_m=max(x1 - x0, y1 - y0))
        ax.plot([], [], marker="o", markerfacecolor="none", markeredgecolor=FITS_COLOUR,
                linestyle="none", label="narrow passage on the path: N: width")  # fmt: skip
    drawn = [r.path_world_m for r in paths.values() if r.found] + list(lines.values())
    for pts in drawn:
        if len(pts):
            x0, x1 = min(x0, float(pts[:, 0].min())), max(x1, float(pts[:, 0].max()))
            y0, y1 = min(y0, float(pts[:, 1].min())), max(y1, float(pts[:, 1].max()))
    ax.set_xlim(max(x0, extent[0]), min(x1, extent[1]))
    ax.set_ylim(max(y0, extent[2]), min(y1, extent[3]))
    orient(ax, grid)
    ax.set_title(title or grid.name or "plan")
    legend_below(ax, [*robot, *map_key(grid), *zone_key])
    fig.tight_layout()
    return save(fig, out, tight=True)
