"""Read session recordings, including ones cut short by a killed process or an interrupted copy.

Records are streamed with :class:`mcap.stream_reader.StreamReader`; the file is never loaded
whole. mcap's stream reader does not detect every truncation by itself: it raises
:class:`mcap.exceptions.EndOfFile` only when a read returns no bytes at all, raises
``struct.error`` (or ``UnicodeDecodeError``) when a fixed-size field or a string is cut, and
*silently returns a short payload* when a message record is cut inside its data. So the reader
here feeds it through :class:`_ExactReader`, which refuses any read that the file cannot satisfy
in full; the cut record is dropped and reading stops cleanly before it.
"""

from __future__ import annotations

import dataclasses
import io
import json
import os
import struct
from collections.abc import Collection, Iterator
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import IO, Any, Final, cast

from mcap.exceptions import EndOfFile, McapError
from mcap.reader import make_reader
from mcap.records import Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap.well_known import MessageEncoding

from ahead.errors import RecordingError

__all__ = [
    "RawMessage",
    "RecordedMessage",
    "RecordingSummary",
    "format_summary",
    "read_messages",
    "read_raw_messages",
    "summarize",
]

_MAGIC: Final = b"\x89MCAP0\r\n"


@dataclass(frozen=True)
class RecordedMessage:
    """One message read back from a recording."""

    topic: str
    schema_name: str  # "" for a channel without a schema
    log_time_ns: int
    publish_time_ns: int
    data: dict[str, Any]  # the decoded JSON object


@dataclass(frozen=True)
class RawMessage:
    """One message read back undecoded: its JSON text as recorded (see :func:`read_raw_messages`)."""

    topic: str
    log_time_ns: int
    publish_time_ns: int
    data: bytes


@dataclass(frozen=True)
class RecordingSummary:
    """What a recording holds, as shown by ``ahead inspect``."""

    path: Path
    complete: bool  # False when the file has no footer: the recorder died or the copy was cut
    messages: int
    start_ns: int | None  # earliest log time; None without messages
    end_ns: int | None  # latest log time
    duration_s: float
    topics: dict[str, int] = field(default_factory=dict)  # message count per topic
    schemas: dict[str, str] = field(default_factory=dict)  # topic -> schema name(s), ", "-joined
    metadata: dict[str, dict[str, str]] = field(default_factory=dict)  # record name -> key/values
    errors: dict[str, int] = field(default_factory=dict)  # /error messages per code
    failures: list[str] = field(default_factory=list)  # the messages of fatal internal errors
    load: list[tuple[float, bool, str]] = field(default_factory=list)  # /load: (t, overloaded, message)
    shed_frames: int = 0  # frames recorded as received but never handled: a newer one had arrived (/shed)

    @property
    def overloads(self) -> int:
        """Times the session became overloaded (/load messages with ``overloaded``)."""
        return sum(over for _, over, _ in self.load)


# -- public API -------------------------------------------------------------------------------------


def read_messages(path: str | Path, topics: Collection[str] | None = None) -> Iterator[RecordedMessage]:
    """Yield the messages of a recording in file order, optionally only those on ``topics``.

    A truncated tail (a killed recorder, a cut copy) ends the iteration without an error.
    Raises :class:`RecordingError` at once when the file is missing or is not MCAP, and while
    iterating when a record in the middle is corrupt or a message is not JSON.
    """
    p = Path(path)
    _check_mcap_file(p)  # eager, so that a bad path fails at the call and not at the first next()
    wanted = None if topics is None else frozenset([topics] if isinstance(topics, str) else topics)
    return _iter_messages(p, wanted)


def read_raw_messages(path: str | Path, topics: Collection[str] | None = None) -> Iterator[RawMessage]:
    """:func:`read_messages` without the JSON decoding: each message's bytes as the recorder wrote them.

    For passing messages on (``ahead view``'s timeline): decoding is most of the cost of reading a
    long recording. The bytes are not checked: a recorder writes JSON objects, a foreign file may not.
    """
    p = Path(path)
    _check_mcap_file(p)
    wanted = None if topics is None else frozenset([topics] if isinstance(topics, str) else topics)
    return _iter_raw_messages(p, wanted)


