"""Synthetic operators: human-like hand and head motion for the AHEAD pick-and-place trials.

A ``SyntheticOperator`` performs one trial at a time, from the start signal to the release, the span
the paper records (III-B.2), and returns it as arrays (``TrialMotion``) that can also be streamed as
protocol messages. The model follows the motor-control literature; ``docs/operator.md`` describes it
with references. In short:

* the palm moves by superimposed minimum-jerk sub-movements (Flash & Hogan 1985; Flash & Henis 1991)
  along bowed paths, with Fitts-like movement times, a slightly early speed peak, corrective
  sub-movements near the end (Meyer et al. 1988; Elliott et al. 2001/2010), and occasional
  hesitations that first head for a neighbouring object and are then redirected;
* the grip aperture opens to the grasped width plus a margin, peaking at 60-70% of the reach, and
  closes on the object (Jeannerod 1984; Marteniuk et al. 1990); the wrist turns toward the grasp
  orientation on the way, which depends on the arm's approach direction and, partly, the object's yaw;
* the head turns toward each target before the hand moves, only partway (the eyes do the rest), and
  moves on to the slot around the grasp (Land & Hayhoe 2001; Pelz et al. 2001; Johansson et al. 2001;
  Freedman & Sparks 1997);
* the transport lifts the object and is more variable than the reach (larger and less regular bows,
  overshoots and corrections near the slot), as the paper observes (IV-A, Discussion);
* the trunk leans toward far targets, the head sways, the hand trembles, and the headset adds joint
  noise, timestamp jitter, dropped and repeated frames and short tracking dropouts.

Everything is drawn from one ``numpy.random.Generator``: a seed and the sequence of calls fix the
output. The heavy parts are vectorised over the frames of a trial.

Times are headset seconds; positions are in the Unity world frame (x right, y up, z forward, metres,
the table top at y = 0, the operator at the near edge facing +z).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Final, Literal

import numpy as np
import numpy.typing as npt

from ahead.core.geometry import FloatArray, quat_multiply, quat_normalize, rotate, slerp_quat
from ahead.core.hand import OPENXR_JOINTS, PALM
from ahead.core.scene import Cuboid, Scene, Sphere
from ahead.protocol.messages import Event, Frame, Pose, Select
from ahead.synth.hand_model import aperture_range, hand_joints, local_hand, pinch_point_local
from ahead.synth.participants import Participant

BoolArray = npt.NDArray[np.bool_]
Interface = Literal["natural", "ui", "dwell"]

THUMB_TIP: Final = OPENXR_JOINTS.index("thumb_tip")
INDEX_TIP: Final = OPENXR_JOINTS.index("index_tip")

TABLE_CLEARANCE_M: Final = 0.004  # no hand joint goes lower than this above the table top
ONSET_RADIUS_M: Final = 0.10  # onset: the palm leaves this sphere around its start position (IV-B)
HESITATION_RADIUS_M: Final = 0.30  # distractors this close to the target can draw a hesitation
CUE_HEIGHT_M: Final = 0.10  # the target cue sphere floats this far above the object's top (III-B.2)
DWELL_THRESHOLD_S: Final = 1.0  # the Dwell baseline selects after this long near an object (IV-B)
DWELL_RADIUS_M: Final = 0.10  # "near": palm to object centroid, what the dwell interface keeps to
UI_DELAY_S: Final = (0.5, 1.5)  # reading and operating a UI panel: menu -> select -> execute

# Headset timing: jitter of the frame timestamps, dropped and repeated tracking frames.
JITTER_SD_S: Final = 0.0015
MIN_RATE_HZ: Final = 20.0  # below the protocol's nominal 30 Hz: a struggling tracker or a slow link
DROP_BURST_FRAMES: Final = (2, 8)
RIGID_APERTURE: Final = 0.045  # thumb-index tip distance of a hand closed around a controller, metres
RIGID_CURL: Final = 0.7
DROPPED_FRAME_P: Final = 0.008
REPEATED_FRAME_P: Final = 0.008
DROPOUT_S: Final = (0.05, 0.30)
HEAD_NOISE_M: Final = 0.0004  # inside-out head tracking is far steadier than hand tracking
HEAD_NOISE_RAD: Final = np.radians(0.08)
_ROLL_RANGE: Final = (np.radians(-30.0), np.radians(55.0))  # forearm roll at a grasp, + = pronation

# Fitts-like movement times, MT = speed * (a + b * log2(D / W + 1)) (Shannon form, MacKenzie 1992).
REACH_A_S: Final = 0.33
REACH_B_S: Final = 0.19
TRANSPORT_A_S: Final = 0.50
TRANSPORT_B_S: Final = 0.30

_UP: Final = np.array([0.0, 1.0, 0.0])
_X: Final = np.array([1.0, 0.0, 0.0])
_Z: Final = np.array([0.0, 0.0, 1.0])
_NECK_TO_EYES: Final = np.array([0.0, 0.09, 0.08])  # head frame: eyes above and in front of the pivot
_PIVOT_TO_SHOULDER: Final = np.array([0.17, -0.13, 0.02])  # the right shoulder, world, from the neck pivot


# --------------------------------------------------------------------------------------- results


@dataclass
class TrialMotion:
    """One trial from its start signal to the release, as the headset would report it.

    Beyond the recorded signals it carries ground truth that no headset reports (``t_move``,
    ``hesitated_toward`` and the rest), for analysis and tests.
    """

    participant: str
    object_id: str
    slot_id: str
    times: FloatArray  # (n,) headset timestamps, s; ~60 Hz with jitter; strictly increasing
    joints: FloatArray  # (n, 26, 3) OpenXR joints, world, metres
    tracked: BoolArray  # (n,) hand tracked; False in dropouts (joints hold their last tracked value)
    head_position: FloatArray  # (n, 3)
    head_rotation: FloatArray  # (n, 4) unit (x, y, z, w); head forward = rotate(q, +z)
    events: list[Event]  # grasp, slot_entry, release (natural, dwell); none for the UI
    selects: list[Select]  # UI: select object, execute, select slot, execute; empty otherwise
    t_start: float  # the start signal (the first frame)
    t_onset: float  # the palm leaves the 0.1 m sphere around its start position
    t_grasp: float  # grasp event (UI: the object's execute)
    t_release: float  # release event (UI: the slot's execute); the last frame
    interface: Interface = "natural"
    t_move: float = 0.0  # ground truth: kinematic start of the reach
    t_head_turn: float = (
        0.0  # ground truth: the reach's head turn starts (toward a distractor first if hesitating)
    )
    t_slot_entry: float | None = None  # slot_entry event (natural, dwell)
    hesitated_toward: str | None = None  # the distractor a hesitation first headed for
    corrections: int = 0  # corrective sub-movements (reach and transport)
    grip_width: float = 0.0  # the object's extent along the grip axis, metres
    object_position: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))  # (n, 3) its centre

    def messages(self) -> list[Frame | Event | Select]:
        """Frames, events and selects in time order (an event follows the frame it happened in)."""
        frames = _frames(self.times, self.joints, self.tracked, self.head_position, self.head_rotation)
        keyed: list[tuple[float, int, Frame | Event | Select]] = [(f.t, 0, f) for f in frames]
        keyed += [(e.t, 1, e) for e in self.events]
        keyed += [(s.t, 1, s) for s in self.selects]
        keyed.sort(key=lambda item: (item[0], item[1]))
        return [m for _, _, m in keyed]


@dataclass
class IdleMotion:
    """Frames between trials: the hand goes back to a rest pose and idles there (``SyntheticOperator.rest``).

    ``end_palm`` is the palm at the last frame; pass it as the next trial's ``start_palm`` for a
    continuous stream.
    """

    participant: str
    times: FloatArray
    joints: FloatArray
    tracked: BoolArray
    head_position: FloatArray
    head_rotation: FloatArray
    end_palm: FloatArray

    def messages(self) -> list[Frame]:
        return _frames(self.times, self.joints, self.tracked, self.head_position, self.head_rotation)


def _frames(
    times: FloatArray, joints: FloatArray, tracked: BoolArray, head_p: FloatArray, head_q: FloatArray
) -> list[Frame]:
    out = []
    for t, j, tr, hp, hq in zip(
        times.tolist(), joints.tolist(), tracked.tolist(), head_p.tolist(), head_q.tolist(), strict=True
    ):
        out.append(
            Frame(
                t=t,
                joints=[(a, b, c) for a, b, c in j],
                tracked=tr,
                head=Pose(position=(hp[0], hp[1], hp[2]), rotation=(hq[0], hq[1], hq[2], hq[3])),
            )
        )
    return out


# --------------------------------------------------------------------------------- small helpers


def _mj(u: FloatArray) -> FloatArray:
    """Minimum-jerk position profile 10u^3 - 15u^4 + 6u^5 on [0, 1] (Flash & Hogan 1985)."""
    u = np.clip(u, 0.0, 1.0)
    out: FloatArray = u**3 * (10 - 15 * u + 6 * u * u)
    return out


def _peak_of_warp(k: float) -> float:
    u = np.linspace(1e-4, 1.0, 4001)
    s = _mj(u**k)
    return float(u[np.argmax(np.diff(s))])


# Time-warp exponent k (s = mj(u^k)) against the fraction of the movement at which speed peaks.
_WARP_K: Final = np.linspace(0.6, 1.3, 71)
_WARP_PEAK: Final = np.array([_peak_of_warp(k) for k in _WARP_K])


def _warp_for_peak(peak: float) -> float:
    return float(np.interp(peak, _WARP_PEAK, _WARP_K))


def _unit(v: FloatArray) -> FloatArray:
    out: FloatArray = v / max(float(np.linalg.norm(v)), 1e-9)
    return out


def _axis_quat(axis: FloatArray, angle: npt.ArrayLike) -> FloatArray:
    """Quaternions (..., 4) for rotations by ``angle`` (...) about a fixed unit ``axis``."""
    a = np.asarray(angle, dtype=np.float64)[..., None]
    out: FloatArray = np.concatenate([np.sin(0.5 * a) * axis, np.cos(0.5 * a)], axis=-1)
    return out


def _hand_rotation(yaw: npt.ArrayLike, pitch: npt.ArrayLike, supination: npt.ArrayLike) -> FloatArray:
    """Hand frame orientation: yaw the fingers' heading, pitch them down, supinate (thumb up).

    Heading ``yaw`` turns the fingers from +z toward +x; ``pitch`` > 0 points them below horizontal;
    ``supination`` > 0 rolls the thumb (local -x) upward about the finger axis.
    """
    q = quat_multiply(_axis_quat(_UP, yaw), _axis_quat(_X, pitch))
    out: FloatArray = quat_multiply(q, _axis_quat(_Z, -np.asarray(supination, dtype=np.float64)))
    return out


def _head_rotation(yaw: FloatArray, pitch: FloatArray, roll: FloatArray) -> FloatArray:
    """Head orientation from heading (toward +x), pitch (> 0 looks down) and roll."""
    q = quat_multiply(_axis_quat(_UP, yaw), _axis_quat(_X, pitch))
    out: FloatArray = quat_multiply(q, _axis_quat(_Z, roll))
    return out


def _rotvec_quat(v: FloatArray) -> FloatArray:
    """Quaternions (n, 4) of rotation vectors (n, 3) (axis * angle)."""
    angle = np.linalg.norm(v, axis=-1, keepdims=True)
    half = 0.5 * angle
    sinc = np.where(angle > 1e-12, np.sin(half) / np.maximum(angle, 1e-12), 0.5)
    out: FloatArray = np.concatenate([v * sinc, np.cos(half)], axis=-1)
    return out


def _quat_conj(q: FloatArray) -> FloatArray:
    out: FloatArray = q * np.array([-1.0, -1.0, -1.0, 1.0])
    return out


def _grip_axis(aperture: float, scale: float, curl: float) -> FloatArray:
    """Thumb tip to index tip in the hand frame."""
    local = local_hand(aperture, scale, curl)
    out: FloatArray = local[INDEX_TIP] - local[THUMB_TIP]
    return out


def _softplus(x: FloatArray, width: float) -> FloatArray:
    out: FloatArray = width * np.logaddexp(0.0, x / width)
    return out


def _heading(v: FloatArray) -> float:
    """Heading of a vector's horizontal part: angle from +z toward +x."""
    return float(np.arctan2(v[0], v[2]))


