"""The workbench's JSON API, in process: every endpoint, its answers and its refusals.

The plan and simulate answers are compared with ``clearnav plan --json`` and
``clearnav simulate --json`` run through ``main()`` on the same request.
"""

from __future__ import annotations

import io
import json
import zipfile
from typing import Any

import numpy as np
import pytest

from clearnav.web._queries import _plain

pytest.importorskip("fastapi", reason="the web extra is not installed (pip install clearnav[web])")

from fastapi.testclient import TestClient  # after the skip guard
from PIL import Image

from clearnav.cli.main import main
from clearnav.control import CONTROLLER_FLAGS
from clearnav.grid import KeepoutZone, Zones, path_enters_keepout
from clearnav.maps import get_scenario
from clearnav.params import specs
from clearnav.planning import PLANNERS
from clearnav.web import Limits, create_app
from clearnav.web._schema import GROUPS

# Generous enough that no test here meets the rate limit except the one about it.
UNLIMITED = Limits(requests_per_s=1e6, burst=1_000_000)

# Timings differ between two runs of the same query.
TIMINGS = {"time_ms", "clearance_ms"}
# A query to an earlier one's goal, map and parameters is answered from the kept
# planner's cost-to-go: the same path cost, and expansions count what that took.
REPLANNED = TIMINGS | {"expansions"}

OPEN_WORLD = {"map": "scenario:open-world", "start": [-8.9, -8.9], "goal": [9.1, 9.1]}


@pytest.fixture(scope="module")
def client() -> TestClient:
    return TestClient(create_app(limits=UNLIMITED))


def cli_json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> dict[str, Any]:
    capsys.readouterr()
    main(argv)
    out: dict[str, Any] = json.loads(capsys.readouterr().out)
    return out


