"""docs/motion.md: the motion API (runs against the emulator in the docs test)."""

import asyncio
import tempfile
from pathlib import Path

from djir import Gimbal
from djir.motion import MotionLimits, Pose, PresetStore, Sequence, execute, goto_preset, plan
from djir.motion.lapse import panorama_poses, shoot, timelapse_poses
from djir.motion.record import record


async def main() -> None:
    seq = Sequence.from_dict(
        {
            "keyframes": [
                {"t": 0, "yaw": 0, "pitch": 0},
                {"t": 2, "yaw": 30, "pitch": -10, "ease": "spline"},
                {"t": 4, "yaw": 0, "pitch": 0, "ease": "spline", "shutter": True},
            ]
        }
    )
    print(plan(seq).sample(1.0))  # pure: no gimbal needed

    async with Gimbal.connect("socketcan", "can0") as g:
        limits = await MotionLimits.from_gimbal(g)  # adds the gimbal's angle limits
        p = plan(seq, limits)  # PlanLimitError (keyframe + axis) before anything moves

        def show(event):
            if event.kind in ("keyframe", "action", "done"):
                print(event.kind, event.keyframe, event.action, f"{event.error:.2f}°")

        result = await execute(g, p, on_progress=show)  # releases control on every exit path
        print(f"rms {result.rms_error:.2f}°, end {result.end_error:.2f}°")

        async with execute(g, p) as run:  # or iterate the events; leaving the block stops it
            async for event in run:
                if event.kind == "keyframe" and event.keyframe == 1:
                    break  # stopped and released here

        store = PresetStore(Path(tempfile.mkdtemp()) / "presets.json")  # default: the config dir
        store.save("door", Pose(yaw=30, pitch=-5))
        await goto_preset(g, store, "door", time=1.0, wait=True)

        shots = timelapse_poses([Pose(-10, 0), Pose(10, -5)], 4)
        await shoot(g, shots, interval=0.5, settle=0.2)  # settle verified from the attitude
        await shoot(g, panorama_poses(1, 2, fov_h=60, fov_v=40), settle=0.2)

        take = await record(g, 1.0, rate_hz=20)  # a recording is a sequence
        await execute(g, plan(take))


asyncio.run(main())
