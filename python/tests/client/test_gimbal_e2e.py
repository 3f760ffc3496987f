"""Every client method end to end against the real emulator on python-can's virtual bus,
in both reply layouts; state, pushes, auto-tune progress, speed and focus streams."""

from __future__ import annotations

import asyncio
import dataclasses
from collections.abc import AsyncIterator

import can
import pytest
from emu import pty_emulator, virtual_emulator

from djir import AngleLimits, Gimbal, GimbalRejectedError, Stiffness
from djir.client import AutoTuneProgress
from djir.emulator import Emulator, Faults
from djir.protocol import AutoTuneStatus, ParameterPush, ReplyLayout
from djir.protocol.commands import (
    AngleQuery,
    AnglesReply,
    AngleType,
    AutoTuneState,
    FocusCalibrationState,
    FocusSetPosition,
    FollowFunction,
    FollowMode,
    GetAngles,
    MotorFunction,
    Orientation,
    ParameterTable,
    RawParam,
    RollMode,
)


@pytest.fixture(
    params=[("virtual", "latest"), ("virtual", "legacy"), ("slcan", "latest"), ("slcan", "legacy")],
    ids=lambda p: "-".join(p),
)
async def pair(request: pytest.FixtureRequest, channel: str) -> AsyncIterator[tuple[Gimbal, Emulator]]:
    """The emulator and a client on python-can's virtual bus, or on python-can's slcan
    interface through the emulator's pseudo-terminal; in both reply layouts."""
    interface, layout = request.param
    if interface == "virtual":
        with virtual_emulator(channel, layout=layout) as emu:
            async with Gimbal.connect("virtual", channel, timeout=SLACK) as g:
                yield g, emu
    else:
        with pty_emulator(layout=layout) as emu:
            async with Gimbal.connect("slcan", emu.pty_path, timeout=SLACK) as g:
                yield g, emu


#: Reply timeout where a test is not about timeouts: the emulator answers in well under a
#: millisecond, but a loaded CI machine may stall a thread for a while.
SLACK = 2.0


async def wait_for(pred: object, timeout: float = 3.0) -> None:
    loop = asyncio.get_running_loop()
    end = loop.time() + timeout
    while not pred():  # type: ignore[operator]
        if loop.time() > end:
            raise AssertionError("condition not met in time")
        await asyncio.sleep(0.005)


async def test_connect_reports_layout(pair: tuple[Gimbal, Emulator]) -> None:
    g, emu = pair
    assert g.reply_layout is ReplyLayout(emu.config.layout)
    assert str(g.version) == "01.04.08.00"
    assert str(await g.get_version(2)) == "01.00.02.00"


async def test_move_and_read_angles(pair: tuple[Gimbal, Emulator]) -> None:
    g, _emu = pair
    await g.move_to(yaw=20.0, pitch=-10.0, duration=0.1, wait=True)
    await asyncio.sleep(0.03)
    a = await g.get_attitude()
    assert (a.yaw, a.roll, a.pitch) == pytest.approx((20.0, 0.0, -10.0), abs=0.11)
    await g.move_by(yaw=5.0, duration=0.1, wait=True)
    await asyncio.sleep(0.03)
    j = await g.get_joint_angles()
    assert j.yaw == pytest.approx(25.0, abs=0.11) and j.pitch == pytest.approx(-10.0, abs=0.11)
    # Only roll: the other axes must not move.
    await g.move_to(roll=5.0, duration=0.1, wait=True)
    await asyncio.sleep(0.03)
    a = await g.get_attitude()
    assert (a.yaw, a.roll, a.pitch) == pytest.approx((25.0, 5.0, -10.0), abs=0.11)
    assert g.state.attitude is not None and g.state.attitude.source == "poll"
    assert g.state.attitude.value == a
    # The model refuses what v2.5 firmware refuses (roll beyond 30 degrees).
    with pytest.raises(GimbalRejectedError):
        await g.move_to(roll=80.0, duration=0.1)


async def test_limits_and_stiffness_round_trip(pair: tuple[Gimbal, Emulator]) -> None:
    g, emu = pair
    limits = AngleLimits(pitch_max=90, pitch_min=40, yaw_max=120, yaw_min=100, roll_max=20, roll_min=10)
    await g.set_limits(limits)
    assert await g.get_limits() == limits
    assert emu.state.limits.yaw_min == 100
    stiff = Stiffness(pitch=10, roll=20, yaw=30)  # set order and get order differ on the wire
    await g.set_stiffness(stiff)
    assert await g.get_stiffness() == stiff
    assert (emu.state.stiffness.pitch, emu.state.stiffness.roll, emu.state.stiffness.yaw) == (10, 20, 30)
    assert dataclasses.replace(limits, yaw_max=60).yaw_max == 60


