"""Pure tests of the connection rules and the codec: no socket, no event loop."""

from __future__ import annotations

import json
from typing import Any

import pytest

from ahead.errors import ProtocolError
from ahead.protocol.codec import decode
from ahead.protocol.messages import Frame, Hello
from ahead.protocol.session import Accepted, ConnectionRules, Rejected, State, TokenBucket


def hello(**kw: Any) -> str:
    return json.dumps({"type": "hello", "protocol": "1.0", "client": "t", "tracking_hz": 60, **kw})


def frame(t: float, **kw: Any) -> str:
    return json.dumps(
        {
            "type": "frame",
            "t": t,
            "joints": [[0, 0, 0]] * 26,
            "head": {"position": [0, 0.4, 0], "rotation": [0, 0, 0, 1]},
            **kw,
        }
    )


def event(t: float, kind: str, **kw: Any) -> str:
    return json.dumps({"type": "event", "t": t, "kind": kind, **kw})


def rules(**kw: Any) -> ConnectionRules:
    args: dict[str, Any] = dict(
        auth_token=None,
        max_message_bytes=65536,
        max_rate_hz=1000.0,
        object_ids=lambda: {"a", "b"},
        slot_ids=lambda: {"s1"},
        now=0.0,
    )
    args.update(kw)
    return ConnectionRules(**args)


def code(result: Accepted | Rejected) -> str:
    assert isinstance(result, Rejected), result
    return result.error.code


def test_hello_first_then_frames() -> None:
    r = rules()
    assert code(r.receive(frame(1.0), 0.0)) == "hello_required"
    assert isinstance(r.receive(hello(), 0.0), Accepted)
    assert r.state is State.ACTIVE and r.role == "controller"
    accepted = r.receive(frame(1.0), 0.0)
    assert isinstance(accepted, Accepted) and isinstance(accepted.message, Frame)


def test_version_major_is_checked_and_fatal() -> None:
    r = rules()
    result = r.receive(hello(protocol="2.1"), 0.0)
    assert code(result) == "unsupported_version" and result.fatal  # type: ignore[union-attr]
    assert r.state is State.CLOSED


def test_auth_token() -> None:
    assert code(rules(auth_token="tok-12345").receive(hello(), 0.0)) == "auth_failed"
    assert code(rules(auth_token="tok-12345").receive(hello(auth_token="nope"), 0.0)) == "auth_failed"
    assert isinstance(rules(auth_token="tok-12345").receive(hello(auth_token="tok-12345"), 0.0), Accepted)


def test_admission_is_decided_here_and_is_fatal() -> None:
    busy = rules(controller=lambda: "quest-1")
    r = busy.receive(hello(role="controller"), 0.0)
    assert isinstance(r, Rejected) and r.fatal and r.error.code == "controller_busy"
    assert r.error.field == "role" and "quest-1" in r.error.message and busy.state is State.CLOSED
    assert isinstance(rules(controller=lambda: "quest-1").receive(hello(role="observer"), 0.0), Accepted)
    full = rules(observers_free=lambda: 0, max_observers=4)
    r = full.receive(hello(role="observer"), 0.0)
    assert isinstance(r, Rejected) and r.fatal and r.error.code == "observers_full"
    assert "4 observers" in r.error.message
    assert isinstance(rules(observers_free=lambda: 0).receive(hello(role="controller"), 0.0), Accepted)


def test_timestamps_may_repeat_but_not_go_back() -> None:
    r = rules()
    r.receive(hello(), 0.0)
    assert isinstance(r.receive(frame(2.0), 0.0), Accepted)
    assert isinstance(r.receive(frame(2.0), 0.0), Accepted)  # a duplicate: the resampler drops it
    assert code(r.receive(frame(1.999), 0.0)) == "timestamp_backwards"
    assert isinstance(r.receive(frame(2.1), 0.0), Accepted)  # the refused frame did not move the clock


