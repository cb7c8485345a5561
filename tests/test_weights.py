"""The shipped weights: the default config serves them, and they find the target of a reach that no
training operator made (the scripted reach is analytic motion, not a synthetic person)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import onnx

from ahead.client import HeadsetClient
from ahead.protocol.messages import Event, Frame

ROOT = Path(__file__).resolve().parent.parent


def test_shipped_models_carry_their_provenance() -> None:
    for target in ("object", "slot"):
        meta = {p.key: p.value for p in onnx.load(ROOT / "weights" / f"ahead-{target}.onnx").metadata_props}
        assert meta["ahead.target"] == target
        assert meta["ahead.participants"] == ",".join(sorted(f"broad:{k}" for k in range(1, 97)))
        assert "relational" in meta["ahead.model_args"]


async def test_default_service_predicts_the_reached_object_and_slot(
    running_service: Any, trial_messages: Any
) -> None:
    grasp = next(i for i, m in enumerate(trial_messages) if isinstance(m, Event) and m.kind == "grasp")
    release = next(i for i, m in enumerate(trial_messages) if isinstance(m, Event) and m.kind == "release")
    frames_before = {
        "grasp": sum(isinstance(m, Frame) for m in trial_messages[:grasp]),
        "release": sum(isinstance(m, Frame) for m in trial_messages[:release]),
    }
    frames = sum(isinstance(m, Frame) for m in trial_messages)
    async with running_service() as service:
        assert service.config.intent["type"] == "ahead"
        async with HeadsetClient(service.url) as client:
            scene = client.received.scene
            assert scene is not None
            await client.send_all(trial_messages)
            await client.wait_for_intents(frames)
    intents = client.received.intents
    target_object, target_slot = scene["objects"][0]["id"], scene["slots"][0]["id"]
    # The last five frames before each event, when the hand is at the target.
    assert [i["top1"] for i in intents[frames_before["grasp"] - 5 : frames_before["grasp"]]] == [
        target_object
    ] * 5
    assert [i["top1"] for i in intents[frames_before["release"] - 5 : frames_before["release"]]] == [
        target_slot
    ] * 5
