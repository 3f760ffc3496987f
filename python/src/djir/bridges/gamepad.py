"""Gamepad surface: a Linux evdev game controller drives the gimbal.

``djir gamepad [DEVICE]`` or ``djir serve --gamepad [DEVICE]``. Events are mapped by
:mod:`djir.bridges.gamepad_mapping` (sticks -> speed with deadzone and expo, buttons ->
actions; a JSON mapping file changes any of it). One :class:`~djir.core.Surface` of kind
``gamepad``.

Safety:

* A deflected stick sends no events while it is held still, so the bridge refreshes the
  speed at ``refresh_hz`` (20 Hz) under the core's 0.25 s deadman; the refresh stops when the
  sticks return inside the deadzone (-> zero speed and release at once), when another surface
  takes control (the pad does not fight it; moving a stick again takes control back), or when
  the pad goes away.
* Unplugged (a read error: ENODEV, EIO, any OSError) -> the surface is closed at once, which
  zeroes the speed and releases control; with ``reconnect`` the bridge then waits for the
  device to come back and carries on.
* :meth:`GamepadBridge.close` (Ctrl-C, SIGTERM, ``djir serve`` exit) closes the surface too.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import time
from collections.abc import AsyncIterator
from typing import Any, Protocol

from ..core import GimbalCore, Surface
from ..errors import DjirError, FieldRangeError
from ._base import OnceLog, cancel_and_wait, spawn
from .gamepad_mapping import (
    CODES,
    EV_ABS,
    EV_KEY,
    Action,
    AxisRange,
    EventLike,
    GamepadMapper,
    GamepadMapping,
    Speed,
)

__all__ = ["GamepadBridge", "GamepadError", "DeviceLike", "find_gamepad", "open_device"]

log = logging.getLogger("djir.bridges.gamepad")


class GamepadError(DjirError):
    """No usable gamepad (none found, cannot open, evdev missing)."""


class DeviceLike(Protocol):
    """What the bridge needs of an ``evdev.InputDevice``."""

    @property
    def path(self) -> str: ...
    @property
    def name(self) -> str: ...
    def async_read_loop(self) -> Any: ...
    def close(self) -> None: ...


def _evdev() -> Any:
    try:
        import evdev
    except ImportError:
        raise GamepadError("the gamepad bridge needs evdev: pip install 'djir[bridges]'") from None
    return evdev


def find_gamepad() -> str:
    """Path of the first input device with sticks and gamepad buttons (GamepadError if none)."""
    evdev = _evdev()
    paths = evdev.list_devices()
    for path in paths:
        try:
            dev = evdev.InputDevice(path)
        except OSError:
            continue
        try:
            caps = dev.capabilities()
        finally:
            dev.close()
        abs_codes = {c[0] if isinstance(c, tuple) else c for c in caps.get(EV_ABS, [])}
        keys = set(caps.get(EV_KEY, []))
        if CODES["ABS_X"] in abs_codes and keys & {CODES["BTN_SOUTH"], CODES["BTN_TRIGGER"]}:
            return str(path)
    why = (
        "there is no readable /dev/input/event* device"
        if not paths
        else f"none of the {len(paths)} readable input devices has sticks and gamepad buttons"
    )
    raise GamepadError(f"no gamepad found: {why}; plug one in, or name its device (/dev/input/eventN)")


def open_device(path: str) -> DeviceLike:
    evdev = _evdev()
    try:
        dev: DeviceLike = evdev.InputDevice(path)
    except OSError as exc:
        raise GamepadError(f"cannot open {path}: {exc.strerror or exc}") from None
    return dev


def _ranges(dev: Any) -> dict[int, AxisRange]:
    try:
        caps = dev.capabilities(absinfo=True)
    except Exception:
        return {}
    out: dict[int, AxisRange] = {}
    for item in caps.get(EV_ABS, []):
        if isinstance(item, tuple) and len(item) == 2:
            code, info = item
            out[int(code)] = AxisRange(int(info.min), int(info.max))
    return out


class GamepadBridge:
    """Feed it a device (``run``) or events (``handle``, what the tests do)."""

    def __init__(
        self,
        core: GimbalCore,
        mapping: GamepadMapping | None = None,
        *,
        device: str | DeviceLike | None = None,
        refresh_hz: float = 20.0,
        reconnect: bool = True,
        reconnect_poll_s: float = 0.5,
    ) -> None:
        if isinstance(refresh_hz, bool) or not isinstance(refresh_hz, (int, float)) or not 5 <= refresh_hz <= 100:
            raise FieldRangeError("refresh_hz", refresh_hz, "5..100 Hz")
        self.core = core
        self.mapping = mapping or GamepadMapping.from_dict({})
        self.mapper = GamepadMapper(self.mapping)
        self.device = device
        self.refresh_hz = float(refresh_hz)
        self.reconnect = reconnect
        self.reconnect_poll_s = reconnect_poll_s
        self._surface: Surface | None = None
        self._driving = False
        self._ticker: asyncio.Task[None] | None = None
        self._once = OnceLog(log)
        self.events = 0
        self.actions = 0
        self.unplugged = 0
        self.refused = 0
        #: monotonic time of the last unplug handled and when its surface was closed
        self.last_unplug: tuple[float, float] | None = None
        self._name = "gamepad"

    # --- surface --------------------------------------------------------------------------

    def _s(self) -> Surface:
        if self._surface is None or self._surface.closed:
            self._surface = self.core.attach(name=self._name, kind="gamepad")
        return self._surface

    async def _call(self, what: str, fn: Any) -> None:
        try:
            await fn(self._s())
        except DjirError as exc:
            self.refused += 1
            self._once("refused:" + what, "gamepad: %s refused: %s", what, exc)

    @property
    def stats(self) -> dict[str, Any]:
        return {"events": self.events, "actions": self.actions, "ignored": self.mapper.ignored,
                "unplugged": self.unplugged, "refused": self.refused, "faults": dict(self._once.counts)}  # fmt: skip

    # --- events ---------------------------------------------------------------------------

    async def handle(self, event: EventLike) -> None:
        """One evdev event (``evdev.InputEvent``)."""
        self.events += 1
        for out in self.mapper.feed(event):
            if isinstance(out, Speed):
                await self._speed(out)
            else:
                self.actions += 1
                await self._action(out)

    async def _speed(self, sp: Speed) -> None:
        if sp.zero:
            if self._driving:
                self._driving = False
                s = self._surface
                if s is not None and s.is_owner:
                    await self._call("stop", lambda s: s.stop())
            return
        self._driving = True
        self._ensure_ticker()
        await self._send_speed(sp)

    async def _action(self, a: Action) -> None:
        if a.name == "recenter":
            self._driving = False
            await self._call("recenter", lambda s: s.recenter())
        elif a.name == "stop":
            self._driving = False
            await self._call("stop", lambda s: s.stop())
        elif a.name in ("shutter", "record_start", "record_stop"):
            await self._call(a.name, lambda s: s.camera(a.name))
        elif a.name == "preset" and a.arg:
            self._driving = False
            name = a.arg
            await self._call("preset:" + name, lambda s: s.preset_goto(name))
        elif a.name == "save" and a.arg:
            name = a.arg
            await self._call("save:" + name, lambda s: s.preset_save(name))

    def _ensure_ticker(self) -> None:
        if self._ticker is None or self._ticker.done():
            self._ticker = spawn(self._tick(), "djir-gamepad-refresh")

    async def _tick(self) -> None:
        period = 1.0 / self.refresh_hz
        while self._driving:
            await asyncio.sleep(period)
            if not self._driving:
                break
            s = self._surface
            if s is None or s.closed or not s.is_owner:
                self._driving = False  # someone else took over; a new stick move takes it back
                break
            await self._send_speed(self.mapper.speed)

    async def _send_speed(self, sp: Speed) -> None:
        await self._call("speed", lambda s: s.speed(yaw=sp.yaw, pitch=sp.pitch, roll=sp.roll))

    async def unplugged_now(self, exc: BaseException | None = None) -> None:
        """The pad went away: zero, release, forget the stick state."""
        t0 = time.monotonic()
        self.unplugged += 1
        self._driving = False
        self.mapper.reset()
        await cancel_and_wait(self._ticker)
        self._ticker = None
        s, self._surface = self._surface, None
        if s is not None:
            await s.close()
        self.last_unplug = (t0, time.monotonic())
        log.warning("gamepad %s gone (%s): speed zeroed, control released", self._name, exc or "closed")

    # --- the device loop ------------------------------------------------------------------

    async def _events(self, dev: DeviceLike) -> AsyncIterator[EventLike]:
        async for ev in dev.async_read_loop():
            yield ev

    async def run(self) -> None:
        """Read the device until closed; with ``reconnect``, survive unplug/replug (a device
        path given or found; a device object given cannot come back)."""
        first = True
        while True:
            try:
                dev = self._open()
            except GamepadError:
                if first or not self.reconnect:
                    raise
                await asyncio.sleep(self.reconnect_poll_s)
                continue
            first = False
            self._name = f"gamepad {getattr(dev, 'name', '?')} {getattr(dev, 'path', '')}".strip()
            self.mapper.ranges = _ranges(dev)
            log.info("gamepad: %s", self._name)
            try:
                async for ev in self._events(dev):
                    await self.handle(ev)
                await self.unplugged_now(None)  # the reader ended: treat as gone
            except OSError as exc:
                await self.unplugged_now(exc)
            finally:
                with contextlib.suppress(Exception):
                    dev.close()
            if not self.reconnect or not isinstance(self.device, str):
                raise GamepadError(f"{self._name}: device gone")
            await asyncio.sleep(self.reconnect_poll_s)

    def _open(self) -> DeviceLike:
        d = self.device
        if d is None:
            d = self.device = find_gamepad()
        return open_device(d) if isinstance(d, str) else d

    async def close(self) -> None:
        self._driving = False
        await cancel_and_wait(self._ticker)
        self._ticker = None
        s, self._surface = self._surface, None
        if s is not None:
            await s.close()

    async def __aenter__(self) -> GamepadBridge:
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.close()
