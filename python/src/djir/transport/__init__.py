"""Moving packets over a CAN bus (python-can). See :mod:`.can_bus`."""

from .can_bus import CanTransport, TransportStats, open_bus, shutdown_bus

__all__ = ["CanTransport", "TransportStats", "open_bus", "shutdown_bus"]
