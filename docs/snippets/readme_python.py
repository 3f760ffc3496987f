import time

from djir import SyncGimbal

with SyncGimbal.connect(interface="socketcan", channel="can0") as g:
    print("firmware", g.version, "reply layout", g.reply_layout)
    g.move_to(yaw=30, pitch=-10, duration=2, wait=True)
    print("attitude", g.get_attitude())
    with g.speed_stream() as speed:  # re-sent at 20 Hz, released on exit
        speed.set(yaw=20)
        time.sleep(1)
    g.recenter()
