"""A small scripted gimbal for the transaction-layer tests (no emulator needed).

It listens on 0x223 of a python-can virtual channel in a thread and answers each command
with a reply built by ``respond`` (or by the default table below), in either layout. Tests
script faults by overriding ``respond`` or by sending raw frames with :meth:`send_raw`.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

import can

from djir.protocol import (
    AngleLimitsReply,
    AnglesReply,
    AngleType,
    FrameReceiver,
    GetAngles,
    ModuleVersionReply,
    MotorStiffnessReply,
    Packet,
    ReplyLayout,
    decode,
    reply_packet,
    segment,
)
from djir.protocol.commands import Command, Reply, StatusReply

Responder = Callable[[Command, Packet], "list[Packet] | None"]


def default_reply(cmd: Command) -> Reply | None:
    name = cmd.NAME
    if name == "module_version":
        return ModuleVersionReply(device_id=1, version=0x01020304)
    if name == "get_angles":
        assert isinstance(cmd, GetAngles)
        t = AngleType.JOINT if cmd.query == 2 else AngleType.ATTITUDE
        return AnglesReply(data_type=t, yaw=10.5, roll=-2.0, pitch=3.3)
    if name == "get_angle_limits":
        return AngleLimitsReply(pitch_max=100, pitch_min=50, yaw_max=170, yaw_min=160, roll_max=30, roll_min=25)
    if name == "get_motor_stiffness":
        return MotorStiffnessReply(pitch=40, yaw=50, roll=60)
    if not cmd.expects_reply():
        return None
    return StatusReply()


class ScriptedPeer:
    def __init__(self, channel: str, layout: ReplyLayout = ReplyLayout.LATEST) -> None:
        self.channel = channel
        self.bus = can.Bus(interface="virtual", channel=channel)
        self.layout = layout
        self.received: list[tuple[Command, Packet]] = []
        self.respond: Responder | None = None
        self._rx = FrameReceiver(0x223)
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._run, name="scripted-peer", daemon=True)
        self._thread.start()

    def reply_for(self, cmd: Command, packet: Packet, reply: Reply | None = None, seq: int | None = None) -> Packet:
        reply = reply if reply is not None else default_reply(cmd)
        assert reply is not None
        return reply_packet(cmd.CMD_SET, cmd.CMD_ID, reply, packet.seq if seq is None else seq, self.layout)

    def send_packet(self, packet: Packet) -> None:
        self.send_raw(packet.encode())

    def send_raw(self, raw: bytes, can_id: int = 0x222) -> None:
        with self._lock:
            for chunk in segment(raw):
                self.bus.send(can.Message(arbitration_id=can_id, data=chunk, is_extended_id=False))

    def _run(self) -> None:
        while not self._stop.is_set():
            msg = self.bus.recv(timeout=0.02)
            if msg is None:
                continue
            for item in self._rx.feed_frame(msg.arbitration_id, msg.data):
                if not isinstance(item, Packet):
                    continue
                d = decode(item)
                if not isinstance(d.message, Command):
                    continue
                self.received.append((d.message, item))
                if self.respond is not None:
                    out = self.respond(d.message, item)
                else:
                    out = (
                        [self.reply_for(d.message, item)] if item.cmd_type & 0x1F and d.message.expects_reply() else []
                    )
                for p in out or []:
                    self.send_packet(p)

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=2)
        self.bus.shutdown()

    def __enter__(self) -> ScriptedPeer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
