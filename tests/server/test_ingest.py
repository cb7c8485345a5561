"""Wiring tests: a real service on 127.0.0.1 and the real `websockets` client."""

from __future__ import annotations

import asyncio
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from websockets.asyncio.client import connect
from websockets.exceptions import ConnectionClosed

from ahead.client import ClientError, HeadsetClient
from ahead.protocol.messages import PROTOCOL_VERSION, Frame
from ahead.recording import read_messages
from tests.polling import until

pytestmark = pytest.mark.asyncio


def frame_json(t: float, **changes: Any) -> dict[str, Any]:
    msg: dict[str, Any] = {
        "type": "frame",
        "t": t,
        "joints": [[0.1, 0.1, -0.4 + 0.001 * i] for i in range(26)],
        "head": {"position": [0.0, 0.45, -0.65], "rotation": [0.0, 0.0, 0.0, 1.0]},
    }
    msg.update(changes)
    return msg


async def next_of(ws: Any, kind: str, timeout: float = 3.0) -> dict[str, Any]:
    async with asyncio.timeout(timeout):
        while True:
            msg = json.loads(await ws.recv())
            if msg["type"] == kind:
                return dict(msg)


async def open_raw(url: str, **hello: Any) -> Any:
    ws = await connect(url)
    await ws.send(
        json.dumps({"type": "hello", "protocol": "1.0", "client": "test", "tracking_hz": 60, **hello})
    )
    return ws


async def test_handshake_sends_welcome_then_scene(running_service: Any) -> None:
    async with running_service() as service:
        ws = await open_raw(service.url)
        welcome = json.loads(await ws.recv())
        scene = json.loads(await ws.recv())
        await ws.close()
    assert welcome["type"] == "welcome"
    assert welcome["protocol"] == PROTOCOL_VERSION  # a 1.0 client is served by the newest 1.x server
    assert welcome["mode"] == "serve"
    assert welcome["role"] == "controller"
    assert welcome["window"] == {"frames": 30, "seconds": 0.5}
    assert welcome["intent"] == "ahead"  # the default config serves the shipped model
    assert welcome["robot"] is None
    assert welcome["interface"] is None and welcome["dwell"] is None  # no robot, nothing to steer
    assert scene["type"] == "scene"
    assert [o["id"] for o in scene["objects"]][:2] == ["red_box", "blue_box"]
    assert len(scene["slots"]) == 6


@pytest.mark.parametrize(
    ("interface", "dwell"), [("headset", None), ("ui", None), ("dwell", {"dwell_s": 0.8, "radius": 0.12})]
)
async def test_welcome_names_the_interface_and_the_dwell_rule(
    running_service: Any, interface: str, dwell: dict[str, float] | None
) -> None:
    block: dict[str, Any] = {"type": interface}
    if dwell:
        block |= dwell
    async with running_service(robot={"type": "sim", "clock": "headset"}, interface=block) as service:
        ws = await open_raw(service.url)
        welcome = await next_of(ws, "welcome")
        await ws.close()
    assert welcome["interface"] == interface
    assert welcome["dwell"] == dwell


async def test_every_frame_gets_an_intent_and_the_nearest_wins(
    running_service: Any, trial_messages: Any
) -> None:
    seen: list[str] = []  # every message, in order, as the client's on_message saw it arrive
    async with (
        running_service() as service,
        HeadsetClient(service.url, on_message=lambda m: seen.append(m["type"])) as client,
    ):
        await client.send_all(trial_messages)
        frames = [m for m in trial_messages if isinstance(m, Frame)]
        await client.wait_for_intents(len(frames))
    intents = client.received.intents
    assert [i["t"] for i in intents] == [f.t for f in frames]
    assert seen[:2] == ["welcome", "scene"] and seen.count("intent") == len(frames)
    assert intents[0]["ready"] is False and intents[0]["hold_reason"] == "warming_up"
    ready = [i for i in intents if i["ready"]]
    assert len(ready) > len(frames) - 40
    assert all(math.isclose(sum(i["probs"]), 1.0, abs_tol=1e-5) for i in ready)
    # Just before the grasp the palm is at the first object: Nearest must say so.
    grasp_t = next(m.t for m in trial_messages if getattr(m, "kind", None) == "grasp")
    before = [i for i in ready if i["t"] <= grasp_t][-1]
    assert before["phase"] == "object" and before["top1"] == "red_box"
    after = [i for i in ready if i["t"] > grasp_t + 0.05]
    assert after and after[0]["phase"] == "slot"
    assert client.received.errors == []


