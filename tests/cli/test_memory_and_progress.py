"""clearnav plan: the memory guard's flags and the progress line (issue 8, items 7 and 8)."""

from __future__ import annotations

import io
import sys
from pathlib import Path

import numpy as np
import pytest

from clearnav import _memory as memory
from clearnav.cli import _common
from clearnav.cli.main import main

SIDE = 3000


class Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


@pytest.fixture(scope="module")
def big_map(tmp_path_factory: pytest.TempPathFactory) -> Path:
    occ = np.zeros((SIDE, SIDE), dtype=bool)
    occ[SIDE // 2, : SIDE // 2] = True
    path = tmp_path_factory.mktemp("maps") / "big.npy"
    np.save(path, occ)
    return path


@pytest.fixture
def little_memory(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(
        memory, "available_memory", lambda: (50_000_000, "MemAvailable in /proc/meminfo")
    )


def _plan(path: Path, *flags: str) -> int:
    return main(["plan", str(path), "--start", "2", "2", "--goal", "12", "9", *flags])


def test_a_plan_too_big_for_the_machine_exits_2_naming_size_estimate_and_flags(
    big_map: Path, little_memory: None, capsys: pytest.CaptureFixture[str]
) -> None:
    assert _plan(big_map) == 2
    err = capsys.readouterr().err
    assert (
        f"a {SIDE}x{SIDE} plan (clearance-astar) needs about 405 MB (45 B/cell) but only "
        "50 MB is available (MemAvailable in /proc/meminfo)"
    ) in err
    assert "--max-memory GB to allow more, or --no-memory-check" in err
    assert "memory_limit" not in err


def test_the_flags_override_the_guard(
    big_map: Path, little_memory: None, capsys: pytest.CaptureFixture[str]
) -> None:
    assert _plan(big_map, "--no-memory-check", "--json") == 0
    assert '"status": "found"' in capsys.readouterr().out
    assert _plan(big_map, "--max-memory", "2") == 0
    assert _plan(big_map, "--max-memory", "0.1") == 2
    err = capsys.readouterr().err
    assert "but the limit is 100 MB (--max-memory); " in err
    assert "a larger --max-memory, or --no-memory-check" in err


@pytest.mark.parametrize("bad", ["0", "-1", "nan", "lots"])
def test_a_bad_max_memory_is_a_usage_error(
    big_map: Path, bad: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as info:
        _plan(big_map, "--max-memory", bad)
    assert info.value.code == 2
    assert "--max-memory" in capsys.readouterr().err


def test_max_memory_and_no_memory_check_exclude_each_other(big_map: Path) -> None:
    with pytest.raises(SystemExit):
        _plan(big_map, "--max-memory", "3", "--no-memory-check")


def test_a_plan_draws_its_search_progress_on_a_terminal_and_quiet_silences_it(
    big_map: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(_common, "PROGRESS_DELAY_S", 0.0)
    tty = Tty()
    monkeypatch.setattr(sys, "stderr", tty)
    assert _plan(big_map, "--json") == 0
    drawn = tty.getvalue()
    assert "\rsearch " in drawn and " expansions" in drawn and "elapsed" in drawn
    assert drawn.endswith("\n")
    assert "\r" not in capsys.readouterr().out  # stdout keeps one JSON object
    quiet = Tty()
    monkeypatch.setattr(sys, "stderr", quiet)
    assert _plan(big_map, "--quiet") == 0
    assert quiet.getvalue() == ""


def test_a_quick_plan_draws_nothing_even_on_a_terminal(
    big_map: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(_common, "PROGRESS_DELAY_S", 3600.0)
    tty = Tty()
    monkeypatch.setattr(sys, "stderr", tty)
    assert _plan(big_map) == 0
    assert tty.getvalue() == ""


def test_simulate_and_the_map_benches_take_the_memory_flags(
    big_map: Path, little_memory: None, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    sim = ["simulate", str(big_map), "--start", "2", "2", "--goal", "12", "9"]
    assert main(sim) == 2
    assert "--max-memory GB to allow more" in capsys.readouterr().err
    assert main([*sim, "--no-memory-check", "--quiet", "--json"]) == 0
    capsys.readouterr()
    # A ROS map as big as the .npy one: the rosmap bench refuses it too.
    from clearnav.grid import OccupancyGrid
    from clearnav.maps import write_rosmap

    grid = OccupancyGrid(np.load(big_map), resolution_m=0.05)
    yaml_path = write_rosmap(grid, tmp_path / "big.yaml")
    assert main(["bench", "rosmap", str(yaml_path), "--pairs", "1"]) == 2
    assert "--max-memory GB to allow more" in capsys.readouterr().err


def test_simulate_draws_its_stages_on_a_terminal(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(_common, "PROGRESS_DELAY_S", 0.0)
    tty = Tty()
    monkeypatch.setattr(sys, "stderr", tty)
    argv = ["simulate", "scenario:doorway", "--start", "20", "20", "--goal", "180", "23"]
    assert main(argv) == 0
    drawn = tty.getvalue()
    assert "loading scenario:doorway" in drawn and "search" in drawn
    assert "simulating (regulated)" in drawn
    quiet = Tty()
    monkeypatch.setattr(sys, "stderr", quiet)
    assert main([*argv, "--quiet"]) == 0
    assert quiet.getvalue() == ""
    capsys.readouterr()
