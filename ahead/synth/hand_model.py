"""An anthropometric right hand: the 26 OpenXR joints from a palm pose, a grip aperture and a finger curl.

Segment lengths
    Bone lengths are fractions of hand length ``HL`` (wrist crease to the tip of the middle finger) from
    Buchholz, Armstrong & Goldstein (1992), *Anthropometric data for describing the kinematics of the
    human hand*, Ergonomics 35(3). ``HL = 0.185 m * scale``: 0.185 m lies between the ANSUR-II female
    (~0.18 m) and male (~0.195 m) means, so ``scale`` 0.9-1.1 spans small female to large male hands.
    Every length scales with ``scale`` (hands are close to geometrically similar).

Hand frame (the ``rotation`` argument maps it to the world)
    Origin at the OpenXR palm joint (the middle of the middle-finger metacarpal).
    ``+z`` (``FINGER_AXIS``): from the wrist toward the fingers, along the middle metacarpal.
    ``+y`` (``DORSAL_AXIS``): out of the back of the hand; the palm normal is ``-y`` (``PALM_NORMAL``).
    ``+x``: toward the little finger; the thumb is on the ``-x`` side (``THUMB_SIDE``).
    With the identity rotation in the Unity world (x right, y up, z forward) this is a right hand held
    palm down with the fingers pointing away from the operator and the thumb on the left, which is
    what a right hand looks like from above. Being a proper rotation of world axes, the frame carries
    over to Unity's left-handed coordinates unchanged.

Posture
    ``aperture`` is the distance between the thumb tip and the index tip, in metres (what the
    reach-to-grasp literature calls grip aperture). It maps to a closure ``c`` in [0, 1] (0: wide open,
    1: pinch) that flexes the index finger and moves the thumb tip along a path from an abducted,
    extended thumb to opposition; the thumb joints follow by inverse kinematics with fixed bone
    lengths. The aperture-closure map is tabulated at import, so the requested aperture is met to
    well under a millimetre. Apertures outside the hand's range (``aperture_range``, about
    0.012-0.12 m at scale 1) are clipped to it.
    ``curl`` in [0, 1] blends the middle, ring and little fingers from following the index finger
    (0: all four fingers shape the grip together, a whole-hand grasp) to a tucked fist (1). Ring and
    little fingers flex a little more than the middle one (the natural finger cascade).
"""

from __future__ import annotations

from typing import Final

import numpy as np
import numpy.typing as npt

from ahead.core.geometry import FloatArray, quat_to_matrix
from ahead.core.hand import NUM_OPENXR_JOINTS, OPENXR_JOINTS

HAND_LENGTH_M: Final = 0.185  # wrist crease to the middle fingertip at scale 1
FINGER_AXIS: Final = np.array([0.0, 0.0, 1.0])
DORSAL_AXIS: Final = np.array([0.0, 1.0, 0.0])
PALM_NORMAL: Final = np.array([0.0, -1.0, 0.0])
THUMB_SIDE: Final = np.array([-1.0, 0.0, 0.0])

_J: Final = {name: i for i, name in enumerate(OPENXR_JOINTS)}
FINGERS: Final = ("index", "middle", "ring", "little")

# Buchholz et al. (1992), segment length / hand length: metacarpal, proximal, middle, distal (to tip).
_SEGMENTS: Final = {
    "thumb": (0.251, 0.196, 0.158),
    "index": (0.374, 0.265, 0.143, 0.097),
    "middle": (0.373, 0.277, 0.170, 0.108),
    "ring": (0.336, 0.259, 0.165, 0.107),
    "little": (0.295, 0.206, 0.117, 0.093),
}
# MCP (knuckle) joint centres relative to the wrist, in hand lengths (x ulnar, y dorsal, z distal).
# The transverse metacarpal arch drops the index and little knuckles slightly toward the palm.
_MCP: Final = {
    "index": (-0.125, -0.010, 0.430),
    "middle": (0.000, 0.000, 0.445),
    "ring": (0.105, -0.012, 0.425),
    "little": (0.200, -0.035, 0.380),
}
_CMC_X: Final = {"index": -0.055, "middle": 0.0, "ring": 0.050, "little": 0.095}  # bases fan out less
# Finger spread (rotation toward the little finger, degrees) when wide open and when closed.
_SPREAD_OPEN: Final = {"index": -9.0, "middle": 0.0, "ring": 7.0, "little": 16.0}
_SPREAD_CLOSED: Final = {"index": -2.0, "middle": 0.0, "ring": 2.0, "little": 5.0}
# Flexion (MCP, PIP, DIP) in degrees: the index finger wide open and at a pinch; a fist.
_INDEX_OPEN: Final = (-6.0, 4.0, 2.0)
_INDEX_PINCH: Final = (42.0, 52.0, 22.0)
_INDEX_EXPONENTS: Final = (1.0, 0.35, 0.35)  # closure -> flexion progress of MCP, PIP, DIP
_FIST: Final = (85.0, 100.0, 65.0)
_CASCADE: Final = {"middle": 0.0, "ring": 0.06, "little": 0.12}  # extra curl of the ulnar fingers

