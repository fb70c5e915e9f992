"""Figures (matplotlib). The only subpackage that imports matplotlib.

* :func:`plot_plan` — the map, its clearance heat map and planned paths
  (in :data:`PATH_COLOURS`);
* :func:`plot_tradeoff` — path length against clearance as λ sweeps
  (from :func:`clearnav.bench.lambda_sweep`);
* :func:`plot_run` and :func:`animate_run` — one simulated run, as a still and as a
  GIF or MP4;
* :func:`plot_runs` — several runs on one map, e.g. one per controller;
* :func:`plot_movingai_summary` — search time and expansion rate per MovingAI map;
* :func:`plot_pareto` — ``bench pareto``'s fronts of extra length against clearance.

Every figure is drawn on its own Agg canvas, without pyplot: importing or using
this package leaves matplotlib's global backend and pyplot's figures alone.
Importing the package is cheap: each name loads its module, and matplotlib,
on first use.

Install the ``viz`` extra: ``pip install 'clearnav[viz]'``.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from clearnav.viz.animation import animate_run, plot_run
    from clearnav.viz.figures import PATH_COLOURS, plot_plan
    from clearnav.viz.movingai_summary import plot_movingai_summary
    from clearnav.viz.pareto import plot_pareto
    from clearnav.viz.runs import plot_runs
    from clearnav.viz.tradeoff import plot_tradeoff

__all__ = [
    "PATH_COLOURS",
    "animate_run",
    "plot_movingai_summary",
    "plot_pareto",
    "plot_plan",
    "plot_run",
    "plot_runs",
    "plot_tradeoff",
]

# Where each public name lives; the module (and matplotlib) is imported on first access.
_HOMES = {
    "PATH_COLOURS": "clearnav.viz.figures",
    "animate_run": "clearnav.viz.animation",
    "plot_movingai_summary": "clearnav.viz.movingai_summary",
    "plot_pareto": "clearnav.viz.pareto",
    "plot_plan": "clearnav.viz.figures",
    "plot_run": "clearnav.viz.animation",
    "plot_runs": "clearnav.viz.runs",
    "plot_tradeoff": "clearnav.viz.tradeoff",
}


def __getattr__(name: str) -> Any:
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(home), name)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
