"""Realism traits of real people (FACTS.md "Real people") and the held-out families that carry them.

Every trait is off for p1-p5, lab1 and ``random:`` people: their trials are bit-for-bit what they were
before the traits existed (the digests below were taken from the code before the change).
"""

from __future__ import annotations

import hashlib
from dataclasses import fields, replace
from pathlib import Path

import numpy as np
import pytest

from ahead.core.geometry import rotate
from ahead.core.hand import PALM
from ahead.core.scene import Scene, Sphere
from ahead.data.commands import _participants
from ahead.data.dataset import generate_dataset
from ahead.synth._common import unit
from ahead.synth.conditions import Conditions, family_conditions, make_scene
from ahead.synth.operator import HESITATION_RADIUS_M, SyntheticOperator, TrialMotion
from ahead.synth.participants import (
    BROAD_POPULATION,
    FAMILIES,
    PARTICIPANTS,
    STAND_INS,
    TRAITS,
    Participant,
    family_of,
    participant,
    random_participant,
)

TRAIT_FIELDS = [name for group in TRAITS.values() for name in group]
Z = np.array([0.0, 0.0, 1.0])


def _digest(pid: str, layout: str, seed: int, rigid: bool, rate: float) -> str:
    """A digest of four trials (natural, dwell, ui, natural) and the rests between them."""
    scene = make_scene(np.random.default_rng(seed), layout)  # type: ignore[arg-type]
    op = SyntheticOperator(
        participant(pid), seed=seed, rigid_hand=rigid, rate_hz=rate, drop_bursts_per_s=0.3 if rigid else 0.0
    )
    h = hashlib.sha256()
    t0 = 10.0
    for k, itf in enumerate(("natural", "dwell", "ui", "natural")):
        obj = scene.object_ids[k % len(scene.object_ids)]
        slot = scene.slot_ids[(2 * k + 1) % len(scene.slot_ids)]
        m = op.trial(scene, obj, slot, t0=t0, interface=itf)  # type: ignore[arg-type]
        for a in (
            m.times,
            m.joints,
            m.tracked.astype(float),
            m.head_position,
            m.head_rotation,
            m.object_position,
        ):
            h.update(np.round(np.asarray(a, dtype=np.float64), 9).tobytes())
        h.update(repr([(e.kind, round(e.t, 9), e.object_id, e.slot_id) for e in m.events]).encode())
        h.update(repr([(s.target, s.id, s.action, round(s.t, 9)) for s in m.selects]).encode())
        idle = op.rest(float(m.t_release), 2.0)
        h.update(np.round(idle.joints, 9).tobytes())
        h.update(np.round(idle.head_rotation, 9).tobytes())
        t0 = float(idle.times[-1]) + 1.0
    return h.hexdigest()[:16]


@pytest.mark.parametrize(
    ("pid", "layout", "seed", "rigid", "rate", "expected"),
    [
        ("p1", "paper", 3, False, 60.0, "9812f3b1631b9c04"),
        ("p4", "box", 4, False, 60.0, "7a9dcba318b27e44"),
        ("lab1", "tray", 5, False, 60.0, "4c63994a09d2b0ec"),
        ("random:5101", "paper", 6, False, 60.0, "79550bb3f596f765"),
        ("random:5101", "box", 7, True, 25.0, "0aa8a3c36168e379"),
    ],
)
def test_people_without_the_traits_move_exactly_as_before(
    pid: str, layout: str, seed: int, rigid: bool, rate: float, expected: str
) -> None:
    assert _digest(pid, layout, seed, rigid, rate) == expected


def test_the_traits_are_off_for_p1_to_p5_lab1_and_random_people() -> None:
    people = [*PARTICIPANTS.values(), *STAND_INS.values(), *(participant(f"random:{k}") for k in range(20))]
    for person in people:
        assert all(getattr(person, name) == 0.0 for name in TRAIT_FIELDS), person.id


