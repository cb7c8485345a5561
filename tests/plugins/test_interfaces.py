"""The UI and Dwell interfaces of the user study (IV-B): selections, grasps and releases."""

from __future__ import annotations

from ahead_plugins.intent.dwell import DwellConfig, DwellIntent
from ahead_plugins.intent.ui import UiConfig, UiIntent

from ahead.core.scene import Scene
from ahead.plugins import Interaction, Phase, Steering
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


def test_ui_selects_then_executes() -> None:
    ui = UiIntent(UiConfig())
    ui.set_scene(SCENE)
    f = features((0.5, 0.5, 0.5), OBJECTS, SLOTS)
    assert ui.steering(Phase.OBJECT) is Steering.SELECT and ui.steering(Phase.SLOT) is Steering.SELECT
    assert ui.predict(f, Phase.OBJECT).tolist() == [0.5, 0.5]  # nothing selected: no preference
    assert ui.observe(Select(t=1.0, target="slot", id="s1")) is None  # a slot panel before a grasp: nothing
    assert ui.observe(Select(t=1.1, target="object", id="b")) is None
    assert ui.selection(Phase.OBJECT) == "b" and ui.predict(f, Phase.OBJECT).tolist() == [0.0, 1.0]
    assert ui.observe(Select(t=2.0, target="object", id="b", action="execute")) == Interaction(
        "grasp", "b", 2.0
    )
    assert ui.selection(Phase.OBJECT) is None
    assert ui.observe(Select(t=3.0, target="slot", id="s2")) is None
    assert ui.selection(Phase.SLOT) == "s2" and ui.predict(f, Phase.SLOT).tolist() == [0.0, 1.0]
    assert ui.observe(Select(t=4.0, target="slot", id="s2", action="execute")) == Interaction(
        "release", "b", 4.0, slot_id="s2"
    )
    assert ui.selection(Phase.SLOT) is None and ui.holding is None


def test_dwell_selects_after_a_second_near_an_object() -> None:
    dwell = DwellIntent(DwellConfig())
    dwell.set_scene(SCENE)
    near_b = (0.33, 0.05, 0.0)  # 0.058 m from b
    for k in range(60):  # 0.98 s near b: not yet
        dwell.predict(features(near_b, OBJECTS, SLOTS, t=10.0 + k / 60), Phase.OBJECT)
    assert dwell.selection(Phase.OBJECT) is None
    probs = dwell.predict(features(near_b, OBJECTS, SLOTS, t=11.01), Phase.OBJECT)
    assert dwell.selection(Phase.OBJECT) == "b" and probs.tolist() == [0.0, 1.0]
    # the selection sticks until the grasp, even when the hand moves on
    dwell.predict(features((0.0, 0.0, 0.0), OBJECTS, SLOTS, t=11.5), Phase.OBJECT)
    assert dwell.selection(Phase.OBJECT) == "b"
    assert dwell.observe(Event(t=12.0, kind="grasp", object_id="b")) == Interaction("grasp", "b", 12.0)
    assert dwell.selection(Phase.OBJECT) is None and dwell.selection(Phase.SLOT) is None
    dwell.observe(Event(t=13.0, kind="slot_entry", slot_id="s1"))
    assert dwell.selection(Phase.SLOT) == "s1"


def test_dwell_restarts_when_the_palm_leaves_or_switches() -> None:
    dwell = DwellIntent(DwellConfig(dwell_s=0.5))
    dwell.set_scene(SCENE)
    t = 0.0
    for k in range(100):  # alternate 0.4 s near a and 0.4 s near b: never 0.5 s on one
        palm = (0.02, 0.0, 0.0) if (k // 24) % 2 == 0 else (0.28, 0.0, 0.0)
        t = k / 60
        dwell.predict(features(palm, OBJECTS, SLOTS, t=t), Phase.OBJECT)
    assert dwell.selection(Phase.OBJECT) is None
    for k in range(40):  # far from everything
        dwell.predict(features((0.15, 0.4, 0.0), OBJECTS, SLOTS, t=t + k / 60), Phase.OBJECT)
    assert dwell.selection(Phase.OBJECT) is None
