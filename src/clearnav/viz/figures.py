"""Map, clearance heat map and planned paths, drawn in metres in the map frame."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from clearnav.errors import ClearnavError, ParameterError
from clearnav.grid.navmap import NavigationMap
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.planning.result import PlanResult

try:
    from matplotlib import patheffects
    from matplotlib.axes import Axes
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.colors import ListedColormap
    from matplotlib.figure import Figure
except ImportError as exc:  # pragma: no cover - exercised only without the extra
    raise ImportError(
        "clearnav.viz needs matplotlib: install the extra with pip install 'clearnav[viz]'"
    ) from exc

__all__ = ["PATH_COLOURS", "agg_figure", "known_view", "plot_plan"]

# Colour-blind-safe (Okabe–Ito), readable on the viridis heat map.
PATH_COLOURS = ("#ffffff", "#e69f00", "#56b4e9", "#009e73", "#f0e442", "#d55e00", "#cc79a7")


def agg_figure(figsize: tuple[float, float], dpi: float) -> tuple[Figure, FigureCanvasAgg]:
    """A figure on its own Agg canvas, and that canvas.

    No pyplot: the caller's matplotlib backend is left as it was, no figure is
    registered globally (so nothing needs closing), and the canvas renders to
    pixels whatever backend the caller chose. ``figsize`` in inches.
    """
    fig = Figure(figsize=figsize, dpi=dpi)
    return fig, FigureCanvasAgg(fig)


def map_extent(grid: OccupancyGrid) -> tuple[float, float, float, float]:
    """``(x0, x1, y0, y1)``: the map's outer edges in the world, metres (imshow's extent)."""
    res = grid.resolution_m
    return (grid.origin_x_m, grid.origin_x_m + grid.width * res,
            grid.origin_y_m, grid.origin_y_m + grid.height * res)  # fmt: skip


def draw_obstacles(ax: Axes, grid: OccupancyGrid) -> None:
    """Unknown cells grey and occupied cells black over whatever the axes show."""
    layers = np.zeros(grid.shape, dtype=np.int8)
    layers[grid.unknown_mask] = 1
    layers[grid.occupied] = 2
    ax.imshow(
        np.ma.masked_where(layers == 0, layers),
        origin="lower",
        extent=map_extent(grid),
        cmap=ListedColormap(["#9e9e9e", "#000000"]),
        vmin=1,
        vmax=2,
        interpolation="nearest",
    )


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
    dpi: int = 150,
) -> Path:
    """Write a PNG of the map, its clearance heat map (m) and the labelled paths.

    Obstacles are black, unknown cells grey, free cells coloured by clearance in
    metres; axes are metres in the map frame with y up (cell row 0 at the bottom).
    Returns the path written. The output folder must exist. ``world`` is the
    navigation map the paths were planned on (its clearance map is drawn).
    """
    grid, clearance = world.grid, world.clearance
    out = Path(out_path)
    if not out.parent.is_dir():
        raise ParameterError(f"plot folder {str(out.parent)!r} does not exist")
    if clearance.distance_cells.shape != grid.shape:
        raise ParameterError(
            f"clearance shape {clearance.distance_cells.shape} differs from the grid's {grid.shape}"
        )
    res = grid.resolution_m
    extent = map_extent(grid)
    aspect = grid.height / grid.width
    fig, _ = agg_figure((8.0, max(3.0, min(12.0, 7.0 * aspect))), dpi)
    ax = fig.subplots()
    heat = np.where(np.isfinite(clearance.distance_cells), clearance.distance_cells * res, np.nan)
    heat = np.ma.masked_where(grid.occupied | grid.unknown_mask, heat)
    finite = heat.compressed()
    vmax = float(finite.max()) if finite.size and np.isfinite(finite).any() else 1.0
    image = ax.imshow(
        heat, origin="lower", extent=extent, cmap="viridis", vmin=0.0, vmax=max(vmax, 1e-9)
    )
    fig.colorbar(image, ax=ax, label="clearance to nearest obstacle (m)", shrink=0.85)
    draw_obstacles(ax, grid)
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
    for cell, marker, name in ((start_cell, "o", "start"), (goal_cell, "*", "goal")):
        if cell is not None:
            wx, wy = grid.cell_to_world(*cell)
            ax.plot(
                wx,
                wy,
                marker=marker,
                markersize=12,
                color="#d55e00" if name == "goal" else "#009e73",
                markeredgecolor="white",
                linestyle="none",
                label=name,
                zorder=10,
            )
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    # SLAM maps are mostly unknown: show the known part (and every path).
    x0, x1, y0, y1 = known_view(grid)
    for result in paths.values():
        if result.found:
            pts = result.path_world_m
            x0, x1 = min(x0, float(pts[:, 0].min())), max(x1, float(pts[:, 0].max()))
            y0, y1 = min(y0, float(pts[:, 1].min())), max(y1, float(pts[:, 1].max()))
    ax.set_xlim(max(x0, extent[0]), min(x1, extent[1]))
    ax.set_ylim(max(y0, extent[2]), min(y1, extent[3]))
    ax.set_title(title or grid.name or "plan")
    ax.legend(
        loc="upper center",
        bbox_to_anchor=(0.5, -0.12),
        ncol=min(3, len(paths) + 2),
        fontsize=8,
        frameon=False,
    )
    fig.tight_layout()
    try:
        fig.savefig(out, bbox_inches="tight")
    except OSError as exc:
        raise ClearnavError(f"cannot write plot {str(out)!r}: {exc.strerror}") from None
    return out
