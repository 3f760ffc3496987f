"""The asyncio client: one :class:`Gimbal` per gimbal on a CAN bus.

Layering: :class:`~djir.transport.CanTransport` moves packets;
:class:`~djir.transaction.Transactions` pairs requests with replies; this module turns
protocol functions into methods in real units and keeps the latest state.

Threading: the transport's reader thread only hands whole packets to the event loop
(``call_soon_threadsafe``); everything else runs on the loop the client was started on.
"""

from __future__ import annotations

import asyncio
import collections
import logging
import threading
import time
import weakref
from collections.abc import Awaitable, Callable, Generator
from types import TracebackType
from typing import Any, TypeVar, overload

import can

from ..angle_order import LegacyAngleOrder
from ..errors import (
    AutoTuneFailedError,
    ClientClosedError,
    CommandTimeoutError,
    DjirError,
    FieldRangeError,
    GimbalRejectedError,
    NotReadyError,
    ProtocolError,
    TransportError,
)
from ..protocol.commands import (
    DEVICE_ID_SDK,
    DIAL_FULL_SCALE,
    FOLLOW_FUNCTION,
    JOYSTICK_FULL_SCALE,
    MODE_UNCHANGED,
    MOTOR_FUNCTION,
    PARAM_TABLE,
    ActiveTrack,
    AngleLimitsReply,
    AngleQuery,
    AnglesReply,
    AngleType,
    AutoTune,
    AutoTuneState,
    AutoTuneStatus,
    AutoTuneType,
    CameraCommand,
    CameraControl,
    CameraStatusReply,
    ControllerType,
    DialControl,
    FocusCalibrate,
    FocusCalibrateReply,
    FocusCalibration,
    FocusGetPosition,
    FocusPositionReply,
    FocusSetPosition,
    FollowFunction,
    FollowMode,
    GetAngleLimits,
    GetAngles,
    GetCameraStatus,
    GetMotorStiffness,
    GetUserParams,
    JoystickControl,
    ModeAction,
    ModuleVersion,
    ModuleVersionReply,
    MotorFunction,
    MotorStiffnessReply,
    Orientation,
    ParameterPush,
    ParameterTable,
    PositionControl,
    PushAction,
    RawParam,
    RecenterSelfieFollow,
    RollMode,
    SetAngleLimits,
    SetMotorStiffness,
    SetOperatingMode,
    SetPush,
    SetUserParams,
    SpeedControl,
    TrackAction,
    UserParam,
    UserParamsReply,
)
from ..protocol.commands._base import Command, Push, Reply
from ..protocol.message import ReplyLayout, decode
from ..protocol.packet import Packet
from ..transaction import RetryPolicy, Transactions, TransactionStats, fresh
from ..transport import CanTransport, open_bus, shutdown_bus
from ._exit import ExitGuard
from .results import (
    AngleLimits,
    Angles,
    AutoTuneProgress,
    CameraStatus,
    FocusCalibrationResult,
    FocusPosition,
    Sample,
    Source,
    Stiffness,
    Version,
    from_gimbal,
)
from .state import GimbalState
from .streams import FocusStream, SpeedStream, _Stream
from .subscriptions import DEFAULT_CALLBACK_BACKLOG, Dispatcher, PushCallback, PushSubscription

__all__ = [
    "Gimbal",
    "USER_PARAM_IDS",
    "DEFAULT_REPLY_TIMEOUT",
    "DEFAULT_READ_RETRY",
    "DEFAULT_START_TIMEOUT",
    "LegacyAngleOrder",
    "Sent",
    "MIN_TIMEOUT_S",
    "MAX_TIMEOUT_S",
    "MAX_DEFLECTION",
    "JOYSTICK_FULL_SCALE",
    "DIAL_FULL_SCALE",
    "position_command",
    "joystick_command",
    "dial_command",
    "param_id",
]

log = logging.getLogger("djir.client")

R = TypeVar("R", bound=Reply)
P = TypeVar("P", bound=Push)

#: Seconds the client waits for one reply. Real gimbals answer in about 5 ms; 300 ms leaves
#: room for a loaded bus and a slow USB adapter without making a missing gimbal feel like a
#: hang. (The ``djir`` command line has its own, longer default: ``cli._settings``.)
DEFAULT_REPLY_TIMEOUT = 0.3
#: Seconds :meth:`Gimbal.auto_tune` waits for the first 0E/10 progress push when the
#: gimbal did not answer the 0E/0F start (the document gives it no reply frame).
DEFAULT_START_TIMEOUT = 2.0
#: The reply timeouts a session accepts, seconds (the CLI's ``--timeout`` uses the same).
MIN_TIMEOUT_S = 0.001
MAX_TIMEOUT_S = 60.0
#: Joystick and dial input (0E/0A) in the API's units: -1.0..+1.0 is full deflection, sent
#: as ±JOYSTICK_FULL_SCALE (joystick) or ±DIAL_FULL_SCALE (dial) on the wire.
MAX_DEFLECTION = 1.0
#: Reads are idempotent: by default they are sent up to 3 times before a timeout is raised.
DEFAULT_READ_RETRY = RetryPolicy(attempts=3)

#: User-parameter names (0E/0B, 0E/0C) for the documented TLV IDs.
USER_PARAM_IDS: dict[str, int] = {
    "parameter_table": PARAM_TABLE,
    "follow_function": FOLLOW_FUNCTION,
    "motor_function": MOTOR_FUNCTION,
}


class Sent:
    """What the methods that send a command the gimbal never answers return (joystick,
    dial, focus position, version announcement, :meth:`Gimbal.send`).

    The command is already on the bus when the method returns, so calling it without
    ``await`` is fine (the command line and tight input loops do). Awaiting it -- as with
    every other :class:`Gimbal` method -- returns None at once: the async surface is
    uniform, and ``await g.joystick(...)`` never raises ``TypeError``.
    """

    __slots__ = ()

    def __await__(self) -> Generator[Any, None, None]:
        return
        yield  # pragma: no cover - makes this a generator that returns at once

    def __repr__(self) -> str:
        return "<Sent>"