def summarize(path: str | Path) -> RecordingSummary:
    """Count the messages of a recording per topic and collect its schemas and metadata.

    A cleanly closed file is summarised from its MCAP summary section without reading the
    messages; any other file is scanned to its end (or its truncated tail).
    """
    p = Path(path)
    _check_mcap_file(p)
    fast = _summary_from_index(p)
    summary = fast if fast is not None else _summary_by_scan(p)
    # What went wrong (errors sent, stages that failed) and how the load went (frames shed, overloads)
    # is worth one read of those topics.
    wanted = [t for t in ("/error", "/shed", "/load") if summary.topics.get(t)]
    if not wanted:
        return summary
    shed = 0
    for m in read_messages(p, wanted):
        d = m.data
        if m.topic == "/error":
            code = str(d.get("code", "?"))
            summary.errors[code] = summary.errors.get(code, 0) + 1
            if code == "internal_error":
                summary.failures.append(str(d.get("message", "")))
        elif m.topic == "/shed":  # one record per run of shed frames, with its count
            shed += int(d.get("count", 0))
        else:
            load = (float(d.get("t", 0.0)), bool(d.get("overloaded")), str(d.get("message", "")))
            summary.load.append(load)
    return dataclasses.replace(summary, shed_frames=shed) if shed else summary


def format_summary(s: RecordingSummary) -> str:
    """Human-readable, multi-line description of a recording (for ``ahead inspect``)."""
    lines = [f"Recording  {s.path}"]
    if s.complete:
        lines.append("Status     complete")
    else:
        lines.append(
            "Status     INCOMPLETE: no summary (the recorder did not close cleanly, or the file was "
            "cut); every message up to the cut is readable. `mcap recover` can add a summary."
        )
    lines.append(f"Messages   {s.messages}")
    if s.start_ns is not None and s.end_ns is not None:
        lines.append(f"Start      {_format_time(s.start_ns)}")
        lines.append(f"End        {_format_time(s.end_ns)}")
    lines.append(f"Duration   {s.duration_s:.3f} s")
    if s.topics:
        lines.append("Topics")
        width = max(len(t) for t in s.topics)
        swidth = max(len(s.schemas.get(t, "") or "-") for t in s.topics)
        cwidth = max(len(str(n)) for n in s.topics.values())
        for topic in sorted(s.topics):
            count = s.topics[topic]
            rate = f"  {count / s.duration_s:8.1f} Hz" if s.duration_s > 0 and count > 1 else ""
            schema = s.schemas.get(topic, "") or "-"
            lines.append(f"  {topic:<{width}}  {schema:<{swidth}}  {count:>{cwidth}} msgs{rate}")
    else:
        lines.append("Topics     (none)")
    if s.shed_frames:
        frames = s.topics.get("/frame", 0)
        share = f" ({100 * s.shed_frames / frames:.1f} %)" if frames else ""
        lines.append(
            f"Shed       {s.shed_frames} of {frames} frames{share}: recorded, not handled, since a newer "
            "frame had arrived (/shed counts them)"
        )
    if s.load:
        lines.append(f"Load       overloaded {s.overloads} time{'s' if s.overloads != 1 else ''}")
        for t, over, text in s.load[-6:]:
            lines.append(f"  t={t:.3f}  {'OVERLOADED' if over else 'recovered '}  {text}")
    if s.errors:
        lines.append("Errors")
        for code in sorted(s.errors):
            lines.append(f"  {code:<20}  {s.errors[code]}")
        for text in s.failures:
            lines.append(f"  SESSION FAILED: {text}")
    if s.metadata:
        lines.append("Metadata")
        for name in sorted(s.metadata):
            entries = s.metadata[name]
            lines.append(f"  {name}" + ("" if entries else "  (empty)"))
            for key in sorted(entries):
                lines.append(f"    {key} = {entries[key]}")
    return "\n".join(lines)


# -- streaming ---------------------------------------------------------------------------------------


class _Truncated(Exception):
    """The file ends inside a record."""


