"""The paper's four built-in scenarios."""

from __future__ import annotations

import numpy as np
import pytest

from clearnav.errors import ParameterError
from clearnav.maps import Scenario, get_scenario, scenario_names
from clearnav.maps.scenarios import open_world_boxes_m, rasterise_boxes

OPEN_WORLD_RECTS = [  # inclusive (x0, x1, y0, y1)
    (44, 56, 59, 81),
    (69, 81, 29, 51),
    (22, 38, 17, 33),
    (31, 39, 47, 73),
    (54, 76, 76, 84),
    (9, 21, 39, 51),
    (81, 89, 57, 73),
    (53, 67, 16, 24),
]


def _from_rects(size: int, rects: list[tuple[int, int, int, int]]) -> np.ndarray:
    out = np.zeros((size, size), dtype=bool)
    for x0, x1, y0, y1 in rects:
        out[y0 : y1 + 1, x0 : x1 + 1] = True
    return out


def test_names() -> None:
    assert scenario_names()[:4] == ("open-world", "narrow-corridor", "dense", "u-trap")


@pytest.mark.parametrize(
    ("name", "size", "count", "start", "goal"),
    [
        ("open-world", 100, 1776, (5, 5), (95, 95)),
        ("narrow-corridor", 60, 1200, (0, 0), (9, 9)),
        ("dense", 60, 750, (0, 0), (30, 30)),
        ("u-trap", 60, 400, (0, 0), (3, 4)),
    ],
)
def test_scenario_grids(
    name: str, size: int, count: int, start: tuple[int, int], goal: tuple[int, int]
) -> None:
    scenario = get_scenario(name)
    assert isinstance(scenario, Scenario)
    assert scenario.name == name == scenario.grid.name
    assert scenario.grid.shape == (size, size)
    assert int(scenario.grid.occupied.sum()) == count
    assert not scenario.grid.unknown.any()
    assert (scenario.start_cell, scenario.goal_cell) == (start, goal)
    for x, y in (start, goal):
        assert scenario.grid.contains_cell(x, y) and not scenario.grid.occupied[y, x]
    assert scenario.grid.resolution_m == 0.2
    origin = (-10.0, -10.0) if name == "open-world" else (0.0, 0.0)
    assert (scenario.grid.origin_x_m, scenario.grid.origin_y_m) == origin
    assert scenario.description


def test_rectangles_of_the_paper() -> None:
    corridor = _from_rects(60, [(10, 49, 10, 24), (10, 49, 35, 49)])
    assert np.array_equal(get_scenario("narrow-corridor").grid.occupied, corridor)
    dense = _from_rects(
        60,
        [
            (10, 19, 10, 19),
            (30, 39, 10, 29),
            (10, 24, 30, 39),
            (35, 49, 40, 49),
            (45, 54, 15, 24),
            (25, 29, 45, 54),
        ],
    )
    assert np.array_equal(get_scenario("dense").grid.occupied, dense)
    trap = _from_rects(60, [(15, 19, 15, 44), (20, 44, 15, 19), (20, 44, 40, 44)])
    assert np.array_equal(get_scenario("u-trap").grid.occupied, trap)


def test_open_world_raster_equals_its_rectangles() -> None:
    raster = rasterise_boxes(open_world_boxes_m())
    rects = _from_rects(100, OPEN_WORLD_RECTS)
    assert int(raster.sum()) == int(rects.sum()) == 1776
    assert np.array_equal(raster, rects)
    assert np.array_equal(get_scenario("open-world").grid.occupied, rects)
    # The world frame: box 1 is centred at (0, 4) m, so its centre cell holds that point.
    grid = get_scenario("open-world").grid
    x, y = grid.world_to_cell(0.0, 4.0)
    assert (x, y) == (50, 70) and grid.occupied[y, x]


def test_rasterise_clips_to_the_grid() -> None:
    # Centre cell 0, half-width int(2.5) + 1 = 3: cells -3..3 clipped to 0..3.
    out = rasterise_boxes(((-1.0, -1.0, 1.0, 1.0),), size_cells=10, world_size_m=2.0)
    assert out.shape == (10, 10)
    assert out[:4, :4].all() and int(out.sum()) == 16
    # A box entirely outside the world leaves the grid empty.
    assert not rasterise_boxes(((-10.0, -10.0, 1.0, 1.0),), size_cells=10, world_size_m=2.0).any()


def test_prefix_cache_and_immutability() -> None:
    assert get_scenario("scenario:dense") is get_scenario("dense")
    grid = get_scenario("u-trap").grid
    assert not grid.occupied.flags.writeable
    with pytest.raises(AttributeError):
        get_scenario("u-trap").name = "x"  # type: ignore[misc]


@pytest.mark.parametrize("name", ["maze", "scenario:", "Dense", "scenario:open_world"])
def test_unknown_name_lists_the_valid_names(name: str) -> None:
    with pytest.raises(ParameterError) as info:
        get_scenario(name)
    message = str(info.value)
    assert repr(name) in message
    assert "open-world, narrow-corridor, dense, u-trap" in message


def test_non_string_name() -> None:
    with pytest.raises(ParameterError, match="must be a string"):
        get_scenario(3)  # type: ignore[arg-type]
