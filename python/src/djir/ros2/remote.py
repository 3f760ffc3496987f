"""The other side of the ROS 2 node: watch and drive djir gimbals over DDS from any host.

A console process uses one :class:`Remote` per gimbal (namespace) and :func:`discover` to
find them. Everything goes over the same ROS 2 topics a ROS 2 tool would use, so a Remote
and ``ros2 topic pub`` are interchangeable. The API speaks djir's units (degrees, yaw /
pitch / roll as the client names them); conversion to REP 103 radians is done here (see
:mod:`djir.ros2.frames`).

Speed commands obey the node's deadman: a rate that is not refreshed within 250 ms is
zeroed and control released by the node's core. :meth:`Remote.speed_stream` refreshes for
you and sends zero when its block exits, on every path.
"""

from __future__ import annotations

import json
import math
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsPublication
from cyclonedds.core import Listener
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

from ..client.results import Angles
from ..errors import FieldRangeError
from . import dds, frames
from .msg import Empty, JointState, String, Vector3, Vector3Stamped, normalize_namespace, topic_name

__all__ = ["Remote", "RemoteState", "discover", "CAMERA_ACTIONS"]

#: What ``cmd/camera`` accepts.
CAMERA_ACTIONS = ("shutter", "record_start", "record_stop")


@dataclass(frozen=True)
class RemoteState:
    """The latest of what a node published, with the time it arrived here (``time.monotonic``)."""

    attitude: Angles | None = None
    joint: Angles | None = None
    #: The node's ``status`` JSON, decoded.
    status: dict[str, Any] | None = None
    #: The header stamp of the latest joint state (seconds since the epoch, the node's clock).
    stamp: float | None = None
    received: float | None = None


class Remote:
    """One gimbal served by ``djir ros2`` under ``namespace``.

    ``with Remote("/rig/a", domain=0) as r:`` -- then ``r.wait_ready()``, ``r.state``,
    ``r.move_to(yaw=30)``, ``with r.speed_stream() as s: s.set(yaw=20)``. ``dds_config``:
    Cyclone DDS XML (see :func:`djir.ros2.dds.cyclonedds_config`); default: the environment.
    """

    def __init__(self, namespace: str, *, domain: int | None = None, dds_config: str | None = None) -> None:
        self.namespace = normalize_namespace(namespace)
        self._dp, self._domain = dds.participant(domain, dds_config)
        self._lock = threading.Lock()
        self._state = RemoteState()
        self._updated = threading.Condition(self._lock)
        self._closed = False
        q = dds.ROS_DEFAULT_QOS

        def reader(name: str, kind: type, fn: Any) -> DataReader[Any]:
            topic: Topic[Any] = Topic(self._dp, topic_name(self.namespace, name), kind, qos=q)
            return DataReader(self._dp, topic, qos=q, listener=Listener(on_data_available=fn))  # type: ignore[no-untyped-call]

        def writer(name: str, kind: type) -> DataWriter[Any]:
            return DataWriter(self._dp, Topic(self._dp, topic_name(self.namespace, name), kind, qos=q), qos=q)

        self._w_angles = writer("cmd/angles", Vector3)
        self._w_rate = writer("cmd/rate", Vector3)
        self._w_camera = writer("cmd/camera", String)
        self._w_recenter = writer("cmd/recenter", Empty)
        self._readers = [
            reader("joint_states", JointState, self._on_joint),
            reader("attitude", Vector3Stamped, self._on_attitude),
            reader("status", String, self._on_status),
        ]

    # -- life cycle ---------------------------------------------------------------------------

    def __enter__(self) -> Remote:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Leave the domain (idempotent). A speed in flight expires by the node's deadman."""
        with self._lock:
            if self._closed:
                return
            self._closed = True
        self._readers.clear()
        del self._dp
        self._domain = None

    # -- what the node publishes -----------------------------------------------------------------

    @property
    def state(self) -> RemoteState:
        with self._lock:
            return self._state

    def wait_ready(self, timeout: float = 5.0) -> bool:
        """Wait until both a joint state and an attitude have arrived; False on timeout."""
        deadline = time.monotonic() + timeout
        with self._updated:
            while self._state.joint is None or self._state.attitude is None:
                left = deadline - time.monotonic()
                if left <= 0 or self._closed:
                    return False
                self._updated.wait(left)
        return True

    def wait_update(self, timeout: float = 1.0) -> bool:
        """Wait for the next message of any kind; False on timeout."""
        with self._updated:
            return self._updated.wait(timeout)

    def _update(self, **changes: Any) -> None:
        with self._updated:
            s = self._state
            self._state = RemoteState(**{**s.__dict__, **changes, "received": time.monotonic()})
            self._updated.notify_all()

    def _on_joint(self, reader: DataReader[Any]) -> None:
        for m in reader.take(N=32):
            if not isinstance(m, JointState):
                continue
            pos = dict(zip(m.name, m.position))  # noqa: B905 (a short list is handled below)
            if all(k in pos for k in frames.JOINT_NAMES):
                yaw, roll, pitch = frames.from_rep103(pos["roll"], pos["pitch"], pos["yaw"])
                self._update(joint=Angles(yaw=yaw, roll=roll, pitch=pitch), stamp=m.header.stamp.to_seconds())

    def _on_attitude(self, reader: DataReader[Any]) -> None:
        for m in reader.take(N=32):
            if isinstance(m, Vector3Stamped):
                yaw, roll, pitch = frames.from_rep103(m.vector.x, m.vector.y, m.vector.z)
                self._update(attitude=Angles(yaw=yaw, roll=roll, pitch=pitch))

    def _on_status(self, reader: DataReader[Any]) -> None:
        for m in reader.take(N=32):
            if isinstance(m, String):
                try:
                    status = json.loads(m.data)
                except ValueError:
                    continue
                if isinstance(status, dict):
                    self._update(status=status)

    # -- commands ------------------------------------------------------------------------------

    def move_to(self, yaw: float | None = None, pitch: float | None = None, roll: float | None = None) -> None:
        """Absolute target in degrees; an axis left out (None) is not moved. The node moves
        over its ``--move-time``."""
        vals = {"yaw": yaw, "pitch": pitch, "roll": roll}
        for k, v in vals.items():
            if v is not None and not frames.finite_number(v):
                raise FieldRangeError(k, v, "a finite number of degrees, or None")
        if all(v is None for v in vals.values()):
            raise ValueError("move_to needs at least one of yaw, pitch, roll")
        nan = math.nan
        target = frames.to_rep103(
            nan if yaw is None else yaw, nan if roll is None else roll, nan if pitch is None else pitch
        )
        self._write(self._w_angles, Vector3(x=target.x, y=target.y, z=target.z))

    def speed(self, yaw: float = 0.0, pitch: float = 0.0, roll: float = 0.0) -> None:
        """One rate command in deg/s. It lapses 250 ms later unless refreshed (the node's deadman)."""
        for k, val in (("yaw", yaw), ("pitch", pitch), ("roll", roll)):
            if not frames.finite_number(val):
                raise FieldRangeError(k, val, "a finite number of deg/s")
        v = frames.to_rep103(yaw, roll, pitch)
        self._write(self._w_rate, Vector3(x=v.x, y=v.y, z=v.z))

    @contextmanager
    def speed_stream(self, rate_hz: float = 20.0) -> Iterator[_SpeedStream]:
        """Re-send a rate at ``rate_hz`` (8..100 Hz) from a thread; zero when the block exits."""
        if not frames.finite_number(rate_hz) or not 8.0 <= rate_hz <= 100.0:
            raise FieldRangeError("rate_hz", rate_hz, "8..100 Hz")
        s = _SpeedStream(self, 1.0 / rate_hz)
        s.start()
        try:
            yield s
        finally:
            s.stop()

    def recenter(self) -> None:
        self._write(self._w_recenter, Empty())

    def camera(self, action: str) -> None:
        """``shutter``, ``record_start`` or ``record_stop``."""
        if action not in CAMERA_ACTIONS:
            raise ValueError(f"camera action {action!r}: expected one of {', '.join(CAMERA_ACTIONS)}")
        self._write(self._w_camera, String(data=action))

    def shutter(self) -> None:
        self.camera("shutter")

    def _write(self, w: DataWriter[Any], msg: Any) -> None:
        if self._closed:
            raise RuntimeError(f"Remote {self.namespace} is closed")
        w.write(msg)


