"""Session recorder: MCAP round trips, interoperability with the mcap reader, and crash safety."""

from __future__ import annotations

import itertools
import json
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path
from typing import Any

import pydantic
import pytest
from mcap.reader import make_reader

from ahead import __version__
from ahead.errors import RecordingError
from ahead.recording import (
    METADATA_NAME,
    RecordedMessage,
    Recorder,
    RecordingSummary,
    format_summary,
    read_messages,
    summarize,
)
from ahead.recording.reader import _summary_by_scan
from tests.polling import wait_until

REPO_ROOT = Path(__file__).resolve().parents[2]


class Vec3(pydantic.BaseModel):
    x: float
    y: float
    z: float


class HandFrame(pydantic.BaseModel):
    model_config = pydantic.ConfigDict(populate_by_name=True)

    seq: int
    hand: str
    wrist: Vec3
    joints: list[float]
    confidence: float | None = None
    frame_id: str = pydantic.Field(default="world", alias="frameId")


class RobotState(pydantic.BaseModel):
    q: list[float]
    mode: int


def _counter_clock(start: int = 1_700_000_000_000_000_000, step: int = 1_000_000) -> Any:
    counter = itertools.count(start, step)
    return lambda: next(counter)


def _sample_messages(n: int = 30) -> list[tuple[str, pydantic.BaseModel]]:
    out: list[tuple[str, pydantic.BaseModel]] = []
    for i in range(n):
        if i % 3 == 2:
            out.append(("/robot/state", RobotState(q=[0.1 * i] * 6, mode=7)))
        else:
            hand = "left" if i % 3 == 0 else "right"
            out.append(
                (
                    f"/hand/{hand}",
                    HandFrame(
                        seq=i,
                        hand=hand,
                        wrist=Vec3(x=i, y=-i / 3, z=0.5),
                        joints=[i / 7] * 5,
                        confidence=None if i % 2 else 0.9,
                    ),
                )
            )
    return out


def _write_sample(path: Path, n: int = 30) -> list[tuple[str, pydantic.BaseModel]]:
    messages = _sample_messages(n)
    with Recorder(path, metadata={"operator": "alice", "robot": "ur10e"}, clock=_counter_clock()) as rec:
        for topic, msg in messages:
            rec.write(topic, msg)
    return messages


# -- round trip -------------------------------------------------------------------------------------


def test_round_trip_keeps_data_order_and_times(tmp_path: Path) -> None:
    path = tmp_path / "sub" / "dir" / "session.mcap"  # parent dirs are created
    messages = _sample_messages(30)
    with Recorder(path, clock=_counter_clock(1000, 10)) as rec:
        assert rec.path == path
        for i, (topic, msg) in enumerate(messages):
            if i == 5:
                rec.write(topic, msg, log_time_ns=123_456, publish_time_ns=99)
            elif i == 6:
                rec.write(topic, msg, log_time_ns=2**63)
            else:
                rec.write(topic, msg)
        assert rec.messages_written == 30

    got = list(read_messages(path))
    assert len(got) == 30
    clock = _counter_clock(1000, 10)
    for i, ((topic, msg), rm) in enumerate(zip(messages, got, strict=True)):
        assert isinstance(rm, RecordedMessage)
        assert rm.topic == topic
        assert rm.schema_name == type(msg).__name__
        assert rm.data == msg.model_dump(mode="json", by_alias=True)
        assert rm.data == json.loads(msg.model_dump_json(by_alias=True))
        if i == 5:
            assert (rm.log_time_ns, rm.publish_time_ns) == (123_456, 99)
        elif i == 6:
            assert (rm.log_time_ns, rm.publish_time_ns) == (2**63, 2**63)
        else:
            expected = clock()
            assert (rm.log_time_ns, rm.publish_time_ns) == (expected, expected)
    # Aliases and None-valued fields are kept exactly as model_dump_json() gives them.
    first = got[0].data
    assert first["frameId"] == "world" and "frame_id" not in first
    assert "confidence" in got[1].data and got[1].data["confidence"] is None
    assert HandFrame.model_validate(first) == messages[0][1]


