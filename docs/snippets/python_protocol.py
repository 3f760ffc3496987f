from djir.protocol import (
    GIMBAL_TX_ID,
    AnglesReply,
    FrameReceiver,
    Packet,
    ParameterPush,
    command_packet,
    decode,
    reply_packet,
    segment,
    spec,
)

# What a host receives: gimbal frames on 0x222, with another node's frame in between.
frames = [(GIMBAL_TX_ID, f) for f in segment(reply_packet(0x0E, 0x02, AnglesReply(yaw=12.5), 7).encode())]
frames.insert(2, (0x426, bytes(8)))
frames += [(GIMBAL_TX_ID, f) for f in segment(command_packet(ParameterPush(pitch=-3.0), 8, 0x00).encode())]

rx = FrameReceiver()  # listens on 0x222
for event in rx.feed_frames(frames):  # a whole batch per call: the fast path
    if isinstance(event, Packet):
        print(decode(event).message)
print("foreign frames:", rx.foreign_frames)

# Each field's range in real units, from the declaration the codecs are generated from.
for f in spec.field_info("SpeedControl"):
    print(f.name, f.kind, f.lo, f.hi, f.unit, f.default)
