"""The node end to end in one process: emulator -> core -> node -> DDS (loopback) -> Remote
and back, each command checked in the emulator's state."""

from __future__ import annotations

import asyncio
import math
import time
from collections.abc import AsyncIterator, Callable
from typing import Any

import pytest
from cyclonedds.pub import DataWriter
from cyclonedds.topic import Topic

from djir.core import GimbalCore
from djir.ros2 import Remote, Ros2Node
from djir.ros2.dds import ROS_DEFAULT_QOS, participant
from djir.ros2.msg import String, Vector3, topic_name

NS = "/rig/a"


@pytest.fixture
async def core() -> AsyncIterator[GimbalCore]:
    async with GimbalCore.open(sim=True) as c:
        yield c


@pytest.fixture
async def node(core: GimbalCore, domain: int, dds_config: str) -> AsyncIterator[Ros2Node]:
    async with Ros2Node(core, NS, domain=domain, dds_config=dds_config, rate_hz=50, move_time=0.5) as n:
        yield n


@pytest.fixture
async def remote(node: Ros2Node, domain: int, dds_config: str) -> AsyncIterator[Remote]:
    r = Remote(NS, domain=domain, dds_config=dds_config)
    try:
        assert await asyncio.to_thread(r.wait_ready, 5.0), "no joint states from the node within 5 s"
        yield r
    finally:
        r.close()


async def until(cond: Callable[[], Any], timeout: float = 3.0, what: str = "condition") -> float:
    t0 = time.monotonic()
    while not cond():
        if time.monotonic() - t0 > timeout:
            raise AssertionError(f"{what} not reached within {timeout} s")
        await asyncio.sleep(0.01)
    return time.monotonic() - t0


async def test_joint_states_and_attitude_match_the_emulator(core: GimbalCore, node: Ros2Node, remote: Remote) -> None:
    core.emulator.set_handle(yaw=0.0)
    s = core.surfaces  # noqa: F841 (the node attached one)
    emu = core.emulator
    await until(lambda: remote.state.joint is not None)
    # Move the emulator and watch the published values follow, in djir units after the round trip.
    surface = core.attach("test", "test")
    await surface.move(yaw=25, pitch=-12, roll=3, time=0.2)
    await until(lambda: abs(emu.state.attitude.yaw - 25) < 0.05, what="emulator at target")
    await until(
        lambda: remote.state.attitude is not None and abs(remote.state.attitude.yaw - 25) < 0.15,
        what="published attitude at target",
    )
    a, j = remote.state.attitude, remote.state.joint
    assert a is not None and j is not None
    assert (a.yaw, a.roll, a.pitch) == pytest.approx(
        (emu.state.attitude.yaw, emu.state.attitude.roll, emu.state.attitude.pitch), abs=0.11
    )
    assert (j.yaw, j.roll, j.pitch) == pytest.approx(
        (emu.state.joint.yaw, emu.state.joint.roll, emu.state.joint.pitch), abs=0.11
    )
    assert remote.state.stamp == pytest.approx(time.time(), abs=2.0)
    await surface.close()
    assert node.stats["published"]["joint_states"] > 5


async def test_rate_is_published_at_the_configured_rate(node: Ros2Node, remote: Remote) -> None:
    n0 = node.stats["published"]["joint_states"]
    await asyncio.sleep(1.0)
    n = node.stats["published"]["joint_states"] - n0
    assert 35 <= n <= 55, n  # 50 Hz nominal


async def test_cmd_angles_moves_the_emulator(core: GimbalCore, node: Ros2Node, remote: Remote) -> None:
    remote.move_to(yaw=-40, pitch=15)
    emu = core.emulator
    await until(lambda: abs(emu.state.attitude.yaw + 40) < 0.1 and abs(emu.state.attitude.pitch - 15) < 0.1, 3.0)
    status = remote.state.status
    await until(lambda: (remote.state.status or {}).get("owner") is not None, what="owner in status")
    status = remote.state.status
    assert status is not None and status["owner"]["kind"] == "ros2" and status["owner"]["name"] == f"ros2 {NS}"


async def test_cmd_rate_moves_and_the_deadman_stops_it(core: GimbalCore, node: Ros2Node, remote: Remote) -> None:
    emu = core.emulator
    yaw0 = emu.state.attitude.yaw
    remote.speed(yaw=30)  # one message, never refreshed
    await until(lambda: emu.state.speed_control, what="speed control taken")
    stopped_after = await until(lambda: not emu.state.speed_control, timeout=1.0, what="deadman release")
    assert stopped_after <= 0.4
    assert emu.state.attitude.yaw > yaw0  # it did move, to the right


async def test_speed_stream_holds_then_zero_on_exit(core: GimbalCore, node: Ros2Node, remote: Remote) -> None:
    emu = core.emulator

    def stream() -> None:
        with remote.speed_stream(rate_hz=20) as s:
            s.set(yaw=-20)
            time.sleep(0.8)

    yaw0 = emu.state.attitude.yaw
    await asyncio.to_thread(stream)
    assert emu.state.attitude.yaw < yaw0 - 8  # about 16 deg in 0.8 s
    await until(lambda: emu.state.velocity.yaw == 0, timeout=0.5, what="zero speed after the stream")


