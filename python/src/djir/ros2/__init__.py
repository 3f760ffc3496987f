"""djir on ROS 2's middleware: the gimbal as ROS 2 topics over DDS, without installing ROS.

``djir ros2`` (or :class:`Ros2Node` on a :class:`djir.core.GimbalCore`) publishes joint
states, attitude and status and takes angle, rate, camera and recenter commands on the
topics and types a ROS 2 node would use (see :mod:`djir.ros2.node`), through Eclipse
Cyclone DDS -- the middleware of ROS 2's ``rmw_cyclonedds_cpp``. :class:`Remote` and
:func:`discover` are the console side: watch and drive any number of gimbals on any hosts
of one DDS domain. Units and axes: :mod:`djir.ros2.frames`. Needs ``pip install 'djir[ros2]'``.
"""

from __future__ import annotations

try:
    import cyclonedds
except ImportError as exc:  # pragma: no cover - depends on the install
    raise ImportError(
        "djir.ros2 needs Eclipse Cyclone DDS's Python binding: pip install 'djir[ros2]' (or pip install cyclonedds)"
    ) from exc

from .dds import ROS_DEFAULT_QOS, cyclonedds_config, domain_id
from .frames import JOINT_NAMES, Rep103, from_rep103, to_rep103
from .node import Ros2Node
from .remote import Remote, RemoteState, discover

__all__ = [
    "Ros2Node",
    "Remote",
    "RemoteState",
    "discover",
    "cyclonedds_config",
    "domain_id",
    "ROS_DEFAULT_QOS",
    "JOINT_NAMES",
    "Rep103",
    "to_rep103",
    "from_rep103",
]
