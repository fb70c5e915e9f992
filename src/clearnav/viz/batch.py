"""The summary figure of ``clearnav batch``: per map and configuration, solved %, clearance, time."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from clearnav.viz import figures as _figures

if TYPE_CHECKING:
    from clearnav.batch.run import BatchReport

__all__ = ["plot_batch"]

_COLOURS = ("#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9", "#000000")


def plot_batch(report: BatchReport, out_dir: str | os.PathLike[str], *, dpi: int = 150) -> Path:
    """Write ``batch_summary.png`` into ``out_dir``: three grouped-bar panels, maps on the x axis.

    Solved queries (%), mean clearance of the found paths with their mean
    minimum clearance as a darker inner bar (m), and the median search time (ms,
    log scale), one bar per configuration. Returns the file written.
    """
    maps = list(dict.fromkeys(s.map for s in report.summary))
    configs = list(dict.fromkeys(s.config_id for s in report.summary))
    by = {(s.map, s.config_id): s for s in report.summary}
    width = 0.8 / max(1, len(configs))
    x = np.arange(len(maps))
    fig, _canvas = _figures.agg_figure((max(6.0, 1.1 * len(maps) + 3), 8.0), dpi)
    axes = fig.subplots(3, 1, sharex=True)
    for k, c in enumerate(configs):
        colour = _COLOURS[k % len(_COLOURS)]
        pos = x - 0.4 + width * (k + 0.5)

        def values(attr: str, c: str = c) -> list[float]:
            return [getattr(by[(m, c)], attr) if (m, c) in by else math.nan for m in maps]

        axes[0].bar(pos, values("solved_pct"), width, color=colour, label=c)
        axes[1].bar(pos, values("mean_clearance_m"), width, color=colour, alpha=0.45)
        axes[1].bar(pos, values("mean_min_clearance_m"), width * 0.5, color=colour)
        axes[2].bar(pos, values("median_time_ms"), width, color=colour)
    axes[0].set_ylabel("solved (%)")
    axes[0].set_ylim(0, 105)
    axes[1].set_ylabel("clearance (m)\nmean (light), min (dark)")
    axes[2].set_ylabel("median time (ms)")
    axes[2].set_yscale("log")
    axes[2].set_xticks(x, maps, rotation=30, ha="right")
    axes[0].legend(title="configuration", fontsize="small", ncols=min(4, len(configs)))
    axes[0].set_title(f"clearnav batch: {report.rows} rows, {report.tasks} tasks, "
                      f"{report.workers} workers")  # fmt: skip
    for ax in axes:
        ax.grid(axis="y", alpha=0.3)
    return _figures.save(fig, Path(out_dir) / "batch_summary.png", tight=True)
