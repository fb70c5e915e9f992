"""msg_to_keepout_zones: a keep-out mask message, read as Nav2's KeepoutFilter reads it."""

from __future__ import annotations

import numpy as np
from rosbags.typesys import Stores

from clearnav.grid import OccupancyGrid, keepout_mask
from clearnav.messages import grid_to_msg, msg_to_keepout_zones
from tests.messages._cdr import TYPES

HUMBLE = TYPES[Stores.ROS2_HUMBLE]


def test_exactly_the_cells_of_value_100_are_keepout_with_the_masks_own_geometry() -> None:
    msg = grid_to_msg(HUMBLE, OccupancyGrid(np.zeros((3, 4), dtype=bool), resolution_m=0.1,
                                            origin_x_m=1.0, origin_y_m=2.0), frame_id="map")  # fmt: skip
    values = np.array([[-1, 0, 1, 99], [100, 100, 50, 0], [0, 0, 0, 100]], dtype=np.int8)
    msg.data = values.ravel()
    zones = msg_to_keepout_zones(msg)
    (mask,) = zones.masks
    assert np.array_equal(mask.keepout, values == 100)
    assert (mask.resolution_m, mask.origin_x_m, mask.origin_y_m) == (0.1, 1.0, 2.0)
    assert mask.name == zones.name == "/keepout_zones" and not mask.has_speed_caps
    # On a grid of the same geometry the mask is copied cell for cell.
    grid = OccupancyGrid(np.zeros((3, 4), dtype=bool), resolution_m=0.1, origin_x_m=1.0,
                         origin_y_m=2.0)  # fmt: skip
    assert np.array_equal(keepout_mask(zones, grid), values == 100)
