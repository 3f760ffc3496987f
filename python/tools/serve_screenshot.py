"""Regenerate the dashboard screenshots in docs/img/ (desktop and phone widths).

    .venv/bin/python python/tools/serve_screenshot.py [OUTDIR]

Starts ``djir serve --sim --http 127.0.0.1:0``, poses the emulated gimbal, saves two
presets, and photographs the page with Debian's headless Chromium (/usr/bin/chromium)
driven by Playwright (no browser download). Needs the ``test`` extra.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

from playwright.sync_api import sync_playwright

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
ROOT = Path(__file__).resolve().parents[2]


def post(url: str, path: str, body: dict[str, object]) -> None:
    req = urllib.request.Request(
        url + "api/" + path, data=json.dumps(body).encode(), headers={"Content-Type": "application/json"}
    )
    with urllib.request.urlopen(req, timeout=5) as r:
        r.read()


def main() -> int:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "docs" / "img"
    out.mkdir(parents=True, exist_ok=True)
    proc = subprocess.Popen(
        [sys.executable, "-m", "djir.cli.main", "serve", "--sim", "--http", "127.0.0.1:0"],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None
        url = proc.stdout.readline().strip()
        if not url.startswith("http://"):
            raise SystemExit(f"djir serve did not print its URL (got {url!r})")
        post(url, "move", {"yaw": -35.0, "pitch": 12.0, "time": 0.1})
        time.sleep(0.4)
        post(url, "presets", {"name": "wide"})
        post(url, "move", {"yaw": 20.0, "pitch": -8.0, "roll": 0.0, "time": 0.1})
        time.sleep(0.4)
        post(url, "presets", {"name": "stage-left"})
        post(url, "move", {"yaw": 28.4, "pitch": -14.6, "roll": 6.5, "time": 0.1})
        time.sleep(0.5)
        with tempfile.TemporaryDirectory(prefix="djir-shot-") as profile, sync_playwright() as pw:
            ctx = pw.chromium.launch_persistent_context(
                profile, executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True, bypass_csp=True
            )
            try:
                for name, size, scale in (
                    ("serve-dashboard.png", {"width": 1280, "height": 860}, 1),
                    ("serve-dashboard-phone.png", {"width": 390, "height": 844}, 2),
                ):
                    page = ctx.new_page()
                    page.set_viewport_size(size)
                    page.goto(url)
                    page.wait_for_function("document.getElementById('yaw-value').textContent === '28.4'")
                    page.wait_for_selector("[data-preset='wide']")
                    page.wait_for_timeout(300)
                    page.screenshot(path=str(out / name), full_page=scale == 2)
                    page.close()
                    print(out / name)
            finally:
                ctx.close()
    finally:
        proc.terminate()
        proc.wait(timeout=10)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
