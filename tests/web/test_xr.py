"""The XR mode under an emulated Quest 3 with hand tracking (Meta's iwer, web/src/emulate.js), in Debian's
chromium: the page places the table from a pinch, then a scripted hand reaches for the red box, pinches
it, carries it into slot_3 (losing tracking on the way) and lets go.

Checked on the service's side, from its recording: every frame the page sent is valid, its palm is the
injected hand's (the centre of the middle metacarpal that WebXR reported, put through the table placement and
the WebXR -> Unity mirror here, in Python, independently of the page), and grasp, slot_entry and
release came with the scene's ids; on the page's side, the intents it received are shown.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ahead.core.scene import Scene
from ahead.protocol.codec import decode
from ahead.protocol.messages import Event, Frame
from ahead.recording import read_messages
from ahead.server.web import DIST
from tests.web.test_observer import _playwright

CHROMIUM = Path("/usr/bin/chromium")
ARGS = ["--no-sandbox", "--use-gl=swiftshader", "--enable-unsafe-swiftshader"]

# a browser drawing on the CPU (swiftshader) and a service in one process: slow on a loaded machine
pytestmark = [pytest.mark.asyncio, pytest.mark.timeout(300)]

# Drives the emulated right hand along keyframes {t, p: hand position (XR), pinch}, interpolated on the
# page's clock; `lost: true` keyframes disconnect the hand (tracking loss) until the next one.
DRIVER = """(keys) => {
  const hand = window.ahead.xrDevice.hands.right;
  const t0 = performance.now() / 1000;
  window.__drive = { done: false };
  const tick = () => {
    const t = performance.now() / 1000 - t0;
    let k = 0;
    while (k < keys.length - 1 && keys[k + 1].t <= t) k++;
    const a = keys[k], b = keys[Math.min(k + 1, keys.length - 1)];
    const f = b.t > a.t ? Math.min(1, Math.max(0, (t - a.t) / (b.t - a.t))) : 1;
    const p = a.p.map((v, i) => v + f * (b.p[i] - v));
    hand.position.set(p[0], p[1], p[2]);
    hand.updatePinchValue(a.pinch + f * (b.pinch - a.pinch));
    hand.connected = !a.lost;
    if (t >= keys[keys.length - 1].t) { window.__drive.done = true; return; }
    setTimeout(tick, 5);
  };
  tick();
}"""


def _xr_of(placement: dict[str, Any], unity: Any) -> np.ndarray:
    """A Unity world point -> the XR reference space (placement.js toXr, for the yaw-free placement)."""
    assert abs(placement["yaw"]) < 1e-9, "the emulated viewer faces -z"
    u = np.asarray(unity, dtype=float)
    return np.array([u[0], u[1], -u[2]]) + np.asarray(placement["origin"])


def _unity_of(placement: dict[str, Any], xr: Any) -> np.ndarray:
    w = np.asarray(xr, dtype=float) - np.asarray(placement["origin"])
    return np.array([w[0], w[1], -w[2]])


async def test_the_xr_mode_streams_the_hand_and_the_interaction(
    running_service: Any, scene: Scene, tmp_path: Path
) -> None:
    async_playwright = _playwright()
    assert (DIST / "emulate.js").is_file(), "build the page: make web"
    box = next(o for o in scene.objects if o.id == "red_box")
    slot = next(s for s in scene.slots if s.id == "slot_3")
    async with (
        # the emulated headset draws on the CPU at ~10-15 fps here (worse under load): gaps up to 0.3 s
        # still make windows and do not hold the arm, so the test is about the client, not the machine
        running_service(
            robot={"type": "sim", "clock": "headset"}, window__max_gap_s=0.3, controller__hold_after_s=0.5
        ) as service,
        async_playwright() as p,
    ):
        browser = await p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        try:
            # a small window and a tenth of the Quest's framebuffer: swiftshader draws on the CPU
            page = await browser.new_page(viewport={"width": 320, "height": 200})
            console: list[str] = []
            page.on("console", lambda m: console.append(f"{m.type}: {m.text}"))
            page.on("pageerror", lambda e: console.append(f"pageerror: {e}"))
            await page.goto(f"http://127.0.0.1:{service.port}/#emulate=quest3&scale=0.1&xr=vr")
            await page.wait_for_function("() => window.ahead && window.ahead.xr", timeout=30_000)
            await page.click("#enter-xr")
            await page.wait_for_function("() => window.ahead.xr.hands === 2", timeout=20_000)

            # 1. place the table: pinch and hold where the hand is
            await page.evaluate("() => window.ahead.xrDevice.hands.right.updatePinchValue(1)")
            await page.wait_for_function("() => window.ahead.xr.placed", timeout=10_000)
            state = await page.evaluate(
                "() => { const d = window.ahead.xrDevice.hands.right.position;"
                " return {placement: window.ahead.xr.placement, joints: window.ahead.xr.lastJointsXr,"
                " hand: [d.x, d.y, d.z]}; }"
            )
            placement = state["placement"]
            joints = np.array(state["joints"])
            pinch_offset = (joints[4] + joints[9]) / 2 - np.array(state["hand"])  # thumb and index tips
            # the pinch is the near edge: table top at its height
            assert np.allclose(_unity_of(placement, (joints[4] + joints[9]) / 2), [0, 0, -0.45], atol=2e-3)
            await page.wait_for_function("() => window.ahead.connected", timeout=10_000)

            # 2. reach, pinch the box, carry it to the slot (tracking lost on the way), let go
            def at(unity: Any) -> list[float]:
                return list(_xr_of(placement, unity) - pinch_offset)

            start = state["hand"]
            above = [box.position[0], 0.22, box.position[2]]
            grasp = [box.position[0], box.position[1] + 0.02, box.position[2]]
            mid = [0.5 * (grasp[0] + slot.centre[0]), 0.25, 0.5 * (grasp[2] + slot.centre[2])]
            keys = [
                {"t": 0.0, "p": start, "pinch": 1},
                {"t": 0.4, "p": start, "pinch": 0},
                {"t": 1.4, "p": at(above), "pinch": 0},
                {"t": 2.0, "p": at(grasp), "pinch": 0},
                {"t": 2.4, "p": at(grasp), "pinch": 1},
                {"t": 3.2, "p": at(mid), "pinch": 1, "lost": True},
                {"t": 3.5, "p": at(mid), "pinch": 1},
                {"t": 4.4, "p": at(slot.centre), "pinch": 1},
                {"t": 4.8, "p": at(slot.centre), "pinch": 1},
                {"t": 5.2, "p": at(slot.centre), "pinch": 0},
                {"t": 5.6, "p": at(slot.centre), "pinch": 0},
            ]
            await page.evaluate(DRIVER, keys)
            # while carrying, the page shows the slot phase's intents
            await page.wait_for_function(
                "() => window.ahead.intents.phase === 'slot' && window.ahead.intents.ready", timeout=15_000
            )
            await page.wait_for_function("() => window.__drive.done", timeout=20_000)
            await page.wait_for_function(
                "() => window.ahead.xr.sent.events.some((e) => e.kind === 'release')", timeout=10_000
            )
            page_state = await page.evaluate(
                "() => { const a = window.ahead; return {sent: a.xr.sent, recent: a.xr.recent,"
                " intents: a.intents, errors: a.errors, graph: a.sceneGraph(),"
                " box: a.twin.items.get('red_box').mesh.position.toArray()}; }"
            )

            # 3. the socket drops under the page: it reconnects as the controller and streams on
            first = await page.evaluate("window.ahead.sessionId")
            assert service.controller is not None
            service.controller.connection.transport.abort()
            await page.wait_for_function(
                f"() => window.ahead.connected && ![null, '{first}'].includes(window.ahead.sessionId)",
                timeout=20_000,
            )
            streamed = await page.evaluate("window.ahead.xr.sent.frames")
            await page.wait_for_function(
                f"() => window.ahead.xr.sent.frames > {streamed + 5}", timeout=10_000
            )
            assert await page.evaluate("window.ahead.welcome.role") == "controller"
        finally:
            await browser.close()

    sent = page_state["sent"]
    assert [(e["kind"], e.get("object_id") or e.get("slot_id")) for e in sent["events"]] == [
        ("grasp", "red_box"),
        ("slot_entry", "slot_3"),
        ("release", "red_box"),
    ], sent["events"]
    assert not page_state["errors"], page_state["errors"]
    assert page_state["intents"]["count"] > 20, page_state["intents"]
    # the carried box was drawn where the hand let it go (three.js frame: Unity z mirrored)
    box_unity = np.array(page_state["box"]) * [1, 1, -1]
    assert np.linalg.norm(box_unity - np.asarray(slot.centre)) < slot.radius
    assert not [c for c in console if c.startswith(("error", "pageerror"))], json.dumps(console)

    # the service's side: its recording of the first session (the second is the reconnection's)
    sessions = [
        list(read_messages(r, topics=["/frame", "/event", "/error"]))
        for r in (tmp_path / "recordings").glob("*.mcap")
    ]
    assert len(sessions) == 2
    (recorded,) = [s for s in sessions if any(m.topic == "/event" for m in s)]
    errors = [m.data for m in recorded if m.topic == "/error"]
    assert not errors, errors
    frames = [decode(json.dumps(m.data)) for m in recorded if m.topic == "/frame"]
    assert all(isinstance(f, Frame) for f in frames)
    assert len(frames) >= sent["frames"] > 30  # the page went on streaming after its state was read
    assert any(not f.tracked for f in frames), "the tracking loss reached the server"
    events = [decode(json.dumps(m.data)) for m in recorded if m.topic == "/event"]
    assert [(e.kind, e.object_id or e.slot_id) for e in events if isinstance(e, Event)] == [
        ("grasp", "red_box"),
        ("slot_entry", "slot_3"),
        ("release", "red_box"),
    ]
    # palms: the page's raw WebXR middle metacarpal and proximal (OpenXR's palm), converted here
    by_t = {f.t: f for f in frames}
    checked = 0
    for r in page_state["recent"]:
        f = by_t.get(r["t"])
        if f is None or r["metacarpal"] is None or r["proximal"] is None or not f.tracked:
            continue
        palm = _unity_of(placement, (np.array(r["metacarpal"]) + np.array(r["proximal"])) / 2)
        assert np.allclose(f.joints[0], palm, atol=1e-6), (f.t, f.joints[0], palm)
        checked += 1
    assert checked > 20, checked