BAD_MESSAGES: list[tuple[str, str, str]] = [
    ("{not json", "bad_json", "$"),
    ("[1, 2, 3]", "not_object", "$"),
    ('{"t": 1.0}', "missing_type", "type"),
    ('{"type": "teleport"}', "unknown_type", "type"),
    (json.dumps(frame_json(5.0, joints=[[0, 0, 0]] * 25)), "invalid_field", "joints"),
    (json.dumps(frame_json(5.0)).replace("0.45", "NaN", 1), "invalid_field", "head.position.1"),
    (json.dumps(frame_json(5.0)).replace("0.45", "Infinity", 1), "invalid_field", "head.position.1"),
    (json.dumps(frame_json(5.0, joints=[[0, 0, 0]] * 25 + [[0, 50.0, 0]])), "invalid_field", "joints.25.1"),
    (
        json.dumps(frame_json(5.0, head={"position": [0, 0, 0], "rotation": [0, 0, 0, 0.5]})),
        "invalid_field",
        "head.rotation",
    ),
    (json.dumps(frame_json(5.0, jionts=[])), "invalid_field", "jionts"),
    (json.dumps(frame_json(-1.0)), "invalid_field", "t"),
    (json.dumps(frame_json(0.5)), "timestamp_backwards", "t"),  # the connection already sent t = 1.0
    (
        json.dumps({"type": "event", "t": 2.0, "kind": "grasp", "object_id": "no_such_box"}),
        "unknown_object",
        "object_id",
    ),
    (
        json.dumps({"type": "event", "t": 2.0, "kind": "release", "object_id": "red_box"}),
        "invalid_event",
        "object_id",
    ),
    (
        json.dumps({"type": "hello", "protocol": "1.0", "client": "again", "tracking_hz": 60}),
        "duplicate_hello",
        "type",
    ),
    (json.dumps(frame_json(5.0, pad="x" * 70_000)), "too_large", "$"),
    # trial_* events belong to data collection, which this server is not doing
    (json.dumps({"type": "event", "t": 2.0, "kind": "trial_start"}), "invalid_event", "kind"),
]


@pytest.mark.parametrize(
    ("raw", "code", "field"), BAD_MESSAGES, ids=[c + ":" + f for _, c, f in BAD_MESSAGES]
)
async def test_bad_input_is_answered_and_the_connection_survives(
    running_service: Any, raw: str, code: str, field: str
) -> None:
    async with running_service() as service:
        ws = await open_raw(service.url)
        await next_of(ws, "scene")
        await ws.send(json.dumps({**frame_json(1.0), "seq": 1}))
        await next_of(ws, "intent")
        await ws.send(raw)
        error = await next_of(ws, "error")
        assert (error["code"], error["field"]) == (code, field), error
        assert error["fatal"] is False
        assert error["message"]
        # Still alive: a valid frame after the bad one is served.
        await ws.send(json.dumps(frame_json(6.0, seq=99)))
        intent = await next_of(ws, "intent")
        assert intent["t"] == 6.0
        await ws.close()
        assert not service.pipeline.failures and not any(service.pipeline.errors.values())


