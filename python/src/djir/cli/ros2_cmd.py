"""``djir ros2``: the gimbal on ROS 2 topics over DDS (``djir[ros2]``), and ``djir ros2 list``.

``djir ros2`` opens the bus (or ``--sim``), starts the gimbal core and a
:class:`~djir.ros2.Ros2Node` on it, prints one line naming the namespace and domain, and
runs until Ctrl-C or SIGTERM, which release control before it exits 0. ``djir ros2 list``
opens no bus: it lists the gimbal namespaces found on the domain.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import signal
import sys
import time
from typing import TYPE_CHECKING, Any

import click

from ._exit import usage_error
from ._limits import ApiRange, cli_range
from ._session import run
from ._settings import get_settings, global_options

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal

__all__ = ["ros2_group"]


def _ros2() -> Any:
    try:
        import djir.ros2 as ros2
    except ImportError as exc:
        raise usage_error(f"djir ros2 needs the ros2 extra: pip install 'djir[ros2]' ({exc})") from None
    return ros2


def _dds_config(interface: str | None, peers: tuple[str, ...]) -> str | None:
    if not interface and not peers:
        return None  # CYCLONEDDS_URI or Cyclone's defaults, like any ROS 2 node
    return str(_ros2().cyclonedds_config(interface, list(peers)))


def _bounds(module: str, lo: str, hi: str) -> Any:
    """Bounds read from ``djir.ros2`` when first needed (``djir --help`` imports no DDS)."""

    def load() -> tuple[float, float]:
        import importlib

        mod = importlib.import_module(module)
        return (getattr(mod, lo), getattr(mod, hi))

    return load


DOMAIN = ApiRange(
    _bounds("djir.ros2.dds", "MIN_DOMAIN_ID", "MAX_DOMAIN_ID"),
    source="djir.ros2.dds:MIN_DOMAIN_ID,MAX_DOMAIN_ID",
    integer=True,
)
RATE = ApiRange(
    _bounds("djir.ros2.node", "MIN_RATE_HZ", "MAX_RATE_HZ"), unit="Hz", source="djir.ros2.node:MIN_RATE_HZ,MAX_RATE_HZ"
)
MOVE_TIME = ApiRange(
    _bounds("djir.ros2.node", "MIN_MOVE_TIME_S", "MAX_MOVE_TIME_S"),
    unit="s",
    source="djir.ros2.node:MIN_MOVE_TIME_S,MAX_MOVE_TIME_S",
)

_dds_options = [
    click.option(
        "--domain", type=DOMAIN, default=None, metavar="N", help="DDS domain 0..232 [default: ROS_DOMAIN_ID, else 0]."
    ),
    click.option(
        "--dds-interface",
        metavar="NAME|ADDR",
        help="Network interface for DDS (e.g. lo, eth0) [default: CYCLONEDDS_URI].",
    ),
    click.option(
        "--dds-peer",
        "dds_peers",
        multiple=True,
        metavar="ADDR",
        help="Unicast discovery peer (repeatable); turns multicast off.",
    ),
]


def dds_options(f: Any) -> Any:
    for opt in reversed(_dds_options):
        f = opt(f)
    return f


@click.group("ros2", invoke_without_command=True)
@click.option(
    "--namespace", "-n", default="/", show_default=True, metavar="/NS", help="ROS 2 namespace of this gimbal's topics."
)
@click.option(
    "--rate", type=RATE, default=50.0, show_default=True, metavar="HZ", help="joint_states and attitude rate."
)
@click.option(
    "--move-time",
    type=MOVE_TIME,
    default=1.0,
    show_default=True,
    metavar="SECONDS",
    help="Duration of a cmd/angles move.",
)
@click.option("--frame-id", default="gimbal", show_default=True, help="header.frame_id of published messages.")
@click.option(
    "--duration",
    type=cli_range(0.0, 1e9, "s", why="how long to run", min_open=True),
    metavar="SECONDS",
    help="Stop after this long.",
)
@dds_options
@global_options(subcommand=True)
@click.pass_context
def ros2_group(
    ctx: click.Context,
    namespace: str,
    rate: float,
    move_time: float,
    frame_id: str,
    duration: float | None,
    domain: int | None,
    dds_interface: str | None,
    dds_peers: tuple[str, ...],
) -> None:
    """Serve the gimbal on ROS 2 topics over DDS (Cyclone DDS, as rmw_cyclonedds_cpp).

    \b
    Topics under NS: joint_states, attitude, status; cmd/angles, cmd/rate (250 ms
    deadman), cmd/camera, cmd/recenter. See docs/ros2.md.
    """
    if ctx.invoked_subcommand is not None:
        return
    ros2 = _ros2()
    from ..ros2.msg import normalize_namespace

    try:
        ns = normalize_namespace(namespace)
        did = ros2.domain_id(domain)
    except ValueError as exc:
        raise usage_error(f"invalid value for --namespace/--domain: {exc}") from None
    config = _dds_config(dds_interface, dds_peers)
    settings = get_settings()

    async def body(g: Gimbal) -> None:
        from ..core import GimbalCore

        # A service: Ctrl-C and SIGTERM (systemd, docker stop) end it normally, after the
        # node and the core have released control; exit 0.
        stop = asyncio.Event()
        loop = asyncio.get_running_loop()
        for sig in (signal.SIGINT, signal.SIGTERM):
            loop.add_signal_handler(sig, stop.set)
        try:
            node = ros2.Ros2Node
            async with (
                GimbalCore(g) as core,
                node(core, ns, domain=did, dds_config=config, rate_hz=rate, move_time=move_time, frame_id=frame_id),
            ):
                print(f"djir ros2: {ns} on DDS domain {did}", flush=True)
                with contextlib.suppress(asyncio.TimeoutError):
                    await asyncio.wait_for(stop.wait(), duration)
        finally:
            for sig in (signal.SIGINT, signal.SIGTERM):
                loop.remove_signal_handler(sig)

    run(settings, body)


@ros2_group.command("list")
@click.option(
    "--timeout",
    "wait",
    type=cli_range(0.1, 60.0, "s", why="how long to listen for gimbals"),
    default=2.0,
    show_default=True,
    metavar="SECONDS",
    help="How long to listen.",
)
@click.option("--json", "as_json", is_flag=True, help="One JSON line per gimbal.")
@dds_options
def list_cmd(
    wait: float, as_json: bool, domain: int | None, dds_interface: str | None, dds_peers: tuple[str, ...]
) -> None:
    """List the gimbal namespaces on the DDS domain, with their latest attitude and owner."""
    ros2 = _ros2()
    try:
        did = ros2.domain_id(domain)
    except ValueError as exc:
        raise usage_error(f"invalid value for --domain: {exc}") from None
    config = _dds_config(dds_interface, dds_peers)
    found = ros2.discover(did, timeout=wait, dds_config=config)
    for ns in found:
        with ros2.Remote(ns, domain=did, dds_config=config) as r:
            deadline = time.monotonic() + wait
            while (not r.wait_ready(0.1) or r.state.status is None) and time.monotonic() < deadline:
                pass
            s = r.state
        att = (
            None if s.attitude is None else {"yaw": s.attitude.yaw, "roll": s.attitude.roll, "pitch": s.attitude.pitch}
        )
        owner = (s.status or {}).get("owner")
        owner_text = f"{owner.get('name')} ({owner.get('kind')})" if isinstance(owner, dict) else "-"
        if as_json:
            print(json.dumps({"namespace": ns, "attitude": att, "status": s.status}), flush=True)
        else:
            a = "-" if att is None else f"yaw {att['yaw']:7.1f}°  roll {att['roll']:6.1f}°  pitch {att['pitch']:6.1f}°"
            print(f"{ns:20s} {a}  owner {owner_text}", flush=True)
    if not found and not as_json:
        print(f"no gimbals found on DDS domain {did} within {wait:g} s", file=sys.stderr)
