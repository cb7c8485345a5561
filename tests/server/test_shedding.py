"""Fresh frames first, over real sockets on 127.0.0.1 (issue 25): a live controller's frames that
back up are shed, only the newest is handled; events keep their order; the recording, ``ahead
inspect`` and ``ahead replay`` know which were shed."""

from __future__ import annotations

import asyncio
import json
import signal
import ssl
import subprocess
import threading
import time
from pathlib import Path
from typing import Any

import pytest
from websockets.asyncio.client import connect
from websockets.sync.client import connect as sync_connect

from ahead.recording import format_summary, read_messages, summarize
from ahead.replay import replay
from tests.polling import until
from tests.server.test_ingest import frame_json
from tests.serving import start_serve

pytestmark = pytest.mark.asyncio

N_BURST = 700  # 440 kB: more than the transport reads at once (256 kB)
HELLO = {"type": "hello", "protocol": "1.7", "client": "test", "tracking_hz": 90}


def _sync_open(url: str, ssl_context: ssl.SSLContext | None = None, **hello: Any) -> Any:
    """A headset as docs/protocol.md describes it, on a thread of its own: it can write while the
    service's event loop stands still."""
    ws = sync_connect(url, ssl=ssl_context, legacy=True)  # closed by the test, not by a with block
    ws.send(json.dumps({**HELLO, **hello}))
    kinds = [json.loads(ws.recv(timeout=5))["type"] for _ in range(2)]
    assert kinds == ["welcome", "scene"], kinds
    return ws


async def _frozen_while(send: Any) -> None:
    """Run ``send`` on another thread while this event loop (the service's) does nothing at all."""
    thread = threading.Thread(target=send)
    thread.start()
    thread.join(timeout=10)  # blocks the loop: what the thread writes waits in the kernel
    assert not thread.is_alive()


@pytest.fixture(params=["ws", "wss"])
def scheme(request: pytest.FixtureRequest) -> str:
    """Plain and over TLS: a Quest's browser opens WebXR sockets only over TLS (wss://), where the bytes
    that back up also wait, still encrypted, inside the TLS transport."""
    return str(request.param)


def _tls(scheme: str, request: pytest.FixtureRequest) -> tuple[dict[str, str], ssl.SSLContext | None]:
    """The service's TLS settings and the client's context for ``scheme``."""
    if scheme == "ws":
        return {}, None
    cert, key = request.getfixturevalue("certificate")
    return {"tls_cert": str(cert), "tls_key": str(key)}, ssl.create_default_context(cafile=str(cert))


async def test_a_backlog_is_answered_with_its_newest_frame_and_events_keep_their_order(
    running_service: Any, scene: Any, tmp_path: Path, scheme: str, request: pytest.FixtureRequest
) -> None:
    obj = scene.object_ids[0]
    tls, context = _tls(scheme, request)
    async with running_service(**{f"server__{k}": v for k, v in tls.items()}) as service:
        assert service.url.startswith(f"{scheme}://")
        ws = await asyncio.to_thread(_sync_open, service.url, context)
        burst = [frame_json(1.0 + k / 90) for k in range(5)]
        burst.append({"type": "event", "t": 1.0 + 4.5 / 90, "kind": "grasp", "object_id": obj})
        burst += [frame_json(1.0 + k / 90) for k in range(5, 10)]
        await _frozen_while(lambda: [ws.send(json.dumps(m)) for m in burst])
        await until(lambda: service.counters["frames"] + service.counters["frames_shed"] >= 10, "the burst")
        assert (service.counters["frames"], service.counters["frames_shed"]) == (2, 8)
        await asyncio.to_thread(ws.close)
        await until(lambda: service.controller is None, "the session to end")
    (path,) = (tmp_path / "recordings").glob("*.mcap")
    records = [
        (m.topic, m.data.get("t", m.data.get("count")))
        for m in read_messages(path, ["/frame", "/event", "/shed", "/intent"])
    ]
    t = [1.0 + k / 90 for k in range(10)]
    intents = [(topic, x) for topic, x in records if topic == "/intent"]
    assert intents == [("/intent", t[4]), ("/intent", t[9])]  # the newest before the grasp, the newest
    inputs = [(topic, x) for topic, x in records if topic != "/intent"]
    # every frame recorded as received; after the newest of each run, how many before it were shed
    frames = [("/frame", x) for x in t]
    grasp = ("/event", 1.0 + 4.5 / 90)
    assert inputs == [*frames[:5], ("/shed", 4), grasp, *frames[5:], ("/shed", 4)]
    summary = summarize(path)
    assert summary.shed_frames == 8 and summary.metadata["ahead.session"]["shed_frames"] == "true"
    assert "Shed       8 of 10 frames (80.0 %)" in format_summary(summary)

    # A replay sends what the live pipeline ran on (not the shed frames) and asks for no shedding:
    # the same intents, however fast it goes.
    async with running_service(recording__enabled=False) as fresh:
        result = await replay(path, fresh.url, speed=0)
    assert result.frames == 2 and result.compare().identical, result.compare().describe()


