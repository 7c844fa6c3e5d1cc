"""The panel's web side: a Starlette app (a static page, a server-sent event stream of the
cell's state and events, the commands as JSON posts, the newest camera frame) over a
:class:`PanelBridge`."""

from __future__ import annotations

import asyncio
import json
from collections.abc import AsyncIterator
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, Response, StreamingResponse
from starlette.routing import Mount, Route
from starlette.staticfiles import StaticFiles

from scoopcell.app.config.loading import ConfigError
from scoopcell.app.panel.bridge import PanelBridge
from scoopcell.app.services.supervision import VERBS, order_payload_from_text

STATIC = Path(__file__).parent / "static"
KEEPALIVE_S = 10.0


def _sse(kind: str, data: dict[str, Any]) -> bytes:
    return f"event: {kind}\ndata: {json.dumps(data)}\n\n".encode()


def command_body(verb: str, form: dict[str, Any]) -> dict[str, Any] | None:
    """The ``cmd/<verb>`` payload of what the page posted: ``start`` takes ``order_yaml`` (the
    order as YAML or JSON text, from the form or a file) or ``resume`` (a run folder);
    ``confirm`` an optional ``override``. Raises ConfigError on a malformed order."""
    if verb == "start":
        if form.get("resume"):
            return {"resume": str(form["resume"])}
        text = form.get("order_yaml")
        if not isinstance(text, str) or not text.strip():
            raise ConfigError("start needs an order (YAML in the form, or a file) or a run to resume")
        return order_payload_from_text(text, "the order")
    if verb == "confirm" and form.get("override"):
        return {"override": str(form["override"])}
    return None


def create_panel_app(bridge: PanelBridge) -> Starlette:
    """The panel's routes on ``bridge`` (the caller opens and closes the bridge)."""

    async def index(_: Request) -> Response:
        return FileResponse(STATIC / "index.html")

    async def state(_: Request) -> Response:
        return JSONResponse({"cell_id": bridge.cell_id, "state": bridge.state, "events": list(bridge.events)})

    async def stream(request: Request) -> Response:
        queue = bridge.open_page()

        async def messages() -> AsyncIterator[bytes]:
            try:
                yield _sse("hello", {"cell_id": bridge.cell_id})
                if bridge.state is not None:
                    yield _sse("state", bridge.state)
                for event in list(bridge.events):
                    yield _sse("event", event)
                while not await request.is_disconnected():
                    try:
                        kind, data = await asyncio.wait_for(queue.get(), KEEPALIVE_S)
                    except TimeoutError:
                        yield b": keepalive\n\n"
                        continue
                    yield _sse(kind, data)
            finally:
                bridge.close_page(queue)

        return StreamingResponse(
            messages(), media_type="text/event-stream", headers={"Cache-Control": "no-cache"}
        )

    async def command(request: Request) -> Response:
        verb = request.path_params["verb"]
        if verb not in VERBS:
            return JSONResponse(
                {"ok": False, "error": f"unknown command {verb!r}; the commands are {', '.join(VERBS)}"},
                status_code=404,
            )
        raw = await request.body()
        try:
            form = json.loads(raw) if raw else {}
            if not isinstance(form, dict):
                raise ValueError("not a JSON object")
        except ValueError as e:
            return JSONResponse({"ok": False, "error": f"malformed request: {e}"}, status_code=400)
        try:
            body = command_body(verb, form)
        except ConfigError as e:
            return JSONResponse({"ok": False, "error": str(e)}, status_code=400)
        reply = await run_in_threadpool(bridge.command, verb, body)
        if reply is None:
            return JSONResponse(
                {"ok": False, "error": f"no controller of cell {bridge.cell_id!r} answered"}, status_code=504
            )
        return JSONResponse(reply)

    async def camera(request: Request) -> Response:
        jpeg = bridge.frames.get(request.path_params["device"])
        if jpeg is None:
            return JSONResponse({"error": "no frame from that device yet"}, status_code=404)
        return Response(jpeg, media_type="image/jpeg", headers={"Cache-Control": "no-store"})

    async def cameras(_: Request) -> Response:
        return JSONResponse(sorted(bridge.frames))

    return Starlette(
        routes=[
            Route("/", index),
            Route("/api/state", state),
            Route("/api/stream", stream),
            Route("/api/cmd/{verb}", command, methods=["POST"]),
            Route("/api/cameras", cameras),
            Route("/api/camera/{device}.jpg", camera),
            Mount("/static", StaticFiles(directory=STATIC), name="static"),
        ]
    )


def parse_listen(text: str) -> tuple[str, int]:
    """``HOST:PORT`` (``127.0.0.1:8080``, ``[::1]:8080``) as host and port; ValueError naming it."""
    host, sep, port = text.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 <= int(port) < 65536:
        raise ValueError(f"--listen {text!r}: expected HOST:PORT, e.g. 127.0.0.1:8080")
    return host.strip("[]"), int(port)


def serve_panel(bridge: PanelBridge, host: str, port: int, say: Any = print) -> None:
    """Serve the panel until SIGINT/SIGTERM (uvicorn's own handling)."""
    import uvicorn

    config = uvicorn.Config(create_panel_app(bridge), host=host, port=port, log_level="warning")
    server = uvicorn.Server(config)
    say(f"scoopcell panel: cell {bridge.cell_id!r} at http://{host}:{port}/")
    server.run()