def cli_error(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    capsys.readouterr()
    assert main(argv) == 2
    return capsys.readouterr().err.strip().removeprefix("clearnav: error: ")


def without(d: dict[str, Any], keys: set[str]) -> dict[str, Any]:
    return {k: v for k, v in d.items() if k not in keys}


def movingai(rows: list[str]) -> bytes:
    head = f"type octile\nheight {len(rows)}\nwidth {len(rows[0])}\nmap\n"
    return (head + "\n".join(rows) + "\n").encode()


def png(arr: np.ndarray) -> bytes:
    out = io.BytesIO()
    Image.fromarray(arr).save(out, format="PNG")
    return out.getvalue()


def upload(client: TestClient, files: dict[str, bytes], **data: str) -> Any:
    parts = [("files", (name, content)) for name, content in files.items()]
    return client.post("/api/maps", files=parts, data=data)


# -- maps ---------------------------------------------------------------------------
def test_maps_lists_every_scenario_with_its_query_in_metres(client: TestClient) -> None:
    maps = {m["id"]: m for m in client.get("/api/maps").json()}
    ow = maps["scenario:open-world"]
    scenario = get_scenario("open-world")
    assert ow["source"] == "scenario" and (ow["width"], ow["height"]) == (100, 100)
    assert ow["resolution_m"] == 0.2 and ow["origin_m"] == [-10.0, -10.0]
    assert ow["suggested"]["start"] == pytest.approx(scenario.grid.cell_to_world(5, 5))
    assert ow["robot_radius_m"] is None and ow["row0_at_top"] is False
    assert maps["scenario:corridor"]["robot_radius_m"] == 0.2
    assert client.get("/api/maps/scenario:dense").json() == maps["scenario:dense"]


def test_unknown_map_is_a_404_with_a_reason(client: TestClient) -> None:
    r = client.get("/api/maps/scenario:nowhere")
    assert r.status_code == 404 and "unknown map 'scenario:nowhere'" in r.json()["error"]
    r = client.post("/api/plan", json={**OPEN_WORLD, "map": "dir:nothing"})
    assert r.status_code == 404


def test_image_is_one_pixel_per_cell_with_the_highest_y_on_top(client: TestClient) -> None:
    grid = get_scenario("dense").grid
    img = np.asarray(
        Image.open(io.BytesIO(client.get("/api/maps/scenario:dense/image.png").content))
    )
    assert img.shape == grid.shape
    np.testing.assert_array_equal(img[::-1] == 0, grid.occupied)
    assert set(np.unique(img)) <= {0, 255}


def test_movingai_image_keeps_the_files_first_line_on_top(client: TestClient) -> None:
    entry = upload(client, {"tiny.map": movingai(["@..", "...", "..T"])}).json()
    assert entry["row0_at_top"] is True and entry["source"] == "upload"
    img = np.asarray(
        Image.open(io.BytesIO(client.get(f"/api/maps/{entry['id']}/image.png").content))
    )
    # @ is occupied, T (trees) too; the first line of the file is pixel row 0.
    np.testing.assert_array_equal(img, [[0, 255, 255], [255, 255, 255], [255, 255, 0]])


def test_clearance_heat_map_same_size_blocked_black(client: TestClient) -> None:
    r = client.get("/api/maps/scenario:corridor/clearance.png?robot_radius=0.2&clearance=euclidean")
    assert r.status_code == 200 and r.headers["content-type"] == "image/png"
    assert float(r.headers["x-clearance-max-m"]) > 0
    grid = get_scenario("corridor").grid
    rgb = np.asarray(Image.open(io.BytesIO(r.content)))
    assert rgb.shape == (*grid.shape, 3)
    assert (rgb[::-1][grid.occupied] == 0).all()
    bad = client.get("/api/maps/scenario:corridor/clearance.png?clearance=taxicab")
    assert bad.status_code == 400 and "metric" in bad.json()["error"]
    neg = client.get("/api/maps/scenario:corridor/clearance.png?robot_radius=-1")
    assert neg.status_code == 400 and "robot_radius" in neg.json()["error"]
    nan = client.get("/api/maps/scenario:corridor/clearance.png?robot_radius=abc")
    assert nan.status_code == 422 and "robot_radius" in nan.json()["error"]


# -- schema -------------------------------------------------------------------------
def test_schema_is_generated_from_the_parameter_classes_and_registries(client: TestClient) -> None:
    s = client.get("/api/schema").json()
    assert set(s["groups"]) == {"search", "penalty", "smoothing", "clearance", "robot", "metrics",
                                "escape", "controller", "simulation"}  # fmt: skip
    for group, cls in GROUPS.items():
        assert [p["name"] for p in s["groups"][group]] == [p.public for p in specs(cls)]
    lam = next(p for p in s["groups"]["penalty"] if p["name"] == "lambda")
    assert lam["kind"] == "float" and lam["min"] == 0 and lam["endpoints"] == ["plan", "simulate"]
    speed = next(p for p in s["groups"]["robot"] if p["name"] == "max_speed_mps")
    assert speed["endpoints"] == ["simulate"]  # the base's limits matter to the simulator only
    planners = {p["name"]: p for p in s["planners"]}
    assert set(planners) == set(PLANNERS)
    assert planners["clearance-astar"]["penalty"] and not planners["astar"]["penalty"]
    assert [c["name"] for c in s["controllers"]] == list(CONTROLLER_FLAGS)


# -- plan ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("params", "flags"),
    [({}, []), ({"lambda": 8}, ["--lambda", "8"]),
     ({"planner": "astar", "robot_radius": 0.3}, ["--planner", "astar", "--robot-radius", "0.3"]),
     ({"compat": "seed", "lambda": 4}, ["--compat", "seed", "--lambda", "4"])],
)  # fmt: skip
def test_plan_is_clearnav_plan_json(
    client: TestClient, capsys: pytest.CaptureFixture[str], params: dict[str, Any],
    flags: list[str],
) -> None:  # fmt: skip
    r = client.post("/api/plan", json={**OPEN_WORLD, "params": params})
    assert r.status_code == 200
    cli = cli_json(capsys, ["plan", "scenario:open-world", "--start", "-8.9", "-8.9", "--goal",
                            "9.1", "9.1", "--world", "--json", *flags])  # fmt: skip
    assert without(r.json(), REPLANNED) == without(cli, REPLANNED)


