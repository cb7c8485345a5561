"""Synthetic participants: the per-person parameters of the operator model (``ahead.synth.operator``).

The paper's dataset has five right-handed participants (3 male, 2 female, III-B). ``PARTICIPANTS``
holds five clearly distinct synthetic people with the same mix, and ``random_participant`` draws new
ones from population ranges that cover and exceed them, for training on many more "people" than five.
Every field is a per-person mean; the operator model adds trial-to-trial variability around it. See
``docs/operator.md`` for the model and the motor-control findings behind each parameter.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Participant:
    id: str
    speed: float  # movement-time scale (1.0 = average; < 1 faster)
    curvature: float  # lateral/vertical bow of reaches, metres of bow per metre of path (~0.05-0.2)
    transport_curvature: float  # the same for transports (larger: transport paths vary more)
    head_lead_s: float  # how long the head starts turning toward a new target before the hand moves
    head_gain: float  # fraction of the gaze shift the head takes (0.3-0.8); the eyes do the rest
    hesitation_rate: float  # probability per reach of first heading toward a distractor near the target
    correction_rate: float  # probability per movement of a late corrective sub-movement
    reaction_s: float  # mean delay from the start cue to movement onset
    hand_scale: float  # hand size (0.9-1.1; 1.0 = 0.185 m hand length)
    tremor_m: float  # physiological tremor amplitude (8-12 Hz), metres
    tracking_noise_m: float  # headset joint tracking noise SD, metres
    dropout_rate: float  # probability per second of a short hand-tracking dropout
    lift_m: float  # how high the held object is lifted over the straight transport path
    # --- what else the model needs
    transport_speed: float = 1.0  # movement-time scale of transports relative to reaches
    overshoot_rate: float = 0.2  # probability per transport of overshooting the slot and coming back
    mt_variability: float = 0.12  # trial-to-trial log-SD of movement times
    peak_velocity_time: float = 0.45  # fraction of a sub-movement at which the hand speed peaks
    aperture_margin_m: float = 0.03  # peak grip aperture minus the grasped width
    aperture_peak_time: float = 0.65  # fraction of the reach at which the grip aperture peaks
    grasp_pitch_deg: float = 50.0  # fingers pointing this far below horizontal at the grasp
    grip_tilt_deg: float = 10.0  # the thumb end of the grip axis this far above the index end at a grasp
    object_yaw_weight: float = 0.75  # how far the hand yaw follows the object's faces (vs. the arm)
    grip_curl: float = 0.3  # middle/ring/little finger curl while holding (0: whole-hand grasp)
    grasp_dwell_s: float = 0.3  # from the grasp event to the start of the transport
    settle_s: float = 0.35  # from arriving at the slot to the release
    gaze_to_slot_s: float = 0.0  # when the gaze leaves the object for the slot, relative to the grasp
    scan_rate: float = 0.2  # probability of first glancing at another object (visual search)
    eye_height_m: float = 0.47  # eyes above the table with the head in its neutral posture
    seat_z_m: float = -0.65  # where the eyes are along z (the operator at the near edge)
    lean_gain: float = 0.7  # fraction of a reach beyond comfortable arm's length the trunk takes
    rest_height_m: float = 0.2  # palm height above the table at rest
    # --- realism traits of real people (FACTS.md "Real people"; docs/operator.md "Realism traits").
    # All 0 (off) for p1-p5, lab1 and random: people, whose trials stay what they were.
    release_height_m: float = 0.0  # drop release: the held item's centre this far above the slot centre
    release_beside_m: float = 0.0  # ... and a mean this far beside it; the item drops and settles in
    hold_offset_m: float = 0.0  # the held item sits this far ahead of the palm (a controller's grip)
    head_aim: float = 0.0  # the head also takes this fraction of the rest of each gaze shift (1: points)
    homing_m: float = 0.0  # the last this-many metres of a reach or carry: slow and corrective (Woodworth)
    mind_change_rate: float = 0.0  # per reach and per carry: first heading for another candidate
    hover_rate: float = 0.0  # per reach and per carry: hovering between the target and a near candidate


# Five distinct people (3 male, 2 female hands, as in the paper). Means of the synthetic trial
# durations (start cue to release) are in docs/operator.md; together they average ~3.7 s (III-B.2).
PARTICIPANTS: dict[str, Participant] = {
    # Fast and direct: short reaction, straight quick reaches, few corrections, early release.
    "p1": Participant(
        id="p1",
        speed=0.85,
        curvature=0.05,
        transport_curvature=0.10,
        head_lead_s=0.30,
        head_gain=0.55,
        hesitation_rate=0.04,
        correction_rate=0.10,
        reaction_s=0.45,
        hand_scale=1.05,
        tremor_m=0.0006,
        tracking_noise_m=0.0020,
        dropout_rate=0.02,
        lift_m=0.06,
        transport_speed=0.95,
        overshoot_rate=0.15,
        mt_variability=0.08,
        peak_velocity_time=0.47,
        aperture_margin_m=0.025,
        aperture_peak_time=0.62,
        grasp_pitch_deg=45.0,
        grip_tilt_deg=8.0,
        object_yaw_weight=0.7,
        grip_curl=0.2,
        grasp_dwell_s=0.22,
        settle_s=0.28,
        gaze_to_slot_s=-0.05,
        scan_rate=0.10,
        eye_height_m=0.50,
        seat_z_m=-0.62,
        lean_gain=0.75,
        rest_height_m=0.18,
    ),
    # Slow and careful: long reaction, slow movements with many corrections, wide safety margin.
    "p2": Participant(
        id="p2",
        speed=1.3,
        curvature=0.10,
        transport_curvature=0.16,
        head_lead_s=0.50,
        head_gain=0.50,
        hesitation_rate=0.08,
        correction_rate=0.40,
        reaction_s=0.85,
        hand_scale=0.93,
        tremor_m=0.0008,
        tracking_noise_m=0.0025,
        dropout_rate=0.03,
        lift_m=0.10,
        transport_speed=1.05,
        overshoot_rate=0.12,
        mt_variability=0.10,
        peak_velocity_time=0.40,
        aperture_margin_m=0.035,
        aperture_peak_time=0.60,
        grasp_pitch_deg=55.0,
        grip_tilt_deg=12.0,
        object_yaw_weight=0.85,
        grip_curl=0.35,
        grasp_dwell_s=0.40,
        settle_s=0.55,
        gaze_to_slot_s=0.10,
        scan_rate=0.20,
        eye_height_m=0.42,
        seat_z_m=-0.68,
        lean_gain=0.60,
        rest_height_m=0.20,
    ),
    # Head-leading: turns the head early and far toward each target, and looks ahead to the slot.
    "p3": Participant(
        id="p3",
        speed=1.0,
        curvature=0.08,
        transport_curvature=0.14,
        head_lead_s=0.75,
        head_gain=0.80,
        hesitation_rate=0.06,
        correction_rate=0.20,
        reaction_s=0.95,
        hand_scale=1.0,
        tremor_m=0.0007,
        tracking_noise_m=0.0022,
        dropout_rate=0.03,
        lift_m=0.08,
        transport_speed=1.0,
        overshoot_rate=0.20,
        mt_variability=0.10,
        peak_velocity_time=0.45,
        aperture_margin_m=0.030,
        aperture_peak_time=0.66,
        grasp_pitch_deg=50.0,
        grip_tilt_deg=10.0,
        object_yaw_weight=0.75,
        grip_curl=0.30,
        grasp_dwell_s=0.30,
        settle_s=0.35,
        gaze_to_slot_s=-0.15,
        scan_rate=0.15,
        eye_height_m=0.52,
        seat_z_m=-0.64,
        lean_gain=0.80,
        rest_height_m=0.22,
    ),
    # Hesitant: often heads for a neighbouring object first, curved paths, many corrections, searches.
    "p4": Participant(
        id="p4",
        speed=1.1,
        curvature=0.15,
        transport_curvature=0.22,
        head_lead_s=0.35,
        head_gain=0.40,
        hesitation_rate=0.35,
        correction_rate=0.30,
        reaction_s=0.75,
        hand_scale=0.90,
        tremor_m=0.0010,
        tracking_noise_m=0.0025,
        dropout_rate=0.04,
        lift_m=0.07,
        transport_speed=1.1,
        overshoot_rate=0.30,
        mt_variability=0.15,
        peak_velocity_time=0.43,
        aperture_margin_m=0.030,
        aperture_peak_time=0.68,
        grasp_pitch_deg=52.0,
        grip_tilt_deg=6.0,
        object_yaw_weight=0.8,
        grip_curl=0.25,
        grasp_dwell_s=0.35,
        settle_s=0.45,
        gaze_to_slot_s=0.05,
        scan_rate=0.35,
        eye_height_m=0.45,
        seat_z_m=-0.66,
        lean_gain=0.65,
        rest_height_m=0.17,
    ),
    # Noisy tracking, large hand: jittery joints, frequent dropouts, strong tremor, little head motion.
    "p5": Participant(
        id="p5",
        speed=0.95,
        curvature=0.09,
        transport_curvature=0.18,
        head_lead_s=0.25,
        head_gain=0.30,
        hesitation_rate=0.08,
        correction_rate=0.20,
        reaction_s=0.60,
        hand_scale=1.10,
        tremor_m=0.0015,
        tracking_noise_m=0.0050,
        dropout_rate=0.25,
        lift_m=0.12,
        transport_speed=0.9,
        overshoot_rate=0.25,
        mt_variability=0.12,
        peak_velocity_time=0.46,
        aperture_margin_m=0.040,
        aperture_peak_time=0.70,
        grasp_pitch_deg=40.0,
        grip_tilt_deg=15.0,
        object_yaw_weight=0.65,
        grip_curl=0.45,
        grasp_dwell_s=0.25,
        settle_s=0.30,
        gaze_to_slot_s=0.20,
        scan_rate=0.20,
        eye_height_m=0.55,
        seat_z_m=-0.70,
        lean_gain=0.70,
        rest_height_m=0.24,
    ),
}

# Population ranges for random participants (uniform unless noted): they cover p1-p5 and go beyond.
POPULATION: dict[str, tuple[float, float]] = {
    "speed": (0.7, 1.5),  # log-uniform
    "curvature": (0.02, 0.22),
    "transport_curvature": (0.06, 0.30),
    "head_lead_s": (0.15, 0.90),
    "head_gain": (0.25, 0.85),
    "hesitation_rate": (0.0, 0.40),
    "correction_rate": (0.05, 0.50),
    "reaction_s": (0.35, 1.10),
    "hand_scale": (0.88, 1.12),
    "tremor_m": (0.0003, 0.0020),
    "tracking_noise_m": (0.0010, 0.0060),
    "dropout_rate": (0.0, 0.30),
    "lift_m": (0.04, 0.15),
    "transport_speed": (0.85, 1.15),
    "overshoot_rate": (0.05, 0.35),
    "mt_variability": (0.06, 0.18),
    "peak_velocity_time": (0.38, 0.50),
    "aperture_margin_m": (0.018, 0.045),
    "aperture_peak_time": (0.58, 0.74),
    "grasp_pitch_deg": (35.0, 62.0),
    "grip_tilt_deg": (0.0, 22.0),
    "object_yaw_weight": (0.55, 0.95),
    "grip_curl": (0.1, 0.55),
    "grasp_dwell_s": (0.15, 0.45),
    "settle_s": (0.15, 0.65),
    "gaze_to_slot_s": (-0.25, 0.25),
    "scan_rate": (0.05, 0.40),
    "eye_height_m": (0.40, 0.56),
    "seat_z_m": (-0.72, -0.60),
    "lean_gain": (0.5, 0.9),
    "rest_height_m": (0.15, 0.26),
}
_LOG_UNIFORM = frozenset({"speed"})

# A wider population for training (``broad:<seed>``): people unlike p1-p5 and the ``random:`` ones, so
# that a model trained on it has seen weak and strong head lead (including heads that point straight at
# the target, as real people's do: FACTS.md), fast and slow, hesitant and noisy operators, and short and
# long reaches. ``random:<seed>`` keeps POPULATION, so held-out ``random:`` people stay unlike training.
BROAD_POPULATION: dict[str, tuple[float, float]] = {
    **POPULATION,
    "speed": (0.6, 1.8),
    "curvature": (0.0, 0.28),
    "transport_curvature": (0.04, 0.36),
    "head_lead_s": (0.0, 1.1),
    "head_gain": (0.15, 1.0),
    "hesitation_rate": (0.0, 0.5),
    "correction_rate": (0.0, 0.6),
    "reaction_s": (0.25, 1.3),
    "hand_scale": (0.82, 1.18),
    "tremor_m": (0.0002, 0.0030),
    "tracking_noise_m": (0.0008, 0.0090),
    "dropout_rate": (0.0, 0.5),
    "overshoot_rate": (0.0, 0.45),
    "gaze_to_slot_s": (-0.45, 0.35),
    "scan_rate": (0.0, 0.5),
    "eye_height_m": (0.36, 0.60),
    "seat_z_m": (-0.82, -0.52),
    "lean_gain": (0.35, 0.95),
    "rest_height_m": (0.10, 0.32),
}


# Stand-ins for a lab's own operators in the fine-tuning experiment (docs/model.md "Fine-tuning"):
# people outside the training population's ranges (BROAD_POPULATION), with a habit a person-specific
# model can learn. lab1 looks where it is going long before and with its whole head (head lead 1.4 s,
# gain 1.0: real people's head points at the item, FACTS.md), moves slowly, and often starts toward a
# neighbour first (hesitation 0.6): for lab1 the head is right where the hand's first heading is not.
STAND_INS: dict[str, Participant] = {
    "lab1": Participant(
        id="lab1",
        speed=2.1,
        curvature=0.3,
        transport_curvature=0.4,
        head_lead_s=1.4,
        head_gain=1.0,
        hesitation_rate=0.6,
        correction_rate=0.5,
        reaction_s=0.7,
        hand_scale=0.86,
        tremor_m=0.001,
        tracking_noise_m=0.004,
        dropout_rate=0.1,
        lift_m=0.12,
        transport_speed=1.2,
        overshoot_rate=0.3,
        gaze_to_slot_s=-0.6,
        scan_rate=0.05,
        eye_height_m=0.58,
        seat_z_m=-0.75,
    ),
}


def random_participant(
    rng: np.random.Generator, id: str = "random", population: dict[str, tuple[float, float]] | None = None
) -> Participant:
    """A new person drawn from ``population`` (default ``POPULATION``; every parameter independently)."""
    values: dict[str, float] = {}
    for name, (lo, hi) in (population or POPULATION).items():
        if name in _LOG_UNIFORM:
            values[name] = float(np.exp(rng.uniform(np.log(lo), np.log(hi))))
        else:
            values[name] = float(rng.uniform(lo, hi))
    return Participant(id=id, **values)


# The realism traits (docs/operator.md "Realism traits"), each a group of fields switched on together.
TRAITS: dict[str, tuple[str, ...]] = {
    "drop": ("release_height_m", "release_beside_m"),
    "hold": ("hold_offset_m",),
    "aim": ("head_aim",),
    "homing": ("homing_m",),
    "mind": ("mind_change_rate",),
    "hover": ("hover_rate",),
}
# Moderate ranges for the training population: BROAD_NONE of broad people have none of the traits, the
# others each trait group with probability BROAD_TRAIT_P (drawn from their own stream, so broad:<seed>'s
# other parameters are what they were before the traits existed).
BROAD_TRAITS: dict[str, tuple[float, float]] = {
    "release_height_m": (0.01, 0.06),
    "release_beside_m": (0.01, 0.05),
    "hold_offset_m": (0.01, 0.05),
    "head_aim": (0.1, 0.7),
    "homing_m": (0.04, 0.12),
    "mind_change_rate": (0.02, 0.15),
    "hover_rate": (0.02, 0.15),
}
BROAD_NONE = 0.25
BROAD_TRAIT_P = 0.5


@dataclass(frozen=True)
class Family:
    """A held-out family of people (``<name>:<seed>``): a base person from ``POPULATION`` (the
    ``random:`` ranges, unlike training) with realism traits at strong values (``traits``, uniform
    ranges, beyond ``BROAD_TRAITS`` where sensible), and the session conditions ``ahead dataset
    generate`` gives it (``ahead.synth.conditions.family_conditions``)."""

    tag: int  # its own seed stream: never that of random:<seed> or broad:<seed>
    traits: dict[str, tuple[float, float]]
    layouts: tuple[str, ...] = ("paper",)  # one drawn per session
    rate_hz: tuple[float, float] | None = None  # uniform per session; None: the dataset's rate
    rigid_p: float = 0.0  # probability per session of a rigid hand (a held controller)
    about: str = ""
    extra: dict[str, tuple[float, float]] = field(default_factory=dict)  # base parameters it redraws


_DROP = {"release_height_m": (0.015, 0.04), "release_beside_m": (0.01, 0.035), "homing_m": (0.08, 0.16)}
FAMILIES: dict[str, Family] = {
    "drop": Family(0xD40, _DROP, about="releases above and beside the slot"),
    "controller": Family(
        0xC07,
        {**_DROP, "release_beside_m": (0.005, 0.03), "hold_offset_m": (0.015, 0.035), "head_aim": (0.3, 0.7)},
        layouts=("paper", "box"),
        rate_hz=(20.0, 30.0),
        rigid_p=1.0,
        about="a hand-held controller: rigid hand at 20-30 Hz, the item ahead of the palm, drop releases",
    ),
    "packing": Family(
        0x9AC,
        {**_DROP, "hold_offset_m": (0.0, 0.02), "head_aim": (0.3, 0.7)},
        layouts=("box", "tray"),
        about="box and tray layouts of tight cells, drop releases (the real packing recordings)",
    ),
    "mind": Family(0x3D1, {"mind_change_rate": (0.5, 0.8)}, about="frequent changes of mind mid-movement"),
    "hesitant": Family(
        0x4E5,
        {"hover_rate": (0.5, 0.8)},
        layouts=("paper", "tray", "box", "shelf"),
        about="frequent hovering between two near candidates, objects and slots",
        extra={"hesitation_rate": (0.3, 0.6)},
    ),
    "gaze": Family(
        0x6A2,
        {"head_aim": (0.85, 1.0)},
        about="the head points at each target and leads to the destination early",
        extra={"head_lead_s": (0.6, 1.1), "gaze_to_slot_s": (-0.45, -0.2)},
    ),
    "realistic": Family(
        0x4EA,
        {
            **_DROP,
            "hold_offset_m": (0.0, 0.03),
            "head_aim": (0.3, 0.8),
            "mind_change_rate": (0.1, 0.3),
            "hover_rate": (0.1, 0.3),
        },
        layouts=("paper", "wide", "box", "tray", "shelf"),
        rigid_p=0.5,
        about="all the traits together, on every layout, half with a controller",
    ),
}


def broad_traits(seed: int) -> dict[str, float]:
    """The realism traits of ``broad:<seed>`` (empty for the BROAD_NONE share without any)."""
    rng = np.random.default_rng([seed, 0xB40AD, 0x7EA17])
    if rng.random() < BROAD_NONE:
        return {}
    out: dict[str, float] = {}
    for fields in TRAITS.values():
        on = rng.random() < BROAD_TRAIT_P
        for name in fields:
            value = float(rng.uniform(*BROAD_TRAITS[name]))
            if on:
                out[name] = value
    return out


def family_participant(family: str, seed: int) -> Participant:
    """``<family>:<seed>``: a base person from POPULATION, then the family's parameters."""
    fam = FAMILIES[family]
    rng = np.random.default_rng([seed, 0xFA311, fam.tag])
    base = random_participant(rng, id=f"{family}:{seed}", population=POPULATION)
    ranges = {**fam.extra, **fam.traits}
    values: dict[str, Any] = {name: float(rng.uniform(lo, hi)) for name, (lo, hi) in ranges.items()}
    return replace(base, **values)


