"""The workbench's ASGI app: a JSON API over the core, and the page at ``/``.

``create_app(maps_dir=None, limits=None)`` returns a FastAPI application; ``clearnav serve``
runs it on uvicorn. Every path below is a contract the browser page is written against.

Coordinates: metres in the map frame unless ``"cells": true``; cells are ``(x, y)`` =
(column, row) with ``y = 0`` the bottom row of the map (the lowest y). Errors are
``{"error": "reason"}`` with a 4xx status (400 bad request, 404 unknown map, 413 too
large, 422 a URL query parameter of the wrong type, 429 too many requests, 503 the
plan ran past the time limit; malformed JSON bodies are 400);
never a 500 with a traceback.

``GET /api/maps``
    A list of map entries, each::

        {"id": "scenario:open-world" | "dir:NAME" | "upload:<random>",
         "name": str, "width": int, "height": int (cells), "resolution_m": float,
         "origin_m": [x, y] (the outer corner of cell (0, 0), metres),
         "source": "scenario" | "dir" | "upload",
         "suggested": {"start": [x, y], "goal": [x, y]} (metres) or null,
         "robot_radius_m": float or null (the scenario's robot),
         "row0_at_top": bool (see image.png)}

``POST /api/maps`` (multipart/form-data, field ``files``, one or more)
    A map_server YAML with its PGM/PNG image (the YAML's ``image`` must name one of the
    uploaded files by a plain name: no folder, no ``..``, not absolute), or one MovingAI
    ``.map``, or one plain image (``.png``, ``.pgm``, ...) with optional form fields
    ``resolution_m`` (default 1) and ``origin`` ("x,y" metres, default "0,0"). Returns
    the new entry (status 201). Limits: upload bytes and map cells, each refused with a
    413 that says the limit. Uploads are kept in a bounded LRU (the oldest is dropped).

``GET /api/maps/{id}``
    One entry.

``GET /api/maps/{id}/image.png``
    The occupancy picture, one pixel per cell: free white (255), occupied black (0),
    unknown grey (205, as map_saver writes). Pixel row 0 is the TOP of the picture and
    shows the highest y (cell row ``height - 1``), as a map_server image does — unless
    the entry's ``row0_at_top`` is true (MovingAI maps), when pixel row ``j`` is cell row
    ``j`` (the file's first line at the top, y growing downward). Pixel column ``i`` is
    cell column ``i`` always.

``GET /api/maps/{id}/clearance.png?robot_radius=R&clearance=METRIC``
    A heat map of the navigation map's clearance (the ``clearance`` metric, default
    euclidean; ``robot_radius`` in metres, default the planners' default robot), same
    size and orientation as image.png. Colour map: blocked cells black; free cells
    inside the robot's clearance floor (where the robot's centre may not go) dark red
    (110, 0, 0); passable cells linear in clearance from red (255, 0, 0) at 0 m through
    yellow (255, 255, 0) at half to white at the largest clearance of the map's passable
    cells, which the header ``X-Clearance-Max-M`` gives in metres (for a legend).

``GET /api/schema``
    ``{"groups": {"search"|"penalty"|"clearance"|"robot"|"metrics"|"controller"|
    "simulation": [{"name", "kind", "default", "unit", "help", "min", "max",
    "min_exclusive", "max_exclusive", "choices", "nullable", "none_means", "describe",
    "endpoints": ["plan", "simulate"] (which requests take it)}]},
    "planners": [{"name", "summary", "penalty": bool, "heuristic": bool, "optimal"}],
    "controllers": [{"name", "params": [same fields as a group entry]}]}``, generated
    from the parameter dataclasses and the registries. ``name`` is the public name
    (``lambda``, ``robot_radius``) used in ``params`` below. The robot group's base
    limits (``max_speed_mps`` ...) and the controller and simulation groups apply to
    simulate only (``endpoints``); plan refuses them as unknown, as ``clearnav plan``
    has no such flags. A controller's own parameters are named with its prefix
    (``pure_pursuit_lookahead_m``), as in a ``--params`` file.

``POST /api/plan``
    Body ``{"map": id, "start": [x, y], "goal": [x, y], "cells": false,
    "params": {public name: value}}`` → exactly ``clearnav plan --json``'s object
    (same keys, floats to 12 significant digits, non-finite as null). Status 200 also
    when no path is found (its ``status`` field says so); 4xx with the CLI's reason for
    a bad request (unknown map, non-finite or out-of-map coordinates, start or goal
    blocked or the robot does not fit, a bad or unknown parameter named as the CLI
    names it). ``max_expansions`` is set to the server's budget when not given, and a
    larger one is refused; a plan that runs past the server's time limit is a 503.
    The server keeps a planner per map and parameters recently used: a request to
    the goal of the one before builds that goal's exact cost-to-go (its
    ``expansions`` then count every passable cell) and the ones after walk down it
    (``expansions`` = the steps walked), with the same optimal cost as a search.

``POST /api/simulate``
    Body as for plan, ``start`` may be ``[x, y, yaw_rad]``; ``params`` also takes the
    robot, controller and simulation parameters → ``clearnav simulate --json
    --trajectory``'s object (``outcome``, ``plan``, ``trajectory`` ...).

``POST /api/path?format=json|csv``
    Body as for plan → a download (``Content-Disposition: attachment``): the plan JSON,
    or CSV with the header ``x_m,y_m,cell_x,cell_y``. 4xx as for plan; a request that
    finds no path is a 404 with the status in the reason.

``POST /api/bag``
    Body as for simulate → ``application/zip`` of the rosbag2 (MCAP) folder
    ``clearnav_run/`` (``metadata.yaml`` and the ``.mcap``); 404 when no path was found.

``GET /openapi.json``
    FastAPI's description. No ``/docs`` page: FastAPI's loads its script from the
    internet, and nothing here may.

``GET /``
    The page, from ``clearnav/web/static/`` (index.html, app.js, style.css).
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import json
import math
from collections.abc import Awaitable, Callable
from functools import partial
from pathlib import Path
from typing import Any, TypeVar

try:
    from fastapi import FastAPI, Request
    from fastapi.exceptions import RequestValidationError
    from fastapi.responses import HTMLResponse, JSONResponse, Response
    from fastapi.staticfiles import StaticFiles
    from pydantic import BaseModel, Field
    from starlette.exceptions import HTTPException as StarletteHTTPException
except ImportError as exc:  # pragma: no cover - exercised only without the extra
    raise ImportError(
        "clearnav's web workbench needs the web extra: pip install 'clearnav[web]' "
        f"({exc.name} is missing)"
    ) from exc

from clearnav.errors import ClearnavError
from clearnav.grid.navmap import ClearanceParams, navigation_map
from clearnav.planning.cache import PlannerCache
from clearnav.robot.params import RobotParams
from clearnav.web._errors import WebError
from clearnav.web._images import clearance_png, occupancy_png
from clearnav.web._limits import Limits, RateLimiter
from clearnav.web._maps import MapEntry, MapStore, read_upload
from clearnav.web._queries import (
    Query,
    bag_zip,
    path_csv,
    plan_json,
    query_of,
    simulate_json,
)
from clearnav.web._schema import schema

__all__ = ["STATIC_DIR", "create_app"]

STATIC_DIR = Path(__file__).resolve().parent / "static"

T = TypeVar("T")

# A running search: its request (asked whether the client is still there) and query.
Searching = tuple[Request, Query]

_PLACEHOLDER = (
    "<!doctype html><html lang='en'><head><meta charset='utf-8'><title>clearnav</title>"
    "</head><body><h1>clearnav serve</h1><p>The page is not installed; the API is at "
    "<a href='/api/maps'>/api/maps</a> and described at <a href='/openapi.json'>"
    "/openapi.json</a>.</p></body></html>"
)


class PlanBody(BaseModel):
    """The body of ``POST /api/plan`` and ``/api/path`` (documentation only)."""

    map: str = Field(examples=["scenario:open-world"])
    start: list[float] = Field(examples=[[-9.0, -9.0]], description="metres, or cells")
    goal: list[float] = Field(examples=[[9.0, 9.0]])
    cells: bool = Field(False, description="start and goal are cells (column, row)")
    params: dict[str, Any] = Field(default_factory=dict, examples=[{"lambda": 8}])


class SimulateBody(PlanBody):
    """The body of ``POST /api/simulate`` and ``/api/bag``: start may carry a yaw [rad]."""


def _body_doc(model: type[BaseModel]) -> dict[str, Any]:
    return {"requestBody": {"required": True, "content": {
        "application/json": {"schema": model.model_json_schema()}}}}  # fmt: skip


def _error(status: int, message: str) -> JSONResponse:
    return JSONResponse({"error": message}, status_code=status)


async def _json_body(request: Request, limit: int) -> Any:
    raw = await request.body()
    if len(raw) > limit:
        raise WebError(413, f"request body of {len(raw)} bytes; the limit is {limit}")
    try:
        return json.loads(raw, parse_constant=_refuse_constant)
    except (ValueError, UnicodeDecodeError) as exc:
        raise WebError(400, f"the request body is not valid JSON: {exc}") from None


def _refuse_constant(name: str) -> float:
    raise ValueError(f"{name} is not a JSON number")


def create_app(maps_dir: Path | None = None, limits: Limits | None = None) -> FastAPI:
    """The workbench's app: the API in this module's docstring, the page at ``/``.

    Parameters
    ----------
    maps_dir : Path, optional
        A folder whose map files (map_server YAML, MovingAI .map, images) are
        offered as ``dir:NAME``, read once here.
    limits : Limits, optional
        Upload, map, rate and plan bounds (default :class:`Limits`).

    Returns
    -------
    FastAPI
        The app; ``app.state.maps`` is its :class:`~clearnav.web._maps.MapStore`
        (``.problems`` lists the folder's files that could not be read).

    Raises
    ------
    OSError
        ``maps_dir`` cannot be listed. (Inside the app, a refused request is
        answered with its status and ``{"error": reason}``, never raised.)
    """
    lim = Limits() if limits is None else limits
    maps = MapStore(maps_dir, uploads_kept=lim.uploads_kept)
    rate = RateLimiter(lim.requests_per_s, lim.burst)
    # Searches run here, off the event loop (the kernels release the GIL), so a slow
    # plan leaves the loop free for every other request.
    pool = concurrent.futures.ThreadPoolExecutor(lim.workers, thread_name_prefix="clearnav-plan")
    app = FastAPI(title="clearnav workbench", description=__doc__ or "", docs_url=None,
                  redoc_url=None, swagger_ui_oauth2_redirect_url=None)  # fmt: skip
    app.state.maps = maps
    app.state.limits = lim
    # One kept planner per map and configuration a worker may be using, and as many
    # again recently used: a replan to the same goal walks its cost-to-go field.
    app.state.planners = planners = PlannerCache(max_planners=2 * lim.workers,
                                                 max_cells=2 * lim.max_cells)  # fmt: skip

    async def off_loop(fn: Callable[..., T], *args: Any, search: Searching | None = None) -> T:
        """``fn(*args)`` on the pool, answered with a 503 past the time limit.

        With ``search`` (the request and its query), its cancel event is set when
        the limit passes or the client goes away: the search stops within a few
        thousand expansions, which frees its worker thread.
        """
        future = asyncio.get_running_loop().run_in_executor(pool, partial(fn, *args))
        try:
            if search is None:
                return await asyncio.wait_for(future, lim.plan_time_s)
            return await _until_done(future, search[0], lim.plan_time_s)
        except TimeoutError:
            raise WebError(
                503,
                f"the request took longer than this server's limit of {lim.plan_time_s:g} s "
                "(the search was stopped); try a smaller max_expansions or a smaller map",
            ) from None
        except _ClientGoneError:
            # Nobody reads this answer; it only keeps the log free of a 500.
            raise WebError(
                503, "the client closed the connection; the search was stopped"
            ) from None
        finally:
            # Done: no effect. Given up on (time limit, client gone, server stopping):
            # the search sees it at its next check and returns.
            if search is not None:
                search[1].cancel.set()

    async def query(request: Request, command: str) -> Query:
        return query_of(await _json_body(request, 1_000_000), command, maps, lim, planners)

    @app.exception_handler(WebError)
    async def web_error(_request: Request, exc: WebError) -> JSONResponse:
        return _error(exc.status, exc.message)

    @app.exception_handler(RequestValidationError)
    async def invalid(_request: Request, exc: RequestValidationError) -> JSONResponse:
        parts = [
            f"{'.'.join(map(str, e.get('loc', ())))}: {e.get('msg', '')}" for e in exc.errors()
        ]
        return _error(422, "; ".join(parts) or "malformed request")

    @app.exception_handler(StarletteHTTPException)
    async def http_error(_request: Request, exc: StarletteHTTPException) -> JSONResponse:
        return _error(exc.status_code, str(exc.detail))

    @app.exception_handler(Exception)
    async def unexpected(_request: Request, exc: Exception) -> JSONResponse:
        # A bug, not a bad request: say what failed, never the traceback.
        return _error(500, f"internal error ({type(exc).__name__}); the request was not served")

    @app.middleware("http")
    async def rate_limit(
        request: Request, call_next: Callable[[Request], Awaitable[Response]]
    ) -> Response:
        if request.url.path.startswith("/api/"):
            client = request.client.host if request.client else "unknown"
            if not rate.allow(client):
                return _error(
                    429,
                    f"too many requests: this server answers {lim.requests_per_s:g} requests "
                    f"per second per client (bursts of {lim.burst}); wait a moment",
                )
        return await call_next(request)

    @app.get("/api/maps")
    async def list_maps() -> list[dict[str, Any]]:
        return [e.to_json() for e in maps.entries()]

    @app.post("/api/maps", status_code=201)
    async def upload_map(request: Request) -> JSONResponse:
        length = request.headers.get("content-length")
        if length is not None and length.isdigit() and int(length) > lim.upload_bytes + 65536:
            raise WebError(413, f"upload of {length} bytes; this server takes at most "
                                f"{lim.upload_bytes} bytes")  # fmt: skip
        files: dict[str, bytes] = {}
        total = 0
        async with request.form(max_files=8, max_fields=8) as form:
            for item in form.getlist("files"):
                if isinstance(item, str):
                    raise WebError(400, "'files' must be file parts (multipart/form-data)")
                data = await item.read()
                total += len(data)
                if total > lim.upload_bytes:
                    raise WebError(413, f"upload larger than this server's limit of "
                                        f"{lim.upload_bytes} bytes")  # fmt: skip
                files[item.filename or "upload"] = data
            fields = {k: form.get(k) for k in ("resolution_m", "origin")}
        text = {k: v if isinstance(v, str) else None for k, v in fields.items()}
        grid, source = await off_loop(
            partial(read_upload, resolution_m=text["resolution_m"], origin=text["origin"]),
            files,
            lim,
        )
        return JSONResponse(maps.add_upload(grid, source).to_json(), status_code=201)

    @app.get("/api/maps/{map_id}")
    async def get_map(map_id: str) -> dict[str, Any]:
        return maps.get(map_id).to_json()

    @app.get("/api/maps/{map_id}/image.png")
    async def map_image(map_id: str) -> Response:
        entry = maps.get(map_id)
        return Response(await off_loop(_occupancy, entry), media_type="image/png")

    @app.get("/api/maps/{map_id}/clearance.png")
    async def map_clearance(
        map_id: str, robot_radius: float | None = None, clearance: str | None = None
    ) -> Response:
        entry = maps.get(map_id)
        png, top_m = await off_loop(_clearance, entry, robot_radius, clearance)
        return Response(png, media_type="image/png",
                        headers={"X-Clearance-Max-M": f"{top_m:.6g}"})  # fmt: skip

    @app.get("/api/schema")
    async def get_schema() -> dict[str, Any]:
        return schema()

    @app.post("/api/plan", openapi_extra=_body_doc(PlanBody))
    async def post_plan(request: Request) -> dict[str, Any]:
        q = await query(request, "plan")
        return await off_loop(plan_json, q, search=(request, q))

    @app.post("/api/simulate", openapi_extra=_body_doc(SimulateBody))
    async def post_simulate(request: Request) -> dict[str, Any]:
        q = await query(request, "simulate")
        return await off_loop(simulate_json, q, search=(request, q))

    @app.post("/api/path", openapi_extra=_body_doc(PlanBody))
    async def post_path(request: Request, format: str = "json") -> Response:
        if format not in ("json", "csv"):
            raise WebError(400, f"format must be json or csv, got {format!r}")
        q = await query(request, "plan")
        plan = await off_loop(plan_json, q, search=(request, q))
        if plan["status"] != "found":
            raise WebError(404, f"no path to download: the plan's status is {plan['status']}")
        name = f"clearnav_path.{format}"
        headers = {"Content-Disposition": f'attachment; filename="{name}"'}
        if format == "csv":
            return Response(path_csv(plan), media_type="text/csv", headers=headers)
        return JSONResponse(plan, headers=headers)

    @app.post("/api/bag", openapi_extra=_body_doc(SimulateBody))
    async def post_bag(request: Request) -> Response:
        q = await query(request, "simulate")
        data = await off_loop(bag_zip, q, search=(request, q))
        headers = {"Content-Disposition": 'attachment; filename="clearnav_run.zip"'}
        return Response(data, media_type="application/zip", headers=headers)

    if (STATIC_DIR / "index.html").is_file():
        app.mount("/", StaticFiles(directory=STATIC_DIR, html=True), name="page")
    else:

        @app.get("/", response_class=HTMLResponse)
        async def placeholder() -> str:
            return _PLACEHOLDER

    return app


# How often a search's request is asked whether its client is still there, seconds.
DISCONNECT_POLL_S = 0.25


class _ClientGoneError(Exception):
    """The client of a running search closed its connection."""


async def _until_done(future: asyncio.Future[T], request: Request, limit_s: float) -> T:
    """``future``'s result; TimeoutError after ``limit_s``, _ClientGoneError if the client left.

    Starlette's ``is_disconnected`` does not wait (it looks at a message already
    there), so polling it every DISCONNECT_POLL_S costs next to nothing.
    """
    loop = asyncio.get_running_loop()
    deadline = loop.time() + limit_s
    while True:
        remaining = deadline - loop.time()
        if remaining <= 0:
            future.cancel()
            raise TimeoutError
        done, _ = await asyncio.wait({future}, timeout=min(remaining, DISCONNECT_POLL_S))
        if done:
            return future.result()
        if await request.is_disconnected():
            future.cancel()
            raise _ClientGoneError


def _occupancy(entry: MapEntry) -> bytes:
    return occupancy_png(entry.grid)


def _clearance(
    entry: MapEntry, robot_radius: float | None, metric: str | None
) -> tuple[bytes, float]:
    """The heat map of the navigation map ``clearnav plan`` would build for these settings."""
    radius = RobotParams().robot_radius_m if robot_radius is None else robot_radius
    if not math.isfinite(radius) or radius < 0:
        raise WebError(400, f"robot_radius must be a finite number >= 0 m, got {robot_radius!r}")
    try:
        params = ClearanceParams() if metric is None else ClearanceParams(metric=metric)  # type: ignore[arg-type]  # checked by ClearanceParams
        nav = navigation_map(entry.grid, params, robot_radius_m=radius)
    except ClearnavError as exc:
        raise WebError(400, str(exc)) from None
    return clearance_png(nav)
