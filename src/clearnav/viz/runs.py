"""Executed trajectories of several controllers over one map."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from clearnav.errors import ParameterError
from clearnav.grid.navmap import NavigationMap
from clearnav.sim.trace import SimTrace
from clearnav.viz import figures as _figures
from clearnav.viz.animation import _map_axes

__all__ = ["plot_runs"]


def plot_runs(
    world: NavigationMap,
    panels: Mapping[str, Mapping[str, SimTrace]],
    out_path: str | os.PathLike[str],
    *,
    title: str = "",
) -> Path:
    """One panel per planner (``panels[planner][controller] = trace``): plan and trails.

    The plan is the dashed white line, each controller's trail a colour, contacts
    red dots. Metres in the map frame, y up.
    """
    grid, clearance = world.grid, world.clearance
    out = Path(out_path)
    if not out.parent.is_dir():
        raise ParameterError(f"plot folder {str(out.parent)!r} does not exist")
    if not panels:
        raise ParameterError("nothing to plot: no runs")
    n = len(panels)
    aspect = grid.height / grid.width
    fig, _ = _figures.agg_figure((5.6 * n, max(3.0, 5.0 * aspect) + 0.8), 120)
    axes = fig.subplots(1, n, squeeze=False)
    for ax, (planner, runs) in zip(axes[0], panels.items(), strict=True):
        _map_axes(ax, grid, clearance)
        plan = next(iter(runs.values())).path_world_m if runs else np.empty((0, 2))
        ax.plot(plan[:, 0], plan[:, 1], color="white", linestyle="--", linewidth=1.4,
                label="plan")  # fmt: skip
        for k, (name, trace) in enumerate(runs.items()):
            colour = _figures.PATH_COLOURS[1 + k % (len(_figures.PATH_COLOURS) - 1)]
            ax.plot(trace.x_m, trace.y_m, color=colour, linewidth=1.6, label=name)
            hit = np.flatnonzero(trace.contact)
            if hit.size:
                ax.plot(trace.x_m[hit], trace.y_m[hit], "o", color="#cc0000", markersize=3)
        ax.plot([], [], "o", color="#cc0000", markersize=3, label="contact")
        ax.set_title(planner, fontsize=10)
        ax.legend(loc="lower right", fontsize=7, framealpha=0.8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, bbox_inches="tight")
    return out