def family_of(name: str) -> str | None:
    """The held-out family of a participant name (``"drop:3"`` -> ``"drop"``), or None."""
    kind, sep, seed = name.partition(":")
    return kind if sep and kind in FAMILIES and seed.isdigit() else None


_RANDOM = re.compile(r"^(random|broad):(\d+)$")


def participant(name: str) -> Participant:
    """``"p1"``..``"p5"``, a stand-in (``"lab1"``), ``"random:<seed>"`` for a reproducible draw from the
    population, ``"broad:<seed>"`` for one from the wider training population (``BROAD_POPULATION``,
    with realism traits), or ``"<family>:<seed>"`` for a held-out family's person (``FAMILIES``)."""
    if name in PARTICIPANTS:
        return PARTICIPANTS[name]
    if name in STAND_INS:
        return STAND_INS[name]
    m = _RANDOM.match(name)
    if m:
        # The two populations get different streams: broad:7 is not random:7 with wider ranges.
        seed = int(m.group(2)) if m.group(1) == "random" else [int(m.group(2)), 0xB40AD]
        population = POPULATION if m.group(1) == "random" else BROAD_POPULATION
        person = random_participant(np.random.default_rng(seed), id=name, population=population)
        if m.group(1) == "random":
            return person
        traits: dict[str, Any] = broad_traits(int(m.group(2)))
        return replace(person, **traits)
    family = family_of(name)
    if family is not None:
        return family_participant(family, int(name.partition(":")[2]))
    families = [f"{f}:<seed>" for f in FAMILIES]
    valid = ", ".join([*PARTICIPANTS, *STAND_INS, "random:<seed>", "broad:<seed>", *families])
    raise ValueError(f"unknown participant {name!r}; valid names are {valid}")
