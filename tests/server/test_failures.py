"""A stage that fails is a bug, and it is not swallowed: the client is told (a fatal
``internal_error``), the session ends, the robot holds, the counters and the recording show it."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from websockets.exceptions import ConnectionClosed

from ahead.recording import format_summary, summarize
from tests.polling import until
from tests.server.test_ingest import frame_json, next_of, open_raw

pytestmark = pytest.mark.asyncio


async def test_a_failing_stage_ends_the_session_with_a_fatal_error(
    running_service: Any, tmp_path: Path
) -> None:
    # A real configuration bug: the resampler cuts 20-frame windows, the shipped model takes 30,
    # so the model refuses the first ready window.
    async with running_service(window__frames=20, robot={"type": "sim", "clock": "headset"}) as service:
        ws = await open_raw(service.url)
        await next_of(ws, "scene")
        error = None
        with pytest.raises(ConnectionClosed) as closed:
            for k in range(120):
                await ws.send(json.dumps(frame_json(1.0 + k / 60)))
                while error is None:  # read what came back for this frame (an intent, or the error)
                    msg = json.loads(await ws.recv())
                    if msg["type"] == "error":
                        error = msg
                    if msg["type"] in ("intent", "error"):
                        break
        assert closed.value.rcvd is not None and closed.value.rcvd.code == 1011
        assert error is not None and error["code"] == "internal_error" and error["fatal"] is True
        assert "stage 'intent' failed" in error["message"]
        assert "takes windows of 30 frames" in error["message"]
        await until(lambda: service.controller is None, "the session to end")
        assert service.pipeline.errors["intent"] == 1 and service.counters["failed_sessions"] == 1
        # the arm was told to hold, and the session's state started over
        controller = service.pipeline.control
        assert controller is not None and controller.controller.transitions[-1].reason == "session ended"
        assert service.state.session_id is None
        # a new session may start at once
        ws2 = await open_raw(service.url)
        assert json.loads(await ws2.recv())["type"] == "welcome"
        await ws2.close()
    # two recordings (the failed session, the next one), named by the second and a random id
    summaries = [summarize(p) for p in (tmp_path / "recordings").glob("*.mcap")]
    assert sorted(len(s.errors) for s in summaries) == [0, 1]
    [failed] = [s for s in summaries if s.errors]
    assert failed.errors == {"internal_error": 1}
    assert "SESSION FAILED: stage 'intent' failed" in format_summary(failed)
