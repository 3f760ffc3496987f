"""The synchronous facade: the same methods as :class:`~djir.client.Gimbal`, blocking.

For scripts, notebooks and the REPL. A :class:`SyncGimbal` owns an event loop running in
its own thread ("djir-loop"); every method submits the coroutine there and waits. Its
lifetime is explicit: ``with SyncGimbal.connect(...) as g:`` or ``g.close()``; the thread
ends on close. Callbacks (``on_push``, ``on_progress``) run in that loop thread: keep them
short, and do not call the blocking SyncGimbal methods from inside them (that would wait
on the thread that is running the callback).

Every public :class:`SyncGimbal` method's docstring is the :class:`Gimbal` method's, with a
note on what blocking means for it (set at import, by :func:`_adopt_docs`), so
``help(SyncGimbal.move_to)`` says what ``help(Gimbal.move_to)`` says.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import inspect
import logging
import threading
from collections.abc import Callable, Coroutine, Iterator
from types import TracebackType
from typing import Any, Generic, TypeVar, overload

import can

from ..angle_order import LegacyAngleOrder
from ..errors import ClientClosedError, DjirError, TransportError
from ..protocol.commands import (
    DEVICE_ID_SDK,
    AutoTuneType,
    CameraCommand,
    FocusCalibration,
    FollowMode,
    Orientation,
    RollMode,
    UserParam,
)
from ..protocol.commands._base import Command, Push, Reply
from ..protocol.message import ReplyLayout
from ..transaction import RetryPolicy, TransactionStats, fresh
from .gimbal import DEFAULT_READ_RETRY, DEFAULT_REPLY_TIMEOUT, DEFAULT_START_TIMEOUT, Gimbal
from .results import (
    AngleLimits,
    Angles,
    AutoTuneProgress,
    CameraStatus,
    FocusCalibrationResult,
    FocusPosition,
    Stiffness,
    Version,
)
from .state import GimbalState
from .streams import CommandStreamStats, FocusStream, SpeedStream
from .subscriptions import DEFAULT_CALLBACK_BACKLOG, PushSubscription

__all__ = ["SyncGimbal", "SyncSpeedStream", "SyncFocusStream", "SyncSubscription"]

T = TypeVar("T")
P = TypeVar("P", bound=Push)


class _LoopThread:
    """An event loop running forever in a thread of its own, until :meth:`stop`."""

    def __init__(self) -> None:
        self.loop = asyncio.new_event_loop()
        ready = threading.Event()

        def run() -> None:
            asyncio.set_event_loop(self.loop)
            self.loop.call_soon(ready.set)
            self.loop.run_forever()

        self.thread = threading.Thread(target=run, name="djir-loop", daemon=True)
        self.thread.start()
        ready.wait()

    def run(self, coro: Coroutine[Any, Any, T]) -> T:
        if threading.current_thread() is self.thread:
            coro.close()
            raise RuntimeError("a blocking SyncGimbal method was called from its own loop thread (in a callback?)")
        fut = asyncio.run_coroutine_threadsafe(coro, self.loop)
        try:
            return fut.result()
        except (KeyboardInterrupt, SystemExit):
            fut.cancel()
            try:
                fut.result(timeout=2.0)
            except (concurrent.futures.CancelledError, concurrent.futures.TimeoutError, Exception):
                pass
            raise

    def stop(self) -> None:
        if not self.loop.is_closed():

            async def shutdown() -> None:
                tasks = [t for t in asyncio.all_tasks() if t is not asyncio.current_task()]
                for t in tasks:
                    t.cancel()
                await asyncio.gather(*tasks, return_exceptions=True)
                await self.loop.shutdown_asyncgens()
                await self.loop.shutdown_default_executor()

            if self.thread.is_alive():
                asyncio.run_coroutine_threadsafe(shutdown(), self.loop).result(timeout=5.0)
                self.loop.call_soon_threadsafe(self.loop.stop)
                self.thread.join(timeout=5.0)
            self.loop.close()


class SyncGimbal:
    """Blocking twin of :class:`Gimbal`. Build with :meth:`connect` or ``SyncGimbal(bus)``;
    the keyword arguments are :class:`Gimbal`'s. Starting checks the gimbal answers."""

    def __init__(self, bus: can.BusABC, *, check: bool = True, **kwargs: Any) -> None:
        self._lt = _LoopThread()
        try:

            async def make() -> Gimbal:
                g = Gimbal(bus, **kwargs)
                await g.start(check=check)
                return g

            self._g = self._lt.run(make())
        except BaseException:
            _stop_quietly(self._lt)
            raise
        self._closed = False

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
    ) -> SyncGimbal:
        """Returns a started :class:`SyncGimbal` (use it with ``with``); the loop thread is
        stopped again if opening fails."""
        self = cls.__new__(cls)
        self._lt = _LoopThread()
        try:
            self._g = self._lt.run(
                _await_connect(
                    Gimbal.connect(
                        interface,
                        channel,
                        bitrate,
                        timeout=timeout,
                        read_retry=read_retry,
                        write_retry=write_retry,
                        release_retry=release_retry,
                        set_filters=set_filters,
                        check=check,
                        legacy_angle_order=legacy_angle_order,
                        **bus_kwargs,
                    )
                )
            )
        except BaseException:
            _stop_quietly(self._lt)
            raise
        self._closed = False
        return self

    # -- life cycle -----------------------------------------------------------------------------

    def close(self) -> None:
        """Blocks until the session is closed and the loop thread has ended. Idempotent."""
        if self._closed:
            return
        self._closed = True
        try:
            self._lt.run(self._g.close())
        finally:
            _stop_quietly(self._lt)

    def __enter__(self) -> SyncGimbal:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()

    def _run(self, coro: Coroutine[Any, Any, T]) -> T:
        if self._closed:
            coro.close()
            raise ClientClosedError("the client is closed")
        return self._lt.run(coro)

    def _call(self, fn: Callable[[], T]) -> T:
        """Run a plain (non-async) Gimbal method on the loop thread."""

        async def wrap() -> T:
            return fn()

        return self._run(wrap())

    @property
    def gimbal(self) -> Gimbal:
        """The asyncio client underneath (use only from its loop thread)."""
        return self._g

    @property
    def closed(self) -> bool:
        return self._closed

    def __repr__(self) -> str:
        return "<Sync" + repr(self._g)[1:]

    @property
    def state(self) -> GimbalState:
        return self._g.state

    @property
    def version(self) -> Version | None:
        return self._g.version

    @property
    def reply_layout(self) -> ReplyLayout | None:
        return self._g.reply_layout

    @property
    def stats(self) -> dict[str, dict[str, int]]:
        return self._g.stats

    @property
    def failed(self) -> TransportError | None:
        return self._g.failed

    def wait_failed(self, timeout: float | None = None) -> TransportError | None:
        """Blocking, at most ``timeout`` seconds (None: no limit): returns None if the
        session is still healthy then."""
        if self._closed:
            return self._g.failed

        async def wait() -> TransportError | None:
            try:
                return await asyncio.wait_for(self._g.wait_failed(), timeout)
            except (TimeoutError, asyncio.TimeoutError):
                return None

        return self._run(wait())

    @property
    def transaction_stats(self) -> TransactionStats:
        return self._g.transaction_stats

    @property
    def interface(self) -> str | None:
        return self._g.interface

    @property
    def channel(self) -> object:
        return self._g.channel

    @property
    def hardware_filter(self) -> bool:
        return self._g.hardware_filter

    @property
    def legacy_angle_order(self) -> LegacyAngleOrder:
        """How legacy-layout 0E/02 replies are read (see :class:`Gimbal`)."""
        return self._g.legacy_angle_order

    # -- raw ------------------------------------------------------------------------------------

    def request(self, cmd: Command, *, retry: RetryPolicy | None = None, timeout: float | None = None) -> Reply:
        return self._run(self._g.request(cmd, retry=retry, timeout=timeout))

    def send(self, cmd: Command) -> None:
        """Blocking: returns None once the command is on the bus (nothing to await here)."""
        self._call(lambda: self._g.send(cmd))

    # -- motion ---------------------------------------------------------------------------------

    def move_to(
        self,
        yaw: float | None = None,
        roll: float | None = None,
        pitch: float | None = None,
        *,
        duration: float = 1.0,
        relative: bool = False,
        wait: bool = False,
    ) -> None:
        self._run(self._g.move_to(yaw, roll, pitch, duration=duration, relative=relative, wait=wait))

    def move_by(
        self,
        yaw: float | None = None,
        roll: float | None = None,
        pitch: float | None = None,
        *,
        duration: float = 1.0,
        wait: bool = False,
    ) -> None:
        self._run(self._g.move_by(yaw, roll, pitch, duration=duration, wait=wait))

    def speed_stream(self, rate_hz: float = 20.0, *, ignore_focal_length: bool = True) -> SyncSpeedStream:
        return SyncSpeedStream(
            self, self._call(lambda: self._g.speed_stream(rate_hz, ignore_focal_length=ignore_focal_length))
        )

    def send_speed(
        self, yaw: float = 0.0, roll: float = 0.0, pitch: float = 0.0, *, ignore_focal_length: bool = True
    ) -> None:
        self._run(self._g.send_speed(yaw, roll, pitch, ignore_focal_length=ignore_focal_length))

    def release_speed_control(self) -> None:
        self._run(self._g.release_speed_control())

    # -- angles, limits, stiffness --------------------------------------------------------------

    def get_attitude(self) -> Angles:
        return self._run(self._g.get_attitude())

    def get_joint_angles(self) -> Angles:
        return self._run(self._g.get_joint_angles())

    def get_limits(self) -> AngleLimits:
        return self._run(self._g.get_limits())

    def set_limits(self, limits: AngleLimits) -> None:
        self._run(self._g.set_limits(limits))

    def get_stiffness(self) -> Stiffness:
        return self._run(self._g.get_stiffness())

    def set_stiffness(self, stiffness: Stiffness) -> None:
        self._run(self._g.set_stiffness(stiffness))

    # -- pushes ---------------------------------------------------------------------------------

    def set_push(self, enabled: bool) -> None:
        self._run(self._g.set_push(enabled))

    @overload
    def subscribe(self, kind: None = None, *, maxsize: int = 256) -> SyncSubscription[Push]: ...
    @overload
    def subscribe(self, kind: type[P], *, maxsize: int = 256) -> SyncSubscription[P]: ...
    def subscribe(self, kind: type[Any] | None = None, *, maxsize: int = 256) -> SyncSubscription[Any]:
        """``for push in g.subscribe(ParameterPush)``; ``sub.get(timeout)`` for one."""
        return SyncSubscription(self, self._call(lambda: self._g.subscribe(kind, maxsize=maxsize)))

    def on_push(
        self, callback: Callable[[Any], Any], kind: type[Any] | None = None, *, backlog: int = DEFAULT_CALLBACK_BACKLOG
    ) -> Callable[[], None]:
        """The callback runs in the loop thread; the returned function unsubscribes."""
        remove = self._call(lambda: self._g.on_push(callback, kind, backlog=backlog))

        def unsubscribe() -> None:
            if not self._closed:
                self._call(remove)

        return unsubscribe

    # -- version, user params, modes ------------------------------------------------------------

    def get_version(self, device_id: int = DEVICE_ID_SDK) -> Version:
        return self._run(self._g.get_version(device_id))

    def announce_version(self, version: str | int, device_id: int = DEVICE_ID_SDK) -> None:
        """Blocking: returns None once the command is on the bus (nothing to await here)."""
        self._call(lambda: self._g.announce_version(version, device_id))

    def get_user_params(self, *params: str | int) -> dict[int, UserParam]:
        return self._run(self._g.get_user_params(*params))

    def get_user_param(self, param: str | int) -> UserParam:
        return self._run(self._g.get_user_param(param))

    def set_user_params(self, *params: UserParam) -> dict[int, UserParam]:
        return self._run(self._g.set_user_params(*params))

    def set_parameter_table(self, table: int) -> None:
        self._run(self._g.set_parameter_table(table))

    def set_roll_mode(self, mode: RollMode | str) -> None:
        self._run(self._g.set_roll_mode(mode))

    def set_motors_off(self, off: bool) -> None:
        self._run(self._g.set_motors_off(off))

    def set_orientation(self, orientation: Orientation | str) -> None:
        self._run(self._g.set_orientation(orientation))

    def recenter(self) -> None:
        self._run(self._g.recenter())

    def selfie(self) -> None:
        self._run(self._g.selfie())

    def set_follow_mode(self, mode: FollowMode | str) -> None:
        self._run(self._g.set_follow_mode(mode))

    def toggle_active_track(self) -> bool:
        return self._run(self._g.toggle_active_track())

    def auto_tune(
        self,
        *,
        tune_type: AutoTuneType | str = AutoTuneType.DEFAULT,
        on_progress: Callable[[AutoTuneProgress], Any] | None = None,
        timeout: float = 300.0,
        start_timeout: float = DEFAULT_START_TIMEOUT,
    ) -> AutoTuneProgress:
        """Blocks until auto-tune ends; ``on_progress`` runs in the loop thread.
        Ctrl-C cancels it, which sends auto-tune stop."""
        return self._run(
            self._g.auto_tune(
                tune_type=tune_type, on_progress=on_progress, timeout=timeout, start_timeout=start_timeout
            )
        )

    def stop_auto_tune(self) -> bool:
        return self._run(self._g.stop_auto_tune())

    # -- camera, focus, external input ----------------------------------------------------------

    def camera(self, command: CameraCommand | str) -> None:
        self._run(self._g.camera(command))

    def shutter(self) -> None:
        self._run(self._g.shutter())

    def start_recording(self) -> None:
        self._run(self._g.start_recording())

    def stop_recording(self) -> None:
        self._run(self._g.stop_recording())

    def get_camera_status(self) -> CameraStatus:
        return self._run(self._g.get_camera_status())

    def set_focus_position(self, position: int) -> None:
        """Blocking: returns None once the command is on the bus (nothing to await here)."""
        self._call(lambda: self._g.set_focus_position(position))

    def focus_stream(self, rate_hz: float = 50.0, position: int | None = None) -> SyncFocusStream:
        return SyncFocusStream(self, self._call(lambda: self._g.focus_stream(rate_hz, position)))

    def calibrate_focus(self, operation: FocusCalibration | str = FocusCalibration.AUTO) -> FocusCalibrationResult:
        return self._run(self._g.calibrate_focus(operation))

    def get_focus_position(self) -> FocusPosition:
        return self._run(self._g.get_focus_position())

    def joystick(self, pitch: float = 0.0, roll: float = 0.0, yaw: float = 0.0) -> None:
        """Blocking: returns None once the command is on the bus (nothing to await here)."""
        self._call(lambda: self._g.joystick(pitch, roll, yaw))

    def dial(self, value: float) -> None:
        """Blocking: returns None once the command is on the bus (nothing to await here)."""
        self._call(lambda: self._g.dial(value))