def _wrap(a: float) -> float:
    return float((a + np.pi) % (2 * np.pi) - np.pi)


def _gaze_angles(eye: FloatArray, point: FloatArray) -> FloatArray:
    """(heading, pitch down) of the line of sight from ``eye`` to ``point``."""
    d = point - eye
    return np.array([np.arctan2(d[0], d[2]), np.arctan2(-d[1], np.hypot(d[0], d[2]))])


def _lowpass_noise(rng: np.random.Generator, n: int, m: int, rate: float, cutoff_hz: float) -> FloatArray:
    """(n, m) zero-mean Gaussian noise with unit SD, low-passed (2nd-order Butterworth magnitude)."""
    n_fft = max(8, int(2 ** np.ceil(np.log2(n + 16))))
    white = rng.standard_normal((n_fft, m))
    freq = np.fft.rfftfreq(n_fft, 1.0 / rate)
    gain = 1.0 / np.sqrt(1.0 + (freq / cutoff_hz) ** 4)
    out = np.fft.irfft(np.fft.rfft(white, axis=0) * gain[:, None], n=n_fft, axis=0)[:n]
    scale = np.sqrt(np.sum(gain**2 * 2) / n_fft)  # the SD this filter leaves of unit white noise
    result: FloatArray = out / max(float(scale), 1e-9)
    return result


def _sinusoids(
    rng: np.random.Generator, t: FloatArray, m: int, amplitude: float, f_lo: float, f_hi: float, k: int = 3
) -> FloatArray:
    """(n, m) sum of ``k`` random sinusoids per channel with RMS ~``amplitude``: slow sway and drift."""
    freq = rng.uniform(f_lo, f_hi, (k, m))
    phase = rng.uniform(0, 2 * np.pi, (k, m))
    amp = amplitude * np.sqrt(2.0 / k) * rng.uniform(0.6, 1.4, (k, m))
    out: FloatArray = np.sum(amp * np.sin(2 * np.pi * freq * t[:, None, None] + phase), axis=1)
    return out


def _box_yaw(obj: Cuboid) -> float:
    return _heading(rotate(obj.rotation, _Z))


def _support_width(obj: Cuboid, heading: float) -> float:
    """Extent of the box along a horizontal direction (what a grip along it must span)."""
    u = np.array([np.sin(heading), 0.0, np.cos(heading)])
    ax, az = rotate(obj.rotation, _X), rotate(obj.rotation, _Z)
    return float(abs(u @ ax) * obj.size[0] + abs(u @ az) * obj.size[2])


def _lognormal(rng: np.random.Generator, sd: float) -> float:
    """A mean-one log-normal factor."""
    return float(np.exp(rng.normal(-0.5 * sd * sd, sd)))


@dataclass(frozen=True)
class _Move:
    """A minimum-jerk sub-movement of the palm; the palm is the start plus the sum of these."""

    t0: float
    duration: float
    delta: FloatArray  # displacement (3,)
    bow: FloatArray | None = None  # offset of the path's middle from the chord (3,)
    lift: float = 0.0  # extra height, peaking early (the object comes up before it goes across)
    warp: float = 1.0  # time-warp exponent: < 1 moves the speed peak before the middle

    @property
    def t1(self) -> float:
        return self.t0 + self.duration


def _eval_moves(t: FloatArray, origin: FloatArray, moves: Sequence[_Move]) -> FloatArray:
    out = np.broadcast_to(origin, (t.shape[0], 3)).copy()
    for m in moves:
        u = np.clip((t - m.t0) / m.duration, 0.0, 1.0)
        s = _mj(u**m.warp)
        out += s[:, None] * m.delta
        if m.bow is not None:
            out += (4 * s * (1 - s))[:, None] * m.bow
        if m.lift:
            sl = s**0.6
            out[:, 1] += m.lift * 4 * sl * (1 - sl)
    return out


