"""The browser client's WebXR -> protocol frame (web/src/xrframe.js) is a valid frame to the server,
and its palm is the injected hand's, through the service's own decoding (run with Node); the palm it
sends is the palm of the hand the models were trained on (OpenXR's: the middle metacarpal's centre)."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ahead.protocol.codec import decode
from ahead.protocol.convert import frame_to_sample
from ahead.protocol.messages import Frame
from ahead.synth.hand_model import hand_joints

ROOT = Path(__file__).resolve().parent.parent.parent
SCRIPT = """
import { frameFromXR } from './web/src/xrframe.js';
const hand = Array.from({ length: 25 }, (_, i) => [0.1 + 0.01 * i, 1.0 + 0.002 * i, -0.4 - 0.003 * i]);
const viewer = { position: [0.0, 1.55, 0.1], orientation: [0, Math.sin(0.2), 0, Math.cos(0.2)] };
const first = frameFromXR(10.0, hand, viewer);
const lost = frameFromXR(10.02, null, viewer, first.joints);
console.log(JSON.stringify({ hand, frames: [first, lost] }));
"""


@pytest.fixture(scope="module")
def produced() -> dict:
    node = shutil.which("node")
    if node is None:
        pytest.skip("no node on PATH: the browser client's pure functions run under Node 20")
    out = subprocess.run(
        [node, "--input-type=module", "-e", SCRIPT], cwd=ROOT, capture_output=True, text=True, check=True
    )
    return dict(json.loads(out.stdout))


def _node_map(module: str, call: str, items: list[Any]) -> list[Any]:
    """``items`` through a web/src module's function under Node: ``call`` is its body for one ``h``."""
    node = shutil.which("node")
    if node is None:
        pytest.skip("no node on PATH: the browser client's pure functions run under Node 20")
    script = (
        f"import * as m from './web/src/{module}';"
        "const items = JSON.parse(process.argv[1]);"
        f"console.log(JSON.stringify(items.map((h, i) => {call})));"
    )
    out = subprocess.run(
        [node, "--input-type=module", "-e", script, json.dumps(items)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    )
    return list(json.loads(out.stdout))


def test_the_client_frame_is_valid_and_its_palm_is_the_injected_one(produced: dict) -> None:
    first, lost = (decode(json.dumps(f)) for f in produced["frames"])
    assert isinstance(first, Frame) and isinstance(lost, Frame)
    hand = np.array(produced["hand"])  # WebXR frame: x right, y up, -z forward
    palm_xr = (hand[10] + hand[11]) / 2  # WebXR middle metacarpal and proximal: OpenXR's palm
    sample = frame_to_sample(first)
    palm_unity = np.array(first.joints[0])
    assert np.allclose(palm_unity, palm_xr * [1, 1, -1])
    assert first.tracked and not lost.tracked
    assert sample.t == pytest.approx(10.0)


def test_the_browser_clients_node_tests_pass() -> None:
    """web/test/*.test.js (frames, placement, interaction, replay, the XR frame) under `node --test`."""
    node = shutil.which("node")
    if node is None:
        pytest.skip("no node on PATH: the browser client's pure functions run under Node 20")
    tests = sorted(str(p) for p in (ROOT / "web" / "test").glob("*.test.js"))
    assert tests, "no node tests found in web/test"
    out = subprocess.run([node, "--test", *tests], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-2000:]


def test_the_page_sends_the_palm_of_the_hand_the_models_were_trained_on() -> None:
    """The synthetic hand (ahead/synth/hand_model.py, the training data's) without its palm, as WebXR
    reports hands: the palm the page rebuilds is the model's palm joint, not the wrist-knuckle midpoint
    it used to send (about 6 mm away in this hand; the issue measured 1.8 cm on Quest hands)."""
    rng = np.random.default_rng(5)
    hands, palms = [], []
    for _ in range(8):
        q = rng.normal(size=4)
        palm = rng.uniform([-0.3, 0.0, -0.3], [0.3, 0.4, 0.3])
        unity = hand_joints(palm, q / np.linalg.norm(q), rng.uniform(0.01, 0.09), rng.uniform(0.85, 1.15))
        hands.append((unity[1:] * [1, 1, -1]).tolist())  # WebXR: no palm, z mirrored
        palms.append(unity[0])
    viewer = "{ position: [0, 0.5, -0.6], orientation: [0, 0, 0, 1] }"
    frames = [decode(json.dumps(f)) for f in _node_map("xrframe.js", f"m.frameFromXR(i, h, {viewer})", hands)]
    for f, palm, hand in zip(frames, palms, hands, strict=True):
        assert isinstance(f, Frame)
        assert np.allclose(f.joints[0], palm, atol=1e-9)
        wrist_knuckle = (np.array(hand[0]) + np.array(hand[11])) / 2 * [1, 1, -1]
        assert np.linalg.norm(wrist_knuckle - palm) > 0.004  # the definition the page used to send


def test_the_pages_palm_normal_is_the_hand_models_for_either_hand() -> None:
    """web/src/interaction.js palmNormal (what tells a palm-down pinch from the Quest's palm-facing
    system gesture) on the synthetic hand at random orientations, and on its mirror image as a left
    hand: the normal is the model's (ahead/synth/hand_model.py PALM_NORMAL, turned with the hand)."""
    from ahead.core.geometry import rotate
    from ahead.synth.hand_model import PALM_NORMAL

    rng = np.random.default_rng(9)
    hands, normals = [], []
    for _ in range(12):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        joints = hand_joints(rng.uniform(-0.3, 0.3, 3), q, rng.uniform(0.01, 0.09), rng.uniform(0.85, 1.15))
        n = rotate(q, PALM_NORMAL)
        hands.append({"side": "right", "joints": joints.tolist()})
        normals.append(n)
        hands.append({"side": "left", "joints": (joints * [-1, 1, 1]).tolist()})  # mirrored in x
        normals.append(n * [-1, 1, 1])
    got_normals = _node_map("interaction.js", "m.palmNormal(h.joints, h.side)", hands)
    for got, want in zip(got_normals, normals, strict=True):
        assert float(np.dot(got, want)) > 0.9, (got, want)  # knuckle-plane normal vs the model's
