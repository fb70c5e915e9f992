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


def test_a_speed_mask_message_reads_as_nav2s_speed_filter_and_as_its_image_would() -> None:
    from clearnav.maps import CostmapFilterInfo, filter_mask_zones
    from clearnav.messages import msg_to_mask_values

    msg = grid_to_msg(HUMBLE, OccupancyGrid(np.zeros((2, 3), dtype=bool), resolution_m=0.5,
                                            origin_x_m=-1.0, origin_y_m=0.5), frame_id="map")  # fmt: skip
    values = np.array([[-1, 0, 1], [40, 100, 0]], dtype=np.int8)
    msg.data = values.ravel()
    got, resolution, ox, oy = msg_to_mask_values(msg)
    assert np.array_equal(got, values) and (resolution, ox, oy) == (0.5, -1.0, 0.5)
    where = {"resolution_m": resolution, "origin_x_m": ox, "origin_y_m": oy}
    # Type 1: the value is the cap in percent; -1 and 0 cap nothing.
    (pct,) = filter_mask_zones(got, CostmapFilterInfo(type=1), **where).masks
    inf = np.inf
    assert pct.speed_cap_percent.tolist() == [[inf, inf, 1.0], [40.0, 100.0, inf]]
    assert np.isinf(pct.speed_cap_m_s).all() and not pct.keepout.any()
    # Type 2 with base and multiplier: m/s, float32 coefficients as Nav2 holds them.
    (mps,) = filter_mask_zones(got, CostmapFilterInfo(type=2, base=0.1, multiplier=0.01),
                               **where).masks  # fmt: skip
    want = float(np.float32(0.01)) * 40 + float(np.float32(0.1))
    assert mps.speed_cap_m_s[1, 0] == want and np.isinf(mps.speed_cap_m_s[0, 0])
    # Type 0 (the default): keep-out at 100, as msg_to_keepout_zones reads it.
    (keep,) = filter_mask_zones(got, **where).masks
    assert np.array_equal(keep.keepout, msg_to_keepout_zones(msg).masks[0].keepout)
