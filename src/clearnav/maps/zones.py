"""Zone files: polygon layers (YAML, GeoJSON) and Nav2 costmap-filter masks.

Three formats, all read into :class:`~clearnav.grid.zones.Zones` (the formats,
with a complete example of each, are in ``docs/zones.md``):

* a YAML layer: ``keepout:`` and ``speed:`` lists of polygons in map-frame metres;
* GeoJSON: a FeatureCollection of Polygon/MultiPolygon features (holes are
  interior rings) whose ``properties`` say ``type: keepout`` or ``type: speed``
  with ``max_speed_m_s`` and/or ``speed_percent``; coordinates are map-frame
  metres, not longitude/latitude;
* a Nav2 costmap-filter mask: a ``map_server`` YAML + image read exactly as
  :mod:`clearnav.maps.rosmap` reads maps, plus the ``CostmapFilterInfo`` (the
  ``costmap_filter_info_server`` parameters ``type``, ``base``, ``multiplier``).

How a mask becomes zones follows ``nav2_costmap_2d`` (``keepout_filter.cpp``,
``speed_filter.cpp``, ``filter_values.hpp``):

* The image becomes ``nav_msgs/OccupancyGrid`` values 0..100 and -1 under the
  YAML's mode, thresholds and ``negate`` (``map_io.cpp``).
* Type 0, keep-out: the KeepoutFilter turns value ``v`` into the cost
  ``round(v · 254 / 100)`` and -1 into "no information", which it skips. Only
  ``v = 100`` reaches the lethal cost 254; 1..99 are costs below the inscribed
  cost (253) that Nav2's planners may cross. So a cell is keep-out exactly when
  its value is 100; lower values are not zones here. Nav2 wants ``base = 0`` and
  ``multiplier = 1`` for keep-out and complains otherwise; this reader refuses
  other values.
* Types 1 (percent of the maximum speed) and 2 (m/s), speed: value 0 means no
  limit and -1 is invalid for the filter (Nav2 logs an error and keeps its last
  limit; here: no cap). Values 1..100 give ``limit = v · multiplier + base``
  with ``base`` and ``multiplier`` rounded to float32, as the
  ``CostmapFilterInfo`` message carries them. A percent outside [0, 100] or a
  negative m/s limit is replaced by "no limit", as in Nav2, and so is a limit
  of exactly 0 (Nav2's ``NO_SPEED_LIMIT`` value, which its controllers read as
  no limit).

The mask keeps its own resolution and origin; :func:`~clearnav.grid.zones.keepout_mask`
and :func:`~clearnav.grid.zones.speed_limit_map` lay it on a grid by overlap, which
copies it cell for cell when the geometries match.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import NDArray

from clearnav.errors import MapError, MapFormatError
from clearnav.grid.zones import KeepoutZone, Polygon, SpeedZone, ZoneMask, Zones
from clearnav.maps.rosmap import read_rosmap_values

__all__ = [
    "FILTER_TYPES",
    "CostmapFilterInfo",
    "filter_mask_zones",
    "load_zones",
    "read_costmap_filter",
    "read_filter_info",
]

# nav2_costmap_2d filter_values.hpp: KEEPOUT_FILTER, SPEED_FILTER_PERCENT, SPEED_FILTER_ABSOLUTE.
KEEPOUT_FILTER = 0
SPEED_FILTER_PERCENT = 1
SPEED_FILTER_ABSOLUTE = 2
BINARY_FILTER = 3
FILTER_TYPES: tuple[int, ...] = (KEEPOUT_FILTER, SPEED_FILTER_PERCENT, SPEED_FILTER_ABSOLUTE)
# costmap_filter_info_server's parameter defaults.
_BASE_DEFAULT = 0.0
_MULTIPLIER_DEFAULT = 1.0
_OCC_OCCUPIED = 100

_ZONE_KEYS = {"keepout": {"name", "polygon", "holes"}}
_ZONE_KEYS["speed"] = _ZONE_KEYS["keepout"] | {"max_speed_m_s", "speed_percent"}
_LAYER_KEYS = {"frame", "keepout", "speed"}
_GEOJSON_SUFFIXES = (".geojson", ".json")
_YAML_SUFFIXES = (".yaml", ".yml")


@dataclass(frozen=True, kw_only=True)
class CostmapFilterInfo:
    """What Nav2's ``nav2_msgs/CostmapFilterInfo`` says about a mask.

    Attributes
    ----------
    type : int
        0 keep-out, 1 speed limit in percent of the maximum, 2 speed limit in m/s.
    base, multiplier : float
        ``filter value = base + multiplier · mask value`` (speed filters); keep-out
        requires the defaults 0 and 1.
    """

    type: int = KEEPOUT_FILTER
    base: float = _BASE_DEFAULT
    multiplier: float = _MULTIPLIER_DEFAULT

    def __post_init__(self) -> None:
        if isinstance(self.type, bool) or not isinstance(self.type, int):
            raise MapError(f"filter type must be an integer 0, 1 or 2, got {self.type!r}")
        if self.type == BINARY_FILTER:
            raise MapError(
                "filter type 3 is Nav2's binary filter, which toggles parameters and holds "
                "no zones; use 0 (keep-out), 1 (speed %) or 2 (speed m/s)"
            )
        if self.type not in FILTER_TYPES:
            raise MapError(
                f"filter type must be 0 (keep-out), 1 (speed %) or 2 (speed m/s), got {self.type}"
            )
        for name in ("base", "multiplier"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise MapError(f"{name} must be a number, got {value!r}")
            if not math.isfinite(value):
                raise MapError(f"{name} must be a finite number, got {value!r}")
            object.__setattr__(self, name, float(value))
        if self.type == KEEPOUT_FILTER and (
            self.base != _BASE_DEFAULT or self.multiplier != _MULTIPLIER_DEFAULT
        ):
            raise MapError(
                f"a keep-out filter (type 0) uses the mask values as they are: base must be 0 "
                f"and multiplier 1 (Nav2 requires it too), got base={self.base!r}, "
                f"multiplier={self.multiplier!r}"
            )


# -- small checks --------------------------------------------------------------------
def _is_number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _read_text(path: Path, what: str) -> str:
    if not path.is_file():
        raise MapFormatError(f"{what} {path} does not exist or is not a file")
    try:
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise MapFormatError(f"{what} {path} cannot be read: {exc}") from None


def _load_yaml(path: Path, what: str) -> Any:
    text = _read_text(path, what)
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise MapFormatError(f"{path}: malformed YAML: {exc}") from None


def _ring(path: Path, key: str, value: object, *, allow_z: bool) -> list[list[float]]:
    """A ring as given in a file: a list of [x, y] (GeoJSON: [x, y] or [x, y, z])."""
    if not isinstance(value, list) or not value:
        raise MapFormatError(f"{path}: {key} must be a non-empty list of [x, y] points")
    out = []
    sizes = "2 or 3" if allow_z else "2"
    for n, point in enumerate(value):
        ok_len = isinstance(point, list) and (len(point) == 2 or (allow_z and len(point) == 3))
        if not ok_len or not all(_is_number(c) for c in point):
            raise MapFormatError(
                f"{path}: {key}[{n}] must be a list of {sizes} numbers [x, y], got {point!r}"
            )
        if not all(math.isfinite(float(c)) for c in point):
            raise MapFormatError(f"{path}: {key}[{n}] has a NaN or infinite coordinate: {point!r}")
        out.append([float(point[0]), float(point[1])])
    return out


def _polygon(
    path: Path, keys: tuple[str, str], exterior: object, holes: object, *, allow_z: bool
) -> Polygon:
    """A polygon from its rings; ``keys`` name the outer ring and the prefix of holes."""
    outer_key, hole_key = keys
    outer = _ring(path, outer_key, exterior, allow_z=allow_z)
    if holes is None:
        holes = []
    if not isinstance(holes, list):
        raise MapFormatError(f"{path}: {hole_key} must be a list of rings, got {holes!r}")
    offset = 1 if allow_z else 0  # GeoJSON numbers holes after the outer ring
    inner = [
        _ring(path, f"{hole_key}[{k + offset}]", h, allow_z=allow_z) for k, h in enumerate(holes)
    ]
    try:
        return Polygon(np.array(outer), holes=tuple(np.array(h) for h in inner))
    except MapError as exc:
        raise MapFormatError(f"{path}: {outer_key}: {exc}") from None


def _zone(path: Path, key: str, kind: str, polygon: Polygon, props: Mapping[str, Any]) -> Any:
    name = props.get("name", "")
    if name is None:
        name = ""
    if not isinstance(name, str):
        raise MapFormatError(f"{path}: {key}.name must be a string, got {name!r}")
    try:
        if kind == "keepout":
            for cap in ("max_speed_m_s", "speed_percent"):
                if cap in props:
                    raise MapFormatError(
                        f"{path}: {key}: a keep-out zone takes no {cap}; make it a speed zone"
                    )
            return KeepoutZone(polygon, name=name)
        caps = {}
        for cap in ("max_speed_m_s", "speed_percent"):
            value = props.get(cap)
            if value is not None and not _is_number(value):
                raise MapFormatError(f"{path}: {key}.{cap} must be a number, got {value!r}")
            caps[cap] = None if value is None else float(value)
        return SpeedZone(polygon, name=name, **caps)
    except MapFormatError:
        raise
    except MapError as exc:
        raise MapFormatError(f"{path}: {key}: {exc}") from None


def _frame(path: Path, doc: Mapping[str, Any]) -> None:
    frame = doc.get("frame", "map")
    if frame != "map":
        raise MapFormatError(
            f"{path}: key 'frame' must be 'map' (zones are given in the map frame), got {frame!r}"
        )


def _nonempty(path: Path, zones: Zones) -> Zones:
    if zones.is_empty:
        raise MapFormatError(f"{path}: the file holds no zones")
    return zones


# -- YAML polygon layers -------------------------------------------------------------
def _read_yaml_layer(path: Path, doc: dict[Any, Any]) -> Zones:
    unknown = set(doc) - _LAYER_KEYS
    if unknown:
        raise MapFormatError(
            f"{path}: unknown key(s) {sorted(map(str, unknown))}; a zone layer has "
            f"'frame', 'keepout' and 'speed'"
        )
    _frame(path, doc)
    found: dict[str, list[Any]] = {"keepout": [], "speed": []}
    for kind in ("keepout", "speed"):
        entries = doc.get(kind, [])
        if entries is None:
            entries = []
        if not isinstance(entries, list):
            raise MapFormatError(f"{path}: key '{kind}' must be a list of zones, got {entries!r}")
        for n, entry in enumerate(entries):
            key = f"{kind}[{n}]"
            if not isinstance(entry, dict):
                raise MapFormatError(f"{path}: {key} must be a mapping with a 'polygon' key")
            extra = set(entry) - _ZONE_KEYS[kind]
            if extra:
                raise MapFormatError(
                    f"{path}: {key} has unknown key(s) {sorted(map(str, extra))}; allowed: "
                    f"{sorted(_ZONE_KEYS[kind])}"
                )
            if "polygon" not in entry:
                raise MapFormatError(f"{path}: {key} is missing the required key 'polygon'")
            polygon = _polygon(
                path,
                (f"{key}.polygon", f"{key}.holes"),
                entry["polygon"],
                entry.get("holes"),
                allow_z=False,
            )
            found[kind].append(_zone(path, key, kind, polygon, entry))
    return _nonempty(
        path, Zones(keepout=tuple(found["keepout"]), speed=tuple(found["speed"]), name=path.stem)
    )


# -- GeoJSON -------------------------------------------------------------------------
def _no_constant(name: str) -> float:
    raise ValueError(f"{name} is not a number GeoJSON allows")


def _read_geojson(path: Path) -> Zones:
    text = _read_text(path, "zone file")
    try:
        doc = json.loads(text, parse_constant=_no_constant)
    except ValueError as exc:
        raise MapFormatError(f"{path}: malformed JSON: {exc}") from None
    if not isinstance(doc, dict) or doc.get("type") not in ("FeatureCollection", "Feature"):
        got = doc.get("type") if isinstance(doc, dict) else type(doc).__name__
        raise MapFormatError(
            f"{path}: a GeoJSON zone file must be a FeatureCollection (or one Feature), got {got!r}"
        )
    _frame(path, doc)
    features: object = [doc] if doc["type"] == "Feature" else doc.get("features")
    if not isinstance(features, list):
        raise MapFormatError(f"{path}: key 'features' must be a list of Feature objects")
    keepout: list[KeepoutZone] = []
    speed: list[SpeedZone] = []
    for n, feature in enumerate(features):
        key = f"features[{n}]"
        if not isinstance(feature, dict) or feature.get("type") != "Feature":
            raise MapFormatError(f"{path}: {key} must be a GeoJSON Feature")
        props = feature.get("properties")
        if not isinstance(props, dict):
            raise MapFormatError(
                f"{path}: {key}.properties must be an object with 'type': 'keepout' or 'speed'"
            )
        kind = props.get("type")
        if kind not in ("keepout", "speed"):
            raise MapFormatError(
                f"{path}: {key}.properties.type must be 'keepout' or 'speed', got {kind!r}"
            )
        props = dict(props)
        if "name" not in props and isinstance(feature.get("id"), str | int):
            props["name"] = str(feature["id"])
        geometry = feature.get("geometry")
        if not isinstance(geometry, dict):
            raise MapFormatError(f"{path}: {key}.geometry must be a Polygon or MultiPolygon")
        gtype = geometry.get("type")
        coords = geometry.get("coordinates")
        if gtype == "Polygon":
            polygons = [coords]
        elif gtype == "MultiPolygon":
            if not isinstance(coords, list) or not coords:
                raise MapFormatError(
                    f"{path}: {key}.geometry.coordinates must be a non-empty list of polygons"
                )
            polygons = coords
        else:
            raise MapFormatError(
                f"{path}: {key}.geometry.type must be 'Polygon' or 'MultiPolygon', got {gtype!r}"
            )
        for m, rings in enumerate(polygons):
            where = f"{key}.geometry.coordinates" + (f"[{m}]" if gtype == "MultiPolygon" else "")
            if not isinstance(rings, list) or not rings:
                raise MapFormatError(f"{path}: {where} must be a non-empty list of rings")
            polygon = _polygon(
                path, (f"{where}[0]", where), rings[0], list(rings[1:]), allow_z=True
            )
            zone = _zone(path, f"{key}.properties", kind, polygon, props)
            (keepout if kind == "keepout" else speed).append(zone)
    return _nonempty(path, Zones(keepout=tuple(keepout), speed=tuple(speed), name=path.stem))


# -- Nav2 costmap-filter masks -------------------------------------------------------
def _find_info_params(doc: Any) -> Mapping[str, Any] | None:
    """The parameters of a costmap_filter_info_server in a ROS 2 parameter file."""
    if not isinstance(doc, dict):
        return None
    if "ros__parameters" in doc and isinstance(doc["ros__parameters"], dict):
        params = doc["ros__parameters"]
        return params if {"type", "base", "multiplier", "mask_topic"} & set(params) else None
    named = doc.get("costmap_filter_info_server")
    found = _find_info_params(named) if named is not None else None
    if found is not None:
        return found
    hits = [p for v in doc.values() if (p := _find_info_params(v)) is not None]
    return hits[0] if len(hits) == 1 else None


def read_filter_info(path: str | os.PathLike[str]) -> CostmapFilterInfo:
    """Read the ``CostmapFilterInfo`` of a mask from a YAML file.

    Parameters
    ----------
    path : path-like
        Either a ROS 2 parameter file holding a ``costmap_filter_info_server``
        node's ``ros__parameters`` (as in Nav2's tutorials, alongside other
        nodes), or a plain mapping with ``type`` and optionally ``base`` and
        ``multiplier``. Missing keys take the server's defaults: type 0, base 0,
        multiplier 1.

    Returns
    -------
    CostmapFilterInfo
        The filter type, base and multiplier.

    Raises
    ------
    MapFormatError
        The file is missing or malformed, holds no (or several) filter info
        servers, or a value breaks its rule (type not 0/1/2, base or multiplier
        not finite, keep-out with other than base 0 and multiplier 1).
    """
    p = Path(path)
    doc = _load_yaml(p, "filter info file")
    params = _find_info_params(doc)
    if params is None:
        if isinstance(doc, dict) and {"type", "base", "multiplier"} & set(doc):
            params = doc
        else:
            raise MapFormatError(
                f"{p}: no costmap filter info found: expected a 'costmap_filter_info_server' "
                f"node's ros__parameters, or a mapping with 'type', 'base', 'multiplier'"
            )
    try:
        return CostmapFilterInfo(
            type=params.get("type", KEEPOUT_FILTER),
            base=params.get("base", _BASE_DEFAULT),
            multiplier=params.get("multiplier", _MULTIPLIER_DEFAULT),
        )
    except MapError as exc:
        raise MapFormatError(f"{p}: {exc}") from None


def _speed_caps(
    values: NDArray[np.int8], info: CostmapFilterInfo
) -> tuple[NDArray[np.float64], bool]:
    """Per-cell caps (inf = none) and whether they are percent, as Nav2's SpeedFilter."""
    base = float(np.float32(info.base))
    multiplier = float(np.float32(info.multiplier))
    data = values.astype(np.float64)
    limit = data * multiplier + base
    percent = info.type == SPEED_FILTER_PERCENT
    valid = (values >= 1) & (limit > 0.0)
    if percent:
        valid &= limit <= 100.0
    return np.where(valid, limit, np.inf), percent


