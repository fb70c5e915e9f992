"""What a batch run plans: its maps, its queries, its planner configurations, as tasks.

A spec is a YAML mapping::

    maps:                          # files, folders (every map file in them), globs,
      - ../shared/data/movingai/*.map    # built-in scenarios (scenario:NAME)
      - scenario:corridor
    queries:                       # one of:
      scen: auto                   #   the MovingAI .scen files next to each map
      # scen: [a.scen, dir/*.scen] #   these .scen files (each names its map)
      # file: queries.csv          #   a CSV or Parquet table: map, start_x, start_y,
      #                            #   goal_x, goal_y [, query_id]
      # random: {count: 100, seed: 33, min_distance_m: 3.0, robot_radius: 0.2}
    configurations:                # parameter sets in the schema's public names
      - {id: astar, planner: astar, robot_radius: 0, safety_margin: 0}
      - {id: clr-8, planner: clearance-astar, lambda: 8}
      - {id: clr, lambda: [2, 8, 32]}   # a list sweeps: clr-lambda2, clr-lambda8, ...
    chunk_size: 256                # queries per task (default 256)
    paths: false                   # also store every path (two list columns)

Everything is checked here, on the client, before a task runs: an unknown key, a
configuration the schema refuses or a query file without its columns is a
:class:`~clearnav.errors.ParameterError` naming the place. A map that does not
load and a query outside its map are not: they become rows with an error status,
written by the worker that meets them.
"""

from __future__ import annotations

import glob
import hashlib
import json
import math
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from clearnav.errors import MapFormatError, ParameterError
from clearnav.grid.navmap import ClearanceParams
from clearnav.maps.movingai import find_map_for_scen, read_scen
from clearnav.maps.scenarios import scenario_names
from clearnav.params import from_mapping, specs
from clearnav.planning.escape import EscapeParams
from clearnav.planning.metrics import MetricsParams
from clearnav.planning.params import PenaltyParams, SearchParams
from clearnav.robot.params import RobotParams

__all__ = [
    "BatchSpec",
    "Configuration",
    "MapRef",
    "Query",
    "RandomQueries",
    "Task",
    "load_spec",
    "make_spec",
    "spec_of",
]

# Parameter groups a configuration may set, in the schema's public names.
CONFIG_GROUPS: tuple[type, ...] = (
    SearchParams,
    PenaltyParams,
    ClearanceParams,
    RobotParams,
    MetricsParams,
    EscapeParams,
)
MAP_SUFFIXES = (".map", ".yaml", ".yml", ".png", ".pgm", ".npy")
DEFAULT_CHUNK = 256
_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$")


@dataclass(frozen=True)
class Configuration:
    """One planner configuration: its id and its flat parameters (public names)."""

    id: str
    params: Mapping[str, Any]

    def groups(
        self,
    ) -> tuple[SearchParams, PenaltyParams, ClearanceParams, RobotParams, MetricsParams,
               EscapeParams]:  # fmt: skip
        """The parameter objects (validated: a bad value raises ParameterError)."""
        out: list[Any] = []
        for cls in CONFIG_GROUPS:
            names = {s.public for s in specs(cls)}
            values = {k: v for k, v in self.params.items() if k in names}
            out.append(from_mapping(cls, values, source=f"configuration {self.id!r}"))
        search, penalty, clearance, robot, metrics, escape = out
        return search, penalty, clearance, robot, metrics, escape


@dataclass(frozen=True)
class MapRef:
    """A map of the run: a stable id (unique in the run) and where it is loaded from."""

    id: str
    source: str


@dataclass(frozen=True)
class Query:
    """One start-goal query: its id (unique per map), cells and the optimal length if known."""

    id: str
    start: tuple[int, int]
    goal: tuple[int, int]
    optimal_length: float = math.nan


@dataclass(frozen=True)
class RandomQueries:
    """Seeded random pairs per map, drawn on the workers as ``bench rosmap`` draws them."""

    count: int
    seed: int = 33
    min_distance_m: float = 3.0
    robot_radius_m: float = 0.2