async def test_camera_and_recenter(core: GimbalCore, node: Ros2Node, remote: Remote) -> None:
    emu = core.emulator
    photos = emu.state.photos
    remote.shutter()
    await until(lambda: emu.state.photos == photos + 1, what="photo taken")
    remote.camera("record_start")
    await until(lambda: emu.state.recording, what="recording")
    remote.camera("record_stop")
    await until(lambda: not emu.state.recording, what="recording stopped")
    remote.move_to(yaw=30)
    await until(lambda: abs(emu.state.attitude.yaw - 30) < 0.2)
    remote.recenter()
    await until(lambda: abs(emu.state.attitude.yaw) < 0.2, what="recentered")


async def test_bad_commands_are_counted_and_change_nothing(
    core: GimbalCore, node: Ros2Node, remote: Remote, domain: int, dds_config: str
) -> None:
    """Out of range (the core refuses), NaN / infinite rates, unknown camera actions."""
    dp, _dom = participant(domain, dds_config)
    q = ROS_DEFAULT_QOS
    angles = DataWriter(dp, Topic(dp, topic_name(NS, "cmd/angles"), Vector3, qos=q), qos=q)
    rate = DataWriter(dp, Topic(dp, topic_name(NS, "cmd/rate"), Vector3, qos=q), qos=q)
    camera = DataWriter(dp, Topic(dp, topic_name(NS, "cmd/camera"), String, qos=q), qos=q)
    await until(lambda: angles.get_publication_matched_status().current_count > 0, what="matched")
    await until(lambda: camera.get_publication_matched_status().current_count > 0, what="matched")
    emu = core.emulator
    photos = emu.state.photos
    angles.write(Vector3(x=0.0, y=math.radians(-170), z=0.0))  # pitch +170 deg: beyond every limit
    angles.write(Vector3(x=math.nan, y=math.nan, z=math.nan))
    angles.write(Vector3(x=math.inf, y=0.0, z=0.0))
    rate.write(Vector3(x=0.0, y=0.0, z=math.inf))
    rate.write(Vector3(x=0.0, y=0.0, z=math.radians(-9999)))  # 9999 deg/s: beyond the protocol's range
    camera.write(String("zoom"))
    await until(lambda: node.stats["rejected"]["cmd/angles"] == 3, what="3 angle rejections")
    await until(lambda: node.stats["rejected"]["cmd/rate"] == 2, what="2 rate rejections")
    await until(lambda: node.stats["rejected"]["cmd/camera"] == 1, what="1 camera rejection")
    assert emu.state.motion == "idle" and not emu.state.speed_control and emu.state.photos == photos
    assert abs(emu.state.attitude.pitch) < 0.2
    await until(lambda: ((remote.state.status or {}).get("rejected") or {}).get("cmd/rate") == 2, what="in status")


async def test_a_writer_of_the_wrong_type_is_never_matched_and_is_counted(
    core: GimbalCore, node: Ros2Node, remote: Remote, domain: int, dds_config: str
) -> None:
    dp, _dom = participant(domain, dds_config)
    q = ROS_DEFAULT_QOS
    wrong = DataWriter(dp, Topic(dp, topic_name(NS, "cmd/rate"), String, qos=q), qos=q)
    await until(lambda: node.stats["incompatible"]["cmd/rate"] >= 1, what="incompatible writer counted")
    wrong.write(String("fast please"))
    await asyncio.sleep(0.2)
    assert node.stats["received"]["cmd/rate"] == 0
    assert not core.emulator.state.speed_control
    await until(lambda: ((remote.state.status or {}).get("incompatible") or {}).get("cmd/rate", 0) >= 1, what="status")
    del wrong, dp


async def test_leaving_the_node_releases_control(core: GimbalCore, domain: int, dds_config: str) -> None:
    emu = core.emulator
    async with Ros2Node(core, NS, domain=domain, dds_config=dds_config):
        with Remote(NS, domain=domain, dds_config=dds_config) as r:
            assert await asyncio.to_thread(r.wait_ready, 5.0)
            for _ in range(5):
                r.speed(yaw=10)
                await asyncio.sleep(0.05)
            await until(lambda: emu.state.speed_control, what="speed control")
    # The node's surface closed: zero speed and release at once, not after the deadman.
    assert not emu.state.speed_control
    assert core.owner is None


async def test_cancelling_the_node_releases_control(core: GimbalCore, domain: int, dds_config: str) -> None:
    emu = core.emulator
    started = asyncio.Event()

    async def serve() -> None:
        async with Ros2Node(core, NS, domain=domain, dds_config=dds_config):
            started.set()
            await asyncio.Event().wait()

    task = asyncio.create_task(serve())
    await started.wait()
    with Remote(NS, domain=domain, dds_config=dds_config) as r:
        assert await asyncio.to_thread(r.wait_ready, 5.0)
        r.speed(yaw=10)
        await until(lambda: emu.state.speed_control, what="speed control")
        task.cancel()
        with pytest.raises(asyncio.CancelledError):
            await task
    assert not emu.state.speed_control


def test_invalid_node_settings_are_refused() -> None:
    for kwargs, match in (
        ({"rate_hz": 0.5}, "rate_hz"),
        ({"rate_hz": 51}, "rate_hz"),
        ({"status_hz": 0}, "status_hz"),
        ({"move_time": -1}, "move_time"),
        ({"namespace": "/1x"}, "namespace"),
        ({"domain": 300}, "domain"),
    ):
        with pytest.raises(ValueError, match=match):
            Ros2Node(None, **kwargs)  # type: ignore[arg-type]
