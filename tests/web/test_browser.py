"""The workbench page in headless Chromium against the real app on a loopback port.

Each test drives the page as a user would (clicks on the map canvas, the cards' controls, the
upload form) and checks what it shows against the API's own answer to the same request: the
metrics table's numbers, the path's colour on the canvas where the path must pass, the error
text. Screenshots of each step go to out/web-artifacts/ (see conftest.py) to be looked at.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pytest
from playwright.sync_api import Page, expect

from clearnav.maps import load_map
from tests.support.data import shared_data_dir

OPEN_WORLD = "scenario:open-world"
# Free points of Open World, far apart, with boxes between them (metres).
START = (-7.9, -8.1)
GOAL = (8.1, 7.9)
# The page's palette, in card order (app.js PALETTE): Okabe-Ito blue, vermillion.
COLOURS = {1: (0x00, 0x72, 0xB2), 2: (0xD5, 0x5E, 0x00)}
# metrics-table column -> the digits the page rounds to
COLUMNS = {
    "length_m": 3,
    "min_clearance_m": 3,
    "mean_clearance_m": 3,
    "safe_pct": 1,
    "expansions": 0,
}


def open_page(page: Page, base: str, map_id: str = OPEN_WORLD) -> None:
    page.goto(f"{base}/?map={map_id}")
    expect(page.locator("body")).to_have_attribute("data-ready", "true")
    expect(page.get_by_test_id("map")).to_have_attribute("data-map", map_id)


def canvas_xy(page: Page, x: float, y: float) -> tuple[float, float]:
    px, py = page.evaluate("([x, y]) => clearnav.worldToCanvas(x, y)", [x, y])
    return float(px), float(py)


def click_world(page: Page, x: float, y: float) -> None:
    px, py = canvas_xy(page, x, y)
    page.get_by_test_id("map").click(position={"x": px, "y": py})


def place_start_goal(page: Page, start: tuple[float, float], goal: tuple[float, float]) -> None:
    page.get_by_label("start", exact=True).check()
    click_world(page, *start)
    click_world(page, *goal)  # the first click moves the page on to placing the goal


def settle(page: Page) -> None:
    """Wait until no card waits for its debounce or its answer."""
    page.wait_for_function("() => clearnav.settled()")


def page_pose(page: Page, which: str) -> list[float]:
    return [float(page.get_by_test_id(f"{which}-x").input_value()),
            float(page.get_by_test_id(f"{which}-y").input_value())]  # fmt: skip


def api_plan(base: str, body: dict[str, Any]) -> httpx.Response:
    return httpx.post(f"{base}/api/plan", json=body, timeout=60)


def assert_metrics_match(page: Page, card: int, api: dict[str, Any]) -> None:
    row = page.get_by_test_id(f"metrics-{card}")
    expect(row.locator("td[data-key=status]")).to_have_text(api["status"])
    for key, digits in COLUMNS.items():
        cell = row.locator(f"td[data-key={key}]")
        assert float(cell.get_attribute("data-value") or "nan") == api[key], key
        shown = str(round(api[key])) if digits == 0 else f"{api[key]:.{digits}f}"
        expect(cell).to_have_text(shown)
    assert float(row.locator("td[data-key=time_ms]").get_attribute("data-value") or "nan") >= 0


def _min_dist(p: np.ndarray, polyline: np.ndarray) -> float:
    """Distance (px) from point p to a polyline of shape (N, 2)."""
    a, b = polyline[:-1], polyline[1:]
    ab = b - a
    t = np.clip(((p - a) * ab).sum(1) / np.maximum((ab * ab).sum(1), 1e-12), 0, 1)
    return float(np.min(np.hypot(*(a + t[:, None] * ab - p).T)))


def assert_path_drawn(page: Page, path: list[list[float]], others: list[list[list[float]]],
                      colour: tuple[int, int, int]) -> int:  # fmt: skip
    """The path's colour is on the canvas at its points that no other path or marker covers."""
    px = np.array(page.evaluate("pts => pts.map(([x, y]) => clearnav.worldToCanvas(x, y))", path))
    other_px = [np.array(page.evaluate("pts => pts.map(([x, y]) => clearnav.worldToCanvas(x, y))", o))
                for o in others]  # fmt: skip
    ends = [px[0], px[-1]]
    checked = 0
    for p in px[2:-2]:
        if any(_min_dist(p, o) < 8 for o in other_px if len(o) > 1):
            continue
        if min(math.dist(p, e) for e in ends) < 16:
            continue
        x, y = round(p[0]), round(p[1])
        rgba = page.evaluate(
            """([x, y]) => Array.from(document.querySelector('[data-testid=map]')
                 .getContext('2d').getImageData(x - 1, y - 1, 3, 3).data)""",
            [x, y],
        )
        pixels = {tuple(rgba[i : i + 3]) for i in range(0, len(rgba), 4)}
        assert colour in pixels, f"path colour {colour} not at canvas ({x}, {y}): {pixels}"
        checked += 1
    assert checked >= 3, "too few path points clear of the other paths to check"
    return checked


