"""One world for planner, controller and simulator: the defects it fixed, run as a user would.

Each test drives the ``clearnav`` command line. Before the navigation map, each
of these failed: the planner saw an open map edge the robot then hit (1), the
plain planners ignored the robot's radius (2), ``d_min = radius / resolution``
measured to obstacle cell centres left no margin (3), and the regulated
controller kept a 0.2 m radius whatever the robot's (4).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from clearnav.cli.main import main
from clearnav.control import CONTROLLERS
from clearnav.grid import OccupancyGrid
from clearnav.maps import get_scenario
from clearnav.planning import PLANNERS
from tests.support.swept_disc import swept_disc_margin_m

OPEN_WORLD = ["scenario:open-world", "--world", "--start", "-8.9", "-8.9", "0.785",
              "--goal", "8.9", "8.9"]  # fmt: skip
PLAN_OW = [*OPEN_WORLD[:5], *OPEN_WORLD[6:]]


def run_json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> tuple[int, dict]:
    code = main([*argv, "--json"])
    return code, json.loads(capsys.readouterr().out)


# 1 -- the planner and the robot see the same map edge ----------------------------------
@pytest.mark.parametrize("controller", list(CONTROLLERS))
@pytest.mark.parametrize("radius", ["0.1", "0.2", "0.3"])
def test_open_world_reaches_the_goal_without_contact(
    capsys: pytest.CaptureFixture[str], controller: str, radius: str
) -> None:
    code, out = run_json(capsys, ["simulate", *OPEN_WORLD, "--controller", controller,
                                  "--robot-radius", radius])  # fmt: skip
    assert (code, out["outcome"], out["contacts"]) == (0, "reached", 0)
    assert out["robot_radius_m"] == float(radius)
    assert out["min_margin_m"] > 0.0


def test_open_world_at_default_flags_reaches_the_goal(capsys: pytest.CaptureFixture[str]) -> None:
    code, out = run_json(capsys, ["simulate", *OPEN_WORLD])
    assert (code, out["outcome"], out["contacts"]) == (0, "reached", 0)
    assert out["plan"]["border"] == "obstacle"


def test_the_plan_keeps_off_the_map_edge_unless_the_border_is_open(
    capsys: pytest.CaptureFixture[str],
) -> None:
    _, walled = run_json(capsys, ["plan", *PLAN_OW])
    path = np.array(walled["path"])
    assert walled["border"] == "obstacle"
    # The robot's 0.2 m disc needs its centre at least a cell inside the edge (0.2 m/cell).
    assert path.min() >= 1 and path.max() <= 98
    _, open_ = run_json(capsys, ["plan", *PLAN_OW,
                                 "--border", "open"])  # fmt: skip
    assert open_["border"] == "open"
    # The paper's open border: clearance grows towards the edge, and the path runs along it.
    assert (np.array(open_["path"]) == 0).any()


def test_unknown_free_opens_the_border_by_default(capsys: pytest.CaptureFixture[str]) -> None:
    _, out = run_json(capsys, ["plan", "scenario:open-world", "--start", "5", "5", "--goal",
                               "95", "95", "--unknown", "free"])  # fmt: skip
    assert out["border"] == "open"


# 2 -- every planner keeps the robot's clearance floor ----------------------------------
@pytest.mark.parametrize("planner", list(PLANNERS))
def test_every_planner_takes_the_robot_radius(
    capsys: pytest.CaptureFixture[str], planner: str
) -> None:
    code, out = run_json(capsys, ["plan", *PLAN_OW,
                                  "--planner", planner, "--robot-radius", "0.3"])  # fmt: skip
    assert code == 0, out
    assert out["robot_radius_m"] == 0.3 and out["floor_to"] == "edges"
    grid = get_scenario("open-world").grid
    margin = swept_disc_margin_m(grid, grid.blocked(), np.array(out["path_world"]), 0.3)
    assert margin >= -1e-9


def test_simulate_with_astar_plans_for_the_robot(capsys: pytest.CaptureFixture[str]) -> None:
    code, out = run_json(capsys, ["simulate", *OPEN_WORLD, "--planner", "astar",
                                  "--robot-radius", "0.3"])  # fmt: skip
    assert out["plan"]["robot_radius_m"] == 0.3
    assert out["plan"]["d_min"] == pytest.approx((0.3 + 0.1) / 0.2)  # radius + safety margin
    # A shortest path grazes the floor at corners, where the regulated controller's
    # collision check may stop the robot (Nav2 would abort): never a contact.
    assert out["contacts"] == 0
    assert (code == 0) == (out["outcome"] == "reached")


# 3 -- the radius is measured to obstacle edges -----------------------------------------
def _post(tmp_path: Path) -> Path:
    """A 12x9 room at 1 m/cell with one post at (6, 4); saved as a .npy (True = occupied)."""
    occ = np.zeros((9, 12), dtype=bool)
    occ[4, 6] = True
    path = tmp_path / "post.npy"
    np.save(path, occ)
    return path


def test_a_radius_plan_clears_the_swept_disc_where_d_min_does_not(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    room = _post(tmp_path)
    grid = OccupancyGrid(np.load(room))
    common = ["plan", str(room), "--start", "1", "4", "--goal", "10", "4", "--planner", "astar",
              "--border", "open"]  # fmt: skip
    # d_min = radius / resolution, the paper's rule: centres 1 cell from the post's centre.
    _, centres = run_json(capsys, [*common, "--d-min", "1"])
    assert centres["floor_to"] == "centres"
    assert swept_disc_margin_m(grid, grid.blocked(), np.array(centres["path_world"]), 1.0,
                               border=False) < -0.4  # fmt: skip
    _, edges = run_json(capsys, [*common, "--robot-radius", "1"])
    assert edges["floor_to"] == "edges"
    assert swept_disc_margin_m(grid, grid.blocked(), np.array(edges["path_world"]), 1.0,
                               border=False) >= -1e-9  # fmt: skip


def test_help_says_what_each_floor_measures(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["plan", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "measured to obstacle edges" in text
    assert "centre-to-centre clearance" in text


# 4 -- the regulated controller gets the robot's radius; one map per command ---------------
def test_simulate_builds_one_navigation_map_and_the_controller_uses_its_radius(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import clearnav.control.regulated as regulated
    import clearnav.grid.navmap as navmap

    builds: list[float] = []
    radii: list[float] = []
    real_build = navmap.NavigationMap.build.__func__  # type: ignore[attr-defined]
    real_init = regulated.RegulatedPurePursuit.__init__

    def build(cls, grid, params=None, *, robot_radius_m=0.0):  # type: ignore[no-untyped-def]
        builds.append(robot_radius_m)
        return real_build(cls, grid, params, robot_radius_m=robot_radius_m)

    def init(self, world, params=None):  # type: ignore[no-untyped-def]
        real_init(self, world, params)
        radii.append(self._footprint.radius_m)

    monkeypatch.setattr(navmap.NavigationMap, "build", classmethod(build))
    monkeypatch.setattr(regulated.RegulatedPurePursuit, "__init__", init)
    # A fresh grid object so the navigation-map cache cannot answer.
    monkeypatch.setattr("clearnav.maps.load_map",
                        lambda _name, **_kw: get_scenario("open-world").grid.__class__(
                            get_scenario("open-world").grid.occupied,
                            resolution_m=0.2, origin_x_m=-10.0, origin_y_m=-10.0))  # fmt: skip
    code, out = run_json(capsys, ["simulate", *OPEN_WORLD, "--controller", "regulated",
                                  "--robot-radius", "0.35"])  # fmt: skip
    assert code == 0, out
    assert builds == [0.35]
    assert radii == [0.35]
