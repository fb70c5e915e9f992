"""Batch runs on a real LocalCluster of 2 worker processes, on 127.0.0.1 only.

Each run starts and shuts down its own cluster and gives up after ``LIMIT_S``
(the cluster is closed either way). Checked: the MovingAI suites give the
in-process bench's lengths row for row; a worker killed mid-run loses no row
and duplicates none; an interrupted run resumes to exactly one row per query;
a corrupt map and an out-of-map query are error rows; every socket the run
listens on is bound to 127.0.0.1.
"""

from __future__ import annotations

import math
import os
import signal
from collections import Counter
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip(
    "distributed", reason="the batch extra is not installed (pip install clearnav[batch])"
)
psutil = pytest.importorskip("psutil", reason="psutil comes with distributed")

from clearnav.batch import read_rows, run_batch, spec_of  # noqa: E402  # after the skip guard
from clearnav.errors import ParameterError  # noqa: E402
from tests.support.data import shared_data_dir  # noqa: E402

LIMIT_S = 240.0
RANDOM_SPEC: dict[str, Any] = {
    "maps": ["scenario:corridor", "scenario:doorway"],
    "queries": {"random": {"count": 60, "seed": 5, "min_distance_m": 2.0}},
    "configurations": [{"id": "astar", "planner": "astar"}, {"id": "clr8", "lambda": 8}],
    "chunk_size": 10,
}


def _gone(pid: int) -> bool:
    try:
        return bool(psutil.Process(pid).status() == psutil.STATUS_ZOMBIE)
    except psutil.NoSuchProcess:
        return True


def _keys(rows: Any) -> list[tuple[str, str, str]]:
    cols = [rows.column(c).to_pylist() for c in ("map", "query_id", "config_id")]
    return list(zip(*cols, strict=True))


def _assert_every_row_once(rows: Any, expected: int) -> None:
    keys = _keys(rows)
    repeats = [k for k, n in Counter(keys).items() if n > 1]
    assert not repeats, f"rows written twice: {repeats[:5]}"
    assert len(keys) == expected


def test_the_movingai_suites_give_the_in_process_lengths_row_for_row(tmp_path: Path) -> None:
    data = shared_data_dir()
    folder = None if data is None else data / "movingai"
    if folder is None or not any(folder.glob("*.scen")):
        pytest.skip("shared data absent: movingai/*.scen (set CLEARNAV_SHARED_DATA)")
    from clearnav.bench.movingai import run_movingai

    spec = spec_of({"maps": [str(folder / "*.map")], "queries": {"scen": "auto"},
                    "configurations": [{"id": "astar", "planner": "astar", "robot_radius": 0,
                                        "safety_margin": 0, "tie_break": "none"}],
                    "chunk_size": 1000},
                   base=tmp_path)  # fmt: skip
    report = run_batch(spec, tmp_path / "out", workers=2, timeout_s=LIMIT_S)
    rows = read_rows(tmp_path / "out")
    _assert_every_row_once(rows, spec.total_queries)
    got = dict(zip(rows.column("query_id").to_pylist(), rows.column("length_cells").to_pylist(),
                   strict=True))  # fmt: skip
    bench = run_movingai([folder])
    assert len(bench.rows) == report.rows
    for r in bench.rows:  # ids: the .scen file's name and the row's index in it
        qid = f"{r.scen.name.removesuffix('.scen')}:{r.index}"
        assert got[qid] == pytest.approx(r.length, abs=1e-9), qid
    assert all(s.solved_pct == 100.0 for s in report.summary)


def test_a_worker_killed_mid_run_loses_no_row_and_repeats_none(tmp_path: Path) -> None:
    spec = spec_of(RANDOM_SPEC, base=tmp_path)
    killed: list[int] = []
    pids: list[int] = []

    def started(client: Any) -> None:
        pids.extend(client.run(os.getpid).values())

    def progress(done: int, total: int) -> None:
        if done > 0 and not killed and done < total:
            killed.append(pids[0])
            os.kill(pids[0], signal.SIGKILL)  # the nanny starts another; its tasks run again

    report = run_batch(spec, tmp_path / "out", workers=2, progress=progress, on_start=started,
                       timeout_s=LIMIT_S)  # fmt: skip
    assert killed, "the run ended before a worker could be killed"
    assert _gone(killed[0])
    rows = read_rows(tmp_path / "out")
    _assert_every_row_once(rows, spec.total_queries)
    assert report.rows == spec.total_queries == 2 * 2 * 60
    assert not list((tmp_path / "out").rglob("*.tmp"))  # no half partition left


