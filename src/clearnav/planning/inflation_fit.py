"""Nav2's inflation parameters that best imitate a clearance band, for a Nav2 user to take home.

``penalty="band"`` charges a step length × (1 + λ·((P − d)/(P − F))^p) below
the preferred clearance P (:func:`~clearnav.planning.search.band_multiplier`).
Nav2 cannot express that shape: its InflationLayer gives a cell the cost
252·exp(−k·(d − r_inscribed)) out to ``inflation_radius`` (d centre to centre,
metres) and Smac 2D charges length × (1 + C·cost/252)
(:func:`~clearnav.planning.search.inflation_cost`). :func:`fit_inflation` finds
the (``inflation_radius``, ``cost_scaling_factor``, ``cost_travel_multiplier``)
whose step-cost factors come closest to the band's, in least squares over the
map's own passable cells within 2P of an obstacle (the cells a plan can enter,
weighted by how many there are), and says how close that is.

For each candidate radius and scaling factor (a grid: radii every half cell from
the floor to 2P, factors geometric from 0.25 to 128 per metre) the best
multiplier C ≥ 0 is the closed-form least-squares one; the smallest residual
wins.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import numpy as np

from clearnav.errors import ParameterError
from clearnav.grid.navmap import NavigationMap
from clearnav.planning.params import PenaltyParams
from clearnav.planning.search import band_multiplier, inflation_cost

__all__ = ["InflationFit", "fit_inflation"]

_SCALING_FACTORS = np.geomspace(0.25, 128.0, 64)
# The fits made, per navigation map and band: the workbench and the ROS node answer
# many plans on one map, and a fit costs up to 0.3 s on the largest shared map.
_FITS: weakref.WeakKeyDictionary[NavigationMap, dict[PenaltyParams, InflationFit]]
_FITS = weakref.WeakKeyDictionary()


@dataclass(frozen=True)
class InflationFit:
    """Nav2 parameters imitating a band, and the fit's error.

    Attributes
    ----------
    inflation_radius_m : float
        Nav2's ``inflation_radius`` (InflationLayer), metres.
    cost_scaling_factor : float
        Nav2's ``cost_scaling_factor`` (InflationLayer), 1/m.
    cost_travel_multiplier : float
        Smac 2D's ``cost_travel_multiplier``.
    rms_error, max_error : float
        Root-mean-square and largest difference between the two step-cost
        factors over the cells fitted (the band's own factors run from 1 to 1 + λ).
    cells : int
        How many passable cells the fit weighed.
    """

    inflation_radius_m: float
    cost_scaling_factor: float
    cost_travel_multiplier: float
    rms_error: float
    max_error: float
    cells: int

    def describe(self, weight: float) -> str:
        """One line for the command's text output.

        >>> InflationFit(0.55, 9.1, 6.5, 0.42, 1.9, 812).describe(8.0)
        'Nav2: inflation_radius 0.55 m, cost_scaling_factor 9.1, Smac cost_travel_multiplier 6.5 (step-cost factor off by 0.42 RMS, 1.9 at most, against the band range 1..9; 812 cells)'
        """
        return (
            f"Nav2: inflation_radius {self.inflation_radius_m:.3g} m, cost_scaling_factor "
            f"{self.cost_scaling_factor:.3g}, Smac cost_travel_multiplier "
            f"{self.cost_travel_multiplier:.3g} (step-cost factor off by {self.rms_error:.2g} "
            f"RMS, {self.max_error:.2g} at most, against the band range 1..{1 + weight:g}; "
            f"{self.cells} cells)"
        )

    def as_dict(self) -> dict[str, float | int]:
        """The JSON object of ``clearnav plan --json``."""
        return {"inflation_radius_m": self.inflation_radius_m,
                "cost_scaling_factor": self.cost_scaling_factor,
                "cost_travel_multiplier": self.cost_travel_multiplier,
                "rms_error": self.rms_error, "max_error": self.max_error,
                "cells": self.cells}  # fmt: skip


def fit_inflation(nav: NavigationMap, penalty: PenaltyParams) -> InflationFit:
    """The Nav2 inflation and Smac 2D parameters closest to ``penalty``'s band on ``nav``.

    Parameters
    ----------
    nav : NavigationMap
        The map and robot (its floor F, its centre clearance for Nav2's cost,
        its body clearance for the band's).
    penalty : PenaltyParams
        A ``penalty="band"`` configuration (λ, preferred clearance, exponent).

    Returns
    -------
    InflationFit
        The parameters and the fit's error. A map with no passable cell within
        2P of an obstacle gives C = 0 and zero error (nothing to imitate). Made
        once per map and band (later calls return it).

    Raises
    ------
    ParameterError
        ``penalty`` is not a band, or its preferred clearance does not exceed
        the floor.

    Examples
    --------
    >>> from clearnav.grid import ClearanceParams, OccupancyGrid
    >>> occ = np.zeros((40, 80), dtype=bool); occ[0, :] = occ[-1, :] = True
    >>> nav = NavigationMap.build(OccupancyGrid(occ, resolution_m=0.05), ClearanceParams(),
    ...                           robot_radius_m=0.2)
    >>> fit = fit_inflation(nav, PenaltyParams(penalty="band", preferred_clearance=0.6))
    >>> fit.inflation_radius_m <= 1.2, fit.rms_error < 1.0
    (True, True)
    """
    if penalty.penalty != "band":
        raise ParameterError(f"fit_inflation needs penalty='band', got {penalty.penalty!r}")
    known = _FITS.setdefault(nav, {})
    if penalty not in known:
        known[penalty] = _fit(nav, penalty)
    return known[penalty]


def _fit(nav: NavigationMap, penalty: PenaltyParams) -> InflationFit:
    res = nav.grid.resolution_m
    floor = nav.min_clearance_cells
    preferred = penalty.preferred_clearance / res
    if preferred <= floor:
        raise ParameterError(
            f"preferred_clearance {penalty.preferred_clearance:g} m must exceed the robot's "
            f"floor {floor * res:.4g} m (robot radius + safety margin)"
        )
    body = nav.body_clearance.distance_cells
    centre = nav.clearance.distance_cells
    keep = nav.passable & np.isfinite(body) & (body < 2.0 * preferred)
    pairs, counts = np.unique(np.stack([body[keep], centre[keep]]), axis=1, return_counts=True)
    cells = int(counts.sum())
    target = band_multiplier(pairs[0], floor_cells=floor, preferred_cells=preferred,
                             weight=penalty.weight, exponent=penalty.penalty_exponent) - 1.0  # fmt: skip
    centre_m = pairs[1] * res
    w = counts.astype(np.float64)
    best = (math.inf, 0.0, 0.0, 0.0)
    radii = np.arange(floor * res, 2.0 * preferred * res + 1e-9, res / 2.0)
    for radius in radii:
        for k in _SCALING_FACTORS:
            g = inflation_cost(centre_m, inscribed_radius=nav.robot_radius_m,
                               inflation_radius=float(radius),
                               cost_scaling_factor=float(k)) / 252.0  # fmt: skip
            gg = float(np.sum(w * g * g))
            c = max(0.0, float(np.sum(w * g * target)) / gg) if gg > 0 else 0.0
            sse = float(np.sum(w * (target - c * g) ** 2))
            if sse < best[0]:
                best = (sse, float(radius), float(k), c)
    sse, radius, k, c = best
    if cells == 0 or not math.isfinite(sse):
        return InflationFit(float(floor * res), float(_SCALING_FACTORS[0]), 0.0, 0.0, 0.0, cells)
    g = inflation_cost(centre_m, inscribed_radius=nav.robot_radius_m, inflation_radius=radius,
                       cost_scaling_factor=k) / 252.0  # fmt: skip
    residual = np.abs(target - c * g)
    return InflationFit(radius, k, c, math.sqrt(sse / cells), float(residual.max()), cells)
