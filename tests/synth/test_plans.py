"""Trial plans: the palm reaches the grasp and the slot, the times are in order, the UI's selects."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ahead.core.scene import Scene
from ahead.scene_io import load_scene
from ahead.synth.gaze import body
from ahead.synth.participants import PARTICIPANTS, participant
from ahead.synth.plans import DWELL_RADIUS_M, DWELL_THRESHOLD_S, plan_grasp, plan_ui
from ahead.synth.submovements import eval_moves

ROOT = Path(__file__).resolve().parents[2]
START = np.array([0.15, 0.2, -0.45])


@pytest.fixture(scope="module")
def scene() -> Scene:
    return load_scene(ROOT / "configs" / "scenes" / "tabletop.yaml")


@pytest.mark.parametrize("interface", ["natural", "dwell"])
def test_grasp_plans_reach_the_grasp_then_the_slot(scene: Scene, interface: str) -> None:
    for k, pid in enumerate(PARTICIPANTS):
        p = participant(pid)
        rng = np.random.default_rng(k)
        _, _, shoulder = body(p, rng)
        for obj, slot in zip(scene.objects, scene.slots, strict=False):
            plan = plan_grasp(p, rng, scene, obj, slot, START, shoulder, interface)  # type: ignore[arg-type]
            assert 0.2 <= plan.t_move < plan.t_contact < plan.t_arrive_slot < plan.t_end
            palm = eval_moves(np.array([plan.t_contact, plan.t_end]), START, plan.moves)
            assert np.linalg.norm(palm[0] - plan.grasp.palm) < 0.02
            assert np.linalg.norm(palm[1] - slot.centre) <= slot.radius
            times = [t for t, _ in plan.gaze]
            assert times == sorted(times) and plan.gaze[-1][0] > plan.t_contact - 0.5
            assert (plan.hesitated_toward is None) or plan.hesitated_toward != obj.id
            if interface == "dwell":  # the hover before the final approach outlasts the dwell threshold
                hover_end = max(m.t0 for m in plan.moves if m.t0 < plan.t_contact)
                span = np.linspace(hover_end - DWELL_THRESHOLD_S, hover_end, 50)
                hover = eval_moves(span, START, plan.moves)
                assert np.linalg.norm(hover - obj.position, axis=1).max() <= DWELL_RADIUS_M


def test_ui_plans_select_and_execute_object_then_slot(scene: Scene) -> None:
    p = participant("p4")
    rng = np.random.default_rng(3)
    _, _, shoulder = body(p, rng)
    for obj, slot in zip(scene.objects, scene.slots, strict=False):
        plan = plan_ui(p, rng, obj, slot, START, shoulder)
        assert [(s[1], s[3]) for s in plan.selects] == [
            ("object", "select"),
            ("object", "execute"),
            ("slot", "select"),
            ("slot", "execute"),
        ]
        assert [s[2] for s in plan.selects] == [obj.id, obj.id, slot.id, slot.id]
        t = [s[0] for s in plan.selects]
        assert t == sorted(t) and plan.t_contact == t[1] and plan.t_end == t[3]
        assert all(0.5 <= b - a <= 1.5 for a, b in zip(t[:1] + t[2:3], t[1:2] + t[3:], strict=True))
