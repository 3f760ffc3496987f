"""FreeD sender: the gimbal's attitude as FreeD D1 camera-tracking messages over UDP.

``djir serve --freed HOST:PORT [--freed-camera-id N] [--freed-rate HZ]``. Sends one D1
(:mod:`djir.bridges.freed_protocol`) per period from the core's latest snapshot; it never
waits on the gimbal (the core polls at 50 Hz). Axis mapping (docs/freed.md)::

    FreeD pan  = gimbal attitude yaw     (times -1 with invert_pan)
    FreeD tilt = gimbal attitude pitch   (times -1 with invert_tilt)
    FreeD roll = gimbal attitude roll    (times -1 with invert_roll)
    X, Y, Z = 0; zoom = 0; focus = the focus motor position 0..4095 when known, else 0

Until the first attitude is known nothing is sent (counted as ``skipped``). Ticks run on
absolute deadlines (no drift); a tick that comes more than one period late is skipped, not
bunched (``late``). This surface only reads: it never attaches a Surface or moves anything.
"""

from __future__ import annotations

import asyncio
import logging
import time
from dataclasses import dataclass
from typing import Any

from ..core import GimbalCore
from ..errors import FieldRangeError
from . import freed_protocol as fd
from ._base import UdpEndpoint, cancel_and_wait, spawn

__all__ = ["FreedConfig", "FreedSender", "DEFAULT_RATE_HZ"]

log = logging.getLogger("djir.bridges.freed")
DEFAULT_RATE_HZ = 50.0
#: FreeD rates (``--freed-rate``) and camera IDs (``--freed-camera-id``).
MIN_RATE_HZ, MAX_RATE_HZ = 25.0, 60.0
MIN_CAMERA_ID, MAX_CAMERA_ID = 0, 255


@dataclass(frozen=True)
class FreedConfig:
    host: str = "127.0.0.1"
    port: int = 40000
    camera_id: int = 1
    rate_hz: float = DEFAULT_RATE_HZ
    source: str = "attitude"  # or "joint"
    invert_pan: bool = False
    invert_tilt: bool = False
    invert_roll: bool = False

    def __post_init__(self) -> None:
        if isinstance(self.port, bool) or not isinstance(self.port, int) or not 1 <= self.port <= 65535:
            raise FieldRangeError("port", self.port, "1..65535")
        cid = self.camera_id
        if isinstance(cid, bool) or not isinstance(cid, int) or not MIN_CAMERA_ID <= cid <= MAX_CAMERA_ID:
            raise FieldRangeError("camera_id", cid, f"{MIN_CAMERA_ID}..{MAX_CAMERA_ID}")
        r = self.rate_hz
        if isinstance(r, bool) or not isinstance(r, (int, float)) or not MIN_RATE_HZ <= r <= MAX_RATE_HZ:
            raise FieldRangeError("rate_hz", r, f"{MIN_RATE_HZ:g}..{MAX_RATE_HZ:g} Hz")
        if self.source not in ("attitude", "joint"):
            raise FieldRangeError("source", self.source, "attitude or joint")


class FreedSender:
    """``async with FreedSender(core, FreedConfig(port=...)):`` sends until closed."""

    def __init__(self, core: GimbalCore, config: FreedConfig | None = None) -> None:
        self.core = core
        self.config = config or FreedConfig()
        self._ep = UdpEndpoint()
        self._task: asyncio.Task[None] | None = None
        self.sent = 0
        self.skipped = 0
        self.late = 0
        self.errors = 0
        #: perf_counter() of each send, last 1024 (bench: period jitter)
        self.send_times: list[float] = []

    async def start(self) -> FreedSender:
        await self._ep.open(lambda data, addr: None, remote=(self.config.host, self.config.port))
        self._task = spawn(self._run(), "djir-freed")
        log.info("FreeD D1 to %s:%d at %g Hz, camera %d", self.config.host, self.config.port,
                 self.config.rate_hz, self.config.camera_id)  # fmt: skip
        return self

    async def close(self) -> None:
        await cancel_and_wait(self._task)
        self._task = None
        self._ep.close()

    async def __aenter__(self) -> FreedSender:
        return await self.start()

    async def __aexit__(self, *exc: object) -> None:
        await self.close()

    @property
    def stats(self) -> dict[str, Any]:
        return {"sent": self.sent, "skipped": self.skipped, "late": self.late, "errors": self.errors,
                "send_errors": self._ep.send_errors}  # fmt: skip

    def message(self) -> bytes | None:
        """The D1 for the core's latest snapshot (None before the first attitude)."""
        t = self.core.snapshot()
        a = t.attitude if self.config.source == "attitude" else t.joint
        if a is None:
            return None
        c = self.config
        msg = fd.FreedD1(
            camera_id=c.camera_id,
            pan=-a.yaw if c.invert_pan else a.yaw,
            tilt=-a.pitch if c.invert_tilt else a.pitch,
            roll=-a.roll if c.invert_roll else a.roll,
            focus=t.focus if t.focus is not None else 0,
        )
        return fd.encode_d1(msg)

    async def _run(self) -> None:
        loop = asyncio.get_running_loop()
        period = 1.0 / self.config.rate_hz
        due = loop.time()
        while True:
            now = loop.time()
            if now - due > period:
                skipped = int((now - due) / period)
                self.late += skipped
                due += skipped * period
            try:
                data = self.message()
            except FieldRangeError:  # an angle beyond +-256 deg (joint yaw can be)
                self.errors += 1
                data = None
            if data is None:
                self.skipped += 1
            else:
                self._ep.send(data)
                self.sent += 1
                st = self.send_times
                st.append(time.perf_counter())
                if len(st) > 2048:
                    del st[:1024]
            due += period
            await asyncio.sleep(max(0.0, due - loop.time()))
