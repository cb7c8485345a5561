"""Tracking artefacts: what the headset makes of the true hand and head motion.

A Quest-like headset reports frames at a nominal rate with jittered timestamps; a few frames never
arrive (a longer gap), optionally in bursts of several at once (Wi-Fi stalls), and a few repeat the
previous tracking sample under a new timestamp (the tracker did not update in time). Hand tracking adds
low-passed noise in pose space that grows with hand speed (so bones keep their lengths), a little
per-joint jitter, and short tracking losses during which the last tracked joints are held. The hand's
physiological tremor (8-12 Hz) is added here too, as it rides on the same pose. Inside-out head
tracking is far steadier than hand tracking.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Final

import numpy as np

from ahead.core.geometry import FloatArray, quat_from_rotvec, quat_multiply, quat_normalize
from ahead.synth.grip import rigid_shape
from ahead.synth.hand_model import aperture_range, hand_joints
from ahead.synth.motion import BoolArray
from ahead.synth.participants import Participant

JITTER_SD_S: Final = 0.0015
MIN_RATE_HZ: Final = 20.0  # below the protocol's nominal 30 Hz: a struggling tracker or a slow link
DROP_BURST_FRAMES: Final = (2, 8)
DROPPED_FRAME_P: Final = 0.008
REPEATED_FRAME_P: Final = 0.008
DROPOUT_S: Final = (0.05, 0.30)
HEAD_NOISE_M: Final = 0.0004  # inside-out head tracking is far steadier than hand tracking
HEAD_NOISE_RAD: Final = np.radians(0.08)


def lowpass_noise(rng: np.random.Generator, n: int, m: int, rate: float, cutoff_hz: float) -> FloatArray:
    """(n, m) zero-mean Gaussian noise with unit SD, low-passed (2nd-order Butterworth magnitude)."""
    n_fft = max(8, int(2 ** np.ceil(np.log2(n + 16))))
    white = rng.standard_normal((n_fft, m))
    freq = np.fft.rfftfreq(n_fft, 1.0 / rate)
    gain = 1.0 / np.sqrt(1.0 + (freq / cutoff_hz) ** 4)
    out = np.fft.irfft(np.fft.rfft(white, axis=0) * gain[:, None], n=n_fft, axis=0)[:n]
    scale = np.sqrt(np.sum(gain**2 * 2) / n_fft)  # the SD this filter leaves of unit white noise
    result: FloatArray = out / max(float(scale), 1e-9)
    return result


def frame_grid(
    rng: np.random.Generator, rate_hz: float, duration: float, drop_bursts_per_s: float = 0.0
) -> tuple[FloatArray, BoolArray]:
    """Frame times (relative, the first at 0) covering ``duration``, and which frames repeat the last.

    Nominal rate with timestamp jitter; a few frames are dropped (a longer gap), ``drop_bursts_per_s``
    bursts of 2-8 consecutive frames are dropped, and a few frames repeat the previous tracking sample
    under a new timestamp (the tracker did not update in time). The first and, with bursts, the last
    frame are always kept.
    """
    period = 1.0 / rate_hz
    n = int(np.ceil(duration * rate_hz)) + 2
    keep = rng.random(n) >= DROPPED_FRAME_P
    if drop_bursts_per_s:  # drawn only when asked for: the default stream stays as it was
        lo, hi = DROP_BURST_FRAMES
        for _ in range(rng.poisson(drop_bursts_per_s * duration)):
            a = int(rng.integers(1, n))
            keep[a : a + int(rng.integers(lo, hi, endpoint=True))] = False
        keep[-1] = True  # the grid still covers the whole trial
    keep[0] = True
    jitter = np.clip(rng.normal(0.0, JITTER_SD_S, n), -0.3 * period, 0.3 * period)
    jitter[0] = 0.0
    rel = (np.arange(n) * period + jitter)[keep]
    repeated: BoolArray = np.asarray(rng.random(rel.shape[0]) < REPEATED_FRAME_P)
    repeated[0] = False
    return rel, repeated


def hand_signals(
    p: Participant,
    rng: np.random.Generator,
    rate_hz: float,
    rel: FloatArray,
    palm: FloatArray,
    rot: FloatArray,
    aperture: FloatArray,
    curl: FloatArray,
    protect: Sequence[int],
    repeated: BoolArray,
    *,
    rigid_hand: bool = False,
) -> tuple[FloatArray, BoolArray]:
    """Tracked joints (n, 26, 3) and tracked flags from the true hand pose, with tremor, tracking
    noise (in pose space, so bones keep their lengths, plus a little per-joint jitter), repeated
    frames and dropouts (which hold the last tracked joints). ``protect``: frames kept tracked.
    ``rigid_hand``: the fingers keep one shape whatever ``aperture`` and ``curl`` say."""
    n = rel.shape[0]
    sd = p.tracking_noise_m
    speed = np.zeros(n)
    if n > 1:
        v = np.linalg.norm(np.diff(palm, axis=0), axis=-1) / np.maximum(np.diff(rel), 1e-3)
        speed[1:] = v
    tremor = _tremor(p, rng, rel)
    motion = (1.0 + speed / 1.0)[:, None]  # tracking error grows with hand speed
    pos_noise = sd * (lowpass_noise(rng, n, 3, rate_hz, 2.0) + 0.2 * rng.standard_normal((n, 3))) * motion
    rot_noise = quat_from_rotvec((sd / 0.08) * lowpass_noise(rng, n, 3, rate_hz, 3.0))
    lo, hi = aperture_range(p.hand_scale)
    ap = np.clip(aperture + 0.6 * sd * lowpass_noise(rng, n, 1, rate_hz, 4.0)[:, 0], lo, hi)
    cu = np.clip(curl + 0.03 * lowpass_noise(rng, n, 1, rate_hz, 4.0)[:, 0], 0.0, 1.0)
    if rigid_hand:  # the controller fixes the grip: no aperture or curl signal at all
        ap, cu = rigid_shape(p.hand_scale, n)
    joints = hand_joints(palm + tremor + pos_noise, quat_multiply(rot_noise, rot), ap, p.hand_scale, cu)
    joints += 0.25 * sd * rng.standard_normal(joints.shape)
    tracked = _dropouts(p, rng, rel, protect)
    fresh = tracked & ~repeated
    fresh[0] = True
    source = np.maximum.accumulate(np.where(fresh, np.arange(n), 0))
    return joints[source], tracked


def _tremor(p: Participant, rng: np.random.Generator, rel: FloatArray) -> FloatArray:
    """Physiological tremor (n, 3), 8-12 Hz, amplitude-modulated."""
    f = rng.uniform(8.0, 12.0)
    tremor = p.tremor_m * np.sin(2 * np.pi * f * rel[:, None] + rng.uniform(0, 2 * np.pi, 3))
    tremor *= (1.0 + 0.3 * np.sin(2 * np.pi * rng.uniform(0.2, 0.8) * rel))[:, None] * rng.uniform(0.5, 1, 3)
    out: FloatArray = tremor
    return out


def _dropouts(p: Participant, rng: np.random.Generator, rel: FloatArray, protect: Sequence[int]) -> BoolArray:
    """Tracked flags (n,): separate losses of 50-300 ms at ``p.dropout_rate`` per second, none across a
    ``protect`` frame; the first frame is tracked."""
    n = rel.shape[0]
    tracked = np.ones(n, dtype=bool)
    duration = float(rel[-1]) if n else 0.0
    for _ in range(rng.poisson(p.dropout_rate * duration)):
        t_a = rng.uniform(0.1, max(duration, 0.11))
        t_b = t_a + rng.uniform(*DROPOUT_S)
        i_a, i_b = np.searchsorted(rel, [t_a, t_b])
        if any(i_a - 1 <= i <= i_b for i in protect):
            continue  # the interaction needs the hand: no dropout across an event frame
        if not tracked[max(i_a - 2, 0) : i_b + 2].all():
            continue  # separate dropouts stay separate (each 50-300 ms)
        tracked[i_a:i_b] = False
    tracked[0] = True
    return tracked


def noisy_head_rotation(rng: np.random.Generator, q: FloatArray) -> FloatArray:
    """Head rotations (n, 4) with the headset's small orientation noise."""
    n = q.shape[0]
    return quat_normalize(quat_multiply(quat_from_rotvec(rng.normal(0.0, HEAD_NOISE_RAD, (n, 3))), q))


def head_position_noise(rng: np.random.Generator, n: int) -> FloatArray:
    """The headset's head position noise (n, 3)."""
    out: FloatArray = rng.normal(0.0, HEAD_NOISE_M, (n, 3))
    return out
