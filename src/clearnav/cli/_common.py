"""Pieces shared by the CLI commands: exit codes, error reporting, JSON output."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

from clearnav._memory import PYTHON_OVERRIDE, MemoryLimit, memory_limit
from clearnav._progress import ProgressCallback, Stages
from clearnav.errors import MemoryLimitError, ParameterError

if TYPE_CHECKING:
    from clearnav.grid.zones import Zones

EXIT_OK = 0
EXIT_NO_PATH = 1
EXIT_BAD_INPUT = 2


class UsageError(Exception):
    """A command-line request that makes no sense (exit code 2)."""


def fail(message: str) -> int:
    """Print ``clearnav: error: message`` to stderr and return the bad-input code."""
    print(f"clearnav: error: {message}", file=sys.stderr)
    return EXIT_BAD_INPUT


JSON_DIGITS = 12
"""Significant digits of a JSON float: enough for any metre or cell figure, and no
binary noise (0.05 * 12 prints as 0.6, not 0.6000000000000001)."""


def json_safe(value: Any, digits: int | None = None) -> Any:
    """Replace non-finite floats by None so the output is strict JSON.

    With ``digits``, finite floats are also rounded to that many significant digits.
    """
    if isinstance(value, float):
        if not math.isfinite(value):
            return None
        return value if digits is None else float(f"{value:.{digits}g}")
    if isinstance(value, dict):
        return {k: json_safe(v, digits) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v, digits) for v in value]
    return value


def print_json(obj: Any) -> None:
    """One strict JSON document on stdout, floats to :data:`JSON_DIGITS` digits."""
    print(json.dumps(json_safe(obj, JSON_DIGITS), allow_nan=False))


def output_file(flag: str, path: Path | None) -> Path | None:
    """Check an output file's folder before any work: it must exist and be writable.

    One rule for every output flag: the file or folder named is created, the folder
    it goes in must already exist (as with ``--plot DIR`` of the benches).
    """
    if path is None:
        return None
    if not path.parent.is_dir():
        raise UsageError(f"{flag} folder {str(path.parent)!r} does not exist")
    if not os.access(path.parent, os.W_OK):
        raise UsageError(f"{flag} folder {str(path.parent)!r} is not writable")
    return path


def plot_dir(path: Path | None) -> Path | None:
    """Create the ``--plot`` folder (its parent must exist) and check it; UsageError if unusable."""
    if path is None:
        return None
    if not path.parent.is_dir():
        raise UsageError(
            f"--plot: the folder {str(path.parent)!r} to create {path.name!r} in does not exist"
        )
    try:
        path.mkdir(exist_ok=True)
    except OSError as exc:
        raise UsageError(
            f"--plot: cannot create plot folder {str(path)!r}: {exc.strerror}"
        ) from None
    if not os.access(path, os.W_OK):
        raise UsageError(f"--plot: plot folder {str(path)!r} is not writable")
    return path


def add_quiet_flag(p: Any) -> None:
    """``--quiet``: no progress line (drawn on stderr, and only when it is a terminal)."""
    p.add_argument(
        "--quiet", "-q", action="store_true",
        help="draw no progress line on stderr (it is drawn only on a terminal)",
    )  # fmt: skip


CLI_OVERRIDE = "--max-memory GB to allow more, or --no-memory-check"


def _gigabytes(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of GB, got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number of GB > 0, got {text!r}")
    return value


def add_memory_flags(p: Any) -> None:
    """``--max-memory GB`` and ``--no-memory-check``: the limit of the memory guard."""
    group = p.add_mutually_exclusive_group()
    group.add_argument(
        "--max-memory", type=_gigabytes, default=None, metavar="GB",
        help="refuse work estimated to need more than GB gigabytes (10^9 bytes) before "
        "starting it [GB] (default: the memory available now, MemAvailable)",
    )  # fmt: skip
    group.add_argument(
        "--no-memory-check", action="store_true",
        help="start however much memory the work is estimated to need (the system may "
        "then kill it)",
    )  # fmt: skip


def memory_limit_of(args: Any) -> MemoryLimit:
    """The limit the memory flags ask for, in bytes (None: no check)."""
    if getattr(args, "no_memory_check", False):
        return None
    gb = getattr(args, "max_memory", None)
    return "available" if gb is None else gb * 1e9


@contextmanager
def memory_policy(args: Any) -> Iterator[None]:
    """Run the block under the flags' memory limit; a refusal names the flags, not the API."""
    try:
        with memory_limit(memory_limit_of(args)):
            yield
    except MemoryLimitError as exc:
        if getattr(args, "max_memory", None) is not None:
            hint = "a larger --max-memory, or --no-memory-check"
        else:
            hint = CLI_OVERRIDE
        raise MemoryLimitError(
            str(exc).replace(PYTHON_OVERRIDE, hint).replace("(memory_limit)", "(--max-memory)"),
            needed_bytes=exc.needed_bytes,
            limit_bytes=exc.limit_bytes,
        ) from None


