"""``clearnav scenarios``: every built-in map listed, and each suggested query works."""

from __future__ import annotations

import json
import shlex

import pytest

from clearnav.cli.main import main
from clearnav.maps import scenario_names


def test_every_scenario_is_listed_with_a_query_that_works(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["scenarios", "--json"]) == 0
    records = json.loads(capsys.readouterr().out)
    assert [r["name"] for r in records] == [f"scenario:{n}" for n in scenario_names()]
    for r in records:
        argv = shlex.split(r["try"])[1:]
        assert main(argv) == 0, r["try"]
        capsys.readouterr()
    assert main(["scenarios"]) == 0
    text = capsys.readouterr().out
    assert "0.05 m/cell" in text and "a point robot" in text
