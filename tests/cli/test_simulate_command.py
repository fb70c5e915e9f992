"""``clearnav simulate``: outcomes, the JSON contract, outputs and bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from clearnav.cli.main import main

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
    # A* at the bare floor (no safety margin) grazes the corridor's corners; the paper's
    # follower cuts them and touches.
    code, out, _ = run(capsys, "simulate", "scenario:corridor", "--world", "--start", "1", "5.2",
                       "--goal", "13", "0.8", "--planner", "astar", "--safety-margin", "0",
                       "--controller", "paper")  # fmt: skip
    assert code == 1 and ": collided" in out
    assert "each step into an obstacle was refused" in out
