"""MovingAI benchmark suites: solve every ``.scen`` row with A* and check its optimal length.

The MovingAI convention (Sturtevant 2012) is 8-connected, straight step 1,
diagonal √2, no corner cutting, octile heuristic: exactly :func:`clearnav.planning.astar`
with its defaults. A row *matches* when A* finds a path whose length differs from
the row's ``optimal_length`` by at most :meth:`ScenarioEntry.tolerance`, which
knows the printed precision of each file.

Times are the search alone (:attr:`PlanResult.time_ms`), after the kernels were
compiled by :func:`clearnav.planning.warm_up`; the map is read once per file.
Nothing here prints: progress goes to an optional callback.
"""

from __future__ import annotations

import math
import os
import statistics
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from clearnav import _validate
from clearnav._progress import ProgressCallback
from clearnav._records import record
from clearnav.errors import MapFormatError
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.maps.movingai import ScenarioEntry, find_map_for_scen, read_movingai_map, read_scen
from clearnav.planning import GridPlanner, HeuristicName, warm_up

__all__ = [
    "MovingAIMapSummary",
    "MovingAIReport",
    "MovingAIRow",
    "ProgressCallback",
    "RowSolver",
    "ScenSuite",
    "collect_scen_files",
    "load_suites",
    "run_movingai",
]


# solve(suites, heuristic, progress) -> per suite, per row: (found, length, time_ms, expansions)
RowSolver = Callable[
    [Sequence["ScenSuite"], "HeuristicName | None", "ProgressCallback | None"],
    Sequence[Sequence[tuple[bool, float, float, int]]],
]


@dataclass(frozen=True)
class MovingAIRow:
    """One ``.scen`` row solved by A*.

    Attributes
    ----------
    scen : Path
        The ``.scen`` file the row comes from.
    index : int
        0-based row number among the file's scenario rows (the header is not a row).
    start, goal : tuple of int
        Cells ``(x, y)`` = (column, row).
    optimal : float
        The file's optimal (octile) length, cells.
    length : float
        Length of the path A* found, cells; ``inf`` when none was found.
    tolerance : float
        Largest accepted ``|length - optimal|`` for this row, cells.
    ok : bool
        A path was found and its length matches ``optimal`` within ``tolerance``.
    time_ms : float
        Search time, milliseconds.
    expansions : int
        Nodes A* expanded.
    """

    scen: Path
    index: int
    start: tuple[int, int]
    goal: tuple[int, int]
    optimal: float
    length: float
    tolerance: float
    ok: bool
    time_ms: float
    expansions: int

    @property
    def id(self) -> str:
        """``"<scen path>:<row>"``, unique over one run."""
        return f"{self.scen}:{self.index}"

    @property
    def error(self) -> float:
        """``|length - optimal|`` in cells (``inf`` when no path was found)."""
        return abs(self.length - self.optimal)

    def as_dict(self) -> dict[str, object]:
        """The JSON record: ``id, start, goal, optimal, length, ok, time_ms, expansions``."""
        return record(
            self, drop=("scen", "index", "tolerance"), extra={"id": self.id}, order=("id",)
        )


@dataclass(frozen=True)
class MovingAIMapSummary:
    """Figures of one ``.scen`` file (one map).

    Attributes
    ----------
    map : str
        File name of the ``.map``.
    scen : str
        Path of the ``.scen`` file.
    rows, solved, matched : int
        Rows run, rows where A* found a path, rows whose length matched.
    worst_error : float
        Largest ``|length - optimal|`` over the solved rows, cells (0 when none was solved).
    median_time_ms, p95_time_ms : float
        Median and 95th percentile (linear interpolation) of the search times, ms.
    expansions_per_s : float
        Total expansions divided by total search time, per second.
    """

    map: str
    scen: str
    rows: int
    solved: int
    matched: int
    worst_error: float
    median_time_ms: float
    p95_time_ms: float
    expansions_per_s: float

    @property
    def label(self) -> str:
        """A short name for tables and plots: the ``.scen`` file name without suffixes."""
        name = Path(self.scen).name
        for suffix in (".scen", ".map"):
            name = name.removesuffix(suffix)
        return name

    def as_dict(self) -> dict[str, object]:
        """The JSON record, keys as the attribute names."""
        return record(self)