def test_a_start_inside_the_floor_escapes_and_the_answer_carries_the_bottlenecks(
    client: TestClient, capsys: pytest.CaptureFixture[str]
) -> None:
    # (-7.9, -9.9) is the centre of a cell on the map's bottom edge (a wall): 0.1 m from it.
    body = {"map": "scenario:open-world", "start": [-7.9, -9.9], "goal": [9.1, 9.1]}
    r = client.post("/api/plan", json={**body, "params": {}})
    assert r.status_code == 400 and "--escape-start moves it" in r.json()["error"]
    r = client.post("/api/plan", json={**body, "params": {"escape_start": True}})
    assert r.status_code == 200
    answer = r.json()
    cli = cli_json(capsys, ["plan", "scenario:open-world", "--start", "-7.9", "-9.9", "--goal",
                            "9.1", "9.1", "--world", "--json", "--escape-start"])  # fmt: skip
    assert without(answer, REPLANNED) == without(cli, REPLANNED)
    moved = answer["escape"]["start"]
    assert moved["original_world"] == pytest.approx([-7.9, -9.9])
    assert moved["world"] == pytest.approx(answer["path_world"][0])
    assert moved["moved_m"] > 0 and "below the robot's floor of 0.3 m" in moved["reason"]
    report = answer["bottlenecks"]
    assert set(report) == {"max_width_m", "crossings", "tightest"}
    assert report["tightest"]["clearance_m"] >= 0.3 - 1e-9  # the floor holds along the path
    # Out of the bound: the command's refusal, naming it.
    r = client.post("/api/plan", json={**body, "params": {"escape_start": True,
                                                          "escape_distance": 0.05}})  # fmt: skip
    assert r.status_code == 400 and "no cell within 0.05 m" in r.json()["error"]


def test_plan_in_cells_is_the_cli_without_world(
    client: TestClient, capsys: pytest.CaptureFixture[str]
) -> None:
    body = {"map": "scenario:dense", "start": [3, 3], "goal": [56, 56], "cells": True}
    got = client.post("/api/plan", json=body).json()
    cli = cli_json(capsys, ["plan", "scenario:dense", "--start", "3", "3", "--goal", "56", "56",
                            "--json"])  # fmt: skip
    assert without(got, TIMINGS) == without(cli, TIMINGS) and got["start"] == [3, 3]


def test_a_replan_to_the_same_goal_walks_the_kept_cost_to_go(
    capsys: pytest.CaptureFixture[str],
) -> None:
    client = TestClient(create_app(limits=UNLIMITED))
    goal = OPEN_WORLD["goal"]
    answers = [client.post("/api/plan", json={**OPEN_WORLD, "start": start, "goal": goal}).json()
               for start in ([-8.9, -8.9], [-8.5, -8.9], [-6.5, 2.1])]  # fmt: skip
    first, built, walked = answers
    assert all(a["status"] == "found" for a in answers)
    assert built["expansions"] > first["expansions"]  # the field: every passable cell settled
    assert walked["expansions"] == len(walked["path"]) - 1  # then a walk down it
    cli = cli_json(capsys, ["plan", "scenario:open-world", "--start", "-6.5", "2.1", "--goal",
                            "9.1", "9.1", "--world", "--json"])  # fmt: skip
    # The same optimal cost; of equally cheap paths the walk may take another.
    assert walked["cost"] == pytest.approx(cli["cost"], rel=1e-12)
    assert walked["path"][0] == cli["path"][0] and walked["path"][-1] == cli["path"][-1]
    state = client.app.state  # type: ignore[attr-defined]
    assert state.planners.hits == 2 and state.planners.misses == 1