async def test_user_params_by_name_and_raw(pair: tuple[Gimbal, Emulator]) -> None:
    g, emu = pair
    await g.set_roll_mode("two_axis")
    got = await g.get_user_param("follow_function")
    assert isinstance(got, FollowFunction) and got.roll_mode == RollMode.TWO_AXIS
    await g.set_parameter_table(2)
    assert await g.get_user_param("parameter_table") == ParameterTable(2)
    echoed = await g.set_user_params(RawParam(0x14, b"\x05"))
    assert echoed[0x14] == RawParam(0x14, b"\x05")
    assert (await g.get_user_params(0x14, "parameter_table"))[0x14] == RawParam(0x14, b"\x05")
    await g.set_motors_off(True)
    assert emu.state.motors_on is False
    assert await g.get_user_param("motor_function") == MotorFunction(True)
    await g.set_motors_off(False)
    assert emu.state.motors_on is True
    with pytest.raises(ValueError):
        await g.get_user_params("no_such_param")


async def test_modes(pair: tuple[Gimbal, Emulator]) -> None:
    g, emu = pair
    await g.set_orientation("portrait_90")
    assert emu.state.orientation == Orientation.PORTRAIT_90
    await g.set_follow_mode("sport")
    assert emu.state.follow_mode == FollowMode.SPORT
    await g.set_follow_mode(FollowMode.LOCK)
    assert emu.state.follow_mode == FollowMode.LOCK
    await g.move_to(yaw=40.0, duration=0.1, wait=True)
    await g.recenter()
    await wait_for(lambda: abs(emu.state.joint.yaw) < 0.2)
    await g.selfie()
    assert emu.state.selfie or emu.state.motion == "position"
    await g.toggle_active_track()
    assert emu.state.active_track is True
    with pytest.raises(ValueError):
        await g.set_follow_mode("unchanged")


async def test_camera(pair: tuple[Gimbal, Emulator]) -> None:
    g, emu = pair
    await g.shutter()
    assert emu.state.photos == 1
    await g.start_recording()
    assert (await g.get_camera_status()).recording is True
    await g.stop_recording()
    assert (await g.get_camera_status()).recording is False
    await g.camera("center_focus")
    assert emu.state.center_focus is True
    emu.configure(camera_connected=False)
    with pytest.raises(GimbalRejectedError) as ei:
        await g.shutter()
    assert ei.value.return_code == 0x02


async def test_focus_motor(pair: tuple[Gimbal, Emulator]) -> None:
    g, emu = pair
    g.set_focus_position(1234)
    await wait_for(lambda: emu.state.focus.position == 1234)
    pos = await g.get_focus_position()
    assert pos.position == 1234 and pos.calibration == FocusCalibrationState.DONE
    result = await g.calibrate_focus("auto")
    assert result.ok
    async with g.focus_stream(rate_hz=100, position=100) as f:
        await wait_for(lambda: emu.state.focus.position == 100)
        f.set(4000)
        await wait_for(lambda: emu.state.focus.position == 4000)
    assert f.stats.sent >= 2 and not f.running
    with pytest.raises(ValueError):
        g.set_focus_position(5000)


async def test_joystick_and_dial(pair: tuple[Gimbal, Emulator]) -> None:
    g, emu = pair
    g.joystick(yaw=0.5)
    await wait_for(lambda: emu.state.motion == "joystick")
    g.joystick()
    g.dial(-0.25)
    await wait_for(lambda: emu.state.dial == -512)
    g.announce_version("01.02.03.04")
    await wait_for(lambda: emu.state.host_version == 0x01020304)


async def test_pushes_update_state_and_reach_subscribers(pair: tuple[Gimbal, Emulator]) -> None:
    g, emu = pair
    sync_seen: list[ParameterPush] = []
    async_seen: list[ParameterPush] = []

    async def on_async(p: ParameterPush) -> None:
        await asyncio.sleep(0)
        async_seen.append(p)

    remove = g.on_push(sync_seen.append, ParameterPush)
    g.on_push(on_async, ParameterPush)
    async with g.subscribe(ParameterPush) as sub:
        await g.move_to(yaw=12.0, duration=0.1, wait=True)
        await g.set_push(True)
        first = await sub.get(timeout=1.0)
        assert isinstance(first, ParameterPush)
        pushes = [await sub.get(timeout=1.0) for _ in range(3)]
    assert pushes[-1].yaw == pytest.approx(12.0, abs=0.11)
    assert g.state.attitude is not None and g.state.attitude.source == "push"
    assert g.state.limits is not None and g.state.stiffness is not None
    await wait_for(lambda: len(async_seen) >= 4)
    remove()
    n = len(sync_seen)
    await g.set_push(False)
    await asyncio.sleep(0.05)
    assert n >= 4 and len(sync_seen) <= n + 2  # at most the pushes already on the wire
    assert not emu.state.push_enabled


