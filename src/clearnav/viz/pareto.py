"""Pareto fronts of ``bench pareto``: extra length against mean and minimum clearance."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Literal

from matplotlib.lines import Line2D

from clearnav.bench.pareto import FAMILIES, ParetoReport, VariantSummary
from clearnav.errors import ParameterError
from clearnav.viz import figures as _figures

__all__ = ["plot_pareto"]

# Okabe-Ito colours per cost model; line style and marker per smoothing.
_COLOURS = {"astar": "#000000", "path": "#0072b2", "priority": "#d55e00",
            "inflation": "#009e73", "band": "#cc79a7", "centre": "#e69f00",
            "voronoi": "#56b4e9"}  # fmt: skip
_SMOOTH: dict[str, tuple[Literal["-", ":", "--"], str]] = {
    "none": ("-", "o"), "shortcut": (":", "^"), "elastic": ("--", "s"),
}  # fmt: skip


def plot_pareto(report: ParetoReport, out_path: str | os.PathLike[str], *, dpi: int = 150) -> Path:
    """Write the map's two front panels: extra length (%) against mean and minimum clearance (m).

    Each method (cost model × smoothing) draws its front as a line (its other
    variants as faint dots); Nav2's shipped defaults are starred; the length
    budgets of the verdict are dashed verticals.

    Parameters
    ----------
    report : ParetoReport
        One map's benchmark.
    out_path : path-like
        The PNG to write, in a folder that must exist.
    dpi : int, default 150
        Resolution, dots per inch.

    Returns
    -------
    pathlib.Path
        ``out_path``.

    Raises
    ------
    ParameterError
        The output folder does not exist.
    ClearnavError
        The file cannot be written.
    """
    out = Path(out_path)
    if not out.parent.is_dir():
        raise ParameterError(f"plot folder {str(out.parent)!r} does not exist")
    fig, _ = _figures.agg_figure((12.0, 5.6), dpi)
    axes = fig.subplots(1, 2, sharex=True)
    panels = (("mean_clearance_m", "front_mean", "mean clearance along the path (m)"),
              ("min_clearance_m", "front_min", "minimum clearance of a path, mean over pairs (m)"))  # fmt: skip
    budgets = sorted({v.budget_pct for v in report.verdicts})
    for ax, (key, front_key, label) in zip(axes, panels, strict=True):
        methods: dict[tuple[str, str], list[VariantSummary]] = {}
        for r in report.summary:
            methods.setdefault((r.family, r.smooth), []).append(r)
        for (family, smooth), rows in methods.items():
            colour = _COLOURS[family]
            style, marker = _SMOOTH[smooth]
            rest = [r for r in rows if not getattr(r, front_key)]
            ax.plot([r.extra_length_pct for r in rest], [getattr(r, key) for r in rest],
                    linestyle="none", marker=marker, markersize=3, color=colour, alpha=0.2)  # fmt: skip
            front = sorted((r for r in rows if getattr(r, front_key)),
                           key=lambda r: r.extra_length_pct)  # fmt: skip
            ax.plot([r.extra_length_pct for r in front], [getattr(r, key) for r in front],
                    linestyle=style, marker=marker, markersize=4, color=colour, linewidth=1.4)  # fmt: skip
            for r in rows:
                if r.shipped and smooth == "none":
                    ax.plot(r.extra_length_pct, getattr(r, key), marker="*", markersize=13,
                            color=colour, markeredgecolor="black", linestyle="none", zorder=5)  # fmt: skip
                    ax.annotate(r.shipped.split(" (")[0], (r.extra_length_pct, getattr(r, key)),
                                textcoords="offset points", xytext=(6, -10), fontsize=7)  # fmt: skip
        for b in budgets:
            ax.axvline(b, color="#888888", linestyle=(0, (4, 4)), linewidth=0.8)
            ax.annotate(f"+{b:g} %", (b, 1.0), xycoords=("data", "axes fraction"),
                        textcoords="offset points", xytext=(2, -10), fontsize=7, color="#555555")  # fmt: skip
        ax.set_xlabel("extra length over A*'s grid path, mean over pairs (%)")
        ax.set_ylabel(label)
        ax.grid(True, linewidth=0.3, alpha=0.6)
    key_lines = [Line2D([], [], color=_COLOURS[f], linewidth=2, label=FAMILIES[f])
                 for f in FAMILIES if any(r.family == f for r in report.summary)]  # fmt: skip
    key_lines += [Line2D([], [], color="#444444", linestyle=s, marker=m, label=f"smoothing: {name}")
                  for name, (s, m) in _SMOOTH.items()
                  if any(r.smooth == name for r in report.summary)]  # fmt: skip
    key_lines.append(Line2D([], [], color="#444444", marker="*", markersize=11, linestyle="none",
                            markeredgecolor="black", label="Nav2 shipped defaults"))  # fmt: skip
    fig.legend(handles=key_lines, loc="lower center", ncol=4, fontsize=8, frameon=False)
    fig.suptitle(f"{report.map_name}: {len(report.pairs)} pairs, robot radius "
                 f"{report.robot_radius_m:g} m (floor {report.floor_m:g} m); fronts solid, "
                 f"other variants faint", fontsize=10)  # fmt: skip
    fig.tight_layout(rect=(0, 0.1, 1, 0.95))
    return _figures.save(fig, out)