def test_grasp_release_consistency() -> None:
    r = rules()
    r.receive(hello(), 0.0)
    assert code(r.receive(event(1.0, "grasp"), 0.0)) == "invalid_field"
    assert code(r.receive(event(1.0, "grasp", object_id="zzz"), 0.0)) == "unknown_object"
    assert isinstance(r.receive(event(1.0, "grasp", object_id="a"), 0.0), Accepted)
    assert r.holding == "a"
    assert code(r.receive(event(1.1, "grasp", object_id="b"), 0.0)) == "invalid_event"
    assert code(r.receive(event(1.2, "slot_entry", slot_id="s9"), 0.0)) == "unknown_slot"
    assert isinstance(r.receive(event(1.2, "slot_entry", slot_id="s1"), 0.0), Accepted)
    assert code(r.receive(event(1.3, "release", object_id="b"), 0.0)) == "invalid_event"
    assert isinstance(r.receive(event(1.3, "release", object_id="a"), 0.0), Accepted)
    assert r.holding is None


def test_observer_cannot_send_motion() -> None:
    r = rules()
    r.receive(hello(role="observer"), 0.0)
    assert code(r.receive(frame(1.0), 0.0)) == "observer_read_only"


def test_size_limit() -> None:
    r = rules(max_message_bytes=2048)
    r.receive(hello(), 0.0)
    assert code(r.receive(frame(1.0, client_note="x" * 3000), 0.0)) == "too_large"


def test_token_bucket_refills() -> None:
    bucket = TokenBucket(rate=10.0, burst=10.0, now=0.0)
    assert sum(bucket.take(0.0) for _ in range(20)) == 10
    assert not bucket.take(0.05)
    assert bucket.take(0.1)


def test_rate_limit_in_rules() -> None:
    r = rules(max_rate_hz=50.0)
    results = [r.receive(frame(1.0 + i / 1000), i / 1000) for i in range(100)]
    assert sum(isinstance(x, Rejected) and x.error.code == "rate_limited" for x in results) > 30


@pytest.mark.parametrize(
    ("raw", "expected_code", "expected_field"),
    [
        ("", "bad_json", "$"),
        ("null", "not_object", "$"),
        ('{"type": 3}', "unknown_type", "type"),
        (frame(1.0, tracked="maybe"), "invalid_field", "tracked"),
        (frame(1.0, joint_tracked=[True] * 25), "invalid_field", "joint_tracked"),
        (hello(tracking_hz=0), "invalid_field", "tracking_hz"),
        (hello(role="admin"), "invalid_field", "role"),
        (json.dumps({"type": "select", "t": 1.0, "target": "robot", "id": "a"}), "invalid_field", "target"),
        (event(1.0, "grasp", object_id="has space"), "invalid_field", "object_id"),
    ],
)
def test_decode_errors_name_the_field(raw: str, expected_code: str, expected_field: str) -> None:
    with pytest.raises(ProtocolError) as exc:
        decode(raw)
    assert (exc.value.code, exc.value.field) == (expected_code, expected_field)


def test_wrong_joint_count_hint_mentions_webxr() -> None:
    with pytest.raises(ProtocolError, match="WebXR"):
        decode(
            json.dumps(
                {
                    "type": "frame",
                    "t": 1.0,
                    "joints": [[0, 0, 0]] * 25,
                    "head": {"position": [0, 0, 0], "rotation": [0, 0, 0, 1]},
                }
            )
        )


def test_quaternion_is_renormalised() -> None:
    f = decode(frame(1.0).replace('"rotation": [0, 0, 0, 1]', '"rotation": [0, 0, 0, 1.05]'))
    assert isinstance(f, Frame) and f.head.rotation == (0.0, 0.0, 0.0, 1.0)


def test_models_round_trip() -> None:
    h = decode(hello(auth_token="abc", handedness="left"))
    assert isinstance(h, Hello) and h.handedness == "left"
    assert decode(h.model_dump_json()) == h


def test_absurd_protocol_version_is_a_field_error_not_an_exception() -> None:
    r = rules()
    for version in ("1." + "9" * 4301, "9" * 10 + ".0", "١.٠"):  # huge, too many digits, non-ASCII digits
        result = r.receive(hello(protocol=version), 0.0)
        assert isinstance(result, Rejected) and not result.fatal
        assert (result.error.code, result.error.field) == ("invalid_field", "protocol")
    assert r.state is State.AWAITING_HELLO and isinstance(r.receive(hello(), 0.0), Accepted)


