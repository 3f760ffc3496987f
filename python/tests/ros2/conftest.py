"""DDS on loopback only: every test gets its own domain and a Cyclone DDS configuration
that uses the ``lo`` interface with unicast discovery to 127.0.0.1 (multicast off), so no
packet leaves the machine and parallel runs do not see each other."""

from __future__ import annotations

import os
import random

import pytest

pytest.importorskip("cyclonedds", reason="Cyclone DDS's Python binding is not installed (pip install 'djir[ros2]')")


@pytest.fixture
def dds_config() -> str:
    from djir.ros2 import cyclonedds_config

    return cyclonedds_config("lo", ["127.0.0.1"])


@pytest.fixture
def domain() -> int:
    """A DDS domain for this test alone (ROS 2 allows 0..232; we keep to 100..229)."""
    return random.Random(f"{os.getpid()}-{random.random()}").randint(100, 229)


@pytest.fixture
def dds_env(dds_config: str, domain: int) -> dict[str, str]:
    """Environment for a subprocess on the same loopback DDS set-up and domain."""
    env = dict(os.environ)
    env["CYCLONEDDS_URI"] = dds_config
    env["ROS_DOMAIN_ID"] = str(domain)
    return env