_THUMB_CMC: Final = np.array([-0.120, -0.075, 0.085])  # trapeziometacarpal joint, hand lengths
_THUMB_MC_REST: Final = np.array([-0.60, -0.38, 0.70])  # metacarpal direction of an abducted thumb
_THUMB_TIP_OPEN: Final = np.array([-0.64, -0.07, 0.33])  # thumb tip of a wide-open hand
_THUMB_PINCH_DIR: Final = np.array([-0.75, -0.50, -0.45])  # from the index tip toward the opposed thumb tip
_THUMB_BEND_HINT: Final = np.array([-0.55, 0.80, 0.20])  # the thumb's knuckles bulge dorsal-radially
_OPPOSITION: Final = (0.85, 0.75)
_THUMB_PATH_BOW: Final = 0.10 * np.array([-0.52, -0.45, 0.70])
MIN_APERTURE: Final = 0.012  # thumb and index tip joints at a pinch (the pads lie in between), scale 1


def _unit(v: FloatArray) -> FloatArray:
    out: FloatArray = v / np.linalg.norm(v, axis=-1, keepdims=True)
    return out


def _finger_chain(
    base: FloatArray, lengths: tuple[float, ...], spread_deg: FloatArray, flex_deg: FloatArray
) -> FloatArray:
    """Joint positions (n, len(lengths) + 1, 3) along a finger starting at ``base`` (its MCP joint).

    ``flex_deg`` (n, k) are the successive joint flexions; flexion turns the finger toward the palm.
    """
    psi = np.radians(spread_deg)
    d = np.stack([np.sin(psi), np.zeros_like(psi), np.cos(psi)], axis=-1)  # (n, 3) in the hand's xz plane
    theta = np.cumsum(np.radians(flex_deg), axis=-1)  # (n, k) cumulative angle of each segment
    dirs = np.cos(theta)[..., None] * d[:, None, :] - np.sin(theta)[..., None] * DORSAL_AXIS
    seg = dirs * np.asarray(lengths)[None, :, None]
    pts: FloatArray = base[None, None, :] + np.concatenate(
        [np.zeros_like(seg[:, :1]), np.cumsum(seg, axis=1)], axis=1
    )
    return pts


def _index_flex(closure: FloatArray) -> FloatArray:
    """(n, 3) index MCP/PIP/DIP flexion. The interphalangeal joints curl early in the closure and the
    MCP joint follows, so the fingertip hooks back toward the thumb as in a precision grip."""
    w = closure[:, None] ** np.asarray(_INDEX_EXPONENTS)
    out: FloatArray = (1 - w) * np.asarray(_INDEX_OPEN) + w * np.asarray(_INDEX_PINCH)
    return out


def _index_tip(closure: FloatArray) -> FloatArray:
    spread = (1 - closure) * _SPREAD_OPEN["index"] + closure * _SPREAD_CLOSED["index"]
    chain = _finger_chain(np.asarray(_MCP["index"]), _SEGMENTS["index"][1:], spread, _index_flex(closure))
    tip: FloatArray = chain[:, -1]
    return tip


_PINCH_TIP: Final = _index_tip(np.ones(1))[0] + (MIN_APERTURE / HAND_LENGTH_M) * _unit(_THUMB_PINCH_DIR)