def test_no_path_and_expansion_limit_are_200_with_a_status(client: TestClient) -> None:
    walled = upload(client, {"walled.map": movingai(["..@..", "..@..", "..@.."])}).json()
    body = {"map": walled["id"], "start": [0, 1], "goal": [4, 1], "cells": True,
            "params": {"robot_radius": 0, "safety_margin": 0, "border": "open"}}  # fmt: skip
    r = client.post("/api/plan", json=body)
    assert r.status_code == 200 and r.json()["status"] == "no_path"
    r = client.post("/api/plan", json={**OPEN_WORLD, "params": {"max_expansions": 5}})
    assert r.status_code == 200 and r.json()["status"] == "expansion_limit"


@pytest.mark.parametrize(
    ("body", "flags"),
    [({"goal": [90.0, 9.0]}, ["--goal", "90", "9"]),  # outside the map
     ({"start": [-3.9, -5.9]}, ["--start", "-3.9", "-5.9"]),  # on a box
     ({"params": {"lambda": -1.0}}, ["--lambda", "-1"]),
     ({"params": {"planner": "astar", "lambda": 3}}, ["--planner", "astar", "--lambda", "3"]),
     ({"params": {"robot_radius": 2.0}}, ["--robot-radius", "2"]),  # does not fit at the start
     ({"params": {"safety_margin": -0.5}}, ["--safety-margin=-0.5"])],
)  # fmt: skip
def test_bad_requests_get_the_clis_reason(
    client: TestClient, capsys: pytest.CaptureFixture[str], body: dict[str, Any],
    flags: list[str],
) -> None:  # fmt: skip
    r = client.post("/api/plan", json={**OPEN_WORLD, **body})
    assert r.status_code == 400
    # Later --start/--goal flags replace the defaults, as argparse keeps the last one.
    argv = ["plan", "scenario:open-world", "--start", "-8.9", "-8.9", "--goal", "9.1", "9.1",
            "--world", *flags]  # fmt: skip
    # The same reason, except that a page has no --start/--goal flags to name.
    expected = cli_error(capsys, argv)
    assert r.json()["error"] == _plain(expected)
    assert "--world" not in r.json()["error"]
    if expected.startswith(("--start", "--goal")):  # "--goal 90 9 (metres, --world): ..."
        name, x, y = expected.split()[:3]
        assert r.json()["error"].startswith(f"{name[2:]} ({x}, {y}) m: ")


def raw_body(**parts: str) -> str:
    """A request body with the JSON text of some values written out (1e400, NaN)."""
    fields = {"map": '"scenario:open-world"', "start": "[-8.9, -8.9]", "goal": "[9.1, 9.1]",
              **parts}  # fmt: skip
    return "{" + ", ".join(f'"{k}": {v}' for k, v in fields.items()) + "}"


def test_non_finite_coordinates_are_refused(client: TestClient) -> None:
    for text, reason in (("[1e400, 0]", "finite"), ("[NaN, 0]", "not a JSON number"),
                         ("[Infinity, 0]", "not a JSON number")):  # fmt: skip
        r = client.post("/api/plan", content=raw_body(start=text))
        assert r.status_code == 400 and reason in r.json()["error"]
    r = client.post("/api/simulate", content=raw_body(start="[-8.9, -8.9, 1e999]"))
    assert r.status_code == 400 and "finite" in r.json()["error"]


