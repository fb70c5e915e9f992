"""Landmark (ALT) heuristics: admissible and consistent on directed penalised costs, same optimum."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clearnav.errors import ParameterError
from clearnav.planning import GridPlanner, PlanStatus, _kernels
from tests.support.strategies import grids_with_endpoints

PENALISED = [dict(weight=8.0), dict(weight=2.0, penalty="inflation"), dict(weight=0.5)]


def _bound_everywhere(p: GridPlanner, goal_flat: int) -> np.ndarray:
    prep = p._prepared
    to, frm = prep.lm_to, prep.lm_from
    gt, gf = to[:, goal_flat].copy(), frm[:, goal_flat].copy()
    return np.array([_kernels._landmark_bound(n, to, frm, gt, gf) for n in range(to.shape[1])])


@settings(max_examples=80, deadline=None)
@given(grids_with_endpoints(max_side=16, max_density=0.35), st.sampled_from(range(3)),
       st.integers(1, 6))  # fmt: skip
def test_the_bound_is_admissible_and_consistent(case, which, count) -> None:  # type: ignore[no-untyped-def]
    grid, _start, goal = case
    p = GridPlanner(grid, "clearance-astar", landmarks=count, cache_goal=False,
                    **PENALISED[which])  # type: ignore[arg-type]  # fmt: skip
    prep = p._prepared
    width_p = grid.shape[1] + 2
    t = (goal[1] + 1) * width_p + goal[0] + 1
    exact = np.full(prep.passable.shape[0], math.inf)
    _kernels.cost_to_go(prep.passable, prep.step_mult, t, prep.nb.offsets, prep.nb.step_len,
                 prep.nb.corner_a, prep.nb.corner_b, exact, np.zeros(2, np.int64),
                 np.empty(0, np.int32))  # fmt: skip
    h = _bound_everywhere(p, t)
    reach = np.isfinite(exact)
    assert np.all(h[reach] <= exact[reach] + 1e-9)  # admissible
    nb = prep.nb
    for u in np.flatnonzero(prep.passable & reach):
        for k in range(len(nb.offsets)):
            v = u + nb.offsets[k]
            if not prep.passable[v] or (nb.corner_a[k] and not (
                    prep.passable[u + nb.corner_a[k]] and prep.passable[u + nb.corner_b[k]])):  # fmt: skip
                continue
            step = nb.step_len[k] * prep.step_mult[v]
            assert h[u] <= step + h[v] + 1e-9  # consistent


@settings(max_examples=120, deadline=None)
@given(grids_with_endpoints(max_side=24, max_density=0.35), st.sampled_from(range(3)))
def test_landmarks_keep_the_optimal_cost(case, which) -> None:  # type: ignore[no-untyped-def]
    grid, start, goal = case
    with_lm = GridPlanner(grid, "clearance-astar", landmarks=4, cache_goal=False,
                          **PENALISED[which])  # type: ignore[arg-type]  # fmt: skip
    plain = GridPlanner(grid, "clearance-astar", cache_goal=False, **PENALISED[which])  # type: ignore[arg-type]
    a, b = with_lm.plan(start, goal), plain.plan(start, goal)
    assert a.status is b.status
    if a.found:
        assert a.cost == pytest.approx(b.cost, rel=1e-12, abs=1e-9)


def test_landmarks_cut_expansions_and_apply_only_where_they_can() -> None:
    occ = np.zeros((60, 90), dtype=bool)
    occ[10:50, 30] = occ[10:50, 60] = True
    lm = GridPlanner(occ, "clearance-astar", landmarks=8, cache_goal=False)
    plain = GridPlanner(occ, "clearance-astar", cache_goal=False)
    a, b = lm.plan((2, 30), (87, 30)), plain.plan((2, 30), (87, 30))
    assert a.status is PlanStatus.FOUND and a.cost == pytest.approx(b.cost)
    assert a.expansions < b.expansions / 2 and lm.landmark_s > 0.0
    assert lm._prepared.lm_to.shape[0] == 8
    # Uniform costs run JPS or the radix heap: no landmarks are built there.
    assert GridPlanner(occ, "astar", landmarks=8)._prepared.lm_to.shape[0] == 0
    assert GridPlanner(occ, "clearance-astar", penalty="priority",
                       landmarks=8)._prepared.lm_to.shape[0] == 0  # fmt: skip
    for bad in (-1, 65, 2.5, True):
        with pytest.raises(ParameterError, match="landmarks"):
            GridPlanner(occ, "clearance-astar", landmarks=bad)  # type: ignore[arg-type]