_SENT = Sent()


class _StreamLink:
    """The :class:`~djir.client.streams.StreamHost` a :class:`Gimbal` gives its streams:
    everything a stream may ask of the session, and nothing else."""

    __slots__ = ("_g",)

    def __init__(self, gimbal: Gimbal) -> None:
        self._g = gimbal

    def check_usable(self) -> None:
        self._g._check_usable()

    def attach(self, stream: _Stream) -> None:
        streams = self._g._streams
        if any(type(st) is type(stream) and st.running for st in streams):
            raise RuntimeError(f"a {type(stream).__name__} is already running on this client; stop it first")
        streams.add(stream)

    def detach(self, stream: _Stream) -> None:
        self._g._streams.discard(stream)

    def start_request(self, cmd: Command) -> asyncio.Future[Reply]:
        return self._g._transactions.start(cmd, self._g.timeout)

    def release_request(self, cmd: Command) -> Awaitable[Reply]:
        g = self._g
        return g._transactions.request(cmd, g.timeout, g.release_retry)

    def send_no_reply(self, cmd: Command) -> None:
        self._g._transactions.send_no_reply(cmd)

    def keep(self, task: asyncio.Future[None]) -> None:
        background = self._g._background
        background.add(task)
        task.add_done_callback(background.discard)


