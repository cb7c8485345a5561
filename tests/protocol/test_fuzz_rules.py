"""Fuzzing the sans-I/O connection rules: whatever a client sends, ``receive`` answers it.

A message is either accepted or refused with a documented error code that names a field; it never
raises (a raise was a 1011 close and a traceback: ``"1." + "9" * 4301`` as the protocol did). Bounded
to a few seconds: hypothesis' default of 100 examples per test, small strings."""

from __future__ import annotations

import json
import math
from typing import Any

from hypothesis import given, settings
from hypothesis import strategies as st

from ahead.protocol.docs import ERROR_CODES
from ahead.protocol.session import Accepted, ConnectionRules, Rejected, State

TYPES = ["hello", "frame", "event", "select", "pose", "intent", "", None, 7]
FIELDS = ["t", "protocol", "client", "tracking_hz", "role", "kind", "object_id", "slot_id", "seq", "head",
          "target", "id", "auth_token", "handedness", "tracked", "joints", "joint_tracked"]  # fmt: skip

# JSON values with the awkward ones in: huge and tiny numbers, long digit strings, deep nesting.
scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.floats(allow_nan=False, allow_infinity=False),
    st.text(max_size=20),
    st.sampled_from(["1." + "9" * 4301, "1.0", "1.3", "2.0", "a.b", "1e400", "-0", "controller", "observer"]),
)
values = st.recursive(
    scalars,
    lambda kids: st.lists(kids, max_size=4) | st.dictionaries(st.text(max_size=5), kids, max_size=4),
    max_leaves=12,
)
messages = st.fixed_dictionaries(
    {"type": st.sampled_from(TYPES)},
    optional={f: values for f in FIELDS},
).map(lambda d: json.dumps(d))
raw = st.one_of(
    messages,
    st.text(max_size=60),  # not JSON at all
    st.binary(max_size=30),
    st.sampled_from(["{", "[]", "null", '{"type": "hello"', "\ud800", "1" * 5000, "{}" * 3000]),
)


def rules() -> ConnectionRules:
    return ConnectionRules(
        auth_token=None,
        max_message_bytes=4096,
        max_rate_hz=1e9,
        object_ids=lambda: {"a", "b"},
        slot_ids=lambda: {"s1"},
        now=0.0,
    )


def hello() -> str:
    return json.dumps({"type": "hello", "protocol": "1.3", "client": "fuzz", "tracking_hz": 60})


def check(result: Accepted | Rejected) -> None:
    if isinstance(result, Rejected):
        error = result.error
        assert error.code in ERROR_CODES, error
        assert error.message and error.field, error


@settings(max_examples=60, deadline=None)
@given(st.lists(raw, min_size=1, max_size=6))
def test_any_message_before_hello_is_answered_never_raised(data: list[Any]) -> None:
    r = rules()
    for d in data:
        if r.state is State.CLOSED:
            break
        check(r.receive(d, 0.0))


@settings(max_examples=60, deadline=None)
@given(st.lists(raw, min_size=1, max_size=6))
def test_any_message_in_a_session_is_answered_never_raised(data: list[Any]) -> None:
    r = rules()
    assert isinstance(r.receive(hello(), 0.0), Accepted)
    for d in data:
        if r.state is State.CLOSED:
            break
        check(r.receive(d, 0.0))


times = st.floats(min_value=0.0, max_value=1e7, allow_nan=False).filter(math.isfinite)  # t <= 1e7: schema


@settings(max_examples=100, deadline=None)
@given(st.lists(times, min_size=1, max_size=30))
def test_any_sequence_of_frame_times_is_accepted_or_refused_with_a_time_error(ts: list[float]) -> None:
    r = rules()
    r.receive(hello(), 0.0)
    for t in ts:
        frame = {
            "type": "frame",
            "t": t,
            "joints": [[0, 0, 0]] * 26,
            "head": {"position": [0, 1.6, 0], "rotation": [0, 0, 0, 1]},
        }
        result = r.receive(json.dumps(frame), 0.0)
        check(result)
        if isinstance(result, Rejected):
            assert result.error.code in {"timestamp_backwards", "timestamp_jump"}, result