def test_binary_messages_are_refused_and_sizes_are_utf8_bytes() -> None:
    r = rules(max_message_bytes=4096)
    r.receive(hello(), 0.0)
    result = r.receive(frame(1.0).encode(), 0.0)
    assert code(result) == "binary_message" and "text frame" in result.error.message  # type: ignore[union-attr]
    wide = frame(1.0, seq=1)[:-1] + ', "pad": "' + "€" * 2000 + '"}'  # < 4096 characters, > 4096 bytes
    assert len(wide) < 4096 < len(wide.encode())
    assert code(r.receive(wide, 0.0)) == "too_large"
    assert isinstance(r.receive(frame(1.0), 0.0), Accepted)


def test_a_clock_jump_is_refused_without_moving_the_clock_and_a_persistent_one_rebases() -> None:
    r = rules(max_clock_jump_s=5.0)
    r.receive(hello(), 0.0)
    for t in (1.00, 1.02):
        assert isinstance(r.receive(frame(t), 0.0), Accepted)
    assert code(r.receive(frame(9_999_999.0), 0.0)) == "timestamp_jump"
    for t in (1.04, 1.06, 5.0):  # the session's clock carries on; a jump of < 5 s is motion as usual
        assert isinstance(r.receive(frame(t), 0.0), Accepted)
    # a clock that really jumped: refused until 5 consecutive frames agree, then the session follows it
    results = [r.receive(frame(5000.0 + i / 60), 0.0) for i in range(6)]
    assert [code(x) for x in results[:4]] == ["timestamp_jump"] * 4
    assert all(isinstance(x, Accepted) for x in results[4:])
    assert code(r.receive(frame(5.1), 0.0)) == "timestamp_backwards"


def test_one_event_or_select_from_a_jumped_clock_is_refused_and_later_ones_are_served() -> None:
    r = rules(max_clock_jump_s=5.0)
    r.receive(hello(), 0.0)
    assert isinstance(r.receive(frame(1.0), 0.0), Accepted)
    assert code(r.receive(event(1e7, "grasp", object_id="a"), 0.0)) == "timestamp_jump"
    select = json.dumps({"type": "select", "t": 1e7, "target": "object", "id": "a"})
    assert code(r.receive(select, 0.0)) == "timestamp_jump"
    # the event clock did not move: the next real event (and select) on the frames' clock are accepted
    assert isinstance(r.receive(event(1.01, "grasp", object_id="a"), 0.0), Accepted)
    select = json.dumps({"type": "select", "t": 1.02, "target": "slot", "id": "s1"})
    assert isinstance(r.receive(select, 0.0), Accepted)
    assert isinstance(r.receive(event(4.5, "release", object_id="a"), 0.0), Accepted)  # < 5 s: fine


@pytest.mark.parametrize("name", ["alice", "Bob_2", "op.7-x", "a", "A" * 64])
def test_an_operator_name_that_is_a_safe_file_name_is_accepted(name: str) -> None:
    r = rules()
    accepted = r.receive(hello(operator=name), 0.0)
    assert isinstance(accepted, Accepted) and isinstance(accepted.message, Hello)
    assert accepted.message.operator == name
    assert r.hello is not None and r.hello.operator == name


@pytest.mark.parametrize("name", ["", "../etc", ".hidden", "-x", "al ice", "a/b", "A" * 65, "alice\n", "é"])
def test_an_operator_name_that_is_no_safe_file_name_is_a_field_error(name: str) -> None:
    r = rules()
    refused = r.receive(hello(operator=name), 0.0)
    assert isinstance(refused, Rejected) and not refused.fatal
    assert (refused.error.code, refused.error.field) == ("invalid_field", "operator")
    assert "alice" in refused.error.message  # the hint shows a good name
    assert r.state is State.AWAITING_HELLO  # a corrected hello is still welcome
    assert isinstance(r.receive(hello(operator="alice"), 0.0), Accepted)


def test_without_an_operator_the_hello_has_none_and_an_observer_may_name_one() -> None:
    assert decode(hello()).operator is None  # type: ignore[union-attr]
    r = rules()
    assert isinstance(r.receive(hello(role="observer", operator="carol"), 0.0), Accepted)
    assert r.role == "observer"
