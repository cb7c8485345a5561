"""The one owner of a session's state: the scene (headset and robot frames), the operator, the phase,
the object held and the slot the held object entered.

Stages read it and never keep copies; it changes only through the explicit calls below, made by the
pipeline in one place (session start and end, a scene change, a grasp or release, a slot entry).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ahead.control.robot_scene import RobotScene
from ahead.core.frames import Calibration
from ahead.core.intent import Interaction, Phase
from ahead.core.scene import Scene
from ahead.errors import ControllerError


@dataclass
class SessionState:
    scene: Scene
    calibration: Calibration
    robot_scene: RobotScene = field(init=False)
    session_id: str | None = None
    mirror: bool = False  # left-handed operator: windows are mirrored into the right-hand convention
    operator: str | None = None  # who operates (hello.operator): the intent model adapts to them
    phase: Phase = Phase.OBJECT
    holding: str | None = None  # the object the operator holds (between its grasp and release)
    slot_entry: str | None = None  # the slot the held object last entered (a slot_entry event)
    version: int = 0  # bumped by every scene change: stages keyed on the scene compare it

    def __post_init__(self) -> None:
        self.robot_scene = RobotScene.build(self.scene, self.calibration)

    # ------------------------------------------------------------------ the explicit changes

    def start(self, session_id: str, mirror: bool, operator: str | None = None) -> None:
        """A controller connected: a new session starts in the object phase, holding nothing.
        ``operator`` names who operates (None: unknown); it lasts the session, scene changes included."""
        self.session_id, self.mirror, self.operator = session_id, mirror, operator
        self._reset()

    def end(self) -> None:
        self.session_id, self.mirror, self.operator = None, False, None
        self._reset()

    def set_scene(self, scene: Scene) -> None:
        """A new scene (data collection changes it per block): what was held belonged to the old one."""
        self.scene = scene
        self.robot_scene = RobotScene.build(scene, self.calibration)
        self.version += 1
        self._reset()

    def move_objects(self, scene: Scene) -> None:
        """The same objects and slots at new poses (perception tracked them): the session goes on."""
        if scene.object_ids != self.scene.object_ids or scene.slot_ids != self.scene.slot_ids:
            raise ControllerError(
                f"move_objects: ids {scene.object_ids}/{scene.slot_ids} differ from the scene's; "
                "use set_scene"
            )
        self.scene = scene
        self.robot_scene = RobotScene.build(scene, self.calibration)
        self.version += 1

    def apply(self, interaction: Interaction) -> None:
        """A grasp moves to the slot phase, a release (or an abandoned trial) back to objects.

        The ingest and the interfaces keep impossible sequences out, so one reaching here is a bug.
        """
        if interaction.kind == "grasp":
            if self.phase is not Phase.OBJECT or self.holding is not None:
                raise ControllerError(f"grasp of {interaction.id!r} while holding {self.holding!r}")
            if interaction.id is None or interaction.id not in self.scene.object_ids:
                raise ControllerError(f"grasp of {interaction.id!r}: not an object of the scene")
            self.phase, self.holding, self.slot_entry = Phase.SLOT, interaction.id, None
        elif interaction.kind == "release":
            if self.phase is not Phase.SLOT or self.holding is None:
                raise ControllerError(f"release of {interaction.id!r} while holding nothing")
            self._reset()
        else:
            self._reset()

    def enter_slot(self, slot_id: str) -> None:
        """The held object entered a slot's region (only meaningful while holding)."""
        if self.phase is Phase.SLOT:
            self.slot_entry = slot_id

    # ------------------------------------------------------------------ reading

    def candidates(self) -> tuple[str, ...]:
        """The ids of the current phase's candidates, in scene order."""
        return self.scene.object_ids if self.phase is Phase.OBJECT else self.scene.slot_ids

    def _reset(self) -> None:
        self.phase, self.holding, self.slot_entry = Phase.OBJECT, None, None