@dataclass(frozen=True)
class Task:
    """The unit of work: one map, one configuration, one chunk of its queries.

    ``queries`` lists them, or is empty with ``random`` and ``first``: the task then
    plans random pairs ``first .. first + count - 1`` of its map.
    """

    map: MapRef
    config: Configuration
    chunk: int
    queries: tuple[Query, ...] = ()
    random: RandomQueries | None = None
    first: int = 0
    count: int = 0
    paths: bool = False

    @property
    def key(self) -> str:
        """The partition this task writes, relative to the output folder."""
        return f"map={self.map.id}/config={self.config.id}/part-{self.chunk:05d}.parquet"

    @property
    def size(self) -> int:
        """How many queries (and so rows) the task has."""
        return len(self.queries) if self.random is None else self.count


@dataclass(frozen=True)
class BatchSpec:
    """A checked spec: the maps, the queries per map, the configurations."""

    maps: tuple[MapRef, ...]
    configurations: tuple[Configuration, ...]
    queries: Mapping[str, tuple[Query, ...]] = field(default_factory=dict)
    random: RandomQueries | None = None
    chunk_size: int = DEFAULT_CHUNK
    paths: bool = False
    digest: str = ""

    def tasks(self) -> list[Task]:
        """Every task, map-major, then configuration, then chunk."""
        out: list[Task] = []
        for m in self.maps:
            for c in self.configurations:
                if self.random is not None:
                    n = self.random.count
                    for k, first in enumerate(range(0, n, self.chunk_size)):
                        out.append(Task(m, c, k, random=self.random, first=first,
                                        count=min(self.chunk_size, n - first),
                                        paths=self.paths))  # fmt: skip
                    continue
                qs = self.queries.get(m.id, ())
                for k, first in enumerate(range(0, len(qs), self.chunk_size)):
                    out.append(Task(m, c, k, queries=qs[first : first + self.chunk_size],
                                    paths=self.paths))  # fmt: skip
        return out

    @property
    def total_queries(self) -> int:
        """Rows the finished dataset will hold."""
        return sum(t.size for t in self.tasks())


