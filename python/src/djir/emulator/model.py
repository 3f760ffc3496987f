"""The gimbal model: state, motion over time, and what each command does to them.

Pure and deterministic: no I/O, no threads, no clock of its own. The caller passes the
current time to every method; :meth:`GimbalModel.update` integrates motion up to that
time exactly (motion is piecewise linear, so there is no step size and no drift).
:class:`~djir.emulator.emulator.Emulator` adds the bus, the timers and the faults.

Kinematics (our simplification): per axis ``attitude = joint + handle``; attitude yaw is
reported wrapped to ±180°, joint yaw is continuous. Limits apply to joint angles.
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable

from ..protocol.commands import camera as cam
from ..protocol.commands import gimbal as g
from ..protocol.commands import user_params as up
from ..protocol.commands._base import Command, Reply, ReturnCode, StatusReply
from ..protocol.spec import firmware_ranges
from .config import EmulatorConfig
from .dynamics import Dynamics
from .state import AutoTuneInfo, EmuAngles, EmulatorState, EmuStiffness, FocusInfo, Limits

__all__ = ["GimbalModel", "Rejected", "AXES", "V25_POSITION_RANGE", "V25_LIMIT_RANGE"]

AXES = ("yaw", "roll", "pitch")

#: Position-control target ranges of protocol v2.5 (docs/protocol.md, 0E/00), degrees, from
#: the message declaration.
V25_POSITION_RANGE = {a: r for a, r in firmware_ranges("PositionControl").items() if a in AXES}
#: Angle-limit ranges of protocol v2.5 (docs/protocol.md, 0E/03), degrees: the largest
#: magnitude each limit accepts.
V25_LIMIT_RANGE = {name: int(hi) for name, (_lo, hi) in firmware_ranges("SetAngleLimits").items()}


class Rejected(Exception):
    """A command the gimbal refuses: answered with ``return_code``; ``reason`` is for the log."""

    def __init__(self, return_code: ReturnCode, reason: str) -> None:
        super().__init__(reason)
        self.return_code = return_code
        self.reason = reason


def wrap180(angle: float) -> float:
    """An angle in degrees wrapped into -180..180 (180 stays 180)."""
    a = math.fmod(angle + 180.0, 360.0)
    if a < 0:
        a += 360.0
    a -= 180.0
    if a == -180.0 and angle > 0:
        return 180.0
    return a


def _clamp(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else hi if x > hi else x


class _Move:
    """A linear joint-space move from ``start`` to ``end`` between ``t0`` and ``t1``."""

    __slots__ = ("end", "start", "t0", "t1")

    def __init__(self, start: dict[str, float], end: dict[str, float], t0: float, t1: float) -> None:
        self.start = start
        self.end = end
        self.t0 = t0
        self.t1 = t1

    def at(self, axis: str, t: float) -> float:
        s, e = self.start[axis], self.end[axis]
        if t >= self.t1 or self.t1 <= self.t0:
            return e
        return s + (e - s) * (t - self.t0) / (self.t1 - self.t0)


class GimbalModel:
    """The virtual gimbal's state and behaviour. Not thread-safe: the emulator locks it."""

    def __init__(self, config: EmulatorConfig, now: float = 0.0) -> None:
        self.config = config
        self._rng = random.Random(config.seed)
        self.t = now
        self.joint = {"yaw": 0.0, "roll": 0.0, "pitch": 0.0}
        self.handle = {"yaw": 0.0, "roll": 0.0, "pitch": 0.0}
        self.limits = Limits()
        self.stiffness = EmuStiffness()
        self.motion = "idle"
        self._move: _Move | None = None
        self.velocity = {"yaw": 0.0, "roll": 0.0, "pitch": 0.0}
        self._velocity_deadline = 0.0
        #: Speed-control dynamics (acceleration, lag); inert unless configured.
        self._dyn = Dynamics(config.accel_limit_dps2, config.response_lag_s)
        self.push_enabled = False
        self.orientation = g.Orientation.LANDSCAPE
        self.follow_mode = g.FollowMode.YAW_FOLLOW
        self.selfie = False
        self.user_params: dict[int, bytes] = {
            up.PARAM_TABLE: b"\x00",
            up.FOLLOW_FUNCTION: b"\x00",
            up.MOTOR_FUNCTION: b"\x00",
        }
        self.autotune_status = g.AutoTuneState.NONE
        self.autotune_type = g.AutoTuneType.DEFAULT
        self._autotune_start = 0.0
        self.active_track = False
        self.recording = False
        self.photos = 0
        self.center_focus = False
        self.focus_position = 0.0
        self.focus_calibration = g.FocusCalibrationState.DONE
        self.focus_calibrating: str | None = None
        self._focus_cal_end = 0.0
        self.focus_min: int | None = None
        self.focus_max: int | None = None
        self.dial = 0
        self._dial_deadline = 0.0
        self.camera_connected = config.camera_connected
        self.host_device_id: int | None = None
        self.host_version: int | None = None

    # --- time -------------------------------------------------------------------------

    def update(self, now: float) -> list[str]:
        """Advance the model to ``now``; return what happened on the way (for the log).

        Motion is integrated over ``(t, now]``; then every transition due at or before
        ``now`` happens (also when ``now == t``, so zero durations complete at once)."""
        events: list[str] = []
        t0 = self.t
        if now > t0:
            if self._move is not None:
                for axis in AXES:
                    self.joint[axis] = self._move.at(axis, now)
            elif self._dyn.enabled:
                self._dyn.advance(self.joint, t0, now)
            elif self.motion in ("speed", "joystick"):
                dt = max(0.0, min(now, self._velocity_deadline) - t0)
                for axis in AXES:
                    self.joint[axis] += self.velocity[axis] * dt
            if self.dial:
                dt = max(0.0, min(now, self._dial_deadline) - t0)
                rate = self.dial / g.DIAL_FULL_SCALE * self.config.dial_full_scale
                self.focus_position = _clamp(self.focus_position + rate * dt, 0.0, float(g.FOCUS_MAX))
            for axis in self._clamp_to_limits():
                self._dyn.stop_axis(axis)
            self.t = now
        if self._move is not None and now >= self._move.t1:
            for axis in AXES:
                self.joint[axis] = self._move.end[axis]
            self._clamp_to_limits()
            self._move = None
            self.motion = "idle"
            events.append("position move finished")
        elif self.motion in ("speed", "joystick") and now >= self._velocity_deadline:
            what = "speed control" if self.motion == "speed" else "joystick input"
            events.append(f"{what} lapsed {self.config.speed_timeout_s:g} s after the last command (fail-safe)")
            self._stop_velocity()
        if self.dial and now >= self._dial_deadline:
            self.dial = 0
        if self.focus_calibrating == "auto" and now >= self._focus_cal_end:
            self.focus_calibrating = None
            self.focus_calibration = g.FocusCalibrationState.DONE
            self.focus_min, self.focus_max = 0, g.FOCUS_MAX
            events.append("focus motor calibration done")
        if self.autotune_status == g.AutoTuneState.RUNNING and now >= self._autotune_end():
            self.autotune_status = g.AutoTuneState.DONE
            events.append("auto-tune done")
        return events

    def next_event_time(self) -> float | None:
        """When the next state change that :meth:`update` would report is due, if any."""
        times: list[float] = []
        if self._move is not None:
            times.append(self._move.t1)
        elif self.motion in ("speed", "joystick"):
            times.append(self._velocity_deadline)
        if self.dial:
            times.append(self._dial_deadline)
        if self.focus_calibrating == "auto":
            times.append(self._focus_cal_end)
        if self.autotune_status == g.AutoTuneState.RUNNING:
            times.append(self._autotune_end())
        return min(times) if times else None

    def _autotune_end(self) -> float:
        return self._autotune_start + self.config.autotune_duration_s

    def autotune_window(self) -> tuple[float, float]:
        """Start and end time of the current (or last) auto-tune run."""
        return (self._autotune_start, self._autotune_end())

    def _stop_velocity(self) -> None:
        self.velocity = {"yaw": 0.0, "roll": 0.0, "pitch": 0.0}
        self.motion = "idle"

    def _cancel_motion(self) -> None:
        self._move = None
        self._stop_velocity()
        self._dyn.reset()

    def _axis_bounds(self, axis: str) -> tuple[float, float]:
        lim = self.limits
        if axis == "pitch":
            return (-float(lim.pitch_min), float(lim.pitch_max))
        if axis == "roll":
            return (-float(lim.roll_min), float(lim.roll_max))
        if lim.yaw_unlimited:
            return (-math.inf, math.inf)
        return (-float(lim.yaw_min), float(lim.yaw_max))

    def _clamp_to_limits(self) -> list[str]:
        """Clamp the joints into the limits; the axes that were clamped."""
        changed = []
        for axis in AXES:
            lo, hi = self._axis_bounds(axis)
            v = _clamp(self.joint[axis], lo, hi)
            if v != self.joint[axis]:
                self.joint[axis] = v
                changed.append(axis)
        return changed

    # --- derived values ---------------------------------------------------------------

    def attitude(self) -> dict[str, float]:
        return {
            "yaw": wrap180(self.joint["yaw"] + self.handle["yaw"]),
            "roll": self.joint["roll"] + self.handle["roll"],
            "pitch": self.joint["pitch"] + self.handle["pitch"],
        }

    def _noisy(self, values: dict[str, float]) -> dict[str, float]:
        sigma = self.config.noise_deg
        out = {}
        for axis in AXES:
            v = values[axis] + (self._rng.gauss(0.0, sigma) if sigma else 0.0)
            out[axis] = _clamp(round(v, 1), -3276.8, 3276.7)
        return out

    def reported_attitude(self) -> dict[str, float]:
        att = self._noisy(self.attitude())
        att["yaw"] = wrap180(att["yaw"])
        return att

    def reported_joint(self) -> dict[str, float]:
        joint = self._noisy(self.joint)
        if self.config.joint_yaw_reversed:
            joint["yaw"] = -joint["yaw"]  # the sign quirk of some models (docs/protocol.md, 0E/01)
        return joint

    def parameter_push(self) -> g.ParameterPush:
        att, joint, lim, st = self.reported_attitude(), self.reported_joint(), self.limits, self.stiffness
        return g.ParameterPush(
            yaw=att["yaw"],
            roll=att["roll"],
            pitch=att["pitch"],
            joint_yaw=joint["yaw"],
            joint_roll=joint["roll"],
            joint_pitch=joint["pitch"],
            pitch_max=lim.pitch_max,
            pitch_min=lim.pitch_min,
            yaw_max=lim.yaw_max,
            yaw_min=lim.yaw_min,
            roll_max=lim.roll_max,
            roll_min=lim.roll_min,
            pitch_stiffness=st.pitch,
            yaw_stiffness=st.yaw,
            roll_stiffness=st.roll,
        )

    def autotune_push(self, now: float) -> g.AutoTuneStatus:
        status = self.autotune_status
        progress = 0
        if status == g.AutoTuneState.RUNNING:
            d = self.config.autotune_duration_s
            progress = 100 if d <= 0 else min(99, int((now - self._autotune_start) / d * 100))
        elif status == g.AutoTuneState.DONE:
            progress = 100
        return g.AutoTuneStatus(status=status, progress=progress)

    def snapshot(self) -> EmulatorState:
        move = self._move
        return EmulatorState(
            time=self.t,
            attitude=EmuAngles(**self.attitude()),
            joint=EmuAngles(**self.joint),
            handle=EmuAngles(**self.handle),
            motion=self.motion,
            target=None if move is None else EmuAngles(**self._target_attitude(move.end)),
            velocity=EmuAngles(**(self._dyn.speed if self._dyn.enabled else self.velocity)),
            speed_control=self.motion == "speed",
            limits=self.limits,
            stiffness=self.stiffness,
            push_enabled=self.push_enabled,
            motors_on=self.motors_on,
            orientation=self.orientation,
            follow_mode=self.follow_mode,
            selfie=self.selfie,
            user_params=EmulatorState.freeze_params(self.user_params),
            autotune=AutoTuneInfo(self.autotune_status, self.autotune_push(self.t).progress, self.autotune_type),
            active_track=self.active_track,
            recording=self.recording,
            photos=self.photos,
            center_focus=self.center_focus,
            focus=FocusInfo(
                position=round(self.focus_position),
                calibration=self.focus_calibration,
                calibrating=self.focus_calibrating,
                minimum=self.focus_min,
                maximum=self.focus_max,
            ),
            dial=self.dial,
            camera_connected=self.camera_connected,
            host_device_id=self.host_device_id,
            host_version=self.host_version,
        )

    def _target_attitude(self, joint: dict[str, float]) -> dict[str, float]:
        return {
            "yaw": wrap180(joint["yaw"] + self.handle["yaw"]),
            "roll": joint["roll"] + self.handle["roll"],
            "pitch": joint["pitch"] + self.handle["pitch"],
        }

    @property
    def motors_on(self) -> bool:
        value = self.user_params.get(up.MOTOR_FUNCTION, b"\x00")
        return not (value and value[0] & 1)

    # --- outside influences (not protocol commands) ----------------------------------

    def set_handle(self, now: float, yaw: float, roll: float, pitch: float) -> None:
        """The user turns the handle. In lock mode the camera keeps its attitude (the
        joints absorb the turn); in the follow modes the camera yaw follows the handle."""
        self.update(now)
        old = self.attitude()
        new = {"yaw": float(yaw), "roll": float(roll), "pitch": float(pitch)}
        for axis in AXES:
            follows = axis == "yaw" and self.follow_mode in (g.FollowMode.YAW_FOLLOW, g.FollowMode.SPORT)
            if not follows:
                delta = old[axis] - new[axis] - self.joint[axis]
                if axis == "yaw":
                    delta = wrap180(delta)
                self.joint[axis] += delta
        self.handle = new
        self._clamp_to_limits()

    # --- commands ---------------------------------------------------------------------

    def handle_command(self, cmd: Command, now: float) -> tuple[Reply | None, str]:
        """Apply ``cmd`` at ``now``; return its reply (None for commands never answered)
        and a note for the log. Raises :class:`Rejected` for commands the gimbal refuses."""
        self.update(now)
        handler = _HANDLERS.get(type(cmd))
        if handler is None:  # pragma: no cover - every registry codec has a handler
            raise Rejected(ReturnCode.PARSE_ERROR, f"no handler for {type(cmd).__name__}")
        return handler(self, cmd, now)

    def _need_motors(self) -> None:
        if not self.motors_on:
            raise Rejected(ReturnCode.EXECUTION_FAILED, "motors are powered off (user parameter 0x23)")

    def _start_move(self, target_joint: dict[str, float], now: float, duration: float) -> None:
        for axis in AXES:
            lo, hi = self._axis_bounds(axis)
            target_joint[axis] = _clamp(target_joint[axis], lo, hi)
        self._stop_velocity()
        self._dyn.reset()
        if duration <= 0:
            self.joint = dict(target_joint)
            self._move = None
            self.motion = "idle"
            return
        self._move = _Move(dict(self.joint), target_joint, now, now + duration)
        self.motion = "position"

    def _position(self, cmd: g.PositionControl, now: float) -> tuple[Reply | None, str]:
        self._need_motors()
        att = self.attitude()
        target = dict(self.joint)
        moved = []
        for axis in AXES:
            if getattr(cmd, f"ignore_{axis}"):
                continue
            value = float(getattr(cmd, axis))
            if cmd.absolute:
                lo, hi = V25_POSITION_RANGE[axis]
                if not lo <= value <= hi:
                    raise Rejected(
                        ReturnCode.EXECUTION_FAILED, f"{axis} {value:g}° is outside the v2.5 range {lo:g}..{hi:g}°"
                    )
                delta = value - att[axis]
                if axis == "yaw":
                    delta = self._yaw_path(wrap180(delta))
                target[axis] = self.joint[axis] + delta
            else:
                target[axis] = self.joint[axis] + value
            moved.append(axis)
        self._start_move(target, now, cmd.time_for_action)
        if not moved:
            return StatusReply(), "all axes ignored, nothing to do"
        end = self._target_attitude(target)
        how = "absolute" if cmd.absolute else "incremental"
        where = ", ".join(f"{a} {end[a]:.1f}°" for a in moved)
        return StatusReply(), f"{how} move to {where} over {cmd.time_for_action:g} s"

    def _yaw_path(self, delta: float) -> float:
        """The shortest way round, unless the pan limits forbid it: then the way that stays
        inside them (ours: a real gimbal cannot pass its own yaw stop)."""
        lo, hi = self._axis_bounds("yaw")
        j = self.joint["yaw"]
        candidates = [d for d in (delta, delta - 360.0, delta + 360.0) if lo <= j + d <= hi]
        return min(candidates, key=abs) if candidates else delta

    def _speed(self, cmd: g.SpeedControl, now: float) -> tuple[Reply | None, str]:
        if not cmd.take_control:
            was = self.motion == "speed"
            if was:
                self._stop_velocity()
                self._dyn.command(now, {"yaw": 0.0, "roll": 0.0, "pitch": 0.0}, math.inf)
            return StatusReply(), "speed control released" if was else "release (speed control was not active)"
        self._need_motors()
        self._move = None
        self.velocity = {"yaw": cmd.yaw_speed, "roll": cmd.roll_speed, "pitch": cmd.pitch_speed}
        self.motion = "speed"
        self._velocity_deadline = now + self.config.speed_timeout_s
        self._dyn.command(now, self.velocity, self._velocity_deadline)
        return StatusReply(), (
            f"speed yaw {cmd.yaw_speed:g} roll {cmd.roll_speed:g} pitch {cmd.pitch_speed:g} °/s "
            f"for up to {self.config.speed_timeout_s:g} s"
        )

    def _get_angles(self, cmd: g.GetAngles, now: float) -> tuple[Reply | None, str]:
        if cmd.query == g.AngleQuery.ATTITUDE:
            a, dt = self.reported_attitude(), g.AngleType.ATTITUDE
        elif cmd.query == g.AngleQuery.JOINT:
            a, dt = self.reported_joint(), g.AngleType.JOINT
        else:
            return g.AnglesReply(data_type=g.AngleType.NOT_READY), "no-op query: data not ready"
        reply = g.AnglesReply(data_type=dt, yaw=a["yaw"], roll=a["roll"], pitch=a["pitch"])
        return reply, f"{dt.name.lower()} yaw {a['yaw']:.1f} roll {a['roll']:.1f} pitch {a['pitch']:.1f}"

    def _set_limits(self, cmd: g.SetAngleLimits, now: float) -> tuple[Reply | None, str]:
        if not cmd.apply:
            return StatusReply(), "no-op"
        values = {name: getattr(cmd, name) for name in V25_LIMIT_RANGE}
        for name, hi in V25_LIMIT_RANGE.items():
            if values[name] > hi:
                raise Rejected(
                    ReturnCode.EXECUTION_FAILED, f"{name} {values[name]}° is outside the v2.5 range 0..{hi}°"
                )
        self.limits = Limits(**values)
        self._clamp_to_limits()
        if self._move is not None:
            for axis in AXES:
                lo_b, hi_b = self._axis_bounds(axis)
                self._move.end[axis] = _clamp(self._move.end[axis], lo_b, hi_b)
        return StatusReply(), "limits " + " ".join(f"{k} {v}" for k, v in values.items())

    def _get_limits(self, cmd: g.GetAngleLimits, now: float) -> tuple[Reply | None, str]:
        lim = self.limits
        reply = g.AngleLimitsReply(
            pitch_max=lim.pitch_max,
            pitch_min=lim.pitch_min,
            yaw_max=lim.yaw_max,
            yaw_min=lim.yaw_min,
            roll_max=lim.roll_max,
            roll_min=lim.roll_min,
        )
        return reply, "limits read"

    def _set_stiffness(self, cmd: g.SetMotorStiffness, now: float) -> tuple[Reply | None, str]:
        if not cmd.apply:
            return StatusReply(), "no-op"
        self.stiffness = EmuStiffness(pitch=cmd.pitch, roll=cmd.roll, yaw=cmd.yaw)
        return StatusReply(), f"stiffness pitch {cmd.pitch} roll {cmd.roll} yaw {cmd.yaw}"

    def _get_stiffness(self, cmd: g.GetMotorStiffness, now: float) -> tuple[Reply | None, str]:
        st = self.stiffness
        return g.MotorStiffnessReply(pitch=st.pitch, yaw=st.yaw, roll=st.roll), "stiffness read"

    def _set_push(self, cmd: g.SetPush, now: float) -> tuple[Reply | None, str]:
        if cmd.action == g.PushAction.ENABLE:
            self.push_enabled = True
            return StatusReply(), f"parameter push enabled at {self.config.push_rate_hz:g} Hz"
        if cmd.action == g.PushAction.DISABLE:
            self.push_enabled = False
            return StatusReply(), "parameter push disabled"
        return StatusReply(), "no-op"

    def _version(self, cmd: g.ModuleVersion, now: float) -> tuple[Reply | None, str]:
        if cmd.version is not None:
            self.host_device_id, self.host_version = cmd.device_id, cmd.version
            return None, f"host announces device 0x{cmd.device_id:08x} version {g.format_version(cmd.version)}"
        versions = {g.DEVICE_ID_SDK: self.config.sdk_version, g.DEVICE_ID_REMOTE_CONTROLLER: self.config.remote_version}
        version = versions.get(cmd.device_id)
        if version is None:
            raise Rejected(ReturnCode.EXECUTION_FAILED, f"no module with device ID 0x{cmd.device_id:08x}")
        reply = g.ModuleVersionReply(device_id=cmd.device_id, version=int(version))
        return reply, f"device 0x{cmd.device_id:08x} version {g.format_version(int(version))}"

    def _joystick(self, cmd: g.JoystickControl, now: float) -> tuple[Reply | None, str]:
        if not self.motors_on:
            return None, "joystick ignored: motors are powered off"
        if self.motion == "speed":
            return None, "joystick ignored: speed control has taken over"
        scale = self.config.joystick_full_scale_dps / g.JOYSTICK_FULL_SCALE
        self._move = None
        self.velocity = {
            "yaw": cmd.yaw_speed * scale,
            "roll": cmd.roll_speed * scale,
            "pitch": cmd.pitch_speed * scale,
        }
        self.motion = "joystick"
        self._velocity_deadline = now + self.config.speed_timeout_s
        self._dyn.command(now, self.velocity, self._velocity_deadline)
        v = self.velocity
        return None, f"joystick: yaw {v['yaw']:.1f} roll {v['roll']:.1f} pitch {v['pitch']:.1f} °/s"

    def _dial(self, cmd: g.DialControl, now: float) -> tuple[Reply | None, str]:
        self.dial = cmd.dial_speed
        self._dial_deadline = now + self.config.speed_timeout_s
        return None, f"dial {cmd.dial_speed} (turns the focus motor)"

    def _get_params(self, cmd: up.GetUserParams, now: float) -> tuple[Reply | None, str]:
        params = [up.parse_param(i, self.user_params[i]) for i in cmd.ids if i in self.user_params]
        if len(up.encode_tlvs(params)) > 200:
            raise Rejected(ReturnCode.EXECUTION_FAILED, "the requested parameters do not fit in one reply (200 bytes)")
        missing = [i for i in cmd.ids if i not in self.user_params]
        note = "read " + (", ".join(f"0x{p.id:02x}={p.value.hex()}" for p in params) or "nothing")
        if missing:
            note += " (unknown: " + ", ".join(f"0x{i:02x}" for i in missing) + ")"
        return up.UserParamsReply(params=params), note

    def _set_params(self, cmd: up.SetUserParams, now: float) -> tuple[Reply | None, str]:
        for p in cmd.params:
            value = p.value
            if p.id in (up.PARAM_TABLE, up.FOLLOW_FUNCTION, up.MOTOR_FUNCTION) and len(value) != 1:
                raise Rejected(ReturnCode.PARSE_ERROR, f"parameter 0x{p.id:02x} must be 1 byte, got {len(value)}")
            if p.id == up.PARAM_TABLE and value[0] > 2:
                raise Rejected(ReturnCode.EXECUTION_FAILED, f"parameter table {value[0]} is not 0, 1 or 2")
            if p.id == up.FOLLOW_FUNCTION and (value[0] >> 3) & 7 > 3:
                raise Rejected(
                    ReturnCode.EXECUTION_FAILED, f"follow function roll mode {(value[0] >> 3) & 7} is not 0..3"
                )
        was_on = self.motors_on
        for p in cmd.params:
            self.user_params[p.id] = bytes(p.value)
        if was_on and not self.motors_on:
            self._cancel_motion()
        written = [up.parse_param(p.id, self.user_params[p.id]) for p in cmd.params]
        note = "wrote " + ", ".join(f"0x{p.id:02x}={p.value.hex()}" for p in written)
        if was_on != self.motors_on:
            note += "; motors " + ("on" if self.motors_on else "off (asleep)")
        return up.UserParamsReply(params=written), note

    def _operating_mode(self, cmd: g.SetOperatingMode, now: float) -> tuple[Reply | None, str]:
        o = g.Orientation
        if cmd.orientation == o.NONE:
            return StatusReply(), "orientation unchanged"
        if cmd.orientation == o.TOGGLE:
            portrait = self.orientation in (o.PORTRAIT_90, o.PORTRAIT_MINUS_90)
            self.orientation = o.LANDSCAPE if portrait else o.PORTRAIT_90
        elif cmd.orientation == o.DEFAULT:
            self.orientation = o.LANDSCAPE
        else:
            self.orientation = cmd.orientation
        return StatusReply(), f"orientation {self.orientation.name.lower()}"

    def _recenter(self, cmd: g.RecenterSelfieFollow, now: float) -> tuple[Reply | None, str]:
        if cmd.mode != g.FollowMode.UNCHANGED:
            self.follow_mode = cmd.mode
            return StatusReply(), f"follow mode {cmd.mode.name.lower()}"
        self._need_motors()
        duration = self.config.recenter_time_s
        if cmd.action == g.ModeAction.RECENTER:
            self.selfie = False
            self._start_move({"yaw": 0.0, "roll": 0.0, "pitch": 0.0}, now, duration)
            return StatusReply(), f"recenter over {duration:g} s"
        # Selfie: turn the camera round to face the user (and back on a second selfie).
        self.selfie = not self.selfie
        base = round(self.joint["yaw"] / 360.0) * 360.0
        yaw = base + (180.0 if self.selfie else 0.0)
        self._start_move({"yaw": yaw, "roll": 0.0, "pitch": 0.0}, now, duration)
        return StatusReply(), f"selfie {'on' if self.selfie else 'off'} over {duration:g} s"

    def _autotune(self, cmd: g.AutoTune, now: float) -> tuple[Reply | None, str]:
        if cmd.start:
            if self.autotune_status == g.AutoTuneState.RUNNING:
                raise Rejected(ReturnCode.EXECUTION_FAILED, "auto-tune is already running")
            self._need_motors()
            self.autotune_status = g.AutoTuneState.RUNNING
            self.autotune_type = cmd.tune_type
            self._autotune_start = now
            if self.config.autotune_duration_s <= 0:
                self.autotune_status = g.AutoTuneState.DONE
            return (
                StatusReply(),
                f"auto-tune ({cmd.tune_type.name.lower()}) started, {self.config.autotune_duration_s:g} s",
            )
        if self.autotune_status != g.AutoTuneState.RUNNING:
            return StatusReply(), "auto-tune stop (was not running)"
        self.autotune_status = g.AutoTuneState.NONE
        return StatusReply(), "auto-tune stopped"

    def _active_track(self, cmd: g.ActiveTrack, now: float) -> tuple[Reply | None, str]:
        self.active_track = not self.active_track
        return StatusReply(), f"ActiveTrack {'on' if self.active_track else 'off'}"

    def _focus_set(self, cmd: g.FocusSetPosition, now: float) -> tuple[Reply | None, str]:
        if self.focus_calibrating == "auto":
            return None, "focus position ignored: automatic calibration running"
        if self.focus_calibration != g.FocusCalibrationState.DONE and self.focus_calibrating is None:
            return None, "focus position ignored: motor not calibrated"
        self.focus_position = float(cmd.position)
        return None, f"focus position {cmd.position}"

    def _focus_calibrate(self, cmd: g.FocusCalibrate, now: float) -> tuple[Reply | None, str]:
        op, fc = cmd.operation, g.FocusCalibration
        result = g.FocusResult.OK
        note: str
        if op == fc.NONE:
            note = "focus calibration: no-op"
        elif op == fc.AUTO:
            self.focus_calibrating = "auto"
            self.focus_calibration = g.FocusCalibrationState.CALIBRATING
            self._focus_cal_end = now + self.config.focus_calibration_s
            note = f"focus automatic calibration started ({self.config.focus_calibration_s:g} s)"
            if self.config.focus_calibration_s <= 0:
                self.update(now)
        elif op == fc.MANUAL:
            self.focus_calibrating = "manual"
            self.focus_calibration = g.FocusCalibrationState.CALIBRATING
            self.focus_min = self.focus_max = None
            note = "focus manual calibration started"
        elif op in (fc.SET_MIN, fc.SET_MAX):
            which = "minimum" if op == fc.SET_MIN else "maximum"
            if self.focus_calibrating != "manual":
                result = g.FocusResult.FAILED
                note = f"focus set {which} failed: no manual calibration running"
            else:
                pos = round(self.focus_position)
                if op == fc.SET_MIN:
                    self.focus_min = pos
                else:
                    self.focus_max = pos
                note = f"focus {which} set at {pos}"
        else:  # STOP
            if self.focus_calibrating == "manual" and self.focus_min is not None and self.focus_max is not None:
                self.focus_calibration = g.FocusCalibrationState.DONE
                note = f"focus manual calibration done ({self.focus_min}..{self.focus_max})"
            elif self.focus_calibrating is not None:
                self.focus_calibration = g.FocusCalibrationState.NONE
                note = "focus calibration stopped before it completed: motor not calibrated"
            else:
                note = "focus calibration stop (none running)"
            self.focus_calibrating = None
        reply = g.FocusCalibrateReply(motor_type=self.config.focus_motor_type, result=result)
        return reply, note

    def _focus_get(self, cmd: g.FocusGetPosition, now: float) -> tuple[Reply | None, str]:
        pos = round(self.focus_position)
        reply = g.FocusPositionReply(
            motor_type=self.config.focus_motor_type, calibration=self.focus_calibration, position=pos
        )
        return reply, f"focus at {pos} ({self.focus_calibration.name.lower()})"

    def _need_camera(self) -> None:
        if not self.camera_connected:
            raise Rejected(ReturnCode.EXECUTION_FAILED, "no camera connected")

    def _camera(self, cmd: cam.CameraControl, now: float) -> tuple[Reply | None, str]:
        self._need_camera()
        c = cam.CameraCommand
        if cmd.command == c.SHUTTER:
            self.photos += 1
            note = f"shutter: photo {self.photos}"
        elif cmd.command == c.STOP_SHUTTER:
            note = "shutter released"
        elif cmd.command == c.START_RECORDING:
            note = "recording started" if not self.recording else "recording (already)"
            self.recording = True
        elif cmd.command == c.STOP_RECORDING:
            note = "recording stopped" if self.recording else "not recording (already)"
            self.recording = False
        elif cmd.command == c.CENTER_FOCUS:
            self.center_focus = True
            note = "centre focus"
        else:
            self.center_focus = False
            note = "end centre focus"
        return StatusReply(), note

    def _camera_status(self, cmd: cam.GetCameraStatus, now: float) -> tuple[Reply | None, str]:
        self._need_camera()
        state = cam.RecordingState.RECORDING if self.recording else cam.RecordingState.NOT_RECORDING
        return cam.CameraStatusReply(status=state), state.name.lower()

    def reconfigure(self, config: EmulatorConfig) -> None:
        """Take new settings (the current motion and state are kept)."""
        self.config = config
        self.camera_connected = config.camera_connected
        self._dyn.accel = config.accel_limit_dps2 if config.accel_limit_dps2 > 0 else math.inf
        self._dyn.lag = config.response_lag_s


