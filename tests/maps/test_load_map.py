"""load_map dispatch."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from clearnav.errors import MapFormatError, ParameterError
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.maps import get_scenario, load_map, write_movingai_map, write_rosmap


def _grid() -> OccupancyGrid:
    occupied = np.zeros((3, 4), dtype=bool)
    occupied[2, 0] = True
    return OccupancyGrid(occupied, resolution_m=0.5, origin_x_m=1.0)


def test_scenario_spec() -> None:
    assert load_map("scenario:u-trap") is get_scenario("u-trap").grid
    with pytest.raises(ParameterError, match="valid names"):
        load_map("scenario:nope")
    with pytest.raises(ParameterError, match="resolution_m and origin_m cannot be set"):
        load_map("scenario:dense", resolution_m=1.0)


@pytest.mark.parametrize("suffix", [".yaml", ".yml"])
def test_yaml(tmp_path: Path, suffix: str) -> None:
    path = write_rosmap(_grid(), tmp_path / f"m{suffix}")
    grid = load_map(path)
    assert np.array_equal(grid.occupied, _grid().occupied)
    assert (grid.resolution_m, grid.origin_x_m) == (0.5, 1.0)
    assert load_map(str(path)).shape == (3, 4)
    with pytest.raises(ParameterError, match="the YAML file gives the resolution"):
        load_map(path, resolution_m=1.0)


def test_movingai_npy_and_images(tmp_path: Path) -> None:
    write_movingai_map(_grid(), tmp_path / "m.map")
    np.save(tmp_path / "m.npy", _grid().occupied)
    Image.fromarray(np.where(_grid().occupied[::-1], 0, 254).astype(np.uint8)).save(
        tmp_path / "m.PNG"
    )
    for name in ("m.map", "m.npy", "m.PNG"):
        grid = load_map(tmp_path / name)
        assert np.array_equal(grid.occupied, _grid().occupied), name
        assert grid.resolution_m == 1.0
        assert load_map(tmp_path / name, resolution_m=0.1).resolution_m == 0.1
    with pytest.raises(ParameterError, match="resolution_m must be > 0"):
        load_map(tmp_path / "m.map", resolution_m=0.0)


def test_bad_specs(tmp_path: Path) -> None:
    with pytest.raises(MapFormatError, match=r"does not exist; accepted: 'scenario:NAME'"):
        load_map(tmp_path / "none.yaml")
    with pytest.raises(MapFormatError, match="is a directory"):
        load_map(tmp_path)
    (tmp_path / "m.txt").write_text("hello")
    with pytest.raises(MapFormatError, match=r"unknown map file suffix '\.txt'; accepted") as info:
        load_map(tmp_path / "m.txt")
    assert str(tmp_path / "m.txt") in str(info.value)
    (tmp_path / "noext").write_text("hello")
    with pytest.raises(MapFormatError, match="unknown map file suffix ''"):
        load_map(tmp_path / "noext")


def test_real_files(shared_data: Path) -> None:
    assert load_map(shared_data / "rosmaps" / "turtlebot3_world.yaml").shape == (384, 384)
    assert load_map(shared_data / "movingai" / "den312d.map").shape == (81, 65)
