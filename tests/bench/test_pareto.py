"""bench pareto: fronts, bootstrap and verdict logic, and a small run end to end."""

from __future__ import annotations

import itertools
import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clearnav.bench.pareto import (
    SHIPPED,
    ParetoConfig,
    Variant,
    VariantSummary,
    best_pick,
    default_variants,
    leaders,
    paired_bootstrap,
    pareto_front,
    run_pareto,
)
from clearnav.cli.main import main
from clearnav.errors import ParameterError
from clearnav.grid import OccupancyGrid
from clearnav.planning import PenaltyParams, SearchParams


def test_front_keeps_exactly_the_non_dominated_points() -> None:
    rng = np.random.default_rng(4)
    x, y = rng.random(60), rng.random(60)
    x[5], y[5] = math.nan, 2.0  # a nan point is never on the front
    front = pareto_front(x, y)
    assert not front[5]
    for i in range(60):
        if i == 5:
            continue
        dominated = any(x[j] <= x[i] and y[j] >= y[i] and (x[j] < x[i] or y[j] > y[i])
                        for j in range(60) if j != 5)  # fmt: skip
        assert front[i] == (not dominated)


def test_paired_bootstrap_covers_a_known_shift_and_not_zero() -> None:
    rng = np.random.default_rng(1)
    b = rng.normal(0.5, 0.1, 200)
    a = b + 0.02 + rng.normal(0.0, 0.005, 200)
    d, lo, hi = paired_bootstrap(a, b, resamples=2000, seed=3)
    assert lo < 0.02 < hi and lo > 0.0 and d == pytest.approx(np.mean(a - b))
    same = paired_bootstrap(b, b)
    assert same == (0.0, 0.0, 0.0)
    with pytest.raises(ParameterError):
        paired_bootstrap([], [])


def _brute_best(x: np.ndarray, y: np.ndarray, budget: float) -> float | None:
    """The most mean clearance over every choice of one path per pair (None: none fits)."""
    cols = [j for j in range(x.shape[1]) if np.isfinite(x[:, j]).any()]
    if not cols:
        return None
    options = [[i for i in range(x.shape[0]) if np.isfinite(x[i, j])] for j in cols]
    best = None
    for choice in itertools.product(*options):
        if np.mean([x[c, j] for c, j in zip(choice, cols, strict=True)]) <= budget + 1e-9:
            got = float(np.mean([y[c, j] for c, j in zip(choice, cols, strict=True)]))
            best = got if best is None else max(best, got)
    return best


@settings(max_examples=150, deadline=None)
@given(
    st.integers(1, 4).flatmap(
        lambda p: st.integers(1, 4).flatmap(
            lambda n: st.tuples(
                st.lists(
                    st.lists(st.one_of(st.none(), st.integers(-300, 1500)), min_size=n, max_size=n),
                    min_size=p,
                    max_size=p,
                ),
                st.lists(
                    st.lists(st.floats(0.0, 2.0), min_size=n, max_size=n), min_size=p, max_size=p
                ),
            )
        )
    ),
    st.integers(0, 1000),
)
def test_best_pick_is_the_exact_best_choice_within_the_budget(
    xy: tuple[list[list[int | None]], list[list[float]]], budget_cpct: int
) -> None:
    # Extra lengths on the pick's 0.01 % grid, so the dynamic programme is exact.
    x = np.array([[np.nan if v is None else v / 100.0 for v in row] for row in xy[0]])
    y = np.array(xy[1])
    budget = budget_cpct / 100.0
    want = _brute_best(x, y, budget)
    if want is None:
        if np.isfinite(x).any():
            with pytest.raises(ParameterError, match="within"):
                best_pick(x, y, budget)
        return
    pick = best_pick(x, y, budget)
    cols = np.flatnonzero(np.isfinite(x).any(axis=0))
    assert (pick[cols] >= 0).all() and (pick[np.setdiff1d(np.arange(x.shape[1]), cols)] == -1).all()
    assert np.mean(x[pick[cols], cols]) <= budget + 1e-9
    assert np.mean(y[pick[cols], cols]) == pytest.approx(want, abs=1e-12)


