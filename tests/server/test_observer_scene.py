"""With `--robot sim` the observers' scene follows the simulated boxes the arm carries (issue 23 item 6):
at 10 Hz while they move, within 1 cm of the simulator, to observers only; the controller's scene (the
operator's world) never moves."""

from __future__ import annotations

import asyncio
import json
import math
import time
from typing import Any

import numpy as np
import pytest
from websockets.asyncio.client import connect

from ahead.client import HeadsetClient
from ahead.core.scene import Scene
from ahead.synth.scripted import scripted_trials
from tests.polling import until

pytestmark = [pytest.mark.asyncio, pytest.mark.timeout(120)]


async def test_the_observers_scene_follows_the_boxes_the_simulated_arm_carries(
    running_service: Any, scene: Scene
) -> None:
    obj, slot = scene.object_ids[0], scene.slot_ids[0]
    first = scene.objects[0]
    messages = list(scripted_trials(scene, [(obj, slot)]))
    # the wall clock: the arm finishes its place after the operator's last frame
    async with running_service(robot={"type": "sim"}, intent={"type": "nearest"}) as service:
        observer = await connect(service.url)
        await observer.send(
            json.dumps(
                {"type": "hello", "protocol": "1.5", "client": "twin", "tracking_hz": 60, "role": "observer"}
            )
        )
        scenes: list[tuple[float, dict[str, Any]]] = []

        async def watch() -> None:
            async for raw in observer:
                msg = json.loads(raw)
                if msg["type"] == "scene":
                    scenes.append((time.monotonic(), msg))

        watching = asyncio.create_task(watch())
        sim: Any = service.robot  # the physics thread steps its world: query it through inspect()
        async with HeadsetClient(service.url) as headset:
            await headset.stream([(m.t, m) for m in messages], speed=1.0)

            def in_slot() -> bool:
                return bool(sim.inspect(lambda w: w.object_in_slot(obj, slot)))

            await until(in_slot, "the simulated box in its slot", timeout=30)
            at_rest = service.state.calibration.point_to_headset(sim.inspect(lambda w: w.object_pose(obj)[0]))
            await until(
                lambda: math.dist(position(scenes[-1][1], obj), at_rest) < 0.01,
                "the observers' scene with the box where the simulator put it",
            )
            controller_scene = headset.received.scene
        watching.cancel()
        await observer.close()

    start = position(scenes[0][1], obj)
    assert math.dist(start, first.position) < 1e-9  # the first one is the headset's scene
    assert math.dist(at_rest, start) > 0.1  # it was carried
    # while the box moves it is sent at 10 Hz (a box slower than 2 cm/s, FOLLOW_MOVE_M per update,
    # waits for the next 2 mm): within the carry (a pause over 1 s splits it) the median update gap
    # is 0.1 s and none is over 0.5 s
    moving = [t for (t, m), (_, b) in zip(scenes[1:], scenes, strict=False) if moved(m, b, obj) > 0.002]
    assert len(moving) >= 5, len(moving)
    gaps = np.diff(moving)
    carry = gaps[gaps < 1.0]
    assert np.median(carry) < 0.15 and np.max(carry) < 0.5, gaps
    # the other boxes stayed where the scene has them; the controller never got a moved scene
    for o in scene.objects:
        if o.id != obj:
            assert math.dist(position(scenes[-1][1], o.id), o.position) < 0.01, o.id
    assert controller_scene is not None
    assert math.dist(position(controller_scene, obj), first.position) < 1e-9


def position(msg: dict[str, Any], id: str) -> tuple[float, float, float]:
    (o,) = [o for o in msg["objects"] if o["id"] == id]
    return tuple(o["position"])  # type: ignore[return-value]


def moved(msg: dict[str, Any], before: dict[str, Any], id: str) -> float:
    return math.dist(position(msg, id), position(before, id))