async def _await_connect(connecting: Any) -> Gimbal:
    g: Gimbal = await connecting
    return g


class _SyncStream:
    def __init__(self, owner: SyncGimbal, stream: SpeedStream | FocusStream) -> None:
        self._owner = owner
        self._stream = stream

    @property
    def stats(self) -> CommandStreamStats:
        return self._stream.stats

    @property
    def running(self) -> bool:
        return self._stream.running

    @property
    def error(self) -> BaseException | None:
        """Why the stream stopped on its own (transport failure), if it did."""
        return self._stream.error

    def wait_failed(self, timeout: float | None = None) -> bool:
        """Block until the stream ends, at most ``timeout`` seconds (None: no limit).

        Returns True when it was closed normally, False when the timeout passed with the
        stream still running; raises the error that ended it (a :class:`TransportError`
        when the adapter vanished) as soon as it happens, within one period. A script can
        use it as its sleep: ``while s.wait_failed(0.1) is False: ...`` ends at once on a
        dead adapter instead of at the end of a ``time.sleep``.
        """
        if self._owner.closed:
            if self._stream.error is not None:
                raise fresh(self._stream.error)
            return True
        return self._owner._run(self._stream.wait_failed(timeout))

    def start(self) -> None:
        self._owner._run(self._stream.start())

    def stop(self) -> None:
        self._owner._run(self._stream.stop())

    def _exit(self, exc: BaseException | None) -> None:
        try:
            self.stop()
        except DjirError:
            if exc is None:
                raise