_Handler = Callable[[GimbalModel, object, float], "tuple[Reply | None, str]"]

_HANDLERS: dict[type, _Handler] = {
    g.PositionControl: GimbalModel._position,  # type: ignore[dict-item]
    g.SpeedControl: GimbalModel._speed,  # type: ignore[dict-item]
    g.GetAngles: GimbalModel._get_angles,  # type: ignore[dict-item]
    g.SetAngleLimits: GimbalModel._set_limits,  # type: ignore[dict-item]
    g.GetAngleLimits: GimbalModel._get_limits,  # type: ignore[dict-item]
    g.SetMotorStiffness: GimbalModel._set_stiffness,  # type: ignore[dict-item]
    g.GetMotorStiffness: GimbalModel._get_stiffness,  # type: ignore[dict-item]
    g.SetPush: GimbalModel._set_push,  # type: ignore[dict-item]
    g.ModuleVersion: GimbalModel._version,  # type: ignore[dict-item]
    g.JoystickControl: GimbalModel._joystick,  # type: ignore[dict-item]
    g.DialControl: GimbalModel._dial,  # type: ignore[dict-item]
    up.GetUserParams: GimbalModel._get_params,  # type: ignore[dict-item]
    up.SetUserParams: GimbalModel._set_params,  # type: ignore[dict-item]
    g.SetOperatingMode: GimbalModel._operating_mode,  # type: ignore[dict-item]
    g.RecenterSelfieFollow: GimbalModel._recenter,  # type: ignore[dict-item]
    g.AutoTune: GimbalModel._autotune,  # type: ignore[dict-item]
    g.ActiveTrack: GimbalModel._active_track,  # type: ignore[dict-item]
    g.FocusSetPosition: GimbalModel._focus_set,  # type: ignore[dict-item]
    g.FocusCalibrate: GimbalModel._focus_calibrate,  # type: ignore[dict-item]
    g.FocusGetPosition: GimbalModel._focus_get,  # type: ignore[dict-item]
    cam.CameraControl: GimbalModel._camera,  # type: ignore[dict-item]
    cam.GetCameraStatus: GimbalModel._camera_status,  # type: ignore[dict-item]
}