def test_best_pick_spends_the_budget_where_it_buys_most_and_refuses_bad_input() -> None:
    # Pair 0 gains 0.1 m for +10 %, pair 1 gains 0.4 m: at +5 % on average only pair 1
    # can take its detour, at +10 % both.
    x = [[0.0, 0.0], [10.0, 10.0]]
    y = [[0.5, 0.5], [0.6, 0.9]]
    assert best_pick(x, y, 5.0).tolist() == [0, 1]
    assert best_pick(x, y, 10.0).tolist() == [1, 1]
    assert best_pick(x, y, 0.0).tolist() == [0, 0]
    # Smoothed paths shorter than the baseline pay for detours elsewhere.
    assert best_pick([[-6.0, 0.0], [0.0, 4.0]], [[0.1, 0.2], [0.3, 0.9]], 0.0).tolist() == [0, 1]
    with pytest.raises(ParameterError, match="one shape"):
        best_pick([[0.0]], [[0.0, 1.0]], 5.0)
    with pytest.raises(ParameterError, match="budget_pct"):
        best_pick(x, y, math.nan)
    with pytest.raises(ParameterError, match=r"within \+1 %"):
        best_pick([[2.0]], [[0.5]], 1.0)


def test_the_sweep_has_every_knob_and_marks_nav2_defaults() -> None:
    variants = default_variants()
    assert variants[0].family == "astar" and len(variants) == 1 + 10 + 10 + 80 + 189 + 12 + 12
    bands = [v.penalty for v in variants if v.family == "band"]
    assert {(b.preferred_clearance, b.weight, b.penalty_exponent) for b in bands if b} == {
        (pref, lam, p) for pref in (0.4, 0.6, 0.8, 1.2, 2.0, 3.0, 4.5)
        for lam in (0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0)
        for p in (1.0, 2.0, 4.0)
    }  # fmt: skip
    shipped = {v.shipped for v in variants if v.shipped}
    assert shipped == set(SHIPPED.values())
    default = PenaltyParams()  # our --penalty inflation defaults are nav2_params.yaml's
    marked = next(v for v in variants if v.shipped.startswith("nav2_params"))
    assert marked.penalty is not None
    assert (marked.penalty.inflation_radius, marked.penalty.cost_scaling_factor,
            marked.penalty.cost_travel_multiplier) == (default.inflation_radius,
            default.cost_scaling_factor, default.cost_travel_multiplier)  # fmt: skip


def _row(method: str, variant: str, extra: float, mean: float) -> VariantSummary:
    family, _, smooth = method.partition("+")
    return VariantSummary(variant, family, smooth or "none", "", variant, extra, mean, mean,  # type: ignore[arg-type]
                          mean, 50.0, 1.0, 2.0, 1.0)  # fmt: skip


def test_leaders_take_each_methods_best_within_the_budget() -> None:
    rows = [_row("path", "a", 1.0, 0.40), _row("path", "b", 4.0, 0.50), _row("path", "c", 9.0, 0.60),
            _row("inflation", "d", 4.9, 0.52), _row("inflation", "e", 5.1, 0.70),
            _row("astar", "A*", 0.0, 0.30)]  # fmt: skip
    at5 = leaders(rows, 5.0, "mean")
    assert [(r.variant, r.mean_clearance_m) for r in at5] == [
        ("d", 0.52),
        ("b", 0.50),
        ("A*", 0.30),
    ]
    assert [r.variant for r in leaders(rows, 10.0, "mean")] == ["e", "c", "A*"]


def test_config_refusals() -> None:
    with pytest.raises(ParameterError, match="A\\*"):
        ParetoConfig(variants=(Variant("path", "λ=1", SearchParams(), PenaltyParams()),))
    with pytest.raises(ParameterError, match="none"):
        ParetoConfig(smoothing=("shortcut",))
    with pytest.raises(ParameterError, match="controller"):
        ParetoConfig(controllers=("nope",))


def _rooms() -> OccupancyGrid:
    occ = np.zeros((60, 90), dtype=bool)
    occ[[0, -1], :] = occ[:, [0, -1]] = True
    occ[20:40, 25:30] = True
    occ[:25, 55:58] = True
    occ[35:, 55:58] = True
    return OccupancyGrid(occ, resolution_m=0.05, name="rooms")


SMALL = dict(pairs=6, min_distance_m=1.0, closed_loop_pairs=1, bootstrap=200,
             controllers=("pure-pursuit", "regulated"))  # fmt: skip