def _eval_steps(
    t: FloatArray, start: FloatArray, steps: Sequence[tuple[float, float, FloatArray]]
) -> FloatArray:
    """Scalar or vector signal: ``start`` plus minimum-jerk steps (t0, duration, change)."""
    base = np.atleast_1d(start).astype(np.float64)
    out = np.broadcast_to(base, (t.shape[0], base.shape[0])).copy()
    for t0, dur, change in steps:
        out += _mj((t - t0) / max(dur, 1e-3))[:, None] * np.atleast_1d(change)
    return out


def _eval_rotation(
    t: FloatArray, q0: FloatArray, steps: Sequence[tuple[float, float, FloatArray]]
) -> FloatArray:
    """Orientation (n, 4): from ``q0`` through minimum-jerk SLERPs (t0, duration, target)."""
    q = np.broadcast_to(q0, (t.shape[0], 4)).copy()
    for t0, dur, target in steps:
        q = slerp_quat(q, target, _mj((t - t0) / max(dur, 1e-3)))
    return q


@dataclass(frozen=True)
class _Grasp:
    palm: FloatArray
    rotation: FloatArray
    aperture: float  # thumb-index distance when the fingers touch
    width: float  # the box's extent along the grip direction
    curl: float


@dataclass
class _Plan:
    """The continuous-time plan of one trial (times relative to the start signal)."""

    moves: list[_Move]
    rot_steps: list[tuple[float, float, FloatArray]]
    aperture_steps: list[tuple[float, float, FloatArray]]
    curl_steps: list[tuple[float, float, FloatArray]]
    gaze: list[tuple[float, FloatArray]]  # (time the head starts turning, fixation point)
    t_move: float
    t_head_turn: float
    t_contact: float  # natural/dwell: the hand closes on the object (UI: the object's execute)
    t_arrive_slot: float
    t_end: float  # earliest release
    hesitated_toward: str | None
    corrections: int
    grasp: _Grasp
    rest_aperture: float
    rest_curl: float
    selects: list[tuple[float, str, str, str]] = field(default_factory=list)  # (t, target, id, action)


# ------------------------------------------------------------------------------------- operator