async def test_auto_tune_progress(pair: tuple[Gimbal, Emulator]) -> None:
    g, _emu = pair
    seen: list[AutoTuneProgress] = []
    final = await g.auto_tune(on_progress=seen.append, timeout=3.0)
    assert final.state == AutoTuneState.DONE and final.progress == 100
    assert len(seen) >= 3
    progress = [p.progress for p in seen]
    assert progress == sorted(progress) and progress[0] < 100
    assert g.state.auto_tune is not None and g.state.auto_tune.value.finished


async def test_cancelled_auto_tune_is_stopped(pair: tuple[Gimbal, Emulator]) -> None:
    g, emu = pair
    emu.configure(autotune_duration_s=30.0)
    task = asyncio.ensure_future(g.auto_tune())
    await wait_for(lambda: emu.state.autotune.status == AutoTuneState.RUNNING)
    task.cancel()
    with pytest.raises(asyncio.CancelledError):
        await task
    assert emu.state.autotune.status != AutoTuneState.RUNNING


async def test_auto_tune_cancelled_while_starting_is_stopped(channel: str) -> None:
    """Cancelled after the start command went out but before its acknowledgement came."""
    with virtual_emulator(channel, autotune_duration_s=30.0) as emu:
        async with Gimbal.connect("virtual", channel, timeout=SLACK) as g:
            emu.configure(faults=Faults(delay=1.0, delay_s=0.2))  # a slow acknowledgement
            task = asyncio.ensure_future(g.auto_tune())
            await wait_for(lambda: emu.state.autotune.status == AutoTuneState.RUNNING)
            task.cancel()
            with pytest.raises(asyncio.CancelledError):
                await task
            await wait_for(lambda: emu.state.autotune.status != AutoTuneState.RUNNING)


async def test_auto_tune_subscribe_all_pushes(pair: tuple[Gimbal, Emulator]) -> None:
    g, _emu = pair
    async with g.subscribe() as sub:
        task = asyncio.ensure_future(g.auto_tune(timeout=3.0))
        push = await sub.get(timeout=1.0)
        assert isinstance(push, AutoTuneStatus)
        await task


# -- speed stream --------------------------------------------------------------------------------


async def test_speed_stream_holds_speed_then_releases(pair: tuple[Gimbal, Emulator]) -> None:
    g, emu = pair
    async with g.speed_stream(rate_hz=50) as s:
        s.set(yaw=20.0, pitch=-5.0)
        # Longer than the 0.5 s fail-safe: the refresh keeps control.
        await asyncio.sleep(0.7)
        st = emu.state
        assert st.speed_control and st.velocity.yaw == pytest.approx(20.0)
        assert s.target == (20.0, 0.0, -5.0)
        assert s.since_last_ack is not None and s.since_last_ack < 0.2
    st = emu.state
    assert not st.speed_control and st.velocity.as_tuple() == (0.0, 0.0, 0.0)
    assert s.stats.sent >= 30 and s.stats.acknowledged >= s.stats.sent - 2
    assert s.stats.rejected == 0
    assert not s.running


async def test_speed_stream_released_on_exception(pair: tuple[Gimbal, Emulator]) -> None:
    g, emu = pair
    with pytest.raises(ZeroDivisionError):
        async with g.speed_stream() as s:
            s.set(yaw=30.0)
            await asyncio.sleep(0.05)
            assert emu.state.speed_control
            1 / 0  # noqa: B018
    st = emu.state
    assert not st.speed_control and st.velocity.yaw == 0.0


async def test_speed_stream_released_on_cancellation(pair: tuple[Gimbal, Emulator]) -> None:
    g, emu = pair

    async def control() -> None:
        async with g.speed_stream() as s:
            s.set(yaw=-30.0)
            await asyncio.sleep(10)

    task = asyncio.ensure_future(control())
    await wait_for(lambda: emu.state.speed_control)
    task.cancel()
    with pytest.raises(asyncio.CancelledError):
        await task
    st = emu.state
    assert not st.speed_control and st.velocity.yaw == 0.0


