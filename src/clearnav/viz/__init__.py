"""Figures (matplotlib). The only subpackage that imports matplotlib.

Every figure is drawn on its own Agg canvas, without pyplot: importing or using
this package leaves matplotlib's global backend and pyplot's figures alone.

Install the ``viz`` extra: ``pip install 'clearnav[viz]'``.
"""

from clearnav.viz.figures import PATH_COLOURS, plot_plan
from clearnav.viz.tradeoff import plot_tradeoff

__all__ = ["PATH_COLOURS", "plot_plan", "plot_tradeoff"]