class Gimbal:
    """A session with one gimbal over a python-can bus.

    ``Gimbal(bus)`` wraps a bus you opened yourself (any python-can interface); you keep
    ownership and shut it down. ``Gimbal.connect(interface=..., channel=...)`` opens the
    bus, and closes it with the client. Either way use ``async with`` (or ``await
    g.start()`` / ``await g.close()``): starting checks that a gimbal answers a version
    request and records the reply layout its firmware uses.

    ``timeout``: seconds per reply. ``read_retry``: how reads (idempotent) retry on
    timeout; ``write_retry``: how writes retry (default never: a write whose reply was lost
    may still have been executed). ``release_retry``: how the speed-stream's final zero and
    release are retried (default 3 attempts: releasing matters).
    ``legacy_angle_order``: how to read the three angles of a *legacy-layout* 0E/02 reply,
    ``"yaw_roll_pitch"`` (the document, default) or ``"yaw_pitch_roll"`` (ArduPilot's reading
    of old firmware): set it if roll and pitch look swapped (docs/troubleshooting.md).

    Streams still running when the interpreter exits are stopped and released by an exit
    guard (see :mod:`djir.client._exit` for how, and for its limits: kill -9).
    """

    def __init__(
        self,
        bus: can.BusABC,
        *,
        timeout: float = DEFAULT_REPLY_TIMEOUT,
        read_retry: RetryPolicy = DEFAULT_READ_RETRY,
        write_retry: RetryPolicy | None = None,
        release_retry: RetryPolicy | None = None,
        interface: str | None = None,
        channel: object = None,
        owns_bus: bool = False,
        set_filters: bool = True,
        legacy_angle_order: LegacyAngleOrder | str = LegacyAngleOrder.YAW_ROLL_PITCH,
    ) -> None:
        self.timeout = _check_timeout(timeout)
        self.read_retry = read_retry
        self.write_retry = write_retry or RetryPolicy.none()
        self.release_retry = release_retry or RetryPolicy(attempts=3)
        self.legacy_angle_order = LegacyAngleOrder.coerce("legacy_angle_order", legacy_angle_order)
        self._transport = CanTransport(
            bus, interface=interface, channel=channel, owns_bus=owns_bus, set_filters=set_filters
        )
        self._transactions = Transactions(self._transport.send_packet)
        self._dispatcher = Dispatcher()
        self._streams: set[_Stream] = set()
        self._stream_link = _StreamLink(self)
        #: Releases running streams at interpreter exit if the session is never closed.
        self._exit_guard = ExitGuard(self._transport, self._transactions, self._streams)
        self._finalizer: weakref.finalize[Any, Any] = self._exit_guard.watch(self)
        #: Whether the gimbal answers 0E/0F and 0E/11 (None until learnt; the document
        #: shows no reply frame for them).
        self._answers: dict[tuple[int, int], bool] = {}
        #: Commands without a documented reply that got none within the timeout (accepted).
        self.unanswered = 0
        #: Tasks that must finish even if their caller is cancelled (speed releases).
        self._background: set[asyncio.Future[None]] = set()
        self._loop: asyncio.AbstractEventLoop | None = None
        self._started = False
        self._closed = False
        self._failed: TransportError | None = None
        self._failure_waiters: set[asyncio.Future[TransportError | None]] = set()
        #: Latest attitude, joint angles, limits, stiffness, auto-tune progress.
        self.state = GimbalState()
        #: The answer to the version request made when starting (None if ``check=False``).
        self.version: Version | None = None
        #: Pushes and other gimbal-initiated packets received.
        self.pushes_received = 0
        #: Packets on 0x222 that were neither a known push nor a reply.
        self.other_packets = 0
        #: Packets whose handling raised (a bug: logged on logger ``djir.client``).
        self.receive_errors = 0
        #: Streams that could not be released while closing (logged; the gimbal's fail-safe
        #: then stops the motion).
        self.close_errors = 0

    # -- construction and life cycle -----------------------------------------------------------

    @classmethod
    def connect(
        cls,
        interface: str,
        channel: object,
        bitrate: int | None = 1_000_000,
        *,
        timeout: float = DEFAULT_REPLY_TIMEOUT,
        read_retry: RetryPolicy = DEFAULT_READ_RETRY,
        write_retry: RetryPolicy | None = None,
        release_retry: RetryPolicy | None = None,
        set_filters: bool = True,
        check: bool = True,
        legacy_angle_order: LegacyAngleOrder | str = LegacyAngleOrder.YAW_ROLL_PITCH,
        **bus_kwargs: Any,
    ) -> _Connecting:
        """Open ``interface``/``channel`` with python-can and start a session.

        ``async with Gimbal.connect("slcan", "/dev/ttyACM0") as g`` or
        ``g = await Gimbal.connect(...)``. Raises :class:`TransportError` when the adapter
        cannot be opened or no gimbal answers (naming the interface and channel).
        ``bus_kwargs`` go to ``can.Bus`` (e.g. ``receive_own_messages``, ``tty_baudrate``).
        """

        async def make() -> Gimbal:
            bus = open_bus(interface, channel, bitrate, **bus_kwargs)
            try:
                g = cls(
                    bus,
                    timeout=timeout,
                    read_retry=read_retry,
                    write_retry=write_retry,
                    release_retry=release_retry,
                    interface=interface,
                    channel=channel,
                    owns_bus=True,
                    set_filters=set_filters,
                    legacy_angle_order=legacy_angle_order,
                )
            except BaseException:
                shutdown_bus(bus)  # never raises: the constructor's error is the one to see
                raise
            await g.start(check=check)
            return g

        return _Connecting(make)

    async def start(self, *, check: bool = True) -> Gimbal:
        """Start receiving; with ``check``, ask for the version and fail with
        :class:`TransportError` if no gimbal answers."""
        if self._started:
            raise RuntimeError("Gimbal already started")
        if self._closed:
            raise ClientClosedError("the client is closed")
        self._started = True
        loop = asyncio.get_running_loop()
        self._loop = loop
        self._exit_guard.loop = loop

        # Packets wait in an inbox; the loop is woken only when it is not already due to
        # drain it, so a burst of packets costs one wake-up, not one each.
        inbox: collections.deque[Packet] = collections.deque()
        lock = threading.Lock()
        due = [False]

        def drain() -> None:
            with lock:
                batch = list(inbox)
                inbox.clear()
                due[0] = False
            self._on_packets(batch)

        def on_packets(packets: list[Packet]) -> None:
            with lock:
                inbox.extend(packets)
                if due[0]:
                    return
                due[0] = True
            try:
                loop.call_soon_threadsafe(drain)
            except RuntimeError:  # loop closed under us: the client is going away
                pass

        def on_error(err: TransportError) -> None:
            try:
                loop.call_soon_threadsafe(self._on_transport_error, err)
            except RuntimeError:
                pass

        self._transport.start(on_packets, on_error)
        if check:
            try:
                self.version = await self.get_version()
            except CommandTimeoutError as exc:
                await self.close()
                raise TransportError(
                    self._transport.interface,
                    self._transport.channel,
                    f"no gimbal answered the version request (0E/09) within {exc.timeout * 1000:.0f} ms "
                    f"x {exc.attempts}; check power, wiring, 120 ohm termination, bitrate (1 Mbit/s) "
                    "and the accessory port's CAN/S-BUS switch",
                ) from exc
            except BaseException:
                await self.close()
                raise
        return self

    async def close(self) -> None:
        """Stop streams (releasing speed control), end subscriptions, stop the reader
        thread and, if the client opened the bus, shut it down. Idempotent.

        Never raises because of what it closes: each layer is closed exactly once, and a
        layer that fails to close (a stream whose release cannot be sent, a vanished adapter
        that cannot be shut down) is logged and counted (``stats["transport"]
        ["close_errors"]``, ``stats["client"]["close_errors"]``), so the error that ended
        the session is the one the caller sees."""
        if self._closed:
            return
        self._closed = True
        self._exit_guard.done = True
        self._finalizer.detach()
        try:
            for stream in tuple(self._streams):
                try:
                    await stream.stop()
                except DjirError as exc:
                    # The bus may be gone; the gimbal's fail-safe takes over. Counted, and
                    # logged (quietly when the session already failed: that error is known).
                    self.close_errors += 1
                    level = logging.DEBUG if self._failed is not None else logging.WARNING
                    log.log(level, "closing: %s could not release: %s", type(stream).__name__, exc)
            if self._background:  # releases whose callers were cancelled
                await asyncio.gather(*self._background, return_exceptions=True)
        finally:
            closed = ClientClosedError("the client was closed")
            self._transactions.fail_all(self._failed or closed)
            try:
                await self._dispatcher.close(self._failed)
            finally:
                self._transport.close()

    async def __aenter__(self) -> Gimbal:
        if not self._started:
            await self.start()
        return self

    async def __aexit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        await self.close()

    @property
    def closed(self) -> bool:
        return self._closed

    def __repr__(self) -> str:
        status = "closed" if self._closed else "failed" if self._failed else "open" if self._started else "not started"
        version = f" firmware {self.version}" if self.version is not None else ""
        layout = f" {self.reply_layout.value} layout" if self.reply_layout is not None else ""
        return f"<Gimbal {self.interface} {self.channel!r}{version}{layout}, {status}>"

    @property
    def reply_layout(self) -> ReplyLayout | None:
        """The reply layout the gimbal uses (``LATEST`` since firmware 2.2.0.5, ``LEGACY``
        before), learnt from its replies; None before the first reply."""
        return self._transactions.layout

    @property
    def interface(self) -> str | None:
        return self._transport.interface

    @property
    def channel(self) -> object:
        return self._transport.channel

    @property
    def hardware_filter(self) -> bool:
        """Whether the 0x222 receive filter sits in the adapter (else python-can filters)."""
        return self._transport.hardware_filter

    @property
    def stats(self) -> dict[str, dict[str, int]]:
        """Counters of the transport and the transaction layer (late replies, timeouts...)."""
        return {
            "transport": self._transport.stats.as_dict(),
            "transactions": self._transactions.stats.as_dict(),
            "client": {
                "pushes_received": self.pushes_received,
                "other_packets": self.other_packets,
                "callback_errors": self._dispatcher.callback_errors,
                "callback_pushes_dropped": self._dispatcher.callback_dropped,
                "receive_errors": self.receive_errors,
                "close_errors": self.close_errors,
                "unanswered": self.unanswered,
            },
        }

    @property
    def transaction_stats(self) -> TransactionStats:
        return self._transactions.stats

    def _check_usable(self) -> None:
        if self._failed is not None:
            raise fresh(self._failed)
        if self._closed:
            raise ClientClosedError("the client is closed")
        if not self._started:
            raise ClientClosedError("the client is not started: use 'async with' or 'await g.start()'")
        try:
            loop = asyncio.get_running_loop()
        except RuntimeError:
            loop = None
        if loop is not self._loop:
            # Futures, timers and the SEQ table belong to one loop; from another thread use
            # SyncGimbal (or asyncio.run_coroutine_threadsafe).
            raise RuntimeError("Gimbal methods must be called on the event loop the client was started on")

    # -- receive path (event loop) ------------------------------------------------------------

    def _on_packets(self, packets: list[Packet]) -> None:
        for packet in packets:
            try:
                self._on_packet(packet)
            except Exception:  # a bug here must not take the rest of the batch with it
                self.receive_errors += 1
                log.exception("djir client: failed to handle packet %r", packet)

    def _on_packet(self, packet: Packet) -> None:
        if packet.is_reply:
            self._transactions.feed_reply(packet)
            return
        msg = decode(packet).message
        if isinstance(msg, Push):
            self.pushes_received += 1
            if isinstance(msg, ParameterPush):
                self.state._update_from_push(msg, time.monotonic())
            elif isinstance(msg, AutoTuneStatus):
                self.state.auto_tune = Sample(
                    AutoTuneProgress(msg.status, msg.progress, msg.error_code), time.monotonic(), "push"
                )
            self._dispatcher.dispatch(msg)
        else:
            self.other_packets += 1

    def _on_transport_error(self, err: TransportError) -> None:
        if self._closed or self._failed is not None:
            return
        self._failed = err
        self._transactions.fail_all(err)
        self._dispatcher.fail(err)
        for stream in tuple(self._streams):
            stream.fail(err)
        for fut in tuple(self._failure_waiters):
            if not fut.done():
                fut.set_result(err)

    @property
    def failed(self) -> TransportError | None:
        """The transport error that ended this session (adapter gone), if one did."""
        return self._failed

    async def wait_failed(self, timeout: float | None = None) -> TransportError | None:
        """Return the transport error as soon as the session fails (adapter unplugged,
        reader thread ended); on a healthy session wait ``timeout`` seconds (None: forever)
        and return None. Long-running code races its work against it to notice a dead
        adapter at once instead of at its next send. (Streams have their own
        ``wait_failed``, which raises the error instead.)"""
        if self._failed is not None:
            return self._failed
        loop = asyncio.get_running_loop()
        fut: asyncio.Future[TransportError | None] = loop.create_future()
        self._failure_waiters.add(fut)
        timer = None if timeout is None else loop.call_later(max(0.0, timeout), _resolve_none, fut)
        try:
            return await fut
        finally:
            if timer is not None:
                timer.cancel()
            self._failure_waiters.discard(fut)

    # -- raw access ---------------------------------------------------------------------------

    async def request(self, cmd: Command, *, retry: RetryPolicy | None = None, timeout: float | None = None) -> Reply:
        """Send any command and return its decoded reply (return code not checked).

        The escape hatch for what the typed methods do not cover. ``retry`` defaults to
        ``write_retry`` since this layer cannot know whether ``cmd`` is idempotent.
        """
        self._check_usable()
        if not cmd.expects_reply():
            raise FieldRangeError("cmd", cmd.NAME, "a command the gimbal answers (use send() for the others)")
        return await self._transactions.request(
            cmd, self.timeout if timeout is None else _check_timeout(timeout), retry or self.write_retry
        )

    def send(self, cmd: Command) -> Sent:
        """Send a command without asking for a reply (CmdType 0x00). Sent when this
        returns; awaiting the result is optional (see :class:`Sent`)."""
        self._check_usable()
        self._transactions.send_no_reply(cmd)
        return _SENT

    async def _call(self, cmd: Command, reply_type: type[R], *, read: bool) -> R:
        self._check_usable()
        reply = await self._transactions.request(cmd, self.timeout, self.read_retry if read else self.write_retry)
        if not reply.ok:
            raise GimbalRejectedError(cmd.NAME, int(reply.return_code), reply.return_code.meaning)
        if not isinstance(reply, reply_type):
            raise ProtocolError(f"{cmd.NAME}: expected a {reply_type.__name__}, got {type(reply).__name__}")
        return reply

    async def _status(self, cmd: Command) -> None:
        await self._call(cmd, Reply, read=False)

    # -- motion -------------------------------------------------------------------------------

    async def move_to(
        self,
        yaw: float | None = None,
        roll: float | None = None,
        pitch: float | None = None,
        *,
        duration: float = 1.0,
        relative: bool = False,
        wait: bool = False,
    ) -> None:
        """Move to angles in degrees over ``duration`` seconds (0..25.5 s, 0.1 s steps).

        Axes left as None are not moved (any subset). ``relative`` moves by the angles
        instead of to them. The gimbal acknowledges at once; with ``wait`` this returns after
        ``duration`` too. v2.5 firmware limits roll to ±30° and pitch to -56..+146° and
        refuses beyond (:class:`GimbalRejectedError`).
        """
        cmd = position_command(yaw, roll, pitch, duration=duration, relative=relative)
        await self._status(cmd)
        if wait:
            await asyncio.sleep(cmd.time_for_action)

    async def move_by(
        self,
        yaw: float | None = None,
        roll: float | None = None,
        pitch: float | None = None,
        *,
        duration: float = 1.0,
        wait: bool = False,
    ) -> None:
        """Move by angles in degrees (relative :meth:`move_to`)."""
        await self.move_to(yaw, roll, pitch, duration=duration, relative=True, wait=wait)

    def speed_stream(self, rate_hz: float = 20.0, *, ignore_focal_length: bool = True) -> SpeedStream:
        """A managed speed-control stream (``async with``); see :class:`SpeedStream`.
        ``await stream.wait_failed()`` ends as soon as the stream fails (dead adapter)."""
        self._check_usable()
        return SpeedStream(self._stream_link, rate_hz, ignore_focal_length=ignore_focal_length)

    async def send_speed(
        self, yaw: float = 0.0, roll: float = 0.0, pitch: float = 0.0, *, ignore_focal_length: bool = True
    ) -> None:
        """One speed command (degrees/s). The gimbal stops obeying it 0.5 s later: to hold a
        speed use :meth:`speed_stream`."""
        await self._status(SpeedControl(yaw, roll, pitch, take_control=True, ignore_focal_length=ignore_focal_length))

    async def release_speed_control(self) -> None:
        """Zero speed and hand control back (what a speed stream does on exit)."""
        await self._status(SpeedControl(0.0, 0.0, 0.0, take_control=True))
        await self._status(SpeedControl(0.0, 0.0, 0.0, take_control=False))

    # -- angles, limits, stiffness ------------------------------------------------------------

    async def _angles(self, query: AngleQuery, want: AngleType) -> Angles:
        reply = await self._call(GetAngles(query), AnglesReply, read=True)
        if reply.data_type == AngleType.NOT_READY:
            raise NotReadyError(f"get_angles: the gimbal has no {want.name.lower()} angles yet (data_type 0)")
        if reply.data_type != want:
            raise ProtocolError(f"get_angles: asked for {want.name.lower()}, got data_type {reply.data_type.name}")
        if self.legacy_angle_order is LegacyAngleOrder.YAW_PITCH_ROLL and self.reply_layout is ReplyLayout.LEGACY:
            # The codec read the wire as yaw, roll, pitch: its "roll" is the second field.
            return Angles(reply.yaw, reply.pitch, reply.roll)
        return Angles(reply.yaw, reply.roll, reply.pitch)

    async def get_attitude(self) -> Angles:
        """The camera's attitude in degrees (0E/02 query 1); also updates :attr:`state`."""
        a = await self._angles(AngleQuery.ATTITUDE, AngleType.ATTITUDE)
        self.state.attitude = Sample(a, time.monotonic(), "poll")
        return a

    async def get_joint_angles(self) -> Angles:
        """The motors' joint angles in degrees (0E/02 query 2; joint yaw may pass ±180°)."""
        a = await self._angles(AngleQuery.JOINT, AngleType.JOINT)
        self.state.joint_angles = Sample(a, time.monotonic(), "poll")
        return a

    async def get_limits(self) -> AngleLimits:
        """The angle limits (0E/04)."""
        r = await self._call(GetAngleLimits(), AngleLimitsReply, read=True)
        limits = from_gimbal(
            AngleLimits,
            pitch_max=r.pitch_max,
            pitch_min=r.pitch_min,
            yaw_max=r.yaw_max,
            yaw_min=r.yaw_min,
            roll_max=r.roll_max,
            roll_min=r.roll_min,
        )
        self.state.limits = Sample(limits, time.monotonic(), "poll")
        return limits

    async def set_limits(self, limits: AngleLimits) -> None:
        """Set all angle limits (0E/03); each 0..179°. To change one, read, ``replace``, set."""
        await self._status(
            SetAngleLimits(
                True,
                limits.pitch_max,
                limits.pitch_min,
                limits.yaw_max,
                limits.yaw_min,
                limits.roll_max,
                limits.roll_min,
            )
        )

    async def get_stiffness(self) -> Stiffness:
        """Motor stiffness per axis (0E/06)."""
        r = await self._call(GetMotorStiffness(), MotorStiffnessReply, read=True)
        s = from_gimbal(Stiffness, pitch=r.pitch, roll=r.roll, yaw=r.yaw)
        self.state.stiffness = Sample(s, time.monotonic(), "poll")
        return s

    async def set_stiffness(self, stiffness: Stiffness) -> None:
        """Set motor stiffness per axis, 0..100 (0E/05)."""
        await self._status(SetMotorStiffness(True, pitch=stiffness.pitch, roll=stiffness.roll, yaw=stiffness.yaw))

    # -- pushes -------------------------------------------------------------------------------

    async def set_push(self, enabled: bool) -> None:
        """Turn the 0E/08 parameter push on or off (0E/07). Pushes update :attr:`state` and
        reach :meth:`subscribe` / :meth:`on_push`. Firmware pushes at a low rate (about
        1 Hz on RS 5): poll :meth:`get_attitude` for control loops."""
        if not isinstance(enabled, bool):
            raise FieldRangeError("enabled", enabled, "true or false")
        await self._status(SetPush(PushAction.ENABLE if enabled else PushAction.DISABLE))

    @overload
    def subscribe(self, kind: None = None, *, maxsize: int = 256) -> PushSubscription[Push]: ...
    @overload
    def subscribe(self, kind: type[P], *, maxsize: int = 256) -> PushSubscription[P]: ...
    def subscribe(self, kind: type[Any] | None = None, *, maxsize: int = 256) -> PushSubscription[Any]:
        """``async for push in g.subscribe(ParameterPush)``: pushes of ``kind`` (all pushes
        when None). The oldest are dropped beyond ``maxsize`` unread (``sub.dropped``)."""
        self._check_usable()
        return PushSubscription(self._dispatcher, _push_kind(kind), maxsize)

    @overload
    def on_push(
        self, callback: PushCallback[Push], kind: None = None, *, backlog: int = DEFAULT_CALLBACK_BACKLOG
    ) -> Callable[[], None]: ...
    @overload
    def on_push(
        self, callback: PushCallback[P], kind: type[P], *, backlog: int = DEFAULT_CALLBACK_BACKLOG
    ) -> Callable[[], None]: ...
    def on_push(
        self, callback: Callable[[Any], Any], kind: type[Any] | None = None, *, backlog: int = DEFAULT_CALLBACK_BACKLOG
    ) -> Callable[[], None]:
        """Call ``callback(push)`` for each push of ``kind``; returns a function that
        unsubscribes. Exceptions are logged and counted, never propagated into the receive
        path.

        A coroutine function runs in one task per callback (owned by the client, cancelled
        on close), one push at a time in arrival order. Pushes that arrive while it is busy
        wait, at most ``backlog`` of them: beyond that the *oldest* waiting push is dropped
        and counted (``stats["client"]["callback_pushes_dropped"]``), so a slow callback
        costs bounded memory and never more than one task, however fast the pushes come.
        """
        self._check_usable()
        if not callable(callback):
            raise FieldRangeError("callback", callback, "a function or coroutine function")
        return self._dispatcher.add_callback(_push_kind(kind), callback, backlog)

    # -- version ------------------------------------------------------------------------------

    async def get_version(self, device_id: int = DEVICE_ID_SDK) -> Version:
        """A module's version (0E/09); ``device_id`` 1 = the gimbal's R SDK module."""
        r = await self._call(ModuleVersion(device_id), ModuleVersionReply, read=True)
        return Version(r.device_id, r.version)

    def announce_version(self, version: str | int, device_id: int = DEVICE_ID_SDK) -> Sent:
        """Send the v2.5 host announcement (our device ID and version; no reply). Sent
        when this returns; awaiting the result is optional (see :class:`Sent`)."""
        return self.send(ModuleVersion(device_id, version))  # type: ignore[arg-type]  # parsed by the codec

    # -- user parameters ----------------------------------------------------------------------

    async def get_user_params(self, *params: str | int) -> dict[int, UserParam]:
        """Read user parameters (0E/0B) by name (``"parameter_table"``, ``"follow_function"``,
        ``"motor_function"``) or by raw ID 0..255. Returns ID -> parameter; IDs without a
        type come back as :class:`RawParam`."""
        if not params:
            raise FieldRangeError("params", (), "at least one parameter name or ID")
        ids = [_param_id(p) for p in params]
        r = await self._call(GetUserParams(ids), UserParamsReply, read=True)
        return {p.id: p for p in r.params}

    async def get_user_param(self, param: str | int) -> UserParam:
        """One user parameter; :class:`ProtocolError` if the reply does not carry it."""
        pid = _param_id(param)
        got = (await self.get_user_params(pid)).get(pid)
        if got is None:
            raise ProtocolError(f"get_user_params: the reply does not carry parameter 0x{pid:02x}")
        return got

    async def set_user_params(self, *params: UserParam) -> dict[int, UserParam]:
        """Write user parameters (0E/0C): typed ones or ``RawParam(id, bytes)`` for any ID.
        Returns the parameters the gimbal echoes."""
        r = await self._call(SetUserParams(params), UserParamsReply, read=False)
        return {p.id: p for p in r.params}

    async def set_parameter_table(self, table: int) -> None:
        """Select parameter table 0, 1 or 2 (TLV 0x00)."""
        await self.set_user_params(ParameterTable(table))

    async def set_roll_mode(self, mode: RollMode | str) -> None:
        """Follow function's roll mode (TLV 0x22): three_axis, two_axis, roll_360, roll_360_3d."""
        await self.set_user_params(FollowFunction(RollMode.coerce("mode", _upper(mode))))

    async def set_motors_off(self, off: bool) -> None:
        """Power the motors off (sleep) or on (wake) (TLV 0x23 bit 0)."""
        await self.set_user_params(MotorFunction(off))

    # -- modes --------------------------------------------------------------------------------

    async def set_orientation(self, orientation: Orientation | str) -> None:
        """Landscape/portrait (0E/0D): landscape, landscape_180, portrait_90,
        portrait_minus_90, toggle, default."""
        await self._status(SetOperatingMode(MODE_UNCHANGED, Orientation.coerce("orientation", _upper(orientation))))

    async def recenter(self) -> None:
        """Recenter the gimbal (0E/0E ``FE 01``)."""
        await self._status(RecenterSelfieFollow(FollowMode.UNCHANGED, ModeAction.RECENTER))

    async def selfie(self) -> None:
        """Selfie: turn the camera round (0E/0E ``FE 02``)."""
        await self._status(RecenterSelfieFollow(FollowMode.UNCHANGED, ModeAction.SELFIE))

    async def set_follow_mode(self, mode: FollowMode | str) -> None:
        """Follow mode (0E/0E): lock, yaw_follow or sport."""
        m = FollowMode.coerce("mode", _upper(mode))
        if m == FollowMode.UNCHANGED:
            raise FieldRangeError("mode", mode, "lock, yaw_follow, sport")
        await self._status(RecenterSelfieFollow(m, ModeAction.NONE))

    async def toggle_active_track(self) -> bool:
        """Toggle ActiveTrack (0E/11 ``03``).

        The document shows no reply frame for 0E/11, and whether firmware answers is not
        confirmed, so a reply is asked for but not depended on. Returns True when the gimbal
        acknowledged the toggle, False when no reply came within the session's ``timeout``:
        the toggle was sent once (never resent -- a second toggle would undo the first) and
        is *assumed* to have been obeyed; only a camera check can tell. A refusal raises
        :class:`GimbalRejectedError`; a dead adapter raises :class:`TransportError`.
        """
        return await self._reply_optional(ActiveTrack(TrackAction.TOGGLE), RetryPolicy.none())

    async def _reply_optional(self, cmd: Command, retry: RetryPolicy) -> bool:
        """Send ``cmd`` (whose reply the document does not show) asking for a reply: True if
        acknowledged, False if none came (counted in ``unanswered``; accepted)."""
        self._check_usable()
        key = (cmd.CMD_SET, cmd.CMD_ID)
        # Retrying only helps a gimbal known to answer: a silent one would cost a timeout each.
        policy = retry if self._answers.get(key) else RetryPolicy.none()
        try:
            reply = await self._transactions.request(cmd, self.timeout, policy)
        except CommandTimeoutError:
            self.unanswered += 1
            self._answers.setdefault(key, False)
            log.debug("%s: no reply within %.0f ms (none documented): taken as sent", cmd.NAME, self.timeout * 1000)
            return False
        self._answers[key] = True
        if not reply.ok:
            raise GimbalRejectedError(cmd.NAME, int(reply.return_code), reply.return_code.meaning)
        return True

    # -- auto-tune ----------------------------------------------------------------------------

    async def auto_tune(
        self,
        *,
        tune_type: AutoTuneType | str = AutoTuneType.DEFAULT,
        on_progress: Callable[[AutoTuneProgress], Awaitable[None] | None] | None = None,
        timeout: float = 300.0,
        start_timeout: float = DEFAULT_START_TIMEOUT,
    ) -> AutoTuneProgress:
        """Run auto-tune (0E/0F) and follow its progress pushes (0E/10) until done.

        The document shows no reply frame for 0E/0F, so auto-tune is judged by its 0E/10
        pushes: a reply is asked for, and a refusal (return code) raises
        :class:`GimbalRejectedError` with nothing started, but silence is not an error --
        then the first progress push must come within ``start_timeout`` seconds, else
        :class:`CommandTimeoutError` (and auto-tune stop is sent, in case it started).

        ``on_progress`` gets each :class:`AutoTuneProgress` (plain or async function).
        Returns the final progress (state ``done``); raises :class:`AutoTuneFailedError` on
        the error state and :class:`CommandTimeoutError` if it does not finish within
        ``timeout`` seconds. Cancelling (or a timeout) sends auto-tune stop.
        """
        tt = AutoTuneType.coerce("tune_type", _upper(tune_type))
        if (
            isinstance(start_timeout, bool)
            or not isinstance(start_timeout, (int, float))
            or not 0 < start_timeout <= 60
        ):
            raise FieldRangeError("start_timeout", start_timeout, "0..60 seconds")
        sub = self.subscribe(AutoTuneStatus)
        try:
            loop = asyncio.get_running_loop()
            try:
                answered = await self._reply_optional(AutoTune(start=True, tune_type=tt), RetryPolicy.none())
            except GimbalRejectedError:
                raise  # refused: nothing started
            except BaseException:
                # Cancelled, or the adapter failed: the gimbal may well have started; stop it.
                await asyncio.shield(self._stop_auto_tune_quietly())
                raise
            deadline = loop.time() + timeout
            if not answered:
                # Silent firmware: a progress push shows that auto-tune started.
                try:
                    first = await sub.next(start_timeout)
                except (TimeoutError, asyncio.TimeoutError):
                    await asyncio.shield(self._stop_auto_tune_quietly())
                    raise CommandTimeoutError("auto_tune", start_timeout) from None
                except asyncio.CancelledError:
                    await asyncio.shield(self._stop_auto_tune_quietly())
                    raise
            else:
                first = None
            try:
                while True:
                    remaining = deadline - loop.time()
                    if remaining <= 0:
                        raise TimeoutError
                    if first is not None:  # the push that showed a silent gimbal started
                        status, first = first, None
                    else:
                        try:
                            status = await sub.next(remaining)
                        except StopAsyncIteration:
                            break
                    p = AutoTuneProgress(status.status, status.progress, status.error_code)
                    if on_progress is not None:
                        res = on_progress(p)
                        if res is not None:
                            await res
                    if p.state == AutoTuneState.ERROR:
                        raise AutoTuneFailedError(p.error_code)
                    if p.state == AutoTuneState.DONE:
                        return p
            except (TimeoutError, asyncio.TimeoutError):
                await self._stop_auto_tune_quietly()
                raise CommandTimeoutError("auto_tune", timeout) from None
            except asyncio.CancelledError:
                await asyncio.shield(self._stop_auto_tune_quietly())
                raise
            raise ClientClosedError("the client closed during auto-tune")
        finally:
            sub.close()

    async def _stop_auto_tune_quietly(self) -> None:
        # Retried like a speed release when the gimbal is known to answer 0E/0F: stopping
        # matters more than not repeating a stop. A silent gimbal gets one stop.
        try:
            await self._reply_optional(AutoTune(start=False), self.release_retry)
        except DjirError as exc:
            log.warning("auto-tune stop failed: %s", exc)

    async def stop_auto_tune(self) -> bool:
        """Stop a running auto-tune (0E/0F stop). Like the start, it has no documented
        reply: True when the gimbal acknowledged, False when none came within ``timeout``
        (the stop was sent; the next 0E/10 push shows the state). A refusal raises
        :class:`GimbalRejectedError`."""
        return await self._reply_optional(AutoTune(start=False), self.release_retry)

    # -- camera -------------------------------------------------------------------------------

    async def camera(self, command: CameraCommand | str) -> None:
        """Any camera command (0D/00): shutter, stop_shutter, start_recording,
        stop_recording, center_focus, end_center_focus."""
        await self._status(CameraControl(CameraCommand.coerce("command", _upper(command))))

    async def shutter(self) -> None:
        """Take a photo (0D/00 0x0001)."""
        await self.camera(CameraCommand.SHUTTER)

    async def start_recording(self) -> None:
        """Start recording (0D/00 0x0003)."""
        await self.camera(CameraCommand.START_RECORDING)

    async def stop_recording(self) -> None:
        """Stop recording (0D/00 0x0004)."""
        await self.camera(CameraCommand.STOP_RECORDING)

    async def get_camera_status(self) -> CameraStatus:
        """The camera's recording state (0D/01)."""
        r = await self._call(GetCameraStatus(), CameraStatusReply, read=True)
        return CameraStatus(r.status)

    # -- focus motor --------------------------------------------------------------------------

    def set_focus_position(self, position: int) -> Sent:
        """Drive the focus motor to 0..4095 (0E/12 sub 0x01; never answered). Validated and
        sent when this returns; ``await`` it or not (see :class:`Sent`)."""
        return self.send(FocusSetPosition(position=position))

    def focus_stream(self, rate_hz: float = 50.0, position: int | None = None) -> FocusStream:
        """A managed focus-position stream (``async with``); see :class:`FocusStream`."""
        self._check_usable()
        return FocusStream(self._stream_link, rate_hz, position)

    async def calibrate_focus(
        self, operation: FocusCalibration | str = FocusCalibration.AUTO
    ) -> FocusCalibrationResult:
        """A focus calibration step (0E/12 sub 0x02): auto, manual, set_min, set_max, stop."""
        op = FocusCalibration.coerce("operation", _upper(operation))
        r = await self._call(FocusCalibrate(operation=op), FocusCalibrateReply, read=False)
        return FocusCalibrationResult(r.result, r.motor_type)

    async def get_focus_position(self) -> FocusPosition:
        """The focus motor's position and calibration state (0E/12 sub 0x15)."""
        r = await self._call(FocusGetPosition(), FocusPositionReply, read=True)
        return FocusPosition(r.position, r.calibration, r.motor_type)

    # -- external controller input ------------------------------------------------------------

    def joystick(self, pitch: float = 0.0, roll: float = 0.0, yaw: float = 0.0) -> Sent:
        """Joystick deflection per axis, -1.0..+1.0 (0E/0A type 1, ±15000 on the wire; never
        answered). Like a physical stick, it must be sent repeatedly to keep moving. Sent
        when this returns; ``await`` it or not (see :class:`Sent`)."""
        return self.send(joystick_command(pitch, roll, yaw))

    def dial(self, value: float) -> Sent:
        """Dial input -1.0..+1.0 (0E/0A type 2, ±2048 on the wire; never answered). Sent when
        this returns; ``await`` it or not (see :class:`Sent`)."""
        return self.send(dial_command(value))