@dataclass(frozen=True)
class MovingAIReport:
    """Every row run and one summary per ``.scen`` file, in the order the files were given."""

    rows: tuple[MovingAIRow, ...]
    maps: tuple[MovingAIMapSummary, ...]

    @property
    def mismatches(self) -> tuple[MovingAIRow, ...]:
        """Rows without a path or with a length outside the tolerance."""
        return tuple(r for r in self.rows if not r.ok)

    @property
    def total_time_ms(self) -> float:
        """Sum of the search times of all rows, ms."""
        return math.fsum(r.time_ms for r in self.rows)

    def as_dict(self) -> dict[str, object]:
        """``{"rows": [...], "maps": [...]}``, the JSON output of ``clearnav bench movingai``."""
        return record(self)


@dataclass(frozen=True, eq=False)
class ScenSuite:
    """A ``.scen`` file, its map and the rows to run (checked against the map)."""

    scen: Path
    map_path: Path
    grid: OccupancyGrid
    entries: tuple[ScenarioEntry, ...]


def collect_scen_files(paths: Iterable[str | os.PathLike[str]]) -> list[Path]:
    """The ``.scen`` files named by ``paths``: files as given, folders searched recursively.

    Folders contribute their ``*.scen`` files in sorted order; a file listed twice
    is kept once, at its first place.

    Parameters
    ----------
    paths : iterable of path-like
        ``.scen`` files (the suffix is checked case-insensitively) and folders, in
        the order wanted.

    Returns
    -------
    list of pathlib.Path
        The files in the order found, each as given or as found under its folder;
        duplicates (the same resolved path) dropped after their first place.

    Raises
    ------
    MapFormatError
        A path does not exist, a folder holds no ``.scen`` file, a named file does
        not end in ``.scen``, or no path was given.
    """
    found: list[Path] = []
    for spec in paths:
        path = Path(spec)
        if path.is_dir():
            inside = sorted(p for p in path.rglob("*.scen") if p.is_file())
            if not inside:
                raise MapFormatError(f"folder {path} holds no .scen file (searched recursively)")
            found += inside
        elif path.is_file():
            if path.suffix.lower() != ".scen":
                raise MapFormatError(f"{path} is not a .scen file")
            found.append(path)
        else:
            raise MapFormatError(f"{path} does not exist")
    if not found:
        raise MapFormatError("no .scen file or folder given")
    unique: dict[Path, Path] = {}
    for p in found:
        unique.setdefault(p.resolve(), p)
    return list(unique.values())


def load_suites(
    paths: Iterable[str | os.PathLike[str]], *, limit: int | None = None
) -> list[ScenSuite]:
    """Read every ``.scen`` file named by ``paths`` and its map, before any search runs.

    Every row is checked against its map (same size, start and goal passable).

    Parameters
    ----------
    paths : iterable of path-like
        ``.scen`` files or folders (see :func:`collect_scen_files`).
    limit : int, optional
        Keep only the first ``limit`` rows (> 0) of each file; None (the default)
        keeps every row.

    Returns
    -------
    list of ScenSuite
        One per ``.scen`` file, in :func:`collect_scen_files` order: the file, its
        ``.map`` (the one its rows name, next to it), the map read as a 1 m/cell
        grid and the rows to run.

    Raises
    ------
    MapFormatError
        A bad path, an empty or malformed ``.scen``, a missing or malformed
        ``.map``, rows naming several maps, or a row that does not fit its map.
    ParameterError
        ``limit`` is not a positive integer.
    """
    n = _validate.positive_int("limit", limit, allow_none=True)
    suites = []
    for scen in collect_scen_files(paths):
        map_path = find_map_for_scen(scen)
        grid = read_movingai_map(map_path)
        entries = read_scen(scen, grid=grid)
        suites.append(ScenSuite(scen, map_path, grid, tuple(entries if n is None else entries[:n])))
    return suites


def _summary(suite: ScenSuite, rows: Sequence[MovingAIRow]) -> MovingAIMapSummary:
    times = np.array([r.time_ms for r in rows], dtype=np.float64)
    solved = [r for r in rows if math.isfinite(r.length)]
    total_s = float(times.sum()) / 1e3
    expansions = sum(r.expansions for r in rows)
    return MovingAIMapSummary(
        map=suite.map_path.name,
        scen=str(suite.scen),
        rows=len(rows),
        solved=len(solved),
        matched=sum(r.ok for r in rows),
        worst_error=max((r.error for r in solved), default=0.0),
        median_time_ms=statistics.median(times.tolist()) if len(rows) else math.nan,
        p95_time_ms=float(np.percentile(times, 95)) if len(rows) else math.nan,
        expansions_per_s=expansions / total_s if total_s > 0 else math.nan,
    )


