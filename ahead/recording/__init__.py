"""Session recording: every live session to one MCAP file (JSON messages, JSON Schemas).

:class:`Recorder` writes; :func:`read_messages` and :func:`summarize` read, including files cut
short by a killed process. The files open in Foxglove Studio and other MCAP tools.
"""

from ahead.recording.reader import (
    RawMessage,
    RecordedMessage,
    RecordingSummary,
    format_summary,
    read_messages,
    read_raw_messages,
    summarize,
)
from ahead.recording.writer import METADATA_NAME, Recorder

__all__ = [
    "METADATA_NAME",
    "RawMessage",
    "RecordedMessage",
    "Recorder",
    "RecordingSummary",
    "format_summary",
    "read_messages",
    "read_raw_messages",
    "summarize",
]
