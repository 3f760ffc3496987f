"""The HTTP/WebSocket surface of ``djir serve``: a FastAPI app on a :class:`~djir.core.GimbalCore`.

REST under ``/api/`` (OpenAPI at ``/api/openapi.json``), the WebSocket ``/api/ws``, and the
dashboard (static files of this package) at ``/``. Each REST client (peer host plus its
optional ``X-Djir-Client`` name) and each WebSocket is one core :class:`~djir.core.Surface`;
a WebSocket's surface is closed, releasing control if it held it, the moment the socket
goes away. Every request passes :class:`~djir.serve.security.Guard` first.

Errors: a value out of range or of the wrong type -> 422 ``{"error": "...", "field": "yaw",
"allowed": "-180..180 degrees"}``; malformed JSON -> 400; control held by another surface
(``lock_owner_s``) -> 409; the gimbal not answering -> 504; the adapter gone -> 503; the
gimbal refusing -> 502. Nothing reaches the bus unless the whole request is valid.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import logging
import re
import time
from dataclasses import dataclass, field
from importlib import resources
from typing import Annotated, Any, Literal

from fastapi import Body, FastAPI, Request, WebSocket, WebSocketDisconnect
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse, Response
from fastapi.staticfiles import StaticFiles
from pydantic import BaseModel, ConfigDict, Field

from .. import __version__
from ..core import ControlDeniedError, GimbalCore, Surface
from ..core.core import MAX_RATE_HZ, MAX_TIME_S, POSITION_RANGE
from ..errors import (
    ClientClosedError,
    CommandTimeoutError,
    DjirError,
    FieldRangeError,
    GimbalRejectedError,
    NotReadyError,
    TransportError,
)
from ..motion import MotionFileError, PlanLimitError

__all__ = ["create_app", "ServeOptions", "FIELD_RANGES", "WS_MAX_MESSAGE", "WS_MAX_RATE"]

log = logging.getLogger("djir.serve")

#: Largest WebSocket message accepted (bytes); larger ones close the socket (1009).
WS_MAX_MESSAGE = 4096
#: Messages per second one WebSocket may send; beyond, they are refused and counted.
WS_MAX_RATE = 200.0
WS_BURST = 100.0
MAX_HTTP_SURFACES = 256

#: Allowed ranges, by field name, as the API documents them (the core narrows angles further
#: to the gimbal's angle limits).
FIELD_RANGES: dict[str, str] = {
    "yaw": f"{POSITION_RANGE['yaw'][0]:g}..{POSITION_RANGE['yaw'][1]:g} degrees (relative: -360..360)",
    "roll": f"{POSITION_RANGE['roll'][0]:g}..{POSITION_RANGE['roll'][1]:g} degrees (relative: -60..60)",
    "pitch": f"{POSITION_RANGE['pitch'][0]:g}..{POSITION_RANGE['pitch'][1]:g} degrees (relative: -202..202)",
    "time": f"0..{MAX_TIME_S:g} seconds",
    "position": "integer 0..4095",
    "action": "shutter, record_start, record_stop",
    "relative": "true or false",
    "rate": f"0..{MAX_RATE_HZ:g} Hz",
    "name": "1..64 letters, digits, '_', '.', '-' (starting with a letter or digit)",
}

_CLIENT_RE = re.compile(r"[^A-Za-z0-9_.\-]")


def _client_label(raw: str | None, default: str) -> str:
    if not raw:
        return default
    return _CLIENT_RE.sub("", raw)[:40] or default


@dataclass
class ServeOptions:
    """What the app needs besides the core."""

    token: str | None = None
    loopback: bool = True
    max_body: int = 16 * 1024
    #: djir.motion's sequence runner hooks (None until the motion layer provides them).
    sequences: Any = None


@dataclass
class ServerStats:
    ws_connections: int = 0
    ws_open: int = 0
    ws_messages: int = 0
    ws_rate_limited: int = 0
    ws_bad_messages: int = 0
    http_errors: dict[str, int] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        return {k: (dict(v) if isinstance(v, dict) else v) for k, v in self.__dict__.items()}


# -- request models (they generate the OpenAPI document) -----------------------------------------

_STRICT = ConfigDict(strict=True, extra="forbid")


class MoveRequest(BaseModel):
    """Move to (or, with ``relative``, by) angles in degrees over ``time`` seconds; any subset of axes."""

    model_config = _STRICT
    yaw: Annotated[float | None, Field(ge=-360, le=360, allow_inf_nan=False, description="degrees")] = None
    pitch: Annotated[float | None, Field(ge=-202, le=202, allow_inf_nan=False, description="degrees")] = None
    roll: Annotated[float | None, Field(ge=-60, le=60, allow_inf_nan=False, description="degrees")] = None
    time: Annotated[float, Field(ge=0, le=MAX_TIME_S, allow_inf_nan=False, description="seconds")] = 1.0
    relative: bool = False


class CameraRequest(BaseModel):
    model_config = _STRICT
    action: Literal["shutter", "record_start", "record_stop"]


class FocusRequest(BaseModel):
    model_config = _STRICT
    position: Annotated[int, Field(ge=0, le=4095, description="focus motor position")]


class GotoRequest(BaseModel):
    model_config = _STRICT
    time: Annotated[float, Field(ge=0, le=MAX_TIME_S, allow_inf_nan=False, description="seconds")] = 2.0


class PresetSaveRequest(BaseModel):
    model_config = _STRICT
    name: Annotated[str, Field(min_length=1, max_length=64, description="letters, digits, '_', '.', '-'")]


class Ack(BaseModel):
    ok: bool = True
    owner: dict[str, str] | None = None


def _validation_body(errors: list[dict[str, Any]]) -> dict[str, Any]:
    """FastAPI's validation errors as ``{"error", "field", "allowed", "errors": [...]}``."""
    details = []
    for e in errors:
        loc = [str(x) for x in e.get("loc", ()) if x != "body"]
        name = loc[-1] if loc else "body"
        details.append({"field": name, "allowed": FIELD_RANGES.get(name, ""), "message": str(e.get("msg", ""))})
    first = details[0] if details else {"field": "body", "allowed": "", "message": "invalid"}
    given = errors[0].get("input", None) if errors else None
    value = "" if given is None or isinstance(given, (dict, list)) else f"={given!r}"
    text = f"{first['field']}{value}: {first['message']}"
    if first["allowed"]:
        text += f" (allowed: {first['allowed']})"
    return {"error": text, "field": first["field"], "allowed": first["allowed"], "errors": details}


