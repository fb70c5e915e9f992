"""``--params FILE.yaml`` and the flags generated from the parameter schema.

Every planning and simulation flag comes from a field of a parameter dataclass:
its default is written there once, and the command line only reads it.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import pytest

from clearnav.cli._flags import resolve
from clearnav.cli.main import build_parser, main
from clearnav.control import ControllerChoice
from clearnav.grid import ClearanceParams
from clearnav.params import specs
from clearnav.planning import PenaltyParams, SearchParams
from clearnav.robot import RobotParams
from clearnav.sim import SimParams

PLAN = ["plan", "scenario:open-world", "--start", "5", "5", "--goal", "95", "95", "--json"]
SIM = ["simulate", "scenario:open-world", "--start", "5", "5", "--goal", "95", "95", "--json"]


def json_of(capsys: pytest.CaptureFixture[str], argv: list[str]) -> dict:
    code = main(argv)
    out = json.loads(capsys.readouterr().out)
    assert code in (0, 1), out
    for key in ("time_ms", "clearance_ms"):
        out.pop(key, None)
        out.get("plan", {}).pop(key, None)
    return out


def test_a_params_file_gives_the_same_json_as_the_flags(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "p.yaml"
    f.write_text("lambda: 4\nrobot_radius: 0.3\npenalty: priority\nconnectivity: 8\n")
    by_flags = json_of(capsys, [*PLAN, "--lambda", "4", "--robot-radius", "0.3",
                                "--penalty", "priority"])  # fmt: skip
    by_file = json_of(capsys, [*PLAN, "--params", str(f)])
    assert by_file == by_flags
    assert by_file["lambda"] == 4.0 and by_file["robot_radius_m"] == 0.3


def test_simulate_reads_every_section_from_the_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "sim.yaml"
    f.write_text("controller: adaptive\ndt: 0.1\nrobot_radius: 0.25\nsafety_margin: 0.05\n")
    by_flags = json_of(capsys, [*SIM, "--controller", "adaptive", "--dt", "0.1",
                                "--robot-radius", "0.25", "--safety-margin", "0.05"])  # fmt: skip
    by_file = json_of(capsys, [*SIM, "--params", str(f)])
    assert by_file == by_flags
    assert by_file["controller"] == "adaptive" and by_file["dt_s"] == 0.1


def test_flags_on_the_command_line_win_over_the_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "p.yaml"
    f.write_text("lambda: 4\n")
    assert json_of(capsys, [*PLAN, "--params", str(f), "--lambda", "2"])["lambda"] == 2.0


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("lambada: 4\n", "unknown parameter 'lambada'"),
        ("lambda: -1\n", "lambda (in --params"),
        ("lambda: fast\n", "lambda (in --params"),
        ("robot_radius: .nan\n", "robot_radius (in --params"),
        ("penalty: cheapest\n", "penalty (in --params"),
        ("dt: 0.1\n", "unknown parameter 'dt'"),  # a simulation key, not a planning one
        ("- lambda\n", "flat mapping"),
        ("lambda: [unclosed\n", "not valid YAML"),
    ],
)
def test_bad_files_are_refused_naming_the_key(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, fragment: str
) -> None:
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    code = main([*PLAN, "--params", str(f)])
    err = capsys.readouterr().err
    assert code == 2 and fragment in err and "Traceback" not in err


def test_bench_commands_read_the_file_too(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "b.yaml"
    f.write_text("safety_margin: 0\nborder: open\n")
    argv = ["bench", "scenarios", "--scenarios", "shortcut", "--lambdas", "8", "--penalties",
            "path", "--repeats", "1", "--json"]  # fmt: skip
    by_file = [{k: v for k, v in r.items() if "time" not in k}
               for r in json_of_list(capsys, [*argv, "--params", str(f)])]  # fmt: skip
    by_flags = [{k: v for k, v in r.items() if "time" not in k}
                for r in json_of_list(capsys, [*argv, "--safety-margin", "0", "--border", "open"])]  # fmt: skip
    default = json_of_list(capsys, argv)
    assert by_file == by_flags
    astar_rows = [r for r in by_file if r["planner"] == "astar"]
    # Without the margin A* squeezes closer to the slot's walls than with it.
    assert astar_rows[0]["min_clearance_m"] < default[0]["min_clearance_m"]
    f.write_text("compat: seed\n")
    seed = json_of_list(capsys, ["bench", "paper", "--repeats", "1", "--json", "--params", str(f)])
    assert len(seed) == 16 and seed[-1]["penalty"] == "priority"


def json_of_list(capsys: pytest.CaptureFixture[str], argv: list[str]) -> list[dict]:
    assert main(argv) == 0
    out: list[dict] = json.loads(capsys.readouterr().out)
    return out


def test_a_missing_file_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*PLAN, "--params", "/no/such/params.yaml"]) == 2
    assert "cannot read" in capsys.readouterr().err


def _subparser(*path: str) -> argparse.ArgumentParser:
    parser = build_parser()
    for name in path:
        action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        parser = action.choices[name]
    return parser


COMMANDS = {
    ("plan",): (SearchParams, PenaltyParams, ClearanceParams, RobotParams),
    ("simulate",): (SearchParams, PenaltyParams, ClearanceParams, RobotParams, SimParams,
                    ControllerChoice),
    ("bench", "controllers"): (ClearanceParams, SimParams),
    ("bench", "rosmap"): (ClearanceParams,),
    ("bench", "scenarios"): (ClearanceParams,),
    ("bench", "paper"): (SearchParams,),
    ("bench", "movingai"): (SearchParams,),
}  # fmt: skip


@pytest.mark.parametrize("path", list(COMMANDS))
def test_every_schema_flag_takes_its_default_and_help_from_the_schema(path: tuple[str]) -> None:
    parser = _subparser(*path)
    by_dest = {a.dest: a for a in parser._actions}
    for cls in COMMANDS[path]:
        for spec in specs(cls):
            if spec.public not in by_dest:
                continue  # a flag the command leaves out (the base's limits for plan)
            action = by_dest[spec.public]
            assert action.default is None, spec.public  # the command writes no default
            assert action.option_strings == [spec.flag] or spec.kind == "bool"
            assert action.help == spec.describe().replace("%", "%%")


def test_no_flags_means_the_schema_defaults() -> None:
    args = _subparser("simulate").parse_args(["scenario:u-trap", "--start", "1", "1",
                                              "--goal", "2", "2"])  # fmt: skip
    for cls in (SearchParams, PenaltyParams, ClearanceParams, RobotParams, SimParams,
                ControllerChoice):  # fmt: skip
        assert resolve(args, cls) == cls()


def test_help_shows_units_and_defaults(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "[m] (in [0, 1000]); default: 0.2" in text  # --robot-radius
    assert "[s] (in (0, 10]); default: 0.05" in text  # --dt
    assert "; default: as --unknown" in text  # --border