class _SpeedStream:
    def __init__(self, remote: Remote, period: float) -> None:
        self._remote = remote
        self._period = period
        self._target = (0.0, 0.0, 0.0)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name=f"djir-ros2-speed {remote.namespace}", daemon=True)

    def set(self, yaw: float = 0.0, pitch: float = 0.0, roll: float = 0.0) -> None:
        for k, v in (("yaw", yaw), ("pitch", pitch), ("roll", roll)):
            if not frames.finite_number(v):
                raise FieldRangeError(k, v, "a finite number of deg/s")
        self._target = (yaw, pitch, roll)
        self._remote.speed(*self._target)

    def start(self) -> None:
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        self._thread.join()
        if not self._remote._closed:
            self._remote.speed(0.0, 0.0, 0.0)

    def _run(self) -> None:
        while not self._stop.wait(self._period):
            self._remote.speed(*self._target)


def discover(domain: int | None = None, *, timeout: float = 2.0, dds_config: str | None = None) -> list[str]:
    """The namespaces of the djir (or any) gimbal nodes on the domain: every namespace that
    publishes ``joint_states`` as sensor_msgs/JointState and ``status``, found through DDS's
    built-in discovery topics (what ``ros2 topic list`` reads), within ``timeout`` s."""
    dp, dom = dds.participant(domain, dds_config)
    reader = BuiltinDataReader(dp, BuiltinTopicDcpsPublication)
    joints: set[str] = set()
    statuses: set[str] = set()
    deadline = time.monotonic() + timeout
    while True:
        for p in reader.take(N=256):
            name, kind = getattr(p, "topic_name", ""), getattr(p, "type_name", "")
            if name.endswith("/joint_states") and kind == JointState.__idl_typename__.replace(".", "::"):
                joints.add(name[2 : -len("/joint_states")] or "/")
            elif name.endswith("/status") and kind == String.__idl_typename__.replace(".", "::"):
                statuses.add(name[2 : -len("/status")] or "/")
        if time.monotonic() >= deadline:
            break
        time.sleep(0.05)
    del reader, dp, dom
    return sorted(joints & statuses)
