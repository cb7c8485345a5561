"""The asyncio service: WebSocket ingest, sessions, recording and the pipeline's sink."""

from ahead.server.service import Service

__all__ = ["Service"]