async def test_error_echoes_seq(running_service: Any) -> None:
    async with running_service() as service:
        ws = await open_raw(service.url)
        await next_of(ws, "scene")
        await ws.send(json.dumps(frame_json(1.0, seq=41, joints=[])))
        error = await next_of(ws, "error")
        await ws.close()
    assert error["seq"] == 41


async def test_messages_before_hello_are_refused_not_fatal(running_service: Any) -> None:
    async with running_service() as service:
        ws = await connect(service.url)
        await ws.send(json.dumps(frame_json(1.0)))
        error = await next_of(ws, "error")
        assert error["code"] == "hello_required"
        await ws.send(json.dumps({"type": "hello", "protocol": "1.0", "client": "late", "tracking_hz": 60}))
        assert (await next_of(ws, "welcome"))["role"] == "controller"
        await ws.close()


async def test_unknown_major_version_is_refused(running_service: Any) -> None:
    async with running_service() as service:
        ws = await open_raw(service.url, protocol="2.0")
        error = await next_of(ws, "error")
        assert error["code"] == "unsupported_version" and error["fatal"] is True
        assert PROTOCOL_VERSION in error["message"]
        with pytest.raises(ConnectionClosed) as closed:
            await ws.recv()
    assert closed.value.rcvd is not None and closed.value.rcvd.code == 1008


async def test_newer_minor_version_is_accepted(running_service: Any) -> None:
    async with running_service() as service:
        ws = await open_raw(service.url, protocol="1.99")
        welcome = await next_of(ws, "welcome")
        await ws.close()
    assert welcome["protocol"] == PROTOCOL_VERSION


async def test_rate_limit_drops_the_excess_and_keeps_the_connection(running_service: Any) -> None:
    async with running_service(server__max_rate_hz=20.0, server__rate_burst_s=1.0) as service:
        ws = await open_raw(service.url)
        await next_of(ws, "scene")
        for i in range(60):  # burst allowance is max(10, rate x burst_s) = 20 messages
            await ws.send(json.dumps(frame_json(1.0 + i / 60)))
        error = await next_of(ws, "error")
        assert error["code"] == "rate_limited"
        # A fixed wait on purpose: the token bucket refills with wall time (6 tokens in 0.3 s at 20 Hz).
        await asyncio.sleep(0.3)
        await ws.send(json.dumps(frame_json(2.0)))  # after the burst's last t (< 5 s: no clock jump)
        while (await next_of(ws, "intent"))["t"] != 2.0:
            pass
        await ws.close()


async def test_second_controller_is_refused_and_an_observer_is_served(
    running_service: Any, trial_messages: Any
) -> None:
    async with running_service() as service, HeadsetClient(service.url, client="first") as first:
        with pytest.raises(ClientError, match="controller_busy"):
            async with HeadsetClient(service.url, client="second"):
                pass
        async with HeadsetClient(service.url, client="watcher", role="observer") as observer:
            assert observer.received.welcome is not None
            assert observer.received.welcome["role"] == "observer"
            await first.send_all(trial_messages[:40])
            await first.wait_for_intents(40)
            await observer.wait_for_intents(40)
            await observer.send(json.dumps(frame_json(1.0)))
            await observer.wait_until(lambda r: bool(r.errors))
        assert [e["code"] for e in observer.received.errors] == ["observer_read_only"]
        assert [i["t"] for i in observer.received.intents] == [i["t"] for i in first.received.intents]


async def test_controller_slot_frees_when_it_disconnects(running_service: Any) -> None:
    async with running_service() as service:
        async with HeadsetClient(service.url, client="first"):
            pass
        await until(lambda: service.controller is None, "the server to free the controller slot")
        async with HeadsetClient(service.url, client="second") as second:
            assert second.received.welcome is not None


