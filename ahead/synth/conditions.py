"""Conditions of a synthetic session beyond the paper's collection: headset rate, hand, slot layout.

The paper collected at 60 Hz, with fully tracked right hands, on one kind of layout (5-10 objects, 5-10
slots of 0.10-0.20 m on the workspace edges). A model trained on that alone learns the layout and the
rate. ``Conditions`` names one session's departures from it, and :func:`draw_conditions` draws the
broad training mix (issue 11): tracking rates of 20-120 Hz with bursts of dropped frames, rigid hands
(a hand holding a controller), 3-10 objects, slot radii of 0.04-0.25 m, and dense layouts whose slots
stand 8-15 cm apart (a tray on the table, a shelf above its far edge, a box of six 11 cm slots).
:func:`family_conditions` gives the held-out families (``participants.FAMILIES``) their own sessions.

Everything is drawn from one ``numpy.random.Generator``: a seed fixes the output.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any, Final, Literal, get_args

import numpy as np

from ahead.core.geometry import quat_to_matrix
from ahead.core.scene import Scene, Sphere
from ahead.synth.scenes import DEFAULT_RANGES, SceneRanges, _box_distance, _sample_objects, generate_scene

Layout = Literal["paper", "wide", "tray", "shelf", "box"]
LAYOUTS: Final[tuple[str, ...]] = get_args(Layout)
DENSE_LAYOUTS: Final = ("tray", "shelf", "box")
# 3-10 objects and 3-10 slots of 0.04-0.25 m on the paper's edges.
WIDE_RANGES: Final = SceneRanges(n_objects=(3, 10), n_slots=(3, 10), slot_radius=(0.04, 0.25))
_DENSE_OBJECTS: Final = SceneRanges(n_objects=(3, 10))
_TRIES: Final = 200


@dataclass(frozen=True)
class Conditions:
    """One synthetic session's headset, hand and layout; the defaults are the paper's collection."""

    rate_hz: float = 60.0
    rigid_hand: bool = False
    drop_bursts_per_s: float = 0.0
    layout: Layout = "paper"

    def __post_init__(self) -> None:
        if self.layout not in LAYOUTS:
            raise ValueError(f"layout must be one of {', '.join(LAYOUTS)}, got {self.layout!r}")
        if not 20.0 <= self.rate_hz <= 120.0:
            raise ValueError(f"rate_hz must be within 20-120 Hz, got {self.rate_hz}")
        if not self.drop_bursts_per_s >= 0:
            raise ValueError(f"drop_bursts_per_s must be >= 0, got {self.drop_bursts_per_s}")

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


PAPER: Final = Conditions()


def draw_conditions(rng: np.random.Generator) -> Conditions:
    """The broad training mix: a third of sessions at the common headset rates, the rest anywhere in
    20-120 Hz (log-uniform); a quarter with rigid hands; half with bursts of drops; layouts paper 30 %,
    wide 25 %, tray, shelf and box 15 % each."""
    if rng.random() < 0.35:
        rate = float(rng.choice([30.0, 60.0, 72.0, 90.0, 120.0]))
    else:
        rate = float(np.exp(rng.uniform(math.log(20.0), math.log(120.0))))
    layout = str(rng.choice(LAYOUTS, p=[0.30, 0.25, 0.15, 0.15, 0.15]))
    return Conditions(
        rate_hz=round(rate, 2),
        rigid_hand=bool(rng.random() < 0.25),
        drop_bursts_per_s=float(rng.uniform(0.0, 0.6)) if rng.random() < 0.5 else 0.0,
        layout=layout,  # type: ignore[arg-type]
    )


def family_conditions(family: str, rng: np.random.Generator, base: Conditions) -> Conditions:
    """A held-out family's session (``ahead.synth.participants.FAMILIES``): its layout drawn from the
    family's layouts, its rate from the family's range (else ``base``'s), a rigid hand with the family's
    probability; drop bursts as in ``base``."""
    from ahead.synth.participants import FAMILIES

    fam = FAMILIES[family]
    layout = str(fam.layouts[int(rng.integers(len(fam.layouts)))])
    rate = base.rate_hz if fam.rate_hz is None else round(float(rng.uniform(*fam.rate_hz)), 2)
    rigid = bool(rng.random() < fam.rigid_p) if fam.rigid_p > 0 else base.rigid_hand
    return Conditions(
        rate_hz=rate,
        rigid_hand=rigid,
        drop_bursts_per_s=base.drop_bursts_per_s,
        layout=layout,  # type: ignore[arg-type]
    )


def make_scene(rng: np.random.Generator, layout: Layout = "paper") -> Scene:
    """A random scene of ``layout``: ``paper`` is :func:`generate_scene` with the paper's ranges."""
    if layout == "paper":
        return generate_scene(rng, DEFAULT_RANGES)
    if layout == "wide":
        for n_slots in range(int(rng.integers(3, 10, endpoint=True)), 2, -1):
            try:  # ten 0.25 m slots do not fit on the edges: fewer, then
                return generate_scene(rng, WIDE_RANGES, n_slots=n_slots)
            except ValueError:
                continue
        return generate_scene(rng, DEFAULT_RANGES)
    for _ in range(_TRIES):
        slots = _dense_slots(rng, layout)
        scene = _objects_clear_of(rng, slots)
        if scene is not None:
            return scene
    raise ValueError(f"cannot place objects clear of a {layout} layout after {_TRIES} tries")


def _dense_slots(rng: np.random.Generator, layout: Layout) -> list[tuple[np.ndarray, float]]:
    """Slot centres and radii of a grid whose neighbours stand 8-15 cm apart."""
    if layout == "box":  # like the real packing box: six 11 cm slots, 2 x 3, a little above the table
        rows, cols = 2, 3
        spacing = float(rng.uniform(0.10, 0.125))
        radius = float(rng.uniform(0.045, min(0.06, spacing / 2)))
        height = float(rng.uniform(0.04, 0.18))
    elif layout == "tray":  # on the table, up to ten cells
        rows = int(rng.integers(2, 3, endpoint=True))
        cols = int(rng.integers(2, 10 // rows, endpoint=True)) if rows == 2 else 3
        spacing = float(rng.uniform(0.08, 0.15))
        radius = float(rng.uniform(0.04, min(0.075, spacing / 2)))
        height = radius
    else:  # shelf: one or two rows above the far edge of the table, at up to eye height
        rows, cols = int(rng.integers(1, 2, endpoint=True)), int(rng.integers(3, 5, endpoint=True))
        spacing = float(rng.uniform(0.08, 0.15))
        radius = float(rng.uniform(0.04, min(0.075, spacing / 2)))
        height = float(rng.uniform(0.12, 0.40))
    # Where the grid stands: beside the table (left or right) or beyond its far edge, grid axes turned
    # a little; rows go up for a shelf and away from the operator otherwise.
    side = str(rng.choice(["left", "right", "far"])) if layout != "shelf" else "far"
    if side == "far":
        centre = np.array([rng.uniform(-0.35, 0.35), height, rng.uniform(0.38, 0.48)])
        along = 0.0
    else:
        sign = -1.0 if side == "left" else 1.0
        centre = np.array([sign * rng.uniform(0.55, 0.70), height, rng.uniform(-0.15, 0.25)])
        along = math.pi / 2
    yaw = along + rng.uniform(-0.3, 0.3)
    u = np.array([math.cos(yaw), 0.0, -math.sin(yaw)])  # along a row
    w = np.array([0.0, 1.0, 0.0]) if layout == "shelf" else np.array([math.sin(yaw), 0.0, math.cos(yaw)])
    out = []
    for i in range(rows):
        for j in range(cols):
            c = centre + (j - (cols - 1) / 2) * spacing * u + (i - (rows - 1) / 2) * spacing * w
            out.append((c, radius))
    return out


def _objects_clear_of(rng: np.random.Generator, slots: list[tuple[np.ndarray, float]]) -> Scene | None:
    n = int(rng.integers(*_DENSE_OBJECTS.n_objects, endpoint=True))
    objects = _sample_objects(rng, _DENSE_OBJECTS, n)
    boxes = [(o.position, quat_to_matrix(o.rotation), o.size / 2) for o in objects]
    for c, r in slots:
        if any(float(_box_distance(c[None], b)[0]) < r + 0.01 for b in boxes):
            return None
    spheres: tuple[Sphere, ...] = tuple(Scene.sphere(f"slot_{i}", c, r) for i, (c, r) in enumerate(slots))
    return Scene(objects=objects, slots=spheres)


__all__ = [
    "DENSE_LAYOUTS",
    "LAYOUTS",
    "PAPER",
    "Conditions",
    "Layout",
    "draw_conditions",
    "family_conditions",
    "make_scene",
]
