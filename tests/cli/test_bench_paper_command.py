"""``clearnav bench paper`` / ``bench scenarios``: the paper's table pinned, the contract, errors."""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path

import pytest

from clearnav.cli.main import main

# (scenario, λ or None for A*) -> (Length, MinClr, AvgClr, Safe%, dLen, dMinClr)
PAPER_ROWS = {
    **{
        ("narrow-corridor", lam): (12.73, 2.00, 11.00, 90.0, 0.00, 0.00) for lam in (None, 2, 6, 10)
    },
    ("dense", None): (48.87, 1.00, 4.31, 45.2, 0.00, 0.00),
    ("dense", 2): (48.87, 1.00, 4.90, 64.3, 0.00, 0.00),
    ("dense", 6): (48.87, 1.00, 5.50, 88.1, 0.00, 0.00),
    ("dense", 10): (48.87, 1.00, 5.19, 64.3, 0.00, 0.00),
    **{("u-trap", lam): (5.24, 23.00, 26.60, 100.0, 0.00, 0.00) for lam in (None, 2, 6, 10)},
    ("open-world", None): (136.07, 1.00, 7.06, 74.5, 0.00, 0.00),
    ("open-world", 2): (136.07, 2.00, 7.21, 74.5, 0.00, 1.00),
    ("open-world", 6): (136.65, 2.00, 7.91, 97.2, 0.59, 1.00),
    ("open-world", 10): (137.82, 3.00, 8.51, 100.0, 1.76, 2.00),
}
CONTRACT = {
    "scenario", "planner", "lambda", "length", "min_clearance", "mean_clearance", "safe_pct",
    "time_ms", "d_length", "d_min_clearance", "expansions",
}  # fmt: skip


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_compat_seed_reproduces_all_16_rows(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "bench", "paper", "--compat", "seed", "--json", "--repeats", "1")
    assert code == 0
    rows = json.loads(out)
    assert len(rows) == 16
    got = {}
    for r in rows:
        assert r.keys() >= CONTRACT
        got[(r["scenario"], None if r["lambda"] is None else int(r["lambda"]))] = (
            round(r["length"], 2),
            round(r["min_clearance"], 2),
            round(r["mean_clearance"], 2),
            round(r["safe_pct"], 1),
            round(r["d_length"], 2),
            round(r["d_min_clearance"], 2),
        )
        assert r["time_ms"] > 0 and r["expansions"] > 0
    assert got == PAPER_ROWS


def test_compat_seed_text_has_the_paper_headers(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "bench", "paper", "--compat", "seed", "--repeats", "1")
    assert code == 0
    for fragment in (
        "Narrow Corridor — 60x60",
        "1200 obstacle cells (33.3%)",
        "750 obstacle cells (20.8%)",
        "400 obstacle cells (11.1%)",
        "1776 obstacle cells (17.8%)",
        "start (5, 5) -> goal (95, 95)",
        "median of 1 warm runs",
    ):
        assert fragment in out
    assert "137.82" in out and "+1.76" in out


def test_clearnav_mode_adds_lambda_8_and_really_detours(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "bench", "paper", "--json", "--repeats", "1")
    assert code == 0
    rows = json.loads(out)
    lambdas = {r["lambda"] for r in rows}
    assert lambdas == {None, 2.0, 6.0, 8.0, 10.0}
    ow = {r["lambda"]: r for r in rows if r["scenario"] == "open-world"}
    assert ow[8.0]["penalty"] == "path"
    # The map edge is a wall by default, so no path gains clearance along it. A*'s own
    # clearance tie-break already takes the clearest shortest path (7.4 cells against 4.5
    # for any shortest one); the penalty's detour adds 1.4 cells more.
    assert ow[8.0]["mean_clearance"] > ow[None]["mean_clearance"] + 1.0
    assert ow[8.0]["d_length"] > 1.0  # the path-cost penalty moves the path, unlike the paper's