async def test_a_backlog_larger_than_one_read_is_shed_to_its_newest_frame(
    running_service: Any, scheme: str, request: pytest.FixtureRequest
) -> None:
    """700 frames (440 kB) queued at once: more than the transport reads in one go (256 kB), so the
    ingest has to look past websockets' queue; and more than the rate limit's old burst (400 messages,
    ``server.rate_burst_s`` of 1 s), which refused the newest of them. All but the newest are shed."""
    tls, context = _tls(scheme, request)
    async with running_service(**{f"server__{k}": v for k, v in tls.items()}) as service:
        ws = await asyncio.to_thread(_sync_open, service.url, context)
        burst = [json.dumps(frame_json(1.0 + k / 90)) for k in range(N_BURST)]
        await _frozen_while(lambda: [ws.send(m) for m in burst])
        await until(
            lambda: service.counters["frames"] + service.counters["frames_shed"] >= N_BURST, "the burst"
        )
        assert (service.counters["frames"], service.counters["frames_shed"]) == (1, N_BURST - 1)
        await asyncio.to_thread(ws.close)


async def test_over_tls_the_ciphertext_the_transport_holds_counts_as_unread(
    certificate: tuple[Path, Path],
) -> None:
    """While websockets' queue is full it pauses reading, but asyncio's TLS transport goes on reading
    ciphertext from the socket (up to 256 kB), where the kernel's count no longer sees it. A backlog
    that sits there is still a backlog: ``Readahead.unread`` counts it."""
    from websockets.asyncio.server import serve

    from ahead.server.backlog import Readahead
    from ahead.server.tls import server_context

    cert, key = certificate
    seen: list[tuple[int, int]] = []

    async def handler(ws: Any) -> None:
        ws.transport.pause_reading()  # what websockets does with a full queue
        readahead = Readahead(ws)
        await until(lambda: ws.transport.get_read_buffer_size() > 0, "ciphertext held by the transport")
        seen.append((readahead.unread(), ws.transport.get_read_buffer_size()))
        ws.transport.resume_reading()
        async for _ in ws:  # read what came, so that the client's close is read too
            pass

    async with serve(handler, "127.0.0.1", 0, ssl=server_context(cert, key)) as server:
        port = server.sockets[0].getsockname()[1]
        context = ssl.create_default_context(cafile=str(cert))
        async with connect(f"wss://127.0.0.1:{port}", ssl=context) as ws:
            for k in range(20):
                await ws.send(json.dumps(frame_json(1.0 + k / 90)))
            await until(lambda: bool(seen), "the server's look")
    ((unread, held),) = seen
    assert unread >= held > 0


async def test_without_shedding_every_frame_of_a_backlog_is_answered(running_service: Any) -> None:
    async with running_service(server__shed_frames=False) as service:
        ws = await asyncio.to_thread(_sync_open, service.url)
        await _frozen_while(lambda: [ws.send(json.dumps(frame_json(1.0 + k / 90))) for k in range(10)])
        await until(lambda: service.counters["frames"] >= 10, "every frame")
        assert service.counters["frames_shed"] == 0
        await asyncio.to_thread(ws.close)


async def test_a_replay_client_gets_every_frame_answered_and_the_welcome_says_so(
    running_service: Any,
) -> None:
    async with running_service() as service:
        ws = await connect(service.url)
        await ws.send(json.dumps({**HELLO, "realtime": False}))
        welcome = json.loads(await ws.recv())
        assert welcome["shed_frames"] is False
        await ws.close()
        live = await asyncio.to_thread(_sync_open, service.url)
        await asyncio.to_thread(live.close)
        await until(lambda: service.controller is None, "the first session to end")
        ws = await connect(service.url)
        await ws.send(json.dumps(HELLO))
        assert json.loads(await ws.recv())["shed_frames"] is True  # a client that says nothing: it sheds
        await ws.close()