def _thumb_tip_target(closure: FloatArray) -> FloatArray:
    """(n, 3) thumb tip along a slightly bowed path from the open posture to the pinch (hand lengths)."""
    c = closure[:, None]
    straight = (1 - c) * _THUMB_TIP_OPEN + c * _PINCH_TIP
    bow = 4 * c * (1 - c) * _THUMB_PATH_BOW  # the thumb stays extended: the path bulges away from its base
    out: FloatArray = straight + bow
    return out


# Tabulated aperture (scale 1, metres) against closure: monotonically decreasing, inverted by interpolation.
_C_GRID: Final = np.linspace(0.0, 1.0, 401)
_A_GRID: Final = np.linalg.norm(_thumb_tip_target(_C_GRID) - _index_tip(_C_GRID), axis=-1) * HAND_LENGTH_M
assert np.all(np.diff(_A_GRID) < 0), "hand model: aperture must fall monotonically with closure"
MAX_APERTURE: Final = float(_A_GRID[0])


def closure_from_aperture(aperture: npt.ArrayLike, scale: float = 1.0) -> FloatArray:
    """Grip closure in [0, 1] (0 wide open, 1 pinch) that gives the thumb-index ``aperture`` (metres)."""
    a = np.asarray(aperture, dtype=np.float64) / scale
    out: FloatArray = np.interp(a, _A_GRID[::-1], _C_GRID[::-1])
    return out


def aperture_range(scale: float = 1.0) -> tuple[float, float]:
    """The smallest and largest thumb-index aperture the hand model reaches, metres."""
    return float(_A_GRID[-1]) * scale, MAX_APERTURE * scale


def _thumb_chain(closure: FloatArray) -> FloatArray:
    """(n, 4, 3) thumb metacarpal base, MCP, IP and tip (hand lengths) by two-link inverse kinematics."""
    target = _thumb_tip_target(closure)
    l_mc, l_p, l_d = _SEGMENTS["thumb"]
    toward = _unit(target - _THUMB_CMC)
    # Opposition: the metacarpal turns part of the way toward the tip target, more as the grip closes.
    lam = (_OPPOSITION[0] + (_OPPOSITION[1] - _OPPOSITION[0]) * closure)[:, None]
    mc_dir = _unit((1 - lam) * _unit(_THUMB_MC_REST)[None, :] + lam * toward)
    mcp = _THUMB_CMC + l_mc * mc_dir
    to_t = target - mcp
    dist = np.linalg.norm(to_t, axis=-1)
    e = to_t / dist[:, None]
    dist = np.clip(dist, abs(l_p - l_d) + 1e-6, l_p + l_d - 1e-6)
    hint = _THUMB_BEND_HINT - np.sum(_THUMB_BEND_HINT * e, axis=-1, keepdims=True) * e
    cos_a = (l_p**2 + dist**2 - l_d**2) / (2 * l_p * dist)
    sin_a = np.sqrt(np.clip(1 - cos_a**2, 0.0, 1.0))
    ip = mcp + l_p * (cos_a[:, None] * e + sin_a[:, None] * _unit(hint))
    tip = ip + l_d * _unit(mcp + e * dist[:, None] - ip)
    cmc = np.broadcast_to(_THUMB_CMC, mcp.shape)
    return np.stack([cmc, mcp, ip, tip], axis=1)


def _local_joints(closure: FloatArray, curl: FloatArray) -> FloatArray:
    """Joints (n, 26, 3) in the wrist-origin hand frame, in hand lengths."""
    n = closure.shape[0]
    out = np.zeros((n, NUM_OPENXR_JOINTS, 3))
    index_flex = _index_flex(closure)
    for finger in FINGERS:
        mc, *phal = _SEGMENTS[finger]
        mcp = np.asarray(_MCP[finger])
        cmc = np.array([_CMC_X[finger], mcp[1] + 0.01, mcp[2] - mc])
        spread = (1 - closure) * _SPREAD_OPEN[finger] + closure * _SPREAD_CLOSED[finger]
        if finger == "index":
            flex = index_flex
        else:
            k = np.clip(curl + _CASCADE[finger], 0.0, 1.0)[:, None]
            flex = (1 - k) * index_flex + k * np.asarray(_FIST)
            spread = spread * (1 - 0.6 * k[:, 0])
        out[:, _J[f"{finger}_metacarpal"]] = cmc
        out[:, _J[f"{finger}_proximal"] : _J[f"{finger}_tip"] + 1] = _finger_chain(
            mcp, tuple(phal), spread, flex
        )
    out[:, _J["thumb_metacarpal"] : _J["thumb_tip"] + 1] = _thumb_chain(closure)
    # The wrist is the origin; the palm joint sits halfway along the middle metacarpal.
    out[:, _J["palm"]] = 0.5 * (out[:, _J["middle_metacarpal"]] + out[:, _J["middle_proximal"]])
    return out


