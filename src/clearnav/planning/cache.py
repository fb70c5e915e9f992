"""Planners kept between requests, so a replan to the same goal walks its cost-to-go.

A server (the web workbench) answers one query per request and would build a new
:class:`~clearnav.planning.GridPlanner` each time, losing the goal's cost-to-go
field. :class:`PlannerCache` keeps the last few, one per navigation map and
configuration, and lends each to one thread at a time.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import replace

from clearnav._progress import ProgressCallback
from clearnav.errors import ParameterError
from clearnav.grid.navmap import NavigationMap
from clearnav.planning.params import PenaltyParams, SearchParams
from clearnav.planning.registry import GridPlanner
from clearnav.planning.result import PlanResult, PlanStatus
from clearnav.planning.search import CancelEvent

__all__ = ["PlannerCache"]


class _Entry:
    def __init__(self, nav: NavigationMap, planner: GridPlanner) -> None:
        self.nav = nav
        self.planner = planner
        self.lock = threading.Lock()
        # The last query answered by this planner and its result (see PlannerCache.plan).
        self.last: tuple[object, ...] | None = None
        self.result: PlanResult | None = None


class PlannerCache:
    """Up to ``max_planners`` GridPlanners, least recently used dropped first; thread-safe.

    ``max_cells`` (optional) also bounds the cells of all kept planners' maps
    together; a planner whose map alone is larger is lent but not kept.

    A planner is keyed by its navigation map (the object: the workbench's maps are
    cached and immutable) and its search and penalty parameters, the search budget
    apart. :meth:`lease` lends it to one caller at a time; a caller finding it in
    use gets a planner of its own for that query instead of waiting. Each planner
    keeps its search arrays and one goal field: about 25 bytes per cell of its map.

    >>> import numpy as np
    >>> from clearnav.grid import OccupancyGrid, navigation_map
    >>> nav = navigation_map(OccupancyGrid(np.zeros((20, 30), dtype=bool)))
    >>> cache = PlannerCache(max_planners=2)
    >>> for start in ((2, 2), (3, 2), (4, 2)):
    ...     with cache.lease(nav, SearchParams(), PenaltyParams()) as planner:
    ...         result = planner.plan(start, (27, 17))
    >>> result.expansions == len(result.path_cells) - 1  # the third walked the second's field
    True
    >>> (cache.hits, cache.misses)
    (2, 1)
    """

    def __init__(self, max_planners: int = 4, max_cells: int | None = None) -> None:
        for name, value in (("max_planners", max_planners), ("max_cells", max_cells)):
            if value is None and name == "max_cells":
                continue
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ParameterError(f"{name} must be an integer >= 1, got {value!r}")
        self.max_planners = max_planners
        self.max_cells = max_cells
        self._entries: OrderedDict[tuple[object, ...], _Entry] = OrderedDict()
        self._lock = threading.Lock()
        self.hits = 0  # leases that got a kept planner
        self.misses = 0  # leases that built one

    def _cells(self) -> int:
        return sum(e.nav.grid.width * e.nav.grid.height for e in self._entries.values())

    def __len__(self) -> int:
        with self._lock:
            return len(self._entries)

    def plan(
        self,
        nav: NavigationMap,
        search: SearchParams,
        penalty: PenaltyParams,
        start: tuple[int, int],
        goal: tuple[int, int],
        *,
        progress: ProgressCallback | None = None,
        cancel: CancelEvent | None = None,
    ) -> PlanResult:
        """One query on a kept planner (``search.max_expansions`` its budget).

        The same query as the one the planner answered last gets that answer
        again, so asking twice never gives two of the equally short paths a walk
        down the cost-to-go field and a search may choose between; a cancelled or
        budget-stopped answer is not kept.
        """
        query = (start, goal, search.max_expansions)
        with self._lease(nav, search, penalty) as entry:
            if entry.last == query and entry.result is not None:
                return entry.result
            result = entry.planner.plan(start, goal, max_expansions=search.max_expansions,
                                        progress=progress, cancel=cancel)  # fmt: skip
            final = result.status in (PlanStatus.FOUND, PlanStatus.NO_PATH)
            entry.last, entry.result = (query, result) if final else (None, None)
            return result

    @contextmanager
    def lease(
        self, nav: NavigationMap, search: SearchParams, penalty: PenaltyParams
    ) -> Iterator[GridPlanner]:
        """A planner for this map and configuration, this caller's alone until the block ends.

        Raises what :meth:`GridPlanner.from_params` raises (``search.compat`` set,
        an inadmissible heuristic, a map over the memory limit).
        """
        with self._lease(nav, search, penalty) as entry:
            yield entry.planner

    @contextmanager
    def _lease(
        self, nav: NavigationMap, search: SearchParams, penalty: PenaltyParams
    ) -> Iterator[_Entry]:
        """The kept entry, held; or, when it is in use, a planner of the caller's own."""
        key = (id(nav), replace(search, max_expansions=None), penalty)
        with self._lock:
            entry = self._entries.get(key)
            if entry is not None and entry.nav is not nav:  # a freed map's id reused
                del self._entries[key]
                entry = None
            if entry is not None:
                self._entries.move_to_end(key)
        if entry is None:
            self.misses += 1
            entry = _Entry(nav, GridPlanner.from_params(nav, search, penalty))
            too_big = (
                self.max_cells is not None and nav.grid.width * nav.grid.height > self.max_cells
            )
            with self._lock:
                if not too_big:
                    self._entries[key] = entry
                while len(self._entries) > self.max_planners or (
                    self.max_cells is not None and self._cells() > self.max_cells
                ):
                    self._entries.popitem(last=False)
        else:
            self.hits += 1
        if not entry.lock.acquire(blocking=False):
            yield _Entry(nav, GridPlanner.from_params(nav, search, penalty, cache_goal=False))
            return
        try:
            yield entry
        finally:
            entry.lock.release()