def read_costmap_filter(
    mask_yaml: str | os.PathLike[str],
    info: CostmapFilterInfo | str | os.PathLike[str] | None = None,
) -> Zones:
    """Read a Nav2 costmap-filter mask (``map_server`` YAML + image) as zones.

    Parameters
    ----------
    mask_yaml : path-like
        The mask's ``map_server`` YAML (image, resolution, origin, mode, negate,
        thresholds), read exactly as :func:`~clearnav.maps.read_rosmap_values` reads maps.
    info : CostmapFilterInfo or path-like, optional
        The filter's type, base and multiplier, or a YAML file to read them from
        (:func:`read_filter_info`). Default: the costmap_filter_info_server's own
        defaults, type 0 (keep-out), base 0, multiplier 1.

    Returns
    -------
    Zones
        One :class:`~clearnav.grid.zones.ZoneMask` with the mask's resolution and
        origin: keep-out where the value is 100 (type 0), or per-cell caps from
        ``base + multiplier · value`` (types 1 and 2), as described in the
        module docstring.

    Raises
    ------
    MapFormatError
        The YAML or image is missing or malformed (naming the file and key), the
        origin has a yaw (Nav2 masks cannot rotate), or ``info`` is invalid.
    """
    path = Path(mask_yaml)
    if info is None:
        info = CostmapFilterInfo()
    elif not isinstance(info, CostmapFilterInfo):
        info = read_filter_info(info)
    values, meta = read_rosmap_values(path)
    if meta.origin_yaw_rad != 0.0:
        raise MapFormatError(
            f"{path}: key 'origin' must have yaw 0 (Nav2's costmaps do not rotate masks), "
            f"got {meta.origin_yaw_rad!r}"
        )
    return filter_mask_zones(values, info, resolution_m=meta.resolution_m,
                             origin_x_m=meta.origin_x_m, origin_y_m=meta.origin_y_m,
                             name=path.stem)  # fmt: skip


