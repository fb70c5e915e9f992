"""``--smooth`` through the commands: plan's JSON and text, simulate follows it, refusals."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from clearnav.cli.main import main
from clearnav.grid import navigation_map
from clearnav.grid.continuous import ClearanceField
from clearnav.maps import get_scenario
from tests.cli.test_plan_command import run_error, run_json

QUERY = ("scenario:warehouse", "--start", "20", "20", "--goal", "243", "163")


@pytest.mark.parametrize("mode", ["shortcut", "elastic"])
@pytest.mark.parametrize("planner", ["astar", "clearance-astar"])
def test_plan_json_carries_the_smoothed_path_and_keeps_the_floor(
    capsys: pytest.CaptureFixture[str], mode: str, planner: str
) -> None:
    code, data = run_json(capsys, "plan", *QUERY, "--planner", planner, "--smooth", mode)
    assert code == 0 and data["smooth"] == mode
    s = data["smoothed"]
    assert isinstance(s, dict)
    pts = np.array(s["path_world"])
    assert pts[0].tolist() == data["path_world"][0] and pts[-1].tolist() == data["path_world"][-1]
    assert s["length_m"] <= s["grid"]["length_m"] + 1e-9
    assert s["grid"]["length_m"] == pytest.approx(data["length_m"])
    assert s["measured_to"] == "obstacle edges"
    for key in ("max_curvature_per_m", "mean_curvature_per_m", "max_heading_change_rad",
                "total_heading_change_rad", "min_clearance_m", "mean_clearance_m"):  # fmt: skip
        assert key in s and key in s["grid"]
    assert s["total_heading_change_rad"] <= s["grid"]["total_heading_change_rad"] + 1e-9
    nav = navigation_map(get_scenario("warehouse").grid, robot_radius_m=0.2)
    field = ClearanceField(nav)
    assert s["floor_m"] >= field.floor_m - 1e-9
    # JSON rounds the points to 1e-6 m: allow that much below the floor.
    assert field.keeps(pts, s["floor_m"] - 2e-6)
    if planner == "clearance-astar":
        assert s["min_clearance_m"] >= s["grid"]["min_clearance_m"] - 1e-9


def test_without_smooth_the_json_says_none_and_has_no_smoothed_block(
    capsys: pytest.CaptureFixture[str],
) -> None:
    _, data = run_json(capsys, "plan", *QUERY)
    assert data["smooth"] == "none" and "smoothed" not in data


def test_plan_text_and_figure(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "plan.png"
    assert main(["plan", *QUERY, "--smooth", "elastic", "--plot", str(out)]) == 0
    text = capsys.readouterr().out
    assert "smoothed (elastic" in text and "keeps >= 0.3" in text
    assert "curvature max" in text and "(grid " in text
    assert out.stat().st_size > 10_000


def test_elastic_flags_need_elastic(capsys: pytest.CaptureFixture[str]) -> None:
    err = run_error(capsys, "plan", *QUERY, "--smooth", "shortcut", "--smooth-w-data", "0.1")
    assert "--smooth-w-data applies to --smooth elastic only" in err
    err = run_error(capsys, "plan", *QUERY, "--min-turning-radius", "0.4")
    assert "--min-turning-radius applies to --smooth elastic only" in err


def test_a_turning_limit_is_reported(capsys: pytest.CaptureFixture[str]) -> None:
    _, data = run_json(capsys, "plan", *QUERY, "--smooth", "elastic", "--min-turning-radius", "0.4")
    assert data["smoothed"]["curvature_limit_met"] in (True, False)  # type: ignore[index]


def test_simulate_follows_the_smoothed_path(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["simulate", *QUERY, "--smooth", "elastic", "--controller", "pure-pursuit",
                 "--json"])  # fmt: skip
    data = json.loads(capsys.readouterr().out)
    assert data["followed"] == "smoothed (elastic)"
    assert data["plan"]["smoothed"]["path_world"]
    assert code in (0, 1)
    _ = main(["simulate", *QUERY, "--controller", "pure-pursuit", "--json"])
    assert json.loads(capsys.readouterr().out)["followed"] == "grid"