class SyncSpeedStream(_SyncStream):
    """``with g.speed_stream(50) as s: s.set(yaw=20)``: see :class:`SpeedStream`."""

    _stream: SpeedStream

    def set(self, yaw: float = 0.0, roll: float = 0.0, pitch: float = 0.0) -> None:
        """New target speeds (degrees/s); validated here, sent at the next tick."""
        self._stream.set(yaw, roll, pitch)

    @property
    def target(self) -> tuple[float, float, float]:
        return self._stream.target

    @property
    def since_last_ack(self) -> float | None:
        return self._stream.since_last_ack

    def __enter__(self) -> SyncSpeedStream:
        self.start()
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self._exit(exc)


class SyncFocusStream(_SyncStream):
    """``with g.focus_stream() as f: f.set(2048)``: see :class:`FocusStream`."""

    _stream: FocusStream

    def set(self, position: int) -> None:
        self._stream.set(position)

    @property
    def target(self) -> int | None:
        return self._stream.target

    def __enter__(self) -> SyncFocusStream:
        self.start()
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self._exit(exc)


class SyncSubscription(Generic[P]):
    """Blocking iterator over pushes; ends when closed or when the client closes."""

    def __init__(self, owner: SyncGimbal, sub: PushSubscription[P]) -> None:
        self._owner = owner
        self._sub = sub

    @property
    def dropped(self) -> int:
        return self._sub.dropped

    def get(self, timeout: float | None = None) -> P:
        """The next push; built-in ``TimeoutError`` after ``timeout`` seconds."""
        return self._owner._run(self._sub.get(timeout))

    def __iter__(self) -> Iterator[P]:
        return self

    def __next__(self) -> P:
        try:
            return self._owner._run(self._sub.__anext__())
        except StopAsyncIteration:
            raise StopIteration from None

    def close(self) -> None:
        if not self._owner.closed:
            self._owner._call(self._sub.close)

    def __enter__(self) -> SyncSubscription[P]:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


