"""``clearnav simulate``: outcomes, the JSON contract, outputs and bad input."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from clearnav.cli.main import main
from clearnav.control import make_controller
from clearnav.grid import navigation_map
from clearnav.maps import get_scenario
from clearnav.robot import RobotState

KEYS = {
    "outcome", "time_s", "length_m", "contacts", "min_clearance_m", "mean_clearance_m",
    "cross_track_mean_m", "cross_track_max_m",
}  # fmt: skip
OPEN_WORLD = ["scenario:open-world", "--start", "5", "5", "--goal", "95", "95"]


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.mark.parametrize("controller", ["paper", "pure-pursuit", "adaptive", "regulated"])
def test_every_controller_reaches_the_goal(
    controller: str, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = run(capsys, "simulate", *OPEN_WORLD, "--controller", controller, "--json")
    assert code == 0
    data = json.loads(out)
    assert data.keys() >= KEYS
    assert data["outcome"] == "reached" and data["contacts"] == 0
    assert data["min_clearance_m"] > data["robot_radius_m"]
    assert data["plan"]["status"] == "found" and data["plan"]["d_min"] == pytest.approx(1.5)


def test_world_start_with_yaw(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(
        capsys, "simulate", "scenario:corridor", "--world", "--start", "1.0", "5.2", "-1.57",
        "--goal", "13.0", "0.8", "--json",
    )  # fmt: skip
    assert code == 0 and json.loads(out)["outcome"] == "reached"


def test_unreachable_goal_is_an_outcome(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    grid = np.zeros((20, 20), dtype=bool)
    grid[:, 10] = True
    np.save(tmp_path / "wall.npy", grid)
    code, out, _ = run(
        capsys, "simulate", str(tmp_path / "wall.npy"), "--start", "2", "2", "--goal", "17", "17",
        "--robot-radius", "0.2", "--json",
    )  # fmt: skip
    assert code == 1
    data = json.loads(out)
    assert data["outcome"] == "no_path" and data["time_s"] is None


def test_outputs_are_written(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, _ = run(
        capsys, "simulate", "scenario:doorway", "--world", "--start", "1", "1", "--goal", "9",
        "1.2", "--plot", str(tmp_path / "run.png"), "--animate", str(tmp_path / "run.gif"),
        "--bag", str(tmp_path / "bag"),
    )  # fmt: skip
    assert code == 0
    assert (tmp_path / "run.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "run.gif").read_bytes()[:3] == b"GIF"
    assert "mcap" in (tmp_path / "bag" / "metadata.yaml").read_text()


@pytest.mark.parametrize(
    ("extra", "fragment"),
    [
        (["--dt", "0"], "--dt must be in (0, 10]"),
        (["--dt", "nan"], "--dt must be a finite number"),
        (["--robot-radius", "-0.1"], "radius"),
        (["--max-time", "-5"], "--max-time must be > 0"),
        (["--animate", "/no/such/dir/a.gif"], "does not exist"),
        (["--animate", "run.avi"], ".gif or .mp4"),
        (["--plot", "/no/such/dir/a.png"], "does not exist"),
    ],
)
def test_bad_input_exits_2(
    extra: list[str], fragment: str, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, err = run(capsys, "simulate", *OPEN_WORLD, *extra)
    assert code == 2, err
    assert fragment in err and "Traceback" not in err


def test_start_inside_an_obstacle_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "simulate", "scenario:open-world", "--start", "50", "70", "--goal",
                       "95", "95")  # fmt: skip
    assert code == 2 and "occupied" in err


def test_existing_bag_folder_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "bag").mkdir()
    code, _, err = run(capsys, "simulate", *OPEN_WORLD, "--bag", str(tmp_path / "bag"))
    assert code == 2 and "already exists" in err


def test_start_with_wrong_arity(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(
        capsys, "simulate", "scenario:open-world", "--start", "5", "--goal", "9", "9"
    )
    assert code == 2 and "X Y or X Y YAW" in err


def test_json_has_the_planned_path_and_on_request_the_trajectory(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, out, _ = run(capsys, "simulate", *OPEN_WORLD, "--json", "--trajectory")
    data = json.loads(out)
    assert code == 0 and len(data["plan"]["path_world"]) == len(data["plan"]["path"])
    traj = data["trajectory"]
    n = len(traj["t_s"])
    assert n == round(data["time_s"] / data["dt_s"]) + 1
    assert all(len(traj[k]) == n for k in ("x_m", "y_m", "yaw_rad", "v_mps", "omega_radps",
                                           "contact"))  # fmt: skip
    code, out, _ = run(capsys, "simulate", *OPEN_WORLD, "--json")
    assert "trajectory" not in json.loads(out)


def test_a_collision_says_why_the_margin_is_not_negative(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # Any shortest path at the bare floor (no safety margin, no clearance tie-break)
    # grazes the corridor's corners; the paper's follower cuts them and touches.
    code, out, _ = run(capsys, "simulate", "scenario:corridor", "--world", "--start", "1", "5.2",
                       "--goal", "13", "0.8", "--planner", "astar", "--safety-margin", "0",
                       "--tie-break", "none", "--controller", "paper")  # fmt: skip
    assert code == 1 and ": collided" in out
    assert "each step into an obstacle was refused" in out


def _stop(data: dict[str, Any]) -> tuple[float, float, list[RobotState]]:
    """Distances (m) to the goal of the last two poses, and those poses."""
    traj, goal = data["trajectory"], data["plan"]["path_world"][-1]
    poses = [RobotState(x_m=traj["x_m"][k], y_m=traj["y_m"][k], yaw_rad=traj["yaw_rad"][k],
                        v_mps=traj["v_mps"][k]) for k in (-2, -1)]  # fmt: skip
    before, last = (math.dist((p.x_m, p.y_m), goal) for p in poses)
    return before, last, poses


@pytest.mark.parametrize(
    ("controller", "extra", "tolerance"),
    [("pure-pursuit", [], 0.25), ("pure-pursuit", ["--goal-tolerance", "0.6"], 0.6),
     ("paper", [], 0.35), ("paper", ["--goal-tolerance", "0.1"], 0.1),
     ("regulated", ["--goal-tolerance", "0.6"], 0.6)],
)  # fmt: skip
def test_the_goal_tolerance_decides_reached_and_the_controller_stops_there(
    controller: str, extra: list[str], tolerance: float, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = run(capsys, "simulate", *OPEN_WORLD, "--controller", controller, *extra,
                       "--json", "--trajectory")  # fmt: skip
    data = json.loads(out)
    assert code == 0 and data["outcome"] == "reached"
    assert data["goal_tolerance_m"] == tolerance
    before, last, poses = _stop(data)
    assert last < tolerance <= before  # reached at the first pose inside the tolerance
    # The controller, built as the command built it, stops at that pose and not before.
    nav = navigation_map(get_scenario("open-world").grid, robot_radius_m=0.2)
    ctrl = make_controller(controller, world=nav, goal_tolerance_m=tolerance)
    path = np.asarray(data["plan"]["path_world"])
    assert not ctrl.compute(poses[0], path).goal_reached
    assert ctrl.compute(poses[1], path).goal_reached


def test_the_goal_tolerance_from_a_params_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "p.yaml").write_text("goal_tolerance: 0.6\ncontroller: adaptive\n")
    code, out, _ = run(capsys, "simulate", *OPEN_WORLD, "--params", str(tmp_path / "p.yaml"),
                       "--json", "--trajectory")  # fmt: skip
    data = json.loads(out)
    assert code == 0 and data["controller"] == "adaptive" and data["goal_tolerance_m"] == 0.6
    before, last, _ = _stop(data)
    assert last < 0.6 <= before
    code, _, err = run(capsys, "simulate", *OPEN_WORLD, "--goal-tolerance", "0")
    assert code == 2 and "--goal-tolerance must be > 0" in err


def test_help_names_the_goal_tolerance_with_unit_and_default(
    capsys: pytest.CaptureFixture[str],
) -> None:
    for argv in (["simulate", "--help"], ["bench", "controllers", "--help"]):
        with pytest.raises(SystemExit):
            main(argv)
        text = " ".join(capsys.readouterr().out.split())
        assert "--goal-tolerance M goal tolerance:" in text
        assert ("[m] (> 0); default: the controller's own: 0.35 for paper, 0.25 for "
                "pure-pursuit, adaptive and regulated") in text  # fmt: skip
        # Every controller's own parameters, grouped under its name.
        for flag in ("--paper-lookahead-m M", "--pure-pursuit-lookahead-m M",
                     "--adaptive-max-lookahead-m M", "--regulated-desired-linear-vel-mps M/S",
                     "--pure-pursuit-min-approach-linear-velocity-mps M/S"):  # fmt: skip
            assert flag in text
        assert "pure-pursuit controller (with --controller pure-pursuit):" in text


def _readme_simulate_section() -> str:
    text = (Path(__file__).resolve().parents[2] / "README.md").read_text(encoding="utf-8")
    return text.split("## Simulate a robot following the plan", 1)[1].split("\n## ", 1)[0]


def test_the_readme_states_the_goal_tolerance_and_its_example_runs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    section = " ".join(_readme_simulate_section().split())
    assert "`--goal-tolerance M`" in section and "in metres" in section
    assert "**0.35 m** for `paper`" in section and "**0.25 m** for the others" in section
    assert "`approach_velocity_scaling_dist`" in section
    block = _readme_simulate_section().split("```yaml\n", 1)[1].split("```", 1)[0]
    (tmp_path / "p.yaml").write_text(block)
    code, out, _ = run(capsys, "simulate", *OPEN_WORLD, "--params", str(tmp_path / "p.yaml"),
                       "--json")  # fmt: skip
    data = json.loads(out)
    assert code == 0 and data["controller"] == "pure-pursuit" and data["goal_tolerance_m"] == 0.1


def test_controller_parameters_are_flags(capsys: pytest.CaptureFixture[str]) -> None:
    base = ["simulate", *OPEN_WORLD, "--controller", "pure-pursuit", "--json"]
    _, out, _ = run(capsys, *base)
    default = json.loads(out)
    code, out, _ = run(capsys, *base, "--pure-pursuit-desired-speed-mps", "0.3")
    slow = json.loads(out)
    assert code == 0 and slow["outcome"] == "reached"
    assert slow["time_s"] > default["time_s"] * 1.5  # 0.3 m/s instead of 0.5
    # A flag for a controller that is not running is refused, not ignored.
    code, _, err = run(capsys, "simulate", *OPEN_WORLD, "--adaptive-max-lookahead-m", "1.2")
    assert code == 2
    assert "--adaptive-max-lookahead-m sets the adaptive controller" in err
    assert "but the controller is regulated" in err
    # Bad values and broken rules between fields name the flags.
    code, _, err = run(capsys, *base, "--pure-pursuit-lookahead-m", "-1")
    assert code == 2 and "--pure-pursuit-lookahead-m must be > 0" in err
    code, _, err = run(capsys, "simulate", *OPEN_WORLD, "--controller", "adaptive",
                       "--adaptive-min-lookahead-m", "2")  # fmt: skip
    assert code == 2 and "--adaptive-min-lookahead-m (2.0) must be <= --adaptive-max" in err


def test_replanning_in_the_loop_counts_replacements_and_keeps_a_valid_path(
    capsys: pytest.CaptureFixture[str],
) -> None:
    base = ["simulate", "scenario:u-trap", "--start", "2", "10", "--goal", "37", "10", "--json"]
    code, out, _ = run(capsys, *base)
    assert code == 0 and json.loads(out)["replanning"] is None  # plans once by default
    runs = {}
    for h in ("0", "0.05"):
        code, out, _ = run(capsys, *base, "--replan-period", "1", "--replan-hysteresis", h)
        assert code == 0
        runs[h] = json.loads(out)
    for h, data in runs.items():
        rp = data["replanning"]
        assert data["outcome"] == "reached" and data["contacts"] == 0
        assert rp["period_s"] == 1.0 and rp["replan_hysteresis"] == float(h)
        assert rp["replans"] == math.floor(data["time_s"] + 1e-9) - (data["time_s"] % 1 == 0)
        assert rp["refused"] == 0 and rp["flips"] <= rp["replacements"]
        assert rp["path_swaps"] == rp["replacements"]
    # Without hysteresis every replan takes the new plan; with it, the robot on its path
    # keeps it (a static map: the rest of the path is as cheap as any new one).
    assert runs["0"]["replanning"]["replacements"] == runs["0"]["replanning"]["replans"] > 5
    assert runs["0.05"]["replanning"]["replacements"] == 0
    code, out, _ = run(capsys, *base[:-1], "--replan-period", "1")
    assert "replanning every 1 s (hysteresis 0.05):" in out and "0 paths replaced" in out


def test_replanning_refuses_the_papers_planner(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "simulate", *OPEN_WORLD, "--replan-period", "1", "--compat", "seed")
    assert code == 2 and "--replan-period cannot be used with --compat seed" in err


@pytest.mark.parametrize("value", ["-1", "nan", "x"])
def test_a_bad_replan_period_exits_2(value: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:  # refused by argparse, which names the flag
        main(["simulate", *OPEN_WORLD, "--replan-period", value])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and "--replan-period" in err and "Traceback" not in err