def test_topic_filter(tmp_path: Path) -> None:
    path = tmp_path / "s.mcap"
    messages = _write_sample(path)
    got = list(read_messages(path, topics={"/robot/state", "/not/there"}))
    assert [m.topic for m in got] == ["/robot/state"] * 10
    assert [m.data for m in got] == [m.model_dump(mode="json") for t, m in messages if t == "/robot/state"]
    assert [m.topic for m in read_messages(path, topics="/hand/left")] == ["/hand/left"] * 10
    assert list(read_messages(path, topics=[])) == []


def test_write_json_round_trip_and_schema_reuse(tmp_path: Path) -> None:
    path = tmp_path / "j.mcap"
    schema = {"type": "object", "properties": {"event": {"type": "string"}, "n": {"type": "integer"}}}
    with Recorder(path, clock=_counter_clock()) as rec:
        rec.write_json("/events", "Event", schema, {"event": "start", "n": 1}, log_time_ns=5)
        rec.write_json("/events", "Event", dict(schema), {"event": "grasp", "n": 2})  # equal copy
        rec.write_json("/other", "Event", schema, {"event": "x", "n": 3}, publish_time_ns=7)
        rec.write_json("/events", "Event", {"type": "object"}, {"event": "changed"})  # new schema
    got = list(read_messages(path))
    assert [(m.topic, m.schema_name, m.data) for m in got] == [
        ("/events", "Event", {"event": "start", "n": 1}),
        ("/events", "Event", {"event": "grasp", "n": 2}),
        ("/other", "Event", {"event": "x", "n": 3}),
        ("/events", "Event", {"event": "changed"}),
    ]
    assert got[0].log_time_ns == 5 and got[0].publish_time_ns == 5
    assert got[2].publish_time_ns == 7
    with path.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    stored = [json.loads(s.data) for s in summary.schemas.values()]
    assert len(summary.schemas) == 2
    assert schema in stored and {"type": "object"} in stored
    assert len(summary.channels) == 3  # (/events, v1), (/other, v1), (/events, v2)


# -- schemas, metadata, interoperability ----------------------------------------------------------


def test_schemas_are_json_schemas_of_the_models(tmp_path: Path) -> None:
    path = tmp_path / "s.mcap"
    _write_sample(path)
    with path.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    by_name = {s.name: s for s in summary.schemas.values()}
    assert set(by_name) == {"HandFrame", "RobotState"}  # one schema per class, not per topic
    for name, record in by_name.items():
        assert record.encoding == "jsonschema"
        schema = json.loads(record.data)
        assert isinstance(schema, dict)
        assert schema["type"] == "object"
        assert schema["title"] == name
        assert isinstance(schema["properties"], dict)
    hand = json.loads(by_name["HandFrame"].data)
    assert set(hand["properties"]) == {"seq", "hand", "wrist", "joints", "confidence", "frameId"}
    assert hand["properties"]["seq"]["type"] == "integer"
    assert hand["properties"]["joints"]["type"] == "array"
    assert "Vec3" in hand.get("$defs", {})
    # Every field of every recorded message is described by its schema.
    for m in read_messages(path):
        props = json.loads(by_name[m.schema_name].data)["properties"]
        assert set(m.data) <= set(props)
    for channel in summary.channels.values():
        assert channel.message_encoding == "json"
        assert summary.schemas[channel.schema_id].name == (
            "RobotState" if channel.topic == "/robot/state" else "HandFrame"
        )


def test_official_mcap_reader_reads_a_closed_file(tmp_path: Path) -> None:
    path = tmp_path / "s.mcap"
    messages = _write_sample(path)
    with path.open("rb") as f:
        reader = make_reader(f)
        header = reader.get_header()
        assert header.profile == ""
        assert header.library == f"ahead {__version__}"
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        assert summary.statistics.message_count == 30
        assert summary.statistics.schema_count == 2
        assert summary.statistics.channel_count == 3
        assert summary.chunk_indexes == []  # unchunked by design
        got = [
            (channel.topic, schema.name if schema else None, json.loads(msg.data))
            for schema, channel, msg in reader.iter_messages(log_time_order=False)
        ]
        metadata = [(m.name, m.metadata) for m in reader.iter_metadata()]
    assert got == [(t, type(m).__name__, m.model_dump(mode="json", by_alias=True)) for t, m in messages]
    assert metadata == [(METADATA_NAME, {"operator": "alice", "robot": "ur10e"})]


