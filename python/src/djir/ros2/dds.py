"""Cyclone DDS set-up: domain, network configuration and the ROS 2 default QoS.

ROS 2's default QoS for topics ("rmw_qos_profile_default") is reliable, keep last 10,
volatile; every topic here uses it, so ``ros2 topic echo`` and ``ros2 topic pub`` with
their defaults match. The domain comes from ``--domain``, else ``ROS_DOMAIN_ID``, else 0.

Network: by default Cyclone DDS reads ``CYCLONEDDS_URI`` like every ROS 2 node does. When
an interface or peers are given, :func:`cyclonedds_config` writes the equivalent XML
(the same elements you would put in a ``cyclonedds.xml``), e.g. loopback only with
unicast discovery for tests on one machine, or unicast peers where multicast is blocked.
"""

from __future__ import annotations

import os
import threading
import weakref
from collections.abc import Sequence
from xml.sax.saxutils import quoteattr

from cyclonedds.core import Qos
from cyclonedds.domain import Domain, DomainParticipant
from cyclonedds.qos import Policy
from cyclonedds.util import duration

__all__ = ["ROS_DEFAULT_QOS", "cyclonedds_config", "domain_id", "participant", "MIN_DOMAIN_ID", "MAX_DOMAIN_ID"]

#: The domain IDs ROS 2 allows on Linux (port arithmetic; ROS 2 docs "The ROS_DOMAIN_ID").
MIN_DOMAIN_ID = 0
MAX_DOMAIN_ID = 232

#: rmw_qos_profile_default: reliable (100 ms max blocking), keep last 10, volatile; data in
#: plain (XCDR1) CDR, as ROS 2's rmw layers send and expect it.
ROS_DEFAULT_QOS = Qos(
    Policy.Reliability.Reliable(duration(milliseconds=100)),
    Policy.History.KeepLast(10),
    Policy.Durability.Volatile,
    Policy.DataRepresentation(use_cdrv0_representation=True),
)


def domain_id(value: int | None = None) -> int:
    """``value``, else ``ROS_DOMAIN_ID``, else 0; ValueError outside 0..232."""
    if value is None:
        env = os.environ.get("ROS_DOMAIN_ID", "").strip()
        if not env:
            return 0
        try:
            value = int(env)
        except ValueError:
            raise ValueError(f"ROS_DOMAIN_ID={env!r} is not an integer 0..{MAX_DOMAIN_ID}") from None
    if isinstance(value, bool) or not isinstance(value, int) or not MIN_DOMAIN_ID <= value <= MAX_DOMAIN_ID:
        raise ValueError(f"DDS domain {value!r} is outside {MIN_DOMAIN_ID}..{MAX_DOMAIN_ID}")
    return value


def cyclonedds_config(interface: str | None = None, peers: Sequence[str] = (), *, multicast: bool | None = None) -> str:
    """Cyclone DDS XML for one network interface and/or unicast discovery peers.

    ``interface``: a name (``lo``, ``eth0``) or an address. ``peers``: addresses (or
    ``host:port``) to send discovery to; with peers, multicast is off unless
    ``multicast=True``.
    """
    general = ""
    if interface:
        kind = "address" if _is_address(interface) else "name"
        general += f"<Interfaces><NetworkInterface {kind}={quoteattr(interface)}/></Interfaces>"
    if multicast is None:
        multicast = not peers
    if not multicast:
        general += "<AllowMulticast>false</AllowMulticast>"
    discovery = ""
    if peers:
        discovery = (
            "<Peers>"
            + "".join(f"<Peer address={quoteattr(p)}/>" for p in peers)
            + "</Peers><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>"
        )
    return (
        '<CycloneDDS xmlns="https://cdds.io/config"><Domain id="any">'
        f"<General>{general}</General><Discovery>{discovery}</Discovery>"
        "</Domain></CycloneDDS>"
    )


def _is_address(text: str) -> bool:
    return text.replace(".", "").isdigit() or ":" in text


#: Domains this process created with an explicit configuration, alive while a holder
#: keeps the Domain object (Cyclone DDS allows one configuration per domain and process).
_domains: weakref.WeakValueDictionary[int, Domain] = weakref.WeakValueDictionary()
_domain_configs: dict[int, str] = {}
_domains_lock = threading.Lock()


def participant(domain: int | None = None, config: str | None = None) -> tuple[DomainParticipant, Domain | None]:
    """A participant on ``domain``; with ``config`` (XML), the domain is created with it.

    Returns the participant and the :class:`Domain` object to keep alive as long as the
    participant (None when the environment's configuration is used). In one process all
    participants of a domain share its configuration: asking for another one while the
    domain exists is a ValueError."""
    did = domain_id(domain)
    dom: Domain | None = None
    if config:
        with _domains_lock:
            dom = _domains.get(did)
            if dom is None:
                dom = Domain(did, config)
                _domains[did] = dom
                _domain_configs[did] = config
            elif _domain_configs.get(did) != config:
                raise ValueError(f"DDS domain {did} already runs in this process with another configuration")
    return DomainParticipant(did), dom
