"""The secondary interface's message stream, I/O-free: robot messages out and back, state packages skipped."""

from __future__ import annotations

import struct

import pytest

from ahead.errors import RobotError
from ahead.ur.secondary import (
    ERROR_CODE,
    KEY,
    RUNTIME_EXCEPTION,
    TEXT,
    MessageDecoder,
    RobotMessage,
    refused_reason,
    version_message,
)


def test_messages_round_trip_split_anywhere() -> None:
    messages = [
        RobotMessage(RUNTIME_EXCEPTION, "compile_error_name_not_found:servol:", line=25, column=5),
        RobotMessage(KEY, "PROGRAM_XXX_STARTED", title="ahead_servo"),
        RobotMessage(TEXT, "hello"),
        RobotMessage(ERROR_CODE, "Protective stop", code=209, argument=0),
    ]
    state = struct.pack(">iB", 5 + 4, 16) + b"\x00" * 4  # a robot state package: skipped
    stream = version_message(5, 15, 0, 0) + state + b"".join(m.encode() for m in messages)
    decoder, out = MessageDecoder(), []
    for i in range(0, len(stream), 7):  # TCP may split a package anywhere
        decoder.feed(stream[i : i + 7])
        out.extend(decoder)
    assert [(m.kind, m.text, m.title, m.line, m.column, m.code) for m in out] == [
        (m.kind, m.text, m.title, m.line, m.column, m.code) for m in messages
    ]


def test_a_bad_stream_is_named() -> None:
    decoder = MessageDecoder()
    decoder.feed(struct.pack(">iB", 2, 20))
    with pytest.raises(RobotError, match="is this port 30002"):
        list(decoder)


def test_refusals_say_what_to_fix() -> None:
    syntax = RobotMessage(RUNTIME_EXCEPTION, "syntax_error_on_line:4:end:", line=4, column=1)
    assert "syntax error (line 4, column 1" in refused_reason(syntax)
    missing = RobotMessage(RUNTIME_EXCEPTION, "compile_error_name_not_found:servol:", line=2, column=3)
    assert "servoj, not servol" in refused_reason(missing)
