"""The interfaces (IV-B): the headset's grasps, the UI's selections, Dwell, and Nearest's follow.

Each reads the phase, the held object and the slot entry from the session state and keeps only its
own choices; the session state changes in the pipeline's order (interface first, then ``apply``).
"""

from __future__ import annotations

import numpy as np
import pytest
from ahead_plugins.interface.dwell import DwellConfig, DwellInterface
from ahead_plugins.interface.follow import FollowConfig, FollowInterface
from ahead_plugins.interface.headset import HeadsetConfig, HeadsetInterface
from ahead_plugins.interface.ui import UiConfig, UiInterface

from ahead.core.frames import Calibration
from ahead.core.scene import Scene
from ahead.errors import PluginError
from ahead.pipeline.state import SessionState
from ahead.plugins import INTENT, INTERFACE, Interaction, Interface, Phase, Steering
from ahead.protocol.messages import Event, Select
from tests.plugins.test_nearest import features

SCENE = Scene(
    objects=(
        Scene.cuboid("a", (0, 0, 0), (0.05, 0.05, 0.05)),
        Scene.cuboid("b", (0.3, 0, 0), (0.05, 0.05, 0.05)),
    ),
    slots=(Scene.sphere("s1", (1, 0, 0), 0.15), Scene.sphere("s2", (0, 0, 1), 0.15)),
)
OBJECTS = [(0.0, 0.0, 0.0), (0.3, 0.0, 0.0)]
SLOTS = [(1.0, 0.0, 0.0), (0.0, 0.0, 1.0)]


def session() -> SessionState:
    state = SessionState(SCENE, Calibration(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0])))
    state.start("s", mirror=False)
    return state


def see(interface: Interface, state: SessionState, message: Event | Select) -> Interaction | None:
    """As the pipeline does: slot entries into the state, the interface's reading, then ``apply``."""
    if isinstance(message, Event) and message.kind == "slot_entry" and message.slot_id is not None:
        state.enter_slot(message.slot_id)
    interaction = interface.observe(message, state)
    if interaction is not None:
        state.apply(interaction)
    return interaction


def test_every_interface_is_registered_and_ui_is_no_intent_model_any_more() -> None:
    assert INTERFACE.names() == ["dwell", "follow", "headset", "ui"]
    with pytest.raises(PluginError, match=r"interface\.type: ui"):
        INTENT.get("ui")


def test_headset_takes_its_grasp_events_and_gates_both_phases() -> None:
    h, state = HeadsetInterface(HeadsetConfig()), session()
    assert h.steering(Phase.OBJECT) is h.steering(Phase.SLOT) is Steering.GATED
    assert see(h, state, Select(t=0.5, target="object", id="a")) is None  # selections mean nothing
    assert see(h, state, Event(t=1.0, kind="grasp", object_id="a")) == Interaction("grasp", "a", 1.0)
    assert state.phase is Phase.SLOT and state.holding == "a" and h.selection(state) is None
    assert see(h, state, Event(t=2.0, kind="release", object_id="a")) == Interaction("release", "a", 2.0)
    assert state.phase is Phase.OBJECT and state.holding is None


def test_follow_tracks_objects_and_takes_the_entered_slot() -> None:
    f, state = FollowInterface(FollowConfig()), session()
    assert f.steering(Phase.OBJECT) is Steering.FOLLOW and f.steering(Phase.SLOT) is Steering.SELECT
    see(f, state, Event(t=1.0, kind="grasp", object_id="a"))
    assert f.selection(state) is None
    see(f, state, Event(t=2.0, kind="slot_entry", slot_id="s2"))
    assert f.selection(state) == "s2"
    see(f, state, Event(t=3.0, kind="release", object_id="a"))
    assert f.selection(state) is None and state.slot_entry is None


def test_ui_selects_then_executes() -> None:
    ui, state = UiInterface(UiConfig()), session()
    assert ui.steering(Phase.OBJECT) is Steering.SELECT and ui.steering(Phase.SLOT) is Steering.SELECT
    assert ui.selection(state) is None
    assert see(ui, state, Select(t=1.0, target="slot", id="s1")) is None  # a slot panel before a grasp
    assert ui.selection(state) is None
    assert see(ui, state, Select(t=1.1, target="object", id="b")) is None
    assert ui.selection(state) == "b"
    assert see(ui, state, Select(t=2.0, target="object", id="b", action="execute")) == Interaction(
        "grasp", "b", 2.0
    )
    assert state.holding == "b" and ui.selection(state) is None
    assert see(ui, state, Select(t=2.5, target="object", id="a")) is None  # another object while carrying
    assert see(ui, state, Select(t=3.0, target="slot", id="s2")) is None
    assert ui.selection(state) == "s2"
    assert see(ui, state, Select(t=4.0, target="slot", id="s2", action="execute")) == Interaction(
        "release", "b", 4.0, slot_id="s2"
    )
    assert ui.selection(state) is None and state.holding is None and state.phase is Phase.OBJECT


def test_dwell_selects_after_a_second_near_an_object() -> None:
    dwell, state = DwellInterface(DwellConfig()), session()
    ids = SCENE.object_ids
    near_b = (0.33, 0.05, 0.0)  # 0.058 m from b
    for k in range(60):  # 0.98 s near b: not yet
        dwell.frame(features(near_b, OBJECTS, SLOTS, t=10.0 + k / 60), state, ids)
    assert dwell.selection(state) is None
    dwell.frame(features(near_b, OBJECTS, SLOTS, t=11.01), state, ids)
    assert dwell.selection(state) == "b"
    # the selection sticks until the grasp, even when the hand moves on
    dwell.frame(features((0.0, 0.0, 0.0), OBJECTS, SLOTS, t=11.5), state, ids)
    assert dwell.selection(state) == "b"
    assert see(dwell, state, Event(t=12.0, kind="grasp", object_id="b")) == Interaction("grasp", "b", 12.0)
    assert dwell.selection(state) is None  # the slot phase: nothing entered yet
    see(dwell, state, Event(t=13.0, kind="slot_entry", slot_id="s1"))
    assert dwell.selection(state) == "s1"


def test_dwell_restarts_when_the_palm_leaves_or_switches() -> None:
    dwell, state = DwellInterface(DwellConfig(dwell_s=0.5)), session()
    ids = SCENE.object_ids
    t = 0.0
    for k in range(100):  # alternate 0.4 s near a and 0.4 s near b: never 0.5 s on one
        palm = (0.02, 0.0, 0.0) if (k // 24) % 2 == 0 else (0.28, 0.0, 0.0)
        t = k / 60
        dwell.frame(features(palm, OBJECTS, SLOTS, t=t), state, ids)
    assert dwell.selection(state) is None
    for k in range(40):  # far from everything
        dwell.frame(features((0.15, 0.4, 0.0), OBJECTS, SLOTS, t=t + k / 60), state, ids)
    assert dwell.selection(state) is None
