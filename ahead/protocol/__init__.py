"""Headset protocol v1: the JSON messages between a headset (or any client) and the AHEAD server.

``messages`` holds the pydantic models (the single source of truth), ``codec`` turns raw text into a
validated message or a ``ProtocolError`` naming the field, ``session`` is the I/O-free per-connection
state machine (hello first, versions, roles, time order), and ``docs`` renders docs/protocol.md and
the JSON Schema from the models.
"""

from ahead.protocol.messages import PROTOCOL_VERSION

__all__ = ["PROTOCOL_VERSION"]