def two_planners(page: Page, base: str) -> tuple[dict[str, Any], dict[str, Any]]:
    """Open World, start and goal clicked, card 1 A*, card 2 Clearance A* λ=8; the API's answers."""
    open_page(page, base)
    place_start_goal(page, START, GOAL)
    page.get_by_test_id("card-1-planner").select_option("astar")
    page.get_by_test_id("add-card").click()
    page.get_by_test_id("card-2-planner").select_option("clearance-astar")
    page.get_by_test_id("card-2-lambda").fill("8")
    settle(page)
    start, goal = page_pose(page, "start"), page_pose(page, "goal")
    assert math.dist(start, START) < 0.1 and math.dist(goal, GOAL) < 0.1
    astar = api_plan(
        base, {"map": OPEN_WORLD, "start": start, "goal": goal, "params": {"planner": "astar"}}
    )
    clear = api_plan(base, {"map": OPEN_WORLD, "start": start, "goal": goal,
                            "params": {"planner": "clearance-astar", "lambda": 8}})  # fmt: skip
    assert astar.status_code == 200 and clear.status_code == 200
    return astar.json(), clear.json()


def test_two_planners_draw_their_paths_and_the_api_numbers(
    page: Page, live_server: str, artifacts: Path
) -> None:
    astar, clear = two_planners(page, live_server)
    page.screenshot(path=str(artifacts / "01-two-planners.png"))
    assert astar["status"] == clear["status"] == "found"
    assert astar["path_world"] != clear["path_world"]
    assert_metrics_match(page, 1, astar)
    assert_metrics_match(page, 2, clear)
    assert_path_drawn(page, astar["path_world"], [clear["path_world"]], COLOURS[1])
    assert_path_drawn(page, clear["path_world"], [astar["path_world"]], COLOURS[2])
    expect(page.get_by_test_id("error")).to_be_hidden()


def test_the_lambda_slider_changes_the_clearance_path(
    page: Page, live_server: str, artifacts: Path
) -> None:
    _astar, before = two_planners(page, live_server)
    slider = page.get_by_test_id("card-2-lambda-slider")
    slider.focus()
    page.keyboard.press("End")  # keyboard-operable: the slider's maximum
    lam = float(slider.input_value())
    assert lam > 8
    expect(page.get_by_test_id("card-2-lambda")).to_have_value(slider.input_value())
    settle(page)
    page.screenshot(path=str(artifacts / "02-lambda-slider.png"))
    body = {"map": OPEN_WORLD, "start": page_pose(page, "start"), "goal": page_pose(page, "goal"),
            "params": {"planner": "clearance-astar", "lambda": lam}}  # fmt: skip
    after = api_plan(live_server, body).json()
    assert after["path_world"] != before["path_world"]
    assert after["length_m"] > before["length_m"]
    assert_metrics_match(page, 2, after)
    assert page.evaluate("() => clearnav.request(2).params.lambda") == lam
    assert_path_drawn(
        page, after["path_world"], [before["path_world"], _astar["path_world"]], COLOURS[2]
    )


