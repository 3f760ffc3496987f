"""Drive the gimbal over the WebSocket: telemetry at 10 Hz, then hold a yaw speed for 1 s.

Speed commands expire after 250 ms (the deadman), so a client re-sends them while it wants
motion, here at 20 Hz, and sends {"type": "stop"} when done. DJIR_URL: the server's URL.
"""

import asyncio
import json
import os

import websockets


async def main() -> None:
    url = os.environ.get("DJIR_URL", "http://127.0.0.1:8042/")
    async with websockets.connect("ws" + url[4:] + "api/ws?rate=10&client=example") as ws:
        hello = json.loads(await ws.recv())
        print("connected as", hello["surface"], "deadman", hello["deadman_s"], "s")
        for _ in range(3):
            t = json.loads(await ws.recv())
            print("yaw", t["attitude"]["yaw"], "pitch", t["attitude"]["pitch"], "owner", t["owner"])
        for _ in range(20):  # 1 s at 20 Hz
            await ws.send(json.dumps({"type": "speed", "yaw": 20, "pitch": 0, "roll": 0}))
            await asyncio.sleep(0.05)
        await ws.send(json.dumps({"type": "stop"}))
        await ws.send(json.dumps({"type": "telemetry", "rate": 0}))  # no more telemetry


asyncio.run(main())