def load_spec(path: str | os.PathLike[str]) -> BatchSpec:
    """Read and check a spec file (see the module docstring); paths are relative to it.

    Raises
    ------
    ParameterError
        The file cannot be read or parsed, a key is unknown, a value is bad, a map
        or query file is not found, or nothing would be planned.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ParameterError(f"batch spec {str(p)!r}: cannot read it: {exc.strerror}") from None
    try:
        raw = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ParameterError(f"batch spec {str(p)!r} is not valid YAML: {exc}") from None
    return spec_of(raw, base=p.parent, name=str(p))


def spec_of(raw: Any, *, base: Path, name: str = "batch spec") -> BatchSpec:
    """A :class:`BatchSpec` from a parsed mapping (``base``: where relative paths start)."""
    if not isinstance(raw, Mapping):
        raise ParameterError(f"{name} must be a mapping with maps, queries and configurations")
    known = {"maps", "queries", "configurations", "chunk_size", "paths"}
    stray = sorted(set(raw) - known)
    if stray:
        raise ParameterError(f"{name}: unknown key {', '.join(map(repr, stray))}; a spec has "
                             f"{', '.join(sorted(known))}")  # fmt: skip
    configs = _configurations(raw.get("configurations"), name)
    chunk = raw.get("chunk_size", DEFAULT_CHUNK)
    if isinstance(chunk, bool) or not isinstance(chunk, int) or not 1 <= chunk <= 1_000_000:
        raise ParameterError(f"{name}: chunk_size must be an integer in 1..1000000, got {chunk!r}")
    paths = raw.get("paths", False)
    if not isinstance(paths, bool):
        raise ParameterError(f"{name}: paths must be true or false, got {paths!r}")
    queries_raw = raw.get("queries")
    if not isinstance(queries_raw, Mapping) or len(queries_raw) != 1:
        raise ParameterError(f"{name}: queries must hold one of scen, file or random, got "
                             f"{queries_raw!r}")  # fmt: skip
    ((kind, value),) = queries_raw.items()
    maps = _maps(raw.get("maps"), base, name) if "maps" in raw or kind != "scen" else ()
    queries: dict[str, tuple[Query, ...]] = {}
    random = None
    if kind == "scen":
        maps, queries = _scen_queries(value, maps, base, name)
    elif kind == "file":
        queries = _file_queries(value, maps, base, name)
    elif kind == "random":
        random = _random(value, name)
    else:
        raise ParameterError(f"{name}: queries must be scen, file or random, got {kind!r}")
    if not maps:
        raise ParameterError(f"{name}: no maps to plan on")
    return make_spec(maps, configs, queries, random, chunk, paths)


def make_spec(
    maps: Sequence[MapRef],
    configs: Sequence[Configuration],
    queries: Mapping[str, Sequence[Query]] | None = None,
    random: RandomQueries | None = None,
    chunk_size: int = DEFAULT_CHUNK,
    paths: bool = False,
) -> BatchSpec:
    """A :class:`BatchSpec` from its parts (the benches build theirs so), with its digest."""
    qs = {k: tuple(v) for k, v in (queries or {}).items()}
    digest = hashlib.sha256(json.dumps(
        {"maps": [m.__dict__ for m in maps], "configs": [[c.id, dict(c.params)] for c in configs],
         "queries": {k: [[q.id, *q.start, *q.goal] for q in v] for k, v in qs.items()},
         "random": None if random is None else random.__dict__, "chunk": chunk_size,
         "paths": paths}, sort_keys=True, default=str).encode()).hexdigest()[:16]  # fmt: skip
    return BatchSpec(tuple(maps), tuple(configs), qs, random, chunk_size, paths, digest)


def _configurations(raw: Any, name: str) -> tuple[Configuration, ...]:
    if not isinstance(raw, Sequence) or isinstance(raw, str) or not raw:
        raise ParameterError(f"{name}: configurations must be a non-empty list of parameter "
                             "mappings")  # fmt: skip
    known = {s.public for cls in CONFIG_GROUPS for s in specs(cls)}
    out: list[Configuration] = []
    for i, item in enumerate(raw):
        if not isinstance(item, Mapping):
            raise ParameterError(f"{name}: configuration {i} must be a mapping, got {item!r}")
        values = dict(item)
        cid = str(values.pop("id", f"c{i}"))
        if not _ID.match(cid):
            raise ParameterError(f"{name}: configuration id {cid!r} must be 1-64 letters, digits, "
                                 "'.', '_' or '-' (it names a folder)")  # fmt: skip
        unknown = sorted(set(values) - known)
        if unknown:
            raise ParameterError(f"{name}: configuration {cid!r}: unknown parameter "
                                 f"{', '.join(map(repr, unknown))}")  # fmt: skip
        for config in _sweep(cid, values, name):
            search, *_ = config.groups()  # every value checked now, not on a worker
            if search.compat is not None:
                raise ParameterError(f"{name}: configuration {config.id!r}: compat is not "
                                     "supported in batch runs (use bench paper)")  # fmt: skip
            out.append(config)
    ids = [c.id for c in out]
    dup = sorted({i for i in ids if ids.count(i) > 1})
    if dup:
        raise ParameterError(f"{name}: configuration ids must be unique, {dup} repeat")
    return tuple(out)


def _sweep(cid: str, values: Mapping[str, Any], name: str) -> list[Configuration]:
    """A configuration whose values include lists is a sweep: one per combination.

    ``{id: clr, lambda: [2, 8], penalty: [path, inflation]}`` gives ``clr-lambda2-penaltypath``
    and the three others (no schema parameter takes a list itself).
    """
    swept = [(k, v) for k, v in values.items() if isinstance(v, list)]
    if not swept:
        return [Configuration(cid, dict(values))]
    for k, v in swept:
        if not v:
            raise ParameterError(f"{name}: configuration {cid!r}: {k} lists no value to sweep")
    out = [Configuration(cid, {k: v for k, v in values.items() if not isinstance(v, list)})]
    for k, options in swept:
        out = [Configuration(f"{c.id}-{k}{_id_part(o)}", {**c.params, k: o})
               for c in out for o in options]  # fmt: skip
    for c in out:
        if not _ID.match(c.id):
            raise ParameterError(f"{name}: swept configuration id {c.id!r} must be 1-64 letters, "
                                 "digits, '.', '_' or '-'; shorten the id or the values")  # fmt: skip
    return out


def _id_part(value: Any) -> str:
    text = f"{value:g}" if isinstance(value, float) else str(value)
    return re.sub(r"[^A-Za-z0-9._-]", "_", text)


def _resolve(item: str, base: Path) -> Path:
    """``item`` as a path, relative to the spec's folder unless absolute."""
    return Path(item) if Path(item).is_absolute() else base / item