def test_metadata_and_summary(tmp_path: Path) -> None:
    path = tmp_path / "s.mcap"
    _write_sample(path)
    s = summarize(path)
    assert isinstance(s, RecordingSummary)
    assert s.complete is True
    assert s.path == path
    assert s.messages == 30
    assert s.topics == {"/hand/left": 10, "/hand/right": 10, "/robot/state": 10}
    assert s.schemas == {"/hand/left": "HandFrame", "/hand/right": "HandFrame", "/robot/state": "RobotState"}
    assert s.metadata == {METADATA_NAME: {"operator": "alice", "robot": "ur10e"}}
    start = 1_700_000_000_000_000_000
    assert (s.start_ns, s.end_ns) == (start, start + 29 * 1_000_000)
    assert s.duration_s == pytest.approx(0.029)
    # The fast path (summary section) and the full scan agree.
    assert _summary_by_scan(path) == s
    text = format_summary(s)
    assert "complete" in text and "INCOMPLETE" not in text
    for needle in ("/hand/left", "HandFrame", "RobotState", "30", "operator = alice", "0.029 s"):
        assert needle in text


def test_empty_recording(tmp_path: Path) -> None:
    path = tmp_path / "empty.mcap"
    Recorder(path).close()
    assert list(read_messages(path)) == []
    s = summarize(path)
    assert (s.complete, s.messages, s.start_ns, s.end_ns, s.duration_s) == (True, 0, None, None, 0.0)
    assert s.metadata == {METADATA_NAME: {}}
    assert _summary_by_scan(path) == s
    assert "Messages   0" in format_summary(s)


def test_two_classes_on_one_topic(tmp_path: Path) -> None:
    path = tmp_path / "s.mcap"
    with Recorder(path) as rec:
        rec.write("/mixed", RobotState(q=[], mode=1))
        rec.write("/mixed", Vec3(x=1, y=2, z=3))
    assert [m.schema_name for m in read_messages(path)] == ["RobotState", "Vec3"]
    s = summarize(path)
    assert s.topics == {"/mixed": 2}
    assert s.schemas == {"/mixed": "RobotState, Vec3"}


# -- writer behaviour ---------------------------------------------------------------------------------


def test_flush_is_timed_not_per_message(tmp_path: Path) -> None:
    path = tmp_path / "f.mcap"
    rec = Recorder(path, flush_interval_s=3600)
    size0 = path.stat().st_size
    assert size0 > 8  # magic, header and metadata are on disk at once
    for i in range(50):
        rec.write("/t", Vec3(x=i, y=0, z=0))
    assert path.stat().st_size == size0  # buffered: the interval has not passed
    assert rec.flush_if_due() is False
    rec.flush()
    size1 = path.stat().st_size
    assert size1 > size0
    assert len(list(read_messages(path))) == 50
    rec.close()

    path2 = tmp_path / "g.mcap"
    with Recorder(path2, flush_interval_s=0.05) as rec2:
        rec2.write("/t", Vec3(x=0, y=0, z=0))
        before = path2.stat().st_size
        time.sleep(0.06)  # a fixed wait on purpose: the flush is due after 0.05 s of wall time
        rec2.write("/t", Vec3(x=1, y=0, z=0))  # due: this write flushes
        assert path2.stat().st_size > before
        rec2.write("/t", Vec3(x=2, y=0, z=0))
        time.sleep(0.06)  # likewise: the idle timer flushes once the interval has passed
        assert rec2.flush_if_due() is True  # idle session: the timer path flushes
        assert len(list(read_messages(path2))) == 3


def test_close_is_idempotent_and_write_after_close_fails(tmp_path: Path) -> None:
    path = tmp_path / "c.mcap"
    rec = Recorder(path)
    rec.write("/t", Vec3(x=1, y=2, z=3))
    rec.close()
    rec.close()
    assert rec.closed
    with pytest.raises(RecordingError, match="closed"):
        rec.write("/t", Vec3(x=1, y=2, z=3))
    with pytest.raises(RecordingError, match="closed"):
        rec.write("/new-topic", RobotState(q=[], mode=0))
    with pytest.raises(RecordingError, match="closed"):
        rec.flush()
    assert rec.flush_if_due() is False
    assert summarize(path).complete