_log = logging.getLogger("djir.client")

#: What blocking means, for SyncGimbal methods that have no note of their own.
_COROUTINE_NOTE = "Blocking: runs the coroutine on the SyncGimbal's loop thread and waits for its result."
_PLAIN_NOTE = "Blocking: runs on the SyncGimbal's loop thread (where the Gimbal lives) and returns its result."


def _stop_quietly(lt: _LoopThread) -> None:
    """End the loop thread on an exit path: a failure is logged, never raised over the
    error (or the close) that is on its way out."""
    try:
        lt.stop()
    except Exception as exc:
        _log.warning("stopping the djir loop thread failed: %s: %s", type(exc).__name__, exc)


def _adopt_docs() -> None:
    """Give every public SyncGimbal method and property the docstring of its Gimbal twin,
    followed by the SyncGimbal's own note (its hand-written docstring, which only says what
    differs), or the default note."""
    for name, member in list(vars(SyncGimbal).items()):
        if name.startswith("_"):
            continue
        twin = inspect.getattr_static(Gimbal, name, None)
        if twin is None:
            continue
        target = member.fget if isinstance(member, property) else getattr(member, "__func__", member)
        source = twin.fget if isinstance(twin, property) else getattr(twin, "__func__", twin)
        base = inspect.cleandoc(source.__doc__ or "")
        if not base:
            continue
        own = inspect.cleandoc(target.__doc__ or "")
        default = _COROUTINE_NOTE if inspect.iscoroutinefunction(source) else _PLAIN_NOTE
        note = own if own else ("" if isinstance(member, property) else default)
        doc = base + ("\n\n" + note if note else "")
        if isinstance(member, property):
            setattr(SyncGimbal, name, property(member.fget, member.fset, member.fdel, doc))
        else:
            target.__doc__ = doc


_adopt_docs()