async def test_auth_token_is_required_when_configured(running_service: Any, tmp_path: Path) -> None:
    async with running_service(server__auth_token="s3cret-token") as service:
        for token in (None, "wrong-token"):
            ws = await open_raw(service.url, **({"auth_token": token} if token else {}))
            error = await next_of(ws, "error")
            assert (error["code"], error["field"], error["fatal"]) == ("auth_failed", "auth_token", True)
            with pytest.raises(ConnectionClosed):
                await ws.recv()
        async with HeadsetClient(service.url, auth_token="s3cret-token") as ok:
            assert ok.received.welcome is not None
    # the accepted session's recording keeps its hello, without the secret
    (recording,) = (tmp_path / "recordings").glob("*.mcap")
    assert b"s3cret-token" not in recording.read_bytes()
    (hello,) = [m.data for m in read_messages(recording, topics=["/hello"])]
    assert hello["auth_token"] == "<redacted>"


async def test_silent_connection_is_closed_after_hello_timeout(running_service: Any) -> None:
    async with running_service(server__hello_timeout_s=0.2) as service:
        ws = await connect(service.url)
        error = await next_of(ws, "error")
        assert error["code"] == "hello_timeout"
        with pytest.raises(ConnectionClosed):
            await ws.recv()


async def test_left_handed_session_is_served(running_service: Any, trial_messages: Any) -> None:
    """hello.handedness = left mirrors hand and scene together (exactly tested in tests/core), so a
    distance-based plugin predicts the same as for the unmirrored session."""
    frames = [m for m in trial_messages if isinstance(m, Frame)][:120]
    got = {}
    async with running_service(intent={"type": "nearest"}) as service:
        for hand in ("right", "left"):
            async with HeadsetClient(service.url, handedness=hand) as client:
                await client.send_all(frames)
                await client.wait_for_intents(len(frames))
            got[hand] = [(i["ready"], i["top1"]) for i in client.received.intents]
            await until(lambda: service.controller is None, "the server to free the controller slot")
    assert got["left"] == got["right"]
    assert sum(ready for ready, _ in got["left"]) > 80


async def test_observers_see_the_operator_decimated_and_the_controller_never_does(
    running_service: Any,
) -> None:
    """Protocol 1.5: the observers' twins get the operator's head and hand (`operator`), at most
    `server.operator_hz` per second of headset time, each the very frame the controller sent."""
    async with running_service() as service:
        observer = await open_raw(service.url, role="observer")
        await next_of(observer, "welcome")
        # realtime false: every frame served, not only the newest of a burst (protocol 1.7)
        controller = await open_raw(service.url, handedness="left", realtime=False)
        await next_of(controller, "scene")
        sent = {}
        for i in range(91):  # 1 s of headset time at 90 Hz, sent as fast as the socket takes it
            t = 10.0 + i / 90
            msg = frame_json(t, joints=[[0.1 + 0.01 * i, 0.1, -0.4 + 0.001 * k] for k in range(26)])
            sent[t] = msg
            await controller.send(json.dumps(msg))
        await until(lambda: service.counters["frames"] >= 91, "the 91 frames served")
        got: list[dict[str, Any]] = []
        async with asyncio.timeout(5.0):
            while len(got) < service.counters["operator_sent"]:
                msg = json.loads(await observer.recv())
                if msg["type"] == "operator":
                    got.append(msg)
        to_controller: list[str] = []
        with pytest.raises(TimeoutError):
            async with asyncio.timeout(0.3):
                while True:
                    to_controller.append(json.loads(await controller.recv())["type"])
        await controller.close()
        await observer.close()
    assert "operator" not in to_controller
    assert 30 <= len(got) <= 31  # 30 Hz over 1 s of frames (the first one included)
    for m in got:
        frame = sent[m["t"]]
        assert m["joints"] == frame["joints"] and m["head"] == frame["head"]
        assert m["handedness"] == "left" and m["tracked"] is True
    gaps = np.diff([m["t"] for m in got])
    assert gaps.min() >= 1 / 30 - 1e-9 and gaps.max() < 1 / 30 + 1 / 90 + 1e-9
