"""The gimbal core: arbitration, the speed deadman, limits, telemetry fan-out.

Contract (binding names; the implementer may add, not rename)::

    core = GimbalCore(gimbal, config=CoreConfig())   # a started djir.Gimbal (not owned)
    async with GimbalCore.open(interface=..., channel=..., sim=False, **bus_kwargs) as core: ...
    async with core: ...                             # starts the poller; exit releases control

    s = core.attach(name="http 127.0.0.1:50211", kind="http")      # one Surface per client
    await s.move(yaw=30, pitch=None, roll=None, time=2.0)          # any subset of axes
    await s.move_by(yaw=10, time=1.0)
    await s.speed(yaw=10.0, pitch=0.0, roll=0.0)   # deg/s, under the deadman
    await s.stop(); await s.recenter(); await s.camera("shutter"); await s.focus(2048)
    await s.preset_goto(name, time=2.0); await s.preset_save(name); s.presets()
    await s.close()                                # detach; releases control if it owns it

    core.snapshot() -> Telemetry; core.subscribe(rate_hz) -> TelemetrySubscription
    core.owner -> Surface | None; core.stats -> dict

Arbitration: *last writer wins, with a visible owner*. Any motion command (move, move_by,
speed, stop, recenter, preset_goto) makes its surface the owner (``Telemetry.owner``); a new
owner's first command supersedes the previous owner's speed input, which is zeroed at once.
With ``CoreConfig.lock_owner_s > 0`` other surfaces' motion is refused for that long after the
owner's last command (:class:`ControlDeniedError` naming the owner). Camera and focus are not
motion and are not arbitrated. Commands that wait for a reply are serialised through one lock;
speed input never waits behind them (it only changes the target of the core's one speed stream).

Safety (each path is tested in ``tests/core``):

* **Deadman.** ``speed()`` holds a speed for ``CoreConfig.deadman_s`` (0.25 s). Without a
  refresh in that time the core sends zero speed and releases control by itself (a loop
  timer, no task per message), whatever the surface is doing; ``stats["deadman_expiries"]``.
* ``Surface.close()`` of the owner zeroes and releases at once; surfaces must call it when
  their client goes away (disconnect, timeout, error).
* Leaving ``async with core`` on any path (return, exception, cancellation) zeroes and
  releases if a speed was held, stops the poller and closes what ``open()`` opened.
* If the process dies nothing can be sent; the gimbal's own fail-safe stops speed motion
  0.5 s after the last command.

Validation happens before anything is sent: angles against the v2.5 position ranges
narrowed by the gimbal's angle limits (when known), times 0..25.5 s, speeds within
``CoreConfig.max_speed_dps``, focus 0..4095; a violation raises
:class:`~djir.errors.FieldRangeError` naming the field and the allowed range.

Telemetry: the core polls attitude and joint angles (0E/02) at ``CoreConfig.poll_hz``, and
limits, stiffness, camera status and focus position every ``slow_poll_s``; pushes (0E/08),
when someone enabled them, update the same state. When the gimbal stops answering,
``Telemetry.connected`` becomes False with the error text, and commands raise the typed
client error (:class:`~djir.errors.CommandTimeoutError`, :class:`~djir.errors.TransportError`).
Each subscriber has a small buffer that drops its oldest snapshots when it falls behind
(counted in ``stats["telemetry_dropped"]``).

Additions to the lead's contract: ``CoreConfig.speed_rate_hz`` (refresh rate of the
speed stream to the gimbal), ``slow_poll_s``, ``enable_push``, ``max_speed_dps``,
``queue_size``; ``Surface.preset_delete``, ``Surface.run_sequence`` /
``stop_sequence`` (a :mod:`djir.motion` keyframe sequence run by the core: any other
motion command, from any surface, stops it; so does its surface closing, except HTTP);
``GimbalCore.sequence_status()`` and ``Telemetry.sequence``; ``Telemetry.control`` may be
``"sequence"``; ``GimbalCore.emulator`` (the in-process emulator of ``open(sim=True)``);
``Telemetry.json`` (the JSON text, made once per snapshot).

Changes: ``Pose`` is :class:`djir.motion.Pose` (re-exported as ``djir.core.Pose``; its axes
may be None, a preset goto moves only the axes it has). The preset store is anything with
:class:`djir.motion.PresetStore`'s methods (``save/get/list/delete``); a bare core keeps
presets in memory (:class:`~djir.core.presets.MemoryPresetStore`), ``djir serve`` in the
file ``djir preset`` uses. ``speed()`` on a core that has lost the gimbal raises the
poller's :class:`~djir.errors.CommandTimeoutError` (a held speed would otherwise look
accepted).
"""

from __future__ import annotations

import asyncio
import contextlib
import itertools
import logging
import math
import os
import time
import uuid
from collections import deque
from collections.abc import Awaitable, Callable
from dataclasses import dataclass
from types import TracebackType
from typing import Any, Literal

from ..client.gimbal import Gimbal
from ..client.results import AngleLimits, Sample
from ..client.streams import SpeedStream
from ..errors import (
    ClientClosedError,
    ClientError,
    CommandTimeoutError,
    DjirError,
    FieldRangeError,
    NotReadyError,
    TransportError,
)
from ..motion import MotionFileError, MotionLimits, PlanLimitError, PresetNotFoundError, Sequence, execute, plan
from ..protocol.commands import FOCUS_MAX
from ..protocol.spec import firmware_ranges
from .presets import MemoryPresetStore, Pose, PresetStoreLike, check_preset_name
from .telemetry import Owner, Telemetry