def test_upload_a_map_server_map_and_plan_on_it(
    page: Page, live_server: str, artifacts: Path
) -> None:
    data = shared_data_dir()
    folder = None if data is None else data / "rosmaps"
    if folder is None or not (folder / "turtlebot3_world.yaml").is_file():
        pytest.skip("shared data absent: rosmaps/turtlebot3_world.yaml (set CLEARNAV_SHARED_DATA)")
    open_page(page, live_server)
    page.get_by_text("Upload a map").click()
    page.get_by_label("Files:").set_input_files(
        [str(folder / "turtlebot3_world.yaml"), str(folder / "turtlebot3_world.pgm")]
    )
    page.get_by_test_id("upload-button").click()
    canvas = page.get_by_test_id("map")
    expect(canvas).to_have_attribute("data-map", re.compile(r"^upload:"))
    map_id = canvas.get_attribute("data-map")
    expect(page.get_by_test_id("status")).to_contain_text("turtlebot3_world: 384 × 384 cells")
    place_start_goal(page, (-2.0, -0.5), (2.0, 0.5))
    settle(page)
    page.screenshot(path=str(artifacts / "03-upload-rosmap.png"))
    body: dict[str, Any] = {
        "map": map_id,
        "start": page_pose(page, "start"),
        "goal": page_pose(page, "goal"),
        "params": {},
    }
    api = api_plan(live_server, body).json()
    assert api["status"] == "found"
    assert_metrics_match(page, 1, api)
    assert_path_drawn(page, api["path_world"], [], COLOURS[1])


def test_simulate_follows_the_path_to_the_goal(
    page: Page, live_server: str, artifacts: Path
) -> None:
    open_page(page, live_server)
    place_start_goal(page, START, GOAL)
    settle(page)
    page.get_by_test_id("sim-card").select_option("1")
    page.get_by_test_id("sim-controller").select_option("regulated")
    page.get_by_test_id("simulate").click()
    outcome = page.get_by_test_id("outcome")
    expect(outcome).to_have_attribute("data-outcome", "reached", timeout=60_000)
    expect(outcome).to_contain_text("reached")
    page.wait_for_timeout(1500)  # the footprint part-way along the path
    page.screenshot(path=str(artifacts / "04-simulate.png"))
    page.wait_for_function("() => clearnav.state.sim.frame === clearnav.state.sim.trajectory.t_s.length - 1",
                           timeout=30_000)  # fmt: skip
    page.screenshot(path=str(artifacts / "05-simulate-end.png"))


