"""Issue 8, items 5 and 6: one Safe% in metres tied to the robot, metres in the text output,
JSON floats without binary noise."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from clearnav.cli.main import main
from clearnav.errors import ParameterError
from clearnav.grid import OccupancyGrid
from clearnav.grid.navmap import navigation_map
from clearnav.maps import get_scenario
from clearnav.planning import PAPER_SAFE_CELLS, MetricsParams, astar, path_metrics


def run_json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict[str, object]:
    assert main([*argv, "--json"]) in (0, 1)
    data: dict[str, object] = json.loads(capsys.readouterr().out)
    return data


def test_safe_rule_is_in_metres_and_follows_the_robot_not_the_resolution() -> None:
    # The same room at 0.05 and 0.1 m/cell: a 3-cell rule would mean 0.15 m and 0.3 m.
    # The metre rule asks the same 0.2 + 0.3 m of both.
    picture = np.zeros((40, 80), dtype=bool)
    picture[20, :] = True  # a wall along y
    fine = OccupancyGrid(np.repeat(np.repeat(picture, 2, 0), 2, 1), resolution_m=0.05)
    coarse = OccupancyGrid(picture, resolution_m=0.1)
    fractions = []
    for grid, scale in ((fine, 2), (coarse, 1)):
        nav = navigation_map(grid, robot_radius_m=0.2)
        # A straight row of cells from 0.05 m to 1.95 m away from the wall's edge.
        ys = np.arange(21 * scale, 40 * scale)
        path = np.column_stack([np.full_like(ys, 10 * scale), ys])
        m = path_metrics(path, nav)
        gaps_m = nav.body_clearance.distance_cells[ys, 10 * scale] * grid.resolution_m
        assert m.safe_fraction == pytest.approx(np.mean(gaps_m >= 0.5))
        assert m.safe_rule == ("robot disc keeps >= 0.3 m to obstacle edges (centre >= 0.5 m)")
        fractions.append(m.safe_fraction)
    # Both judge "at least 0.5 m from the wall's edge", so both are about three quarters.
    assert fractions[0] == pytest.approx(fractions[1], abs=0.03)


def test_safe_margin_is_a_parameter_and_the_paper_rule_stays_available() -> None:
    s = get_scenario("warehouse")
    nav = navigation_map(s.grid, robot_radius_m=0.2)
    r = astar(nav, s.start_cell, s.goal_cell)
    wide, narrow = path_metrics(r, nav, safe_margin_m=0.5), path_metrics(r, nav, safe_margin_m=0.1)
    assert wide.safe_fraction < narrow.safe_fraction == 1.0  # 0.1 m is the planners' own floor
    paper = path_metrics(r, nav, safe_clearance=PAPER_SAFE_CELLS)
    assert paper.safe_rule == "centre clearance >= 3 cells (the paper)"
    assert MetricsParams().safe_margin_m == 0.3
    with pytest.raises(ParameterError, match="safe_margin"):
        MetricsParams(safe_margin_m=-1.0)
    with pytest.raises(ParameterError, match="not both"):
        path_metrics(r, nav, safe_clearance=3, safe_margin_m=0.2)
    with pytest.raises(ParameterError, match="needs a NavigationMap"):
        path_metrics(r, nav.clearance, safe_margin_m=0.2)


def test_plan_prints_safe_beside_its_rule_and_the_flag_changes_it(
    capsys: pytest.CaptureFixture[str],
) -> None:
    argv = ["plan", "scenario:warehouse", "--start", "20", "20", "--goal", "243", "163",
            "--planner", "astar"]  # fmt: skip
    assert main(argv) == 0
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if x.strip().startswith("safe "))
    assert re.fullmatch(
        r"  safe \d+\.\d% of path cells: robot disc keeps >= 0\.3 m to obstacle edges "
        r"\(centre >= 0\.5 m\)",
        line,
    ), line
    default = run_json(capsys, *argv)
    wider = run_json(capsys, *argv, "--safe-margin", "0.6")
    assert default["safe_rule"] != wider["safe_rule"]
    assert float(wider["safe_pct"]) < float(default["safe_pct"]) < 100.0  # type: ignore[arg-type]


def test_every_bench_states_one_metre_rule(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "scenarios", "--scenarios", "warehouse,dense", "--repeats", "1"]) == 0
    out = capsys.readouterr().out
    rules = re.findall(r"Safe% = path cells where (.*)", out)
    assert rules == ["robot disc keeps >= 0.3 m to obstacle edges (centre >= 0.5 m)",
                     "robot disc keeps >= 0.3 m to obstacle edges (centre >= 0.3 m)"]  # fmt: skip


def test_the_paper_mode_keeps_three_cells_and_says_so(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "paper", "--compat", "seed", "--repeats", "1"]) == 0
    out = capsys.readouterr().out
    assert out.count("Safe% = path cells where centre clearance >= 3 cells (the paper)") == 4
    data = run_json(capsys, "plan", "scenario:dense", "--start", "0", "0", "--goal", "59", "59",
                    "--compat", "seed")  # fmt: skip
    assert data["safe_rule"] == "centre clearance >= 3 cells (the paper)"
    assert main(["plan", "scenario:dense", "--start", "0", "0", "--goal", "59", "59",
                 "--compat", "seed", "--safe-margin", "0.2"]) == 2  # fmt: skip
    assert "--safe-margin" in capsys.readouterr().err


def test_text_output_gives_metres_beside_cells(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["plan", "scenario:warehouse", "--start", "20", "20", "--goal", "243", "163"]) == 0
    out = capsys.readouterr().out
    assert (
        "start cell (20, 20) at (1.025, 1.025) m -> goal cell (243, 163) at (12.175, 8.175) m"
        in out
    )
    assert re.search(r"length \d+\.\d\d m \(\d+\.\d\d cells", out)
    assert re.search(
        r"min \d\.\d{3} m \(\d+\.\d\d cells\), mean \d\.\d{3} m \(\d+\.\d\d cells\)", out
    )
    assert main(["plan", "scenario:dense", "--start", "0", "0", "--goal", "59", "59",
                 "--compat", "seed", "--d-min", "2"]) == 0  # fmt: skip
    assert "d_min 2 cells (0.4 m) between cell centres" in capsys.readouterr().out


def test_json_keeps_inputs_and_has_no_float_noise(capsys: pytest.CaptureFixture[str]) -> None:
    # 0.42 / 0.2 is 2.0999999999999996 and 12 * 0.05 is 0.6000000000000001 in floating point.
    data = run_json(capsys, "plan", "scenario:dense", "--start", "0", "0", "--goal", "59", "59",
                    "--compat", "seed", "--robot-radius", "0.42")  # fmt: skip
    assert data["d_min"] == 2.1 and data["d_min_m"] == 0.42 and data["robot_radius_m"] == 0.42
    corridor = run_json(capsys, "plan", "scenario:corridor", "--start", "20", "104", "--goal",
                        "260", "16")  # fmt: skip
    assert corridor["min_clearance_m"] == 0.6
    # Timings are measured, not computed from inputs: a wall time of exactly 970 µs reads
    # 0.9700000009 ms (a nanosecond clock in float seconds), about once in a thousand runs.
    timings = {k for k in corridor if k.endswith("_ms")}
    text = json.dumps({k: v for k, v in corridor.items() if k not in timings})
    assert not re.search(r"\d\.\d*(0000000|9999999)\d", text), "float noise in the JSON"