__all__ = [
    "GimbalCore",
    "CoreConfig",
    "Surface",
    "TelemetrySubscription",
    "ControlDeniedError",
    "CameraAction",
    "Owner",
    "POSITION_RANGE",
    "MAX_TIME_S",
    "MAX_RATE_HZ",
]

log = logging.getLogger("djir.core")

#: Position-control targets that v2.5 firmware accepts, degrees (it refuses beyond): the
#: declaration's protocol ranges narrowed by its v2.5 ranges.
POSITION_RANGE: dict[str, tuple[float, float]] = {
    axis: r for axis, r in firmware_ranges("PositionControl").items() if axis in ("yaw", "roll", "pitch")
}
#: Longest move (0E/00 time_for_action: uint8 in 0.1 s).
MAX_TIME_S = 25.5
#: ``CoreConfig`` ranges (the ``djir serve`` options take theirs from here).
LOCK_OWNER_MIN_S, LOCK_OWNER_MAX_S = 0.0, 3600.0
POLL_MIN_HZ, POLL_MAX_HZ = 1.0, 100.0
#: Fastest telemetry subscription.
MAX_RATE_HZ = 50.0
MIN_RATE_HZ = 0.1

CameraAction = Literal["shutter", "record_start", "record_stop"]
_CAMERA: dict[str, str] = {"shutter": "shutter", "record_start": "start_recording", "record_stop": "stop_recording"}


class ControlDeniedError(ClientError):
    """Another surface holds control (``CoreConfig.lock_owner_s``): ``owner`` names it and
    ``retry_after`` says how many seconds until its lock lapses. Also raised (with
    ``superseded`` True, ``retry_after`` 0) for a command that another surface's command
    overtook while it waited its turn: it was not sent."""

    def __init__(self, owner: Owner, retry_after: float, *, superseded: bool = False) -> None:
        self.owner = owner
        self.retry_after = retry_after
        self.superseded = superseded
        if superseded:
            text = f"not sent: {owner.kind} surface {owner.name!r} took control while this command waited its turn"
        else:
            text = (
                f"control is held by {owner.kind} surface {owner.name!r} for another {retry_after:.2f} s "
                "(lock_owner_s); try again later"
            )
        super().__init__(text)


