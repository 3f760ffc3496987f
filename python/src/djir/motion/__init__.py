"""Motion programming: presets, keyframe sequences, timelapse, panoramas, record/replay.

Layers: :mod:`~djir.motion.sequence` (the file format and its schema check),
:mod:`~djir.motion.planner` (pure functions of time: no bus, no clock),
:mod:`~djir.motion.executor` (drives a :class:`djir.Gimbal`), and on top of them
:mod:`~djir.motion.presets`, :mod:`~djir.motion.lapse` (timelapse, panorama) and
:mod:`~djir.motion.record`. ``docs/motion.md`` is the user's guide.

Stable API (other parts of djir, e.g. ``djir serve``, build on these names)::

    from djir.motion import Pose, PresetStore, Sequence, plan, execute

    Pose(yaw=30, pitch=-10, roll=None)          # degrees; any axis may be None
    store = PresetStore(path=None)              # default: presets.json in the platform config
                                                # dir (~/.config/djir/ on Linux; $DJIR_PRESETS
                                                # overrides); atomic writes
    store.save("door", pose); store.get("door") -> Pose   # PresetNotFoundError (a KeyError)
    store.list() -> dict[str, Pose]; store.delete("door")   # naming the preset

    seq = Sequence.load(path)  /  Sequence.from_dict(d)     # MotionFileError: line, keyframe, field
    p = plan(seq, limits=MotionLimits(), stretch=False)     # pure; PlanLimitError names keyframe+axis
    p.sample(t) -> PlanSample(t, pose, velocity, focus); p.duration
    limits = await MotionLimits.from_gimbal(g)              # adds the gimbal's angle limits (0E/04)

    result = await execute(g, p, on_progress=callback)      # -> ExecutionResult
    async with execute(g, p) as run:                        # or iterate the Progress events;
        async for event in run: ...                         # leaving the block stops the move
    # every exit path (end, exception, cancellation) sends zero speed and releases control

    await goto_preset(g, store, "door", time=2.0)
"""

from __future__ import annotations

from .executor import (
    Execution,
    ExecutionResult,
    LoopTime,
    MotionAbortedError,
    Progress,
    Timebase,
    VirtualTime,
    execute,
    move_to_pose,
    release,
)
from .planner import AxisLimits, MotionLimits, Plan, PlanLimitError, PlanSample, plan
from .pose import AXES, Pose, wrap180
from .presets import PresetFileError, PresetNotFoundError, PresetStore, default_presets_path
from .sequence import EASES, FORMAT_VERSION, Keyframe, MotionFileError, Sequence

__all__ = [
    "AXES",
    "AxisLimits",
    "EASES",
    "Execution",
    "ExecutionResult",
    "FORMAT_VERSION",
    "Keyframe",
    "LoopTime",
    "MotionAbortedError",
    "MotionFileError",
    "MotionLimits",
    "Plan",
    "PlanLimitError",
    "PlanSample",
    "Pose",
    "PresetFileError",
    "PresetNotFoundError",
    "PresetStore",
    "Progress",
    "Sequence",
    "Timebase",
    "VirtualTime",
    "current_pose",
    "default_presets_path",
    "execute",
    "goto_preset",
    "move_to_pose",
    "plan",
    "release",
    "wrap180",
]


async def current_pose(gimbal: object) -> Pose:
    """The gimbal's attitude now as a :class:`Pose` (yaw, pitch, roll)."""
    a = await gimbal.get_attitude()  # type: ignore[attr-defined]
    return Pose(a.yaw, a.pitch, a.roll)


async def goto_preset(gimbal: object, store: PresetStore, name: str, *, time: float = 2.0, wait: bool = False) -> Pose:
    """Move to preset ``name`` over ``time`` seconds (0E/00 position control, 0..25.5 s);
    returns the preset. Raises :class:`PresetNotFoundError` before anything moves."""
    pose = store.get(name)
    yaw = None if pose.yaw is None else wrap180(pose.yaw)
    await gimbal.move_to(yaw, pose.roll, pose.pitch, duration=time, wait=wait)  # type: ignore[attr-defined]
    return pose
