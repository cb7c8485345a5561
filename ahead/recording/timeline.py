"""A recording as one JSON timeline, for the browser's replay viewer (``ahead view``).

The timeline is the recording's protocol messages in log-time order, each with its time in seconds since
the first message (``t``, what the player's clock runs on), its protocol type and the message itself
(``msg``, whose own ``t``, where it has one, is still the headset clock)::

    {"path": "...", "complete": true, "t0_ns": 1797462741039538753, "duration_s": 4.6,
     "counts": {"frame": 257, ...}, "metadata": {"session_id": "...", ...},
     "messages": [{"t": 0.0, "type": "welcome", "msg": {...}}, ...]}

A message's ``msg`` is its JSON exactly as the recorder wrote it, passed through undecoded: decoding and
re-encoding is four fifths of the work for a long recording (a ten-minute 90 Hz session, 160k
messages, takes ~2 s here instead of ~20 s). The type is the topic's name (the service records each
message type on ``/<type>``).

Nothing here opens a socket or writes a file: :func:`build_timeline` reads the recording (a truncated
one up to its cut, with ``complete`` false) and :meth:`Timeline.encode` makes the bytes to serve.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Final

from ahead.errors import RecordingError
from ahead.recording.reader import RawMessage, read_raw_messages, summarize
from ahead.recording.writer import METADATA_NAME

__all__ = ["SKIPPED_TOPICS", "Timeline", "TimelineEntry", "build_timeline"]

#: Topics left out: the client's hello has nothing to show, and it carries the auth token when one is set.
SKIPPED_TOPICS: Final = frozenset({"/hello"})


@dataclass(frozen=True)
class TimelineEntry:
    t: float  # seconds since the first message (log time)
    type: str  # the protocol message type: frame, intent, robot, controller, event, scene, ...
    msg: bytes  # the message's JSON object, as recorded


@dataclass(frozen=True)
class Timeline:
    path: Path
    complete: bool  # False: the recording was cut short (a killed recorder, a cut copy)
    t0_ns: int | None  # log time of the first message; None for a recording without any
    duration_s: float  # the last message's t
    counts: dict[str, int] = field(default_factory=dict)  # messages per type
    metadata: dict[str, str] = field(default_factory=dict)  # the session's (ahead.session record)
    messages: list[TimelineEntry] = field(default_factory=list)

    def encode(self) -> bytes:
        """Compact UTF-8 JSON (no spaces), the messages spliced in as they were recorded."""
        head = {
            "path": str(self.path),
            "complete": self.complete,
            "t0_ns": self.t0_ns,
            "duration_s": self.duration_s,
            "counts": self.counts,
            "metadata": self.metadata,
        }
        types = {kind: json.dumps(kind).encode() for kind in self.counts}
        items = [
            b'{"t":%s,"type":%s,"msg":%s}' % (repr(e.t).encode(), types[e.type], e.msg) for e in self.messages
        ]
        opening = json.dumps(head, separators=(",", ":"))[:-1].encode()  # without its closing brace
        return b"".join([opening, b',"messages":[', b",".join(items), b"]}"])


def build_timeline(path: str | Path) -> Timeline:
    """The timeline of the recording at *path* (see the module docstring).

    Raises :class:`ahead.errors.RecordingError` for a missing file, a file that is not MCAP or a
    recording corrupt in the middle; a recording cut short gives what it holds, ``complete`` false.
    """
    p = Path(path)
    summary = summarize(p)  # a closed file: from its summary section, without reading the messages
    recorded = [m for m in read_raw_messages(p) if m.topic not in SKIPPED_TOPICS]
    recorded.sort(key=lambda m: m.log_time_ns)  # stable: file order among equal times
    t0 = recorded[0].log_time_ns if recorded else None
    counts: dict[str, int] = {}
    messages = []
    for m in recorded:
        if not (m.data.lstrip()[:1] == b"{" and m.data.rstrip()[-1:] == b"}"):  # cheap: not decoded
            raise RecordingError(
                f"a message on topic {m.topic!r} in {p} is not a JSON object; "
                "`ahead view` plays recordings written by AHEAD"
            )
        kind = _type_of(m)
        counts[kind] = counts.get(kind, 0) + 1
        messages.append(TimelineEntry(round((m.log_time_ns - (t0 or 0)) / 1e9, 6), kind, m.data))
    return Timeline(
        path=p,
        complete=summary.complete,
        t0_ns=t0,
        duration_s=messages[-1].t if messages else 0.0,
        counts=counts,
        metadata=summary.metadata.get(METADATA_NAME, {}),
        messages=messages,
    )


def _type_of(m: RawMessage) -> str:
    """The message type a topic holds: ``/frame`` -> ``frame`` (a foreign topic keeps its whole name)."""
    return m.topic[1:] if m.topic.startswith("/") and m.topic.count("/") == 1 else m.topic