def create_app(core: GimbalCore, options: ServeOptions | None = None) -> FastAPI:
    """The FastAPI application serving ``core`` (wrap it in :class:`Guard` to serve it)."""
    stats = ServerStats()
    http_surfaces: dict[str, Surface] = {}
    pending: set[asyncio.Future[None]] = set()
    static_dir = resources.files("djir.serve") / "static"

    app = FastAPI(
        title="djir serve",
        version=__version__,
        description="Drive a DJI RS gimbal over HTTP and WebSocket (djir; not affiliated with DJI). "
        "Angles in degrees, speeds in degrees/s, times in seconds.",
        openapi_url="/api/openapi.json",
        docs_url=None,
        redoc_url=None,
    )
    app.state.core = core
    app.state.stats = stats

    def count(key: str) -> None:
        stats.http_errors[key] = stats.http_errors.get(key, 0) + 1

    def surface_for(request: Request) -> Surface:
        host = request.client.host if request.client else "?"
        label = _client_label(request.headers.get("x-djir-client"), "http")
        key = f"{label} {host}"
        s = http_surfaces.get(key)
        if s is None or s.closed:
            if len(http_surfaces) >= MAX_HTTP_SURFACES:  # forget the oldest (it owns nothing lasting)
                old_key = next(iter(http_surfaces))
                old = http_surfaces.pop(old_key)
                closing = asyncio.ensure_future(old.close())
                pending.add(closing)
                closing.add_done_callback(pending.discard)
            s = core.attach(name=key, kind="http")
            http_surfaces[key] = s
        return s

    def ack() -> dict[str, Any]:
        owner = core.snapshot().owner
        return {"ok": True, "owner": None if owner is None else owner.as_dict()}

    # -- errors -------------------------------------------------------------------------------

    @app.exception_handler(RequestValidationError)
    async def on_validation(request: Request, exc: RequestValidationError) -> JSONResponse:
        errors = list(exc.errors())
        if any(e.get("type") == "json_invalid" for e in errors):
            count("400")
            return JSONResponse({"error": "malformed JSON body", "field": "body", "allowed": "a JSON object"}, 400)
        count("422")
        return JSONResponse(_validation_body(errors), 422)

    @app.exception_handler(FieldRangeError)
    async def on_range(request: Request, exc: FieldRangeError) -> JSONResponse:
        count("422")
        return JSONResponse({"error": str(exc), "field": exc.field, "allowed": exc.allowed}, 422)

    @app.exception_handler(MotionFileError)
    async def on_motion_file(request: Request, exc: MotionFileError) -> JSONResponse:
        count("422")
        where = {k: getattr(exc, k, None) for k in ("keyframe", "field", "line")}
        return JSONResponse({"error": str(exc), "allowed": "the sequence format of docs/motion.md", **where}, 422)

    @app.exception_handler(PlanLimitError)
    async def on_plan_limit(request: Request, exc: PlanLimitError) -> JSONResponse:
        count("422")
        body = {"error": str(exc), "field": exc.axis, "keyframe": exc.keyframe, "quantity": exc.quantity}
        return JSONResponse({**body, "value": exc.value, "limit": exc.limit, "allowed": f"<= {exc.limit:g}"}, 422)

    @app.exception_handler(ControlDeniedError)
    async def on_denied(request: Request, exc: ControlDeniedError) -> JSONResponse:
        count("409")
        return JSONResponse(
            {"error": str(exc), "owner": exc.owner.as_dict(), "retry_after": round(exc.retry_after, 3)},
            409,
            headers={"retry-after": str(max(1, round(exc.retry_after)))},
        )

    @app.exception_handler(DjirError)
    async def on_djir(request: Request, exc: DjirError) -> JSONResponse:
        status = 500
        if isinstance(exc, CommandTimeoutError):
            status = 504
        elif isinstance(exc, (TransportError, ClientClosedError)):
            status = 503
        elif isinstance(exc, GimbalRejectedError):
            status = 502
        elif isinstance(exc, NotReadyError):
            status = 409
        count(str(status))
        return JSONResponse({"error": str(exc), "type": type(exc).__name__}, status)

    # -- pages --------------------------------------------------------------------------------

    @app.get("/", include_in_schema=False)
    async def index() -> Response:
        return FileResponse(str(static_dir / "index.html"), media_type="text/html")

    app.mount("/static", StaticFiles(directory=str(static_dir)), name="static")

    # -- REST ---------------------------------------------------------------------------------

    @app.get("/api/state", summary="Attitude, joint angles, mode, limits, stiffness, camera, owner")
    async def get_state() -> dict[str, Any]:
        return core.snapshot().as_dict()

    @app.post("/api/move", response_model=Ack, summary="Move to (or by) angles; any subset of axes")
    async def move(request: Request, body: MoveRequest) -> dict[str, Any]:
        s = surface_for(request)
        if body.relative:
            await s.move_by(yaw=body.yaw, pitch=body.pitch, roll=body.roll, time=body.time)
        else:
            await s.move(yaw=body.yaw, pitch=body.pitch, roll=body.roll, time=body.time)
        return ack()

    @app.post("/api/recenter", response_model=Ack, summary="Recenter the gimbal")
    async def recenter(request: Request) -> dict[str, Any]:
        await surface_for(request).recenter()
        return ack()

    @app.post("/api/stop", response_model=Ack, summary="Zero speed and release control")
    async def stop(request: Request) -> dict[str, Any]:
        await surface_for(request).stop()
        return ack()

    @app.post("/api/camera", response_model=Ack, summary="Shutter, start or stop recording")
    async def camera(request: Request, body: CameraRequest) -> dict[str, Any]:
        await surface_for(request).camera(body.action)
        return ack()

    @app.post("/api/focus", response_model=Ack, summary="Drive the focus motor to 0..4095")
    async def focus(request: Request, body: FocusRequest) -> dict[str, Any]:
        await surface_for(request).focus(body.position)
        return ack()

    @app.get("/api/presets", summary="Saved presets: name -> pose (degrees)")
    async def presets() -> dict[str, dict[str, float | None]]:
        return {n: {"yaw": p.yaw, "roll": p.roll, "pitch": p.pitch} for n, p in core.presets().items()}

    @app.post("/api/presets", summary="Save the current attitude as a preset")
    async def preset_save(request: Request, body: PresetSaveRequest) -> dict[str, Any]:
        pose = await surface_for(request).preset_save(body.name)
        return {"ok": True, "name": body.name, "pose": {"yaw": pose.yaw, "roll": pose.roll, "pitch": pose.pitch}}

    @app.post("/api/presets/{name}/goto", response_model=Ack, summary="Move to a saved preset")
    async def preset_goto(request: Request, name: str, body: Annotated[GotoRequest | None, Body()] = None) -> Any:
        t = body.time if body is not None else 2.0
        await surface_for(request).preset_goto(name, time=t)
        return ack()

    @app.delete("/api/presets/{name}", summary="Delete a preset")
    async def preset_delete(request: Request, name: str) -> dict[str, Any]:
        found = await surface_for(request).preset_delete(name)
        if not found:
            count("404")
            return JSONResponse({"error": f"no preset named {name!r}", "field": "name"}, 404)  # type: ignore[return-value]
        return {"ok": True}

    @app.post("/api/sequences/run", summary="Run a keyframe sequence (the docs/motion.md format)")
    async def sequence_run(request: Request, body: Annotated[dict[str, Any], Body()]) -> dict[str, Any]:
        stretch = request.query_params.get("stretch") in ("1", "true")
        started = await surface_for(request).run_sequence(body, stretch=stretch)
        return {"ok": True, **started}

    @app.get("/api/sequences/status", summary="The running (or last) sequence")
    async def sequence_status() -> dict[str, Any]:
        return {"sequence": core.sequence_status()}

    @app.post("/api/sequences/stop", summary="Stop the running sequence (zero speed, release)")
    async def sequence_stop(request: Request) -> dict[str, Any]:
        was = await surface_for(request).stop_sequence()
        return {"ok": True, "was_running": was}

    @app.get("/api/stats", summary="Counters of the core and the server")
    async def get_stats(request: Request) -> dict[str, Any]:
        guard = getattr(request.app.state, "guard_stats", None)
        return {"core": core.stats, "server": stats.as_dict(), "guard": guard.as_dict() if guard else {}}

    @app.get("/api/info", summary="Server version and limits")
    async def info() -> dict[str, Any]:
        return {
            "version": __version__,
            "deadman_s": core.config.deadman_s,
            "max_telemetry_hz": MAX_RATE_HZ,
            "max_speed_dps": core.config.max_speed_dps,
            "ws_max_message": WS_MAX_MESSAGE,
            "ws_max_rate": WS_MAX_RATE,
        }

    # -- WebSocket ----------------------------------------------------------------------------

    @app.websocket("/api/ws")
    async def ws_endpoint(ws: WebSocket) -> None:
        await _serve_ws(ws, core, stats)

    return app


