"""clearnav plan with the clearance costs in metres: --penalty band (and its Nav2 fit), centre."""

from __future__ import annotations

import json

import pytest

from clearnav.cli.main import main

CORRIDOR = ("plan", "scenario:corridor", "--world", "--start", "1", "5.2", "--goal", "13", "0.8")


def _json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict[str, object]:
    assert main([*argv, "--json"]) == 0
    out: dict[str, object] = json.loads(capsys.readouterr().out)
    return out


def test_the_band_reports_its_knobs_and_the_nav2_parameters_closest_to_it(
    capsys: pytest.CaptureFixture[str],
) -> None:
    d = _json(capsys, *CORRIDOR, "--penalty", "band", "--preferred-clearance", "0.6")
    assert d["penalty"] == "band" and d["preferred_clearance_m"] == 0.6
    fit = d["nav2_fit"]
    assert isinstance(fit, dict)
    assert 0.3 <= fit["inflation_radius_m"] <= 1.2 and fit["cost_travel_multiplier"] > 0
    assert 0 <= fit["rms_error"] <= fit["max_error"] and fit["cells"] > 0
    assert main([*CORRIDOR, "--penalty", "band"]) == 0
    text = capsys.readouterr().out
    assert "band below 0.6 m" in text and "Nav2: inflation_radius" in text
    assert "RMS" in text


def test_centring_and_the_band_keep_more_clearance_than_a_star(
    capsys: pytest.CaptureFixture[str],
) -> None:
    plain = _json(capsys, *CORRIDOR, "--planner", "astar", "--tie-break", "none")
    for mode in ("band", "centre"):
        d = _json(capsys, *CORRIDOR, "--penalty", mode)
        assert d["penalty"] == mode and d["status"] == "found"
        assert d["mean_clearance_m"] > plain["mean_clearance_m"]  # type: ignore[operator]
    assert "nav2_fit" not in _json(capsys, *CORRIDOR, "--penalty", "centre")


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["--preferred-clearance", "0.6"], "--preferred-clearance applies to --penalty band"),
        (["--penalty", "centre", "--preferred-clearance", "0.6"], "applies to --penalty band"),
        (["--penalty-exponent", "3"], "--penalty-exponent applies"),
        (["--planner", "astar", "--penalty-exponent", "3"], "applies to --planner clearance-astar"),
        (["--penalty", "band", "--preferred-clearance", "0.2"], "must exceed the robot's floor"),
        (
            ["--penalty", "band", "--preferred-clearance", "nan"],
            "--preferred-clearance must be a finite",
        ),
        (
            ["--penalty", "band", "--penalty-exponent", "0.5"],
            "--penalty-exponent must be in [1, 16]",
        ),
    ],
)
def test_bad_band_flags_are_refused_naming_the_rule(
    capsys: pytest.CaptureFixture[str], argv: list[str], fragment: str
) -> None:
    assert main([*CORRIDOR, *argv]) == 2
    assert fragment in capsys.readouterr().err


def test_dolgovs_voronoi_field_reports_its_knobs_and_refuses_stray_ones(
    capsys: pytest.CaptureFixture[str],
) -> None:
    d = _json(capsys, *CORRIDOR, "--penalty", "voronoi", "--voronoi-alpha", "0.3")
    assert d["penalty"] == "voronoi" and d["voronoi_alpha_m"] == 0.3
    assert d["voronoi_max_m"] == 0.6 and d["status"] == "found"
    assert main([*CORRIDOR, "--penalty", "band", "--voronoi-alpha", "0.3"]) == 2
    assert "--voronoi-alpha applies" in capsys.readouterr().err
