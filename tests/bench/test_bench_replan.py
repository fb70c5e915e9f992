"""bench replan: the same world for every setting, no illegal path kept, and the command."""

from __future__ import annotations

import json

import pytest

from clearnav.bench.replan import ReplanBenchConfig, run_replan_bench
from clearnav.cli.main import main
from clearnav.errors import ParameterError
from clearnav.grid import ClearanceParams, NavigationMap, navigation_map
from clearnav.maps import get_scenario


def _nav() -> NavigationMap:
    return navigation_map(get_scenario("u-trap").grid, ClearanceParams(), robot_radius_m=0.2)


def test_every_setting_walks_the_same_pairs_and_keeps_no_illegal_path() -> None:
    r = run_replan_bench(_nav(), ReplanBenchConfig(pairs=4, hystereses=(0.0, 0.1)))
    assert [s.hysteresis for s in r.summary] == [0.0, 0.1]
    assert all(s.invalid_kept == 0 and s.pairs == 4 for s in r.summary)
    base, kept = r.summary
    # Hysteresis replaces less often; every update still plans.
    assert kept.replacements <= base.replacements
    assert kept.replans > 0 and base.reached >= 1
    again = run_replan_bench(_nav(), ReplanBenchConfig(pairs=4, hystereses=(0.0, 0.1)))
    assert again.summary == r.summary  # seeded: the same world, the same figures


def test_config_refusals() -> None:
    with pytest.raises(ParameterError, match="replan_hysteresis"):
        ReplanBenchConfig(hystereses=(1.5,))
    with pytest.raises(ParameterError, match="advance_m"):
        ReplanBenchConfig(advance_m=0.0)
    with pytest.raises(ParameterError, match="obstacle_far_m"):
        ReplanBenchConfig(obstacle_near_m=2.0, obstacle_far_m=1.0)


def test_the_command_prints_json_and_refuses_bad_flags(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["bench", "replan", "scenario:u-trap", "--pairs", "2", "--hysteresis", "0,0.1",
                 "--json", "--quiet"])  # fmt: skip
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    (m,) = out["maps"]
    assert m["map"] == "u-trap" and m["pairs"] == 2
    assert [row["hysteresis"] for row in m["summary"]] == [0.0, 0.1]
    assert {"flips_per_pair", "optional_flips_per_pair", "invalid_kept"} <= set(m["summary"][0])
    assert main(["bench", "replan", "scenario:u-trap", "--hysteresis", "0,abc"]) == 2
    assert "--hysteresis" in capsys.readouterr().err
    assert main(["bench", "replan", "scenario:u-trap", "--advance-m", "nan"]) == 2
    assert "--advance-m" in capsys.readouterr().err