def run_movingai(
    paths: Iterable[str | os.PathLike[str]],
    *,
    limit: int | None = None,
    heuristic: HeuristicName | None = None,
    progress: ProgressCallback | None = None,
    solve: RowSolver | None = None,
) -> MovingAIReport:
    """Solve the rows of MovingAI ``.scen`` files with A* and compare with the optimal lengths.

    Parameters
    ----------
    paths : iterable of path-like
        ``.scen`` files, or folders searched recursively for ``*.scen``. Each file's
        map is the ``.map`` named in its rows, next to it.
    limit : int, optional
        Run only the first ``limit`` rows (> 0) of each file; None (the default)
        runs every row.
    heuristic : {"zero", "manhattan", "euclidean", "octile", "chebyshev"}, optional
        A*'s heuristic (default octile, exact on an empty 8-connected grid); an
        inadmissible one (manhattan) is refused.
    progress : callable, optional
        ``progress(done, total)`` after every row, counting rows over all files
        (after every task on a cluster).
    solve : callable, optional
        ``solve(suites, heuristic, progress)`` plans every row elsewhere and returns,
        per suite and in row order, ``(found, length_cells, time_ms, expansions)``
        (:func:`clearnav.batch.benches.movingai_on_cluster` runs them on a Dask
        cluster); the rows are then checked here as always. None (the default)
        plans them in this process.

    Returns
    -------
    MovingAIReport
        The rows in file order and one summary per file. A mismatch is data
        (``row.ok`` False), not an error.

    Raises
    ------
    MapFormatError
        A path does not exist, a folder has no ``.scen``, a ``.scen`` is empty or
        malformed, its map is missing, or a row does not fit its map. All files are
        read before the first search, so bad input fails fast.
    ParameterError
        ``limit`` is not a positive integer, or ``heuristic`` is unknown or
        inadmissible.

    Examples
    --------
    >>> import tempfile
    >>> from clearnav.grid import OccupancyGrid
    >>> from clearnav.maps import write_movingai_map
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     _ = write_movingai_map(OccupancyGrid(np.zeros((3, 4), dtype=bool)), f"{tmp}/m.map")
    ...     _ = Path(tmp, "m.map.scen").write_text(
    ...         "version 1\\n0\\tm.map\\t4\\t3\\t0\\t0\\t3\\t2\\t3.82842712\\n")
    ...     report = run_movingai([tmp])
    >>> [(r.index, r.ok) for r in report.rows], report.maps[0].matched
    ([(0, True)], 1)
    """
    suites = load_suites(paths, limit=limit)
    return _report_of(suites, (solve or _solve_here)(suites, heuristic, progress))


def _solve_here(
    suites: Sequence[ScenSuite], heuristic: HeuristicName | None,
    progress: ProgressCallback | None,
) -> list[list[tuple[bool, float, float, int]]]:  # fmt: skip
    """Every row planned in this process: (found, length, time_ms, expansions) per row."""
    total = sum(len(s.entries) for s in suites)
    warm_up()
    out: list[list[tuple[bool, float, float, int]]] = []
    done = 0
    for suite in suites:
        # One planner per map: padding and masks are built once, each row times its query.
        # Every row is a search: a goal repeated by consecutive rows must not be answered
        # from the planner's cost-to-go cache.
        # MovingAI scores lengths only: any shortest path, the fastest search.
        planner = GridPlanner(suite.grid, "astar", heuristic=heuristic, cache_goal=False,
                              tie_break="none")  # fmt: skip
        answers = []
        for entry in suite.entries:
            r = planner.plan(entry.start, entry.goal)
            answers.append((r.found, r.length_cells, r.time_ms, r.expansions))
            done += 1
            if progress is not None:
                progress(done, total)
        out.append(answers)
    return out


def _report_of(
    suites: Sequence[ScenSuite], solved: Sequence[Sequence[tuple[bool, float, float, int]]]
) -> MovingAIReport:
    """The report of rows solved elsewhere: ``solved[i][j]`` for suite i's row j."""
    all_rows: list[MovingAIRow] = []
    summaries: list[MovingAIMapSummary] = []
    for suite, answers in zip(suites, solved, strict=True):
        rows = []
        for entry, (found, length, time_ms, expansions) in zip(suite.entries, answers,
                                                               strict=True):  # fmt: skip
            length = length if found else math.inf
            tolerance = entry.tolerance()
            rows.append(MovingAIRow(
                scen=suite.scen, index=entry.index, start=entry.start, goal=entry.goal,
                optimal=entry.optimal_length, length=length, tolerance=tolerance,
                ok=found and abs(length - entry.optimal_length) <= tolerance,
                time_ms=time_ms, expansions=expansions,
            ))  # fmt: skip
        all_rows += rows
        summaries.append(_summary(suite, rows))
    return MovingAIReport(rows=tuple(all_rows), maps=tuple(summaries))
