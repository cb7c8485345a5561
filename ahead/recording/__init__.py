"""Session recording: every live session to one MCAP file (JSON messages, JSON Schemas).

:class:`Recorder` writes; :func:`read_messages` and :func:`summarize` read, including files cut
short by a killed process. The files open in Foxglove Studio and other MCAP tools.
"""

from ahead.recording.reader import (
    RecordedMessage,
    RecordingSummary,
    format_summary,
    read_messages,
    summarize,
)
from ahead.recording.writer import METADATA_NAME, Recorder

__all__ = [
    "METADATA_NAME",
    "RecordedMessage",
    "Recorder",
    "RecordingSummary",
    "format_summary",
    "read_messages",
    "summarize",
]
