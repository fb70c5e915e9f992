"""Trade-off figure: path length against minimum and mean clearance as λ sweeps."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

from clearnav.bench.tables import SweepPoint
from clearnav.errors import ParameterError
from clearnav.viz import figures as _figures

__all__ = ["plot_tradeoff"]

_STYLE = {
    "path": ("#0072b2", "o", "penalty in the path cost"),
    "priority": ("#d55e00", "s", "penalty in f only (paper)"),
}


def plot_tradeoff(
    points: Sequence[SweepPoint], out_path: str | os.PathLike[str], *, title: str = ""
) -> Path:
    """Two panels (min and mean clearance, m) against path length (m), one curve per mode.

    Each marker is one λ, labelled at the ends of the curve. The output folder must exist.
    """
    out = Path(out_path)
    if not out.parent.is_dir():
        raise ParameterError(f"plot folder {str(out.parent)!r} does not exist")
    fig, _ = _figures.agg_figure((10.0, 4.2), 130)
    axes = fig.subplots(1, 2, sharex=True)
    for ax, attr, ylabel in (
        (axes[0], "min_clearance_m", "minimum clearance on the path (m)"),
        (axes[1], "mean_clearance_m", "mean clearance on the path (m)"),
    ):
        for mode, (colour, marker, label) in _STYLE.items():
            pts = [p for p in points if p.penalty == mode and p.found]
            if not pts:
                continue
            xs = [p.length_m for p in pts]
            ys = [getattr(p, attr) for p in pts]
            ax.plot(xs, ys, color=colour, marker=marker, markersize=4, linewidth=1.2, label=label)
            # One label per distinct point: "λ=a…b" when several λ give the same path.
            groups: list[tuple[float, float, float, float]] = []
            for p, x, y in zip(pts, xs, ys, strict=True):
                if groups and abs(groups[-1][2] - x) < 1e-9 and abs(groups[-1][3] - y) < 1e-9:
                    groups[-1] = (groups[-1][0], p.weight, x, y)
                else:
                    groups.append((p.weight, p.weight, x, y))
            for k, (lo, hi, x, y) in enumerate(groups):
                if 0 < k < len(groups) - 1 and not lo <= 8.0 <= hi:
                    continue  # label the ends and the paper's λ = 8
                text = f"λ={lo:g}" if lo == hi else f"λ={lo:g}…{hi:g}"
                ax.annotate(
                    text,
                    (x, y),
                    textcoords="offset points",
                    xytext=(5, -10 if mode == "priority" else 5),
                    fontsize=7,
                    color=colour,
                )
        ax.set_xlabel("path length (m)")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8, loc="best")
    fig.suptitle(title or "length vs clearance as λ sweeps")
    fig.tight_layout()
    fig.savefig(out)
    return out
