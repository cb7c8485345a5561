"""Fresh frames first: when a live controller's frames back up, only the newest of them is handled.

A stalled service (a slow stage, a paused process) or a link that delivers a burst (Wi-Fi) leaves
frames queued in the connection. Running the pipeline on each of them in turn answers hands that are
seconds old and keeps every later frame waiting behind them. The rule (``Backlog``, I/O-free):

- A frame that arrives while another message is already queued behind it is held, not handled.
- If the next accepted message is a frame, the held frame is **shed**: counted, recorded as received
  (``/frame``), never handed to the pipeline. When the run's newest frame is handed on, one ``/shed``
  record (``ShedRecord``) follows its ``/frame`` and says how many ``/frame`` records before that one
  were shed.
- If it is an event or a select, the held frame is handled first, then the event: events and selects
  are never shed and keep their order with the frames before them, so the newest frame before an
  event is the hand the event happened with.
- When nothing more is queued, the held frame is handled.

So of each run of frames that were queued together with nothing accepted between them but frames,
exactly the newest is handled. A refused message (answered with an ``error``) never reaches the
pipeline and does not end a run. Shedding is by arrival, not by headset time, so a replay that must
give the recorded intents turns it off (``hello.realtime: false``) and leaves the recording's shed
frames out (``ahead.replay``); ``server.shed_frames: false`` turns it off for every session.

Shed frames reach no stage, the resampler included (a replay could not reproduce a window that saw
them): after a backlog longer than ``window.max_gap_s`` the next intents are not ready (``gap``) and
the arm holds, as for a tracking gap, until the window has refilled with fresh frames. A burst whose
first frame is read alone (its bytes came in pieces) has that frame handled at once: the rule never
waits for what has not arrived.

Knowing that a message is queued (``Readahead``) costs no event-loop turn and no system call on the
quiet path: websockets keeps the frames it has parsed in its ``Assembler``
(``connection.recv_messages``), which is looked at directly (0.3 us). Inside a backlog, once that
queue is empty, the kernel is asked (``FIONREAD``, 3.5 us on this VM) whether it holds more for the
socket: the transport reads at most 256 KB a turn, so a long stall leaves most of its frames there.
Only then does the ingest yield to the loop (twice, usually) so that the transport reads them. Over
TLS the TLS transport also holds ciphertext it has read but not yet decrypted for websockets (it reads
on while websockets' queue is full), which the kernel's count does not see: that is counted too
(tested on a paused TLS transport holding ciphertext; shedding itself is tested over ws:// and
wss://). A reader task feeding a queue would cost a task switch on every frame instead.
"""

from __future__ import annotations

import array
import asyncio
import contextlib
import logging
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from pydantic import BaseModel, ConfigDict, Field

from ahead.config import ServerConfig
from ahead.protocol.messages import Hello

try:  # POSIX: bytes the kernel holds for a socket
    import fcntl
    import termios

    _FIONREAD: int | None = termios.FIONREAD
except ImportError:  # pragma: no cover - Windows: only websockets' own queue is looked at
    _FIONREAD = None

log = logging.getLogger(__name__)

T = TypeVar("T")

# Loop turns the ingest yields, at most, for the kernel's bytes to reach websockets before it decides
# that nothing more is queued (the reader runs after the task in the turn it is woken in: two suffice).
READAHEAD_TURNS = 3


def sheds(settings: ServerConfig, hello: Hello) -> bool:
    """Whether a session sheds: a live controller (``hello.realtime`` not false) on a service that sheds."""
    return settings.shed_frames and hello.role == "controller" and hello.realtime is not False


