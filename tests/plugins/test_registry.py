"""The plugin registry: entry points, contract checks, and errors that name what exists."""

from __future__ import annotations

from typing import Literal

import numpy as np
import pytest
from pydantic import ConfigDict

from ahead.control.robot_scene import RobotScene
from ahead.core.transform import Features
from ahead.errors import ConfigError, PluginError, PluginNotAvailable
from ahead.motion.arm import ArmState
from ahead.motion.goals import Goal
from ahead.plugins import (
    INTENT,
    INTERFACE,
    ROBOT,
    IntentModel,
    Interface,
    Phase,
    PluginConfig,
    Registry,
    RobotPlugin,
)


class GoodConfig(PluginConfig):
    type: Literal["good"] = "good"
    gain: float = 1.0


class Good(IntentModel):
    name = "good"
    Config = GoodConfig

    def predict(self, features: Features, phase: Phase) -> np.ndarray:
        return np.ones(1)


def fresh() -> Registry[IntentModel]:
    return Registry("intent", "ahead.test-no-such-group", IntentModel, planned={"later": "lands next month"})


def test_builtin_nearest_is_found_through_its_entry_point() -> None:
    assert "nearest" in INTENT.names()
    assert INTENT.get("nearest").__module__ == "ahead_plugins.intent.nearest"


def test_unknown_name_lists_the_known_ones() -> None:
    with pytest.raises(PluginError, match=r"unknown intent plugin 'nope'; available: ahead, goal, nearest"):
        INTENT.get("nope")
    with pytest.raises(PluginError, match=r"unknown interface plugin 'nope'; available: dwell, follow"):
        INTERFACE.get("nope")


def test_an_interface_must_say_what_it_steers_and_observes() -> None:
    reg: Registry[Interface] = Registry("interface", "ahead.test-no-such-group", Interface)

    class HalfConfig(PluginConfig):
        type: Literal["half"] = "half"

    class Half(Interface):
        name = "half"
        Config = HalfConfig

    with pytest.raises(PluginError, match="does not implement observe, steering"):
        reg.register("half", Half)


def test_planned_plugins_are_not_available_yet() -> None:
    assert ROBOT.names() == ["sim", "ur10e"]
    planned = Registry("robot", "ahead.test-none", RobotPlugin, planned={"arm9": "it lands next year"})
    with pytest.raises(PluginNotAvailable, match=r"'arm9' is not available yet \(it lands next year\)"):
        planned.get("arm9")


def test_register_and_config_validation() -> None:
    reg = fresh()
    reg.register("good", Good)
    assert reg.names() == ["good"]
    cfg = reg.config({"type": "good", "gain": 2.0}, "intent")
    assert isinstance(reg.create(cfg), Good) and cfg.gain == 2.0  # type: ignore[attr-defined]
    with pytest.raises(ConfigError, match=r"intent\.gian: Extra inputs are not permitted"):
        reg.config({"type": "good", "gian": 2.0}, "intent")
    with pytest.raises(ConfigError, match=r"intent\.type: .*not available yet"):
        reg.config({"type": "later"}, "intent")
    with pytest.raises(ConfigError, match=r"intent\.type: required"):
        reg.config({}, "intent")


def test_duplicates_are_refused() -> None:
    reg = fresh()
    reg.register("good", Good)
    reg.register("good", Good)  # the same class again is harmless

    class Other(Good):
        pass

    with pytest.raises(PluginError, match="both named 'good'"):
        reg.register("good", Other)


def test_contract_violations_are_named() -> None:
    reg = fresh()

    class NotAPlugin:
        name = "x"

    with pytest.raises(PluginError, match="must subclass"):
        reg.register("x", NotAPlugin)  # type: ignore[arg-type]

    class Abstract(IntentModel):
        name = "abstract"
        Config = GoodConfig

    with pytest.raises(PluginError, match="does not implement predict"):
        reg.register("abstract", Abstract)

    class WrongName(Good):
        name = "other"

    with pytest.raises(PluginError, match="must set name = 'wrong'"):
        reg.register("wrong", WrongName)

    class LooseConfig(PluginConfig):
        model_config = ConfigDict(extra="allow")
        type: Literal["loose"] = "loose"

    class Loose(Good):
        name = "loose"
        Config = LooseConfig

    with pytest.raises(PluginError, match="forbid unknown keys"):
        reg.register("loose", Loose)

    class BadTypeConfig(PluginConfig):
        type: str = "bad"

    class BadType(Good):
        name = "bad"
        Config = BadTypeConfig

    with pytest.raises(PluginError, match=r'Literal\["bad"\]'):
        reg.register("bad", BadType)


def test_robot_contract() -> None:
    class FakeConfig(PluginConfig):
        type: Literal["fake"] = "fake"

    class Half(RobotPlugin):
        name = "fake"
        Config = FakeConfig

        async def start(self, scene: RobotScene) -> None: ...
        async def stop(self) -> None: ...

    class Fake(Half):
        def goal(self, goal: Goal) -> None: ...
        def state(self) -> ArmState | None:
            return None

    reg: Registry[RobotPlugin] = Registry("robot", "ahead.test-no-such-group", RobotPlugin)
    with pytest.raises(PluginError, match="does not implement goal, state"):
        reg.register("fake", Half)
    reg.register("fake", Fake)
    assert reg.names() == ["fake"]