# Commands quicker than this draw no progress at all, seconds.
PROGRESS_DELAY_S = 1.0


def plan_stages(args: Any) -> Stages:
    """The progress lines of a planning command: on a terminal, after a second, unless --quiet."""
    return Stages(quiet=bool(getattr(args, "quiet", False)), delay_s=PROGRESS_DELAY_S)


def stage_callback(stages: Stages | None, label: str, unit: str) -> ProgressCallback | None:
    """A new stage's callback, or None when nothing can be drawn (the library then skips
    the work of reporting: no pieces, no ticker thread)."""
    if stages is None or not stages.enabled:
        return None
    return stages.stage(label, unit)


def add_map_flags(p: Any) -> None:
    """``--resolution`` and ``--origin`` for map formats that carry neither."""
    p.add_argument(
        "--resolution", type=float, default=None, metavar="M",
        help="metres per cell of a MovingAI .map, .npy or image map, which carry none "
        "[m] (default: 1, said in the output); not for map_server YAML or scenarios",
    )  # fmt: skip
    p.add_argument(
        "--origin", type=float, nargs=2, default=None, metavar=("X", "Y"),
        help="world position of the outer corner of cell (0, 0) for the same formats "
        "[m] (default: 0 0)",
    )  # fmt: skip


def load_named_map(spec: str, args: Any) -> Any:
    """One of a bench's maps with ``--resolution``/``--origin``, its errors naming the map."""
    from clearnav.maps import load_map

    origin = None if args.origin is None else (args.origin[0], args.origin[1])
    try:
        return load_map(spec, resolution_m=args.resolution, origin_m=origin)
    except ParameterError as exc:
        raise UsageError(f"{spec}: {exc}") from None


def load_map_of(args: Any) -> tuple[Any, str]:
    """The map named by ``args.map`` with ``--resolution``/``--origin``, and where its
    resolution came from (for the text output)."""
    from clearnav.maps import load_map

    spec = str(args.map)
    resolution = getattr(args, "resolution", None)
    origin = getattr(args, "origin", None)
    try:
        grid = load_map(spec, resolution_m=resolution,
                        origin_m=None if origin is None else (origin[0], origin[1]))  # fmt: skip
    except ParameterError as exc:
        message = str(exc)
        for name, flag in (("resolution_m and origin_m", "--resolution and --origin"),
                           ("resolution_m", "--resolution"), ("origin x", "--origin X"),
                           ("origin y", "--origin Y")):  # fmt: skip
            message = message.replace(name, flag)
        raise UsageError(message) from None
    if spec.startswith("scenario:"):
        source = "built-in scenario"
    elif spec.lower().endswith((".yaml", ".yml")):
        source = "from the map's YAML"
    elif resolution is not None:
        source = "from --resolution"
    else:
        source = "default: the format carries none, pass --resolution"
    return grid, source


def add_cluster_flags(p: Any) -> None:
    """``--scheduler ADDRESS`` and ``--workers N``: run on a Dask cluster (``clearnav batch``'s)."""
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="run on this Dask scheduler (tcp://host:8786), as clearnav batch does")  # fmt: skip
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="run on a local Dask cluster of N worker processes on 127.0.0.1")  # fmt: skip


def cluster_of(args: Any) -> dict[str, Any] | None:
    """The ``scheduler``/``workers`` keywords of a bench run on a cluster, or None (here)."""
    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers must be a positive integer, got {args.workers}")
    if args.scheduler is None and args.workers is None:
        return None
    try:
        import distributed  # noqa: F401
    except ImportError:  # pragma: no cover - the extra is part of every install here
        raise UsageError("--scheduler and --workers need the batch extra "
                         "(pip install clearnav[batch])") from None  # fmt: skip
    return {"scheduler": args.scheduler, "workers": args.workers}


