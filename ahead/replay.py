"""Replay a recorded session into a running server, as the headset sent it.

The client messages (frames, events, selections) are sent in their recorded order, spaced as their
headset timestamps were, divided by ``speed`` (``speed=0`` sends as fast as the server takes them).
The server's answers are collected, so a replay can be checked against the intents in the recording:
the pipeline works on headset timestamps, so the same frames give the same intents at any speed.
Frames the live session shed (a newer frame had arrived before they were handled,
``ahead.server.backlog``: a ``/shed`` record after the newest frame's ``/frame`` counts the ``/frame``
records before it that were shed) are left out, and the replay says
``hello.realtime: false``, so that the service sheds none of its own: it is given exactly the frames
the live pipeline ran on.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tqdm import tqdm

from ahead.client import HeadsetClient, Received
from ahead.errors import RecordingError
from ahead.recording import read_messages

INPUT_TOPICS = ("/frame", "/event", "/select")


@dataclass
class Comparison:
    compared: int
    same_top1: int
    same_ready: int
    max_prob_diff: float
    missing: int  # recorded intents with no replayed counterpart (or the reverse)

    @property
    def identical(self) -> bool:
        return (
            self.missing == 0
            and self.same_top1 == self.compared
            and self.same_ready == self.compared
            and self.max_prob_diff <= 1e-6
        )

    def describe(self) -> str:
        if self.identical:
            return f"all {self.compared} intents identical to the recording"
        return (
            f"{self.compared} intents compared: top-1 same for {self.same_top1}, readiness same for "
            f"{self.same_ready}, largest probability difference {self.max_prob_diff:.3g}, "
            f"{self.missing} unmatched"
        )


@dataclass
class ReplayResult:
    sent: int
    frames: int
    wall_s: float
    received: Received
    recorded_intents: list[dict[str, Any]] = field(default_factory=list)

    def compare(self) -> Comparison:
        return compare_intents(self.recorded_intents, self.received.intents)


def compare_intents(recorded: list[dict[str, Any]], replayed: list[dict[str, Any]]) -> Comparison:
    n = min(len(recorded), len(replayed))
    same_top1 = sum(recorded[i]["top1"] == replayed[i]["top1"] for i in range(n))
    same_ready = sum(recorded[i]["ready"] == replayed[i]["ready"] for i in range(n))
    diff = 0.0
    for i in range(n):
        a, b = recorded[i]["probs"], replayed[i]["probs"]
        if len(a) != len(b):
            diff = max(diff, 1.0)
        elif a:
            diff = max(diff, max(abs(x - y) for x, y in zip(a, b, strict=True)))
    return Comparison(n, same_top1, same_ready, diff, abs(len(recorded) - len(replayed)))


async def replay(
    path: Path,
    url: str,
    *,
    speed: float = 1.0,
    auth_token: str | None = None,
    progress: bool = False,
    client_name: str = "ahead-replay",
) -> ReplayResult:
    if speed < 0:
        raise ValueError("speed must be >= 0 (0 sends as fast as possible)")
    hello: dict[str, Any] = {}
    recorded_intents: list[dict[str, Any]] = []
    inputs: list[tuple[int, str, dict[str, Any]]] = []
    for rec in read_messages(path):
        if rec.topic == "/hello" and not hello:
            hello = rec.data
        elif rec.topic == "/intent":
            recorded_intents.append(rec.data)
        elif rec.topic in INPUT_TOPICS:
            # Pace by the headset's own clock (publish time), not by when the messages happened to arrive.
            inputs.append((rec.publish_time_ns, rec.topic, rec.data))
        elif rec.topic == "/shed":  # the frames recorded before the newest one never reached the pipeline
            _unshed(inputs, rec.data, path)
    if not inputs:
        raise RecordingError(f"{path} holds no frames, events or selections to replay")
    client = HeadsetClient(
        url,
        client=client_name,
        tracking_hz=float(hello.get("tracking_hz", 60.0)),
        handedness=hello.get("handedness", "right"),
        auth_token=auth_token,
    )
    frames = sum(1 for _, topic, _ in inputs if topic == "/frame")
    start = time.perf_counter()
    async with client:
        bar = tqdm(total=len(inputs), desc=f"replay {path.name}", unit="msg", disable=not progress)
        await client.stream(
            ((t_ns / 1e9, _without_nulls(data)) for t_ns, _, data in inputs), speed, bar.update
        )
        bar.close()
        await client.wait_for_intents(frames, timeout=10.0 + frames / 200)
    return ReplayResult(len(inputs), frames, time.perf_counter() - start, client.received, recorded_intents)


def _unshed(inputs: list[tuple[int, str, dict[str, Any]]], shed: dict[str, Any], path: Path) -> None:
    """Drop the ``shed["count"]`` frames before the newest input, which is the frame handled instead."""
    n = int(shed.get("count", 0))
    run = inputs[-1 - n :]
    if (
        n < 1
        or len(run) != n + 1
        or any(topic != "/frame" for _, topic, _ in run)
        or (run[0][2].get("t"), run[-2][2].get("t"), run[-1][2].get("t"))
        != (shed.get("first_t"), shed.get("last_t"), shed.get("newer_t"))
    ):
        raise RecordingError(
            f"{path}: a /shed record (count {n}, newer_t {shed.get('newer_t')}) does not follow the "
            "frames it names: the recording was edited or is damaged; replay the original recording"
        )
    del inputs[-1 - n : -1]


def _without_nulls(data: dict[str, Any]) -> str:
    import json

    # Recordings keep every field; the wire form leaves unset optional fields out.
    return json.dumps({k: v for k, v in data.items() if v is not None})
