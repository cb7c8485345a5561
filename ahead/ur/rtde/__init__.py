"""RTDE (Real-Time Data Exchange, TCP 30004): an I/O-free codec and an asyncio client.

The codec knows the wire format only; :mod:`ahead.ur.rtde.client` adds sockets, and
:mod:`ahead.ur.emulator.rtde_server` answers as a controller would, so both sides are testable offline.
"""

from ahead.ur.rtde.client import RTDEClient
from ahead.ur.rtde.codec import VARIABLES, Decoder, Recipe, RTDEError, Value

__all__ = ["VARIABLES", "Decoder", "RTDEClient", "RTDEError", "Recipe", "Value"]
