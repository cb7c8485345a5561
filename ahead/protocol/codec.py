"""Decode raw WebSocket text into a validated client message, or a ``ProtocolError`` naming the field."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, TypeAdapter, ValidationError

from ahead.errors import ProtocolError
from ahead.protocol.messages import CLIENT_TYPES, ClientMessage, Error, Event, Frame, Hello, Select

AnyClientMessage = Hello | Frame | Event | Select

_ADAPTER: TypeAdapter[AnyClientMessage] = TypeAdapter(ClientMessage)

# Hints appended to validation errors on fields where client authors commonly go wrong.
_HINTS = {
    "joints": "send the 26 OpenXR joints as [x, y, z] arrays in XR_EXT_hand_tracking order "
    "(a WebXR client has 25: prepend the palm, WebXR index i is OpenXR index i+1)",
    "joint_tracked": "send one flag per OpenXR joint (26), or leave the field out",
    "head": 'send {"position": [x, y, z], "rotation": [x, y, z, w]}',
    "protocol": 'send the version as "MAJOR.MINOR", e.g. "1.0"',
    "operator": "send a name of at most 64 letters, digits, '_', '.' or '-' that starts with a letter "
    "or digit, e.g. 'alice'",
}


# Errors about the shape of a field (where the hint helps), as opposed to a bad value inside it.
_SHAPE_ERRORS = frozenset(
    {"too_short", "too_long", "missing", "list_type", "tuple_type", "model_type", "string_pattern_mismatch"}
)


def decode(data: str | bytes) -> AnyClientMessage:
    """Parse one client message. Raises ``ProtocolError`` with a code and the dotted field path."""
    try:
        return _ADAPTER.validate_json(data)
    except ValidationError as exc:
        raise _to_protocol_error(exc) from None


def encode(message: BaseModel) -> str:
    return message.model_dump_json()


def error_message(exc: ProtocolError, seq: int | None = None, *, fatal: bool = False) -> Error:
    return Error(code=exc.code, message=exc.message, field=exc.field, seq=seq, fatal=fatal)


def peek_seq(data: str | bytes) -> int | None:
    """Best-effort ``seq`` of a message that failed validation, so its error can echo it."""
    import json

    try:
        obj: Any = json.loads(data)
    except ValueError:
        return None
    seq = obj.get("seq") if isinstance(obj, dict) else None
    return seq if isinstance(seq, int) and not isinstance(seq, bool) and seq >= 0 else None


def _to_protocol_error(exc: ValidationError) -> ProtocolError:
    errors = exc.errors(include_url=False)
    # A misspelt field also shows up as a missing one; the spelling is the more useful report.
    errors.sort(key=lambda e: e["type"] != "extra_forbidden")
    err = errors[0]
    kind = err["type"]
    loc = list(err["loc"])
    if kind == "json_invalid":
        return ProtocolError("bad_json", f"message is not valid JSON: {err['msg']}", "$")
    if kind == "model_attributes_type" or (kind.endswith("_type") and not loc):
        return ProtocolError("not_object", "a message must be a JSON object with a 'type' field", "$")
    if kind == "union_tag_not_found":
        return ProtocolError(
            "missing_type", f"message has no 'type'; expected one of {', '.join(CLIENT_TYPES)}", "type"
        )
    if kind == "union_tag_invalid":
        got = err.get("input", {}).get("type") if isinstance(err.get("input"), dict) else None
        return ProtocolError(
            "unknown_type",
            f"unknown message type {got!r}; expected one of {', '.join(CLIENT_TYPES)}",
            "type",
        )
    # loc starts with the discriminator tag ("frame", ...); the rest is the path inside the message.
    path = [str(p) for p in loc[1:]]
    field = ".".join(path) or "$"
    message = f"{field}: {err['msg']}"
    if kind == "extra_forbidden":
        message = f"{field}: unknown field; check the spelling against the protocol document"
    if kind == "missing":
        message = f"{field}: required field is missing"
    hint = _HINTS.get(path[0]) if path and kind in _SHAPE_ERRORS else None
    if hint:
        message += f" ({hint})"
    if len(errors) > 1:
        message += f" (and {len(errors) - 1} more error{'s' if len(errors) > 2 else ''})"
    return ProtocolError("invalid_field", message, field)