def test_a_goal_on_an_obstacle_says_so(page: Page, live_server: str, artifacts: Path) -> None:
    grid = load_map(OPEN_WORLD)
    ys, xs = np.nonzero(grid.occupied)
    goal = grid.cell_to_world(int(xs[len(xs) // 2]), int(ys[len(ys) // 2]))
    open_page(page, live_server)
    place_start_goal(page, START, goal)
    settle(page)
    page.screenshot(path=str(artifacts / "06-goal-on-obstacle.png"))
    body = {"map": OPEN_WORLD, "start": page_pose(page, "start"), "goal": page_pose(page, "goal"),
            "params": {}}  # fmt: skip
    response = api_plan(live_server, body)
    assert 400 <= response.status_code < 500
    reason = response.json()["error"]
    assert "occupied" in reason
    error = page.get_by_test_id("error")
    expect(error).to_be_visible()
    expect(error).to_contain_text(reason)
    expect(page.get_by_test_id("metrics-1").locator("td[data-key=status]")).to_have_text("error")


def test_a_smoothed_path_is_drawn_over_its_grid_path(
    page: Page, live_server: str, artifacts: Path
) -> None:
    astar, _clear = two_planners(page, live_server)
    page.get_by_test_id("card-2-smooth").select_option("elastic")
    settle(page)
    page.screenshot(path=str(artifacts / "07-smoothed.png"))
    body = {"map": OPEN_WORLD, "start": page_pose(page, "start"), "goal": page_pose(page, "goal"),
            "params": {"planner": "clearance-astar", "lambda": 8, "smooth": "elastic"}}  # fmt: skip
    answer = api_plan(live_server, body).json()
    smoothed = answer["smoothed"]["path_world"]
    assert answer["smooth"] == "elastic" and smoothed != answer["path_world"]
    assert page.evaluate("() => clearnav.request(2).params.smooth") == "elastic"
    # Drawn in the card's colour at full strength; the grid path under it is faint.
    assert_path_drawn(page, smoothed, [astar["path_world"]], COLOURS[2])


def test_a_moved_start_and_the_paths_bottlenecks_are_shown(
    page: Page, live_server: str, artifacts: Path
) -> None:
    # (-7.9, -9.9): a cell on the map's bottom edge, 0.1 m from it; the floor is 0.3 m.
    open_page(page, live_server)
    place_start_goal(page, (-7.9, -9.9), GOAL)
    settle(page)
    expect(page.get_by_test_id("metrics-1").locator("td[data-key=status]")).to_have_text("error")
    expect(page.get_by_test_id("error")).to_contain_text("--escape-start")
    page.locator("[data-testid=card-1] details.more summary").click()
    page.get_by_test_id("card-1-escape_start").check()
    settle(page)
    page.screenshot(path=str(artifacts / "08-escaped-start.png"))
    body = {"map": OPEN_WORLD, "start": page_pose(page, "start"), "goal": page_pose(page, "goal"),
            "params": {"escape_start": True}}  # fmt: skip
    answer = api_plan(live_server, body).json()
    moved = answer["escape"]["start"]
    state = page.get_by_test_id("card-1").locator(".card-state")
    expect(state).to_contain_text(f"Start moved {moved['moved_m']:.2f} m")
    expect(state).to_contain_text("below the robot's floor of 0.3 m")
    expect(state).to_contain_text(
        f"Tightest point: {answer['bottlenecks']['tightest']['clearance_m']:.3f} m"
    )
    # The moved start: a dot in the card's colour, over the S marker.
    x, y = np.round(canvas_xy(page, *moved["world"])).astype(int)
    rgba = page.evaluate(
        """([x, y]) => Array.from(document.querySelector('[data-testid=map]')
             .getContext('2d').getImageData(x - 1, y - 1, 3, 3).data)""",
        [int(x), int(y)],
    )
    pixels = {tuple(rgba[i : i + 3]) for i in range(0, len(rgba), 4)}
    assert COLOURS[1] in pixels, pixels


def test_a_zones_file_is_sent_with_the_plan_and_drawn(
    page: Page, live_server: str, artifacts: Path, tmp_path: Path
) -> None:
    dock = [[-3.0, -3.0], [3.0, -3.0], [3.0, 3.0], [-3.0, 3.0]]
    layer = {"keepout": [{"name": "dock", "polygon": dock}],
             "speed": [{"name": "slow", "max_speed_m_s": 0.2,
                        "polygon": [[4.0, 4.0], [8.0, 4.0], [8.0, 8.0], [4.0, 8.0]]}]}  # fmt: skip
    file = tmp_path / "zones.json"
    file.write_text(json.dumps(layer))
    open_page(page, live_server)
    page.get_by_test_id("zones-file").set_input_files(str(file))
    place_start_goal(page, (-8.9, -8.9), (9.1, 9.1))
    settle(page)
    page.screenshot(path=str(artifacts / "06-zones.png"))
    body = {"map": OPEN_WORLD, "start": page_pose(page, "start"), "goal": page_pose(page, "goal"),
            "params": {}, "zones": layer}  # fmt: skip
    api = api_plan(live_server, body).json()
    assert api["status"] == "found" and [z["name"] for z in api["zones"]] == ["dock", "slow"]
    assert_metrics_match(page, 1, api)
    assert_path_drawn(page, api["path_world"], [], COLOURS[1])
    expect(page.get_by_test_id("error")).to_be_hidden()
