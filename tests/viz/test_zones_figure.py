"""Zones in the figures: keep-out hatched and outlined, speed zones tinted with their cap."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.patches import PathPatch

from clearnav.grid import KeepoutZone, NavigationMap, OccupancyGrid, SpeedZone, ZoneMask, Zones
from clearnav.planning import astar
from clearnav.viz import plot_plan
from clearnav.viz.figures import agg_figure, draw_zones


def _zones() -> Zones:
    mask = np.zeros((10, 10), dtype=bool)
    mask[2:5, 2:5] = True
    return Zones(
        keepout=(KeepoutZone([[1.0, 0.0], [1.5, 0.0], [1.5, 1.2], [1.0, 1.2]], name="dock"),),
        speed=(
            SpeedZone(
                [[2.0, 0.0], [2.5, 0.0], [2.5, 2.0], [2.0, 2.0]], max_speed_m_s=0.2, name="aisle"
            ),
        ),
        masks=(ZoneMask(mask, resolution_m=0.05, origin_x_m=0.0, origin_y_m=1.4, name="m"),),
    )


def test_draw_zones_outlines_hatches_tints_and_labels() -> None:
    fig, _ = agg_figure((4, 3), 60)
    ax = fig.subplots()
    key = draw_zones(ax, _zones())
    assert [k.get_label() for k in key] == ["keep-out zone", "speed zone (cap)"]
    patches = [p for p in ax.patches if isinstance(p, PathPatch)]
    assert any(p.get_hatch() == "///" for p in patches)  # the keep-out polygon
    texts = [t.get_text() for t in ax.texts]
    assert "dock" in texts and "aisle: ≤ 0.2 m/s" in texts
    assert draw_zones(ax, None) == [] and draw_zones(ax, Zones()) == []


def test_plot_plan_draws_the_zones_of_the_navigation_map(tmp_path: Path) -> None:
    nav = NavigationMap.build(OccupancyGrid(np.zeros((40, 60), dtype=bool), resolution_m=0.05),
                              robot_radius_m=0.1, zones=_zones())  # fmt: skip
    result = astar(nav, (10, 10), (50, 10))
    out = plot_plan(nav, {"astar": result}, tmp_path / "zones.png")
    assert out.stat().st_size > 10_000