@pytest.mark.parametrize(
    ("body", "reason"),
    [({"start": ["a", 0]}, "list of 2 numbers"),
     ({"start": [1, 2, 3]}, "list of 2 numbers"),
     ({"goal": None}, "goal must be a list"),
     ({"cells": "yes"}, "cells must be true or false"),
     ({"params": {"no_such": 1}}, "unknown parameter 'no_such'"),
     ({"params": {"params": "/etc/passwd"}}, "unknown parameter 'params'"),
     ({"params": {"corner_cutting": "yes"}}, "--corner-cutting must be true or false"),
     ({"params": {"max_expansions": 10**12}}, "this server allows at most"),
     ({"params": [1]}, "params must be an object"),
     ({"extra": 1}, "unknown key 'extra'"),
     ({"start": [2.5, 3], "cells": True}, "cells must be integers")],
)  # fmt: skip
def test_malformed_requests_are_400_with_a_reason(
    client: TestClient, body: dict[str, Any], reason: str
) -> None:
    r = client.post("/api/plan", json={**OPEN_WORLD, **body})
    assert r.status_code == 400, r.text
    assert reason in r.json()["error"]


def test_a_body_that_is_not_json_or_not_an_object_is_400(client: TestClient) -> None:
    for raw in (b"{nope", b"[1, 2]", b"\xff\xfe", b""):
        r = client.post("/api/plan", content=raw)
        assert r.status_code == 400 and r.json()["error"]


# -- simulate, downloads --------------------------------------------------------------
def test_simulate_is_clearnav_simulate_json_with_the_trajectory(
    client: TestClient, capsys: pytest.CaptureFixture[str]
) -> None:
    entry = client.get("/api/maps/scenario:corridor").json()
    start, goal = entry["suggested"]["start"], entry["suggested"]["goal"]
    body = {"map": "scenario:corridor", "start": [*start, 0.0], "goal": goal,
            "params": {"controller": "pure-pursuit", "robot_radius": 0.2}}  # fmt: skip
    r = client.post("/api/simulate", json=body)
    assert r.status_code == 200, r.text
    got = r.json()
    cli = cli_json(capsys, ["simulate", "scenario:corridor", "--start", str(start[0]),
                            str(start[1]), "0", "--goal", str(goal[0]), str(goal[1]), "--world",
                            "--controller", "pure-pursuit", "--json", "--trajectory"])  # fmt: skip
    assert got["outcome"] == cli["outcome"] == "reached"
    assert without(got, {"plan"}) == without(cli, {"plan"})
    assert without(got["plan"], TIMINGS) == without(cli["plan"], TIMINGS)
    assert set(got["trajectory"]) == {"t_s", "x_m", "y_m", "yaw_rad", "v_mps", "omega_radps",
                                      "contact"}  # fmt: skip


def test_simulate_refuses_a_bad_controller_parameter(client: TestClient) -> None:
    body = {**OPEN_WORLD, "params": {"pure_pursuit_lookahead_m": 1.0, "controller": "paper"}}
    r = client.post("/api/simulate", json=body)
    assert r.status_code == 400 and "sets the pure-pursuit controller" in r.json()["error"]


def test_path_downloads_as_json_and_csv(client: TestClient) -> None:
    plan = client.post("/api/plan", json=OPEN_WORLD).json()
    r = client.post("/api/path?format=csv", json=OPEN_WORLD)
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/csv")
    assert r.headers["content-disposition"] == 'attachment; filename="clearnav_path.csv"'
    lines = r.text.splitlines()
    assert lines[0] == "x_m,y_m,cell_x,cell_y" and len(lines) == len(plan["path"]) + 1
    x, y, cx, cy = lines[1].split(",")
    assert [float(x), float(y)] == plan["path_world"][0] and [int(cx), int(cy)] == plan["path"][0]
    j = client.post("/api/path?format=json", json=OPEN_WORLD)
    assert "attachment" in j.headers["content-disposition"]
    assert without(j.json(), REPLANNED) == without(plan, REPLANNED)
    assert client.post("/api/path?format=xml", json=OPEN_WORLD).status_code == 400
    none = client.post("/api/path", json={**OPEN_WORLD, "params": {"max_expansions": 3}})
    assert none.status_code == 404 and "expansion_limit" in none.json()["error"]


