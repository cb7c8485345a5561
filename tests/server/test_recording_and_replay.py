"""Sessions are recorded; a recording replayed into a fresh server gives the same intents."""

from __future__ import annotations

import asyncio
from pathlib import Path
from typing import Any

import pytest

from ahead.client import HeadsetClient
from ahead.protocol.messages import Frame
from ahead.recording import read_messages, summarize
from ahead.replay import replay

pytestmark = pytest.mark.asyncio


async def record_session(running_service: Any, messages: list[Any], tmp_path: Path) -> Path:
    async with running_service() as service, HeadsetClient(service.url, client="recorded") as client:
        await client.send_all(messages)
        await client.wait_for_intents(sum(isinstance(m, Frame) for m in messages))
    await asyncio.sleep(0)
    files = sorted((tmp_path / "recordings").glob("*.mcap"))
    assert len(files) == 1
    return files[0]


async def test_session_is_recorded_with_every_topic(
    running_service: Any, trial_messages: Any, tmp_path: Path
) -> None:
    path = await record_session(running_service, trial_messages, tmp_path)
    summary = summarize(path)
    frames = sum(isinstance(m, Frame) for m in trial_messages)
    assert summary.complete
    assert summary.topics["/frame"] == frames
    assert summary.topics["/intent"] == frames
    assert summary.topics["/event"] == 3  # grasp, slot_entry, release
    assert {"/hello", "/welcome", "/scene"} <= set(summary.topics)
    assert summary.metadata["ahead.session"]["client"] == "recorded"
    first = next(read_messages(path, topics={"/frame"}))
    assert first.publish_time_ns == round(trial_messages[0].t * 1e9)
    assert len(first.data["joints"]) == 26


@pytest.mark.parametrize("speed", [0.0, 8.0])
async def test_replay_reproduces_the_recorded_intents(
    running_service: Any, trial_messages: Any, tmp_path: Path, speed: float
) -> None:
    path = await record_session(running_service, trial_messages, tmp_path)
    async with running_service(recording__enabled=False) as fresh:
        result = await replay(path, fresh.url, speed=speed)
    comparison = result.compare()
    assert result.frames == sum(isinstance(m, Frame) for m in trial_messages)
    assert comparison.compared == result.frames
    assert comparison.identical, comparison.describe()
    assert result.received.errors == []


async def test_replay_is_paced_in_real_time(
    running_service: Any, trial_messages: Any, tmp_path: Path
) -> None:
    path = await record_session(running_service, trial_messages[:90], tmp_path)
    async with running_service(recording__enabled=False) as fresh:
        result = await replay(path, fresh.url, speed=4.0)
    # ~1.5 s of frames at 4x is ~0.37 s; unpaced it would take a few tens of ms.
    assert result.wall_s > 0.25