def test_an_interrupted_run_resumes_to_one_row_per_query(tmp_path: Path) -> None:
    spec = spec_of(RANDOM_SPEC, base=tmp_path)

    class StopError(Exception):
        pass

    def stop_early(done: int, total: int) -> None:
        if done >= 30:
            raise StopError

    with pytest.raises(StopError):
        run_batch(spec, tmp_path / "out", workers=2, progress=stop_early, timeout_s=LIMIT_S)
    written = sorted((tmp_path / "out" / "parts").rglob("part-*.parquet"))
    assert 3 <= len(written) < len(spec.tasks())
    with pytest.raises(ParameterError, match=r"already holds a batch run; pass --resume"):
        run_batch(spec, tmp_path / "out", workers=2, timeout_s=LIMIT_S)
    other = spec_of({**RANDOM_SPEC, "chunk_size": 7}, base=tmp_path)
    with pytest.raises(ParameterError, match=r"holds the results of another spec"):
        run_batch(other, tmp_path / "out", workers=2, resume=True, timeout_s=LIMIT_S)
    report = run_batch(spec, tmp_path / "out", workers=2, resume=True, timeout_s=LIMIT_S)
    assert report.tasks_skipped >= len(written) and report.tasks_run + report.tasks_skipped == len(
        spec.tasks()
    )
    _assert_every_row_once(read_rows(tmp_path / "out"), spec.total_queries)


def test_bad_maps_and_queries_become_error_rows_and_the_run_binds_loopback(tmp_path: Path) -> None:
    (tmp_path / "corrupt.map").write_text("type octile\nheight 3\nwidth x\nmap\n...\n")
    (tmp_path / "q.csv").write_text(
        "map,start_x,start_y,goal_x,goal_y,query_id\n"
        "corridor,20,60,260,20,fine\n"
        "corridor,20,60,900,20,outside\n"
        "corrupt,0,0,1,1,lost\n"
    )
    spec = spec_of({"maps": ["scenario:corridor", "corrupt.map"], "queries": {"file": "q.csv"},
                    "configurations": [{"id": "clr8", "lambda": 8}], "paths": True},
                   base=tmp_path)  # fmt: skip
    listening: list[str] = []

    def started(client: Any) -> None:
        ours = {os.getpid(), *(p.pid for p in psutil.Process().children(recursive=True))}
        listening.extend(c.laddr.ip for c in psutil.net_connections(kind="inet")
                         if c.status == psutil.CONN_LISTEN and c.pid in ours)  # fmt: skip

    report = run_batch(spec, tmp_path / "out", workers=2, on_start=started, timeout_s=LIMIT_S)
    assert listening and set(listening) == {"127.0.0.1"}, listening
    rows = {q: r for q, r in zip(read_rows(tmp_path / "out").column("query_id").to_pylist(),
                                 read_rows(tmp_path / "out").to_pylist(), strict=True)}  # fmt: skip
    assert rows["fine"]["status"] == "found" and len(rows["fine"]["path_x"]) > 2
    assert rows["fine"]["min_clearance_m"] > 0 and not math.isnan(rows["fine"]["length_m"])
    assert rows["outside"]["status"] == "invalid_query"
    assert "goal cell (900, 20) is outside the 280x120 map" in rows["outside"]["reason"]
    assert rows["lost"]["status"] == "map_error" and "corrupt.map" in rows["lost"]["reason"]
    assert {s.map: s.errors for s in report.summary} == {"corridor": 1, "corrupt": 1}


def _cli_json(capsys: pytest.CaptureFixture[str], argv: list[str], code: int = 0) -> Any:
    import json

    from clearnav.cli.main import main

    capsys.readouterr()
    assert main(argv) == code
    return json.loads(capsys.readouterr().out)


def _without_times(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{k: v for k, v in r.items() if k != "time_ms"} for r in rows]