def test_csv_output(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "bench", "paper", "--compat", "seed", "--csv", "--repeats", "1")
    assert code == 0
    rows = list(csv.DictReader(io.StringIO(out)))
    assert len(rows) == 16 and set(rows[0]) >= CONTRACT
    assert rows[0]["lambda"] == ""  # the A* row has no λ


def test_scenarios_table_on_the_clearance_scenarios(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(
        capsys, "bench", "scenarios", "--scenarios", "corridor,shortcut,doorway", "--json",
        "--repeats", "1", "--lambdas", "8",
    )  # fmt: skip
    assert code == 0
    rows = json.loads(out)
    by = {(r["scenario"], r["planner"], r["penalty"]): r for r in rows}
    for name in ("corridor", "shortcut", "doorway"):
        plain = by[(name, "astar", None)]
        safe = by[(name, "clearance-astar", "path")]
        assert plain["status"] == safe["status"] == "found"
        # In the corridor A*'s clearance tie-break already finds the penalty's path.
        assert safe["mean_clearance_m"] >= plain["mean_clearance_m"]
        assert safe["min_clearance_m"] >= plain["min_clearance_m"]
        # The 0.2 m robot + 0.1 m margin to obstacle edges: >= 0.35 m between centres.
        assert plain["min_clearance_m"] >= 0.35 - 1e-9
    for name in ("shortcut", "doorway"):
        assert (by[(name, "clearance-astar", "path")]["mean_clearance_m"]
                > by[(name, "astar", None)]["mean_clearance_m"])  # fmt: skip
    # The narrow slot: A* squeezes through it, the path penalty goes round.
    assert by[("shortcut", "astar", None)]["min_clearance_m"] < 0.4
    assert by[("shortcut", "clearance-astar", "path")]["min_clearance_m"] > 0.5


def test_plot_writes_figures(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out_dir = tmp_path / "figs"
    code, _, _ = run(
        capsys, "bench", "scenarios", "--scenarios", "u-trap-behind", "--repeats", "1",
        "--plot", str(out_dir),
    )  # fmt: skip
    assert code == 0
    for name in ("scenario_u-trap-behind.png", "tradeoff_u-trap-behind.png"):
        assert (out_dir / name).read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["bench", "scenarios", "--scenarios", "atlantis"], "unknown scenario 'atlantis'"),
        (["bench", "scenarios", "--penalties", "both"], "argument --penalties"),
        (["bench", "paper", "--repeats", "0"], "argument --repeats"),
        (["bench", "paper", "--lambdas", "-1"], "argument --lambdas"),
    ],
)
def test_bad_input_exits_2(
    argv: list[str], fragment: str, capsys: pytest.CaptureFixture[str]
) -> None:
    try:
        code, _, err = run(capsys, *argv)
    except SystemExit as exc:  # refused by argparse, which names the flag
        code, err = int(exc.code or 0), capsys.readouterr().err
    assert code == 2
    assert fragment in err and "Traceback" not in err


def test_unusable_plot_folder_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    code, _, err = run(capsys, "bench", "paper", "--repeats", "1", "--plot", str(blocker / "x"))
    assert code == 2 and "does not exist" in err  # its parent is a file, not a folder
    if os.geteuid() != 0:  # root writes anywhere
        locked = tmp_path / "locked"
        locked.mkdir(mode=0o500)
        code, _, err = run(capsys, "bench", "paper", "--repeats", "1", "--plot", str(locked))
        assert code == 2 and "not writable" in err


def test_non_numeric_lambdas_is_an_argparse_error() -> None:
    with pytest.raises(SystemExit) as exc:
        main(["bench", "paper", "--lambdas", "a,b"])
    assert exc.value.code == 2


def test_scenario_table_reports_the_metric_it_used() -> None:
    from clearnav.bench.tables import scenario_table
    from clearnav.grid.navmap import ClearanceParams

    table = scenario_table(["dense"], weights=[2.0], penalties=["path"], repeats=1,
                           clearance=ClearanceParams(metric="manhattan"))  # fmt: skip
    assert table.clearance_metric == "manhattan"