def test_broad_people_get_moderate_traits_and_a_share_none() -> None:
    people = [participant(f"broad:{k}") for k in range(200)]
    none = sum(all(getattr(p, n) == 0.0 for n in TRAIT_FIELDS) for p in people)
    assert 0.2 * 200 < none < 0.45 * 200  # a quarter without any, and some with none drawn on
    for name in TRAIT_FIELDS:
        assert sum(getattr(p, name) > 0 for p in people) > 40, name
    assert max(p.release_beside_m for p in people) <= 0.05
    assert max(p.mind_change_rate for p in people) <= 0.15
    # The other parameters are the draw they were before the traits existed.
    before = random_participant(
        np.random.default_rng([7, 0xB40AD]), id="broad:7", population=BROAD_POPULATION
    )
    now = participant("broad:7")
    assert replace(now, **{n: 0.0 for n in TRAIT_FIELDS}) == before


def test_family_names_parse_with_ranges_and_draw_their_own_people() -> None:
    assert _participants("drop:1-3,packing:2,random:4") == [
        "drop:1",
        "drop:2",
        "drop:3",
        "packing:2",
        "random:4",
    ]
    assert family_of("controller:12") == "controller" and family_of("random:3") is None
    assert family_of("nope:3") is None
    for fam in FAMILIES:
        person = participant(f"{fam}:5")
        assert person.id == f"{fam}:5"
        base = {f.name for f in fields(Participant)} - set(TRAIT_FIELDS) - {"id"}
        # Never the stream of random:5 or broad:5.
        for other in (participant("random:5"), participant("broad:5")):
            assert any(getattr(person, n) != getattr(other, n) for n in base)
        for name, (lo, hi) in FAMILIES[fam].traits.items():
            assert lo <= getattr(person, name) <= hi
    with pytest.raises(ValueError, match="drop:<seed>"):
        participant("dorp:1")


def test_family_conditions() -> None:
    rng = np.random.default_rng(0)
    for _ in range(20):
        c = family_conditions("controller", rng, Conditions())
        assert c.rigid_hand and 20.0 <= c.rate_hz <= 30.0
        assert family_conditions("packing", rng, Conditions()).layout in ("box", "tray")
        assert family_conditions("mind", rng, Conditions(rate_hz=72.0)).rate_hz == 72.0


def test_dataset_generate_gives_families_their_conditions(tmp_path: Path) -> None:
    manifest = generate_dataset(
        tmp_path / "d",
        participants=["controller:1", "packing:1"],
        scenes=2,
        trials=1,
        workers=1,
        progress=False,
    )
    rows = {e["participant"]: e for e in manifest["episodes"]}
    controller = [e for e in manifest["episodes"] if e["participant"] == "controller:1"]
    assert all(e["conditions"]["rigid_hand"] and 20 <= e["conditions"]["rate_hz"] <= 30 for e in controller)
    assert rows["packing:1"]["conditions"]["layout"] in ("box", "tray")


def _trials(person: Participant | str, layout: str, n: int, seed: int) -> list[tuple[Scene, TrialMotion]]:
    p = participant(person) if isinstance(person, str) else person
    out = []
    for k in range(n):
        scene = make_scene(np.random.default_rng(seed + k), layout)  # type: ignore[arg-type]
        op = SyntheticOperator(p, seed=seed + k)
        out.append((scene, op.trial(scene, scene.object_ids[k % 3], scene.slot_ids[k % 3], t0=10.0)))
    return out


def _slot(scene: Scene, slot_id: str) -> Sphere:
    return next(s for s in scene.slots if s.id == slot_id)


def test_a_drop_release_is_above_and_beside_and_the_item_settles_in_the_target() -> None:
    distances = []
    for k in range(1, 5):
        for scene, m in _trials(f"drop:{k}", "box", 3, 40 + 10 * k):
            slot = _slot(scene, m.slot_id)
            distances.append(float(np.linalg.norm(m.joints[-1, PALM] - slot.centre)))
            assert m.object_rest is not None
            assert np.linalg.norm(m.object_rest - slot.centre) <= slot.radius  # it settles in the slot
            assert m.object_position[-1][1] > slot.centre[1]  # released above it
            kinds = [e.kind for e in m.events]
            assert kinds == ["grasp", "slot_entry", "release"]
            grasp, entry, release = m.events
            assert grasp.t < entry.t <= release.t and entry.slot_id == m.slot_id
    assert 0.08 <= float(np.median(distances)) <= 0.20


