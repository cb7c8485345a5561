"""The I/O-free rules of one connection: size and rate limits, hello first, versions, auth, roles,
time order and event consistency. Raw text goes in; an accepted message or an error comes out.

The asyncio glue (``ahead.server.ingest``) owns the socket; this class owns every decision, so each
rule is tested without an event loop.
"""

from __future__ import annotations

import hmac
from collections.abc import Callable, Collection
from dataclasses import dataclass
from enum import IntEnum
from typing import Literal

from ahead.errors import ProtocolError, SessionError
from ahead.protocol.codec import AnyClientMessage, decode, error_message, peek_seq
from ahead.protocol.messages import PROTOCOL_MAJOR, PROTOCOL_MINOR, Error, Event, Frame, Hello, Select

# A headset clock that jumps forward more than ``max_clock_jump_s`` is believed only when this many
# consecutive frames agree on the new clock (a clock that was really re-set); until then each such frame
# is refused with ``timestamp_jump`` and the session stays on the old clock.
CLOCK_REBASE_FRAMES = 5


class State(IntEnum):
    AWAITING_HELLO = 0
    ACTIVE = 1
    CLOSED = 2


@dataclass(frozen=True)
class Accepted:
    message: AnyClientMessage


@dataclass(frozen=True)
class Rejected:
    error: Error

    @property
    def fatal(self) -> bool:
        return self.error.fatal


class TokenBucket:
    """Allows ``rate`` messages a second on average with bursts of ``burst``."""

    def __init__(self, rate: float, burst: float, now: float) -> None:
        self.rate = rate
        self.burst = burst
        self._tokens = burst
        self._last = now

    def take(self, now: float) -> bool:
        self._tokens = min(self.burst, self._tokens + (now - self._last) * self.rate)
        self._last = now
        if self._tokens >= 1.0:
            self._tokens -= 1.0
            return True
        return False