def test_a_small_run_end_to_end() -> None:
    variants = default_variants()
    cfg = ParetoConfig(variants=variants[:1] + variants[1:21:3] + variants[21::9], **SMALL)  # type: ignore[arg-type]
    r = run_pareto(_rooms(), cfg)
    assert len(r.pairs) == 6 and r.floor_m == pytest.approx(0.3)
    low = "preferred-clearance band P=0.4"
    assert any(s.variant.startswith(low) for s in r.summary)
    # A band at or below the floor (a robot 0.2 m larger: 0.5 m) is left out.
    big = run_pareto(_rooms(), replace(cfg, robot_radius_m=0.4, closed_loop_pairs=0))
    assert any(s.family == "band" for s in big.summary)
    assert not any(s.variant.startswith(low) for s in big.summary)
    by = {(s.variant, s.smooth): s for s in r.summary}
    assert by[("A*", "none")].extra_length_pct == 0.0
    for s in r.summary:
        # Every path keeps the floor; smoothing never lengthens past the grid path.
        assert s.worst_clearance_m >= r.floor_m - 1e-9
        if s.smooth != "none":
            assert s.extra_length_pct <= by[(s.variant, "none")].extra_length_pct + 1e-9
        if s.family != "astar":
            assert s.mean_clearance_m >= by[("A*", "none")].mean_clearance_m - 0.05
    assert {v.budget_pct for v in r.verdicts} == {2.0, 5.0, 10.0}
    for v in r.verdicts:
        clear = [c for _, _, c, _ in v.ranking]
        assert clear == sorted(clear, reverse=True)
        assert all(extra <= v.budget_pct + 1e-9 for *_, extra in v.ranking)
        # The best pick chooses among every planned path, the leader's among them: it
        # keeps at least the leader's clearance (less one 0.01 % length step of rounding).
        assert v.best_pick_m >= clear[0] - 1e-3
        assert v.headroom_m >= -1e-3
        assert v.saturated == (not (v.headroom_ci_low_m > 0 and v.headroom_m >= 1e-3))
        assert v.headroom_words.startswith("the best pick of all paths")
    assert r.closed_loop and {c.controller for c in r.closed_loop} == {"pure-pursuit", "regulated"}
    assert all(c.runs == 1 for c in r.closed_loop)


def test_the_command_prints_json_and_writes_the_figure(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from clearnav.maps import write_npy_map

    path = tmp_path / "rooms.npy"
    write_npy_map(_rooms(), path)
    code = main(["bench", "pareto", str(path), "--resolution", "0.05", "--pairs", "3",
                 "--min-distance-m", "1", "--closed-loop-pairs", "0", "--bootstrap", "100",
                 "--smooth", "shortcut", "--json", "--plot", str(tmp_path / "figs")])  # fmt: skip
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    (m,) = data["maps"]
    assert {s["smooth"] for s in m["summary"]} == {"none", "shortcut"}
    assert m["verdicts"] and m["closed_loop"] == []
    assert (tmp_path / "figs" / f"pareto-{m['map']}.png").stat().st_size > 20_000


def test_bad_flags_are_refused(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "pareto", "scenario:doorway", "--smooth", "spline"]) == 2
    assert "--smooth 'spline'" in capsys.readouterr().err
    assert main(["bench", "pareto", "scenario:doorway", "--pairs", "0"]) == 2
    assert "--pairs must be" in capsys.readouterr().err
    assert main(["bench", "pareto", "no-such-map.yaml"]) == 2


def test_zones_are_kept_out_of_every_pair_and_path(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from clearnav.grid import KeepoutZone, Zones

    # Keep-out over the left room (x < 1.2 m): every pair is drawn in the rest, and the
    # paths, whose clearance is to the zone's edge as to a wall, stay out of it too.
    zones = Zones(keepout=(KeepoutZone([[0.0, 0.0], [1.2, 0.0], [1.2, 3.0], [0.0, 3.0]]),))
    variants = default_variants()
    small = {**SMALL, "closed_loop_pairs": 0}
    cfg = ParetoConfig(variants=variants[:1] + variants[1:21:5], **small)  # type: ignore[arg-type]
    plain = run_pareto(_rooms(), cfg)
    kept = run_pareto(_rooms(), replace(cfg, zones=zones))
    res = 0.05
    assert any(min(p.start[0], p.goal[0]) * res < 1.2 for p in plain.pairs)
    for p in kept.pairs:
        assert min(p.start[0], p.goal[0]) * res > 1.2 + 0.3  # the floor around the zone
    assert all(r.min_clearance_m >= kept.floor_m - 1e-9 for r in kept.records if r.found)
    # The commands take --zones for one map, and say why not for several.
    layer = tmp_path / "hall.yaml"
    layer.write_text("keepout:\n  - name: hall\n    polygon: [[4, 4], [8, 4], [8, 8], [4, 8]]\n")
    for cmd in (["pareto", "--smooth", "none", "--closed-loop-pairs", "0"], ["replan"]):
        code = main(["bench", *cmd, "scenario:open-world", "--pairs", "2", "--zones", str(layer),
                     "--json", "--quiet"])  # fmt: skip
        assert code == 0
        assert [z["name"] for z in json.loads(capsys.readouterr().out)["zones"]] == ["hall"]
        code = main(["bench", *cmd, "scenario:open-world", "scenario:u-trap", "--zones",
                     str(layer)])  # fmt: skip
        assert code == 2 and "give one MAP with them, got 2 maps" in capsys.readouterr().err
