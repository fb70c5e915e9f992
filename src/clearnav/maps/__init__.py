"""Map files and built-in scenarios, all read into :class:`~clearnav.grid.OccupancyGrid`.

* :func:`load_map` — one entry point, dispatching on ``scenario:NAME`` or the suffix.
* ROS ``map_server`` YAML + image, as Nav2 reads and writes them:
  :func:`read_rosmap`, :func:`read_rosmap_values`, :func:`write_rosmap`.
* MovingAI benchmarks: :func:`read_movingai_map`, :func:`write_movingai_map`,
  :func:`read_scen`, :func:`find_map_for_scen`.
* Plain images and arrays: :func:`read_image_map`, :func:`read_npy_map`,
  :func:`write_npy_map`.
* The paper's scenarios: :func:`get_scenario`, :func:`scenario_names`.
* Keep-out and speed zones (YAML, GeoJSON, Nav2 costmap-filter masks):
  :func:`load_zones`, :func:`read_costmap_filter`, :func:`read_filter_info`,
  :func:`filter_mask_zones`.

Only :mod:`clearnav.maps.rosmap` flips image rows (image row 0 is the top of the
map, cell row ``y = 0`` the bottom); MovingAI files and ``.npy`` arrays are read as
stored.
"""

from __future__ import annotations

from clearnav.maps.image import read_image_map, read_npy_map, write_npy_map
from clearnav.maps.loader import load_map
from clearnav.maps.movingai import (
    ScenarioEntry,
    find_map_for_scen,
    read_movingai_map,
    read_scen,
    write_movingai_map,
)
from clearnav.maps.rosmap import (
    MAP_MODES,
    MapMode,
    RosMapMetadata,
    decode_image_values,
    read_rosmap,
    read_rosmap_values,
    write_rosmap,
)
from clearnav.maps.scenarios import (
    CLEARANCE_SCENARIOS,
    PAPER_SCENARIOS,
    Scenario,
    get_scenario,
    scenario_names,
)
from clearnav.maps.zones import (
    FILTER_TYPES,
    CostmapFilterInfo,
    filter_mask_zones,
    load_zones,
    read_costmap_filter,
    read_filter_info,
)

__all__ = [
    "CLEARANCE_SCENARIOS",
    "FILTER_TYPES",
    "MAP_MODES",
    "PAPER_SCENARIOS",
    "CostmapFilterInfo",
    "MapMode",
    "RosMapMetadata",
    "Scenario",
    "ScenarioEntry",
    "decode_image_values",
    "filter_mask_zones",
    "find_map_for_scen",
    "get_scenario",
    "load_map",
    "load_zones",
    "read_costmap_filter",
    "read_filter_info",
    "read_image_map",
    "read_movingai_map",
    "read_npy_map",
    "read_rosmap",
    "read_rosmap_values",
    "read_scen",
    "scenario_names",
    "write_movingai_map",
    "write_npy_map",
    "write_rosmap",
]