class ConnectionRules:
    """Validates every message of one connection in order.

    ``object_ids`` / ``slot_ids`` return the current scene's ids (the scene can change mid-session).
    Admission is decided here too, from what the host reports when the hello arrives: ``controller``
    gives the client name of the connected controller (None when there is none) and
    ``observers_free`` how many more observers may join.
    """

    def __init__(
        self,
        *,
        auth_token: str | None,
        max_message_bytes: int,
        max_rate_hz: float,
        object_ids: Callable[[], Collection[str]],
        slot_ids: Callable[[], Collection[str]],
        now: float,
        collect: bool = False,
        controller: Callable[[], str | None] = lambda: None,
        observers_free: Callable[[], int] = lambda: 1,
        max_observers: int = 1,
        max_clock_jump_s: float = 5.0,
        rate_burst_s: float = 1.0,
    ) -> None:
        self.state = State.AWAITING_HELLO
        self.hello: Hello | None = None
        self._auth_token = auth_token
        self._max_bytes = max_message_bytes
        # A backlog (a Wi-Fi drop, a stalled service) arrives at once: its frames were sent at the
        # tracking rate, so the burst covers many seconds of them; the ingest sheds all but the newest.
        self._bucket = TokenBucket(max_rate_hz, burst=max(10.0, max_rate_hz * rate_burst_s), now=now)
        self._object_ids = object_ids
        self._slot_ids = slot_ids
        self._last_frame_t = -1.0
        self._last_event_t = -1.0
        self._max_jump = max_clock_jump_s
        self._jumped_t = -1.0  # the last refused frame of a forward jump, and how many agree so far
        self._jumped_n = 0
        self.holding: str | None = None  # the object between grasp and release
        self._collect = collect  # data-collection server: trial_* events are allowed
        self._controller = controller
        self._observers_free = observers_free
        self._max_observers = max_observers

    @property
    def role(self) -> Literal["controller", "observer"]:
        return self.hello.role if self.hello else "observer"

    def receive(self, data: str | bytes, now: float) -> Accepted | Rejected:
        if self.state is State.CLOSED:
            raise RuntimeError("receive() on a closed connection")
        try:
            message = self._check(data, now)
        except SessionError as exc:
            fatal = exc.code in _FATAL
            if fatal:
                self.state = State.CLOSED
            return Rejected(error_message(exc, _safe_seq(data), fatal=fatal))
        except ProtocolError as exc:
            return Rejected(error_message(exc, _safe_seq(data)))
        return Accepted(message)

    def close(self) -> None:
        self.state = State.CLOSED

    # ------------------------------------------------------------------ rules

    def _check(self, data: str | bytes, now: float) -> AnyClientMessage:
        if isinstance(data, bytes):
            raise ProtocolError(
                "binary_message",
                f"a binary WebSocket message ({len(data)} bytes) was dropped; send JSON as a text frame",
            )
        # The limit is in UTF-8 bytes; a character is 1-4 of them, so only a long text needs encoding.
        size = len(data) if len(data) * 4 <= self._max_bytes else len(data.encode("utf-8", "surrogatepass"))
        if size > self._max_bytes:
            raise ProtocolError(
                "too_large",
                f"message of {size} bytes (UTF-8) exceeds the limit of {self._max_bytes} bytes",
            )
        if not self._bucket.take(now):
            raise ProtocolError(
                "rate_limited",
                f"more than {self._bucket.rate:g} messages/s; send frames at the tracking rate (30-120 Hz)",
            )
        message = decode(data)
        if isinstance(message, Hello):
            self._check_hello(message)
            return message
        if self.state is State.AWAITING_HELLO:
            raise SessionError("hello_required", "send a hello message before anything else", "type")
        if self.role == "observer":
            raise SessionError(
                "observer_read_only", f"an observer cannot send {message.type} messages", "type"
            )
        if isinstance(message, Frame):
            self._check_frame_time(message.t)
        elif isinstance(message, Event):
            self._check_event(message)
        elif isinstance(message, Select):
            self._check_event_time(message.t, "select")
            self._check_id(message.target, message.id, "id")
            self._last_event_t = message.t
        return message

    def _check_hello(self, hello: Hello) -> None:
        if self.state is not State.AWAITING_HELLO:
            raise ProtocolError("duplicate_hello", "hello was already accepted on this connection", "type")
        major, minor = _version(hello.protocol)
        if major != PROTOCOL_MAJOR:
            raise SessionError(
                "unsupported_version",
                f"protocol {hello.protocol} is not supported; this server speaks "
                f"{PROTOCOL_MAJOR}.{PROTOCOL_MINOR} (major {PROTOCOL_MAJOR} only)",
                "protocol",
            )
        del minor  # a newer minor of the same major only adds optional fields the server ignores
        if self._auth_token is not None and not (
            hello.auth_token is not None
            and hmac.compare_digest(hello.auth_token.encode(), self._auth_token.encode())
        ):
            raise SessionError(
                "auth_failed",
                "missing or wrong auth_token; use the token from the server config",
                "auth_token",
            )
        if hello.role == "controller" and (other := self._controller()) is not None:
            raise SessionError(
                "controller_busy",
                f'another client ({other!r}) controls this robot; connect with role "observer" '
                "or close that client first",
                "role",
            )
        if hello.role == "observer" and self._observers_free() <= 0:
            raise SessionError(
                "observers_full", f"{self._max_observers} observers are already connected", "role"
            )
        self.hello = hello
        self.state = State.ACTIVE

    def _check_frame_time(self, t: float) -> None:
        last = self._last_frame_t
        self._check_time(t, last, "frame")
        if last >= 0.0 and t - last > self._max_jump:
            agrees = self._jumped_n > 0 and 0.0 <= t - self._jumped_t <= self._max_jump
            self._jumped_n = self._jumped_n + 1 if agrees else 1
            self._jumped_t = t
            if self._jumped_n < CLOCK_REBASE_FRAMES:
                raise ProtocolError(
                    "timestamp_jump",
                    f"frame t={t:.6f} jumped forward by {t - last:.3f} s from the previous frame "
                    f"t={last:.6f} (more than server.max_clock_jump_s = {self._max_jump:g} s); the "
                    "headset clock must be monotonic and continuous. The frame was dropped; "
                    f"{CLOCK_REBASE_FRAMES} consecutive frames on the new clock switch the session to it",
                    "t",
                )
        self._jumped_n = 0  # a frame on the session's clock (or the re-based one) ends any jump
        self._last_frame_t = t

    def _check_event_time(self, t: float, what: str) -> None:
        """Events and selects are stamped on the frames' clock: one far ahead of the newest frame (or
        of the previous event, before any frame) is a bad clock value, refused without moving the
        session's event clock, so that one bad value cannot make every later event go backwards."""
        self._check_time(t, self._last_event_t, what)
        reference = max(self._last_frame_t, self._last_event_t)
        if reference >= 0.0 and t - reference > self._max_jump:
            raise ProtocolError(
                "timestamp_jump",
                f"{what} t={t:.6f} is {t - reference:.3f} s ahead of the session's clock (newest "
                f"frame or event t={reference:.6f}; server.max_clock_jump_s = {self._max_jump:g} s); "
                f"stamp {what}s with the frames' headset clock. The {what} was dropped",
                "t",
            )

    @staticmethod
    def _check_time(t: float, last: float, what: str) -> None:
        if t < last:
            raise ProtocolError(
                "timestamp_backwards",
                f"{what} t={t:.6f} is earlier than the previous {what} t={last:.6f}; "
                "send timestamps from one monotonic headset clock",
                "t",
            )

    def _check_id(self, kind: Literal["object", "slot"], ident: str, field: str) -> None:
        known = self._object_ids() if kind == "object" else self._slot_ids()
        if ident not in known:
            raise ProtocolError(
                f"unknown_{kind}",
                f"{kind} {ident!r} is not in the scene; known {kind}s: {', '.join(sorted(known)) or 'none'}",
                field,
            )

    def _check_event(self, event: Event) -> None:
        self._check_event_time(event.t, "event")
        if event.kind.startswith("trial_"):
            if not self._collect:
                raise ProtocolError(
                    "invalid_event",
                    f"{event.kind} is only accepted by a data-collection server (ahead collect)",
                    "kind",
                )
            if event.kind == "trial_redo":
                self.holding = None  # a redo abandons whatever the hand was doing
        elif event.kind in ("grasp", "release"):
            if event.object_id is None:
                raise ProtocolError("invalid_field", f"{event.kind} needs an object_id", "object_id")
            self._check_id("object", event.object_id, "object_id")
            if event.kind == "grasp" and self.holding is not None:
                raise ProtocolError(
                    "invalid_event", f"already holding {self.holding!r}; send its release first", "kind"
                )
            if event.kind == "release" and self.holding != event.object_id:
                held = repr(self.holding) if self.holding else "nothing"
                raise ProtocolError(
                    "invalid_event", f"release of {event.object_id!r} but the hand holds {held}", "object_id"
                )
            self.holding = event.object_id if event.kind == "grasp" else None
        else:
            if event.slot_id is None:
                raise ProtocolError("invalid_field", "slot_entry needs a slot_id", "slot_id")
            self._check_id("slot", event.slot_id, "slot_id")
        self._last_event_t = event.t


# Errors after which the connection is closed: the client cannot go on without reconnecting.
_FATAL = frozenset({"unsupported_version", "auth_failed", "controller_busy", "observers_full"})


def _version(protocol: str) -> tuple[int, int]:
    """MAJOR and MINOR of a hello.protocol; an absurd value is a field error, never an exception."""
    parts = protocol.split(".")
    if len(parts) != 2 or not all(p.isascii() and p.isdigit() and len(p) <= 9 for p in parts):
        raise ProtocolError(
            "invalid_field",
            f"protocol: {protocol[:20]!r}{'...' if len(protocol) > 20 else ''} is not a version; "
            'send the version as "MAJOR.MINOR", e.g. "1.0"',
            "protocol",
        )
    return int(parts[0]), int(parts[1])


def _safe_seq(data: str | bytes) -> int | None:
    try:
        return peek_seq(data)
    except Exception:  # an error report must never fail on the input it reports
        return None
