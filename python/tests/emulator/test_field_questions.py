"""The emulator plays both answers to the protocol's open field questions
(docs/protocol.md): silence on 0E/0F and 0E/11, and the other axis order of legacy 0E/02
replies."""

from __future__ import annotations

import pytest

from djir.emulator import Emulator, EmulatorConfig, HostLink, HostTimeout
from djir.errors import FieldRangeError
from djir.protocol.commands import gimbal as g
from djir.protocol.commands._base import Reply
from djir.protocol.message import ReplyLayout


@pytest.mark.parametrize("silent", [False, True])
def test_silent_autotune_track_never_answers_but_still_acts(emulator: Emulator, host: HostLink, silent: bool) -> None:
    emulator.configure(silent_autotune_track=silent)
    for cmd in (g.ActiveTrack(g.TrackAction.TOGGLE), g.AutoTune(start=True)):
        seq = host.send(cmd)
        if silent:
            with pytest.raises(HostTimeout):
                host.wait_reply(seq, timeout=0.1)
        else:
            reply = host.wait_reply(seq, timeout=1.0).message
            assert isinstance(reply, Reply) and reply.ok
    state = emulator.state
    assert state.active_track and state.autotune.status == g.AutoTuneState.RUNNING
    host.poll(0.05)
    assert host.pushes(g.AutoTuneStatus)  # progress is pushed either way
    assert emulator.stats.no_reply == (2 if silent else 0)
    # Other commands are answered as usual.
    assert isinstance(host.request(g.GetAngleLimits()), g.AngleLimitsReply)


@pytest.mark.parametrize("layout", ["legacy", "latest"])
def test_legacy_angle_order_quirk_swaps_roll_and_pitch_in_legacy_replies_only(
    emulator: Emulator, host: HostLink, layout: str
) -> None:
    emulator.configure(layout=layout, legacy_angle_order="yaw_pitch_roll")
    host.request(g.PositionControl(yaw=10.0, roll=5.0, pitch=-20.0, time_for_action=0.0))
    reply = host.request(g.GetAngles(g.AngleQuery.ATTITUDE))
    assert isinstance(reply, g.AnglesReply)
    decoded = (reply.yaw, reply.roll, reply.pitch)  # read in the document's order
    if ReplyLayout(layout) is ReplyLayout.LEGACY:
        assert decoded == pytest.approx((10.0, -20.0, 5.0))
    else:
        assert decoded == pytest.approx((10.0, 5.0, -20.0))
    state = emulator.state.attitude
    assert (state.roll, state.pitch) == pytest.approx((5.0, -20.0))  # the model is unchanged


def test_new_settings_are_validated() -> None:
    with pytest.raises(FieldRangeError, match="legacy_angle_order"):
        EmulatorConfig(legacy_angle_order="roll_first")
    with pytest.raises(FieldRangeError, match="silent_autotune_track"):
        EmulatorConfig(silent_autotune_track="yes")  # type: ignore[arg-type]
