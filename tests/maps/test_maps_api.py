"""The public surface of clearnav.maps and its doctests."""

from __future__ import annotations

import doctest
import importlib

import pytest

import clearnav.maps

MODULES = ["__init__", "rosmap", "movingai", "image", "scenarios", "loader"]


def test_all_is_curated_and_importable() -> None:
    names = clearnav.maps.__all__
    # Order is enforced by ruff (RUF022, isort style: CONSTANTS, Classes, functions).
    assert len(set(names)) == len(names)
    assert all(not n.startswith("_") for n in names)
    for name in names:
        assert getattr(clearnav.maps, name) is not None
    expected = {
        "load_map",
        "read_rosmap",
        "read_rosmap_values",
        "write_rosmap",
        "RosMapMetadata",
        "read_movingai_map",
        "write_movingai_map",
        "read_scen",
        "find_map_for_scen",
        "ScenarioEntry",
        "read_image_map",
        "read_npy_map",
        "write_npy_map",
        "Scenario",
        "get_scenario",
        "scenario_names",
    }
    assert expected <= set(names)


@pytest.mark.parametrize("module", MODULES[1:])
def test_doctests(module: str) -> None:
    mod = importlib.import_module(f"clearnav.maps.{module}")
    result = doctest.testmod(mod, optionflags=doctest.ELLIPSIS)
    assert result.failed == 0
    assert result.attempted > 0