class SyntheticOperator:
    """A synthetic person performing pick-and-place trials in a scene (see the module docstring)."""

    def __init__(
        self,
        participant: Participant,
        *,
        rate_hz: float = 60.0,
        seed: int | None = None,
        rigid_hand: bool = False,
        drop_bursts_per_s: float = 0.0,
    ) -> None:
        """``rigid_hand``: the fingers keep one shape (a hand holding a controller streams a rigid hand);
        ``drop_bursts_per_s``: bursts of 2-8 consecutive frames that never arrive (Wi-Fi stalls)."""
        if not MIN_RATE_HZ <= rate_hz <= 120.0:
            raise ValueError(f"rate_hz must be within {MIN_RATE_HZ:g}-120 Hz, got {rate_hz}")
        if not drop_bursts_per_s >= 0.0:
            raise ValueError(f"drop_bursts_per_s must be >= 0, got {drop_bursts_per_s}")
        self.participant = participant
        self.rate_hz = float(rate_hz)
        self.rigid_hand = rigid_hand
        self.drop_bursts_per_s = float(drop_bursts_per_s)
        self.rng = np.random.default_rng(seed)
        self._last_palm: FloatArray | None = None
        self._last_rotation: FloatArray | None = None
        self._last_gaze: FloatArray | None = None

    # ---------------------------------------------------------------------------- body layout

    def _body(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(eyes at the neutral posture, neck pivot, right shoulder) for one trial."""
        p, rng = self.participant, self.rng
        eye = np.array(
            [rng.normal(0.0, 0.02), p.eye_height_m + rng.normal(0.0, 0.01), p.seat_z_m + rng.normal(0, 0.015)]
        )
        neutral = _head_rotation(np.zeros(1), np.full(1, self._neutral_pitch), np.zeros(1))[0]
        pivot = eye - rotate(neutral, _NECK_TO_EYES)
        return eye, pivot, pivot + _PIVOT_TO_SHOULDER

    @property
    def _neutral_pitch(self) -> float:
        return float(np.radians(32.0))  # a head looking at a table rests pitched down

    def _rest_pose(self, eye: FloatArray) -> tuple[FloatArray, FloatArray]:
        p, rng = self.participant, self.rng
        palm = np.array(
            [
                0.15 + rng.normal(0.0, 0.04),
                np.clip(p.rest_height_m + rng.normal(0.0, 0.025), 0.12, 0.32),
                eye[2] + 0.21 + rng.normal(0.0, 0.03),
            ]
        )
        rot = _hand_rotation(
            np.radians(rng.normal(-25.0, 8.0)),
            np.radians(rng.normal(15.0, 6.0)),
            np.radians(rng.normal(15, 8)),
        )
        return palm, rot

    def _grasp_pose(self, obj: Cuboid, shoulder: FloatArray) -> _Grasp:
        """Hand pose with the thumb and index tips on two opposite faces of ``obj``, near its top.

        The fingers point down by a pitch (less for tall objects, taken more from the side); the
        forearm rolls so that the thumb-index (opposition) axis is close to horizontal, its thumb end a
        little higher; the hand's yaw lines that axis up with a pair of faces, blended with the
        heading the arm comes in on (the object's yaw matters, within +-45 degrees).
        """
        p, rng = self.participant, self.rng
        scale = p.hand_scale
        curl = float(np.clip(p.grip_curl + rng.normal(0.0, 0.08), 0.0, 0.9))
        height = float(obj.size[1])
        pitch = float(
            np.radians(np.clip(p.grasp_pitch_deg + rng.normal(0, 5) - 100 * (height - 0.09), 15, 70))
        )
        tilt = float(np.radians(p.grip_tilt_deg + rng.normal(0.0, 4.0)))
        approach = _heading(obj.position - shoulder)  # the forearm's natural heading toward the object
        weight = float(np.clip(p.object_yaw_weight + rng.normal(0.0, 0.08), 0.3, 1.0))
        yaw_noise = float(np.radians(rng.normal(0.0, 3.0)))
        box_yaw = _box_yaw(obj)
        aperture = float(min(obj.size[0], obj.size[2]))
        yaw, width, roll = approach, aperture, 0.0
        for _ in range(3):  # the grip axis depends a little on the aperture: iterate to consistency
            g = _unit(_grip_axis(aperture, scale, curl))
            k_roll = (g[2] * np.sin(pitch) - np.sin(tilt)) / np.cos(pitch)
            phase = np.arctan2(g[1], g[0])
            roll = float(
                np.clip(np.arcsin(np.clip(k_roll / np.hypot(g[0], g[1]), -1, 1)) - phase, *_ROLL_RANGE)
            )
            grip = rotate(_hand_rotation(0.0, pitch, -roll), g)
            gamma = _heading(grip)
            elevation = float(np.arctan2(abs(grip[1]), np.hypot(grip[0], grip[2])))
            k = np.round((approach + gamma - box_yaw) / (np.pi / 2))
            aligned = box_yaw + k * np.pi / 2 - gamma  # the yaw that lines the grip up with a face pair
            yaw = aligned + (1 - weight) * _wrap(approach - aligned) + yaw_noise
            width = _support_width(obj, yaw + gamma)
            aperture = width / float(np.cos(elevation))
        rotation = _hand_rotation(yaw, pitch, -roll)
        lo, hi = aperture_range(scale)
        aperture = float(np.clip(aperture * rng.uniform(0.96, 1.0), lo, hi))
        # The hand closes around a point near the top of the object. As in a VR hand grab, the object
        # sits in the web between thumb and index rather than at the fingertips: the fingertips
        # straddle its faces further down, the palm is ~6-13 cm from the object's centre.
        below_top = rng.uniform(0.012, 0.03)
        contact = obj.position + np.array([0.0, max(0.0, 0.5 * height - below_top), 0.0])
        # The fingertips' midpoint stays centred between the faces along the grip axis: the seat only
        # moves it down the faces (and a little along them), perpendicular to the grip.
        seat = rng.uniform(0.55, 0.72)  # where along palm -> fingertip midpoint the object sits
        pinch = rotate(rotation, pinch_point_local(aperture, scale, curl))
        axis = _unit(rotate(rotation, _grip_axis(aperture, scale, curl)))
        beyond = (1 - seat) * pinch
        beyond -= (beyond @ axis) * axis
        beyond[[0, 2]] *= 0.3  # mostly down the faces, little along them
        palm = contact - (pinch - beyond)
        # Fingertips reach down along the faces; for a low object the hand grasps higher instead of
        # going through the table.
        lowest = float(np.min(hand_joints(palm, rotation, aperture, scale, curl)[:, 1]))
        palm = palm + _UP * max(0.0, TABLE_CLEARANCE_M + 0.004 - lowest)
        return _Grasp(palm=palm, rotation=rotation, aperture=aperture, width=width, curl=curl)

    # --------------------------------------------------------------------------- sub-movements

    def _movement_time(self, distance: float, width: float, a: float, b: float, scale: float) -> float:
        p = self.participant
        mt = p.speed * scale * (a + b * np.log2(distance / max(width, 1e-3) + 1.0))
        return float(mt * _lognormal(self.rng, p.mt_variability))

    def _bow(self, delta: FloatArray, size: float, concentration: float) -> FloatArray:
        """A bow of ``size`` metres perpendicular to ``delta``, its direction around the path random
        with a preference for upward (von Mises, ``concentration``)."""
        d = _unit(delta)
        up = _UP - (_UP @ d) * d
        e1 = _unit(up) if np.linalg.norm(up) > 1e-6 else _unit(np.cross(d, _X))
        e2 = np.cross(d, e1)
        theta = self.rng.vonmises(0.0, concentration)
        out: FloatArray = size * (np.cos(theta) * e1 + np.sin(theta) * e2)
        return out

    def _reach_moves(
        self, t_move: float, start: FloatArray, goal: FloatArray, width: float, detour: FloatArray | None
    ) -> tuple[list[_Move], float, float, int]:
        """Sub-movements from ``start`` to ``goal``: (moves, end time, hesitation switch time, corrections).

        ``detour``: a hesitation first aims at this point (a distractor's grasp) and is redirected.
        """
        p, rng = self.participant, self.rng
        warp = _warp_for_peak(float(np.clip(p.peak_velocity_time + rng.normal(0, 0.03), 0.36, 0.52)))
        curv = p.curvature * _lognormal(rng, 0.4)
        moves: list[_Move] = []
        t_switch = -1.0
        corrections = 0
        aim = goal.copy()
        first_goal = goal if detour is None else detour
        delta0 = first_goal - start
        dist0 = float(np.linalg.norm(delta0))
        mt = self._movement_time(dist0, width, REACH_A_S, REACH_B_S, 1.0)
        correct = rng.random() < p.correction_rate
        if detour is None:
            if correct:
                # Meyer et al. (1988): the primary sub-movement lands short/off by an error that grows
                # with its speed, and a secondary sub-movement corrects it.
                error = (
                    -_unit(delta0) * dist0 * rng.uniform(0.04, 0.10)
                    + self._bow(delta0, abs(rng.normal(0, 0.012)), 0.0)
                    + _UP * rng.uniform(0.0, 0.02)
                )
            else:
                error = rng.normal(0.0, 0.002, 3)
            aim = goal + error
            t1 = mt * rng.uniform(0.86, 0.94) if correct else mt
            moves.append(_Move(t_move, t1, aim - start, self._bow(delta0, curv * dist0, 2.0), warp=warp))
            end = t_move + t1
            if correct:
                t_c = t_move + t1 * rng.uniform(0.8, 0.95)
                dur_c = rng.uniform(0.2, 0.34) * np.sqrt(p.speed)
                moves.append(_Move(t_c, dur_c, goal - aim, warp=1.0))
                end = max(end, t_c + dur_c)
                corrections += 1
            return moves, end, t_switch, corrections
        # Hesitation: head for the distractor, then a second plan is superimposed mid-flight
        # (the double-step paradigm; Flash & Henis 1991) that carries the hand on to the target.
        t1 = mt * rng.uniform(0.9, 1.0)
        moves.append(_Move(t_move, t1, detour - start, self._bow(delta0, curv * dist0, 2.0), warp=warp))
        t_switch = t_move + t1 * rng.uniform(0.32, 0.58)
        mt2 = self._movement_time(float(np.linalg.norm(goal - detour)), width, REACH_A_S, REACH_B_S, 1.0)
        dur2 = max(mt2 * rng.uniform(0.8, 1.0), 0.3)
        moves.append(_Move(t_switch, dur2, goal - detour, warp=warp))
        end = max(t_move + t1, t_switch + dur2)
        if correct:
            error = self._bow(goal - detour, rng.uniform(0.01, 0.03), 0.5)
            moves[-1] = _Move(t_switch, dur2, goal - detour + error, warp=warp)
            dur_c = rng.uniform(0.2, 0.34) * np.sqrt(p.speed)
            t_c = end - rng.uniform(0.03, 0.08)
            moves.append(_Move(t_c, dur_c, -error))
            end = max(end, t_c + dur_c)
            corrections += 1
        return moves, end, t_switch, corrections

    def _transport_moves(
        self, t_lift: float, start: FloatArray, goal: FloatArray, radius: float, lift: bool
    ) -> tuple[list[_Move], float, int]:
        """Sub-movements carrying the hand from the grasp to the slot: (moves, end time, corrections)."""
        p, rng = self.participant, self.rng
        delta = goal - start
        dist = float(np.linalg.norm(delta))
        mt = self._movement_time(dist, 2 * radius, TRANSPORT_A_S, TRANSPORT_B_S, p.transport_speed)
        warp = _warp_for_peak(float(np.clip(p.peak_velocity_time + rng.normal(0, 0.04), 0.34, 0.55)))
        bow = self._bow(delta, p.transport_curvature * _lognormal(rng, 0.5) * dist, 0.0)  # any direction
        height = p.lift_m * rng.uniform(0.6, 1.4) if lift else 0.0
        moves: list[_Move] = []
        corrections = 0
        if rng.random() < p.overshoot_rate:
            # Overshoot the slot, then come back (more common in the less constrained transport).
            miss = _unit(delta) * rng.uniform(0.03, 0.09) + self._bow(delta, abs(rng.normal(0, 0.02)), 0.0)
            moves.append(_Move(t_lift, mt, delta + miss, bow, height, warp))
            t_c = t_lift + mt * rng.uniform(0.85, 0.97)
            dur_c = rng.uniform(0.25, 0.42) * np.sqrt(p.speed)
            moves.append(_Move(t_c, dur_c, -miss))
            return moves, max(t_lift + mt, t_c + dur_c), 1
        if rng.random() < p.correction_rate:
            short = -_unit(delta) * dist * rng.uniform(0.05, 0.12) + self._bow(
                delta, rng.uniform(0, 0.03), 0.0
            )
            t1 = mt * rng.uniform(0.85, 0.95)
            moves.append(_Move(t_lift, t1, delta + short, bow, height, warp))
            t_c = t_lift + t1 * rng.uniform(0.8, 0.95)
            dur_c = rng.uniform(0.22, 0.38) * np.sqrt(p.speed)
            moves.append(_Move(t_c, dur_c, -short))
            corrections += 1
            return moves, max(t_lift + t1, t_c + dur_c), corrections
        moves.append(_Move(t_lift, mt, delta + rng.normal(0, 0.003, 3), bow, height, warp))
        return moves, t_lift + mt, corrections

    # ------------------------------------------------------------------------------------ gaze

    def _initial_gaze(self, scene: Scene, target: FloatArray, eye: FloatArray) -> FloatArray:
        """Where the operator looks at the start signal: not necessarily anywhere useful."""
        rng = self.rng
        r = rng.random()
        if self._last_gaze is not None and r < 0.3:
            return self._last_gaze + rng.normal(0.0, 0.03, 3)
        if r < 0.5 and scene.slots:
            return scene.slots[rng.integers(len(scene.slots))].centre + rng.normal(0.0, 0.03, 3)
        if r < 0.65:  # already on the cued target (it was highlighted before the start pinch)
            return target + rng.normal(0.0, 0.04, 3)
        if r < 0.75:  # the left hand that just pinched to start
            return np.array([-0.25, 0.12, eye[2] + 0.25]) + rng.normal(0.0, 0.04, 3)
        return np.array([0.0, 0.0, -0.02]) + rng.normal(0.0, [0.15, 0.02, 0.1])

    def _scan(self, scene: Scene, exclude: str) -> FloatArray | None:
        others = [o for o in scene.objects if o.id != exclude]
        if not others:
            return None
        out: FloatArray = others[self.rng.integers(len(others))].position.copy()
        return out

    # ----------------------------------------------------------------------------------- trial

    def trial(
        self,
        scene: Scene,
        object_id: str,
        slot_id: str,
        *,
        t0: float,
        start_palm: FloatArray | None = None,
        interface: Interface = "natural",
    ) -> TrialMotion:
        """Perform one trial: ``object_id`` into ``slot_id``, the start signal at headset time ``t0``.

        ``start_palm`` (3,): where the palm rests at the start (default: a fresh rest pose near the
        body). ``interface``: "natural" (grasp, carry, release), "dwell" (hover >= 1.1 s near the object
        before grasping) or "ui" (pinch at the cue sphere and the slot, select and execute in UI panels).
        """
        objects = {o.id: o for o in scene.objects}
        slots = {s.id: s for s in scene.slots}
        if object_id not in objects:
            raise ValueError(f"object {object_id!r} is not in the scene; objects: {', '.join(objects)}")
        if slot_id not in slots:
            raise ValueError(f"slot {slot_id!r} is not in the scene; slots: {', '.join(slots)}")
        if interface not in ("natural", "ui", "dwell"):
            raise ValueError(f"interface must be 'natural', 'ui' or 'dwell', got {interface!r}")
        if t0 < 0:
            raise ValueError(f"t0 must be a headset time >= 0, got {t0}")
        obj, slot = objects[object_id], slots[slot_id]
        eye, pivot, shoulder = self._body()
        rest_palm, rest_rot = self._rest_pose(eye)
        start = rest_palm if start_palm is None else np.asarray(start_palm, dtype=np.float64).reshape(3)
        if interface == "ui":
            plan = self._plan_ui(obj, slot, start, shoulder)
        else:
            plan = self._plan_grasp(scene, obj, slot, start, shoulder, interface)
        return self._render_trial(
            scene, obj, slot, plan, start, rest_rot, eye, pivot, shoulder, t0, interface
        )

    def _reaction(self) -> float:
        p = self.participant
        return max(0.2, p.reaction_s * _lognormal(self.rng, 0.25))

    def _head_turn_time(self, t_move: float) -> float:
        """When the head starts toward the target: ahead of the hand by a noisy lead, rarely after it."""
        p, rng = self.participant, self.rng
        lead = p.head_lead_s * _lognormal(rng, 0.35) + rng.normal(0.0, 0.07)
        return max(t_move - lead, 0.12 + rng.uniform(0.0, 0.08))

    def _plan_grasp(
        self,
        scene: Scene,
        obj: Cuboid,
        slot: Sphere,
        start: FloatArray,
        shoulder: FloatArray,
        interface: Interface,
    ) -> _Plan:
        """Natural and dwell trials: reach (maybe hesitating), grasp, carry, settle."""
        p, rng = self.participant, self.rng
        grasp = self._grasp_pose(obj, shoulder)
        t_move = self._reaction()
        t_head = self._head_turn_time(t_move)
        gaze: list[tuple[float, FloatArray]] = []
        if rng.random() < p.scan_rate:
            seen = self._scan(scene, obj.id)
            if seen is not None:
                t_scan = min(rng.uniform(0.12, 0.25), max(t_head - 0.3, 0.1))
                gaze.append((t_scan, seen))
                t_head = max(t_head, t_scan + rng.uniform(0.25, 0.45))
        # Hesitation toward a neighbour of the target.
        neighbours = [
            o
            for o in scene.objects
            if o.id != obj.id and np.linalg.norm((o.position - obj.position)[[0, 2]]) <= HESITATION_RADIUS_M
        ]
        hesitate = bool(neighbours) and rng.random() < p.hesitation_rate
        distractor = neighbours[rng.integers(len(neighbours))] if hesitate else None
        # Aperture and finger curl (Jeannerod 1984): open with the reach, peak at 60-70%, close on it.
        lo, hi = aperture_range(p.hand_scale)
        rest_ap = float(np.clip(rng.normal(0.055, 0.008) * p.hand_scale, lo, hi))
        rest_curl = float(np.clip(rng.normal(0.35, 0.08), 0.0, 0.8))
        mga = float(np.clip(grasp.width + p.aperture_margin_m + rng.normal(0.0, 0.005), grasp.aperture, hi))
        reach_curl = float(np.clip(rest_curl - rng.uniform(0.1, 0.25), 0.0, 1.0))
        hover, hover_rot = grasp.palm, grasp.rotation
        if interface == "dwell":
            # Hover with the hand open and a little flatter over the object, the palm within the dwell
            # radius of its centre and the fingers clear of the table; then close in from there.
            lateral = rotate(grasp.rotation, _X)
            away = grasp.palm - obj.position
            distance = min(float(np.linalg.norm(away)), rng.uniform(0.05, 0.07))
            flatten = rng.uniform(15.0, 25.0)
            for extra in (0.0, 10.0, 20.0, 30.0, 40.0):  # flatter still for low objects and big hands
                hover_rot = quat_multiply(_axis_quat(lateral, -np.radians(flatten + extra)), grasp.rotation)
                hover = obj.position + _unit(away) * distance
                lowest = float(np.min(hand_joints(hover, hover_rot, mga, p.hand_scale, reach_curl)[:, 1]))
                hover = hover + _UP * max(0.0, TABLE_CLEARANCE_M + 0.004 - lowest)
                if np.linalg.norm(hover - obj.position) <= 0.08:
                    break
        detour = None if distractor is None else hover + (distractor.position - obj.position)
        moves, t_arrive, t_switch, corrections = self._reach_moves(
            t_move, start, hover, float(min(obj.size[0], obj.size[2])), detour
        )
        if distractor is not None:
            gaze.append((t_head, distractor.position.copy()))
            gaze.append((max(t_switch - rng.uniform(0.0, 0.15), t_head + 0.15), obj.position.copy()))
        else:
            gaze.append((t_head, obj.position.copy()))
        t_contact = t_arrive + rng.uniform(0.0, 0.06)
        t_final, dur_final = t_contact, 0.0
        if interface == "dwell":
            t_final = t_arrive + rng.uniform(1.1, 1.4)  # hover past the 1 s dwell threshold
            dur_final = rng.uniform(0.22, 0.35)
            moves.append(_Move(t_final, dur_final, grasp.palm - hover))
            t_contact = t_final + dur_final + rng.uniform(0.0, 0.05)
            reach_span = t_arrive - t_move
        else:
            reach_span = t_contact - t_move
        t_peak = t_move + reach_span * float(np.clip(p.aperture_peak_time + rng.normal(0.0, 0.04), 0.5, 0.85))
        t_open = t_move + rng.uniform(0.0, 0.1) * reach_span
        close_start = t_peak if interface != "dwell" else t_contact - rng.uniform(0.25, 0.35)
        hold_ap = grasp.aperture * rng.uniform(0.9, 0.97)  # fingers press in slightly (no haptics in VR)
        ap_steps = [
            (t_open, t_peak - t_open, np.array([mga - rest_ap])),
            (close_start, t_contact - close_start, np.array([grasp.aperture - mga])),
            (t_contact, 0.15, np.array([hold_ap - grasp.aperture])),
        ]
        curl_steps = [
            (t_open, t_peak - t_open, np.array([reach_curl - rest_curl])),
            (close_start, t_contact - close_start + 0.1, np.array([grasp.curl - reach_curl])),
        ]
        # The wrist turns toward the grasp orientation during the reach, done by ~80% of it.
        rot_steps = [(t_move + 0.05 * reach_span, 0.8 * reach_span, hover_rot)]
        if interface == "dwell":
            rot_steps.append((t_final, dur_final, grasp.rotation))
        # Transport: the object goes into the slot, the palm with it; both end inside the sphere.
        t_grasp_c = t_contact + rng.uniform(0.0, 0.04)
        t_lift = t_grasp_c + p.grasp_dwell_s * _lognormal(rng, 0.3)
        place_rot = self._place_rotation(grasp, slot, shoulder)
        offset = obj.position - grasp.palm  # held object relative to the palm, world, at the grasp
        offset_local = rotate(_quat_conj(grasp.rotation), offset)
        palm_goal = self._slot_goal(slot, rotate(place_rot, offset_local), float(obj.size[1]))
        t_moves, t_arrive_slot, c2 = self._transport_moves(t_lift, grasp.palm, palm_goal, slot.radius, True)
        moves += t_moves
        rot_steps.append((t_lift, t_arrive_slot - t_lift, place_rot))
        t_gaze_slot = max(t_grasp_c + p.gaze_to_slot_s + rng.normal(0.0, 0.1), gaze[-1][0] + 0.3)
        gaze.append((t_gaze_slot, slot.centre + rng.normal(0.0, 0.3 * slot.radius, 3)))
        t_end = t_arrive_slot + max(0.08, p.settle_s * _lognormal(rng, 0.35))
        return _Plan(
            moves=moves,
            rot_steps=rot_steps,
            aperture_steps=ap_steps,
            curl_steps=curl_steps,
            gaze=gaze,
            t_move=t_move,
            t_head_turn=t_head,
            t_contact=t_grasp_c,
            t_arrive_slot=t_arrive_slot,
            t_end=t_end,
            hesitated_toward=None if distractor is None else distractor.id,
            corrections=corrections + c2,
            grasp=grasp,
            rest_aperture=rest_ap,
            rest_curl=rest_curl,
        )

    def _place_rotation(self, grasp: _Grasp, slot: Sphere, shoulder: FloatArray) -> FloatArray:
        """Hand orientation on arrival at the slot: the wrist partly follows the arm's new heading."""
        rng = self.rng
        turn = _wrap(_heading(slot.centre - shoulder) - _heading(grasp.palm - shoulder))
        q = _axis_quat(_UP, 0.4 * turn + np.radians(rng.normal(0.0, 8.0)))
        q = quat_multiply(q, grasp.rotation)
        tilt = _axis_quat(rotate(q, _X), -np.radians(rng.uniform(5.0, 20.0)))  # less steep when carrying
        roll = _axis_quat(rotate(q, _Z), np.radians(rng.normal(0.0, 8.0)))
        return quat_normalize(quat_multiply(roll, quat_multiply(tilt, q)))

    def _slot_goal(self, slot: Sphere, offset: FloatArray, obj_height: float) -> FloatArray:
        """Palm goal such that palm and held object (palm + ``offset``) both end inside the slot."""
        rng = self.rng
        room = max(0.0, slot.radius - 0.5 * float(np.linalg.norm(offset)) - 0.01)
        direction = _unit(rng.normal(0.0, 1.0, 3))
        mid = slot.centre + direction * room * rng.uniform(0.2, 0.8)
        obj = mid + 0.5 * offset
        lift = max(0.0, 0.5 * obj_height + 0.02 - obj[1])  # not through the table
        out: FloatArray = mid - 0.5 * offset + _UP * lift
        return out

    def _plan_ui(self, obj: Cuboid, slot: Sphere, start: FloatArray, shoulder: FloatArray) -> _Plan:
        """UI trials: pinch at the cue sphere to open its menu, select then execute on the menu's panel;
        then the same in the slot."""
        p, rng = self.participant, self.rng
        scale = p.hand_scale
        lo, hi = aperture_range(scale)
        rest_ap = float(np.clip(rng.normal(0.055, 0.008) * scale, lo, hi))
        rest_curl = float(np.clip(rng.normal(0.35, 0.08), 0.0, 0.8))
        cue = obj.position + _UP * (0.5 * obj.size[1] + CUE_HEIGHT_M)
        t_move = self._reaction()
        t_head = self._head_turn_time(t_move)
        gaze: list[tuple[float, FloatArray]] = [(t_head, cue.copy())]
        pinch_rot = _hand_rotation(
            _heading(cue - shoulder) + np.radians(rng.normal(-10.0, 8.0)),
            np.radians(rng.normal(25.0, 6.0)),
            np.radians(rng.normal(15.0, 8.0)),
        )
        pinch_ap = lo * rng.uniform(1.0, 1.3)
        curl = float(np.clip(p.grip_curl + 0.2 + rng.normal(0.0, 0.08), 0.0, 0.9))
        at_cue = cue + rng.normal(0.0, 0.01, 3) - rotate(pinch_rot, pinch_point_local(pinch_ap, scale, curl))
        moves, t_arrive, _, corrections = self._reach_moves(t_move, start, at_cue, 0.04, None)
        pre = float(np.clip(rng.uniform(0.05, 0.07) * scale, lo, hi))
        selects: list[tuple[float, str, str, str]] = []
        ap_steps: list[tuple[float, float, FloatArray]] = [
            (t_move, 0.6 * (t_arrive - t_move), np.array([pre - rest_ap]))
        ]

        def pinch(t: float, current: float) -> float:
            """A brief pinch starting at ``t``; returns the time the fingers meet."""
            close = rng.uniform(0.12, 0.2)
            ap_steps.append((t, close, np.array([pinch_ap - current])))
            ap_steps.append((t + close + rng.uniform(0.06, 0.12), 0.2, np.array([current - pinch_ap])))
            return t + close

        # The pinch at the cue sphere opens the object's menu (in the headset, no message); the
        # selection and then the grasp are pinches on the menu's panel (IV-B: "triggered via UI panels").
        t_open = pinch(t_arrive - rng.uniform(0.0, 0.05), pre)
        panel = cue + np.array([0.0, 0.04, -0.08]) + rng.normal(0.0, 0.01, 3)
        gaze.append((t_open + rng.uniform(0.05, 0.2), panel))
        t_sel = t_open + rng.uniform(*UI_DELAY_S)
        poke = rng.uniform(0.25, 0.35)
        moves.append(_Move(t_sel - poke - 0.15, poke, panel - cue + rng.normal(0.0, 0.01, 3)))
        pinch(t_sel - 0.17, pre)
        selects.append((t_sel, "object", obj.id, "select"))
        t_exec = t_sel + rng.uniform(*UI_DELAY_S)
        pinch(t_exec - 0.17, pre)
        selects.append((t_exec, "object", obj.id, "execute"))
        here = start + sum((m.delta for m in moves), np.zeros(3))
        place_rot = self._place_rotation(_Grasp(here, pinch_rot, pre, 0.0, curl), slot, shoulder)
        goal = slot.centre + _unit(rng.normal(0.0, 1.0, 3)) * slot.radius * rng.uniform(0.1, 0.6)
        goal[1] = max(goal[1], 0.08)
        t_go = t_exec + rng.uniform(0.1, 0.3)
        t_moves, t_arrive_slot, c2 = self._transport_moves(t_go, here, goal, slot.radius, False)
        moves += t_moves
        t_gaze_slot = max(t_exec + rng.normal(0.0, 0.12), gaze[-1][0] + 0.3)
        gaze.append((t_gaze_slot, slot.centre + rng.normal(0.0, 0.3 * slot.radius, 3)))
        t_open2 = pinch(t_arrive_slot + rng.uniform(0.0, 0.15), pre)  # opens the slot's menu
        slot_panel = goal + np.array([0.0, 0.04, -0.08])
        gaze.append((t_open2 + rng.uniform(0.05, 0.2), slot_panel))
        t_sel2 = t_open2 + rng.uniform(*UI_DELAY_S)
        moves.append(_Move(t_sel2 - poke - 0.15, poke, slot_panel - goal + rng.normal(0.0, 0.01, 3)))
        pinch(t_sel2 - 0.17, pre)
        selects.append((t_sel2, "slot", slot.id, "select"))
        t_exec2 = t_sel2 + rng.uniform(*UI_DELAY_S)
        pinch(t_exec2 - 0.17, pre)
        selects.append((t_exec2, "slot", slot.id, "execute"))
        reach_span = t_arrive - t_move
        rot_steps = [
            (t_move + 0.05 * reach_span, 0.8 * reach_span, pinch_rot),
            (t_go, t_arrive_slot - t_go, place_rot),
        ]
        curl_steps = [(t_move, reach_span, np.array([curl - rest_curl]))]
        return _Plan(
            moves=moves,
            rot_steps=rot_steps,
            aperture_steps=ap_steps,
            curl_steps=curl_steps,
            gaze=gaze,
            t_move=t_move,
            t_head_turn=t_head,
            t_contact=t_exec,
            t_arrive_slot=t_arrive_slot,
            t_end=t_exec2,
            hesitated_toward=None,
            corrections=corrections + c2,
            grasp=_Grasp(at_cue, pinch_rot, pinch_ap, 0.0, curl),
            rest_aperture=rest_ap,
            rest_curl=rest_curl,
            selects=selects,
        )

    # ------------------------------------------------------------------------------ rendering

    def _frame_grid(self, duration: float) -> tuple[FloatArray, BoolArray]:
        """Frame times (relative, the first at 0) covering ``duration``, and which frames repeat the last.

        Nominal rate with timestamp jitter; a few frames are dropped (a longer gap) and a few repeat the
        previous tracking sample under a new timestamp (the tracker did not update in time).
        """
        rng = self.rng
        period = 1.0 / self.rate_hz
        n = int(np.ceil(duration * self.rate_hz)) + 2
        keep = rng.random(n) >= DROPPED_FRAME_P
        if self.drop_bursts_per_s:  # drawn only when asked for: the default stream stays as it was
            lo, hi = DROP_BURST_FRAMES
            for _ in range(rng.poisson(self.drop_bursts_per_s * duration)):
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

    def _head_motion(
        self,
        rel: FloatArray,
        gaze0: FloatArray,
        gaze: Sequence[tuple[float, FloatArray]],
        eye: FloatArray,
        pivot: FloatArray,
        shoulder: FloatArray,
        palm: FloatArray,
    ) -> tuple[FloatArray, FloatArray]:
        """Head position and rotation (n, 3), (n, 4).

        The head takes ``head_gain`` of each gaze shift away from its neutral posture (the eyes take the
        rest), starting at the times in ``gaze``; its movement time grows with the amplitude. The trunk
        leans toward a hand that is beyond comfortable reach; the head sways and wanders a little.
        """
        p, rng = self.participant, self.rng
        n = rel.shape[0]
        neutral = np.array(
            [np.radians(rng.normal(0.0, 3.0)), self._neutral_pitch + np.radians(rng.normal(0, 3))]
        )
        gain = float(np.clip(p.head_gain + rng.normal(0.0, 0.07), 0.1, 0.95))
        gains = np.array([gain, 0.8 * gain])  # the head takes less of vertical gaze shifts

        def head_angles(point: FloatArray) -> FloatArray:
            g = _gaze_angles(eye, point)
            g[0] = neutral[0] + _wrap(float(g[0] - neutral[0]))
            out: FloatArray = neutral + gains * (g - neutral) + np.radians(rng.normal(0.0, 1.5, 2))
            return out

        current = head_angles(gaze0)
        steps: list[tuple[float, float, FloatArray]] = []
        for t_shift, point in gaze:
            target = head_angles(point)
            amplitude = float(np.degrees(np.linalg.norm(target - current)))
            duration = (0.2 + 0.0055 * amplitude) * rng.uniform(0.85, 1.25)
            steps.append((t_shift, duration, target - current))
            current = target
        angles = _eval_steps(rel, head_angles(gaze0), steps)
        angles += np.radians(1.0) * _sinusoids(rng, rel, 2, 1.0, 0.1, 0.6)
        roll = (
            np.radians(rng.normal(0.0, 2.0)) + np.radians(0.7) * _sinusoids(rng, rel, 1, 1.0, 0.1, 0.5)[:, 0]
        )
        q = _head_rotation(angles[:, 0], angles[:, 1], roll)
        q = quat_normalize(quat_multiply(_rotvec_quat(rng.normal(0.0, HEAD_NOISE_RAD, (n, 3))), q))
        # Trunk lean toward the hand when it is beyond comfortable reach (arm length ~ hand size).
        d = palm - shoulder
        horizontal = np.hypot(d[:, 0], d[:, 2])
        excess = _softplus(horizontal - 0.52 * p.hand_scale, 0.03)
        direction = np.stack([d[:, 0], np.zeros(n), d[:, 2]], axis=-1) / np.maximum(horizontal, 1e-6)[:, None]
        lean = p.lean_gain * excess[:, None] * (direction - 0.3 * _UP)
        sway = _sinusoids(rng, rel, 3, 0.004, 0.08, 0.5)
        position = pivot + lean + sway + rotate(q, _NECK_TO_EYES) + rng.normal(0.0, HEAD_NOISE_M, (n, 3))
        return position, q

    def _above_table(
        self, rel: FloatArray, palm: FloatArray, rot: FloatArray, aperture: FloatArray, curl: FloatArray
    ) -> FloatArray:
        """The palm path lifted where a joint would go below the table (a smooth, local lift)."""
        lo, hi = aperture_range(self.participant.hand_scale)
        joints = hand_joints(palm, rot, np.clip(aperture, lo, hi), self.participant.hand_scale, curl)
        deficit = np.maximum(TABLE_CLEARANCE_M - joints[:, :, 1].min(axis=1), 0.0)
        if not deficit.any():
            return palm
        k = max(1, round(0.12 * self.rate_hz))
        padded = np.pad(deficit, (k, k), mode="edge")
        window = np.lib.stride_tricks.sliding_window_view(padded, 2 * k + 1)
        lift = np.convolve(
            np.pad(window.max(axis=1), (k, k), mode="edge"), np.ones(2 * k + 1) / (2 * k + 1), "valid"
        )
        out = palm.copy()
        out[:, 1] += lift
        return out

    def _hand_signals(
        self,
        rel: FloatArray,
        palm: FloatArray,
        rot: FloatArray,
        aperture: FloatArray,
        curl: FloatArray,
        protect: Sequence[int],
        repeated: BoolArray,
    ) -> tuple[FloatArray, BoolArray]:
        """Tracked joints (n, 26, 3) and tracked flags from the true hand pose, with tremor, tracking
        noise (in pose space, so bones keep their lengths, plus a little per-joint jitter), repeated
        frames and dropouts (which hold the last tracked joints). ``protect``: frames kept tracked."""
        p, rng = self.participant, self.rng
        n = rel.shape[0]
        rate = self.rate_hz
        sd = p.tracking_noise_m
        speed = np.zeros(n)
        if n > 1:
            v = np.linalg.norm(np.diff(palm, axis=0), axis=-1) / np.maximum(np.diff(rel), 1e-3)
            speed[1:] = v
        # Physiological tremor, 8-12 Hz, amplitude-modulated; tracking error grows with hand speed.
        f = rng.uniform(8.0, 12.0)
        tremor = p.tremor_m * np.sin(2 * np.pi * f * rel[:, None] + rng.uniform(0, 2 * np.pi, 3))
        tremor *= (1.0 + 0.3 * np.sin(2 * np.pi * rng.uniform(0.2, 0.8) * rel))[:, None] * rng.uniform(
            0.5, 1, 3
        )
        motion = (1.0 + speed / 1.0)[:, None]
        pos_noise = sd * (_lowpass_noise(rng, n, 3, rate, 2.0) + 0.2 * rng.standard_normal((n, 3))) * motion
        rot_noise = _rotvec_quat((sd / 0.08) * _lowpass_noise(rng, n, 3, rate, 3.0))
        lo, hi = aperture_range(p.hand_scale)
        ap = np.clip(aperture + 0.6 * sd * _lowpass_noise(rng, n, 1, rate, 4.0)[:, 0], lo, hi)
        cu = np.clip(curl + 0.03 * _lowpass_noise(rng, n, 1, rate, 4.0)[:, 0], 0.0, 1.0)
        if self.rigid_hand:  # the controller fixes the grip: no aperture or curl signal at all
            ap = np.full(n, float(np.clip(RIGID_APERTURE * p.hand_scale, lo, hi)))
            cu = np.full(n, RIGID_CURL)
        joints = hand_joints(palm + tremor + pos_noise, quat_multiply(rot_noise, rot), ap, p.hand_scale, cu)
        joints += 0.25 * sd * rng.standard_normal(joints.shape)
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
        fresh = tracked & ~repeated
        fresh[0] = True
        source = np.maximum.accumulate(np.where(fresh, np.arange(n), 0))
        return joints[source], tracked

    def _render_trial(
        self,
        scene: Scene,
        obj: Cuboid,
        slot: Sphere,
        plan: _Plan,
        start: FloatArray,
        rest_rot: FloatArray,
        eye: FloatArray,
        pivot: FloatArray,
        shoulder: FloatArray,
        t0: float,
        interface: Interface,
    ) -> TrialMotion:
        p = self.participant
        rel, repeated = self._frame_grid(plan.t_end + 0.6)
        rot = _eval_rotation(rel, rest_rot, plan.rot_steps)
        ap = _eval_steps(rel, np.array([plan.rest_aperture]), plan.aperture_steps)[:, 0]
        curl = _eval_steps(rel, np.array([plan.rest_curl]), plan.curl_steps)[:, 0]
        palm = self._above_table(rel, _eval_moves(rel, start, plan.moves), rot, ap, curl)
        obj_pos = np.broadcast_to(obj.position, palm.shape).copy()
        events: list[tuple[int, str]] = []
        selects: list[tuple[int, str, str, str]] = []
        t_slot_entry: int | None = None
        if interface == "ui":
            for t_sel, target, ident, action in plan.selects:
                selects.append((int(np.searchsorted(rel, t_sel)), target, ident, action))
            i_grasp = selects[1][0]
            i_end = selects[3][0]
        else:
            i_grasp = int(np.searchsorted(rel, plan.t_contact))
            offset = rotate(_quat_conj(rot[i_grasp]), obj.position - palm[i_grasp])
            obj_pos[i_grasp:] = palm[i_grasp:] + rotate(rot[i_grasp:], offset)
            inside = np.linalg.norm(obj_pos - slot.centre, axis=-1) <= slot.radius
            inside[: i_grasp + 1] = False
            after = np.flatnonzero(inside)
            i_entry = int(after[0]) if after.size else int(np.searchsorted(rel, plan.t_arrive_slot))
            t_slot_entry = i_entry
            t_release = max(plan.t_end, float(rel[i_entry]) + 0.15)
            i_end = int(np.searchsorted(rel, t_release))
            events = [(i_grasp, "grasp"), (i_entry, "slot_entry"), (i_end, "release")]
        i_end = min(i_end, rel.shape[0] - 1)
        keep = slice(0, i_end + 1)
        rel, repeated, palm, rot, obj_pos = rel[keep], repeated[keep], palm[keep], rot[keep], obj_pos[keep]
        ap, curl = ap[keep], curl[keep]
        protect = [i for i, _ in events] + [i for i, *_ in selects]
        repeated[protect] = False
        joints, tracked = self._hand_signals(rel, palm, rot, ap, curl, protect, repeated)
        gaze0 = self._initial_gaze(scene, obj.position, eye)
        head_p, head_q = self._head_motion(rel, gaze0, plan.gaze, eye, pivot, shoulder, palm)
        times = t0 + rel
        moved = np.linalg.norm(joints[:, PALM] - joints[0, PALM], axis=-1) > ONSET_RADIUS_M
        i_onset = int(np.argmax(moved)) if moved.any() else int(np.searchsorted(rel, plan.t_move))
        ev = [
            Event(t=float(times[i]), kind="grasp", object_id=obj.id)
            if kind == "grasp"
            else Event(t=float(times[i]), kind="slot_entry", slot_id=slot.id)
            if kind == "slot_entry"
            else Event(t=float(times[i]), kind="release", object_id=obj.id)
            for i, kind in events
        ]
        sel = [
            Select(
                t=float(times[i]), target="object" if target == "object" else "slot", id=ident, action=action
            )
            for i, target, ident, action in selects
            if action in ("select", "execute")
        ]
        self._last_palm = palm[-1].copy()
        self._last_rotation = rot[-1].copy()
        self._last_gaze = plan.gaze[-1][1].copy()
        return TrialMotion(
            participant=p.id,
            object_id=obj.id,
            slot_id=slot.id,
            times=times,
            joints=joints,
            tracked=tracked,
            head_position=head_p,
            head_rotation=head_q,
            events=ev,
            selects=sel,
            t_start=float(times[0]),
            t_onset=float(times[i_onset]),
            t_grasp=float(times[i_grasp]),
            t_release=float(times[-1]),
            interface=interface,
            t_move=t0 + plan.t_move,
            t_head_turn=t0 + plan.t_head_turn,
            t_slot_entry=None if t_slot_entry is None else float(times[t_slot_entry]),
            hesitated_toward=plan.hesitated_toward,
            corrections=plan.corrections,
            grip_width=plan.grasp.width,
            object_position=obj_pos,
        )

    # ----------------------------------------------------------------------------------- rest

    def rest(self, t0: float, duration: float, *, palm: FloatArray | None = None) -> IdleMotion:
        """Frames of waiting between trials, from headset time ``t0`` for ``duration`` seconds.

        After a trial the hand first returns from where it released to a rest pose near the body
        (``palm``, or a fresh one) at a natural pace, then idles there with drift and tremor; the head
        drifts back toward the middle of the workspace. A window shorter than the return ends with the
        hand still on its way, and the next call carries on from there. ``IdleMotion.end_palm`` is
        where the palm is at the last frame: pass it as the next trial's ``start_palm`` for a
        continuous stream.
        """
        if duration <= 0:
            raise ValueError(f"duration must be > 0, got {duration}")
        if t0 < 0:
            raise ValueError(f"t0 must be a headset time >= 0, got {t0}")
        p, rng = self.participant, self.rng
        eye, pivot, shoulder = self._body()
        rest_palm, rest_rot = self._rest_pose(eye)
        end = rest_palm if palm is None else np.asarray(palm, dtype=np.float64).reshape(3)
        start = end if self._last_palm is None else self._last_palm
        start_rot = rest_rot if self._last_rotation is None else self._last_rotation
        rel, repeated = self._frame_grid(duration)
        rel = rel[rel <= duration]
        repeated = repeated[: rel.shape[0]]
        dist = float(np.linalg.norm(end - start))
        t_back = rng.uniform(0.05, 0.25)
        dur = max(0.3, p.speed * (0.5 + 0.9 * dist) * _lognormal(rng, 0.1))  # at a natural pace, even
        # when the window is shorter: then the hand is still on its way at the end (see end_palm)
        moves = (
            [_Move(t_back, dur, end - start, self._bow(end - start, 0.1 * dist, 1.0))] if dist > 1e-4 else []
        )
        palm_t = _eval_moves(rel, start, moves) + _sinusoids(rng, rel, 3, 0.004, 0.05, 0.3)
        rot = _eval_rotation(rel, start_rot, [(t_back, dur, rest_rot)])
        lo, hi = aperture_range(p.hand_scale)
        ap0 = float(np.clip(rng.normal(0.055, 0.008) * p.hand_scale, lo, hi))
        ap = np.full(rel.shape[0], ap0) + 0.002 * _sinusoids(rng, rel, 1, 1.0, 0.1, 0.4)[:, 0]
        curl = np.full(rel.shape[0], float(np.clip(rng.normal(0.35, 0.08), 0.0, 0.8)))
        joints, tracked = self._hand_signals(rel, palm_t, rot, ap, curl, [], repeated)
        gaze0 = self._last_gaze if self._last_gaze is not None else np.array([0.0, 0.0, 0.0])
        look = np.array([rng.normal(0.0, 0.2), 0.0, rng.normal(-0.02, 0.12)])
        gaze = [(rng.uniform(0.1, 0.6) * min(duration, 1.5), look)]
        head_p, head_q = self._head_motion(rel, gaze0, gaze, eye, pivot, shoulder, palm_t)
        self._last_palm = palm_t[-1].copy()
        self._last_rotation = rot[-1].copy()
        self._last_gaze = look
        return IdleMotion(
            participant=p.id,
            times=t0 + rel,
            joints=joints,
            tracked=tracked,
            head_position=head_p,
            head_rotation=head_q,
            end_palm=palm_t[-1].copy(),
        )