def test_existing_file_is_not_clobbered(tmp_path: Path) -> None:
    path = tmp_path / "x.mcap"
    _write_sample(path)
    with pytest.raises(RecordingError, match="already exists"):
        Recorder(path)
    assert summarize(path).messages == 30
    with Recorder(path, overwrite=True) as rec:
        rec.write("/t", Vec3(x=1, y=2, z=3))
    assert summarize(path).messages == 1


def test_bad_inputs_raise_recording_error_and_leave_a_valid_file(tmp_path: Path) -> None:
    class Values(pydantic.RootModel[list[int]]):
        pass

    path = tmp_path / "b.mcap"
    with Recorder(path) as rec:
        rec.write("/ok", Vec3(x=0, y=0, z=0))
        with pytest.raises(RecordingError, match="integer nanoseconds"):
            rec.write("/ok", Vec3(x=1, y=0, z=0), log_time_ns=-1)
        with pytest.raises(RecordingError, match="integer nanoseconds"):
            rec.write("/ok", Vec3(x=1, y=0, z=0), publish_time_ns=2**64)
        with pytest.raises(RecordingError, match="write_json"):
            rec.write("/ok", {"x": 1})  # type: ignore[arg-type]
        with pytest.raises(RecordingError, match="RootModel"):
            rec.write("/ok", Values([1, 2]))
        with pytest.raises(RecordingError, match="non-empty"):
            rec.write("", Vec3(x=0, y=0, z=0))
        with pytest.raises(RecordingError, match="NaN"):
            rec.write_json("/j", "J", {"type": "object"}, {"v": float("nan")})
        with pytest.raises(RecordingError, match="JSON-serialisable"):
            rec.write_json("/j", "J", {"type": "object"}, {"v": object()})
        with pytest.raises(RecordingError, match="JSON object"):
            rec.write_json("/j", "J", {"type": "object"}, [1, 2])  # type: ignore[arg-type]
        rec.write("/ok", Vec3(x=2, y=0, z=0))
    with pytest.raises(RecordingError, match="str to str"):
        Recorder(tmp_path / "m.mcap", metadata={"n": 1})  # type: ignore[dict-item]
    assert [m.data["x"] for m in read_messages(path) if m.topic == "/ok"] == [0.0, 2.0]
    assert summarize(path).complete


# -- damaged files ------------------------------------------------------------------------------------


