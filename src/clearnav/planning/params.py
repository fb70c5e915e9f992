"""The planning knobs: how to search and what the penalty is, each default written once."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from clearnav.params import check, param
from clearnav.planning.heuristics import Connectivity, HeuristicName

__all__ = ["JUMP_POINTS", "PENALTY_MODES", "PLANNER_NAMES", "TIE_BREAKS", "JumpPoints",
           "PenaltyMode", "PenaltyParams", "PlannerName", "SearchParams", "TieBreak"]  # fmt: skip

PenaltyMode = Literal["path", "priority", "inflation", "band", "centre", "voronoi"]
PENALTY_MODES: tuple[PenaltyMode, ...] = ("path", "priority", "inflation", "band", "centre",
                                          "voronoi")  # fmt: skip
PlannerName = Literal["clearance-astar", "astar", "dijkstra", "bfs", "gbfs"]
JumpPoints = Literal["auto", "on", "off"]
JUMP_POINTS: tuple[JumpPoints, ...] = ("auto", "on", "off")
TieBreak = Literal["clearance", "none"]
TIE_BREAKS: tuple[TieBreak, ...] = ("clearance", "none")
PLANNER_NAMES: tuple[PlannerName, ...] = ("clearance-astar", "astar", "dijkstra", "bfs", "gbfs")


@dataclass(frozen=True, kw_only=True)
class PenaltyParams:
    """The clearance penalty of Clearance A*: λ/(d + 1) per cell of clearance d (cells).

    ``penalty="band"`` charges clearance in metres instead: a step into a cell
    of clearance d (to obstacle edges, the distance the robot's floor uses)
    costs length × (1 + λ·((P − d)/(P − F))^p) below the preferred clearance P
    (``preferred_clearance``), rising from 1 at P to 1 + λ at the floor F (the
    robot radius plus the safety margin), and length alone above P: open space
    is flat (no swerves), a passage narrower than 2P is crossed down its middle
    (:func:`clearnav.planning.search.band_multiplier`).

    ``penalty="centre"`` centres by the local passage width instead, whatever
    it is: with d the clearance above the floor and e the distance to the medial
    axis of the free space (:func:`clearnav.grid.medial_axis`), t = e/(d + e) is
    the robot's position across the room it has, 0 on the axis and 1 where it
    touches its floor, and a step costs length × (1 + λ·t^p) (a Voronoi field,
    after Dolgov et al. 2010, normalised so that every passage's middle costs
    nothing, a doorway one cell wider than the robot's floor included).

    ``penalty="voronoi"`` is Dolgov et al.'s Voronoi field as they wrote it (IJRR
    2010), for comparison: length × (1 + λ·ρ), ρ = α/(α + d)·e/(d + e)·((d −
    d_max)/d_max)² for d < d_max (d the clearance to obstacle edges, e the distance
    to the medial axis, metres; α ``voronoi_alpha``, d_max ``preferred_clearance``).

    ``penalty="inflation"`` replaces λ/(d + 1) by Nav2's cost model (λ is then
    ignored): the cell's InflationLayer cost c(d) from its centre clearance d in
    metres, and Smac 2D's step cost, length × (1 + cost_travel_multiplier · c/252).
    The defaults are Nav2's: ``inflation_radius`` 0.7 m and ``cost_scaling_factor``
    3.0 from nav2_bringup/params/nav2_params.yaml, ``cost_travel_multiplier`` 2.0
    from nav2_smac_planner/src/smac_planner_2d.cpp (see
    :func:`clearnav.planning.search.inflation_cost`).
    """

    weight: float = param(
        8.0,
        public="lambda",
        ge=0.0,
        le=1e6,
        metavar="L",
        help="penalty weight λ of Clearance A* (the paper's recommended 8)",
    )
    penalty: PenaltyMode = param(
        "path",
        help="path: each step costs length × (1 + λ/(d+1)), optimal for that cost; "
        "priority: the paper's formula, λ/(d+1) added to f only; inflation: Nav2's "
        "inflation-layer cost as Smac 2D's step cost (λ ignored), optimal for that cost; "
        "band: clearance in metres, length × (1 + λ·((P-d)/(P-F))^p) below the preferred "
        "clearance P, flat above it; centre: length × (1 + λ·t^p) with t the position "
        "across the passage (0 on its medial axis, 1 at the robot's floor), every "
        "passage centred whatever its width; voronoi: Dolgov et al.'s Voronoi field as "
        "written (2010), for comparison; all optimal for their cost",
    )
    preferred_clearance: float = param(
        0.6,
        unit="m",
        gt=0.0,
        le=1e6,
        metavar="M",
        help="--penalty band: the preferred clearance P to obstacle edges; cells with "
        "more cost their length only, below it the cost rises to 1 + λ at the robot's "
        "floor (it must exceed the floor: robot radius + safety margin)",
    )
    voronoi_alpha: float = param(
        0.5,
        unit="m",
        gt=0.0,
        le=1e6,
        metavar="M",
        help="--penalty voronoi: Dolgov's α, the fall-off of the field with clearance "
        "(its d_max is --preferred-clearance)",
    )
    penalty_exponent: float = param(
        2.0,
        ge=1.0,
        le=16.0,
        metavar="P",
        help="--penalty band and centre: the shape p of the rise (1 linear; larger: flat "
        "in the middle, steep near the floor)",
    )
    inflation_radius: float = param(
        0.7,
        unit="m",
        ge=0.0,
        le=1e6,
        metavar="M",
        help="--penalty inflation: Nav2's inflation_radius, the cost is 0 beyond it "
        "(nav2_params.yaml's 0.7)",
    )
    cost_scaling_factor: float = param(
        3.0,
        ge=0.0,
        le=1e6,
        metavar="K",
        help="--penalty inflation: Nav2's cost_scaling_factor, the decay rate per metre of "
        "252·exp(-K·(d - inscribed radius)) (nav2_params.yaml's 3.0)",
    )
    cost_travel_multiplier: float = param(
        2.0,
        ge=0.0,
        le=1e6,
        metavar="C",
        help="--penalty inflation: Smac 2D's cost_travel_multiplier, a step costs "
        "length × (1 + C·cost/252) (Smac 2D's default 2.0; 0 gives A*)",
    )

    def __post_init__(self) -> None:
        check(self)


@dataclass(frozen=True, kw_only=True)
class SearchParams:
    """Which planner, on which neighbourhood, with which heuristic and budget."""

    planner: PlannerName = param("clearance-astar", help="search strategy")
    connectivity: Connectivity = param(8, help="neighbourhood: 4 or 8 cells")
    corner_cutting: bool = param(
        False, help="allow a diagonal step past an obstacle's corner (never into the robot's "
        "clearance band)"
    )  # fmt: skip
    heuristic: HeuristicName | None = param(
        None, help="A* heuristic", none_means="octile (8-connected), manhattan (4-connected)"
    )
    max_expansions: int | None = param(
        None, ge=1, metavar="N", help="search budget; running out is a status, not an error",
        none_means="no limit",
    )  # fmt: skip
    jump_points: JumpPoints = param(
        "auto",
        help="jump point search, for uniform step costs (A*, Dijkstra, Clearance A* at λ = 0) "
        "on 8 neighbours without corner cutting, with the same optimal cost: auto where it "
        "pays off (everywhere but random clutter, whose scattered single obstacles stop "
        "every jump), on wherever it applies, off to expand every cell",
    )
    tie_break: TieBreak = param(
        "clearance",
        help="clearance: among equally short paths return the one with the most clearance "
        "(least sum of step length/(d+1)), at no extra length, for the uniform step costs of "
        "A*, Dijkstra and Clearance A* at λ = 0 (jump point search then does not apply); "
        "none: any shortest path (the fastest, with jump points)",
    )
    compat: Literal["seed"] | None = param(
        None,
        help="seed: the paper's planner bit for bit (Manhattan clearance, f-only penalty, "
        "open border, unknown free); reproduces its results table",
        none_means="clearnav's planners",
    )

    def __post_init__(self) -> None:
        check(self)
