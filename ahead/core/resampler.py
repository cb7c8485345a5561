"""Resample the irregular headset stream into fixed windows of exactly T frames (III-A.1).

The headset reports hand and head poses at whatever rate tracking manages (30-120 Hz, with jitter and
dropped frames); the intent model wants exactly ``T`` frames, ``dt = seconds / T`` apart, ending at the
newest sample. Every push samples the buffered stream at ``t_end - (T-1-k) * dt``: joints and head
position by linear interpolation, head rotation and head-forward ray by SLERP. At exactly ``1/dt`` Hz
the window is the last ``T`` raw frames unchanged (query times that coincide with a sample snap onto it).

Hand data comes only from samples whose hand is tracked, so a run of untracked frames is a gap in the hand
data; gaps up to ``max_gap_s`` are interpolated over, longer ones make the window :class:`Hold` until they
leave it. Head data comes from every sample: the head is tracked even when the hand is not.

The buffers are bounded in samples whatever the timestamps say: a sample closer than ``dt / 4`` to the
sample before the newest replaces the newest instead of adding to it, so at most ``8 T + 2`` samples
span a window (headsets report at 120 Hz at most, ``dt / 4`` is 240 Hz at the defaults, so real streams
are never touched). Without it a client whose clock advances a microsecond per frame filled the window
with 500,000 frames and each frame's work grew with them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum
from typing import Final

import numpy as np

from ahead.core.geometry import FloatArray
from ahead.core.hand import NUM_OPENXR_JOINTS

_JOINTS_SHAPE: Final = (NUM_OPENXR_JOINTS, 3)
# Two times closer than this are the same instant (or 16 ulp of t, for huge clocks). It must exceed the
# rounding of ``t - k * dt`` so that an exact 60 Hz stream lands on its raw frames, and stay far below
# any real frame spacing so that snapping a query onto a sample moves nothing measurably.
_EPS_S: Final = 1e-9
# SLERP weights sin(u θ) / sin θ tend to u as θ -> 0; the floor keeps θ = 0 (identical samples) off 0/0.
_MIN_ARC: Final = 1e-12
# Columns of a head row: position, rotation quaternion, forward ray.
_POS: Final = slice(0, 3)
_ROT: Final = slice(3, 7)
_FWD: Final = slice(7, 10)
_HEAD_WIDTH: Final = 10
# Weight matrices kept for reuse, one per number of live samples (which jitter moves by one or two).
_MAX_CACHED_WEIGHTS: Final = 8
# Denser input than dt / _DECIMATE is decimated (see the module docstring).
_DECIMATE: Final = 4
# A head orientation as the resampler stores it: unit quaternion x, y, z, w, then the forward ray.
_Orientation = tuple[float, float, float, float, float, float, float]
# A weight matrix, a flat view of it for plain float stores (memoryview: no numpy call), and as many zeros.
_Weights = tuple[FloatArray, "memoryview[float]", "memoryview[float]"]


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
    """Time-ordered samples: times (and any per-sample scalars) in Python lists, values in numpy rows.

    Row ``r`` of ``data`` and index ``r`` of every list belong to one sample; the live samples are
    ``start`` up to the end of the lists. The per-window index search runs in plain Python over the
    lists, and the values are read by one matmul over a contiguous row slice. On the service's paced
    stream every distinct numpy call runs with cold caches and costs several microseconds, so small
    things (a few dozen comparisons, ten stores into a row) are done in plain Python instead. When the
    buffer is full the live part moves to the front (or the buffer doubles if it is more than half
    full), so appends are amortised O(1) and never copy per push.
    """

    def __init__(self, shape: tuple[int, ...], lists: int, capacity: int) -> None:
        self._shape = shape
        self.width = math.prod(shape)  # values per sample
        self.cap = capacity
        self._allocate()
        self.times: list[float] = []
        self.lists: tuple[list[float], ...] = tuple([] for _ in range(lists))
        self.start = 0

    def _allocate(self) -> None:
        self.data: FloatArray = np.empty((self.cap, *self._shape))
        self.rows: FloatArray = self.data.reshape(self.cap, self.width)  # the same memory, a row a sample
        # The same memory again, flat, for writing samples with plain float stores (no numpy call).
        self.flat = self.rows.reshape(-1).data.cast("B").cast("d")

    def __len__(self) -> int:
        return len(self.times) - self.start

    def clear(self) -> None:
        self.times.clear()
        for lst in self.lists:
            lst.clear()
        self.start = 0

    def make_room(self) -> None:
        """Called when the lists have reached ``cap``: make space for at least one more sample."""
        start, stop = self.start, len(self.times)
        n = stop - start
        if 2 * n > self.cap:  # more than half full: grow, or compaction would run again almost at once
            old = self.data
            self.cap *= 2
            self._allocate()
            self.data[:n] = old[start:stop]
        else:  # the live part sits in the upper half, so source and destination do not overlap
            self.data[:n] = self.data[start:stop]
        del self.times[:start]
        for lst in self.lists:
            del lst[:start]
        self.start = 0

    def replaces(self, t: float, min_spacing: float) -> bool:
        """Whether a sample at ``t`` overwrites the newest one: it is closer than ``min_spacing`` to the one
        before. Samples two apart are then always ``min_spacing`` apart, which bounds the buffer."""
        return len(self) >= 2 and t - self.times[-2] < min_spacing

    def trim(self, t_keep: float) -> None:
        """Drop the samples before the last one at or before ``t_keep``: no window will need them again."""
        times = self.times
        s = self.start
        last = len(times) - 1
        while s < last and times[s + 1] <= t_keep:
            s += 1
        self.start = s


def _lerp_matrix(times: list[float], start: int, t: float, offsets: list[float], eps: float) -> FloatArray:
    """``M`` (queries, samples): linear interpolation of the live samples at ``t - offsets`` is ``M @ v``.

    Row ``j`` has ``1 - u`` at the left neighbour of query ``j`` and ``u`` at the right one, exact where
    ``u`` is 0 or 1: a query within ``eps`` of a sample snaps onto it, so an on-grid stream is copied,
    not blended. The newest query interpolates the last interval. Callers guarantee at least two live
    samples and ``times[start] <= t - offsets[0] + eps``.
    """
    n = len(times) - start
    last = len(times) - 1
    m = np.zeros(len(offsets) * n)
    wv = m.data.cast("B").cast("d")  # plain float stores into the fresh matrix
    k = start + 1
    row = -start  # flat index of (query, sample 0) minus start
    for off in offsets:
        tq = t - off
        x = tq + eps
        while k < last and times[k] <= x:
            k += 1
        t1 = times[k]
        c = row + k
        row += n
        if t1 - tq < eps:
            wv[c] = 1.0
            continue
        t0 = times[k - 1]
        after = tq - t0
        if after < eps:
            wv[c - 1] = 1.0
            continue
        u = after / (t1 - t0)
        wv[c - 1] = 1.0 - u
        wv[c] = u
    return m.reshape(len(offsets), n)


def _weight_matrix(rows: int, cols: int) -> _Weights:
    """A (rows, cols) matrix, a flat writable view of it and a flat view of as many zeros."""
    m = np.zeros((rows, cols))
    return m, m.reshape(-1).data.cast("B").cast("d"), memoryview(bytes(8 * rows * cols)).cast("d")


def _arc(d2: float, s2: float) -> float:
    """Angle between unit vectors a, b from |a - b|^2 and |a + b|^2: the atan2 form stays accurate when
    they are nearly equal or opposite."""
    return max(2.0 * math.atan2(math.sqrt(d2), math.sqrt(s2)), _MIN_ARC)


class Resampler:
    """Turn pushed :class:`Sample` s into a :class:`Window` of ``frames`` frames, or a :class:`Hold`.

    ``frames`` frames ``seconds / frames`` apart (the defaults give 30 frames at 1/60 s, spanning
    29/60 s). ``max_gap_s`` is the longest stretch without a tracked hand that is interpolated over.
    Every window's arrays are freshly allocated (the three head arrays are views of one block), so a
    window stays valid after later pushes. A resampler is for one thread: it reuses scratch buffers.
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
        self.min_spacing: Final = self.dt / _DECIMATE
        self._offsets: FloatArray = np.arange(frames - 1, -1, -1, dtype=np.float64) * self.dt  # (T-1-k) dt
        self._offset_list: list[float] = self._offsets.tolist()
        # Room for a window at 240 Hz before the buffers first grow; they grow on their own if needed.
        capacity = 2 * (int(self.seconds * 240) + 8)
        # Head data, from every sample: rows of position, rotation and forward ray (_POS, _ROT, _FWD);
        # lists of the SLERP angle and its sine from the previous sample to this one, for the rotation
        # and for the forward ray.
        self._head = _Track((_HEAD_WIDTH,), 4, capacity)
        self._hand = _Track(_JOINTS_SHAPE, 0, capacity)  # joints: tracked samples only
        self._last: Window | Hold | None = None
        self._window: Window | None = None
        self._newest_t = -math.inf
        self._prev: _Orientation | None = None  # the last stored orientation
        self._before: _Orientation | None = None  # ... and the one before it
        # The head's weight matrix, (3 T, live samples), by number of live samples: reused, not reallocated.
        self._weights: dict[int, _Weights] = {}
        self._gap_end = -math.inf  # end time and length of the latest too-long hand gap
        self._gap_len = 0.0

    def reset(self) -> None:
        """Forget everything, e.g. when a session restarts or the headset clock jumps."""
        self._head.clear()
        self._hand.clear()
        self._last = self._window = None
        self._newest_t = -math.inf
        self._prev = self._before = None
        self._gap_end = -math.inf
        self._gap_len = 0.0

    @property
    def last(self) -> Window | Hold | None:
        """What the latest push returned (no recomputation, no copy)."""
        return self._last

    @property
    def buffered(self) -> int:
        """Samples held for the next window (at most ``8 T + 2`` or so, however dense the input)."""
        return len(self._head)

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
        head = self._head
        replace = head.replaces(t, self.min_spacing)  # too dense: this sample takes the newest one's place
        reference = self._before if replace else self._prev
        x, y, z, w, fx, fy, fz = orientation = self._orientation(sample.head_rotation, reference)
        joints = None
        if sample.hand_tracked:
            joints = np.asarray(sample.joints, dtype=np.float64)
            if joints.shape != _JOINTS_SHAPE:
                raise ValueError(f"joints must be {_JOINTS_SHAPE}, got {joints.shape}")

        # Validated: commit.
        self._newest_t = t
        eps = max(_EPS_S, 16.0 * math.ulp(t))
        t_keep = t - self.span + eps  # the window's first frame time, plus the snapping tolerance
        px, py, pz, pw, gx, gy, gz = reference if reference is not None else orientation
        if not replace:
            self._before = self._prev
        self._prev = orientation
        arc_q = _arc(
            (px - x) * (px - x) + (py - y) * (py - y) + (pz - z) * (pz - z) + (pw - w) * (pw - w),
            (px + x) * (px + x) + (py + y) * (py + y) + (pz + z) * (pz + z) + (pw + w) * (pw + w),
        )
        arc_f = _arc(
            (gx - fx) * (gx - fx) + (gy - fy) * (gy - fy) + (gz - fz) * (gz - fz),
            (gx + fx) * (gx + fx) + (gy + fy) * (gy + fy) + (gz + fz) * (gz + fz),
        )
        if replace:
            head.times.pop()
            for lst in head.lists:
                lst.pop()
        elif len(head.times) == head.cap:
            head.make_room()
        hx, hy, hz = head_position.tolist()
        row = head.flat
        r = _HEAD_WIDTH * len(head.times)
        row[r] = hx
        row[r + 1] = hy
        row[r + 2] = hz
        row[r + 3] = x
        row[r + 4] = y
        row[r + 5] = z
        row[r + 6] = w
        row[r + 7] = fx
        row[r + 8] = fy
        row[r + 9] = fz
        head.times.append(t)
        a_q, s_q, a_f, s_f = head.lists
        a_q.append(arc_q)
        s_q.append(math.sin(arc_q))
        a_f.append(arc_f)
        s_f.append(math.sin(arc_f))
        head.trim(t_keep)
        if joints is not None:
            hand = self._hand
            if len(hand):
                gap = t - hand.times[-1]
                if gap > self.max_gap_s + eps:
                    self._gap_end, self._gap_len = t, gap
            if hand.replaces(t, self.min_spacing):
                hand.times.pop()
            elif len(hand.times) == hand.cap:
                hand.make_room()
            hand.data[len(hand.times)] = joints
            hand.times.append(t)
            hand.trim(t_keep)

        result = self._evaluate(t, t_keep, eps, joints is not None)
        self._last = result
        self._window = result if isinstance(result, Window) else None
        return result

    def _orientation(self, rotation: FloatArray, reference: _Orientation | None) -> _Orientation:
        """Unit quaternion x, y, z, w, on the previous sample's side, and its forward ray
        ``rotate(q, FORWARD)``.

        q and -q are one rotation; keeping each on the previous one's side makes neighbours at most
        90 degrees apart in 4-D, so plain SLERP between them is slerp_quat's short way round, and the
        window's quaternions have no sign flips. ``reference`` is the previous stored orientation.
        Scalar maths: numpy costs more than it saves on 4 numbers.
        """
        r = np.asarray(rotation, dtype=np.float64)
        if r.shape != (4,):
            raise ValueError(f"head_rotation must be (4,) x, y, z, w, got {r.shape}")
        x, y, z, w = r.tolist()
        n = math.sqrt(x * x + y * y + z * z + w * w)
        if not (n > 0 and math.isfinite(n)):
            raise ValueError(f"head_rotation must be a nonzero finite quaternion, got {rotation!r}")
        x, y, z, w = x / n, y / n, z / n, w / n
        if reference is not None:
            px, py, pz, pw = reference[:4]
            if x * px + y * py + z * pz + w * pw < 0:
                x, y, z, w = -x, -y, -z, -w
        # FORWARD is +z, so rotate(q, FORWARD) is the third column of quat_to_matrix(q).
        return x, y, z, w, 2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)

    def _evaluate(self, t: float, t_keep: float, eps: float, tracked: bool) -> Window | Hold:
        hand = self._hand
        if not tracked:
            if len(hand):
                detail = f"hand not tracked for {t - hand.times[-1]:.2f} s"
            else:
                detail = "hand not tracked yet"
            return Hold(t, HoldReason.UNTRACKED, detail)
        head = self._head
        first = head.times[head.start]
        if first > t_keep:
            return Hold(t, HoldReason.WARMING_UP, f"{t - first:.2f} s of {self.span:.2f} s buffered")
        first = hand.times[hand.start]
        if first > t_keep:
            return Hold(t, HoldReason.WARMING_UP, f"hand tracked for {t - first:.2f} s of {self.span:.2f} s")
        if self._gap_end > t_keep:
            return Hold(
                t,
                HoldReason.GAP,
                f"{self._gap_len:.2f} s without a tracked hand (limit {self.max_gap_s:.2f} s)",
            )
        return self._resample(t, eps)

    def _resample(self, t: float, eps: float) -> Window:
        """Sample the buffers at ``t - offsets``: one weight matrix for the head, two matmuls in all.

        The head weights stack three blocks of rows: linear interpolation (position), then SLERP for
        the rotation and for the forward ray, with the angles computed at push time: the same weights as
        geometry.slerp_vec / slerp_quat (tests check that), without arccos and norms for every window.
        The index search is _lerp_matrix's; see there. The weights are plain float stores into a reused
        matrix (cleared by a memcpy), so building it costs no numpy call.
        """
        frames = self.frames
        head = self._head
        times = head.times
        start = head.start
        stop = len(times)
        n = stop - start
        last = stop - 1
        arc_q, sin_q, arc_f, sin_f = head.lists
        sin = math.sin
        cached = self._weights.get(n)
        if cached is None:
            if len(self._weights) >= _MAX_CACHED_WEIGHTS:  # the rate moved on: forget the old sizes
                self._weights.clear()
            cached = self._weights[n] = _weight_matrix(3 * frames, n)
        m, wv, zeros = cached
        wv[:] = zeros  # clear the previous window's weights: a memcpy, no numpy call
        q_rows = frames * n  # flat offset from a query's linear row to its rotation row
        f_rows = 2 * q_rows  # ... and to its forward row
        query_times: list[float] = []
        k = start + 1
        row = -start  # flat index of (query, sample 0) minus start
        for off in self._offset_list:
            tq = t - off
            query_times.append(tq)
            x = tq + eps
            while k < last and times[k] <= x:
                k += 1
            t1 = times[k]
            c = row + k
            row += n
            if t1 - tq < eps:  # on sample k (u = 1): every weight is exact
                wv[c] = wv[c + q_rows] = wv[c + f_rows] = 1.0
                continue
            t0 = times[k - 1]
            after = tq - t0
            if after < eps:  # on sample k - 1 (u = 0)
                c -= 1
                wv[c] = wv[c + q_rows] = wv[c + f_rows] = 1.0
                continue
            u = after / (t1 - t0)
            v = 1.0 - u
            wv[c - 1] = v
            wv[c] = u
            a = arc_q[k]
            s = sin_q[k]
            c += q_rows
            wv[c - 1] = sin(v * a) / s
            wv[c] = sin(u * a) / s
            a = arc_f[k]
            s = sin_f[k]
            c += q_rows
            wv[c - 1] = sin(v * a) / s
            wv[c] = sin(u * a) / s
        # ndarray.dot, not @: the same BLAS call, through far less of numpy (matters with cold caches).
        out = m.dot(head.data[start:stop])  # (3 T, _HEAD_WIDTH): the three blocks of rows
        hand = self._hand
        hs = hand.start
        if len(hand) == n and hand.times[hs] == times[start] and hand.times[hs:] == times[start:]:
            lerp = m[:frames]
        else:
            # Some buffered samples are untracked (or decimated differently): the hand has its own
            # neighbours.
            lerp = _lerp_matrix(hand.times, hs, t, self._offset_list, eps)
        joints = lerp.dot(hand.rows[hs : len(hand.times)]).reshape(frames, *_JOINTS_SHAPE)
        return Window(
            np.array(query_times),
            joints,
            out[:frames, _POS],
            out[frames : 2 * frames, _ROT],
            out[2 * frames :, _FWD],
        )
