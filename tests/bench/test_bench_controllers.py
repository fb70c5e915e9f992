"""``clearnav bench controllers``: the closed-loop table, its contract and what it shows."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from clearnav.bench.controllers import controller_table
from clearnav.cli.main import main
from clearnav.errors import ParameterError
from clearnav.grid import ClearanceParams


def test_clearance_plans_are_followed_without_contact() -> None:
    rows = controller_table(["corridor", "doorway"])
    assert len(rows) == 2 * 2 * 4
    # Every planner keeps the robot's disc plus the safety margin clear of obstacle
    # edges, so A* plans are as legal for the robot as Clearance A*'s.
    for r in rows:
        assert r.outcome == "reached" and r.contacts == 0, r
        assert r.min_margin_m > 0.0
    # Without the safety margin any shortest path (tie_break="none") grazes the floor at
    # corners, which the controllers cut: contacts (or, for the regulated one, a stop).
    bare = controller_table(["corridor"], planners=["astar"], tie_break="none",
                            clearance=ClearanceParams(safety_margin_m=0.0))  # fmt: skip
    assert all(r.contacts > 0 for r in bare if r.controller != "regulated")
    assert all(r.contacts == 0 for r in bare if r.controller == "regulated")
    # The clearance tie-break's shortest path keeps the middle of the corridor: no
    # contact for any controller, a third of a metre to spare, at the same length.
    clear = controller_table(["corridor"], planners=["astar"],
                             clearance=ClearanceParams(safety_margin_m=0.0))  # fmt: skip
    assert all(r.outcome == "reached" and r.contacts == 0 for r in clear)
    assert min(r.min_margin_m for r in clear) > 0.3
    assert {r.plan_length_m for r in clear} == {r.plan_length_m for r in bare}


def test_runs_are_deterministic() -> None:
    a = controller_table(["shortcut"], controllers=["paper"])
    b = controller_table(["shortcut"], controllers=["paper"])
    assert [r.as_dict() for r in a] == [r.as_dict() for r in b]


def test_corner_start_is_reported_not_raised() -> None:
    rows = controller_table(["u-trap"], controllers=["paper"])
    assert {r.outcome for r in rows} == {"start_blocked"}


@pytest.mark.parametrize(
    ("kwargs", "fragment"),
    [
        ({"scenarios": ["nowhere"]}, "unknown scenario"),
        ({"planners": ["rrt"]}, "planner"),
        ({"controllers": ["mpc"]}, "controller"),
        ({"weight": -1.0}, "weight"),
    ],
)
def test_bad_arguments(kwargs: dict[str, object], fragment: str) -> None:
    with pytest.raises(ParameterError, match=fragment):
        controller_table(**kwargs)  # type: ignore[arg-type]


def test_cli_json_and_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["bench", "controllers", "--scenarios", "shortcut", "--controllers",
                 "paper,adaptive", "--json", "--plot", str(tmp_path)])  # fmt: skip
    assert code == 0
    rows = json.loads(capsys.readouterr().out)
    keys = {"scenario", "planner", "lambda", "controller", "outcome", "time_s", "contacts",
            "min_clearance_m", "cross_track_mean_m", "cross_track_max_m"}  # fmt: skip
    assert len(rows) == 4 and keys <= rows[0].keys()
    assert (tmp_path / "controllers_shortcut.png").read_bytes()[:4] == b"\x89PNG"


def test_cli_bad_scenario_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "controllers", "--scenarios", "atlantis"]) == 2
    assert "unknown scenario" in capsys.readouterr().err


def test_controller_parameters_and_the_goal_tolerance_reach_the_runs(
    capsys: pytest.CaptureFixture[str],
) -> None:
    default = controller_table(["shortcut"], planners=["astar"], controllers=["pure-pursuit"])
    loose = controller_table(["shortcut"], planners=["astar"], controllers=["pure-pursuit"],
                             controller_params={"pure-pursuit": {"goal_tolerance_m": 0.6}})  # fmt: skip
    assert loose[0].outcome == "reached" and loose[0].time_s < default[0].time_s
    with pytest.raises(ParameterError, match="lookahead_m"):
        controller_table(["shortcut"], controllers=["paper"],
                         controller_params={"paper": {"lookahead_m": -1.0}})  # fmt: skip
    argv = ["bench", "controllers", "--scenarios", "shortcut", "--planners", "astar",
            "--controllers", "pure-pursuit", "--json"]  # fmt: skip
    assert main([*argv, "--goal-tolerance", "0.6"]) == 0
    # JSON keeps 12 significant digits.
    assert json.loads(capsys.readouterr().out)[0]["time_s"] == pytest.approx(loose[0].time_s)
    assert main([*argv, "--pure-pursuit-desired-speed-mps", "0.3"]) == 0
    assert json.loads(capsys.readouterr().out)[0]["time_s"] > 1.5 * default[0].time_s