def _ws_error(text: str, field: str | None = None, allowed: str | None = None) -> str:
    return json.dumps({"type": "error", "error": text, "field": field, "allowed": allowed})


async def _serve_ws(ws: WebSocket, core: GimbalCore, stats: ServerStats) -> None:
    """One WebSocket = one surface. Reader: commands; writer: telemetry at the chosen rate."""
    q = ws.query_params
    rate_raw = q.get("rate", "10")
    try:
        rate = float(rate_raw)
        if not 0 <= rate <= MAX_RATE_HZ:
            raise ValueError
    except ValueError:
        await ws.accept()
        await ws.close(code=1008, reason=f"rate={rate_raw[:20]!r} out of range (allowed: 0..{MAX_RATE_HZ:g} Hz)")
        return
    await ws.accept()
    peer = f"{ws.client.host}:{ws.client.port}" if ws.client else "?"
    label = _client_label(q.get("client"), "ws")
    surface = core.attach(name=f"{label} {peer}", kind="ws")
    stats.ws_connections += 1
    stats.ws_open += 1
    send_lock = asyncio.Lock()
    rate_box = [rate]
    rate_changed = asyncio.Event()

    async def send_text(text: str) -> None:
        async with send_lock:
            await ws.send_text(text)

    async def writer() -> None:
        while True:
            r = rate_box[0]
            if r <= 0:
                await rate_changed.wait()
                rate_changed.clear()
                continue
            sub = core.subscribe(r)
            try:
                async for t in sub:
                    await send_text('{"type":"telemetry",' + t.json[1:])
                    if rate_changed.is_set():
                        rate_changed.clear()
                        break
            finally:
                sub.close()
            if not core.running:
                return

    async def reader() -> None:
        tokens = WS_BURST
        last = time.monotonic()
        limited_notice = 0.0
        while True:
            msg = await ws.receive()
            if msg["type"] == "websocket.disconnect":
                return
            text = msg.get("text")
            if text is None:
                data = msg.get("bytes") or b""
                try:
                    text = data.decode("utf-8")
                except UnicodeDecodeError:
                    stats.ws_bad_messages += 1
                    await send_text(_ws_error("messages must be UTF-8 JSON text"))
                    continue
            stats.ws_messages += 1
            now = time.monotonic()
            tokens = min(WS_BURST, tokens + (now - last) * WS_MAX_RATE)
            last = now
            if tokens < 1.0:
                stats.ws_rate_limited += 1
                if now - limited_notice > 1.0:
                    limited_notice = now
                    await send_text(_ws_error(f"too many messages: at most {WS_MAX_RATE:g}/s; extra ones are refused"))
                continue
            tokens -= 1.0
            await _ws_command(text, surface, send_text, rate_box, rate_changed, stats)

    hello = {
        "type": "hello",
        "surface": surface.name,
        "deadman_s": core.config.deadman_s,
        "rate": rate,
        "max_rate": MAX_RATE_HZ,
    }
    tasks: list[asyncio.Task[None]] = []
    try:
        await send_text(json.dumps(hello))
        tasks = [asyncio.create_task(reader()), asyncio.create_task(writer())]
        done, _ = await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
        for t in done:
            if not t.cancelled() and t.exception() is not None:
                exc = t.exception()
                if not isinstance(exc, (WebSocketDisconnect, RuntimeError, OSError)):
                    log.warning("djir serve: websocket %s ended with %r", peer, exc)
    except (WebSocketDisconnect, RuntimeError, OSError):
        pass
    finally:
        for t in tasks:
            t.cancel()
        for t in tasks:
            with contextlib.suppress(BaseException):
                await t
        stats.ws_open -= 1
        await asyncio.shield(surface.close())  # releases control at once if this socket held it
        with contextlib.suppress(Exception):
            await ws.close()