def _expand(item: str, base: Path) -> list[Path]:
    """The files a glob names (sorted), or the one path a plain entry names."""
    path = _resolve(item, base)
    if any(ch in item for ch in "*?["):
        return sorted(Path(f) for f in glob.glob(str(path)))
    return [path]


def _map_id(source: str, taken: set[str]) -> str:
    stem = source.removeprefix("scenario:") if source.startswith("scenario:") else Path(source).stem
    base = re.sub(r"[^A-Za-z0-9._-]", "_", stem)[:48] or "map"
    mid, k = base, 2
    while mid in taken:
        mid, k = f"{base}-{k}", k + 1
    taken.add(mid)
    return mid


def _maps(raw: Any, base: Path, name: str) -> list[MapRef]:
    items = [raw] if isinstance(raw, str) else raw
    if not isinstance(items, Sequence) or not items:
        raise ParameterError(f"{name}: maps must be a non-empty list of files, folders, globs "
                             "or scenario:NAME")  # fmt: skip
    scenarios = set(scenario_names())
    sources: list[str] = []
    for item in items:
        if not isinstance(item, str):
            raise ParameterError(f"{name}: a map entry must be a string, got {item!r}")
        if item.startswith("scenario:"):
            if item.removeprefix("scenario:") not in scenarios:
                raise ParameterError(f"{name}: unknown scenario {item!r}; built-in ones are "
                                     f"{', '.join(sorted(scenarios))}")  # fmt: skip
            sources.append(item)
            continue
        path = _resolve(item, base)
        if path.is_dir():
            found = sorted(str(f) for f in path.iterdir() if f.suffix.lower() in MAP_SUFFIXES)
        else:
            found = [str(f) for f in _expand(item, base)]  # a missing file: the worker's row
        if not found:
            raise ParameterError(f"{name}: map entry {item!r} matches no file")
        sources.extend(found)
    taken: set[str] = set()
    seen: dict[str, MapRef] = {}
    for s in sources:
        if s not in seen:
            seen[s] = MapRef(_map_id(s, taken), s)
    return list(seen.values())


def _scen_queries(
    value: Any, maps: Sequence[MapRef], base: Path, name: str
) -> tuple[list[MapRef], dict[str, tuple[Query, ...]]]:
    files: list[Path] = []
    if value == "auto":
        if not maps:
            raise ParameterError(f"{name}: queries scen: auto needs maps")
        folders = {Path(m.source).parent for m in maps if not m.source.startswith("scenario:")}
        files = sorted({f for d in folders for f in d.glob("*.scen")})
    else:
        items = [value] if isinstance(value, str) else value
        if not isinstance(items, Sequence) or not items:
            raise ParameterError(f"{name}: queries scen must be auto or a list of .scen files")
        for item in items:
            found = _expand(str(item), base)
            if not found:
                raise ParameterError(f"{name}: scen entry {item!r} matches no file")
            files.extend(found)
    maps = list(maps)
    by_source = {str(Path(m.source).resolve()): m for m in maps}
    taken = {m.id for m in maps}
    queries: dict[str, list[Query]] = {}
    for scen in files:
        try:
            map_path = str(find_map_for_scen(scen).resolve())
            rows = read_scen(scen)
        except MapFormatError as exc:
            raise ParameterError(f"{name}: {exc}") from None
        ref = by_source.get(map_path)
        if ref is None:
            if value == "auto":
                continue  # a .scen of a map the spec does not name
            ref = by_source[map_path] = MapRef(_map_id(map_path, taken), map_path)
            maps.append(ref)
        stem = scen.name.removesuffix(".scen")
        queries.setdefault(ref.id, []).extend(
            Query(f"{stem}:{r.index}", r.start, r.goal, r.optimal_length) for r in rows
        )
    if not any(queries.values()):
        raise ParameterError(f"{name}: no .scen rows for these maps")
    return maps, {k: tuple(v) for k, v in queries.items()}


