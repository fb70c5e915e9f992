"""``clearnav bottlenecks``: the table, the JSON, the figure, the output folder, the refusals."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from clearnav.cli.main import main

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture
def door_map(tmp_path: Path) -> Path:
    """Two rooms split by a wall at x = 25 with doors 4 and 9 cells wide (.npy, y = 0 first)."""
    occ = np.zeros((60, 50), dtype=bool)
    occ[:, 25:27] = True
    occ[40:44, 25:27] = False
    occ[8:17, 25:27] = False
    path = tmp_path / "doors.npy"
    np.save(path, occ)
    return path


ROBOT = ["--resolution", "0.1", "--robot-radius", "0.15", "--safety-margin", "0.05"]


def test_the_table_lists_the_doors_narrowest_first(
    door_map: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Two robot widths = 0.6 m: the 0.4 m door only; 3.5 widths = 1.05 m: both.
    assert main(["bottlenecks", str(door_map), *ROBOT]) == 0
    out = capsys.readouterr().out
    assert "1 passage narrower than 0.6 m" in out
    rows = [line.split() for line in out.splitlines() if line.strip().startswith("1 ")]
    assert len(rows) == 1 and rows[0][-4:] == ["0.400", "0.150", "no", rows[0][-1]]
    assert main(["bottlenecks", str(door_map), *ROBOT, "--width-factor", "3.5"]) == 0
    out = capsys.readouterr().out
    table = [line.split() for line in out.splitlines() if line.strip()[:1].isdigit()]
    assert [(r[0], r[-4], r[-2]) for r in table] == [("1", "0.400", "no"), ("2", "0.900", "yes")]
    assert "robot radius 0.15 m + safety margin 0.05 m" in out


def test_json_plot_and_out_folder(
    door_map: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    plot = tmp_path / "b.png"
    out_dir = tmp_path / "report"
    argv = ["bottlenecks", str(door_map), *ROBOT, "--max-width", "1.0", "--json",
            "--plot", str(plot), "--out", str(out_dir)]  # fmt: skip
    assert main(argv) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["max_width_m"] == 1.0 and record["width_factor"] is None
    assert record["floor_m"] == pytest.approx(0.2)
    doors = record["passages"]
    assert [d["number"] for d in doors] == [1, 2]
    assert [d["width_m"] for d in doors] == [pytest.approx(0.4), pytest.approx(0.9)]
    assert [d["fits"] for d in doors] == [False, True]
    assert doors[0]["cell"][0] in (25, 26) and 40 <= doors[0]["cell"][1] <= 43
    assert doors[0]["world_m"] == [pytest.approx(c * 0.1 + 0.05) for c in doors[0]["cell"]]
    assert doors[0]["cell"] in doors[0]["cells"]
    assert plot.read_bytes().startswith(PNG)
    assert (out_dir / "bottlenecks.png").read_bytes().startswith(PNG)
    assert json.loads((out_dir / "bottlenecks.json").read_text(encoding="utf-8")) == record


def test_min_width_leaves_out_cracks_and_scenarios_load(
    door_map: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["bottlenecks", str(door_map), *ROBOT, "--max-width", "1.0", "--min-width", "0.5",
            "--json"]  # fmt: skip
    assert main(argv) == 0
    assert [d["width_m"] for d in json.loads(capsys.readouterr().out)["passages"]] == [
        pytest.approx(0.9)
    ]
    # The doorway scenario's 1.0 m door, for its 0.2 m robot, below 3 robot widths.
    assert main(["bottlenecks", "scenario:doorway", "--width-factor", "3", "--json"]) == 0
    (door,) = json.loads(capsys.readouterr().out)["passages"]
    assert door["width_m"] == pytest.approx(1.0) and door["fits"]


@pytest.mark.parametrize(("extra", "message"), [
    (["--width-factor", "-1"], "--width-factor must be a finite number > 0"),
    (["--width-factor", "nan"], "--width-factor must be a finite number > 0"),
    (["--max-width", "-0.1"], "--max-width must be a finite number >= 0"),
    (["--width-factor", "2", "--max-width", "1"], "not allowed with argument"),
    (["--robot-radius", "-1"], "--robot-radius"),
    (["--robot-radius", "0"], "--robot-radius is 0: give --max-width"),
    (["--plot", "/nonexistent/dir/b.png"], "--plot folder"),
    (["--out", "/nonexistent/dir/report"], "--out: the folder"),
])  # fmt: skip
def test_bad_input_exits_2_naming_the_flag(
    door_map: Path, extra: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    try:
        code = main(["bottlenecks", str(door_map), "--resolution", "0.1", *extra])
    except SystemExit as exc:  # argparse's own usage errors
        code = int(exc.code or 0)
    assert code == 2
    assert message in capsys.readouterr().err


def test_a_missing_map_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bottlenecks", str(tmp_path / "none.yaml")]) == 2
    assert "clearnav: error:" in capsys.readouterr().err
