"""The bottleneck figure: the map, its medial axis, and each narrow passage numbered and labelled."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from clearnav.errors import ParameterError
from clearnav.grid.medial import medial_axis
from clearnav.grid.navmap import NavigationMap
from clearnav.grid.passages import Passage
from clearnav.viz import figures as _figures

try:
    from matplotlib.artist import Artist
    from matplotlib.colors import ListedColormap
    from matplotlib.lines import Line2D
except ImportError as exc:  # pragma: no cover - exercised only without the extra
    raise ImportError(
        "clearnav.viz needs matplotlib: install the extra with pip install 'clearnav[viz]'"
    ) from exc

__all__ = ["FITS_COLOUR", "NO_FIT_COLOUR", "plot_bottlenecks"]

FITS_COLOUR = _figures.FITS_COLOUR
NO_FIT_COLOUR = _figures.NO_FIT_COLOUR
_FREE_COLOUR = "#f4f4f4"
_AXIS_COLOUR = "#a0a0a0"
_PATH_COLOUR = "#009e73"
MAX_LABELS = _figures.MAX_PASSAGE_LABELS


def plot_bottlenecks(
    nav: NavigationMap,
    passages: Sequence[Passage],
    out_path: str | os.PathLike[str],
    *,
    title: str = "",
    path_world_m: ArrayLike | None = None,
    dpi: int = 150,
) -> Path:
    """Write a PNG of the map, its medial axis and its passages, numbered as listed.

    Free cells light grey, occupied black, unknown mid grey; the medial axis in a
    faint grey; each passage's narrow stretch drawn over it, blue where the robot
    fits and vermillion where it does not, and its narrowest point circled with
    ``N: width m`` beside it (``N`` = 1 + its index in ``passages``; the first
    :data:`MAX_LABELS` are labelled, the rest only marked). Axes are metres in the
    map frame; the view is the known part of the map.

    Parameters
    ----------
    nav : NavigationMap
        The map the passages were found on.
    passages : sequence of Passage
        The passages, in the order of the table they go with
        (:func:`clearnav.grid.passages.bottlenecks`).
    out_path : path-like
        The file to write, in a folder that must exist; replaced if it exists.
    title : str, default ""
        The figure's title; empty for the grid's name and the passage count.
    path_world_m : (N, 2) float array, optional
        A path to draw over the map, metres (``PlanResult.path_world_m``).
    dpi : int, default 150
        Resolution, dots per inch; the figure is 9 inches wide.

    Returns
    -------
    pathlib.Path
        ``out_path``, the file written.

    Raises
    ------
    ParameterError
        The output folder does not exist, or ``path_world_m`` is not (N, 2).
    ClearnavError
        The file cannot be written (the operating system's reason in the message).
    """
    grid = nav.grid
    out = Path(out_path)
    if not out.parent.is_dir():
        raise ParameterError(f"plot folder {str(out.parent)!r} does not exist")
    path = None if path_world_m is None else np.asarray(path_world_m, dtype=np.float64)
    if path is not None and (path.ndim != 2 or path.shape[1] != 2):
        raise ParameterError(f"path_world_m must be an (N, 2) array, got shape {path.shape}")
    extent = _figures.map_extent(grid)
    fig, _ = _figures.agg_figure((9.0, max(3.5, min(12.0, 8.0 * grid.height / grid.width))), dpi)
    ax = fig.subplots()
    ax.imshow(np.zeros(grid.shape), origin="lower", extent=extent,
              cmap=ListedColormap([_FREE_COLOUR]), vmin=0, vmax=1)  # fmt: skip
    _figures.draw_obstacles(ax, grid)
    axis = medial_axis(nav)
    ax.imshow(np.ma.masked_where(~axis.mask, axis.mask), origin="lower", extent=extent,
              cmap=ListedColormap([_AXIS_COLOUR]), vmin=0, vmax=1, alpha=0.6,
              interpolation="nearest")  # fmt: skip
    stretch = np.zeros(grid.shape, dtype=np.int8)
    for p in passages:
        stretch[p.cells[:, 1], p.cells[:, 0]] = 2 if p.fits else 1
    ax.imshow(np.ma.masked_where(stretch == 0, stretch), origin="lower", extent=extent,
              cmap=ListedColormap([NO_FIT_COLOUR, FITS_COLOUR]), vmin=1, vmax=2,
              interpolation="nearest")  # fmt: skip
    if path is not None and len(path):
        ax.plot(path[:, 0], path[:, 1], color=_PATH_COLOUR, linewidth=1.8, label="path",
                zorder=4)  # fmt: skip
    x0, x1, y0, y1 = _figures.known_view(grid)
    _figures.mark_passages(ax, passages, span_m=max(x1 - x0, y1 - y0))
    ax.set_xlim(max(x0, extent[0]), min(x1, extent[1]))
    ax.set_ylim(max(y0, extent[2]), min(y1, extent[3]))
    _figures.orient(ax, grid)
    labelled = "" if len(passages) <= MAX_LABELS else f", the {MAX_LABELS} narrowest labelled"
    noun = "passage" if len(passages) == 1 else "passages"
    ax.set_title(title or f"{grid.name or 'map'}: {len(passages)} {noun}{labelled}")
    key: list[Artist] = [
        Line2D([], [], color=_AXIS_COLOUR, linewidth=2, label="medial axis"),
        Line2D([], [], color=FITS_COLOUR, linewidth=3, label="passage, robot fits"),
        Line2D([], [], color=NO_FIT_COLOUR, linewidth=3, label="passage, robot does not fit"),
        *_figures.map_key(grid),
    ]
    _figures.legend_below(ax, key, ncol=3)
    fig.tight_layout()
    return _figures.save(fig, out, tight=True)
