"""Plugin contracts and the registry that finds plugins through entry points.

The built-in plugins live in the top-level ``plugins/`` folder (package ``ahead_plugins``) and are
registered in ``pyproject.toml`` exactly as a third-party package would register its own:

    [project.entry-points."ahead.intent"]
    nearest = "ahead_plugins.intent.nearest:NearestIntent"
"""

from ahead.plugins.base import IntentPlugin, Interaction, Phase, PluginConfig, RobotPlugin, Steering
from ahead.plugins.registry import INTENT, ROBOT, Registry

__all__ = [
    "INTENT",
    "ROBOT",
    "IntentPlugin",
    "Interaction",
    "Phase",
    "PluginConfig",
    "Registry",
    "RobotPlugin",
    "Steering",
]
