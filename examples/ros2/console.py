"""A console for every djir gimbal on a DDS domain: find them, show them, move each one.

Run one ``djir ros2 --sim --namespace /rig/a`` (and /rig/b, ... on any hosts of the
domain), then this script. It lists the gimbals it discovers, pans each one to 20 degrees
and back with a short speed stream, and prints their attitude. Needs ``djir[ros2]``.
"""

from __future__ import annotations

import sys
import time

from djir.ros2 import Remote, discover

found = discover(timeout=3.0)
if not found:
    sys.exit("no djir gimbals found on this DDS domain (is `djir ros2` running, same ROS_DOMAIN_ID?)")
print("found", ", ".join(found))

remotes = [Remote(ns) for ns in found]
try:
    for r in remotes:
        if not r.wait_ready(timeout=5.0):
            sys.exit(f"{r.namespace}: no joint states within 5 s")
    for r in remotes:
        r.move_to(yaw=20.0, pitch=-5.0)  # absolute, degrees; the node moves over its --move-time
    time.sleep(1.6)
    for r in remotes:
        with r.speed_stream() as speed:  # re-sent at 20 Hz, zero on exit; the node's deadman backs it up
            speed.set(yaw=-15.0)
            time.sleep(0.5)
    for r in remotes:
        r.wait_update(timeout=1.0)
        a = r.state.attitude
        assert a is not None
        print(f"{r.namespace}: yaw {a.yaw:6.1f}  roll {a.roll:5.1f}  pitch {a.pitch:6.1f}")
finally:
    for r in remotes:
        r.close()