def test_the_held_item_sits_ahead_of_the_palm() -> None:
    base = replace(participant("random:3"), rest_height_m=0.2)
    gap = {}
    for hold in (0.0, 0.05):
        ds = []
        for _, m in _trials(replace(base, hold_offset_m=hold), "paper", 4, 70):
            i = int(np.searchsorted(m.times, m.t_grasp))
            ds.append(float(np.linalg.norm(m.object_position[i] - m.joints[i, PALM])))
        gap[hold] = float(np.mean(ds))
    assert 0.03 < gap[0.05] - gap[0.0] < 0.07


def test_a_change_of_mind_first_heads_for_another_candidate() -> None:
    person = replace(participant("random:8"), mind_change_rate=1.0, hesitation_rate=0.0)
    far = toward_other = 0
    for scene, m in _trials(person, "paper", 8, 90):
        assert m.changed_mind_toward is not None and m.changed_mind_toward != m.object_id
        assert m.slot_changed_mind_toward is not None and m.slot_changed_mind_toward != m.slot_id
        objects = {o.id: o.position for o in scene.objects}
        target, other = objects[m.object_id], objects[m.changed_mind_toward]
        far += np.linalg.norm((other - target)[[0, 2]]) > HESITATION_RADIUS_M
        # Early in the reach the hand heads for the other object rather than the target.
        palm = m.joints[:, PALM]
        i0 = int(np.searchsorted(m.times, m.t_move))
        i1 = int(np.searchsorted(m.times, m.t_move + 0.25 * (m.t_grasp - m.t_move)))
        step = unit(palm[i1] - palm[i0])
        toward_other += step @ unit(other - palm[i0]) > step @ unit(target - palm[i0])
    assert toward_other >= 6
    assert far > 0  # not only neighbours


def test_hesitation_hovers_between_two_near_slots() -> None:
    person = replace(participant("random:9"), hover_rate=1.0, hesitation_rate=0.0)
    for scene, m in _trials(person, "tray", 4, 120):
        assert m.slot_hovered_toward is not None
        slot, near = _slot(scene, m.slot_id), _slot(scene, m.slot_hovered_toward)
        assert np.linalg.norm(near.centre - slot.centre) <= HESITATION_RADIUS_M
        # During the carry the held item passes over the point between the two cells.
        i = int(np.searchsorted(m.times, m.t_grasp))
        mid = 0.5 * (slot.centre + near.centre)
        gap = np.linalg.norm((m.object_position[i:] - mid)[:, [0, 2]], axis=1).min()
        assert gap < 0.4 * float(np.linalg.norm(near.centre - slot.centre)) + 0.02
        assert m.events[1].slot_id == m.slot_id


def test_the_last_part_of_a_carry_is_slow_with_homing() -> None:
    base = participant("random:11")

    def last_10cm_s(person: Participant) -> float:
        spans = []
        for _, m in _trials(person, "paper", 5, 150):
            palm, i = m.joints[:, PALM], int(np.searchsorted(m.times, m.t_grasp))
            far = np.linalg.norm(palm[i:] - palm[-1], axis=1) > 0.10
            spans.append(float(m.times[-1] - m.times[i + int(np.flatnonzero(far)[-1])]))
        return float(np.median(spans))

    assert last_10cm_s(replace(base, homing_m=0.15)) > last_10cm_s(base) + 0.1


def test_the_gaze_family_points_the_head_at_the_destination() -> None:
    def head_angle(people: list[str]) -> float:
        out = []
        for k, pid in enumerate(people):
            for scene, m in _trials(pid, "paper", 2, 200 + 5 * k):
                to = _slot(scene, m.slot_id).centre - m.head_position[-1]
                fwd = rotate(m.head_rotation[-1], Z)
                out.append(float(np.degrees(np.arccos(fwd @ to / np.linalg.norm(to)))))
        return float(np.median(out))

    assert (
        head_angle([f"gaze:{k}" for k in range(1, 5)])
        < 12.0
        < head_angle([f"random:{k}" for k in range(1, 5)])
    )