async def _ws_command(
    text: str,
    surface: Surface,
    send_text: Any,
    rate_box: list[float],
    rate_changed: asyncio.Event,
    stats: ServerStats,
) -> None:
    try:
        msg = json.loads(text)
    except ValueError:
        stats.ws_bad_messages += 1
        await send_text(_ws_error("malformed JSON", "body", "a JSON object"))
        return
    if not isinstance(msg, dict):
        stats.ws_bad_messages += 1
        await send_text(_ws_error("expected a JSON object", "body", "a JSON object with a 'type'"))
        return
    kind = msg.get("type")
    try:
        if kind == "speed":
            extra = set(msg) - {"type", "yaw", "pitch", "roll"}
            if extra:
                raise FieldRangeError(sorted(extra)[0], msg[sorted(extra)[0]], "only yaw, pitch, roll (degrees/s)")
            await surface.speed(yaw=msg.get("yaw", 0.0), pitch=msg.get("pitch", 0.0), roll=msg.get("roll", 0.0))
        elif kind == "stop":
            await surface.stop()
        elif kind == "recenter":
            await surface.recenter()
        elif kind == "telemetry":
            r = msg.get("rate")
            if isinstance(r, bool) or not isinstance(r, (int, float)) or not 0 <= r <= MAX_RATE_HZ:
                raise FieldRangeError("rate", r, f"0..{MAX_RATE_HZ:g} Hz (0 = off)")
            rate_box[0] = float(r)
            rate_changed.set()
        elif kind == "ping":
            await send_text(json.dumps({"type": "pong", "time": time.time(), "echo": msg.get("echo")}))
        else:
            raise FieldRangeError("type", kind, "speed, stop, recenter, telemetry, ping")
    except FieldRangeError as exc:
        stats.ws_bad_messages += 1
        await send_text(_ws_error(str(exc), exc.field, exc.allowed))
    except ControlDeniedError as exc:
        await send_text(json.dumps({"type": "error", "error": str(exc), "owner": exc.owner.as_dict()}))
    except DjirError as exc:
        await send_text(json.dumps({"type": "error", "error": str(exc), "kind": type(exc).__name__}))