def test_bag_is_a_zipped_rosbag2_folder(client: TestClient) -> None:
    r = client.post("/api/bag", json=OPEN_WORLD)
    assert r.status_code == 200 and r.headers["content-type"] == "application/zip"
    names = zipfile.ZipFile(io.BytesIO(r.content)).namelist()
    assert "clearnav_run/metadata.yaml" in names
    assert any(n.endswith(".mcap") for n in names)


# -- the page, the description ----------------------------------------------------------
def test_openapi_is_served_and_no_page_loads_from_the_internet(client: TestClient) -> None:
    spec = client.get("/openapi.json").json()
    assert {"/api/maps", "/api/plan", "/api/simulate", "/api/path", "/api/bag"} <= set(
        spec["paths"]
    )
    assert "requestBody" in spec["paths"]["/api/plan"]["post"]
    # FastAPI's /docs and /redoc pull their scripts from a CDN: not served.
    assert client.get("/docs").status_code == 404 and client.get("/redoc").status_code == 404
    assert client.get("/").status_code == 200


def test_unknown_routes_and_methods_answer_json(client: TestClient) -> None:
    r = client.get("/api/nothing")
    assert r.status_code == 404 and "error" in r.json()
    r = client.delete("/api/maps/scenario:dense")
    assert r.status_code == 405 and "error" in r.json()


def test_requests_beyond_the_rate_are_429_with_a_reason() -> None:
    limited = TestClient(create_app(limits=Limits(requests_per_s=0.001, burst=3)))
    codes = [limited.get("/api/maps").status_code for _ in range(4)]
    assert codes == [200, 200, 200, 429]
    r = limited.get("/api/schema")
    assert r.status_code == 429 and "too many requests" in r.json()["error"]
    assert limited.get("/").status_code == 200  # the page itself is not limited


def test_an_internal_error_is_a_500_without_a_traceback(monkeypatch: pytest.MonkeyPatch) -> None:
    import clearnav.web.app as web_app

    def broken(_q: Any) -> Any:
        raise RuntimeError("secret detail from deep inside")

    monkeypatch.setattr(web_app, "plan_json", broken)
    c = TestClient(create_app(limits=UNLIMITED), raise_server_exceptions=False)
    r = c.post("/api/plan", json=OPEN_WORLD)
    assert r.status_code == 500
    assert r.json() == {"error": "internal error (RuntimeError); the request was not served"}


def test_a_plan_request_takes_zones_and_the_answer_carries_them(client: TestClient) -> None:
    dock = [[-2.0, -2.0], [2.0, -2.0], [2.0, 2.0], [-2.0, 2.0]]
    layer = {"keepout": [{"name": "dock", "polygon": dock}]}
    r = client.post("/api/plan", json={**OPEN_WORLD, "zones": layer})
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["status"] == "found"
    assert body["zones"] == [{"name": "dock", "kind": "keepout", "polygon": dock, "holes": []}]
    zones = Zones(keepout=(KeepoutZone(dock),))
    assert not path_enters_keepout(zones, body["path_world"])
    geojson = {"type": "FeatureCollection", "features": [{
        "type": "Feature", "properties": {"type": "keepout", "name": "dock"},
        "geometry": {"type": "Polygon", "coordinates": [[*dock, dock[0]]]}}]}  # fmt: skip
    r = client.post("/api/plan", json={**OPEN_WORLD, "zones": geojson})
    assert r.status_code == 200 and r.json()["path_world"] == body["path_world"]
    bad = client.post(
        "/api/plan", json={**OPEN_WORLD, "zones": {"keepout": [{"polygon": [[0, 0]]}]}}
    )
    assert bad.status_code == 400 and "zones" in bad.text and "keepout[0]" in bad.text
    assert "clearnav-zones-" not in bad.text  # the server's temporary path stays private
    assert client.post("/api/plan", json={**OPEN_WORLD, "zones": [1]}).status_code == 400
