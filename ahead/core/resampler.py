"""Resample the irregular headset stream into fixed windows of exactly T frames (III-A.1).

The headset reports hand and head poses at whatever rate tracking manages (30-120 Hz, with jitter and
dropped frames); the intent model wants exactly ``T`` frames, ``dt = seconds / T`` apart, ending at the
newest sample. Every push samples the buffered stream at ``t_end - (T-1-k) * dt``: joints and head
position by linear interpolation, head rotation and head-forward ray by SLERP. At exactly ``1/dt`` Hz
the window is the last ``T`` raw frames unchanged (query times that coincide with a sample snap onto it).

Hand data comes only from samples whose hand is tracked, so a run of untracked frames is a gap in the hand
data; gaps up to ``max_gap_s`` are interpolated over, longer ones make the window :class:`Hold` until they
leave it. Head data comes from every sample: the head is tracked even when the hand is not.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import Final

import numpy as np
import numpy.typing as npt

from ahead.core.geometry import FloatArray
from ahead.core.hand import NUM_OPENXR_JOINTS

IntArray = npt.NDArray[np.intp]

_JOINTS_SHAPE: Final = (NUM_OPENXR_JOINTS, 3)
# Two times closer than this are the same instant (or 16 ulp of t, for huge clocks). It must exceed the
# rounding of ``t - k * dt`` so that an exact 60 Hz stream lands on its raw frames, and stay far below
# any real frame spacing so that snapping a query onto a sample moves nothing measurably.
_EPS_S: Final = 1e-9
# SLERP weights sin(u θ) / sin θ tend to u as θ -> 0; the floor keeps θ = 0 (identical samples) off 0/0.
_MIN_ARC: Final = 1e-12


@dataclass(frozen=True, eq=False)
class Sample:
    """One raw headset frame as the core sees it (world frame, metres, seconds)."""

    t: float  # headset timestamp
    joints: FloatArray  # (26, 3) OpenXR joint positions
    hand_tracked: bool  # False if the hand, or any of the 21 joints the model uses, is untracked
    head_position: FloatArray  # (3,)
    head_rotation: FloatArray  # (4,) unit quaternion x, y, z, w


@dataclass(frozen=True, eq=False)
class Window:
    """Exactly T frames, uniformly spaced in time, ending at the newest sample."""

    times: FloatArray  # (T,)
    joints: FloatArray  # (T, 26, 3)
    head_position: FloatArray  # (T, 3)
    head_rotation: FloatArray  # (T, 4) unit x, y, z, w; signs kept continuous (q and -q are one rotation)
    head_forward: FloatArray  # (T, 3) unit vectors

    @property
    def t_end(self) -> float:
        return float(self.times[-1])

    @property
    def frames(self) -> int:
        return int(self.times.shape[0])


class HoldReason(StrEnum):
    WARMING_UP = "warming_up"  # the buffer does not reach back a full window yet
    GAP = "gap"  # the window spans a longer stretch without a tracked hand than max_gap_s
    UNTRACKED = "untracked"  # the newest sample has no tracked hand


@dataclass(frozen=True)
class Hold:
    """The window is not ready; downstream must hold, not guess."""

    t: float
    reason: HoldReason
    detail: str  # human-readable, e.g. "0.18 s without a tracked hand (limit 0.10 s)"


class _Track:
    """Time-ordered samples in a flat buffer, kept contiguous so searchsorted and gathers run on views.

    New samples go at the end; when the end is reached the live part is moved to the front (or the buffer
    doubles if it is more than half full), so appends are amortised O(1) and never copy per push.
    """

    def __init__(self, shapes: Sequence[tuple[int, ...]], capacity: int) -> None:
        self._shapes = tuple(shapes)
        self._cap = capacity
        self._times: FloatArray = np.empty(capacity)
        self._data: list[FloatArray] = [np.empty((capacity, *s)) for s in self._shapes]
        self._start = 0
        self._stop = 0

    def __len__(self) -> int:
        return self._stop - self._start

    def clear(self) -> None:
        self._start = self._stop = 0

    @property
    def times(self) -> FloatArray:
        return self._times[self._start : self._stop]

    def field(self, k: int) -> FloatArray:
        return self._data[k][self._start : self._stop]

    def first_time(self) -> float:
        return float(self._times[self._start])

    def last_time(self) -> float:
        return float(self._times[self._stop - 1])

    def append(self, t: float, values: Sequence[FloatArray]) -> None:
        if self._stop == self._cap:
            self._make_room()
        self._times[self._stop] = t
        for arr, v in zip(self._data, values, strict=True):
            arr[self._stop] = v
        self._stop += 1

    def trim(self, t_keep: float) -> None:
        """Drop the samples before the last one at or before ``t_keep``: no window will need them again."""
        k = int(np.searchsorted(self.times, t_keep, side="right")) - 1
        if k > 0:
            self._start += k

    def _make_room(self) -> None:
        n = len(self)
        if 2 * n > self._cap:  # more than half full: grow, or compaction would run again almost at once
            self._cap *= 2
            times = np.empty(self._cap)
            times[:n] = self.times
            self._times = times
            data = []
            for arr, s in zip(self._data, self._shapes, strict=True):
                new = np.empty((self._cap, *s))
                new[:n] = arr[self._start : self._stop]
                data.append(new)
            self._data = data
        else:  # the live part sits in the upper half, so source and destination do not overlap
            self._times[:n] = self.times
            for arr in self._data:
                arr[:n] = arr[self._start : self._stop]
        self._start, self._stop = 0, n


def _interpolation(times: FloatArray, tq: FloatArray, eps: float) -> tuple[IntArray, FloatArray, FloatArray]:
    """Where each query time falls in ``times``: left neighbour ``i``, fraction ``u``, and the matrix.

    ``M`` (queries, samples) has ``1 - u`` at ``i`` and ``u`` at ``i + 1`` in each row, so linear
    interpolation of any per-sample array is one matmul, ``M @ values``, exact where ``u`` is 0 or 1.
    A query within ``eps`` of a sample gets ``u`` exactly 0 or 1, so an on-grid stream is copied, not
    blended. Callers guarantee at least two samples and ``times[0] <= tq[0] + eps``.
    """
    n = times.shape[0]
    k = np.searchsorted(times, tq + eps, side="right")  # >= 1 by the caller's guarantee
    np.minimum(k, n - 1, out=k)  # the newest query interpolates the last interval at u = 1
    i = k - 1
    t0 = times[i]
    t1 = times[k]
    after = tq - t0
    before = t1 - tq
    u = after / (t1 - t0)
    # The snaps also clamp: u < 0 needs after < 0 and u > 1 needs before < 0 (np.clip is slow here).
    u[after < eps] = 0.0
    u[before < eps] = 1.0
    m = np.zeros((tq.shape[0], n))
    rows = np.arange(tq.shape[0])
    m[rows, i] = 1.0 - u
    m[rows, k] = u
    return i, u, m


def _arc(a: tuple[float, ...], b: tuple[float, ...]) -> float:
    """Angle between unit vectors; the atan2 form stays accurate when they are nearly equal or opposite."""
    d = math.sqrt(sum((p - q) * (p - q) for p, q in zip(a, b, strict=True)))
    s = math.sqrt(sum((p + q) * (p + q) for p, q in zip(a, b, strict=True)))
    return max(2.0 * math.atan2(d, s), _MIN_ARC)


class Resampler:
    """Turn pushed :class:`Sample` s into a :class:`Window` of ``frames`` frames, or a :class:`Hold`.

    ``frames`` frames ``seconds / frames`` apart (the defaults give 30 frames at 1/60 s, spanning
    29/60 s). ``max_gap_s`` is the longest stretch without a tracked hand that is interpolated over.
    """

    def __init__(self, frames: int = 30, seconds: float = 0.5, max_gap_s: float = 0.1) -> None:
        if frames < 2:
            raise ValueError(f"frames must be at least 2, got {frames}")
        if not seconds > 0:
            raise ValueError(f"seconds must be positive, got {seconds}")
        if not max_gap_s > 0:
            raise ValueError(f"max_gap_s must be positive, got {max_gap_s}")
        self.frames: Final = frames
        self.seconds: Final = float(seconds)
        self.max_gap_s: Final = float(max_gap_s)
        self.dt: Final = self.seconds / frames
        self.span: Final = (frames - 1) * self.dt  # time from the first to the last frame of a window
        self._offsets: FloatArray = np.arange(frames - 1, -1, -1, dtype=np.float64) * self.dt  # (T-1-k) dt
        # Room for a window at 240 Hz before the buffers first grow; they grow on their own if needed.
        capacity = 2 * (int(self.seconds * 240) + 8)
        # Head data, from every sample: position; [rotation, forward padded to 4-D], SLERPed together;
        # and [SLERP angle, its sine] x [quaternion, forward] from the previous sample to this one.
        self._head = _Track(((3,), (2, 4), (2, 2)), capacity)
        self._hand = _Track((_JOINTS_SHAPE,), capacity)  # joints: tracked samples only
        self._last: Window | Hold | None = None
        self._window: Window | None = None
        self._newest_t = -math.inf
        self._prev: tuple[tuple[float, ...], tuple[float, ...]] | None = None  # last stored (q, forward)
        self._gap_end = -math.inf  # end time and length of the latest too-long hand gap
        self._gap_len = 0.0

    def reset(self) -> None:
        """Forget everything, e.g. when a session restarts or the headset clock jumps."""
        self._head.clear()
        self._hand.clear()
        self._last = self._window = None
        self._newest_t = -math.inf
        self._prev = None
        self._gap_end = -math.inf
        self._gap_len = 0.0

    @property
    def last(self) -> Window | Hold | None:
        """What the latest push returned (no recomputation, no copy)."""
        return self._last

    @property
    def window(self) -> Window | None:
        """The window of the latest push, or None if that push was a :class:`Hold`."""
        return self._window

    def push(self, sample: Sample) -> Window | Hold:
        """Add one sample and return the window ending at it, or why there is none."""
        t = float(sample.t)
        if t <= self._newest_t:
            if t == self._newest_t and self._last is not None:
                return self._last  # a re-sent frame: nothing new to say
            raise ValueError(f"sample time {t!r} is older than the newest sample {self._newest_t!r}")
        if not math.isfinite(t):
            raise ValueError(f"sample time must be finite, got {t!r}")
        head_position = np.asarray(sample.head_position, dtype=np.float64)
        if head_position.shape != (3,):
            raise ValueError(f"head_position must be (3,), got {head_position.shape}")
        q, forward = self._orientation(sample.head_rotation)
        joints = None
        if sample.hand_tracked:
            joints = np.asarray(sample.joints, dtype=np.float64)
            if joints.shape != _JOINTS_SHAPE:
                raise ValueError(f"joints must be {_JOINTS_SHAPE}, got {joints.shape}")

        # Validated: commit.
        self._newest_t = t
        eps = max(_EPS_S, 16.0 * math.ulp(t))
        t_first = t - self.span
        prev = self._prev if self._prev is not None else (q, forward)
        arcs = (_arc(prev[0], q), _arc(prev[1], forward))
        self._prev = (q, forward)
        self._head.append(
            t,
            (
                head_position,
                np.array((q, (*forward, 0.0))),
                np.array((arcs, (math.sin(arcs[0]), math.sin(arcs[1])))),
            ),
        )
        self._head.trim(t_first + eps)
        if joints is not None:
            if len(self._hand):
                gap = t - self._hand.last_time()
                if gap > self.max_gap_s + eps:
                    self._gap_end, self._gap_len = t, gap
            self._hand.append(t, (joints,))
            self._hand.trim(t_first + eps)

        result = self._evaluate(t, t_first, eps, joints is not None)
        self._last = result
        self._window = result if isinstance(result, Window) else None
        return result

    def _orientation(self, rotation: FloatArray) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """Unit quaternion, on the previous sample's side, and its forward ray ``rotate(q, FORWARD)``.

        q and -q are one rotation; keeping each on the previous one's side makes neighbours at most
        90 degrees apart in 4-D, so plain SLERP between them is slerp_quat's short way round, and the
        window's quaternions have no sign flips. Scalar maths: numpy costs more than it saves on 4 numbers.
        """
        r = np.asarray(rotation, dtype=np.float64)
        if r.shape != (4,):
            raise ValueError(f"head_rotation must be (4,) x, y, z, w, got {r.shape}")
        x, y, z, w = (float(c) for c in r)
        n = math.sqrt(x * x + y * y + z * z + w * w)
        if not (n > 0 and math.isfinite(n)):
            raise ValueError(f"head_rotation must be a nonzero finite quaternion, got {rotation!r}")
        x, y, z, w = x / n, y / n, z / n, w / n
        if self._prev is not None:
            px, py, pz, pw = self._prev[0]
            if x * px + y * py + z * pz + w * pw < 0:
                x, y, z, w = -x, -y, -z, -w
        # FORWARD is +z, so rotate(q, FORWARD) is the third column of quat_to_matrix(q).
        forward = (2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y))
        return (x, y, z, w), forward

    def _evaluate(self, t: float, t_first: float, eps: float, tracked: bool) -> Window | Hold:
        if not tracked:
            if len(self._hand):
                detail = f"hand not tracked for {t - self._hand.last_time():.2f} s"
            else:
                detail = "hand not tracked yet"
            return Hold(t, HoldReason.UNTRACKED, detail)
        if self._head.first_time() > t_first + eps:
            have = t - self._head.first_time()
            return Hold(t, HoldReason.WARMING_UP, f"{have:.2f} s of {self.span:.2f} s buffered")
        if self._hand.first_time() > t_first + eps:
            have = t - self._hand.first_time()
            return Hold(t, HoldReason.WARMING_UP, f"hand tracked for {have:.2f} s of {self.span:.2f} s")
        if self._gap_end > t_first + eps:
            return Hold(
                t,
                HoldReason.GAP,
                f"{self._gap_len:.2f} s without a tracked hand (limit {self.max_gap_s:.2f} s)",
            )
        return self._resample(t, eps)

    def _resample(self, t: float, eps: float) -> Window:
        times = t - self._offsets
        head = self._head
        i, u, m = _interpolation(head.times, times, eps)
        head_position: FloatArray = m @ head.field(0)
        # SLERP with the angles computed at push time: the same weights as geometry.slerp_vec /
        # slerp_quat (tests check that), without recomputing arccos and norms for every window.
        k = i + 1
        arcs = head.field(2)[k]  # (T, [angle, sine], [quaternion, forward])
        arc = arcs[:, 0]
        sin_arc = arcs[:, 1]
        uu = u[:, None]
        wa = np.sin((1.0 - uu) * arc) / sin_arc
        wb = np.sin(uu * arc) / sin_arc
        sphere = head.field(1)
        rot_fwd = wa[..., None] * sphere[i] + wb[..., None] * sphere[k]
        head_rotation = np.ascontiguousarray(rot_fwd[:, 0])
        head_forward = np.ascontiguousarray(rot_fwd[:, 1, :3])
        hand = self._hand
        if len(hand) != len(head) or hand.first_time() != head.first_time():
            # Some buffered samples are untracked: the hand has its own neighbours. (When the counts and
            # first times agree the two time lists are identical, since hand times are a subset.)
            m = _interpolation(hand.times, times, eps)[2]
        values = hand.field(0)
        joints = (m @ values.reshape(values.shape[0], -1)).reshape(times.shape[0], *_JOINTS_SHAPE)
        return Window(times, joints, head_position, head_rotation, head_forward)
