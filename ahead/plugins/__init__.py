"""Plugin contracts and the registries that find plugins through entry points.

The built-in plugins live in the top-level ``plugins/`` folder (package ``ahead_plugins``) and are
registered in ``pyproject.toml`` exactly as a third-party package would register its own:

    [project.entry-points."ahead.intent"]
    nearest = "ahead_plugins.intent.nearest:NearestIntent"
"""

from ahead.core.intent import Interaction, Phase, Steering
from ahead.plugins.base import (
    CameraPlugin,
    IntentModel,
    Interface,
    PluginConfig,
    RobotPlugin,
    headset_interaction,
)
from ahead.plugins.registry import CAMERA, INTENT, INTERFACE, ROBOT, Registry

__all__ = [
    "CAMERA",
    "INTENT",
    "INTERFACE",
    "ROBOT",
    "CameraPlugin",
    "IntentModel",
    "Interaction",
    "Interface",
    "Phase",
    "PluginConfig",
    "Registry",
    "RobotPlugin",
    "Steering",
    "headset_interaction",
]