def test_bench_movingai_and_rosmap_run_on_the_cluster_with_the_same_rows(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import numpy as np

    from clearnav.grid import OccupancyGrid
    from clearnav.maps import write_movingai_map, write_rosmap

    occ = np.zeros((30, 40), dtype=bool)
    occ[5:25, 20] = True
    write_movingai_map(OccupancyGrid(occ), tmp_path / "m.map")
    rows = [f"0\tm.map\t40\t30\t{x}\t{y}\t{39 - x}\t{29 - y}\t0" for x, y in
            ((1, 1), (2, 15), (5, 28), (10, 3), (0, 20))]  # fmt: skip
    (tmp_path / "m.map.scen").write_text("version 1\n" + "\n".join(rows) + "\n")
    argv = ["bench", "movingai", str(tmp_path / "m.map.scen"), "--json", "--quiet"]
    here = _cli_json(capsys, argv, code=1)  # the rows' optimal lengths are 0: mismatches
    there = _cli_json(capsys, [*argv, "--workers", "2"], code=1)
    assert _without_times(there["rows"]) == _without_times(here["rows"])
    write_rosmap(OccupancyGrid(np.pad(occ, 2, constant_values=True), resolution_m=0.1),
                 tmp_path / "room.yaml")  # fmt: skip
    argv = ["bench", "rosmap", str(tmp_path / "room.yaml"), "--pairs", "12", "--min-distance-m",
            "1.0", "--json", "--quiet"]  # fmt: skip
    here = _cli_json(capsys, argv)
    there = _cli_json(capsys, [*argv, "--workers", "2"])
    assert _without_times(there["pairs"]) == _without_times(here["pairs"])
    assert len(there["pairs"]) == 24


def test_the_batch_command_prints_its_report_and_refuses_bad_input(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from clearnav.cli.main import main

    spec = tmp_path / "spec.yaml"
    spec.write_text("maps: [scenario:corridor]\n"
                    "queries: {random: {count: 6, seed: 2, min_distance_m: 2.0}}\n"
                    "configurations: [{id: a, planner: astar}, {id: c8, lambda: 8}]\n")  # fmt: skip
    out = tmp_path / "out"
    report = _cli_json(capsys, ["batch", str(spec), "--out", str(out), "--workers", "1",
                                "--json", "--quiet", "--plot", str(tmp_path)])  # fmt: skip
    assert report["rows"] == 12 and report["workers"] == 1 and report["tasks_run"] == 2
    assert {s["config_id"]: s["solved_pct"] for s in report["summary"]} == {"a": 100.0, "c8": 100.0}
    assert (tmp_path / "batch_summary.png").stat().st_size > 10_000
    capsys.readouterr()
    assert main(["batch", str(spec), "--out", str(out), "--workers", "1", "--quiet"]) == 2
    assert "already holds a batch run; pass --resume" in capsys.readouterr().err
    assert main(["batch", str(spec), "--out", str(out), "--resume", "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "12 rows" in text and "0 tasks run, 2 already done" in text
    assert "| corridor | c8 | 6 | 100.0 | 0 |" in text
    bad = tmp_path / "bad.yaml"
    bad.write_text("maps: [scenario:corridor]\nqueries: {random: {count: 3}}\n"
                   "configurations: [{planer: astar}]\n")  # fmt: skip
    assert main(["batch", str(bad), "--out", str(tmp_path / "o2"), "--quiet"]) == 2
    assert "configuration 'c0': unknown parameter 'planer'" in capsys.readouterr().err


def test_a_run_connects_to_an_existing_scheduler_and_its_workers(tmp_path: Path) -> None:
    import json
    import subprocess
    import sys
    import time

    address_file = tmp_path / "scheduler.json"
    dask = ["timeout", "180", sys.executable, "-m", "dask"]  # each process has its own limit
    procs = [subprocess.Popen([*dask, "scheduler", "--host", "127.0.0.1", "--port", "0",
                               "--dashboard-address", "127.0.0.1:0", "--scheduler-file",
                               str(address_file)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]  # fmt: skip
    try:
        deadline = time.monotonic() + 60
        while not address_file.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        address = json.loads(address_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        procs.append(subprocess.Popen([*dask, "worker", address, "--nthreads", "1",
                                       "--nworkers", "2", "--host", "127.0.0.1",
                                       "--dashboard-address", "127.0.0.1:0"],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))  # fmt: skip
        seen: list[int] = []

        def started(client: Any) -> None:
            client.wait_for_workers(2, timeout=60)

        spec = spec_of({**RANDOM_SPEC, "queries": {"random": {"count": 20, "seed": 5,
                                                              "min_distance_m": 2.0}}},
                       base=tmp_path)  # fmt: skip
        report = run_batch(spec, tmp_path / "out", scheduler=address, on_start=started,
                           progress=lambda done, total: seen.append(done), timeout_s=LIMIT_S)  # fmt: skip
        assert report.scheduler == address and report.rows == spec.total_queries == 80
        assert seen[-1] == 80
        _assert_every_row_once(read_rows(tmp_path / "out"), 80)
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=30)