def test_truncated_file_reads_a_prefix_without_raising(tmp_path: Path) -> None:
    clean = tmp_path / "clean.mcap"
    _write_sample(clean, 24)
    blob = clean.read_bytes()
    full = list(read_messages(clean))
    assert len(full) == 24
    cut = tmp_path / "cut.mcap"

    offsets = sorted({*range(0, 120), *range(120, len(blob), 13), len(blob) - 1})
    previous = 0
    for offset in offsets:
        cut.write_bytes(blob[:offset])
        got = list(read_messages(cut))
        assert got == full[: len(got)], offset
        assert len(got) >= previous, offset  # a longer prefix never yields fewer messages
        previous = len(got)
        s = summarize(cut)
        assert s.complete is False, offset
        assert s.messages == len(got), offset
    assert previous == 24  # cuts inside the summary section keep every message

    # A cut inside a message's JSON payload drops that message instead of yielding half of it
    # (mcap's own stream reader returns the short payload silently).
    payload = full[10].data
    needle = json.dumps(payload, separators=(",", ":")).encode()
    start = blob.find(needle)
    assert start > 0
    cut.write_bytes(blob[: start + len(needle) // 2])
    assert list(read_messages(cut)) == full[:10]
    assert "INCOMPLETE" in format_summary(summarize(cut))


def test_empty_file_is_an_empty_truncated_recording(tmp_path: Path) -> None:
    path = tmp_path / "zero.mcap"
    path.write_bytes(b"")
    assert list(read_messages(path)) == []
    s = summarize(path)
    assert (s.complete, s.messages) == (False, 0)


def test_not_mcap_raises_helpful_error(tmp_path: Path) -> None:
    path = tmp_path / "notes.mcap"
    path.write_text("these are not the bytes you are looking for\n")
    with pytest.raises(RecordingError, match="not an MCAP recording") as info:
        read_messages(path)
    assert isinstance(info.value, OSError)
    assert str(path) in str(info.value)
    with pytest.raises(RecordingError, match="not an MCAP recording"):
        summarize(path)


def test_missing_file_raises_at_call(tmp_path: Path) -> None:
    path = tmp_path / "nope.mcap"
    with pytest.raises(RecordingError, match="does not exist"):
        read_messages(path)  # raised at the call, before iteration
    with pytest.raises(RecordingError, match="does not exist"):
        summarize(path)
    with pytest.raises(RecordingError, match="directory"):
        summarize(tmp_path)


_CHILD = textwrap.dedent(
    """
    import sys, time
    import pydantic
    from ahead.recording import Recorder

    class Tick(pydantic.BaseModel):
        seq: int
        wall_ns: int
        payload: str

    rec = Recorder(sys.argv[1], metadata={"test": "sigkill"})  # default flush interval
    print("ready", flush=True)
    period = 1 / 200
    next_t = time.monotonic()
    seq = 0
    while True:
        rec.write("/tick", Tick(seq=seq, wall_ns=time.time_ns(), payload="x" * 40))
        sys.stdout.write(f"{seq} {time.time_ns()}\\n")
        sys.stdout.flush()
        seq += 1
        next_t += period
        time.sleep(max(0.0, next_t - time.monotonic()))  # the writer's own 200 Hz pace, not a test wait
    """
)


def _read_ticks(stdout: Any, written: list[tuple[int, int]]) -> None:
    for line in stdout:
        parts = line.split()
        if len(parts) == 2:  # the last line may be cut by the kill
            written.append((int(parts[0]), int(parts[1])))


def test_sigkill_leaves_a_file_readable_up_to_the_last_second(tmp_path: Path) -> None:
    path = tmp_path / "killed.mcap"
    env = {**os.environ, "PYTHONPATH": str(REPO_ROOT)}
    with subprocess.Popen(
        [sys.executable, "-c", _CHILD, str(path)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
        text=True,
    ) as proc:
        assert proc.stdout is not None and proc.stderr is not None
        ready = proc.stdout.readline()
        assert ready == "ready\n", proc.stderr.read()
        written: list[tuple[int, int]] = []  # (seq, wall_ns) of each tick the child reports written
        reader = threading.Thread(target=_read_ticks, args=(proc.stdout, written), daemon=True)
        reader.start()

        def written_enough() -> bool:  # with a margin over the asserts below (> 150, > 50 a second old)
            a_second_ago = time.time_ns() - 1_000_000_000
            return len(written) > 200 and sum(wall_ns <= a_second_ago for _, wall_ns in written) > 75

        # The ticks must age past the flush interval: the wait is on the child's own reported progress.
        wait_until(lambda: written_enough() or proc.poll() is not None, "ticks over 1 s old", 30.0)
        proc.send_signal(signal.SIGKILL)
        kill_ns = time.time_ns()
        proc.wait(timeout=10)
        reader.join(timeout=10)
        err = proc.stderr.read()
    assert proc.returncode == -signal.SIGKILL, err

    assert len(written) > 150, "the child wrote too few messages to test anything"

    got = list(read_messages(path))
    seqs = [m.data["seq"] for m in got]
    assert seqs == list(range(len(got)))  # an in-order prefix, nothing invented
    must_have = [seq for seq, wall_ns in written if wall_ns <= kill_ns - 1_000_000_000]
    assert len(must_have) > 50
    assert len(got) > max(must_have), (
        f"read {len(got)} messages; all {max(must_have) + 1} written 1 s before the kill were expected"
    )
    for m in got:
        assert m.log_time_ns >= m.data["wall_ns"] - 1_000_000_000
    s = summarize(path)
    assert s.complete is False
    assert s.messages == len(got)
    assert s.topics == {"/tick": len(got)}
    assert s.metadata == {METADATA_NAME: {"test": "sigkill"}}