def filter_mask_zones(
    values: NDArray[np.int8],
    info: CostmapFilterInfo | None = None,
    *,
    resolution_m: float,
    origin_x_m: float,
    origin_y_m: float,
    name: str = "",
) -> Zones:
    """A costmap-filter mask's values as zones, as Nav2's KeepoutFilter and SpeedFilter read them.

    Parameters
    ----------
    values : (H, W) int8 array
        The mask, ``[y, x]``, row y = 0 at ``origin_y_m``: nav_msgs values -1..100
        (from an image, :func:`~clearnav.maps.read_rosmap_values`, or a message,
        :func:`~clearnav.messages.msg_to_mask_values`).
    info : CostmapFilterInfo, optional
        The filter's type, base and multiplier; default keep-out (type 0).
    resolution_m, origin_x_m, origin_y_m : float
        Where the mask lies in the map frame.
    name : str
        The zones' name.

    Returns
    -------
    Zones
        One :class:`~clearnav.grid.zones.ZoneMask`: keep-out where the value is 100
        (type 0), or per-cell caps from ``base + multiplier · value`` (types 1
        and 2; a value below 1, or a limit at or below 0 or above 100 %, caps
        nothing).

    Examples
    --------
    >>> v = np.array([[0, 50, 100]], dtype=np.int8)
    >>> z = filter_mask_zones(v, CostmapFilterInfo(type=1), resolution_m=1.0, origin_x_m=0.0,
    ...                       origin_y_m=0.0)
    >>> z.masks[0].speed_cap_percent.tolist()
    [[inf, 50.0, 100.0]]
    """
    info = CostmapFilterInfo() if info is None else info
    shape = values.shape
    no_caps = np.full(shape, np.inf)
    if info.type == KEEPOUT_FILTER:
        mask = ZoneMask(keepout=values == _OCC_OCCUPIED, resolution_m=resolution_m,
                        origin_x_m=origin_x_m, origin_y_m=origin_y_m, name=name)  # fmt: skip
    else:
        caps, percent = _speed_caps(values, info)
        mask = ZoneMask(
            keepout=np.zeros(shape, dtype=bool),
            speed_cap_m_s=no_caps if percent else caps,
            speed_cap_percent=caps if percent else no_caps,
            resolution_m=resolution_m,
            origin_x_m=origin_x_m,
            origin_y_m=origin_y_m,
            name=name,
        )
    return Zones(masks=(mask,), name=name)


