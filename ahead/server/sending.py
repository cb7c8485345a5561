"""Bounded sends: a client that stops reading never makes the server wait.

Every message the server sends during a session (``intent``, ``controller``, ``robot``, ``scene``,
``error``... to the controller; everything to the observers) goes through ``send``. When the
connection's write buffer (what the kernel has not taken yet) already holds more than
``server.max_send_buffer_bytes``, the message is **dropped** and ``send`` returns False for the caller
to count; otherwise it is written at once. A connection that is closing gets nothing either (its reader
ends the session): websockets would wait there for the close to finish.

Why ``send`` never waits: websockets' ``send`` waits in ``drain()`` only while the transport has paused
writing, which it does once its buffer passes the high-water mark and undoes once the buffer is back
under the low-water mark. The service is served with ``write_limit(bound)``: low water at the bound,
high water ``HEADROOM`` above it. A message is written only when the buffer is at most the bound, so
writing was not paused (paused means over the low-water mark); after the write the buffer is at most
the bound plus that message, under the high-water mark unless the message alone is over ``HEADROOM``
(1 MiB: none of the server's messages comes near). So the frame path, which sends under the
pipeline's lock, never waits for a peer: the arm is steered and held on time whatever the peer does.
"""

from __future__ import annotations

import contextlib

from websockets.asyncio.server import ServerConnection
from websockets.exceptions import ConnectionClosed
from websockets.protocol import State

HEADROOM = 1 << 20  # the largest message written without ever waiting for the peer


def write_limit(bound: int) -> tuple[int, int]:
    """websockets' ``write_limit`` (high, low water) for a send bound (``server.max_send_buffer_bytes``)."""
    return bound + HEADROOM, bound


def buffered(ws: ServerConnection) -> int:
    """Bytes written to the connection that the kernel has not taken yet."""
    transport = ws.transport
    return 0 if transport is None else int(transport.get_write_buffer_size())


async def send(ws: ServerConnection, data: str, bound: int) -> bool:
    """Write *data* now, or drop it (False) when more than *bound* bytes are still waiting to go out.

    A connection that is not open gets nothing and is not counted as a drop (True): it is closing and
    its reader ends the session or the observer."""
    if ws.state is not State.OPEN:
        return True
    if buffered(ws) > bound:
        return False
    with contextlib.suppress(ConnectionClosed):  # closed under us: the same as above
        await ws.send(data)
    return True
