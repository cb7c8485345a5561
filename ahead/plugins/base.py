"""What a plugin must provide, split by job. Each kind is an abstract class with a pydantic config model.

* ``IntentModel`` (``intent:``): one head-centric window -> probabilities over the phase's candidates.
* ``Interface`` (``interface:``): what counts as a grasp or a release, explicit selections, and what the
  robot may act on (``Steering``). The default is the headset's own grasp events and the gated
  preview/commit of the paper; the user study's UI, Dwell and Nearest conditions are interfaces too.
* ``RobotPlugin`` (``robot:``): an arm: ``goal(Goal)``, ``state() -> ArmState``, ``stop()``. The
  pipeline's arm stage publishes its state and handles sessions, so a driver stays small.

A plugin's config is chosen by its ``type`` key (``intent: {type: nearest}``); the plugin's ``Config``
declares ``type: Literal["<name>"]`` and forbids unknown keys, so a typo fails at start-up.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict

from ahead.control.robot_scene import RobotScene
from ahead.core.geometry import FloatArray
from ahead.core.intent import Interaction, Phase, SessionView, Steering
from ahead.core.scene import Scene
from ahead.core.transform import Features
from ahead.motion.arm import ArmState
from ahead.motion.goals import Goal
from ahead.protocol.messages import Event, Select


class PluginConfig(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)
    type: str


class IntentModel(ABC):
    """Turns one head-centric window into a distribution over the current phase's candidates.

    ``predict`` is called once per frame on the hot path and must not block: keep it to pure compute
    (the whole frame-to-intent path has a budget of about 1 ms).
    """

    name: ClassVar[str]
    Config: ClassVar[type[PluginConfig]]

    def __init__(self, config: PluginConfig) -> None:
        self.config = config

    @abstractmethod
    def predict(self, features: Features, phase: Phase) -> npt.NDArray[np.float64]:
        """Probabilities over the valid candidates of ``phase`` (the True entries of its mask, in
        scene order); non-negative and summing to 1."""

    def reset(self) -> None:  # noqa: B027 - optional hook, most models are stateless
        """Forget per-session state (called when a controller connects, and on a new phase)."""

    def set_scene(self, scene: Scene) -> None:  # noqa: B027 - optional hook
        """The current scene (at start and whenever it changes): ids in scene order, world geometry."""

    def set_operator(self, operator: str | None) -> None:  # noqa: B027 - optional hook
        """Who operates this session (``hello.operator``, a name safe as a file name), or None when the
        client did not say: a model that adapts to each operator keys what it learns on this name (and
        may keep it for their next session); without one it adapts within the session only.

        Called when a controller connects and again on a scene change (with the same operator), after
        ``set_scene`` and ``reset``; on the event loop, so loading what was kept must be quick."""

    def outcome(self, phase: Phase, index: int | None) -> None:  # noqa: B027 - optional hook
        """The phase that just ended had candidate ``index`` (position in the session's candidates of
        that phase, scene order) as its true target; None: it ended without one (abandoned), drop what
        was gathered for it.

        Called on the event path when a grasp (``Phase.OBJECT``) or a release (``Phase.SLOT``; None
        when no slot is known) or an abandon ends the phase, before the session moves to the next
        phase: keep it cheap (hand a refit to a worker). Raising fails the session like ``predict``."""

    def close(self) -> None:  # noqa: B027 - optional hook
        """The service stops: finish what must be kept (e.g. an operator's log being written) and
        release workers. Called once, after the last frame."""


class Interface(ABC):
    """How the operator tells the robot what to do, beyond the predictions.

    ``observe`` sees every accepted event and selection and returns the grasp or release it stands
    for; ``selection`` is an explicit choice of a candidate; ``steering`` says what the controller
    acts on; ``frame`` sees each frame's features (an interface that reacts to the palm, as Dwell).
    The phase, the held object and the slot entry are the session's (``SessionView``): an interface
    reads them there and keeps only its own choices.
    """

    name: ClassVar[str]
    Config: ClassVar[type[PluginConfig]]

    def __init__(self, config: PluginConfig) -> None:
        self.config = config

    @abstractmethod
    def steering(self, phase: Phase) -> Steering: ...

    @abstractmethod
    def observe(self, message: Event | Select, session: SessionView) -> Interaction | None:
        """See an accepted event or selection; return the grasp or release it stands for, if any."""

    def selection(self, session: SessionView) -> str | None:
        """The candidate of the session's phase selected explicitly, if this interface selects."""
        return None

    def frame(self, features: Features, session: SessionView, candidates: tuple[str, ...]) -> None:  # noqa: B027
        """See one frame's features and the phase's candidate ids (an interface that reacts to the palm)."""

    def reset(self) -> None:  # noqa: B027 - optional hook
        """Forget per-session state (called when a controller connects)."""

    def dwell_rule(self) -> tuple[float, float] | None:
        """(dwell seconds, radius m) for an interface that selects by dwelling, for the headset's
        progress display (``welcome.dwell``); None otherwise."""
        return None


def headset_interaction(message: Event | Select) -> Interaction | None:
    """The headset's grasp callbacks: ``grasp`` and ``release`` events; a ``trial_redo`` abandons
    whatever the hand held. Selections mean nothing here."""
    if isinstance(message, Event):
        if message.kind in ("grasp", "release"):
            return Interaction(message.kind, message.object_id, message.t)
        if message.kind == "trial_redo":
            return Interaction("abandon", None, message.t)
    return None


class RobotPlugin(ABC):
    """An arm, started before the first client connects and stopped on shutdown.

    ``goal`` hands it a new target (robot base frame) and must not block; ``state`` returns the latest
    measured state. ``realtime`` says whether the arm runs on the wall clock (its states are stamped
    with the time since the newest frame) or follows the frames' timestamps (``advance``).
    """

    name: ClassVar[str]
    Config: ClassVar[type[PluginConfig]]
    realtime: bool = True
    state_hz: float = 30.0  # how often the pipeline publishes the arm's state (headset time)

    def __init__(self, config: PluginConfig) -> None:
        self.config = config

    @abstractmethod
    async def start(self, scene: RobotScene) -> None:
        """Connect to the robot and make it safe to command; raise ``RobotError`` if it is not.

        ``scene`` is the workspace in the robot base frame (a simulator builds it; a driver may check
        that it is reachable)."""

    @abstractmethod
    async def stop(self) -> None:
        """Hold the robot and disconnect. Must be safe to call twice."""

    @abstractmethod
    def goal(self, goal: Goal) -> None:
        """A new goal for the arm (a ``HoldGoal`` stops it); never blocks."""

    @abstractmethod
    def state(self) -> ArmState | None:
        """The latest measured state; None before the arm has reported one."""

    def advance(self, t: float) -> None:  # noqa: B027 - optional hook
        """The headset time of the newest frame (an arm that follows the frames' clock moves to it)."""

    def new_session(self) -> None:  # noqa: B027 - optional hook
        """A new headset connected: its clock starts afresh."""

    def frame_path(self, busy: bool) -> None:  # noqa: B027 - optional hook
        """A frame's path through the pipeline begins (True) or ends (False): an arm that computes in a
        thread beside it (the simulator's physics) may wait meanwhile, so that the frame does not wait
        for it (Python runs one thread at a time)."""

    def object_poses(self) -> Mapping[str, FloatArray]:
        """Where the arm's world has each object now (box centres, robot base frame), for the observers'
        twin; empty for an arm that cannot know (a real one: the camera's job)."""
        return {}


class CameraPlugin(ABC):
    """A camera for perception: ``open`` it, then ``read`` frames (blocking, called from the perception
    thread, never from the event loop) until it returns None (the stream ended); ``close`` is safe twice.

    ``read`` returns (t, image): ``t`` the capture time on ``time.monotonic``'s clock (the service's),
    ``image`` a BGR uint8 array. A camera that fails raises ``PerceptionError`` naming it.
    """

    name: ClassVar[str]
    Config: ClassVar[type[PluginConfig]]

    def __init__(self, config: PluginConfig) -> None:
        self.config = config

    @abstractmethod
    def open(self) -> None: ...

    @abstractmethod
    def read(self) -> tuple[float, Any] | None: ...

    @abstractmethod
    def close(self) -> None: ...
