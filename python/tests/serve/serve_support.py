"""Helpers of the ``djir serve`` tests (imported by conftest and the test modules)."""

from __future__ import annotations

import os
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import httpx

from djir.emulator import Emulator

__all__ = ["Server", "start_server", "EmuLog", "wait_until"]


def wait_until(pred: Callable[[], bool], timeout: float = 3.0) -> float:
    """Poll ``pred()`` until true; the seconds it took (AssertionError on timeout)."""
    t0 = time.monotonic()
    while not pred():
        if time.monotonic() - t0 > timeout:
            raise AssertionError(f"condition not met within {timeout} s")
        time.sleep(0.005)
    return time.monotonic() - t0


@dataclass
class Server:
    proc: subprocess.Popen[str]
    url: str
    token: str | None
    stderr: list[str] = field(default_factory=list)
    threads: list[threading.Thread] = field(default_factory=list)

    @property
    def ws_url(self) -> str:
        return "ws" + self.url[4:] + "api/ws"

    def client(self, headers: dict[str, str] | None = None) -> httpx.Client:
        h = {"Authorization": f"Bearer {self.token}"} if self.token else {}
        h.update(headers or {})
        return httpx.Client(base_url=self.url, headers=h, timeout=5.0)

    def stop(self, sig: int = 15, timeout: float = 15.0) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        try:
            rc = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            rc = self.proc.wait()
        for t in self.threads:
            t.join(timeout=5)
        return rc


def start_server(
    args: list[str], token: str | None = None, env_token: str | None = None, presets: str | None = None
) -> Server:
    env = {k: v for k, v in os.environ.items() if k not in ("DJIR_SERVE_TOKEN", "DJIR_PRESETS")}
    if presets is not None:
        env["DJIR_PRESETS"] = presets
    if env_token is not None:
        env["DJIR_SERVE_TOKEN"] = env_token
    cmd = [sys.executable, "-m", "djir.cli.main", "serve", "--http", "127.0.0.1:0", *args]
    if token is not None:
        cmd += ["--token", token]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    assert proc.stdout is not None and proc.stderr is not None
    url = proc.stdout.readline().strip()
    if not url.startswith("http://127.0.0.1:"):
        proc.kill()
        _, err = proc.communicate(timeout=10)
        raise RuntimeError(f"djir serve did not print its URL first (got {url!r}); stderr: {err}")
    srv = Server(proc, url, token or env_token)
    out, errp = proc.stdout, proc.stderr

    def drain_out() -> None:
        for _ in out:
            pass

    def drain_err() -> None:
        for line in errp:
            srv.stderr.append(line.rstrip("\n"))

    for fn in (drain_out, drain_err):
        t = threading.Thread(target=fn, daemon=True)
        t.start()
        srv.threads.append(t)
    return srv


class EmuLog:
    """The emulator's log lines (which commands reached the gimbal)."""

    def __init__(self, emu: Emulator) -> None:
        self.lines: list[str] = []
        emu.add_listener(self.lines.append)

    def count(self, word: str) -> int:
        return sum(word in line for line in self.lines)