class ShedRecord(BaseModel):
    """The recording's ``/shed`` record, right after the ``/frame`` of a run's newest frame (the one
    handled): the ``count`` ``/frame`` records before that one were shed."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    count: int = Field(ge=1, description="frames of the run that were shed")
    first_t: float = Field(description="headset time of the run's first shed frame")
    last_t: float = Field(description="headset time of its last shed frame")
    newer_t: float = Field(description="headset time of the frame handled instead (the run's newest)")
    total: int = Field(ge=1, description="frames shed in this session so far, these included")


@dataclass(frozen=True, slots=True)
class Ready(Generic[T]):
    """A frame to hand to the pipeline, with the older frames of its run that were shed (their count,
    the first and the last of them)."""

    frame: T
    shed: int = 0
    first_shed: T | None = None
    last_shed: T | None = None


class Backlog(Generic[T]):
    """The shedding rule of one connection (see the module docstring). Not thread-safe.

    ``enabled=False`` hands every frame on at once: nothing is ever held or shed.
    """

    def __init__(self, enabled: bool) -> None:
        self.enabled = enabled
        self.held: T | None = None
        self._run = 0  # frames shed since the last frame handed on
        self._first: T | None = None  # ... the first and the last of them
        self._last: T | None = None
        self.shed_total = 0

    def frame(self, frame: T, more: bool) -> Ready[T] | None:
        """An accepted frame; ``more``: another message has already arrived behind it. The frame to
        handle now, or None: it is held until the next message says (the held one it replaces is shed)."""
        if not self.enabled:
            return Ready(frame)
        shed = self.held
        if shed is not None:
            self._run += 1
            self.shed_total += 1
            self._first = shed if self._first is None else self._first
            self._last = shed
        self.held = frame
        return None if more else self.flush()

    def flush(self) -> Ready[T] | None:
        """The held frame, to be handled now: an event or a select follows it, or nothing more is queued."""
        frame, self.held = self.held, None
        if frame is None:
            return None
        ready = Ready(frame, self._run, self._first, self._last)
        self._run, self._first, self._last = 0, None, None
        return ready


class Readahead:
    """Whether another message has already arrived on a websockets 17 connection.

    ``buffered`` reads websockets' own queue of parsed frames (``recv_messages.frames``, a deque of
    ``websockets.frames.Frame``): a whole message is there when one of them ends one (``fin``), and
    then ``recv()`` returns it without waiting. ``more`` also counts the bytes the kernel holds for the
    socket, yielding to the loop (at most ``READAHEAD_TURNS`` turns) until they reach websockets.
    A connection without those internals (another websockets version, a test double) never reports
    anything queued: every frame is then handled, as without shedding.
    """

    def __init__(self, ws: Any) -> None:
        self._frames: deque[Any] | None = None
        self._fd = -1
        try:
            queue = ws.recv_messages.frames.queue
            if isinstance(queue, deque):
                self._frames = queue
        except AttributeError:
            pass
        if self._frames is None:
            log.warning("this websockets has no recv_messages queue to look at: frames are never shed")
        transport = getattr(ws, "transport", None)
        sock = transport.get_extra_info("socket") if transport is not None else None
        with contextlib.suppress(AttributeError, OSError, ValueError):
            self._fd = sock.fileno() if sock is not None else -1
        # Over TLS (wss://, what a Quest's page uses) the transport goes on reading ciphertext from the
        # socket while websockets' queue is full, up to 256 kB that the kernel's count no longer sees;
        # asyncio's TLS transport says how much (its ``get_read_buffer_size``; a plain one has none).
        self._tls_pending: Callable[[], int] | None = getattr(transport, "get_read_buffer_size", None)
        self._buf = array.array("i", [0])
        self._busy = False  # the last look found a message queued: inside a backlog

    @property
    def works(self) -> bool:
        return self._frames is not None

    def buffered(self) -> bool:
        frames = self._frames
        if not frames:
            return False
        if frames[0].fin:
            return True
        return any(f.fin for f in frames)

    def unread(self) -> int:
        """Bytes that arrived for the connection and have not reached websockets (0 when unknown): what
        the kernel holds for the socket and, over TLS, the ciphertext the TLS transport holds."""
        n = self._tls_pending() if self._tls_pending is not None else 0
        if self._fd < 0 or _FIONREAD is None:
            return n
        try:
            fcntl.ioctl(self._fd, _FIONREAD, self._buf, True)
        except OSError:  # closed under us
            self._fd = -1
            return n
        return n + int(self._buf[0])

    async def more(self) -> bool:
        """True when a whole message is already here (``recv()`` will not wait for it).

        The kernel is asked only inside a backlog (the last look found a message queued): a frame that
        came alone, on the quiet path, costs a look at websockets' queue and nothing else."""
        if self._frames is None:
            return False
        if self.buffered():
            self._busy = True
            return True
        if not self._busy:
            return False
        self._busy = False
        for _ in range(READAHEAD_TURNS):
            if self.unread() == 0:
                return False
            await asyncio.sleep(0)  # the transport reads what the kernel holds, in this turn or the next
            if self.buffered():
                self._busy = True
                return True
        return False