class _ExactReader:
    """A read-only byte stream whose ``read(n)`` returns exactly ``n`` bytes or raises _Truncated.

    It never reads past the file size seen when the file was opened, so a recording that is still
    being written is read as a consistent prefix, and a corrupt length field cannot make it
    allocate more than the file holds.
    """

    def __init__(self, raw: IO[bytes], size: int, offset: int) -> None:
        self._raw = raw
        self._size = size
        self.offset = offset  # of the next byte to be read

    def read(self, n: int = -1) -> bytes:
        if n is None or n < 0:
            n = self._size - self.offset
        if n > self._size - self.offset:
            raise _Truncated
        data = self._raw.read(n)
        if len(data) < n:  # the file shrank under us
            raise _Truncated
        self.offset += n
        return data


@dataclass
class _Scan:
    """Result flags of one pass over a file's records."""

    complete: bool = False


def _check_mcap_file(path: Path) -> None:
    with _open(path) as f:
        _read_magic(f, path)


def _open(path: Path) -> IO[bytes]:
    try:
        return open(path, "rb")
    except FileNotFoundError as exc:
        raise RecordingError(f"no recording at {path}: the file does not exist; check the path") from exc
    except IsADirectoryError as exc:
        raise RecordingError(f"{path} is a directory; pass the path of an .mcap file inside it") from exc
    except OSError as exc:
        raise RecordingError(f"cannot open recording {path}: {exc.strerror or exc}") from exc


def _read_magic(f: IO[bytes], path: Path) -> bool:
    """Check the MCAP magic; return False when the file ends inside it (a truncated recording)."""
    head = f.read(len(_MAGIC))
    if head == _MAGIC:
        return True
    if _MAGIC.startswith(head):
        return False
    raise RecordingError(
        f"{path} is not an MCAP recording (its first bytes are {head!r}, not the MCAP magic); "
        "pass a file written by an AHEAD recorder or another MCAP writer"
    )


def _iter_records(path: Path, scan: _Scan) -> Iterator[Any]:
    """Yield the records of ``path`` up to the footer or the last whole record before a cut."""
    with _open(path) as f:
        size = os.fstat(f.fileno()).st_size
        if not _read_magic(f, path):
            return
        stream = _ExactReader(f, size, len(_MAGIC))
        # record_size_limit=None: _ExactReader already bounds every read by the file size.
        reader = StreamReader(cast(IO[bytes], stream), skip_magic=True, record_size_limit=None)
        try:
            yield from reader.records
        except (_Truncated, EndOfFile):
            return
        except (McapError, struct.error, UnicodeDecodeError, ValueError) as exc:
            raise RecordingError(
                f"recording {path} is corrupt near byte {stream.offset} ({exc}); the messages before it "
                "were read. `mcap recover` may salvage more."
            ) from exc
        scan.complete = True  # the footer and the closing magic were read


def _iter_json_records(
    path: Path, topics: frozenset[str] | None
) -> Iterator[tuple[Channel, Schema | None, Message]]:
    """The message records of JSON channels on ``topics`` (all when None), with their channel."""
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    for record in _iter_records(path, _Scan()):
        if isinstance(record, Message):
            channel = channels.get(record.channel_id)
            if channel is None:
                raise RecordingError(
                    f"recording {path} is corrupt: a message uses channel {record.channel_id}, "
                    "which was never declared"
                )
            if topics is not None and channel.topic not in topics:
                continue
            if channel.message_encoding != MessageEncoding.JSON:
                raise RecordingError(
                    f"topic {channel.topic!r} in {path} is encoded as {channel.message_encoding!r}; "
                    "AHEAD reads only JSON messages (pass topics= to skip it)"
                )
            yield channel, schemas.get(channel.schema_id), record
        elif isinstance(record, Channel):
            channels[record.id] = record
        elif isinstance(record, Schema):
            schemas[record.id] = record


def _iter_messages(path: Path, topics: frozenset[str] | None) -> Iterator[RecordedMessage]:
    for channel, schema, record in _iter_json_records(path, topics):
        try:
            data = json.loads(record.data)
        except ValueError as exc:
            raise RecordingError(
                f"a message on topic {channel.topic!r} in {path} is not valid JSON ({exc})"
            ) from exc
        if not isinstance(data, dict):
            raise RecordingError(
                f"a message on topic {channel.topic!r} in {path} is JSON {type(data).__name__}, not an object"
            )
        yield RecordedMessage(
            topic=channel.topic,
            schema_name=schema.name if schema is not None else "",
            log_time_ns=record.log_time,
            publish_time_ns=record.publish_time,
            data=data,
        )


