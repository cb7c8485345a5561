"""A fixed-size record of the most recent measurements (latencies, loop lateness).

The service appends one value per frame for hours; a ``deque(maxlen=...)`` of Python numbers would
grow for its first 100,000 values (about 3.6 MB each at 90 Hz over 18 minutes) and churn an object per
value. This preallocates one numpy array, touches all of it up front and overwrites the oldest value,
so a long session's memory stays flat from the first frame (``bench/soak.py``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt


class Recent:
    """The latest ``capacity`` values appended, oldest first; ``total`` counts every value ever appended."""

    def __init__(self, capacity: int = 100_000, dtype: npt.DTypeLike = np.int64) -> None:
        if capacity < 1:
            raise ValueError(f"capacity must be at least 1, got {capacity}")
        self._data: np.ndarray[Any, Any] = np.zeros(capacity, dtype=dtype)
        self._data.fill(0)  # write every page now: RSS is what it will be, not what the first hour touches
        self._store = self._data.data.cast("B").cast(self._data.dtype.char)  # plain stores, no numpy call
        self.capacity = capacity
        self.total = 0

    def append(self, value: float) -> None:
        self._store[self.total % self.capacity] = value
        self.total += 1

    def __len__(self) -> int:
        return min(self.total, self.capacity)

    def latest(self, n: int) -> np.ndarray[Any, Any]:
        """The newest ``n`` values (fewer if fewer are kept), oldest first, as a copy."""
        n = max(0, min(n, len(self)))
        end = self.total % self.capacity
        if n <= end:
            return self._data[end - n : end].copy()
        return np.concatenate((self._data[self.capacity - (n - end) :], self._data[:end]))

    def __array__(self, dtype: npt.DTypeLike | None = None, copy: bool | None = None) -> np.ndarray[Any, Any]:
        out = self.latest(len(self))
        return out if dtype is None else out.astype(dtype)
