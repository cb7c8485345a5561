"""Poll for a condition instead of sleeping a fixed time: fast when things are fast, patient under load."""

from __future__ import annotations

import asyncio
import time
from collections.abc import Callable


async def until(
    condition: Callable[[], bool], what: str, timeout: float = 10.0, every: float = 0.005
) -> None:
    """Return as soon as ``condition()`` holds; fail naming ``what`` after ``timeout`` seconds."""
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout:g} s waiting for {what}")
        await asyncio.sleep(every)


def wait_until(condition: Callable[[], bool], what: str, timeout: float = 10.0, every: float = 0.005) -> None:
    """``until`` for synchronous tests (another thread or process does the work meanwhile)."""
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout:g} s waiting for {what}")
        time.sleep(every)
