"""Output paths and the test-data location: one rule each, checked before any work."""

from __future__ import annotations

from pathlib import Path

import pytest

from clearnav.cli.main import main
from tests.support.data import shared_data_dir

PLAN = ["plan", "scenario:u-trap", "--start", "1", "1", "--goal", "3", "4"]
SIM = ["simulate", "scenario:open-world", "--start", "5", "5", "--goal", "95", "95"]


def test_a_missing_parent_folder_is_refused_alike_by_plan_and_bench(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    missing = tmp_path / "missing"
    assert main([*PLAN, "--plot", str(missing / "plan.png")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["bench", "scenarios", "--scenarios", "corridor", "--repeats", "1",
                 "--plot", str(missing / "figs")]) == 2  # fmt: skip
    assert "does not exist" in capsys.readouterr().err
    assert not missing.exists()  # neither created it
    # The named folder itself is created when its parent exists.
    assert main(["bench", "scenarios", "--scenarios", "corridor", "--repeats", "1", "--lambdas",
                 "8", "--penalties", "path", "--plot", str(tmp_path / "figs")]) == 0  # fmt: skip
    assert any((tmp_path / "figs").iterdir())


def test_an_unusable_animation_path_fails_before_the_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import clearnav.cli.simulate as simulate

    def no_run(*_args: object, **_kwargs: object) -> None:
        raise AssertionError("the simulation ran before the output path was checked")

    monkeypatch.setattr(simulate, "simulate", no_run)
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    assert main([*SIM, "--animate", str(blocker / "run.gif")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_a_shared_data_variable_naming_no_folder_is_an_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("CLEARNAV_SHARED_DATA", str(tmp_path / "typo"))
    with pytest.raises(FileNotFoundError, match="CLEARNAV_SHARED_DATA"):
        shared_data_dir()
    monkeypatch.setenv("CLEARNAV_SHARED_DATA", str(tmp_path))
    assert shared_data_dir() == tmp_path
