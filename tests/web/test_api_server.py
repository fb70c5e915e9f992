"""The app on a real loopback socket: a slow plan does not stall other requests; ``clearnav serve``."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("fastapi", reason="the web extra is not installed (pip install clearnav[web])")

import httpx  # after the skip guard
import uvicorn

import clearnav.web.app as web_app
from clearnav.web import Limits, create_app

OPEN_WORLD = {"map": "scenario:open-world", "start": [-8.9, -8.9], "goal": [9.1, 9.1]}


@pytest.fixture
def server() -> Iterator[str]:
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM, socket.IPPROTO_TCP)
    sock.bind(("127.0.0.1", 0))
    app = create_app(limits=Limits(requests_per_s=1e6, burst=10**6))
    srv = uvicorn.Server(uvicorn.Config(app, log_level="warning", lifespan="off"))
    thread = threading.Thread(target=srv.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    deadline = time.monotonic() + 30
    while not srv.started:
        assert thread.is_alive() and time.monotonic() < deadline, "server did not start"
        time.sleep(0.02)
    yield f"http://127.0.0.1:{sock.getsockname()[1]}"
    srv.should_exit = True
    thread.join(10)
    sock.close()


def test_a_slow_plan_does_not_stall_the_map_list(
    server: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    release = threading.Event()
    entered = threading.Event()
    real = web_app.plan_json

    def slow_plan(q: Any) -> Any:
        entered.set()
        release.wait(60)  # a search that takes as long as the test wants
        return real(q)

    monkeypatch.setattr(web_app, "plan_json", slow_plan)
    answers: list[int] = []

    def plan() -> None:
        answers.append(httpx.post(f"{server}/api/plan", json=OPEN_WORLD, timeout=60).status_code)

    planner = threading.Thread(target=plan)
    planner.start()
    try:
        assert entered.wait(30), "the plan never started"
        maps = httpx.get(f"{server}/api/maps", timeout=30)
        assert maps.status_code == 200 and not answers  # answered while the plan still runs
    finally:
        release.set()
        planner.join(60)
    assert answers == [200]


def test_a_plan_past_the_time_limit_is_a_503_and_its_search_is_stopped(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    from fastapi.testclient import TestClient

    # Dijkstra corner to corner on an open 2000 x 2000 map: 4 M expansions, seconds. Any
    # shortest path: the clearance tie-break adds set-up (its weights) that a cancel,
    # which stops the search, cannot cut short, and that under load passed the 1 s below.
    np.save(tmp_path / "big.npy", np.zeros((2000, 2000), dtype=bool))
    real = web_app.plan_json
    finished = threading.Event()
    outcome: dict[str, Any] = {}

    def timed(q: Any) -> Any:
        try:
            outcome["status"] = real(q)["status"]
            return outcome
        finally:
            outcome["at"] = time.monotonic()
            finished.set()

    monkeypatch.setattr(web_app, "plan_json", timed)
    client = TestClient(create_app(tmp_path, limits=Limits(plan_time_s=0.2)))
    body = {"map": "dir:big", "start": [0, 0], "goal": [1999, 1999], "cells": True,
            "params": {"planner": "dijkstra", "jump_points": "off", "tie_break": "none"}}  # fmt: skip
    r = client.post("/api/plan", json=body)
    answered = time.monotonic()
    assert r.status_code == 503 and "limit of 0.2 s" in r.json()["error"]
    # The search was cancelled, not left to run to its end: its thread is free at once.
    assert finished.wait(10), "the search was not stopped"
    assert outcome["status"] == "cancelled"
    assert outcome["at"] - answered < 1.0


def test_clearnav_serve_prints_the_bound_loopback_url_and_serves() -> None:
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    with subprocess.Popen(
        [sys.executable, "-m", "clearnav.cli.main", "serve", "--port", "0"],
        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, env=env,
    ) as proc:  # fmt: skip
        _check_served(proc)


def _check_served(proc: subprocess.Popen[str]) -> None:
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline().strip()
        assert line.startswith("clearnav serve: http://127.0.0.1:") and line.endswith(
            "/ (loopback only)"
        ), line
        url = line.split()[2]
        port = int(url.rsplit(":", 1)[1].strip("/"))
        assert port != 0
        for _ in range(100):
            try:
                r = httpx.get(f"{url}api/maps", timeout=10)
                break
            except httpx.ConnectError:
                time.sleep(0.1)
        assert r.status_code == 200 and r.json()[0]["id"] == "scenario:open-world"
    finally:
        proc.terminate()
        proc.wait(10)


@pytest.mark.parametrize(
    ("argv", "reason"),
    [(["--port", "70000"], "--port must be in 0..65535"),
     (["--maps", "/nonexistent-folder"], "is not a folder")],
)  # fmt: skip
def test_clearnav_serve_refuses_bad_flags(
    argv: list[str], reason: str, capsys: pytest.CaptureFixture[str]
) -> None:
    from clearnav.cli.main import main

    assert main(["serve", *argv]) == 2
    assert reason in capsys.readouterr().err


def test_serve_binds_a_tcp_socket_so_answers_are_not_held_back() -> None:
    # asyncio sets TCP_NODELAY only on sockets whose proto is IPPROTO_TCP; with proto 0
    # every two-part answer waited ~40 ms for the client's delayed ACK.
    from clearnav.cli.serve import _bind

    sock = _bind("127.0.0.1", 0)
    try:
        assert sock.proto == socket.IPPROTO_TCP and sock.getsockname()[0] == "127.0.0.1"
    finally:
        sock.close()