# ---------------------------------------------------------------------------- a frozen service process


def _start_service(tmp_path: Path, *flags: str) -> tuple[subprocess.Popen[str], str]:
    return start_serve(tmp_path, "--intent", "nearest", *flags)


async def test_a_frozen_service_answers_fresh_frames_after_it_resumes_not_the_stale_ones(
    tmp_path: Path, scheme: str, request: pytest.FixtureRequest
) -> None:
    """SIGSTOP for a second while a headset streams at 90 Hz, then SIGCONT: at most one frame sent
    during the stall gets an intent, the session stays open and fresh frames are answered again."""
    tls, context = _tls(scheme, request)
    flags = [f"--{k.replace('_', '-')}={v}" for k, v in tls.items()]
    proc, url = _start_service(tmp_path, *flags)
    try:
        assert url.startswith(f"{scheme}://")
        async with connect(url, ssl=context) as ws:
            await ws.send(json.dumps(HELLO))
            assert [json.loads(await ws.recv())["type"] for _ in range(2)] == ["welcome", "scene"]
            answered: dict[float, float] = {}  # frame t -> when its intent arrived

            async def read() -> None:
                async for data in ws:
                    msg = json.loads(data)
                    if msg["type"] == "intent":
                        answered[msg["t"]] = time.monotonic()

            reader = asyncio.create_task(read())
            start = time.monotonic()
            stall: tuple[float, float] | None = None  # headset times sent while the service was stopped
            k = 0
            while time.monotonic() - start < 2.5:
                await asyncio.sleep(max(0.0, start + k / 90 - time.monotonic()))
                t = time.monotonic() - start
                if stall is None and t >= 0.5:
                    proc.send_signal(signal.SIGSTOP)
                    stall = (t, 0.0)
                elif stall is not None and stall[1] == 0.0 and t >= 1.5:
                    proc.send_signal(signal.SIGCONT)
                    stall = (stall[0], t)
                await ws.send(json.dumps(frame_json(t)))
                k += 1
            assert stall is not None and stall[1] > 0
            last_t = t
            await until(lambda: last_t in answered, "the last frame's intent", timeout=5.0)
            reader.cancel()
        in_stall = [t for t in answered if stall[0] <= t < stall[1]]
        sent_in_stall = sum(stall[0] <= k / 90 < stall[1] for k in range(int(2.5 * 90)))
        assert len(in_stall) <= 1, f"{len(in_stall)} of ~{sent_in_stall} frames from the stall answered"
        assert sum(t >= stall[1] for t in answered) >= 30  # fresh frames answered again, same session
    finally:
        proc.send_signal(signal.SIGCONT)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=10)
    assert proc.returncode == 0, err
    _check_recording(tmp_path)


def _check_recording(folder: Path) -> None:
    """The session's recording counts the shed frames and the overload, and `ahead inspect` shows them."""
    (path,) = folder.glob("*.mcap")
    summary = summarize(path)
    assert summary.shed_frames >= 80 and summary.overloads >= 1
    assert "Shed" in format_summary(summary) and "OVERLOADED" in format_summary(summary)


async def test_a_replay_refuses_a_shed_record_that_names_frames_it_does_not_follow(tmp_path: Path) -> None:
    from ahead.errors import RecordingError
    from ahead.protocol.messages import Frame, Hello
    from ahead.recording import Recorder
    from ahead.server.backlog import ShedRecord

    path = tmp_path / "cut.mcap"
    with Recorder(path) as rec:
        rec.write("/hello", Hello(protocol="1.7", client="test", tracking_hz=90))
        for k in range(2):
            rec.write("/frame", Frame.model_validate(frame_json(1.0 + k / 90)))
        rec.write("/shed", ShedRecord(count=3, first_t=0.9, last_t=1.0, newer_t=1.0 + 1 / 90, total=3))
    with pytest.raises(RecordingError, match=r"/shed record \(count 3.*does not follow the frames it names"):
        await replay(path, "ws://127.0.0.1:9", speed=0)
