"""``nav_msgs/OccupancyGrid`` to and from :class:`~clearnav.grid.OccupancyGrid`, and the clearance map.

Row order, said once: ``data`` is row-major from cell (0, 0), row y = 0 (the row
nearest the origin) first, which is exactly clearnav's ``[y, x]`` array flattened;
no flip here (the image flip of map files lives in :mod:`clearnav.maps.rosmap`).

Both directions are whole-array numpy operations on the message's bytes: the
data field is filled from bytes (``MessageTypes.int8_array``) and read with
``np.frombuffer``, so a 4000×4000 map converts in milliseconds
(``benchmarks/bench_messages.py``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from clearnav import _validate
from clearnav.errors import MapFormatError, ParameterError
from clearnav.grid.navmap import NavigationMap
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.grid.zones import ZoneMask, Zones
from clearnav.messages._geometry import header_msg, ns_to_stamp, pose_msg
from clearnav.messages._types import MessageTypes

__all__ = [
    "CLEARANCE_BLOCKED",
    "CLEARANCE_NO_FIT",
    "DEFAULT_OCCUPIED_THRESHOLD",
    "clearance_to_msg",
    "grid_to_msg",
    "msg_to_grid",
]

# Reading a map: a value >= 65 is occupied. 65 is nav2_map_server's default
# occupied_thresh (0.65) on the 0..100 scale: its map saver writes a cell as
# occupied when rint(occupied_thresh * 100) <= value (navigation2,
# nav2_map_server/src/map_io.cpp, tryWriteMapToFile, trinary mode), and its
# loader in scale mode writes the values in between as they are. Nav2's static
# costmap layer instead marks a cell lethal when value >= lethal_cost_threshold,
# default 100, and free below it (nav2_costmap_2d/plugins/static_layer.cpp,
# StaticLayer::interpretValue with trinary_costmap): pass occupied_threshold=100
# for exactly the static layer's view. Both treat -1 as unknown. A trinary map
# (0 / 100 / -1, what map_server publishes by default) reads the same either way.
DEFAULT_OCCUPIED_THRESHOLD = 65

# The clearance map, for RViz's "costmap" colour scheme (100 and 99 get their own
# colours, 1..98 a blue-to-red ramp, 0 transparent).
CLEARANCE_BLOCKED = 100  # an obstacle (or unknown cell, when unknown counts as one)
CLEARANCE_NO_FIT = 99  # free, but the robot does not fit (not NavigationMap.passable)
_RAMP_TOP = 98  # passable, right at the clearance floor
_ROS_MIN, _ROS_MAX = -1, 100


def grid_to_msg(
    types: MessageTypes, grid: OccupancyGrid, *, stamp_ns: int = 0, frame_id: str = "map"
) -> Any:
    """A ``nav_msgs/OccupancyGrid`` of a grid: 100 occupied, 0 free, -1 unknown.

    Parameters
    ----------
    types : MessageTypes
        The implementation whose classes to build.
    grid : OccupancyGrid
        The map; its resolution, size and origin (orientation identity) fill
        ``info``; ``data`` is its (H, W) ``[y, x]`` values flattened, row y = 0 first.
    stamp_ns : int, default 0
        ``header.stamp`` and ``info.map_load_time``, nanoseconds since the epoch.
    frame_id : str, default "map"
        The frame of the map.

    Returns
    -------
    OccupancyGrid message

    Raises
    ------
    ParameterError
        ``grid`` is not an :class:`OccupancyGrid`, or a bad stamp or frame.

    Examples
    --------
    >>> from clearnav.messages import rosbags_types
    >>> occupied = np.array([[0, 0, 1], [1, 0, 0]], dtype=bool)  # rows y = 0, 1
    >>> msg = grid_to_msg(rosbags_types(), OccupancyGrid(occupied, resolution_m=0.05))
    >>> msg.info.width, msg.info.height, msg.data.tolist()
    (3, 2, [0, 0, 100, 100, 0, 0])
    >>> msg_to_grid(msg).occupied.astype(int).tolist()
    [[0, 0, 1], [1, 0, 0]]
    """
    if not isinstance(grid, OccupancyGrid):
        raise ParameterError(f"grid must be an OccupancyGrid, got {type(grid).__name__}")
    return _grid_msg(types, grid, grid_values(grid), stamp_ns, frame_id)


def grid_values(grid: OccupancyGrid) -> NDArray[np.int8]:
    """(H·W,) int8 nav_msgs values of a grid, row y = 0 first: 100 occupied, 0 free, -1 unknown.

    Equal to ``grid.to_ros_values().reshape(-1)``, in two whole-array passes
    (the masks are disjoint: the grid keeps a cell both occupied and unknown as
    occupied only).

    Parameters
    ----------
    grid : OccupancyGrid
        The map.

    Returns
    -------
    (H·W,) int8 array
        A new, writable array.
    """
    values = np.multiply(grid.occupied.view(np.int8), np.int8(100), dtype=np.int8)
    np.subtract(values, grid.unknown_mask.view(np.int8), out=values)
    return values.reshape(-1)


def msg_to_grid(
    msg: Any, *, name: str = "", occupied_threshold: int = DEFAULT_OCCUPIED_THRESHOLD
) -> OccupancyGrid:
    """The :class:`~clearnav.grid.OccupancyGrid` of a ``nav_msgs/OccupancyGrid``.

    Nav2 semantics: -1 is unknown, a value ``>= occupied_threshold`` is occupied,
    any other value (0 up to the threshold) free. See
    :data:`DEFAULT_OCCUPIED_THRESHOLD` for where 65 comes from, and why 100
    gives Nav2's static layer.

    Parameters
    ----------
    msg : OccupancyGrid message
        From rclpy, rosbags or anything with the same fields. ``data`` may be an
        ``array.array('b')``, a numpy array, bytes or a list.
    name : str, default ""
        The grid's label.
    occupied_threshold : int, default 65
        The occupied threshold, an integer in 1..100.

    Returns
    -------
    OccupancyGrid
        Masks indexed ``[y, x]`` (row y = 0 is the message's first row); the
        origin is the message's, exactly; the resolution the shortest decimal
        with the message's float32 value (0.05, not 0.0500000007).

    Raises
    ------
    MapFormatError
        The message is unusable; the error names the field and its value: the
        resolution is not finite and > 0, width or height is 0, ``len(data)`` is
        not ``width * height``, a value lies outside -1..100, the origin position
        is not finite, or the origin is rotated (clearnav does not support
        rotated maps; Nav2's costmaps ignore the rotation).
    ParameterError
        ``occupied_threshold`` is not an integer in 1..100.
    """
    threshold = _threshold(occupied_threshold)
    cells, resolution, ox, oy = msg_to_mask_values(msg)
    return OccupancyGrid(
        cells >= threshold,
        resolution_m=resolution,
        origin_x_m=ox,
        origin_y_m=oy,
        unknown=cells == -1,
        name=name,
    )


def msg_to_mask_values(msg: Any) -> tuple[NDArray[np.int8], float, float, float]:
    """A ``nav_msgs/OccupancyGrid``'s values as they are, checked, with where they lie.

    For masks whose values mean more than occupied or free (Nav2's speed filter
    masks, :func:`~clearnav.maps.filter_mask_zones`).

    Parameters
    ----------
    msg : OccupancyGrid message
        From rclpy, rosbags or anything with the same fields (as for
        :func:`msg_to_grid`).

    Returns
    -------
    (values, resolution_m, origin_x_m, origin_y_m)
        ``values`` is (H, W) int8 ``[y, x]`` in -1..100, row y = 0 first; the rest
        as :func:`msg_to_grid` reads them.

    Raises
    ------
    MapFormatError
        As :func:`msg_to_grid`.
    """
    info = msg.info
    resolution = _resolution(info.resolution)
    width, height = _size_field("info.width", info.width), _size_field("info.height", info.height)
    origin = info.origin
    ox = _finite_field("info.origin.position.x", origin.position.x)
    oy = _finite_field("info.origin.position.y", origin.position.y)
    _check_unrotated(origin.orientation)
    values = _data_array(msg.data)
    if values.size != width * height:
        raise MapFormatError(
            f"len(data) must be info.width * info.height = {width} * {height} = "
            f"{width * height}, got {values.size}"
        )
    lo, hi = int(values.min()), int(values.max())
    if lo < _ROS_MIN or hi > _ROS_MAX:
        bad = lo if lo < _ROS_MIN else hi
        k = int(np.argmax(values == bad))
        raise MapFormatError(
            f"data values must lie in -1..100 (nav_msgs/OccupancyGrid), got data[{k}] = {bad} "
            f"(cell x={k % width}, y={k // width})"
        )
    return values.reshape(height, width), resolution, ox, oy


def msg_to_keepout_zones(msg: Any, *, name: str = "/keepout_zones") -> Zones:
    """A keep-out mask (``nav_msgs/OccupancyGrid``) as zones: a cell is keep-out at value 100.

    Nav2's KeepoutFilter turns a mask value ``v`` into the cost ``round(v·254/100)``,
    and only 100 reaches the lethal cost (:mod:`clearnav.maps.zones`), so exactly
    the cells of value 100 are kept out; 0..99 and -1 (unknown) are not. The mask
    keeps its own resolution and origin (it need not match the map's).

    Parameters
    ----------
    msg : nav_msgs/OccupancyGrid
        The mask, in the map frame (from rclpy, rosbags or anything with the
        same fields).
    name : str, default "/keepout_zones"
        The zone mask's name, for messages and figures.

    Returns
    -------
    Zones
        One :class:`~clearnav.grid.ZoneMask` of keep-out cells.

    Raises
    ------
    MapFormatError
        The message is malformed (as for :func:`msg_to_grid`).
    """
    grid = msg_to_grid(msg, name=name, occupied_threshold=100)
    mask = ZoneMask(grid.occupied, resolution_m=grid.resolution_m, origin_x_m=grid.origin_x_m,
                    origin_y_m=grid.origin_y_m, name=name)  # fmt: skip
    return Zones(masks=(mask,), name=name)


def clearance_to_msg(
    types: MessageTypes,
    nav: NavigationMap,
    *,
    stamp_ns: int = 0,
    frame_id: str = "map",
    span_m: float = 1.0,
) -> Any:
    """The navigation map as an ``OccupancyGrid`` for RViz's "costmap" colour scheme.

    The scale, cell by cell (``e`` = the cell's floor distance beyond the
    clearance floor, in metres: ``(nav.floor_distance − nav.min_clearance_cells)
    × resolution``):

    =========  =====================================================================
    value      cell
    =========  =====================================================================
    100        blocked (``nav.blocked``: occupied, and unknown when unknown counts)
    99         free but not passable: the robot does not fit there
    98 … 1     passable, ``ceil(98 · (1 − e / span_m))``: 98 at the floor, falling
               linearly to 1 just under ``span_m`` beyond it
    0          passable, at least ``span_m`` beyond the floor ("far away")
    =========  =====================================================================

    RViz draws 100 and 99 in their own colours and 1..98 as a ramp, so the band
    the planner's penalty cares about shows at a glance.

    Parameters
    ----------
    types : MessageTypes
        The implementation whose classes to build.
    nav : NavigationMap
        The map, its blocked mask and clearance floor.
    stamp_ns : int, default 0
        Stamp, nanoseconds since the epoch.
    frame_id : str, default "map"
        The frame of the map.
    span_m : float, default 1.0
        Clearance beyond the floor that the 98..1 ramp covers, metres (> 0).

    Returns
    -------
    OccupancyGrid message
        Same size, resolution and origin as ``nav.grid``.

    Raises
    ------
    ParameterError
        ``nav`` is not a :class:`NavigationMap`, ``span_m`` is not > 0, or a bad
        stamp or frame.
    """
    if not isinstance(nav, NavigationMap):
        raise ParameterError(f"nav must be a NavigationMap, got {type(nav).__name__}")
    span_cells = _validate.positive("span_m", span_m) / nav.grid.resolution_m
    values = _clearance_values(nav, span_cells)
    return _grid_msg(types, nav.grid, values.reshape(-1), stamp_ns, frame_id)


# Rows per block of the clearance scale: a float64 block of a 4000-wide map is 2 MB,
# which stays in cache where whole-map temporaries (128 MB each) do not.
_BLOCK_CELLS = 1 << 18


def _clearance_values(nav: NavigationMap, span_cells: float) -> NDArray[np.int8]:
    """(H·W,) int8 clearance scale of :func:`clearance_to_msg`, row y = 0 first."""
    # ceil(98 (1 - e/span)) is 98 at e = 0, in 1..98 below the span, <= 0 beyond it;
    # written as ceil(a - b·d) on the floor distance d.
    slope = _RAMP_TOP / span_cells
    offset = _RAMP_TOP + slope * nav.min_clearance_cells
    distance = nav.floor_distance
    passable = nav.passable
    values = np.empty(distance.shape, dtype=np.int8)
    rows = max(1, _BLOCK_CELLS // distance.shape[1])
    buffer = np.empty((rows, distance.shape[1]), dtype=np.float64)
    for y0 in range(0, distance.shape[0], rows):
        d = distance[y0 : y0 + rows]
        ramp = buffer[: d.shape[0]]
        np.multiply(d, -slope, out=ramp)
        ramp += offset
        np.ceil(ramp, out=ramp)
        np.clip(ramp, 0, _RAMP_TOP, out=ramp)
        out = values[y0 : y0 + rows]
        out[...] = ramp
        np.copyto(out, np.int8(CLEARANCE_NO_FIT), where=~passable[y0 : y0 + rows])
        np.copyto(out, np.int8(CLEARANCE_BLOCKED), where=nav.blocked[y0 : y0 + rows])
    return values.reshape(-1)


def _grid_msg(
    types: MessageTypes,
    grid: OccupancyGrid,
    values: NDArray[np.int8],
    stamp_ns: int,
    frame_id: str,
) -> Any:
    header = header_msg(types, stamp_ns, frame_id)
    info = types.MapMetaData(
        map_load_time=ns_to_stamp(types, stamp_ns),
        resolution=grid.resolution_m,
        width=grid.width,
        height=grid.height,
        origin=pose_msg(types, grid.origin_x_m, grid.origin_y_m, 0.0),
    )
    return types.occupancy_grid(header, info, types.int8_array(values))


def _threshold(value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or not 1 <= value <= 100:
        raise ParameterError(f"occupied_threshold must be an integer in 1..100, got {value!r}")
    return int(value)


def _finite_field(field: str, value: object) -> float:
    try:
        out = float(value)  # type: ignore[arg-type]  # any number-like message field
    except (TypeError, ValueError):
        raise MapFormatError(f"{field} must be a number, got {value!r}") from None
    if not math.isfinite(out):
        raise MapFormatError(f"{field} must be finite, got {out!r}")
    return out


def _resolution(value: object) -> float:
    """``info.resolution``, a float32 on the wire, as the decimal it was most likely written as.

    A map server publishes 0.05 m as the float32 0.0500000007...; the shortest
    decimal that rounds to the same float32 gives back 0.05, what the map's YAML
    said, so cell boundaries land where the map's author put them. The result
    is the same whether or not the message went through serialisation.
    """
    raw = _finite_field("info.resolution", value)
    with np.errstate(over="ignore"):
        single = np.float32(raw)
    if not raw > 0.0 or not np.isfinite(single) or single <= 0.0:
        raise MapFormatError(
            f"info.resolution must be a float32 > 0 (metres per cell), got {raw!r}"
        )
    return float(np.format_float_positional(single, unique=True, trim="-"))


def _size_field(field: str, value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value <= 0:
        raise MapFormatError(f"{field} must be an integer >= 1 (cells), got {value!r}")
    return int(value)


def _check_unrotated(q: Any) -> None:
    """Refuse a rotated origin; any identity quaternion (w = ±1 after normalising) is fine."""
    x, y, z, w = (_finite_field(f"info.origin.orientation.{n}", getattr(q, n)) for n in "xyzw")
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if norm == 0.0:
        # All zeros: an unset quaternion, which Nav2's map server never publishes but
        # hand-built messages do; it carries no rotation.
        return
    if abs(abs(w) / norm - 1.0) > 1e-9:
        yaw = math.atan2(2.0 * (w * z + x * y), w * w + x * x - y * y - z * z)
        raise MapFormatError(
            f"info.origin.orientation must be the identity (clearnav does not support rotated "
            f"maps), got (x={x!r}, y={y!r}, z={z!r}, w={w!r}), a yaw of {yaw!r} rad"
        )


def _data_array(data: object) -> NDArray[np.int8]:
    """``data`` as a 1-D int8 array, without a copy when it is a byte buffer."""
    if isinstance(data, np.ndarray):
        if data.dtype == np.int8:
            return data.reshape(-1)
        return _integers(data)
    try:
        view = memoryview(data)  # type: ignore[arg-type]  # anything with the buffer protocol
    except TypeError:
        return _integers(data)
    if view.itemsize == 1:
        return np.frombuffer(view, dtype=np.int8)
    return _integers(np.asarray(view))


def _integers(data: object) -> NDArray[np.int8]:
    """A list or wider array: check its range before narrowing it to int8."""
    arr = np.asarray(data)
    if arr.size == 0:
        return np.empty(0, dtype=np.int8)
    if not np.issubdtype(arr.dtype, np.integer):
        raise MapFormatError(f"data must hold integers in -1..100, got dtype {arr.dtype}")
    arr = arr.reshape(-1)
    lo, hi = int(arr.min()), int(arr.max())
    if lo < _ROS_MIN or hi > _ROS_MAX:
        bad = lo if lo < _ROS_MIN else hi
        k = int(np.argmax(arr == bad))
        raise MapFormatError(
            f"data values must lie in -1..100 (nav_msgs/OccupancyGrid), got data[{k}] = {bad}"
        )
    return arr.astype(np.int8)
