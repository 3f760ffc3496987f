"""The djir ROS 2 node: one gimbal on a DDS domain, as ROS 2 tools see it.

A surface on the gimbal core (:mod:`djir.core`), like the web API and the bridges: it never
talks to the bus; the core arbitrates control, applies limits and the 250 ms deadman, and
polls the telemetry this node publishes.

Topics, under the node's namespace ``NS`` (ROS 2 QoS default: reliable, keep last 10, volatile):

========================  ===============================  ============================================
topic                     type                             what
========================  ===============================  ============================================
``NS/joint_states``       sensor_msgs/msg/JointState       joints ``yaw``, ``roll``, ``pitch``: rad
``NS/attitude``           geometry_msgs/msg/Vector3Stamped attitude, rad, REP 103 (x roll, y pitch, z yaw)
``NS/status``             std_msgs/msg/String              JSON: connected, mode, owner, limits, ...
``NS/cmd/angles``         geometry_msgs/msg/Vector3        absolute target, rad, REP 103; NaN = keep axis
``NS/cmd/rate``           geometry_msgs/msg/Vector3        rad/s, REP 103; lapses after 250 ms
``NS/cmd/camera``         std_msgs/msg/String              ``shutter``, ``record_start``, ``record_stop``
``NS/cmd/recenter``       std_msgs/msg/Empty               recenter
========================  ===============================  ============================================

Commands that are malformed (NaN or infinite rates, unknown camera actions) or out of range
(the core refuses them, naming the field) change nothing; they are counted per topic in
:attr:`Ros2Node.stats` and logged once per topic. DDS itself refuses a writer of another
type on these topics: the types do not match, so nothing is delivered; each such writer
is counted under ``incompatible`` and logged once per topic.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import logging
import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from cyclonedds.core import Listener
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

from ..errors import DjirError
from . import dds, frames
from .msg import (
    Empty,
    Header,
    JointState,
    String,
    Time,
    Vector3,
    Vector3Stamped,
    normalize_namespace,
    topic_name,
)

if TYPE_CHECKING:
    from ..core import GimbalCore, Surface, Telemetry

__all__ = ["Ros2Node", "MIN_RATE_HZ", "MAX_RATE_HZ", "MIN_MOVE_TIME_S", "MAX_MOVE_TIME_S"]

log = logging.getLogger("djir.ros2")

#: Rates of joint_states and attitude.
MIN_RATE_HZ = 1.0
MAX_RATE_HZ = 50.0
#: Duration of a cmd/angles move (0E/00 time_for_action: 0..25.5 s).
MIN_MOVE_TIME_S = 0.0
MAX_MOVE_TIME_S = 25.5
CMD_TOPICS = ("cmd/angles", "cmd/rate", "cmd/camera", "cmd/recenter")
_CMD_TYPES = {
    "cmd/angles": "geometry_msgs/msg/Vector3",
    "cmd/rate": "geometry_msgs/msg/Vector3",
    "cmd/camera": "std_msgs/msg/String",
    "cmd/recenter": "std_msgs/msg/Empty",
}


class Ros2Node:
    """Publish one gimbal's state and take its commands on ROS 2 topics.

    ``async with Ros2Node(core, "/rig/a", domain=0) as node:`` runs until the block exits;
    leaving it (normally, by exception or cancellation) closes the node's surface -- which
    zeroes any speed it holds and releases control -- and leaves the DDS domain.
    """

    def __init__(
        self,
        core: GimbalCore,
        namespace: str = "/",
        *,
        domain: int | None = None,
        dds_config: str | None = None,
        rate_hz: float = 50.0,
        status_hz: float = 2.0,
        move_time: float = 1.0,
        frame_id: str = "gimbal",
    ) -> None:
        if not frames.finite_number(rate_hz) or not MIN_RATE_HZ <= rate_hz <= MAX_RATE_HZ:
            raise ValueError(f"rate_hz {rate_hz!r} is outside {MIN_RATE_HZ:g}..{MAX_RATE_HZ:g} Hz")
        if not frames.finite_number(status_hz) or not 0.1 <= status_hz <= 10:
            raise ValueError(f"status_hz {status_hz!r} is outside 0.1..10 Hz")
        if not frames.finite_number(move_time) or not MIN_MOVE_TIME_S <= move_time <= MAX_MOVE_TIME_S:
            raise ValueError(f"move_time {move_time!r} is outside {MIN_MOVE_TIME_S:g}..{MAX_MOVE_TIME_S:g} s")
        self.core = core
        self.namespace = normalize_namespace(namespace)
        self.domain = dds.domain_id(domain)
        self.dds_config = dds_config
        self.rate_hz = float(rate_hz)
        self.status_hz = float(status_hz)
        self.move_time = float(move_time)
        self.frame_id = frame_id
        #: Counters: ``published`` per topic, ``received``/``rejected`` per command topic.
        self.stats: dict[str, dict[str, int]] = {
            "published": {"joint_states": 0, "attitude": 0, "status": 0},
            "received": dict.fromkeys(CMD_TOPICS, 0),
            "rejected": dict.fromkeys(CMD_TOPICS, 0),
            # Writers on a command topic whose type or QoS DDS found incompatible (never matched).
            "incompatible": dict.fromkeys(CMD_TOPICS, 0),
        }
        self._logged: set[str] = set()
        self._surface: Surface | None = None
        self._tasks: set[asyncio.Task[Any]] = set()
        self._loop: asyncio.AbstractEventLoop | None = None
        self._pending_rate: tuple[float, float, float] | None = None
        self._rate_task: asyncio.Task[None] | None = None
        self._dp: Any = None
        self._dom: Any = None
        self._readers: list[DataReader[Any]] = []
        self._writers: dict[str, DataWriter[Any]] = {}

    # -- life cycle -------------------------------------------------------------------------------

    async def __aenter__(self) -> Ros2Node:
        self._loop = asyncio.get_running_loop()
        self._surface = self.core.attach(name=f"ros2 {self.namespace}", kind="ros2")
        try:
            self._open_dds()
            self._spawn(self._publish_telemetry())
            self._spawn(self._publish_status())
        except BaseException:
            await self._shutdown()
            raise
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self._shutdown()

    async def _shutdown(self) -> None:
        self._readers.clear()  # no more commands
        tasks = list(self._tasks)
        for t in tasks:
            t.cancel()
        for t in tasks:
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await t
        surface, self._surface = self._surface, None
        if surface is not None:
            await surface.close()
        self._dp = self._dom = None
        self._writers = {}

    def _spawn(self, coro: Any) -> asyncio.Task[Any]:
        task: asyncio.Task[Any] = asyncio.ensure_future(coro)
        self._tasks.add(task)
        task.add_done_callback(self._tasks.discard)
        return task

    def _open_dds(self) -> None:
        self._dp, self._dom = dds.participant(self.domain, self.dds_config)
        q = dds.ROS_DEFAULT_QOS

        def topic(name: str, kind: type) -> Topic[Any]:
            return Topic(self._dp, topic_name(self.namespace, name), kind, qos=q)

        self._writers = {
            "joint_states": DataWriter(self._dp, topic("joint_states", JointState), qos=q),
            "attitude": DataWriter(self._dp, topic("attitude", Vector3Stamped), qos=q),
            "status": DataWriter(self._dp, topic("status", String), qos=q),
        }
        handlers: dict[str, tuple[type, Callable[[Any], None]]] = {
            "cmd/angles": (Vector3, self._on_angles),
            "cmd/rate": (Vector3, self._on_rate),
            "cmd/camera": (String, self._on_camera),
            "cmd/recenter": (Empty, self._on_recenter),
        }
        for name, (kind, handler) in handlers.items():
            listener = Listener(  # type: ignore[no-untyped-call]
                on_data_available=self._threadsafe(name, kind, handler),
                on_requested_incompatible_qos=self._incompatible(name),
            )
            self._readers.append(DataReader(self._dp, topic(name, kind), qos=q, listener=listener))

    def _threadsafe(self, name: str, kind: type, handler: Callable[[Any], None]) -> Callable[[DataReader[Any]], None]:
        """A DDS listener (called on a DDS thread): take the samples, hand them to the loop."""
        loop = self._loop
        assert loop is not None

        def on_data(reader: DataReader[Any]) -> None:
            samples = reader.take(N=64)
            if samples:
                with contextlib.suppress(RuntimeError):  # loop closed: we are shutting down
                    loop.call_soon_threadsafe(self._dispatch, name, kind, handler, samples)

        return on_data

    def _incompatible(self, name: str) -> Callable[[Any, Any], None]:
        """A DDS listener for a writer of another type (or incompatible QoS) on a command topic."""
        loop = self._loop
        assert loop is not None

        def on_incompatible(_reader: Any, _status: Any) -> None:
            with contextlib.suppress(RuntimeError):
                loop.call_soon_threadsafe(self._count_incompatible, name)

        return on_incompatible

    def _count_incompatible(self, name: str) -> None:
        self.stats["incompatible"][name] += 1
        key = f"incompatible {name}"
        if key not in self._logged:
            self._logged.add(key)
            log.warning(
                "%s/%s: a writer of another type or incompatible QoS was found and not matched "
                "(expected %s; further ones are only counted)",
                self.namespace.rstrip("/"),
                name,
                _CMD_TYPES[name],
            )

    def _dispatch(self, name: str, kind: type, handler: Callable[[Any], None], samples: list[Any]) -> None:
        if self._surface is None:
            return
        for s in samples:
            if not isinstance(s, kind):  # invalid-data samples (instance state changes)
                continue
            self.stats["received"][name] += 1
            try:
                handler(s)
            except (DjirError, ValueError) as exc:
                self._reject(name, exc)

    def _reject(self, name: str, exc: BaseException) -> None:
        self.stats["rejected"][name] += 1
        if name not in self._logged:
            self._logged.add(name)
            log.warning(
                "%s%s/%s: rejected: %s (further rejections on this topic are only counted)",
                "",
                self.namespace.rstrip("/"),
                name,
                exc,
            )

    # -- commands -----------------------------------------------------------------------------------

    def _run(self, name: str, coro: Any) -> None:
        async def go() -> None:
            try:
                await coro
            except (DjirError, ValueError) as exc:
                self._reject(name, exc)

        self._spawn(go())

    def _on_angles(self, v: Vector3) -> None:
        if not all(isinstance(c, float) and (math.isfinite(c) or math.isnan(c)) for c in (v.x, v.y, v.z)):
            raise ValueError(f"angles ({v.x}, {v.y}, {v.z}): components must be finite radians or NaN (keep)")
        if all(math.isnan(c) for c in (v.x, v.y, v.z)):
            raise ValueError("angles: every component is NaN, nothing to move")
        yaw, roll, pitch = frames.from_rep103(v.x, v.y, v.z)
        assert self._surface is not None
        self._run(
            "cmd/angles",
            self._surface.move(
                yaw=None if math.isnan(yaw) else yaw,
                pitch=None if math.isnan(pitch) else pitch,
                roll=None if math.isnan(roll) else roll,
                time=self.move_time,
            ),
        )

    def _on_rate(self, v: Vector3) -> None:
        if not all(math.isfinite(c) for c in (v.x, v.y, v.z)):
            raise ValueError(f"rate ({v.x}, {v.y}, {v.z}): components must be finite rad/s")
        yaw, roll, pitch = frames.from_rep103(v.x, v.y, v.z)
        # Coalesce: one speed command in flight; a newer rate replaces a waiting one.
        self._pending_rate = (yaw, pitch, roll)
        if self._rate_task is None or self._rate_task.done():
            self._rate_task = self._spawn(self._send_rates())

    async def _send_rates(self) -> None:
        while self._pending_rate is not None and self._surface is not None:
            yaw, pitch, roll = self._pending_rate
            self._pending_rate = None
            try:
                await self._surface.speed(yaw=yaw, pitch=pitch, roll=roll)
            except (DjirError, ValueError) as exc:
                self._reject("cmd/rate", exc)

    def _on_camera(self, s: String) -> None:
        if s.data not in ("shutter", "record_start", "record_stop"):
            raise ValueError(f"camera {s.data!r}: expected shutter, record_start or record_stop")
        assert self._surface is not None
        self._run("cmd/camera", self._surface.camera(s.data))

    def _on_recenter(self, _e: Empty) -> None:
        assert self._surface is not None
        self._run("cmd/recenter", self._surface.recenter())

    # -- telemetry ----------------------------------------------------------------------------------

    async def _publish_telemetry(self) -> None:
        async for t in self.core.subscribe(self.rate_hz):
            self._publish_angles(t)

    def _publish_angles(self, t: Telemetry) -> None:
        # The stamp is when the core learnt the joint angles (wall clock), as ROS expects.
        header = Header(stamp=Time.from_seconds(t.joint_time or t.attitude_time or t.time), frame_id=self.frame_id)
        if t.joint is not None:
            js = JointState(
                header=header,
                name=list(frames.JOINT_NAMES),
                position=frames.joint_positions(t.joint.yaw, t.joint.roll, t.joint.pitch),
            )
            self._writers["joint_states"].write(js)
            self.stats["published"]["joint_states"] += 1
        if t.attitude is not None:
            v = frames.to_rep103(t.attitude.yaw, t.attitude.roll, t.attitude.pitch)
            self._writers["attitude"].write(Vector3Stamped(header=header, vector=Vector3(x=v.x, y=v.y, z=v.z)))
            self.stats["published"]["attitude"] += 1

    async def _publish_status(self) -> None:
        period = 1.0 / self.status_hz
        while True:
            self._writers["status"].write(String(data=json.dumps(self.status(), sort_keys=True)))
            self.stats["published"]["status"] += 1
            await asyncio.sleep(period)

    def status(self) -> dict[str, Any]:
        """What ``NS/status`` carries (a JSON object): the core's connection, control mode,
        limits, stiffness and owner, and this node's rejected-command counts."""
        t = self.core.snapshot().as_dict()
        return {
            "namespace": self.namespace,
            "connected": t["connected"],
            "error": t["error"],
            "mode": t["mode"],
            "limits": t["limits"],
            "stiffness": t["stiffness"],
            "owner": t["owner"],
            "rejected": dict(self.stats["rejected"]),
            "incompatible": dict(self.stats["incompatible"]),
            "time": t["time"],
        }
