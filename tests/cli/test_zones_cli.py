"""``--zones`` on ``clearnav plan`` and ``clearnav simulate``: YAML, GeoJSON and Nav2 masks."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from clearnav.cli.main import main
from clearnav.grid import KeepoutZone, Zones, path_enters_keepout

RES = 0.05
ROBOT = ("--resolution", str(RES), "--robot-radius", "0.1", "--safety-margin", "0")
# A wall of keep-out across the middle of a 3 x 2 m room, open at the top.
LAYER = """\
keepout:
  - name: barrier
    polygon: [[1.4, 0.0], [1.6, 0.0], [1.6, 1.4], [1.4, 1.4]]
speed:
  - name: slow
    polygon: [[2.0, 0.0], [3.0, 0.0], [3.0, 2.0], [2.0, 2.0]]
    max_speed_m_s: 0.2
"""
BARRIER = Zones(keepout=(KeepoutZone([[1.4, 0.0], [1.6, 0.0], [1.6, 1.4], [1.4, 1.4]]),))


@pytest.fixture
def room(tmp_path: Path) -> Path:
    path = tmp_path / "room.npy"
    np.save(path, np.zeros((40, 60), dtype=bool))
    return path


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, dict, str]:  # type: ignore[type-arg]
    code = main([*argv, "--json"])
    out = capsys.readouterr()
    return code, json.loads(out.out) if out.out else {}, out.err


def test_plan_goes_round_a_keepout_layer_and_lists_the_zones(
    room: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    layer = tmp_path / "zones.yaml"
    layer.write_text(LAYER)
    args = ("plan", str(room), "--start", "10", "10", "--goal", "50", "10", *ROBOT)
    code, plain, _ = _run(capsys, *args)
    assert code == 0 and path_enters_keepout(BARRIER, plain["path_world"])
    code, zoned, _ = _run(capsys, *args, "--zones", str(layer))
    assert code == 0 and not path_enters_keepout(BARRIER, zoned["path_world"])
    assert zoned["length_m"] > plain["length_m"] + 1.0
    assert zoned["zones"] == [
        {"name": "barrier", "kind": "keepout", "holes": [],
         "polygon": [[1.4, 0.0], [1.6, 0.0], [1.6, 1.4], [1.4, 1.4]]},
        {"name": "slow", "kind": "speed", "max_speed_m_s": 0.2, "speed_percent": None,
         "holes": [], "polygon": [[2.0, 0.0], [3.0, 0.0], [3.0, 2.0], [2.0, 2.0]]},
    ]  # fmt: skip
    code, _, err = _run(capsys, "plan", str(room), "--start", "30", "5", "--goal", "50", "10",
                        *ROBOT, "--zones", str(layer))  # fmt: skip
    assert code == 2 and "inside keep-out zone 'barrier'" in err


def test_a_nav2_keepout_mask_is_read_cell_for_cell(
    room: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # The mask image: 60 x 40, black (value 100, keep-out) on columns 28..31 of rows 0..27
    # counted from the bottom; image row 0 is the top.
    img = np.full((40, 60), 254, dtype=np.uint8)
    img[40 - 28 :, 28:32] = 0
    (tmp_path / "mask.pgm").write_bytes(b"P5\n60 40\n255\n" + img.tobytes())
    (tmp_path / "mask.yaml").write_text(
        "image: mask.pgm\nmode: trinary\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    code, out, _ = _run(capsys, "plan", str(room), "--start", "10", "10", "--goal", "50", "10",
                        *ROBOT, "--zones", str(tmp_path / "mask.yaml"))  # fmt: skip
    assert code == 0 and out["zones"] == [{"name": "mask", "kind": "mask", "keepout": True,
                                           "speed": False}]  # fmt: skip
    cells = np.array(out["path"])
    assert np.all(cells[:, 1][(cells[:, 0] >= 26) & (cells[:, 0] <= 33)] >= 30)  # over the top


def test_simulate_reports_the_speed_caps_kept(
    room: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    layer = tmp_path / "zones.geojson"
    layer.write_text(json.dumps({"type": "FeatureCollection", "features": [{
        "type": "Feature", "properties": {"type": "speed", "name": "slow", "max_speed_m_s": 0.2},
        "geometry": {"type": "Polygon",
                     "coordinates": [[[1.0, 0.0], [2.0, 0.0], [2.0, 2.0], [1.0, 2.0], [1.0, 0.0]]]},
    }]}))  # fmt: skip
    code, out, _ = _run(capsys, "simulate", str(room), "--start", "10", "10", "--goal", "50",
                        "10", *ROBOT, "--zones", str(layer))  # fmt: skip
    assert code == 0 and out["outcome"] == "reached"
    caps = out["speed_caps"]
    assert caps["kept"] and caps["lowest_cap_m_s"] == 0.2
    assert 0.15 < caps["max_speed_in_zones_m_s"] <= 0.2 + 1e-9 and caps["steps_in_zones"] > 20
    assert out["zones"][0]["name"] == "slow"
    main(["simulate", str(room), "--start", "10", "10", "--goal", "50", "10", *ROBOT,
          "--zones", str(layer)])  # fmt: skip
    assert "speed zones:" in capsys.readouterr().out


def test_bad_zone_files_exit_2_naming_the_file_and_the_rule(
    room: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("keepout:\n  - polygon: [[0, 0], [1, 0]]\n")
    base = ("plan", str(room), "--start", "10", "10", "--goal", "50", "10", *ROBOT)
    code, _, err = _run(capsys, *base, "--zones", str(bad))
    assert code == 2 and "bad.yaml" in err and "keepout[0]" in err
    code, _, err = _run(capsys, *base, "--zones", str(tmp_path / "missing.yaml"))
    assert code == 2 and "missing.yaml" in err
    code, _, err = _run(capsys, *base, "--zone-filter-info", str(bad))
    assert code == 2 and "--zone-filter-info" in err


def test_bottlenecks_takes_zones_too(
    room: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # A keep-out band leaving a 0.3 m gap at the top of the room: a passage the report finds.
    layer = tmp_path / "gap.yaml"
    layer.write_text(
        "keepout:\n  - name: band\n    polygon: [[1.4, 0.0], [1.6, 0.0], [1.6, 1.7], [1.4, 1.7]]\n"
    )
    code, plain, _ = _run(capsys, "bottlenecks", str(room), *ROBOT)
    code2, zoned, _ = _run(capsys, "bottlenecks", str(room), *ROBOT, "--zones", str(layer))
    assert code == code2 == 0
    assert len(zoned["passages"]) > len(plain["passages"])
