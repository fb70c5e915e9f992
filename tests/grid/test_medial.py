"""The medial axis: its feature transform against scipy, hand-drawn maps, and its properties."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
import scipy.ndimage as ndi
from hypothesis import given, settings
from numpy.typing import NDArray

from clearnav.errors import ParameterError
from clearnav.grid import ClearanceParams, NavigationMap, OccupancyGrid
from clearnav.grid import _medial_kernels as kernels
from clearnav.grid.components import label_components
from clearnav.grid.medial import medial_axis
from tests.support.strategies import blocked_grids

OPEN = ClearanceParams(border="open", safety_margin_m=0.0)
WALLED = ClearanceParams(border="obstacle", safety_margin_m=0.0)


def nav_of(occupied: NDArray[np.bool_], params: ClearanceParams = WALLED) -> NavigationMap:
    return NavigationMap.build(OccupancyGrid(occupied), params)


def corridor(width: int, length: int = 30) -> NDArray[np.bool_]:
    """A horizontal corridor of ``width`` free rows between two one-cell walls, open ends."""
    occ = np.zeros((width + 2, length), dtype=bool)
    occ[0, :] = occ[-1, :] = True
    return occ


@settings(deadline=None, max_examples=150)
@given(blocked_grids())
def test_feature_transform_finds_a_nearest_blocked_cell(blocked: NDArray[np.bool_]) -> None:
    fx, fy = kernels.feature_transform(np.ascontiguousarray(blocked))
    if not blocked.any():
        assert (fx == -1).all() and (fy == -1).all()
        return
    assert blocked[fy, fx].all()
    ys, xs = np.mgrid[: blocked.shape[0], : blocked.shape[1]]
    np.testing.assert_allclose(np.hypot(fx - xs, fy - ys), ndi.distance_transform_edt(~blocked))


@pytest.mark.parametrize("width", range(1, 21))
def test_a_corridor_has_its_centre_line_as_axis_and_its_width(width: int) -> None:
    axis = medial_axis(nav_of(corridor(width), OPEN))
    rows = sorted(set(np.nonzero(axis.mask)[0].tolist()))
    # Rows 1..width are free: the middle is row (width + 1) / 2, or the two rows beside it.
    middle = (width + 1) / 2
    assert rows == ([int(middle)] if width % 2 else [int(middle - 0.5), int(middle + 0.5)])
    assert axis.mask[rows].all()  # along the whole corridor, no gap
    np.testing.assert_array_equal(axis.width_cells[axis.mask], float(width))
    assert np.isposinf(axis.width_cells[~axis.mask]).all()


def _line(shape: tuple[int, int], slope: float, offset: int) -> NDArray[np.bool_]:
    """A solid obstacle below the digitized line y = slope * x + offset."""
    ys = np.arange(shape[0])[:, None]
    xs = np.arange(shape[1])[None, :]
    return ys <= np.floor(slope * xs + offset)


@pytest.mark.parametrize("slope", [0.0, 1 / 2, 1 / 3, 2 / 5, 1.0, 0.618])
def test_a_lone_wall_grows_no_spur(slope: float) -> None:
    # One wall, the rest open to the map's edge: every free cell sees one obstacle.
    occ = _line((60, 80), slope, 5)
    axis = medial_axis(nav_of(occ, OPEN))
    assert not axis.mask.any(), np.argwhere(axis.mask)[:5]


def test_a_door_in_a_wall_joins_the_axes_of_both_rooms() -> None:
    occ = np.zeros((21, 41), dtype=bool)
    occ[:, 20] = True
    occ[9:12, 20] = False  # a door three cells wide
    axis = medial_axis(nav_of(occ))
    labels, _ = kernels.label8(np.ascontiguousarray(axis.mask))
    # One axis from the middle of one room through the door to the middle of the other.
    assert axis.mask[10, 10:31].all()
    assert axis.width_cells[10, 20] == 3.0
    # The right-angled corners keep stubs of a few cells, not dotted diagonals.
    stubs = {int(n) for n in np.unique(labels[labels > 0])} - {int(labels[10, 20])}
    assert all((labels == n).sum() <= 4 for n in stubs)


@pytest.mark.parametrize("shape", ["l", "diagonal"])
def test_the_axis_of_a_simply_connected_corridor_is_connected(shape: str) -> None:
    free = np.zeros((50, 50), dtype=bool)
    if shape == "l":
        free[5:12, 5:45] = True
        free[5:45, 38:45] = True
    else:
        ys, xs = np.mgrid[:50, :50]
        free = (np.abs(xs - ys) <= 3) & (xs > 2) & (xs < 47)
    axis = medial_axis(nav_of(~free))
    labels, _ = kernels.label8(np.ascontiguousarray(axis.mask))
    sizes = np.bincount(labels.ravel())[1:]
    main = int(np.argmax(sizes)) + 1
    # One axis along the whole corridor; beside it only the stubs of right-angled
    # corners (a cell or two each), which are dead ends.
    assert sorted(sizes)[:-1] == [s for s in sorted(sizes)[:-1] if s <= 4]
    ys, xs = np.nonzero(labels == main)
    if shape == "l":
        assert xs.min() <= 10 and ys.max() >= 40  # both legs
    else:
        middle = (xs >= 10) & (xs <= 40)  # the ends bend to the cut-off corners
        assert xs.max() - xs.min() >= 40 and np.all(xs[middle] == ys[middle])


def _brute_distance(mask: NDArray[np.bool_]) -> NDArray[np.float64]:
    ys, xs = np.mgrid[: mask.shape[0], : mask.shape[1]]
    cells = np.argwhere(mask)
    if cells.size == 0:
        return np.full(mask.shape, np.inf)
    d = np.hypot(ys[..., None] - cells[:, 0], xs[..., None] - cells[:, 1])
    return np.asarray(d.min(axis=-1), dtype=np.float64)


@settings(deadline=None, max_examples=80)
@given(blocked_grids(max_side=24))
def test_axis_cells_lie_between_two_separate_obstacle_points(blocked: NDArray[np.bool_]) -> None:
    nav = nav_of(blocked, OPEN)
    axis = medial_axis(nav)
    assert not (axis.mask & blocked).any()
    np.testing.assert_allclose(axis.distance_to_axis_cells, _brute_distance(axis.mask))
    obstacles = np.argwhere(blocked)
    d = nav.clearance.distance_cells
    for y, x in np.argwhere(axis.mask):
        # Two obstacle cells, not neighbours on one wall, both within a cell of the nearest
        # distance: the cell is (up to the grid) equidistant from two obstacle points.
        near = obstacles[np.hypot(obstacles[:, 0] - y, obstacles[:, 1] - x) <= d[y, x] + 1.0]
        gaps = ((near[:, None, :] - near[None, :, :]) ** 2).sum(axis=-1)
        assert gaps.max() > 2, (x, y)


def test_empty_and_full_maps_have_no_axis() -> None:
    empty = medial_axis(nav_of(np.zeros((6, 7), dtype=bool), OPEN))
    assert not empty.mask.any() and np.isposinf(empty.distance_to_axis_cells).all()
    full = medial_axis(nav_of(np.ones((6, 7), dtype=bool)))
    assert not full.mask.any()
    assert full.cells.shape == (0, 2)


def test_the_axis_is_read_only_shared_across_radii_and_refuses_other_inputs() -> None:
    nav = NavigationMap.build(OccupancyGrid(corridor(5), resolution_m=0.1), OPEN)
    axis = medial_axis(nav)
    for array in (axis.mask, axis.width_cells, axis.distance_to_axis_cells):
        assert not array.flags.writeable
    assert medial_axis(nav.with_radius(0.2)) is axis
    np.testing.assert_allclose(axis.width_m[axis.mask], 0.5)
    assert axis.cells.tolist()[:2] == [[0, 3], [1, 3]]
    with pytest.raises(ParameterError, match="nav must be a NavigationMap"):
        medial_axis(corridor(5))  # type: ignore[arg-type]  # the point of the test


def test_a_map_edge_that_is_open_is_no_wall() -> None:
    occ = corridor(4)
    occ[:, 0] = True
    walled = medial_axis(nav_of(occ, WALLED))
    opened = medial_axis(nav_of(occ, OPEN))
    assert walled.mask.sum() > 0 and opened.mask.sum() > 0
    # Only a wall at the far end closes the corridor with a corner bisector there.
    assert walled.mask[:, -1].any() and not opened.mask[:, -1].all()
    assert label_components(~occ)[1] == 1


_PURE_PYTHON_SCRIPT = textwrap.dedent(
    """
    import json
    import numpy as np
    from clearnav.grid import _medial_kernels as k, _passage_kernels as pk
    rng = np.random.default_rng(3)
    out = []
    for shape, density in (((9, 13), 0.2), ((12, 7), 0.35), ((5, 5), 0.0)):
        blocked = rng.random(shape) < density
        blocked[0, 0] = True
        fx, fy = k.feature_transform(blocked)
        mask, gap2 = k.mark_axis(blocked, fx, fy, 0.0)
        labels, n = k.label8(mask)
        far = pk.farthest(~blocked, 1, 1) if not blocked[1, 1] else (0, 0, 0.0)
        out.append({"fx": fx.tolist(), "fy": fy.tolist(), "mask": mask.tolist(),
                    "gap2": gap2.tolist(), "labels": labels.tolist(), "n": n,
                    "far": [int(far[0]), int(far[1]), float(far[2])]})
    print(json.dumps(out))
    """
)


def test_pure_python_kernels_agree_with_the_compiled_ones() -> None:
    from clearnav.grid import _passage_kernels as pk

    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    proc = subprocess.run([sys.executable, "-c", _PURE_PYTHON_SCRIPT], env=env,
                          capture_output=True, text=True, timeout=300, check=False)  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    pure = json.loads(proc.stdout)
    assert hasattr(kernels.feature_transform, "py_func")  # this process is compiled
    rng = np.random.default_rng(3)
    for (shape, density), got in zip((((9, 13), 0.2), ((12, 7), 0.35), ((5, 5), 0.0)), pure,
                                     strict=True):  # fmt: skip
        blocked = rng.random(shape) < density
        blocked[0, 0] = True
        fx, fy = kernels.feature_transform(blocked)
        mask, gap2 = kernels.mark_axis(blocked, fx, fy, 0.0)
        labels, n = kernels.label8(mask)
        far = pk.farthest(~blocked, 1, 1) if not blocked[1, 1] else (0, 0, 0.0)
        assert got["fx"] == fx.tolist() and got["fy"] == fy.tolist()
        assert got["mask"] == mask.tolist() and got["gap2"] == gap2.tolist()
        assert got["labels"] == labels.tolist() and got["n"] == n
        assert got["far"][:2] == [int(far[0]), int(far[1])]
        assert got["far"][2] == pytest.approx(float(far[2]))