def local_hand(aperture: npt.ArrayLike, scale: float = 1.0, curl: npt.ArrayLike = 0.3) -> FloatArray:
    """Joints in the hand frame (palm at the origin), metres: (26, 3), or (n, 26, 3) for arrays."""
    a = np.asarray(aperture, dtype=np.float64)
    k = np.asarray(curl, dtype=np.float64)
    scalar = a.ndim == 0 and k.ndim == 0
    a, k = np.broadcast_arrays(np.atleast_1d(a), np.atleast_1d(k))
    local = _local_joints(closure_from_aperture(a, scale), np.clip(k, 0.0, 1.0))
    local = (local - local[:, _J["palm"] : _J["palm"] + 1]) * (HAND_LENGTH_M * scale)
    out: FloatArray = local[0] if scalar else local
    return out


def hand_joints(
    palm: npt.ArrayLike,
    rotation: npt.ArrayLike,
    aperture: npt.ArrayLike,
    scale: float = 1.0,
    curl: npt.ArrayLike = 0.3,
) -> FloatArray:
    """World positions of the 26 OpenXR joints of a right hand.

    ``palm`` (3,) or (n, 3): the palm joint; ``rotation`` (4,) or (n, 4): unit (x, y, z, w) quaternion of
    the hand frame (see the module docstring); ``aperture`` (scalar or (n,)): thumb-index tip distance,
    metres; ``scale``: hand size (1.0 = 0.185 m hand length); ``curl`` (scalar or (n,)): middle, ring and
    little finger flexion in [0, 1]. Returns (26, 3) for a single pose, (n, 26, 3) when any argument has a
    time axis.
    """
    p = np.asarray(palm, dtype=np.float64)
    q = np.asarray(rotation, dtype=np.float64)
    a = np.asarray(aperture, dtype=np.float64)
    k = np.asarray(curl, dtype=np.float64)
    single = p.ndim == 1 and q.ndim == 1 and a.ndim == 0 and k.ndim == 0
    n = max(p.shape[0] if p.ndim == 2 else 1, q.shape[0] if q.ndim == 2 else 1, a.size, k.size)
    local = local_hand(
        np.broadcast_to(np.atleast_1d(a), (n,)), scale, np.broadcast_to(np.atleast_1d(k), (n,))
    )
    m = np.broadcast_to(quat_to_matrix(q), (n, 3, 3))
    world: FloatArray = np.einsum("nij,nkj->nki", m, local) + np.broadcast_to(p, (n, 3))[:, None, :]
    out: FloatArray = world[0] if single else world
    return out


def pinch_point_local(aperture: float, scale: float = 1.0, curl: float = 0.3) -> FloatArray:
    """Midpoint between the thumb and index tips in the hand frame (palm origin), metres, (3,).

    A grasp puts this point at the object (the fingertips on two opposite faces).
    """
    local = local_hand(aperture, scale, curl)
    out: FloatArray = 0.5 * (local[_J["thumb_tip"]] + local[_J["index_tip"]])
    return out


def _parent(i: int) -> int | None:
    name = OPENXR_JOINTS[i]
    if name == "wrist":
        return None
    if name == "palm" or name.endswith("_metacarpal"):
        return _J["wrist"]
    return i - 1


BONES: Final[tuple[tuple[int, int], ...]] = tuple(
    (p, i) for i in range(NUM_OPENXR_JOINTS) if (p := _parent(i)) is not None
)  # (parent, child) pairs of the OpenXR tree: 25 bones


def bone_lengths(joints: npt.ArrayLike) -> FloatArray:
    """Lengths (..., 25) of the (parent, child) bones in ``BONES`` for joints (..., 26, 3)."""
    j = np.asarray(joints, dtype=np.float64)
    par = [p for p, _ in BONES]
    child = [c for _, c in BONES]
    out: FloatArray = np.linalg.norm(j[..., child, :] - j[..., par, :], axis=-1)
    return out