def _number(field: str, value: object, lo: float, hi: float, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise FieldRangeError(field, value, f"{lo:g}..{hi:g} {unit}")
    if not lo <= value <= hi:
        raise FieldRangeError(field, value, f"{lo:g}..{hi:g} {unit}")
    return float(value)


@dataclass(frozen=True)
class CoreConfig:
    """Tuning of the core. ``deadman_s``: a speed input lapses this long after its last
    refresh (0.25 s). ``poll_hz``: attitude/joint polls per second (1..100).
    ``lock_owner_s``: refuse other surfaces' motion this long after the owner's last command
    (0 = off: last writer wins). ``speed_rate_hz``: how often the held speed is re-sent to the
    gimbal (8..200 Hz). ``slow_poll_s``: period of limits/stiffness/camera/focus reads.
    ``enable_push``: turn the 0E/08 push on while the core runs. ``max_speed_dps``: the
    fastest speed a surface may ask for. ``queue_size``: telemetry snapshots buffered per
    subscriber before the oldest is dropped."""

    deadman_s: float = 0.25
    poll_hz: float = 50.0
    lock_owner_s: float = 0.0
    speed_rate_hz: float = 50.0
    slow_poll_s: float = 1.0
    enable_push: bool = False
    max_speed_dps: float = 360.0
    queue_size: int = 4

    def __post_init__(self) -> None:
        _number("deadman_s", self.deadman_s, 0.02, 0.45, "seconds (below the gimbal's 0.5 s fail-safe)")
        _number("poll_hz", self.poll_hz, POLL_MIN_HZ, POLL_MAX_HZ, "Hz")
        _number("lock_owner_s", self.lock_owner_s, LOCK_OWNER_MIN_S, LOCK_OWNER_MAX_S, "seconds")
        _number("speed_rate_hz", self.speed_rate_hz, 8.0, 200.0, "Hz")
        _number("slow_poll_s", self.slow_poll_s, 0.1, 60.0, "seconds")
        _number("max_speed_dps", self.max_speed_dps, 0.1, 360.0, "degrees/s")
        if not isinstance(self.enable_push, bool):
            raise FieldRangeError("enable_push", self.enable_push, "true or false")
        q = self.queue_size
        if isinstance(q, bool) or not isinstance(q, int) or not 1 <= q <= 1024:
            raise FieldRangeError("queue_size", self.queue_size, "1..1024")


class TelemetrySubscription:
    """``async for t in sub``: snapshots at (at most) ``rate_hz``; the first one at once.

    A slow reader loses its oldest snapshots (``dropped``), never slows the core. Ends when
    closed or when the core stops. ``async with`` closes it."""

    def __init__(self, core: GimbalCore, rate_hz: float, maxsize: int) -> None:
        self.rate_hz = _number("rate_hz", rate_hz, MIN_RATE_HZ, MAX_RATE_HZ, "Hz")
        self.period = 1.0 / self.rate_hz
        self.dropped = 0
        self._core = core
        self._buf: deque[Telemetry] = deque()
        self._maxsize = maxsize
        self._waiter: asyncio.Future[None] | None = None
        self._closed = False
        self._next_due = 0.0

    def _offer(self, t: Telemetry, now: float, slack: float) -> None:
        if now + slack < self._next_due:
            return
        nxt = self._next_due + self.period
        self._next_due = nxt if nxt > now else now + self.period  # late (or first): no burst
        if len(self._buf) >= self._maxsize:
            self._buf.popleft()
            self.dropped += 1
            self._core._telemetry_dropped += 1
        self._buf.append(t)
        w = self._waiter
        if w is not None and not w.done():
            w.set_result(None)

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        self._core._subs.discard(self)
        w = self._waiter
        if w is not None and not w.done():
            w.set_result(None)

    @property
    def closed(self) -> bool:
        return self._closed

    def __aiter__(self) -> TelemetrySubscription:
        return self

    async def __anext__(self) -> Telemetry:
        while not self._buf:
            if self._closed:
                raise StopAsyncIteration
            self._waiter = asyncio.get_running_loop().create_future()
            try:
                await self._waiter
            finally:
                self._waiter = None
        return self._buf.popleft()

    async def __aenter__(self) -> TelemetrySubscription:
        return self

    async def __aexit__(self, *exc: object) -> None:
        self.close()


class Surface:
    """One client of the core (an HTTP client, a WebSocket, an OSC peer, a ROS node...).

    Made by :meth:`GimbalCore.attach`. Every method validates first (nothing is sent on a
    :class:`~djir.errors.FieldRangeError`) and goes through the core's arbitration."""

    def __init__(self, core: GimbalCore, name: str, kind: str, ident: int) -> None:
        self.core = core
        self.name = name
        self.kind = kind
        self.id = ident
        self.commands = 0
        self.rejected = 0
        self._closed = False

    def __repr__(self) -> str:
        return f"<Surface {self.kind} {self.name!r}{' closed' if self._closed else ''}>"

    @property
    def info(self) -> Owner:
        return Owner(self.name, self.kind)

    @property
    def closed(self) -> bool:
        return self._closed

    @property
    def is_owner(self) -> bool:
        return self.core._owner is self

    def _check(self) -> None:
        if self._closed:
            raise ClientClosedError(f"surface {self.name!r} is closed")
        self.core._check_running()

    async def move(
        self, yaw: float | None = None, pitch: float | None = None, roll: float | None = None, time: float = 1.0
    ) -> None:
        """Move to angles (degrees) over ``time`` seconds; axes left None stay."""
        self._check()
        args = self._guard(lambda: self.core._check_move(yaw, roll, pitch, time, relative=False))
        await self.core._motion(self, lambda g: g.move_to(args[0], args[1], args[2], duration=args[3]))

    async def move_by(
        self, yaw: float | None = None, pitch: float | None = None, roll: float | None = None, time: float = 1.0
    ) -> None:
        """Move by angles (degrees) over ``time`` seconds."""
        self._check()
        args = self._guard(lambda: self.core._check_move(yaw, roll, pitch, time, relative=True))
        await self.core._motion(self, lambda g: g.move_by(args[0], args[1], args[2], duration=args[3]))

    async def speed(self, yaw: float = 0.0, pitch: float = 0.0, roll: float = 0.0) -> None:
        """Hold speeds in degrees/s until the next call, ``stop()``, or the deadman."""
        self._check()
        mx = self.core.config.max_speed_dps
        y, p, r = self._guard(
            lambda: (
                _number("yaw", yaw, -mx, mx, "degrees/s"),
                _number("pitch", pitch, -mx, mx, "degrees/s"),
                _number("roll", roll, -mx, mx, "degrees/s"),
            )
        )
        await self.core._speed(self, y, p, r)

    async def stop(self) -> None:
        """Zero speed and release control now (also ends a held speed)."""
        self._check()
        await self.core._stop(self)

    async def recenter(self) -> None:
        self._check()
        await self.core._motion(self, lambda g: g.recenter())

    async def camera(self, action: CameraAction | str) -> None:
        """``shutter``, ``record_start`` or ``record_stop`` (not arbitrated)."""
        self._check()
        cmd = self._guard(lambda: _camera_command(action))
        await self.core._plain(self, lambda g: g.camera(cmd))
        if action != "shutter":
            self.core._recording = action == "record_start"
            self.core._recording_time = time.time()
            self.core._dirty = True

    async def focus(self, position: int) -> None:
        """Drive the focus motor to 0..4095 (not arbitrated; no reply from the gimbal)."""
        self._check()
        pos = self._guard(lambda: _focus_position(position))

        async def send(g: Gimbal) -> None:
            g.set_focus_position(pos)

        await self.core._plain(self, send)
        self.core._focus = pos
        self.core._focus_time = time.time()
        self.core._dirty = True

    def presets(self) -> dict[str, Pose]:
        return self.core.presets()

    async def preset_save(self, name: str) -> Pose:
        """Store the current attitude under ``name`` (NotReadyError before the first poll)."""
        self._check()
        self._guard(lambda: check_preset_name(name))
        att = self.core.snapshot().attitude
        if att is None:
            raise NotReadyError("preset_save: no attitude known yet")
        pose = Pose(yaw=att.yaw, pitch=att.pitch, roll=att.roll)
        self._guard(lambda: self.core._presets.save(name, pose))
        self._count_plain()
        return pose

    async def preset_delete(self, name: str) -> bool:
        """Delete preset ``name``; False if there was none."""
        self._check()
        self._guard(lambda: check_preset_name(name))
        self._count_plain()
        try:
            self.core._presets.delete(name)
        except PresetNotFoundError:
            return False
        return True

    async def preset_goto(self, name: str, time: float = 2.0) -> Pose:
        """Move to preset ``name`` (its axes that are set) over ``time`` seconds."""
        self._check()
        pose: Pose = self._guard(lambda: self.core._preset(name))
        w = pose.wrapped()
        await self.move(yaw=w.yaw, pitch=w.pitch, roll=w.roll, time=time)
        return pose

    async def run_sequence(self, sequence: Sequence | dict[str, Any], *, stretch: bool = False) -> dict[str, Any]:
        """Start a keyframe sequence (:class:`djir.motion.Sequence` or its dict form); returns
        ``{"duration": s, "keyframes": n}`` at once. Checked and planned against the gimbal's
        limits before anything moves (:class:`~djir.motion.MotionFileError`,
        :class:`~djir.motion.PlanLimitError`). Any later motion command from any surface,
        ``stop_sequence()``, or the core's exit stops it (the executor zeroes and releases)."""
        self._check()
        seq = self._guard(lambda: sequence if isinstance(sequence, Sequence) else Sequence.from_dict(sequence))
        return await self.core._start_sequence(self, seq, stretch)

    async def stop_sequence(self) -> bool:
        """Stop a running sequence (True if one was running)."""
        self._check()
        self.core._claim(self)
        return await self.core._cancel_run("stopped")

    def _count_plain(self) -> None:
        self.core._count(self)

    async def close(self) -> None:
        """Detach. If this surface owns control: zero speed and release at once."""
        if self._closed:
            return
        self._closed = True
        await self.core._detach(self)

    def _guard(self, fn: Callable[[], Any]) -> Any:
        try:
            return fn()
        except (FieldRangeError, MotionFileError, PlanLimitError):
            self.rejected += 1
            self.core._rejected += 1
            raise


def _camera_command(action: object) -> str:
    cmd = _CAMERA.get(action) if isinstance(action, str) else None
    if cmd is None:
        raise FieldRangeError("action", action, ", ".join(_CAMERA))
    return cmd


def _focus_position(position: object) -> int:
    if isinstance(position, bool) or not isinstance(position, int) or not 0 <= position <= FOCUS_MAX:
        raise FieldRangeError("position", position, f"integer 0..{FOCUS_MAX}")
    return position


def _wall(sample: Sample[Any] | None, now_mono: float, now_wall: float) -> float | None:
    return None if sample is None else now_wall - (now_mono - sample.timestamp)


class GimbalCore:
    """Owns a started :class:`~djir.Gimbal` on behalf of any number of surfaces.

    ``GimbalCore(gimbal)`` does not close the gimbal; :meth:`open` makes one it owns."""

    def __init__(
        self, gimbal: Gimbal, config: CoreConfig | None = None, *, presets: PresetStoreLike | None = None
    ) -> None:
        self.gimbal = gimbal
        self.config = config or CoreConfig()
        self._presets: PresetStoreLike = presets if presets is not None else MemoryPresetStore()
        #: The in-process emulator when :meth:`open` was given ``sim=True``.
        self.emulator: Any = None
        self._ids = itertools.count(1)
        self._surfaces: dict[int, Surface] = {}
        self._owner: Surface | None = None
        self._owner_last = 0.0
        self._stream: SpeedStream | None = None
        self._releasing: asyncio.Future[None] | None = None
        self._speed_deadline = 0.0
        self._deadman: asyncio.TimerHandle | None = None
        self._control = "idle"
        self._lock = asyncio.Lock()
        self._subs: set[TelemetrySubscription] = set()
        self._tasks: list[asyncio.Task[None]] = []
        self._cleanup: list[Callable[[], Awaitable[None]]] = []
        self._running = False
        self._stopped = False
        self._loop: asyncio.AbstractEventLoop | None = None
        self._seq = 0
        self._snap: Telemetry | None = None
        self._dirty = True
        self._connected = True
        self._error: DjirError | None = None
        self._recording: bool | None = None
        self._recording_time: float | None = None
        self._focus: int | None = None
        self._focus_time: float | None = None
        # counters
        self._commands: dict[str, int] = {}
        self._deadman_expiries = 0
        self._denials = 0
        self._owner_changes = 0
        self._telemetry_dropped = 0
        self._rejected = 0
        self._polls = 0
        self._poll_errors = 0
        self._speed_messages = 0
        self._releases = 0
        self._release_errors = 0
        self._run: asyncio.Task[None] | None = None
        self._run_info: dict[str, Any] | None = None
        self._superseded = 0

    # -- life cycle ---------------------------------------------------------------------------

    @classmethod
    def open(
        cls,
        interface: str | None = None,
        channel: object = None,
        *,
        sim: bool = False,
        bitrate: int | None = 1_000_000,
        config: CoreConfig | None = None,
        presets: PresetStoreLike | None = None,
        timeout: float | None = None,
        **bus_kwargs: Any,
    ) -> _Opening:
        """``async with GimbalCore.open(interface="slcan", channel="/dev/ttyACM0") as core``:
        open the bus, start a :class:`~djir.Gimbal`, run the core, and close all of it on exit.
        ``sim=True`` runs the built-in emulator in this process instead (``core.emulator``)."""
        return _Opening(cls, interface, channel, sim, bitrate, config, presets, timeout, bus_kwargs)

    async def start(self) -> GimbalCore:
        if self._running or self._stopped:
            raise RuntimeError("GimbalCore can be started once")
        self._loop = asyncio.get_running_loop()
        self._running = True
        if self.config.enable_push:
            with contextlib.suppress(DjirError):
                await self.gimbal.set_push(True)
        self._tasks.append(asyncio.create_task(self._poll_loop(), name="djir-core-poll"))
        return self

    async def close(self) -> None:
        """Release control if held, stop the poller, end subscriptions, close what was
        opened. Idempotent; safe to call while cancelled (the release is shielded)."""
        if self._stopped:
            return
        self._stopped = True
        try:
            try:
                await asyncio.shield(self._cancel_run("core exit"))
                await asyncio.shield(self._release("core exit"))
            finally:
                self._running = False
                if self._deadman is not None:
                    self._deadman.cancel()
                    self._deadman = None
                for t in self._tasks:
                    t.cancel()
                for t in self._tasks:
                    with contextlib.suppress(asyncio.CancelledError, Exception):
                        await t
                for s in list(self._surfaces.values()):
                    s._closed = True
                self._surfaces.clear()
                self._owner = None
                for sub in list(self._subs):
                    sub.close()
                if self.config.enable_push and not self.gimbal.closed:
                    with contextlib.suppress(DjirError, RuntimeError):
                        await asyncio.wait_for(self.gimbal.set_push(False), 1.0)
        finally:
            for fn in reversed(self._cleanup):
                try:
                    await fn()
                except Exception:  # pragma: no cover - closing must go on
                    log.exception("djir core: cleanup failed")

    async def __aenter__(self) -> GimbalCore:
        if not self._running:
            await self.start()
        return self

    async def __aexit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        await self.close()

    @property
    def running(self) -> bool:
        return self._running and not self._stopped

    def _check_running(self) -> None:
        if self._stopped:
            raise ClientClosedError("the gimbal core is closed")
        if not self._running:
            raise ClientClosedError("the gimbal core is not started: use 'async with core'")

    # -- surfaces -----------------------------------------------------------------------------

    def attach(self, name: str, kind: str) -> Surface:
        """A new surface (one per client or connection). ``name`` is shown as the owner."""
        self._check_running()
        if not isinstance(name, str) or not 1 <= len(name) <= 200:
            raise FieldRangeError("name", name, "a string of 1..200 characters")
        if not isinstance(kind, str) or not 1 <= len(kind) <= 32:
            raise FieldRangeError("kind", kind, "a string of 1..32 characters")
        s = Surface(self, name, kind, next(self._ids))
        self._surfaces[s.id] = s
        return s

    @property
    def surfaces(self) -> list[Surface]:
        return list(self._surfaces.values())

    @property
    def owner(self) -> Surface | None:
        return self._owner

    async def _detach(self, s: Surface) -> None:
        self._surfaces.pop(s.id, None)
        if self._owner is s:
            self._owner = None
            self._dirty = True
            await asyncio.shield(self._release(f"{s.kind} {s.name!r} closed"))
            # a sequence started by a surface that went away keeps running only for HTTP
            # (fire-and-forget REST); a WebSocket or bridge client leaving stops it
            if s.kind != "http":
                await asyncio.shield(self._cancel_run(f"{s.kind} {s.name!r} closed"))

    def _claim(self, s: Surface) -> None:
        """Arbitration: ``s`` becomes the owner, or ControlDeniedError."""
        now = time.monotonic()
        owner = self._owner
        if owner is not None and owner is not s:
            lock = self.config.lock_owner_s
            if lock > 0 and now - self._owner_last < lock:
                self._denials += 1
                raise ControlDeniedError(owner.info, lock - (now - self._owner_last))
            self._owner_changes += 1
            if self._stream is not None:  # the previous owner's speed input is superseded
                with contextlib.suppress(DjirError):
                    self._stream.set(0.0, 0.0, 0.0)
        self._owner = s
        self._owner_last = now
        self._dirty = True
        s.commands += 1
        key = f"{s.kind} {s.name}"
        self._commands[key] = self._commands.get(key, 0) + 1

    def _count(self, s: Surface) -> None:
        s.commands += 1
        key = f"{s.kind} {s.name}"
        self._commands[key] = self._commands.get(key, 0) + 1

    # -- commands -----------------------------------------------------------------------------

    def _limits(self) -> AngleLimits | None:
        sample = self.gimbal.state.limits
        return None if sample is None else sample.value

    def _bounds(self, axis: str) -> tuple[float, float]:
        lo, hi = POSITION_RANGE[axis]
        lim = self._limits()
        if lim is not None:
            mn, mx = getattr(lim, f"{axis}_min"), getattr(lim, f"{axis}_max")
            if not (axis == "yaw" and mn >= 179 and mx >= 179):  # 179/179: no pan limit
                lo, hi = max(lo, -float(mn)), min(hi, float(mx))
        return lo, hi

    def _check_move(
        self, yaw: object, roll: object, pitch: object, t: object, *, relative: bool
    ) -> tuple[float | None, float | None, float | None, float]:
        if yaw is None and roll is None and pitch is None:
            raise FieldRangeError("axes", None, "at least one of yaw, pitch, roll")
        duration = _number("time", t, 0.0, MAX_TIME_S, "seconds")
        out: dict[str, float | None] = {}
        att = self.gimbal.state.attitude
        for axis, v in (("yaw", yaw), ("roll", roll), ("pitch", pitch)):
            if v is None:
                out[axis] = None
                continue
            lo, hi = self._bounds(axis)
            if relative:
                span = hi - lo if math.isfinite(hi - lo) else 360.0
                d = _number(axis, v, -span, span, "degrees (relative)")
                if att is not None and axis != "yaw":
                    cur = getattr(att.value, axis)
                    if not lo <= cur + d <= hi:
                        raise FieldRangeError(
                            axis, v, f"{lo - cur:g}..{hi - cur:g} degrees from the current {cur:g} ({lo:g}..{hi:g})"
                        )
                out[axis] = d
            else:
                out[axis] = _number(axis, v, lo, hi, "degrees")
        return out["yaw"], out["roll"], out["pitch"], round(duration, 1)

    def _error_if_disconnected(self) -> None:
        g = self.gimbal
        failed = g._failed
        if failed is not None:
            raise TransportError(failed.interface, failed.channel, failed.detail)
        if g.closed:
            raise ClientClosedError("the gimbal session is closed")

    async def _motion(self, s: Surface, fn: Callable[[Gimbal], Awaitable[None]]) -> None:
        self._claim(s)
        self._error_if_disconnected()
        await self._cancel_run(f"superseded by {s.kind} {s.name!r}")
        async with self._lock:
            await self._release("superseded by a move")
            if self._owner is not s:  # someone else claimed control while we waited: not sent
                self._superseded += 1
                owner = self._owner.info if self._owner is not None else s.info
                raise ControlDeniedError(owner, 0.0, superseded=True)
            self._control = "position"
            self._dirty = True
            await fn(self.gimbal)

    async def _plain(self, s: Surface, fn: Callable[[Gimbal], Awaitable[None]]) -> None:
        self._error_if_disconnected()
        self._count(s)
        async with self._lock:
            await fn(self.gimbal)

    async def _speed(self, s: Surface, yaw: float, pitch: float, roll: float) -> None:
        self._claim(s)
        self._error_if_disconnected()
        if not self._connected and isinstance(self._error, CommandTimeoutError):
            e = self._error
            raise CommandTimeoutError(e.command, e.timeout, e.attempts)
        self._speed_messages += 1
        if self._run is not None and not self._run.done():
            await self._cancel_run(f"superseded by {s.kind} {s.name!r}")
        while self._releasing is not None:  # a release in flight goes first
            await asyncio.shield(self._releasing)
        if self._owner is not s:  # overtaken while waiting: this speed is not applied (counted)
            self._superseded += 1
            return
        stream = self._stream
        if stream is None:
            stream = self.gimbal.speed_stream(rate_hz=self.config.speed_rate_hz)
            stream.set(yaw=yaw, roll=roll, pitch=pitch)
            self._stream = stream
            try:
                await stream.start()
            except BaseException:
                self._stream = None
                raise
        else:
            # A changed target goes on the wire at once (not at the next refresh): an
            # operator's input reaches the gimbal within a frame time.
            stream.set(yaw=yaw, roll=roll, pitch=pitch, now=True)
        self._control = "speed"
        self._dirty = True
        loop = asyncio.get_running_loop()
        self._speed_deadline = loop.time() + self.config.deadman_s
        if self._deadman is None:
            self._deadman = loop.call_at(self._speed_deadline, self._on_deadman)

    def _on_deadman(self) -> None:
        self._deadman = None
        loop = self._loop
        assert loop is not None
        if self._stream is None:
            return
        if loop.time() < self._speed_deadline:
            self._deadman = loop.call_at(self._speed_deadline, self._on_deadman)
            return
        self._deadman_expiries += 1
        log.info("djir core: speed input expired (deadman %.0f ms): zero and release", self.config.deadman_s * 1e3)
        task = asyncio.ensure_future(self._release("deadman"))
        task.add_done_callback(_retrieve)

    async def _stop(self, s: Surface) -> None:
        self._claim(s)
        self._error_if_disconnected()
        await self._cancel_run(f"stopped by {s.kind} {s.name!r}")
        if self._stream is not None or self._releasing is not None:
            await self._release("stop")
        else:
            async with self._lock:
                await self.gimbal.release_speed_control()
        self._control = "idle"
        self._dirty = True

    async def _release(self, why: str) -> None:
        """Zero speed and release control if a speed is held; waits for a release in flight."""
        while self._releasing is not None:
            await asyncio.shield(self._releasing)
        stream = self._stream
        if stream is None:
            return
        self._stream = None
        if self._deadman is not None:
            self._deadman.cancel()
            self._deadman = None
        if self._control == "speed":
            self._control = "idle"
        self._dirty = True
        fut: asyncio.Future[None] = asyncio.get_running_loop().create_future()
        self._releasing = fut
        try:
            await stream.stop()  # zero speed, then release; shielded inside the client
            self._releases += 1
            log.debug("djir core: speed released (%s)", why)
        except DjirError as exc:
            self._release_errors += 1
            log.warning("djir core: releasing speed control (%s) failed: %s", why, exc)
        finally:
            self._releasing = None
            fut.set_result(None)

    # -- presets ------------------------------------------------------------------------------

    def presets(self) -> dict[str, Pose]:
        """Every preset, by name."""
        return self._presets.list()

    def _preset(self, name: object) -> Pose:
        n = check_preset_name(name)
        try:
            return self._presets.get(n)
        except PresetNotFoundError:
            known = ", ".join(self._presets.list()) or "none saved yet"
            raise FieldRangeError("name", name, f"a saved preset ({known})") from None

    # -- sequences ----------------------------------------------------------------------------

    async def _start_sequence(self, s: Surface, seq: Sequence, stretch: bool) -> dict[str, Any]:
        self._error_if_disconnected()
        limits = await MotionLimits.from_gimbal(self.gimbal)
        p = s._guard(lambda: plan(seq, limits=limits, stretch=stretch))
        self._claim(s)
        async with self._lock:
            await self._release("superseded by a sequence")
            await self._cancel_run("superseded by another sequence")
            if self._owner is not s:
                self._superseded += 1
                raise ControlDeniedError(self._owner.info if self._owner else s.info, 0.0, superseded=True)
            loop = asyncio.get_running_loop()
            info: dict[str, Any] = {
                "state": "running",
                "by": s.name,
                "duration": round(p.duration, 3),
                "keyframes": len(seq.keyframes),
                "started": time.time(),
                "t": 0.0,
                "error": None,
                "result": None,
            }
            self._run_info = info

            def progress(ev: Any) -> None:
                info["t"] = round(float(ev.t), 3)
                self._dirty = True

            async def body() -> None:
                try:
                    result = await execute(self.gimbal, p, on_progress=progress)
                    info["state"] = "done"
                    info["result"] = result.to_dict() if hasattr(result, "to_dict") else None
                except asyncio.CancelledError:
                    if info["state"] == "running":
                        info["state"] = "stopped"
                    raise
                except DjirError as exc:
                    info["state"] = "failed"
                    info["error"] = str(exc)
                finally:
                    info["ended"] = time.time()
                    if self._control == "sequence":
                        self._control = "idle"
                    self._dirty = True

            self._control = "sequence"
            self._dirty = True
            task = loop.create_task(body(), name="djir-core-sequence")
            task.add_done_callback(_retrieve)
            self._run = task
        return {"duration": info["duration"], "keyframes": info["keyframes"]}

    async def _cancel_run(self, why: str) -> bool:
        """Stop a running sequence (its executor zeroes and releases); True if one ran."""
        task = self._run
        if task is None or task.done():
            return False
        if self._run_info is not None:
            self._run_info["state"] = "stopped"
            self._run_info["error"] = why
        task.cancel()
        with contextlib.suppress(BaseException):
            await asyncio.shield(task)
        return True

    def sequence_status(self) -> dict[str, Any] | None:
        """The running (or last) sequence: state running/done/stopped/failed, t, duration..."""
        return None if self._run_info is None else dict(self._run_info)

    # -- telemetry ----------------------------------------------------------------------------

    def snapshot(self) -> Telemetry:
        """The latest state; never blocks."""
        if self._dirty or self._snap is None:
            self._snap = self._make_snapshot()
        return self._snap

    def _make_snapshot(self) -> Telemetry:
        self._dirty = False
        self._seq += 1
        st = self.gimbal.state
        mono, wall = time.monotonic(), time.time()
        stream = self._stream
        owner = self._owner
        return Telemetry(
            seq=self._seq,
            time=wall,
            connected=self._connected,
            error=None if self._error is None else str(self._error),
            attitude=None if st.attitude is None else st.attitude.value,
            attitude_time=_wall(st.attitude, mono, wall),
            joint=None if st.joint_angles is None else st.joint_angles.value,
            joint_time=_wall(st.joint_angles, mono, wall),
            limits=None if st.limits is None else st.limits.value,
            limits_time=_wall(st.limits, mono, wall),
            stiffness=None if st.stiffness is None else st.stiffness.value,
            stiffness_time=_wall(st.stiffness, mono, wall),
            recording=self._recording,
            camera_time=self._recording_time,
            focus=self._focus,
            focus_time=self._focus_time,
            control=self._control,
            speed=None if stream is None else _ypr(stream.target),
            owner=None if owner is None else owner.info,
            sequence=self.sequence_status(),
            monotonic=mono,
        )

    def subscribe(self, rate_hz: float = 10.0) -> TelemetrySubscription:
        """Telemetry at ``rate_hz`` (0.1..50 Hz): the current snapshot at once, then one per
        period (the poller's newest). Bounded: the oldest are dropped for a slow reader."""
        self._check_running()
        sub = TelemetrySubscription(self, rate_hz, self.config.queue_size)
        self._subs.add(sub)
        now = time.monotonic()
        sub._offer(self.snapshot(), now, 0.0)
        return sub

    def _publish(self) -> None:
        self._dirty = True
        t = self.snapshot()
        if not self._subs:
            return
        now = time.monotonic()
        slack = 0.5 / self.config.poll_hz
        for sub in tuple(self._subs):
            sub._offer(t, now, slack)

    async def _poll_loop(self) -> None:
        g = self.gimbal
        loop = asyncio.get_running_loop()
        period = 1.0 / self.config.poll_hz
        next_slow = 0.0
        deadline = loop.time()
        while True:
            now = loop.time()
            try:
                await g.get_attitude()
                await g.get_joint_angles()
                self._polls += 1
                if not self._connected or self._error is not None:
                    log.info("djir core: the gimbal answers again")
                self._connected = True
                self._error = None
                if now >= next_slow:
                    next_slow = now + self.config.slow_poll_s
                    await self._slow_poll()
            except asyncio.CancelledError:
                raise
            except (TransportError, ClientClosedError) as exc:
                self._poll_errors += 1
                self._set_disconnected(exc)
                self._publish()
                await asyncio.sleep(1.0)
                deadline = loop.time()
                continue
            except DjirError as exc:
                self._poll_errors += 1
                if isinstance(exc, (CommandTimeoutError, NotReadyError)):
                    self._set_disconnected(exc)
                else:
                    self._error = exc
            self._publish()
            deadline += period
            now = loop.time()
            if deadline < now - period:  # fell behind: do not burst
                deadline = now
            await asyncio.sleep(max(0.0, deadline - now))

    def _set_disconnected(self, exc: DjirError) -> None:
        if self._connected:
            log.warning("djir core: the gimbal stopped answering: %s", exc)
        self._connected = False
        self._error = exc

    async def _slow_poll(self) -> None:
        g = self.gimbal
        for read in (g.get_limits, g.get_stiffness):
            with contextlib.suppress(DjirError):
                await read()
        with contextlib.suppress(DjirError):
            cam = await g.get_camera_status()
            self._recording = cam.recording
            self._recording_time = time.time()
        with contextlib.suppress(DjirError):
            f = await g.get_focus_position()
            self._focus = f.position
            self._focus_time = time.time()

    # -- counters -----------------------------------------------------------------------------

    @property
    def stats(self) -> dict[str, Any]:
        """Counters (they only grow, except ``surfaces``/``subscribers``)."""
        return {
            "commands": dict(self._commands),
            "speed_messages": self._speed_messages,
            "deadman_expiries": self._deadman_expiries,
            "denials": self._denials,
            "superseded": self._superseded,
            "owner_changes": self._owner_changes,
            "rejected_input": self._rejected,
            "releases": self._releases,
            "release_errors": self._release_errors,
            "telemetry_dropped": self._telemetry_dropped,
            "polls": self._polls,
            "poll_errors": self._poll_errors,
            "surfaces": len(self._surfaces),
            "subscribers": len(self._subs),
        }


def _ypr(t: tuple[float, float, float]) -> tuple[float, float, float]:
    # SpeedStream.target is (yaw, roll, pitch); Telemetry.speed is (yaw, roll, pitch) too.
    return (t[0], t[1], t[2])


def _as_pose(p: object) -> Pose:
    if isinstance(p, Pose):
        return p
    # djir.motion's Pose (or anything with yaw/roll/pitch attributes)
    return Pose(float(getattr(p, "yaw", 0.0)), float(getattr(p, "roll", 0.0)), float(getattr(p, "pitch", 0.0)))


def _retrieve(task: asyncio.Future[None]) -> None:
    if not task.cancelled():
        task.exception()


class _Opening:
    """What :meth:`GimbalCore.open` returns: ``async with`` it (or ``await`` it, then close)."""

    def __init__(
        self,
        cls: type[GimbalCore],
        interface: str | None,
        channel: object,
        sim: bool,
        bitrate: int | None,
        config: CoreConfig | None,
        presets: PresetStoreLike | None,
        timeout: float | None,
        bus_kwargs: dict[str, Any],
    ) -> None:
        self._args = (cls, interface, channel, sim, bitrate, config, presets, timeout, bus_kwargs)
        self._core: GimbalCore | None = None

    async def _make(self) -> GimbalCore:
        cls, interface, channel, sim, bitrate, config, presets, timeout, bus_kwargs = self._args
        cleanup: list[Callable[[], Awaitable[None]]] = []
        try:
            emu: Any = None
            if sim:
                import can

                from ..emulator import Emulator

                interface, channel, bitrate = "virtual", f"djir-core-sim-{os.getpid()}-{uuid.uuid4().hex[:8]}", None
                emu_bus = can.Bus(interface="virtual", channel=channel)
                emu = Emulator(emu_bus)
                emu.start()

                async def stop_emu() -> None:
                    emu.stop()
                    emu_bus.shutdown()

                cleanup.append(stop_emu)
            if interface is None:
                raise FieldRangeError("interface", None, "a python-can interface name (or sim=True)")
            kwargs: dict[str, Any] = dict(bus_kwargs)
            if timeout is not None:
                kwargs["timeout"] = timeout
            g = await Gimbal.connect(interface, channel, bitrate, **kwargs)
            cleanup.append(g.close)
            core = cls(g, config, presets=presets)
            core.emulator = emu
            core._cleanup = cleanup
            await core.start()
            return core
        except BaseException:
            for fn in reversed(cleanup):
                with contextlib.suppress(Exception):
                    await fn()
            raise

    def __await__(self) -> Any:
        return self._make().__await__()

    async def __aenter__(self) -> GimbalCore:
        self._core = await self._make()
        return self._core

    async def __aexit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if self._core is not None:
            await self._core.close()