def _iter_raw_messages(path: Path, topics: frozenset[str] | None) -> Iterator[RawMessage]:
    for channel, _schema, record in _iter_json_records(path, topics):
        yield RawMessage(channel.topic, record.log_time, record.publish_time, bytes(record.data))


# -- summaries -------------------------------------------------------------------------------------


class _SummaryBuilder:
    def __init__(self, path: Path) -> None:
        self.path = path
        self.schema_names: dict[int, str] = {}
        self.channel_topics: dict[int, str] = {}
        self.topics: dict[str, int] = {}
        self.topic_schemas: dict[str, list[str]] = {}
        self.metadata: dict[str, dict[str, str]] = {}
        self.messages = 0
        self.start_ns: int | None = None
        self.end_ns: int | None = None

    def schema(self, record: Schema) -> None:
        self.schema_names[record.id] = record.name

    def channel(self, record: Channel) -> None:
        self.channel_topics[record.id] = record.topic
        self.topics.setdefault(record.topic, 0)
        names = self.topic_schemas.setdefault(record.topic, [])
        name = self.schema_names.get(record.schema_id, "")
        if name and name not in names:
            names.append(name)

    def count(self, channel_id: int, n: int, start_ns: int, end_ns: int) -> None:
        topic = self.channel_topics.get(channel_id)
        if topic is None:
            raise RecordingError(
                f"recording {self.path} is corrupt: messages use channel {channel_id}, "
                "which was never declared"
            )
        self.topics[topic] += n
        self.messages += n
        self.start_ns = start_ns if self.start_ns is None else min(self.start_ns, start_ns)
        self.end_ns = end_ns if self.end_ns is None else max(self.end_ns, end_ns)

    def build(self, complete: bool) -> RecordingSummary:
        duration = 0.0
        if self.start_ns is not None and self.end_ns is not None:
            duration = (self.end_ns - self.start_ns) / 1e9
        return RecordingSummary(
            path=self.path,
            complete=complete,
            messages=self.messages,
            start_ns=self.start_ns,
            end_ns=self.end_ns,
            duration_s=duration,
            topics=dict(self.topics),
            schemas={t: ", ".join(names) for t, names in self.topic_schemas.items()},
            metadata=self.metadata,
        )


def _summary_by_scan(path: Path) -> RecordingSummary:
    scan = _Scan()
    b = _SummaryBuilder(path)
    for record in _iter_records(path, scan):
        if isinstance(record, Message):
            b.count(record.channel_id, 1, record.log_time, record.log_time)
        elif isinstance(record, Channel):
            if record.id not in b.channel_topics:  # the summary section repeats channels
                b.channel(record)
        elif isinstance(record, Schema):
            b.schema(record)
        elif isinstance(record, Metadata):
            b.metadata.setdefault(record.name, {}).update(record.metadata)
    return b.build(scan.complete)


def _summary_from_index(path: Path) -> RecordingSummary | None:
    """Summarise from the summary section; None when the file has none (or it is unusable)."""
    with _open(path) as f:
        try:
            f.seek(-len(_MAGIC), io.SEEK_END)
            if f.read() != _MAGIC:
                return None  # no closing magic: truncated
            f.seek(0)
            reader = make_reader(f)
            summary = reader.get_summary()
            if summary is None or summary.statistics is None:
                return None
            stats = summary.statistics
            b = _SummaryBuilder(path)
            for schema in summary.schemas.values():
                b.schema(schema)
            for channel in summary.channels.values():
                b.channel(channel)
            for channel_id, n in stats.channel_message_counts.items():
                if n:
                    b.count(channel_id, n, stats.message_start_time, stats.message_end_time)
            if summary.metadata_indexes:
                for record in reader.iter_metadata():
                    b.metadata.setdefault(record.name, {}).update(record.metadata)
        except (OSError, McapError, struct.error, UnicodeDecodeError, ValueError, KeyError):
            return None  # an odd or damaged summary: fall back to scanning the records
    return b.build(complete=True)


def _format_time(ns: int) -> str:
    try:
        when = datetime.fromtimestamp(ns / 1e9, tz=UTC).isoformat(timespec="milliseconds")
    except (OverflowError, OSError, ValueError):
        return f"{ns} ns"
    return f"{when} ({ns} ns)"
