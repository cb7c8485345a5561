"""The data-collection state machine, driven by scripted events (no socket, no loop)."""

from __future__ import annotations

import pytest

from ahead.collect.collector import CollectError, Collector, CollectState, Discarded, Finished, SceneStarted
from ahead.core.scene import Scene
from ahead.protocol.messages import Cue, Event, Frame, Pose


def scene(n: int) -> Scene:
    return Scene(
        objects=tuple(Scene.cuboid(f"o{k}", (0.1 * k, 0.03, 0.0), (0.05, 0.06, 0.05)) for k in range(n)),
        slots=tuple(Scene.sphere(f"s{k}", (0.5 * k - 0.7, 0.2, 0.35), 0.15) for k in range(n)),
    )


def ev(t: float, kind: str, **kw: str) -> Event:
    return Event(t=t, kind=kind, **kw)  # type: ignore[arg-type]


def frame(t: float) -> Frame:
    return Frame(
        t=t, joints=[(0.0, 0.1, -0.3)] * 26, head=Pose(position=(0, 0.45, -0.6), rotation=(0, 0, 0, 1))
    )


def cues(outputs: list[object]) -> list[Cue]:
    return [o for o in outputs if isinstance(o, Cue)]


def record_trial(c: Collector, t: float) -> list[object]:
    obj, _ = c.target
    out = list(c.on_message(ev(t, "trial_start")))
    out += c.on_message(frame(t + 0.1))
    out += c.on_message(ev(t + 1.0, "grasp", object_id=obj))
    out += c.on_message(frame(t + 1.1))
    out += c.on_message(ev(t + 2.0, "release", object_id=obj))
    return out


def test_full_protocol_with_redo_and_scene_change() -> None:
    c = Collector([scene(5), scene(6)], trials_per_scene=2, seed=3)
    start = c.start()
    assert isinstance(start[0], SceneStarted) and start[0].scene_index == 0
    assert cues(start)[0].state == "idle" and c.total == 4
    first_target = c.target

    out = record_trial(c, 10.0)
    finished = [o for o in out if isinstance(o, Finished)]
    assert len(finished) == 1 and c.state is CollectState.CONFIRM
    take = finished[0].take
    assert (take.object_id, take.slot_id) == first_target
    assert [type(m).__name__ for m in take.messages] == ["Frame", "Event", "Frame", "Event"]
    assert take.t_start == 10.0

    out = c.on_message(ev(13.0, "trial_redo"))
    assert isinstance(out[0], Discarded) and out[0].take is take
    assert c.state is CollectState.IDLE and c.target == first_target  # the same trial again

    record_trial(c, 20.0)
    out = c.on_message(ev(23.0, "trial_advance"))
    assert c.state is CollectState.IDLE and c.done == 1 and c.trial_index == 1
    record_trial(c, 30.0)
    out = c.on_message(ev(33.0, "trial_advance"))
    assert any(isinstance(o, SceneStarted) and o.scene_index == 1 for o in out)
    assert (c.scene_index, c.trial_index) == (1, 0)
    record_trial(c, 40.0)
    c.on_message(ev(43.0, "trial_advance"))
    record_trial(c, 50.0)
    out = c.on_message(ev(53.0, "trial_advance"))
    assert c.state is CollectState.DONE and cues(out)[0].state == "done" and c.done == 4


def test_targets_are_drawn_without_replacement_within_a_scene() -> None:
    c = Collector([scene(5)], trials_per_scene=5, seed=1)
    seen = []
    for k in range(5):
        seen.append(c.target)
        record_trial(c, 10.0 * k)
        c.on_message(ev(10.0 * k + 5, "trial_advance"))
    assert len({o for o, _ in seen}) == 5 and len({s for _, s in seen}) == 5


def test_frames_outside_recording_are_not_kept() -> None:
    c = Collector([scene(5)], trials_per_scene=1)
    assert c.on_message(frame(1.0)) == []
    c.on_message(ev(2.0, "trial_start"))
    c.on_message(frame(2.1))
    assert c.take is not None and len(c.take.messages) == 1


@pytest.mark.parametrize(
    ("setup", "kind"),
    [
        ([], "trial_advance"),
        ([], "trial_redo"),
        (["trial_start"], "trial_start"),
        (["trial_start"], "trial_advance"),
    ],
)
def test_illegal_moves_raise_with_what_is_expected(setup: list[str], kind: str) -> None:
    c = Collector([scene(5)], trials_per_scene=1)
    for k in setup:
        c.on_message(ev(1.0, k))
    with pytest.raises(CollectError, match="not allowed while"):
        c.on_message(ev(2.0, kind))


def test_redo_while_recording_abandons_the_take() -> None:
    c = Collector([scene(5)], trials_per_scene=1)
    c.on_message(ev(1.0, "trial_start"))
    out = c.on_message(ev(1.5, "trial_redo"))
    assert isinstance(out[0], Discarded) and c.state is CollectState.IDLE
