"""The broad training conditions: dense layouts, rigid hands, low rates, drop bursts."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from ahead.core.geometry import quat_to_matrix
from ahead.core.hand import OPENXR_JOINTS
from ahead.core.scene import MAX_ENTITIES
from ahead.synth.conditions import LAYOUTS, Conditions, draw_conditions, make_scene
from ahead.synth.operator import SyntheticOperator
from ahead.synth.participants import participant
from ahead.synth.scenes import _box_distance


@pytest.mark.parametrize("layout", LAYOUTS)
def test_every_layout_makes_valid_scenes(layout: str) -> None:
    rng = np.random.default_rng(4)
    for _ in range(15):
        scene = make_scene(rng, layout)  # type: ignore[arg-type]
        assert 3 <= len(scene.objects) <= MAX_ENTITIES and 1 <= len(scene.slots) <= MAX_ENTITIES
        for a, b in itertools.combinations(scene.slots, 2):  # slots never overlap
            assert np.linalg.norm(a.centre - b.centre) >= a.radius + b.radius - 1e-9
        for s in scene.slots:  # and never reach into an object
            for o in scene.objects:
                box = (o.position, quat_to_matrix(o.rotation), o.size / 2)
                assert _box_distance(s.centre[None], box)[0] >= s.radius - 1e-9


@pytest.mark.parametrize("layout", ["tray", "shelf", "box"])
def test_dense_layouts_put_neighbouring_slots_8_to_15_cm_apart(layout: str) -> None:
    rng = np.random.default_rng(1)
    for _ in range(10):
        slots = make_scene(rng, layout).slots  # type: ignore[arg-type]
        c = np.array([s.centre for s in slots])
        d = np.linalg.norm(c[:, None] - c[None], axis=-1) + np.eye(len(c)) * 9
        assert d.min(axis=1).min() >= 0.08 - 1e-9 and d.min(axis=1).max() <= 0.15 + 1e-9
        assert all(0.04 - 1e-9 <= s.radius <= 0.075 for s in slots)


def test_the_broad_mix_covers_rates_hands_and_layouts() -> None:
    rng = np.random.default_rng(0)
    drawn = [draw_conditions(rng) for _ in range(400)]
    rates = np.array([c.rate_hz for c in drawn])
    assert rates.min() < 25 and rates.max() > 110
    assert 0.15 < np.mean([c.rigid_hand for c in drawn]) < 0.35
    assert {c.layout for c in drawn} == set(LAYOUTS)
    with pytest.raises(ValueError, match="rate_hz"):
        Conditions(rate_hz=10)
    with pytest.raises(ValueError, match="layout"):
        Conditions(layout="ring")  # type: ignore[arg-type]


def test_a_rigid_hand_keeps_its_shape_and_low_rates_and_bursts_thin_the_frames() -> None:
    scene = make_scene(np.random.default_rng(2), "paper")
    obj, slot = scene.object_ids[0], scene.slot_ids[0]
    person = participant("broad:3")
    tracked = SyntheticOperator(person, seed=5).trial(scene, obj, slot, t0=1.0)
    rigid = SyntheticOperator(person, seed=5, rigid_hand=True).trial(scene, obj, slot, t0=1.0)
    thumb, index = OPENXR_JOINTS.index("thumb_tip"), OPENXR_JOINTS.index("index_tip")

    def aperture(m: object) -> np.ndarray:
        j = m.joints  # type: ignore[attr-defined]
        return np.linalg.norm(j[:, thumb] - j[:, index], axis=-1)

    assert np.std(aperture(tracked)) > 0.01  # the grip opens and closes
    assert np.std(aperture(rigid)) < 0.004  # only tracking noise is left
    slow = SyntheticOperator(person, rate_hz=20.0, seed=5).trial(scene, obj, slot, t0=1.0)
    assert 15 < len(slow.times) / (slow.times[-1] - slow.times[0]) < 21
    bursty = SyntheticOperator(person, seed=5, drop_bursts_per_s=3.0).trial(scene, obj, slot, t0=1.0)
    assert np.diff(bursty.times).max() > 2.5 / 60


def test_broad_participants_are_their_own_population() -> None:
    a, b = participant("broad:7"), participant("random:7")
    assert a != b and a.id == "broad:7"
    heads = [participant(f"broad:{k}").head_gain for k in range(200)]
    assert max(heads) > 0.9  # some heads point straight at the target, as people's do