class _Connecting:
    """What :meth:`Gimbal.connect` returns: await it, or use it with ``async with``."""

    def __init__(self, make: Callable[[], Awaitable[Gimbal]]) -> None:
        self._make = make
        self._gimbal: Gimbal | None = None

    def __await__(self) -> Generator[Any, None, Gimbal]:
        return self._make().__await__()

    async def __aenter__(self) -> Gimbal:
        self._gimbal = await self._make()
        return self._gimbal

    async def __aexit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if self._gimbal is not None:
            await self._gimbal.close()


def _resolve_none(fut: asyncio.Future[Any]) -> None:
    if not fut.done():
        fut.set_result(None)


def _check_timeout(timeout: object) -> float:
    if (
        isinstance(timeout, bool)
        or not isinstance(timeout, (int, float))
        or not MIN_TIMEOUT_S <= timeout <= MAX_TIMEOUT_S
    ):
        raise FieldRangeError("timeout", timeout, f"{MIN_TIMEOUT_S:g}..{MAX_TIMEOUT_S:g} seconds")
    return float(timeout)


def _push_kind(kind: type[Any] | None) -> type[Push]:
    if kind is None:
        return Push
    if not (isinstance(kind, type) and issubclass(kind, Push)):
        raise FieldRangeError("kind", kind, "ParameterPush, AutoTuneStatus or None")
    return kind


