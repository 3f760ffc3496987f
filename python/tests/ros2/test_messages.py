"""The DDS side of the ROS 2 mapping: type names, topic names, CDR bytes, units and axes."""

from __future__ import annotations

import math
import struct

import pytest
from hypothesis import given
from hypothesis import strategies as st

from djir.ros2 import frames
from djir.ros2.dds import cyclonedds_config, domain_id
from djir.ros2.msg import (
    Empty,
    Header,
    JointState,
    String,
    Time,
    Vector3,
    Vector3Stamped,
    normalize_namespace,
    topic_name,
)


def test_type_names_follow_the_ros2_rule() -> None:
    assert JointState.__idl_typename__ == "sensor_msgs::msg::dds_::JointState_"
    assert Vector3Stamped.__idl_typename__ == "geometry_msgs::msg::dds_::Vector3Stamped_"
    assert Vector3.__idl_typename__ == "geometry_msgs::msg::dds_::Vector3_"
    assert String.__idl_typename__ == "std_msgs::msg::dds_::String_"
    assert Empty.__idl_typename__ == "std_msgs::msg::dds_::Empty_"
    assert Header.__idl_typename__ == "std_msgs::msg::dds_::Header_"
    assert Time.__idl_typename__ == "builtin_interfaces::msg::dds_::Time_"


@pytest.mark.parametrize(
    ("ns", "name", "topic"),
    [
        ("/", "joint_states", "rt/joint_states"),
        ("", "status", "rt/status"),
        ("/rig/a", "cmd/rate", "rt/rig/a/cmd/rate"),
        ("rig/a/", "attitude", "rt/rig/a/attitude"),
    ],
)
def test_topic_names_follow_the_ros2_rule(ns: str, name: str, topic: str) -> None:
    assert topic_name(ns, name) == topic


@pytest.mark.parametrize("bad", ["/1a", "/a b", "/a__b", "/é", "/a-b"])
def test_invalid_namespaces_are_refused_naming_the_token(bad: str) -> None:
    with pytest.raises(ValueError, match="not a valid ROS 2 name token"):
        normalize_namespace(bad)


def _cdr_string(s: str, offset: int) -> tuple[bytes, int]:
    raw = s.encode() + b"\0"
    pad = (-offset) % 4
    out = b"\0" * pad + struct.pack("<I", len(raw)) + raw
    return out, offset + len(out)


def test_vector3stamped_cdr_bytes_are_what_ros2_sends() -> None:
    """XCDR1 little endian, as rmw_cyclonedds_cpp writes it: encapsulation 00 01 00 00, then
    the fields with natural alignment counted from the end of the encapsulation header."""
    m = Vector3Stamped(Header(Time(sec=7, nanosec=500), "gimbal"), Vector3(1.5, -2.0, 0.25))
    body = struct.pack("<iI", 7, 500)
    s, off = _cdr_string("gimbal", len(body))
    body += s
    body += b"\0" * ((-off) % 8) + struct.pack("<ddd", 1.5, -2.0, 0.25)
    assert m.serialize() == b"\x00\x01\x00\x00" + body
    assert Vector3Stamped.deserialize(b"\x00\x01\x00\x00" + body) == m


def test_joint_state_cdr_bytes_are_what_ros2_sends() -> None:
    m = JointState(Header(Time(1, 2), "g"), ["yaw", "roll"], [0.5, -0.25], [], [])
    body = struct.pack("<iI", 1, 2)
    s, off = _cdr_string("g", len(body))
    body += s
    body += b"\0" * ((-off) % 4) + struct.pack("<I", 2)
    off = len(body)
    for name in ("yaw", "roll"):
        s, off = _cdr_string(name, off)
        body += s
    body += b"\0" * ((-len(body)) % 4) + struct.pack("<I", 2)
    body += b"\0" * ((-len(body)) % 8) + struct.pack("<dd", 0.5, -0.25)
    body += struct.pack("<I", 0) + struct.pack("<I", 0)
    assert m.serialize() == b"\x00\x01\x00\x00" + body


def test_empty_has_the_rosidl_placeholder_member() -> None:
    assert Empty().serialize() == b"\x00\x01\x00\x00\x00"


def test_time_from_seconds() -> None:
    t = Time.from_seconds(1700000000.25)
    assert (t.sec, t.nanosec) == (1700000000, 250000000)
    assert t.to_seconds() == pytest.approx(1700000000.25)


def test_rep103_signs() -> None:
    """Yaw right (djir +) is ROS -z; pitch up (djir +) is ROS -y; roll right-down is ROS +x."""
    v = frames.to_rep103(yaw=90.0, roll=0.0, pitch=0.0)
    assert v.z == pytest.approx(-math.pi / 2) and v.x == 0 and v.y == 0
    v = frames.to_rep103(yaw=0.0, roll=0.0, pitch=30.0)
    assert v.y == pytest.approx(-math.radians(30))
    v = frames.to_rep103(yaw=0.0, roll=10.0, pitch=0.0)
    assert v.x == pytest.approx(math.radians(10))
    assert frames.joint_positions(10.0, 20.0, 30.0) == pytest.approx(
        [-math.radians(10), math.radians(20), -math.radians(30)]
    )


angle = st.floats(min_value=-720, max_value=720, allow_nan=False)


@given(angle, angle, angle)
def test_rep103_round_trip(yaw: float, roll: float, pitch: float) -> None:
    back = frames.from_rep103(*frames.to_rep103(yaw, roll, pitch))
    assert back == pytest.approx((yaw, roll, pitch), abs=1e-9)


def test_domain_id_from_argument_environment_or_zero(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROS_DOMAIN_ID", raising=False)
    assert domain_id() == 0
    monkeypatch.setenv("ROS_DOMAIN_ID", "42")
    assert domain_id() == 42
    assert domain_id(7) == 7
    monkeypatch.setenv("ROS_DOMAIN_ID", "x")
    with pytest.raises(ValueError, match="ROS_DOMAIN_ID='x'"):
        domain_id()
    for bad in (-1, 233, True, 1.5):
        with pytest.raises(ValueError, match=r"outside 0\.\.232"):
            domain_id(bad)  # type: ignore[arg-type]


def test_loopback_config() -> None:
    xml = cyclonedds_config("lo", ["127.0.0.1"])
    assert '<NetworkInterface name="lo"/>' in xml
    assert "<AllowMulticast>false</AllowMulticast>" in xml
    assert '<Peer address="127.0.0.1"/>' in xml
    assert '<NetworkInterface address="127.0.0.1"/>' in cyclonedds_config("127.0.0.1")
    assert "AllowMulticast" not in cyclonedds_config("lo")