def load_zones(
    path: str | os.PathLike[str],
    *,
    filter_info: CostmapFilterInfo | str | os.PathLike[str] | None = None,
) -> Zones:
    """Read a zone file: a YAML layer, GeoJSON, or a Nav2 costmap-filter mask.

    Parameters
    ----------
    path : path-like
        ``.geojson``/``.json``: GeoJSON. ``.yaml``/``.yml``: a ``map_server``
        mask YAML when it has an ``image`` key, else a zone layer (``frame``,
        ``keepout``, ``speed``).
    filter_info : CostmapFilterInfo or path-like, optional
        For a mask only: its filter info (see :func:`read_costmap_filter`;
        default keep-out).

    Returns
    -------
    Zones
        The zones, named after the file's stem.

    Raises
    ------
    MapFormatError
        The file is missing, of an unknown type, malformed, holds no zones, or
        breaks a rule (the message names the file, the key and the rule);
        ``filter_info`` given for a file that is not a mask.

    Examples
    --------
    >>> import tempfile
    >>> text = "keepout:\\n  - name: dock\\n    polygon: [[0, 0], [2, 0], [2, 1]]\\n"
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     file = Path(tmp) / "zones.yaml"
    ...     _ = file.write_text(text)
    ...     zones = load_zones(file)
    >>> zones.keepout[0].name, zones.keepout[0].polygon.area_m2
    ('dock', 1.0)
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix in _GEOJSON_SUFFIXES:
        zones = _read_geojson(p)
    elif suffix in _YAML_SUFFIXES:
        doc = _load_yaml(p, "zone file")
        if not isinstance(doc, dict):
            raise MapFormatError(
                f"{p}: a zone file must be a mapping ('keepout', 'speed' lists, or a mask's "
                f"'image', 'resolution', 'origin'), got {type(doc).__name__}"
            )
        if "image" in doc:
            return read_costmap_filter(p, filter_info)
        zones = _read_yaml_layer(p, doc)
    else:
        raise MapFormatError(
            f"zone file {p}: unknown type {p.suffix!r}; expected .yaml/.yml (a zone layer or "
            f"a Nav2 mask) or .geojson/.json"
        )
    if filter_info is not None:
        raise MapFormatError(f"{p}: filter_info applies to Nav2 masks only, and this is not one")
    return zones