async def test_release_survives_a_second_cancellation(channel: str) -> None:
    with virtual_emulator(channel) as emu:
        async with Gimbal.connect("virtual", channel, timeout=SLACK) as g:

            async def control() -> None:
                async with g.speed_stream() as s:
                    s.set(yaw=-30.0)
                    await asyncio.sleep(10)

            task = asyncio.ensure_future(control())
            await wait_for(lambda: emu.state.speed_control)
            emu.configure(faults=Faults(delay=1.0, delay_s=0.1))  # slow acknowledgements
            task.cancel()
            await asyncio.sleep(0.02)  # now inside the release, waiting for the zero-speed ack
            task.cancel()
            with pytest.raises(asyncio.CancelledError):
                await task
            await wait_for(lambda: not emu.state.speed_control, timeout=1.0)
            assert emu.state.velocity.yaw == 0.0


async def test_speed_stream_rejects_bad_values(pair: tuple[Gimbal, Emulator]) -> None:
    g, _emu = pair
    with pytest.raises(ValueError):
        g.speed_stream(rate_hz=1.0)  # the period would not fit inside the fail-safe
    async with g.speed_stream() as s:
        with pytest.raises(ValueError):
            s.set(yaw=1000.0)
        assert s.target == (0.0, 0.0, 0.0)
        with pytest.raises(RuntimeError, match="already running"):
            async with g.speed_stream():
                pass
        async with g.focus_stream():  # a different kind is fine
            pass
    async with g.speed_stream():  # the first one ended: a new one may start
        pass


async def test_closing_client_releases_open_stream(channel: str) -> None:
    with virtual_emulator(channel) as emu:
        g = await Gimbal.connect("virtual", channel, timeout=SLACK)
        s = g.speed_stream()
        await s.start()
        s.set(yaw=10.0)
        await wait_for(lambda: emu.state.velocity.yaw == 10.0)
        await g.close()
        assert not emu.state.speed_control and not s.running


async def test_stopped_stream_hands_over_to_the_fail_safe(channel: str) -> None:
    """When refreshes stop without a release (the process hangs), the gimbal stops on its
    own within the 0.5 s fail-safe."""
    with virtual_emulator(channel) as emu:
        async with Gimbal.connect("virtual", channel, timeout=SLACK) as g:
            s = g.speed_stream(rate_hz=50)
            await s.start()
            s.set(yaw=15.0)
            await wait_for(lambda: emu.state.speed_control)
            assert s._handle is not None
            s._handle.cancel()  # the refresh dies (a hung process), no release is sent
            await asyncio.sleep(0.2)
            assert emu.state.speed_control  # still inside the fail-safe
            await wait_for(lambda: not emu.state.speed_control, timeout=1.0)
            assert emu.state.velocity.yaw == 0.0
            s._closed = True  # nothing left to release


async def test_raw_request_and_send(pair: tuple[Gimbal, Emulator]) -> None:
    g, emu = pair
    reply = await g.request(GetAngles(AngleQuery.JOINT))
    assert isinstance(reply, AnglesReply) and reply.data_type == AngleType.JOINT
    g.send(FocusSetPosition(position=77))
    await wait_for(lambda: emu.state.focus.position == 77)
    with pytest.raises(ValueError):
        await g.request(FocusSetPosition(position=1))  # never answered: use send()


async def test_stop_auto_tune(pair: tuple[Gimbal, Emulator]) -> None:
    g, emu = pair
    emu.configure(autotune_duration_s=30.0)
    async with g.subscribe(AutoTuneStatus) as sub:
        task = asyncio.ensure_future(g.auto_tune(timeout=0.3))
        await sub.get(timeout=1.0)
        assert emu.state.autotune.status == AutoTuneState.RUNNING
        with pytest.raises(TimeoutError):  # CommandTimeoutError: it did not finish in 0.3 s
            await task
    assert emu.state.autotune.status != AutoTuneState.RUNNING  # the timeout sent stop
    await g.stop_auto_tune()  # harmless when nothing runs


async def test_one_shot_speed_and_release(pair: tuple[Gimbal, Emulator]) -> None:
    g, emu = pair
    await g.send_speed(yaw=5.0)
    assert emu.state.speed_control
    await g.release_speed_control()
    assert not emu.state.speed_control


async def test_own_bus_is_left_open(channel: str) -> None:
    with virtual_emulator(channel):
        bus = can.Bus(interface="virtual", channel=channel)
        try:
            async with Gimbal(bus) as g:
                await g.get_attitude()
            assert not bus._is_shutdown  # type: ignore[attr-defined]
        finally:
            bus.shutdown()