# -- builders: arguments in real units -> the command sent. The methods above and the CLI
# (which builds first to check its arguments before opening the adapter, and to echo what
# is sent) use the same ones.


def position_command(
    yaw: float | None = None,
    roll: float | None = None,
    pitch: float | None = None,
    *,
    duration: float = 1.0,
    relative: bool = False,
) -> PositionControl:
    """The 0E/00 command :meth:`Gimbal.move_to` sends (axes left None are ignored). Its
    ``time_for_action`` is what goes on the wire: ``duration`` rounded to 0.1 s."""
    if yaw is None and roll is None and pitch is None:
        raise FieldRangeError("axes", None, "at least one of yaw, roll, pitch")
    return PositionControl(
        yaw=0.0 if yaw is None else yaw,
        roll=0.0 if roll is None else roll,
        pitch=0.0 if pitch is None else pitch,
        absolute=not relative,
        ignore_yaw=yaw is None,
        ignore_roll=roll is None,
        ignore_pitch=pitch is None,
        time_for_action=duration,
    )


def joystick_command(pitch: float = 0.0, roll: float = 0.0, yaw: float = 0.0) -> JoystickControl:
    """The 0E/0A joystick command for deflections -1.0..+1.0 (:meth:`Gimbal.joystick`)."""
    return JoystickControl(
        ControllerType.JOYSTICK,
        _deflection("pitch", pitch, JOYSTICK_FULL_SCALE),
        _deflection("roll", roll, JOYSTICK_FULL_SCALE),
        _deflection("yaw", yaw, JOYSTICK_FULL_SCALE),
    )


