"""Hand shaping: the grasp pose, grip aperture and finger curl, the wrist's turn, the rigid hand.

The hand closes with the thumb and index tips on two opposite faces of the object, near its top; the
forearm rolls the opposition axis close to horizontal and the hand's yaw lines it up with a pair of
faces, blended with the heading the arm comes in on. During the reach the grip opens to the grasped
width plus a margin, peaking at 60-70% of the reach, and closes on the object (Jeannerod 1984;
Marteniuk et al. 1990); the fingers then press in slightly, as nothing stops them in VR. A hand that
holds a controller streams one fixed finger shape (``rigid_shape``). No joint goes through the table
(``clear_table``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

import numpy as np
import numpy.typing as npt

from ahead.core.geometry import FloatArray, quat_from_axis_angle, quat_multiply, quat_normalize, rotate
from ahead.core.hand import OPENXR_JOINTS
from ahead.core.scene import Cuboid, Sphere
from ahead.synth._common import UP, X_AXIS, Z_AXIS, heading, unit, wrap
from ahead.synth.hand_model import aperture_range, hand_joints, local_hand, pinch_point_local
from ahead.synth.participants import Participant
from ahead.synth.submovements import Step

THUMB_TIP: Final = OPENXR_JOINTS.index("thumb_tip")
INDEX_TIP: Final = OPENXR_JOINTS.index("index_tip")

TABLE_CLEARANCE_M: Final = 0.004  # no hand joint goes lower than this above the table top
RIGID_APERTURE: Final = 0.045  # thumb-index tip distance of a hand closed around a controller, metres
RIGID_CURL: Final = 0.7
_ROLL_RANGE: Final = (np.radians(-30.0), np.radians(55.0))  # forearm roll at a grasp, + = pronation


def hand_rotation(yaw: npt.ArrayLike, pitch: npt.ArrayLike, supination: npt.ArrayLike) -> FloatArray:
    """Hand frame orientation: yaw the fingers' heading, pitch them down, supinate (thumb up).

    Heading ``yaw`` turns the fingers from +z toward +x; ``pitch`` > 0 points them below horizontal;
    ``supination`` > 0 rolls the thumb (local -x) upward about the finger axis.
    """
    q = quat_multiply(quat_from_axis_angle(UP, yaw), quat_from_axis_angle(X_AXIS, pitch))
    out: FloatArray = quat_multiply(
        q, quat_from_axis_angle(Z_AXIS, -np.asarray(supination, dtype=np.float64))
    )
    return out


def grip_axis(aperture: float, scale: float, curl: float) -> FloatArray:
    """Thumb tip to index tip in the hand frame."""
    local = local_hand(aperture, scale, curl)
    out: FloatArray = local[INDEX_TIP] - local[THUMB_TIP]
    return out


def box_yaw(obj: Cuboid) -> float:
    return heading(rotate(obj.rotation, Z_AXIS))


def support_width(obj: Cuboid, yaw: float) -> float:
    """Extent of the box along a horizontal direction (what a grip along it must span)."""
    u = np.array([np.sin(yaw), 0.0, np.cos(yaw)])
    ax, az = rotate(obj.rotation, X_AXIS), rotate(obj.rotation, Z_AXIS)
    return float(abs(u @ ax) * obj.size[0] + abs(u @ az) * obj.size[2])


@dataclass(frozen=True)
class Grasp:
    """The hand pose at the grasp (UI: at the pinch)."""

    palm: FloatArray
    rotation: FloatArray
    aperture: float  # thumb-index distance when the fingers touch
    width: float  # the box's extent along the grip direction
    curl: float


def grasp_pose(p: Participant, rng: np.random.Generator, obj: Cuboid, shoulder: FloatArray) -> Grasp:
    """Hand pose with the thumb and index tips on two opposite faces of ``obj``, near its top.

    The fingers point down by a pitch (less for tall objects, taken more from the side); the
    forearm rolls so that the thumb-index (opposition) axis is close to horizontal, its thumb end a
    little higher; the hand's yaw lines that axis up with a pair of faces, blended with the
    heading the arm comes in on (the object's yaw matters, within +-45 degrees).
    """
    scale = p.hand_scale
    curl = float(np.clip(p.grip_curl + rng.normal(0.0, 0.08), 0.0, 0.9))
    height = float(obj.size[1])
    pitch = float(np.radians(np.clip(p.grasp_pitch_deg + rng.normal(0, 5) - 100 * (height - 0.09), 15, 70)))
    tilt = float(np.radians(p.grip_tilt_deg + rng.normal(0.0, 4.0)))
    approach = heading(obj.position - shoulder)  # the forearm's natural heading toward the object
    weight = float(np.clip(p.object_yaw_weight + rng.normal(0.0, 0.08), 0.3, 1.0))
    yaw_noise = float(np.radians(rng.normal(0.0, 3.0)))
    yaw, width, roll, aperture = _grip_orientation(obj, scale, curl, pitch, tilt, approach, weight, yaw_noise)
    rotation = hand_rotation(yaw, pitch, -roll)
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
    axis = unit(rotate(rotation, grip_axis(aperture, scale, curl)))
    beyond = (1 - seat) * pinch
    beyond -= (beyond @ axis) * axis
    beyond[[0, 2]] *= 0.3  # mostly down the faces, little along them
    palm = contact - (pinch - beyond)
    # Fingertips reach down along the faces; for a low object the hand grasps higher instead of
    # going through the table.
    lowest = float(np.min(hand_joints(palm, rotation, aperture, scale, curl)[:, 1]))
    palm = palm + UP * max(0.0, TABLE_CLEARANCE_M + 0.004 - lowest)
    return Grasp(palm=palm, rotation=rotation, aperture=aperture, width=width, curl=curl)


def _grip_orientation(
    obj: Cuboid,
    scale: float,
    curl: float,
    pitch: float,
    tilt: float,
    approach: float,
    weight: float,
    yaw_noise: float,
) -> tuple[float, float, float, float]:
    """(yaw, width, roll, aperture) of a grip on ``obj``: the opposition axis close to horizontal, lined
    up with a pair of faces (``weight``) or with the arm's ``approach`` heading (``1 - weight``)."""
    b_yaw = box_yaw(obj)
    aperture = float(min(obj.size[0], obj.size[2]))
    yaw, width, roll = approach, aperture, 0.0
    for _ in range(3):  # the grip axis depends a little on the aperture: iterate to consistency
        g = unit(grip_axis(aperture, scale, curl))
        k_roll = (g[2] * np.sin(pitch) - np.sin(tilt)) / np.cos(pitch)
        phase = np.arctan2(g[1], g[0])
        roll = float(np.clip(np.arcsin(np.clip(k_roll / np.hypot(g[0], g[1]), -1, 1)) - phase, *_ROLL_RANGE))
        grip = rotate(hand_rotation(0.0, pitch, -roll), g)
        gamma = heading(grip)
        elevation = float(np.arctan2(abs(grip[1]), np.hypot(grip[0], grip[2])))
        k = np.round((approach + gamma - b_yaw) / (np.pi / 2))
        aligned = b_yaw + k * np.pi / 2 - gamma  # the yaw that lines the grip up with a face pair
        yaw = aligned + (1 - weight) * wrap(approach - aligned) + yaw_noise
        width = support_width(obj, yaw + gamma)
        aperture = width / float(np.cos(elevation))
    return yaw, width, roll, aperture


def rest_aperture(rng: np.random.Generator, scale: float) -> float:
    """Thumb-index distance of a relaxed hand."""
    lo, hi = aperture_range(scale)
    return float(np.clip(rng.normal(0.055, 0.008) * scale, lo, hi))


def rest_curl(rng: np.random.Generator) -> float:
    """Finger curl of a relaxed hand."""
    return float(np.clip(rng.normal(0.35, 0.08), 0.0, 0.8))


def rest_pose(p: Participant, rng: np.random.Generator, eye: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Palm position and hand orientation at rest, near the body below the eyes."""
    palm = np.array(
        [
            0.15 + rng.normal(0.0, 0.04),
            np.clip(p.rest_height_m + rng.normal(0.0, 0.025), 0.12, 0.32),
            eye[2] + 0.21 + rng.normal(0.0, 0.03),
        ]
    )
    rot = hand_rotation(
        np.radians(rng.normal(-25.0, 8.0)),
        np.radians(rng.normal(15.0, 6.0)),
        np.radians(rng.normal(15, 8)),
    )
    return palm, rot


@dataclass(frozen=True)
class ReachGrip:
    """The finger shapes of a grasping reach: at rest, and opened on the way (maximum aperture)."""

    rest_aperture: float
    rest_curl: float
    max_aperture: float
    reach_curl: float


def reach_grip(p: Participant, rng: np.random.Generator, grasp: Grasp) -> ReachGrip:
    """Draw the finger shapes of a reach toward ``grasp``: the grip opens to its width plus a margin."""
    _, hi = aperture_range(p.hand_scale)
    rest_ap = rest_aperture(rng, p.hand_scale)
    curl = rest_curl(rng)
    mga = float(np.clip(grasp.width + p.aperture_margin_m + rng.normal(0.0, 0.005), grasp.aperture, hi))
    reach_curl = float(np.clip(curl - rng.uniform(0.1, 0.25), 0.0, 1.0))
    return ReachGrip(rest_ap, curl, mga, reach_curl)


def grip_steps(
    p: Participant,
    rng: np.random.Generator,
    grasp: Grasp,
    shape: ReachGrip,
    t_move: float,
    reach_span: float,
    t_contact: float,
    dwell: bool,
) -> tuple[list[Step], list[Step]]:
    """Aperture and curl steps of a grasping reach (Jeannerod 1984): open with the reach, peak at
    60-70% of it, close on the object by ``t_contact``, then press in a little. A dwell hand stays
    open over the object and closes only just before the contact."""
    t_peak = t_move + reach_span * float(np.clip(p.aperture_peak_time + rng.normal(0.0, 0.04), 0.5, 0.85))
    t_open = t_move + rng.uniform(0.0, 0.1) * reach_span
    close_start = t_peak if not dwell else t_contact - rng.uniform(0.25, 0.35)
    hold_ap = grasp.aperture * rng.uniform(0.9, 0.97)  # fingers press in slightly (no haptics in VR)
    mga = shape.max_aperture
    ap_steps = [
        (t_open, t_peak - t_open, np.array([mga - shape.rest_aperture])),
        (close_start, t_contact - close_start, np.array([grasp.aperture - mga])),
        (t_contact, 0.15, np.array([hold_ap - grasp.aperture])),
    ]
    curl_steps = [
        (t_open, t_peak - t_open, np.array([shape.reach_curl - shape.rest_curl])),
        (close_start, t_contact - close_start + 0.1, np.array([grasp.curl - shape.reach_curl])),
    ]
    return ap_steps, curl_steps


def place_rotation(rng: np.random.Generator, grasp: Grasp, slot: Sphere, shoulder: FloatArray) -> FloatArray:
    """Hand orientation on arrival at the slot: the wrist partly follows the arm's new heading."""
    turn = wrap(heading(slot.centre - shoulder) - heading(grasp.palm - shoulder))
    q = quat_from_axis_angle(UP, 0.4 * turn + np.radians(rng.normal(0.0, 8.0)))
    q = quat_multiply(q, grasp.rotation)
    # About the hand's own axes (unit to rounding, taken as they are).
    tilt_angle = -np.radians(rng.uniform(5.0, 20.0))  # less steep when carrying
    tilt = quat_from_axis_angle(rotate(q, X_AXIS), tilt_angle, normalize=False)
    roll = quat_from_axis_angle(rotate(q, Z_AXIS), np.radians(rng.normal(0.0, 8.0)), normalize=False)
    return quat_normalize(quat_multiply(roll, quat_multiply(tilt, q)))


def rigid_shape(scale: float, n: int) -> tuple[FloatArray, FloatArray]:
    """Aperture and curl (n,) of a hand closed around a controller: one shape, no finger signal."""
    lo, hi = aperture_range(scale)
    return np.full(n, float(np.clip(RIGID_APERTURE * scale, lo, hi))), np.full(n, RIGID_CURL)


def clear_table(
    palm: FloatArray, rot: FloatArray, aperture: FloatArray, curl: FloatArray, scale: float, rate_hz: float
) -> FloatArray:
    """The palm path lifted where a joint would go below the table (a smooth, local lift)."""
    lo, hi = aperture_range(scale)
    joints = hand_joints(palm, rot, np.clip(aperture, lo, hi), scale, curl)
    deficit = np.maximum(TABLE_CLEARANCE_M - joints[:, :, 1].min(axis=1), 0.0)
    if not deficit.any():
        return palm
    k = max(1, round(0.12 * rate_hz))
    padded = np.pad(deficit, (k, k), mode="edge")
    window = np.lib.stride_tricks.sliding_window_view(padded, 2 * k + 1)
    lift = np.convolve(
        np.pad(window.max(axis=1), (k, k), mode="edge"), np.ones(2 * k + 1) / (2 * k + 1), "valid"
    )
    out = palm.copy()
    out[:, 1] += lift
    return out
