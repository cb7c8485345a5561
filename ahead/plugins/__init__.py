"""Plugin contracts and the registry that finds plugins through entry points.

The built-in plugins live in the top-level ``plugins/`` folder (package ``ahead_plugins``) and are
registered in ``pyproject.toml`` exactly as a third-party package would register its own:

    [project.entry-points."ahead.intent"]
    nearest = "ahead_plugins.intent.nearest:NearestIntent"
"""

from ahead.plugins.base import IntentPlugin, Phase, PluginConfig, RobotPlugin
from ahead.plugins.registry import INTENT, ROBOT, Registry

__all__ = ["INTENT", "ROBOT", "IntentPlugin", "Phase", "PluginConfig", "Registry", "RobotPlugin"]