def _file_queries(
    value: Any, maps: Sequence[MapRef], base: Path, name: str
) -> dict[str, tuple[Query, ...]]:
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    path = _resolve(str(value), base)
    try:
        table = pq.read_table(path) if path.suffix == ".parquet" else pacsv.read_csv(path)
    except (OSError, ValueError) as exc:
        raise ParameterError(f"{name}: query file {str(path)!r}: {exc}") from None
    need = ["map", "start_x", "start_y", "goal_x", "goal_y"]
    missing = [c for c in need if c not in table.column_names]
    if missing:
        raise ParameterError(f"{name}: query file {str(path)!r} lacks columns {missing}; it "
                             f"needs {need} and may have query_id")  # fmt: skip
    cols = {c: table.column(c).to_pylist() for c in [*need, "query_id"]
            if c in table.column_names}  # fmt: skip
    ids = {m.id for m in maps}
    by_source = {m.source: m.id for m in maps}
    out: dict[str, list[Query]] = {}
    for i in range(table.num_rows):
        key = str(cols["map"][i])
        mid = key if key in ids else by_source.get(key)
        if mid is None:
            raise ParameterError(f"{name}: query file row {i}: map {key!r} is not one of the "
                                 f"spec's maps ({', '.join(sorted(ids))})")  # fmt: skip
        try:
            start = (int(cols["start_x"][i]), int(cols["start_y"][i]))
            goal = (int(cols["goal_x"][i]), int(cols["goal_y"][i]))
        except (TypeError, ValueError):
            raise ParameterError(f"{name}: query file row {i}: cells must be integers") from None
        qid = str(cols["query_id"][i]) if "query_id" in cols else str(i)
        out.setdefault(mid, []).append(Query(qid, start, goal))
    for mid, qs in out.items():
        names = [q.id for q in qs]
        if len(set(names)) != len(names):
            raise ParameterError(f"{name}: query ids repeat for map {mid!r}")
    return {k: tuple(v) for k, v in out.items()}


def _random(value: Any, name: str) -> RandomQueries:
    if not isinstance(value, Mapping):
        raise ParameterError(f"{name}: queries random must be a mapping with count (and seed, "
                             "min_distance_m, robot_radius)")  # fmt: skip
    stray = sorted(set(value) - {"count", "seed", "min_distance_m", "robot_radius"})
    if stray:
        raise ParameterError(f"{name}: queries random: unknown key {', '.join(map(repr, stray))}")
    count = value.get("count")
    seed = value.get("seed", 33)
    for key, v in (("count", count), ("seed", seed)):
        if isinstance(v, bool) or not isinstance(v, int) or v < (1 if key == "count" else 0):
            raise ParameterError(f"{name}: queries random {key} must be an integer "
                                 f"{'>= 1' if key == 'count' else '>= 0'}, got {v!r}")  # fmt: skip
    dist = value.get("min_distance_m", 3.0)
    radius = value.get("robot_radius", 0.2)
    for key, v in (("min_distance_m", dist), ("robot_radius", radius)):
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v) or v < 0:
            raise ParameterError(f"{name}: queries random {key} must be a finite number >= 0, "
                                 f"got {v!r}")  # fmt: skip
    return RandomQueries(int(count), int(seed), float(dist), float(radius))  # type: ignore[arg-type]