def add_zone_flags(p: Any) -> None:
    """``--zones FILE`` (repeatable) and ``--zone-filter-info FILE`` for Nav2 masks."""
    group = p.add_argument_group("keep-out and speed zones")
    group.add_argument(
        "--zones", action="append", type=Path, default=None, metavar="FILE",
        help="keep-out and speed zones in the map frame: a YAML zone layer, GeoJSON, or a Nav2 "
        "costmap-filter mask YAML (repeatable; the zones add up). Keep-out cells are blocked "
        "like walls, with the robot's floor around them; speed zones cap the simulated speed",
    )  # fmt: skip
    group.add_argument(
        "--zone-filter-info", action="append", type=Path, default=None, metavar="FILE",
        help="the CostmapFilterInfo of a Nav2 mask among --zones (a costmap_filter_info_server "
        "parameter file or {type, base, multiplier}); one per mask, in the order of the masks; "
        "a mask without one is a keep-out mask (type 0)",
    )  # fmt: skip


def _is_mask(path: Path) -> bool:
    """Whether a zone file is a Nav2 mask YAML (a ``map_server`` YAML with an ``image``)."""
    if path.suffix.lower() not in (".yaml", ".yml"):
        return False
    import yaml

    try:
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, yaml.YAMLError):
        return False  # load_zones gives the error that names the file and the rule
    return isinstance(doc, dict) and "image" in doc


def zones_of(args: Any) -> Zones | None:
    """The :class:`~clearnav.grid.Zones` of ``--zones`` (None without the flag).

    Raises
    ------
    UsageError
        More ``--zone-filter-info`` files than masks among ``--zones``.
    MapFormatError
        A zone file is missing or malformed (the message names the file and the rule).
    """
    from clearnav.maps import load_zones

    files: list[Path] = list(getattr(args, "zones", None) or [])
    infos: list[Path] = list(getattr(args, "zone_filter_info", None) or [])
    if not files and not getattr(args, "zone_layers", None):
        if infos:
            raise UsageError("--zone-filter-info needs a Nav2 mask given with --zones")
        return None
    masks = [f for f in files if _is_mask(f)]
    if len(infos) > len(masks):
        raise UsageError(
            f"{len(infos)} --zone-filter-info files for {len(masks)} Nav2 mask(s) among --zones: "
            "give one per mask, in the order of the masks"
        )
    paired = dict(zip(masks, infos, strict=False))
    # Zones already read (the workbench's, from its request), then the files'.
    layers: list[Zones] = list(getattr(args, "zone_layers", None) or ())
    layers += [load_zones(f, filter_info=paired.get(f)) for f in files]
    zones: Zones | None = None
    for z in layers:
        zones = z if zones is None else zones.merged(z)
    return zones


def single_map_zones(args: Any) -> Zones | None:
    """``--zones`` of a command that takes several maps: they lie in one map's frame, so one MAP."""
    zones = zones_of(args)
    if zones is not None and len(args.maps) != 1:
        raise UsageError(
            f"--zones lie in one map's frame: give one MAP with them, got {len(args.maps)} maps"
        )
    return zones


def zones_json(zones: Zones | None) -> list[dict[str, Any]]:
    """The zones used, one entry each: name, kind, caps and a polygon's rings (``[]`` for none).

    A polygon zone carries ``polygon`` (its outline, ``[[x, y], ...]`` metres) and
    ``holes``; a mask carries whether it keeps out and whether it caps.
    """
    if zones is None:
        return []

    def rings(z: Any) -> dict[str, Any]:
        p = z.polygon
        return {"polygon": p.exterior.tolist(), "holes": [h.tolist() for h in p.holes]}

    out: list[dict[str, Any]] = [{"name": z.name, "kind": "keepout", **rings(z)}
                                 for z in zones.keepout]  # fmt: skip
    out += [{"name": z.name, "kind": "speed", "max_speed_m_s": z.max_speed_m_s,
             "speed_percent": z.speed_percent, **rings(z)} for z in zones.speed]  # fmt: skip
    out += [{"name": m.name, "kind": "mask", "keepout": m.has_keepout,
             "speed": m.has_speed_caps} for m in zones.masks]  # fmt: skip
    return out


def zones_text(zones: Zones | None) -> str:
    """One line naming the zones used (empty for none)."""
    if zones is None:
        return ""
    parts = [f"{e['kind']} {e['name'] or '(unnamed)'}" for e in zones_json(zones)]
    return "  zones: " + ", ".join(parts)
