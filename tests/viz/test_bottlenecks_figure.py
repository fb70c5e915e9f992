"""The bottleneck figure: every passage marked and labelled with its number and width."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure

from clearnav.errors import ParameterError
from clearnav.grid import ClearanceParams, NavigationMap, OccupancyGrid
from clearnav.grid.passages import bottlenecks
from clearnav.viz.bottlenecks import MAX_LABELS, plot_bottlenecks


def _doors() -> NavigationMap:
    occ = np.zeros((60, 50), dtype=bool)
    occ[:, 25:27] = True
    occ[40:44, 25:27] = False
    occ[8:17, 25:27] = False
    return NavigationMap.build(OccupancyGrid(occ, resolution_m=0.1, name="doors"),
                               ClearanceParams(safety_margin_m=0.05), robot_radius_m=0.15)  # fmt: skip


def test_each_passage_is_labelled_with_its_number_and_width(
    tmp_path: Path, figures: list[Figure]
) -> None:
    nav = _doors()
    passages = bottlenecks(nav, max_width_m=1.0)
    path = np.array([[x * 0.1 + 0.05, 1.25] for x in range(5, 45)])
    out = plot_bottlenecks(nav, passages, tmp_path / "doors.png", path_world_m=path)
    assert out.read_bytes()[:4] == b"\x89PNG"
    (ax,) = [a for a in figures[0].axes if a.get_title()]
    labels = [t.get_text() for t in ax.texts]
    assert labels == ["1: 0.40 m", "2: 0.90 m"]
    assert ax.get_title() == "doors: 2 passages"
    assert MAX_LABELS >= 2


def test_bad_outputs_are_refused(tmp_path: Path) -> None:
    nav = _doors()
    with pytest.raises(ParameterError, match="does not exist"):
        plot_bottlenecks(nav, (), tmp_path / "missing" / "x.png")
    with pytest.raises(ParameterError, match=r"\(N, 2\)"):
        plot_bottlenecks(nav, (), tmp_path / "x.png", path_world_m=np.zeros(3))
