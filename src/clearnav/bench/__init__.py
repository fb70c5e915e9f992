"""Benchmarks as a library: the paper's table, clearance scenarios, MovingAI suites, ROS maps.

* The paper's results table and the clearance scenarios (:mod:`~clearnav.bench.tables`):
  :func:`paper_table` and :func:`scenario_table` return a :class:`BenchTable` of
  :class:`ScenarioInfo` headers and :class:`BenchRow` rows; :func:`lambda_sweep`
  gives the length/clearance trade-off as :class:`SweepPoint` values.
* MovingAI suites (:mod:`~clearnav.bench.movingai`): :func:`run_movingai` solves every
  ``.scen`` row with A* and returns a :class:`MovingAIReport` of :class:`MovingAIRow`
  rows and one :class:`MovingAIMapSummary` per file.
* ROS ``map_server`` maps, Nav2-planner-benchmark style (:mod:`~clearnav.bench.rosmap`):
  :func:`run_rosmap_bench` runs a :class:`RosmapBenchConfig` and returns a
  :class:`RosmapReport` of :class:`PairResult`, :class:`PlannerSummary` and
  :class:`ComparisonToAstar` records, on pairs drawn by :func:`sample_pairs`
  (:class:`PlanningPair`).
* Closed loop (:mod:`~clearnav.bench.controllers`): :func:`controller_table`, one
  :class:`ControllerRow` per scenario × planner × controller.
* Timing: :func:`time_repeated` returns a :class:`Timing` (median of warm runs).

Each benchmark returns plain dataclasses whose ``as_dict()`` is the JSON record;
printing, CSV/JSON and figures are the CLI's and :mod:`clearnav.viz`'s business.
"""

from clearnav.bench.controllers import ControllerRow, controller_table
from clearnav.bench.movingai import MovingAIMapSummary, MovingAIReport, MovingAIRow, run_movingai
from clearnav.bench.pairs import PlanningPair, sample_pairs
from clearnav.bench.rosmap import (
    ComparisonToAstar,
    PairResult,
    PlannerSummary,
    RosmapBenchConfig,
    RosmapReport,
    run_rosmap_bench,
)
from clearnav.bench.tables import (
    BenchRow,
    BenchTable,
    ScenarioInfo,
    SweepPoint,
    lambda_sweep,
    paper_table,
    scenario_table,
)
from clearnav.bench.timing import Timing, time_repeated

__all__ = [
    "BenchRow",
    "BenchTable",
    "ComparisonToAstar",
    "ControllerRow",
    "MovingAIMapSummary",
    "MovingAIReport",
    "MovingAIRow",
    "PairResult",
    "PlannerSummary",
    "PlanningPair",
    "RosmapBenchConfig",
    "RosmapReport",
    "ScenarioInfo",
    "SweepPoint",
    "Timing",
    "controller_table",
    "lambda_sweep",
    "paper_table",
    "run_movingai",
    "run_rosmap_bench",
    "sample_pairs",
    "scenario_table",
    "time_repeated",
]