def dial_command(value: float) -> DialControl:
    """The 0E/0A dial command for a deflection -1.0..+1.0 (:meth:`Gimbal.dial`)."""
    return DialControl(ControllerType.DIAL, _deflection("value", value, DIAL_FULL_SCALE))


def param_id(param: str | int) -> int:
    """A user-parameter name (:data:`USER_PARAM_IDS`) or raw ID 0..255 as its ID."""
    return _param_id(param)


def _param_id(param: str | int) -> int:
    if isinstance(param, str):
        pid = USER_PARAM_IDS.get(param)
        if pid is None:
            raise FieldRangeError("param", param, ", ".join(USER_PARAM_IDS) + " or a raw ID 0..255")
        return pid
    if isinstance(param, bool) or not isinstance(param, int) or not 0 <= param <= 0xFF:
        raise FieldRangeError("param", param, ", ".join(USER_PARAM_IDS) + " or a raw ID 0..255")
    return param


def _upper(value: object) -> object:
    """Enum names are accepted in lower case (``"yaw_follow"``) as the CLI and JSON use them."""
    return value.upper() if isinstance(value, str) else value


def _deflection(field: str, value: object, full_scale: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not -MAX_DEFLECTION <= value <= MAX_DEFLECTION:
        raise FieldRangeError(field, value, f"-{MAX_DEFLECTION:.1f}..+{MAX_DEFLECTION:.1f} (full deflection)")
    return round(value * full_scale)


# Re-exported for type hints in user code.
__all__ += ["Source", "RawParam"]
