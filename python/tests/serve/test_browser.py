"""The dashboard in a real browser: Debian's headless Chromium driven by Playwright (never a
downloaded browser), against ``djir serve`` in a subprocess and the emulator in this process.

Loads the page and sees the emulator's attitude; drags the joystick (mouse, then touch)
and sees the emulator move; releases and sees it stop within 300 ms; clicks recenter;
sees the error banner when the gimbal and when the server go away; checks the phone layout.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterator
from typing import Any

import pytest
from serve_support import Server, wait_until

from djir.emulator import Emulator

CHROMIUM = "/usr/bin/chromium"
ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]

if not os.path.exists(CHROMIUM):
    pytest.skip(
        f"no Chromium at {CHROMIUM}: install Debian's 'chromium' package (.ci/run does)", allow_module_level=True
    )
sync_api = pytest.importorskip("playwright.sync_api", reason="the test extra installs playwright")


@pytest.fixture(scope="module")
def chromium(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    """One headless Chromium (a fresh profile) for the module."""
    profile = tmp_path_factory.mktemp("chromium-profile")
    with sync_api.sync_playwright() as pw:
        ctx = pw.chromium.launch_persistent_context(
            str(profile), executable_path=CHROMIUM, args=ARGS, headless=True, has_touch=True, bypass_csp=True
        )
        try:
            yield ctx
        finally:
            ctx.close()


@pytest.fixture
def browser(chromium: Any) -> Iterator[Any]:
    """The browser; every page a test opened is closed after it (its WebSocket with it)."""
    before = set(chromium.pages)
    yield chromium
    for page in chromium.pages:
        if page not in before:
            page.close()


# One server and emulator for the module (each test leaves the gimbal released and idle).
@pytest.fixture
def emu(shared_emu: Emulator) -> Iterator[Emulator]:
    yield shared_emu
    wait_until(lambda: not shared_emu.state.speed_control and shared_emu.state.motion == "idle", 3.0)
    shared_emu.set_handle(0.0, 0.0, 0.0)


@pytest.fixture
def server(shared_server: Server, emu: Emulator) -> Server:
    return shared_server


def open_dashboard(browser: Any, url: str, width: int = 1280, height: int = 860) -> Any:
    page = browser.new_page()
    page.set_viewport_size({"width": width, "height": height})
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(url)
    page.wait_for_function("document.getElementById('conn').textContent === 'gimbal connected'")
    page.js_errors = errors
    return page


def shown(page: Any, axis: str) -> float:
    return float(page.text_content(f"#{axis}-value"))


def test_attitude_on_the_page_matches_the_emulator(server: Server, emu: Emulator, browser: Any) -> None:
    with server.client() as c:
        assert c.post("/api/move", json={"yaw": 23.4, "pitch": -7.5, "roll": 2.5, "time": 0.1}).status_code == 200
    wait_until(lambda: abs(emu.state.attitude.roll - 2.5) < 0.01 and abs(emu.state.attitude.yaw - 23.4) < 0.01)
    page = open_dashboard(browser, server.url)
    page.wait_for_function("document.getElementById('yaw-value').textContent === '23.4'", timeout=5000)
    page.wait_for_function("document.getElementById('roll-value').textContent === '2.5'", timeout=5000)
    a = emu.state.attitude
    got = (shown(page, "yaw"), shown(page, "pitch"), shown(page, "roll"))
    assert got == (round(a.yaw, 1), round(a.pitch, 1), round(a.roll, 1)) == (23.4, -7.5, 2.5)
    # the pictures follow too: the yaw needle is turned by the yaw, the horizon by roll and pitch
    assert page.get_attribute("#yaw-needle", "transform").startswith("rotate(23.4")
    assert page.get_attribute("#horizon-world", "transform").startswith("rotate(-2.5")
    assert page.is_hidden("#banner") and page.js_errors == []


def test_drag_joystick_moves_release_stops_within_300_ms_recenter(server: Server, emu: Emulator, browser: Any) -> None:
    page = open_dashboard(browser, server.url)
    box = page.locator("#joystick").bounding_box()
    cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(cx, cy)
    page.mouse.down()
    page.mouse.move(cx + box["width"] * 0.4, cy - box["height"] * 0.2, steps=5)  # right and up
    wait_until(lambda: emu.state.speed_control and emu.state.velocity.yaw > 10, 3.0)
    assert emu.state.velocity.pitch > 0  # up = pitch up
    time.sleep(0.6)  # keep holding past the deadman and the gimbal's fail-safe: the page refreshes
    assert emu.state.speed_control
    yaw_moved = emu.state.attitude.yaw
    assert yaw_moved > 5
    page.wait_for_function("document.getElementById('owner').textContent === 'you'", timeout=3000)
    t0 = time.monotonic()
    page.mouse.up()
    wait_until(lambda: not emu.state.speed_control, 1.0)
    assert time.monotonic() - t0 <= 0.3
    assert emu.state.velocity.yaw == 0.0
    page.click("#recenter")
    wait_until(lambda: abs(emu.state.attitude.yaw) < 0.2 and abs(emu.state.attitude.pitch) < 0.2, 4.0)
    page.wait_for_function("Math.abs(parseFloat(document.getElementById('yaw-value').textContent)) < 0.2")
    assert page.js_errors == []


def test_touch_drag_on_a_phone_sized_page(server: Server, emu: Emulator, browser: Any) -> None:
    page = open_dashboard(browser, server.url, width=390, height=844)
    # the layout fits a phone: nothing wider than the screen
    assert page.evaluate("document.documentElement.scrollWidth") <= 390
    page.locator("#joystick").scroll_into_view_if_needed()
    box = page.locator("#joystick").bounding_box()
    cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    cdp = page.context.new_cdp_session(page)

    def touch(kind: str, x: float, y: float) -> None:
        points = [] if kind == "touchEnd" else [{"x": x, "y": y, "id": 1}]
        cdp.send("Input.dispatchTouchEvent", {"type": kind, "touchPoints": points})

    touch("touchStart", cx, cy)
    for i in range(1, 6):
        touch("touchMove", cx - box["width"] * 0.08 * i, cy)
    wait_until(lambda: emu.state.speed_control and emu.state.velocity.yaw < -10, 3.0)
    t0 = time.monotonic()
    touch("touchEnd", 0, 0)
    wait_until(lambda: not emu.state.speed_control, 1.0)
    assert time.monotonic() - t0 <= 0.3
    assert page.js_errors == []


def test_keyboard_drives_and_buttons_act(server: Server, emu: Emulator, browser: Any) -> None:
    page = open_dashboard(browser, server.url)
    page.keyboard.down("ArrowLeft")
    wait_until(lambda: emu.state.speed_control and emu.state.velocity.yaw < 0, 3.0)
    page.keyboard.up("ArrowLeft")
    wait_until(lambda: not emu.state.speed_control, 1.0)
    page.click("#record")
    wait_until(lambda: emu.state.recording)
    page.wait_for_function("document.getElementById('record-label').textContent === 'Stop recording'")
    page.click("#record")
    wait_until(lambda: not emu.state.recording)
    photos = emu.state.photos
    page.click("#shutter")
    wait_until(lambda: emu.state.photos == photos + 1)
    page.fill("#preset-name", "door")
    page.click("#preset-form button")
    page.wait_for_selector("[data-preset='door']")
    page.locator("#focus").fill("2500")
    wait_until(lambda: emu.state.focus.position == 2500)


def test_banner_when_the_gimbal_and_when_the_server_go_away(
    serve_factory: Callable[..., Server], own_emu: Emulator, browser: Any
) -> None:
    emu = own_emu
    from djir.emulator import Faults

    srv = serve_factory("--timeout", "0.1")
    page = open_dashboard(browser, srv.url)
    emu.configure(faults=Faults(drop=1.0))  # powered off: the adapter is fine, nothing answers
    page.wait_for_selector("#banner:not([hidden])", timeout=8000)
    assert "Gimbal not answering" in page.text_content("#banner")
    assert page.text_content("#conn") == "gimbal not answering"
    srv.stop()
    page.wait_for_function(
        "document.getElementById('banner').textContent.includes('Server connection lost')", timeout=8000
    )
    assert page.text_content("#conn") == "server unreachable"


def test_page_with_a_token(serve_factory: Callable[..., Server], own_emu: Emulator, browser: Any) -> None:
    emu = own_emu
    srv = serve_factory(token="page-token")
    page = browser.new_page()
    r = page.goto(srv.url)
    assert r.status == 401
    page = open_dashboard(browser, srv.url + "?token=page-token")
    assert "token" not in page.url  # removed from the address bar
    emu.set_handle(yaw=-12.0)
    page.wait_for_function("document.getElementById('yaw-value').textContent === '-12.0'", timeout=5000)
    page.click("#recenter")  # REST with the bearer header from the page
    wait_until(lambda: emu.state.motion == "position" or abs(emu.state.joint.yaw - 12.0) < 0.2, 3.0)
