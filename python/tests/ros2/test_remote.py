"""The console side against plain DDS peers written here (no node): what a Remote reads
from the node's topics and what it writes on the command topics, in REP 103 radians."""

from __future__ import annotations

import json
import math
import time
from collections.abc import Iterator
from typing import Any

import pytest
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

from djir.errors import FieldRangeError
from djir.ros2 import Remote, discover
from djir.ros2.dds import ROS_DEFAULT_QOS, participant
from djir.ros2.msg import Empty, Header, JointState, String, Time, Vector3, Vector3Stamped, topic_name


class FakeNode:
    """The node's half of the topics, written with Cyclone DDS directly."""

    def __init__(self, ns: str, domain: int, config: str) -> None:
        self.dp, self.dom = participant(domain, config)
        q = ROS_DEFAULT_QOS

        def t(name: str, kind: type) -> Topic:  # type: ignore[type-arg]
            return Topic(self.dp, topic_name(ns, name), kind, qos=q)

        self.joint = DataWriter(self.dp, t("joint_states", JointState), qos=q)
        self.attitude = DataWriter(self.dp, t("attitude", Vector3Stamped), qos=q)
        self.status = DataWriter(self.dp, t("status", String), qos=q)
        self.cmd = {
            "angles": DataReader(self.dp, t("cmd/angles", Vector3), qos=q),
            "rate": DataReader(self.dp, t("cmd/rate", Vector3), qos=q),
            "camera": DataReader(self.dp, t("cmd/camera", String), qos=q),
            "recenter": DataReader(self.dp, t("cmd/recenter", Empty), qos=q),
        }

    def take(self, name: str, n: int = 1, timeout: float = 3.0) -> list[Any]:
        got: list[Any] = []
        deadline = time.monotonic() + timeout
        while len(got) < n and time.monotonic() < deadline:
            got += self.cmd[name].take(N=100)
            time.sleep(0.01)
        return got


@pytest.fixture
def node(domain: int, dds_config: str) -> Iterator[FakeNode]:
    n = FakeNode("/rig/a", domain, dds_config)
    yield n
    del n.dp


@pytest.fixture
def remote(domain: int, dds_config: str, node: FakeNode) -> Iterator[Remote]:
    with Remote("/rig/a", domain=domain, dds_config=dds_config) as r:
        deadline = time.monotonic() + 3
        while time.monotonic() < deadline and not node.joint.get_publication_matched_status().current_count:
            time.sleep(0.02)
        yield r


def _publish(node: FakeNode) -> None:
    h = Header(Time.from_seconds(1000.5), "gimbal")
    node.joint.write(JointState(h, ["yaw", "roll", "pitch"], [-math.radians(30), math.radians(2), -math.radians(-10)]))
    node.attitude.write(Vector3Stamped(h, Vector3(math.radians(1), -math.radians(5), -math.radians(40))))
    node.status.write(String(json.dumps({"connected": True, "owner": None})))


def test_remote_reads_state_in_djir_units(node: FakeNode, remote: Remote) -> None:
    deadline = time.monotonic() + 5
    while not remote.wait_ready(0.2) and time.monotonic() < deadline:
        _publish(node)
    _publish(node)
    assert remote.wait_ready(1)
    s = remote.state
    assert s.joint is not None and s.attitude is not None
    assert (s.joint.yaw, s.joint.roll, s.joint.pitch) == pytest.approx((30, 2, -10))
    assert (s.attitude.yaw, s.attitude.roll, s.attitude.pitch) == pytest.approx((40, 1, 5))
    assert s.stamp == pytest.approx(1000.5)
    deadline = time.monotonic() + 3
    while remote.state.status is None and time.monotonic() < deadline:
        _publish(node)
        remote.wait_update(0.1)
    assert remote.state.status == {"connected": True, "owner": None}


def test_remote_commands_are_rep103_radians(node: FakeNode, remote: Remote) -> None:
    remote.move_to(yaw=30, pitch=-10)
    (v,) = node.take("angles")
    assert v.z == pytest.approx(-math.radians(30)) and v.y == pytest.approx(math.radians(10))
    assert math.isnan(v.x)  # roll left out: NaN means "keep"
    remote.speed(yaw=20, pitch=5, roll=0)
    (v,) = node.take("rate")
    assert (v.x, v.y, v.z) == pytest.approx((0, -math.radians(5), -math.radians(20)))
    remote.camera("record_start")
    remote.shutter()
    assert [s.data for s in node.take("camera", 2)] == ["record_start", "shutter"]
    remote.recenter()
    assert len(node.take("recenter")) == 1


def test_speed_stream_refreshes_and_sends_zero_on_exit(node: FakeNode, remote: Remote) -> None:
    with pytest.raises(RuntimeError, match="boom"), remote.speed_stream(rate_hz=50) as s:
        s.set(yaw=10)
        time.sleep(0.3)
        raise RuntimeError("boom")
    got = node.take("rate", 10)
    time.sleep(0.1)
    got += node.cmd["rate"].take(N=100)
    assert len(got) >= 8  # ~50 Hz for 0.3 s
    assert got[0].z == pytest.approx(-math.radians(10))
    assert (got[-1].x, got[-1].y, got[-1].z) == (0, 0, 0)


def test_bad_commands_raise_before_anything_is_sent(node: FakeNode, remote: Remote) -> None:
    with pytest.raises(FieldRangeError, match="yaw"):
        remote.move_to(yaw=math.inf)
    with pytest.raises(ValueError, match="at least one"):
        remote.move_to()
    with pytest.raises(FieldRangeError, match="pitch"):
        remote.speed(pitch=math.nan)
    with pytest.raises(ValueError, match="camera action 'zoom'"):
        remote.camera("zoom")
    with pytest.raises(FieldRangeError, match="rate_hz"):
        with remote.speed_stream(rate_hz=1):
            pass
    assert node.take("angles", timeout=0.3) == [] and node.take("rate", timeout=0.1) == []


def test_discover_lists_namespaces_with_joint_states_and_status(domain: int, dds_config: str) -> None:
    a = FakeNode("/rig/a", domain, dds_config)
    b = FakeNode("/rig/b", domain, dds_config)
    try:
        assert discover(domain, timeout=1.5, dds_config=dds_config) == ["/rig/a", "/rig/b"]
    finally:
        del a.dp, b.dp
