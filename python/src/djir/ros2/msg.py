"""ROS 2 message types as DDS types, so ``ros2 topic echo`` on a ROS 2 machine reads them.

ROS 2 maps an interface ``pkg/msg/Type`` to the DDS type ``pkg::msg::dds_::Type_`` and a
topic ``/ns/name`` to the DDS topic ``rt/ns/name`` (the ``rt`` prefix marks ROS topics;
rmw_cyclonedds_cpp and rmw_fastrtps both follow it). The fields below are in the order
and with the IDL types of the ROS 2 message definitions (``rosidl`` generates the same
layout), so the CDR bytes on the wire are identical to what a ROS 2 node sends.

Sources: the ROS 2 message definitions in ``common_interfaces`` (sensor_msgs/JointState,
geometry_msgs/Vector3, Vector3Stamped, std_msgs/Header, String, Empty) and
``rcl_interfaces`` (builtin_interfaces/Time); the ``rt/`` topic prefix and ``dds_``
type-name rule from ROS 2's "Topic and Service name mapping to DDS" design article.
"""

# No ``from __future__ import annotations``: Cyclone DDS resolves the field annotations
# at run time, in this module, and a string ``str`` is not found there.
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import float64, int32, sequence, uint8, uint32

if TYPE_CHECKING:  # what the fields hold, for the type checker
    StringSeq = list[str]
    Float64Seq = list[float]
else:  # what Cyclone DDS reads at run time: unbounded IDL sequences
    StringSeq = sequence[str]
    Float64Seq = sequence[float64]

__all__ = [
    "Time",
    "Header",
    "JointState",
    "Vector3",
    "Vector3Stamped",
    "String",
    "Empty",
    "TYPE_NAMES",
    "topic_name",
]


@dataclass
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    """builtin_interfaces/msg/Time: ``int32 sec``, ``uint32 nanosec``."""

    sec: int32 = 0
    nanosec: uint32 = 0

    @classmethod
    def from_seconds(cls, t: float) -> "Time":
        sec = int(t // 1)
        return cls(sec=sec, nanosec=min(round((t - sec) * 1e9), 999_999_999))

    def to_seconds(self) -> float:
        return self.sec + self.nanosec * 1e-9


@dataclass
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    """std_msgs/msg/Header: ``builtin_interfaces/Time stamp``, ``string frame_id``."""

    stamp: Time = field(default_factory=Time)
    frame_id: str = ""


@dataclass
class JointState(IdlStruct, typename="sensor_msgs::msg::dds_::JointState_"):
    """sensor_msgs/msg/JointState: header, ``string[] name``, ``float64[] position``,
    ``float64[] velocity``, ``float64[] effort``."""

    header: Header = field(default_factory=Header)
    name: StringSeq = field(default_factory=list)
    position: Float64Seq = field(default_factory=list)
    velocity: Float64Seq = field(default_factory=list)
    effort: Float64Seq = field(default_factory=list)


@dataclass
class Vector3(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    """geometry_msgs/msg/Vector3: ``float64 x, y, z``."""

    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@dataclass
class Vector3Stamped(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3Stamped_"):
    """geometry_msgs/msg/Vector3Stamped: ``std_msgs/Header header``, ``Vector3 vector``."""

    header: Header = field(default_factory=Header)
    vector: Vector3 = field(default_factory=Vector3)


@dataclass
class String(IdlStruct, typename="std_msgs::msg::dds_::String_"):
    """std_msgs/msg/String: ``string data``."""

    data: str = ""


@dataclass
class Empty(IdlStruct, typename="std_msgs::msg::dds_::Empty_"):
    """std_msgs/msg/Empty. IDL has no empty structs, so rosidl gives it one member,
    ``uint8 structure_needs_at_least_one_member``; we do the same."""

    structure_needs_at_least_one_member: uint8 = 0


#: The ROS 2 interface name of each type (what ``ros2 topic pub`` takes).
TYPE_NAMES: dict[type, str] = {
    Time: "builtin_interfaces/msg/Time",
    Header: "std_msgs/msg/Header",
    JointState: "sensor_msgs/msg/JointState",
    Vector3: "geometry_msgs/msg/Vector3",
    Vector3Stamped: "geometry_msgs/msg/Vector3Stamped",
    String: "std_msgs/msg/String",
    Empty: "std_msgs/msg/Empty",
}


def topic_name(namespace: str, name: str) -> str:
    """The DDS topic for ROS topic ``namespace/name``: ``rt`` + the fully qualified name."""
    ns = normalize_namespace(namespace)
    return f"rt{ns}/{name}" if ns != "/" else f"rt/{name}"


def normalize_namespace(namespace: str) -> str:
    """``"rig/a"``, ``"/rig/a/"`` -> ``"/rig/a"``; ``""`` -> ``"/"``. Raises ValueError
    for names ROS 2 would refuse (tokens of letters, digits and ``_``, not starting with a
    digit, no ``__``)."""
    if not isinstance(namespace, str):
        raise ValueError(f"namespace must be a string, not {type(namespace).__name__}")
    tokens = [t for t in namespace.strip().split("/") if t]
    for t in tokens:
        if not (t.replace("_", "a").isascii() and t.replace("_", "a").isalnum()) or t[0].isdigit() or "__" in t:
            raise ValueError(
                f"namespace {namespace!r}: {t!r} is not a valid ROS 2 name token "
                "(letters, digits and '_', not starting with a digit, no '__')"
            )
    return "/" + "/".join(tokens)
