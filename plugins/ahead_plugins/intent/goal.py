"""The ``goal`` intent plugin: training-free Bayesian goal inference (``ahead.core.goal``).

No weights and any scene: the posterior over the candidates comes from the palm's distance to each,
the progress it made toward each over the window, the direction of its velocity and the head ray,
averaged over time. Its few parameters come from ``weights/goal.json`` (fitted on training
participants by ``ahead goal fit``); the controller gates and latches it like the learned model.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import numpy as np
import numpy.typing as npt
from pydantic import Field

from ahead.core.goal import GoalModel, PhaseFilters, goal_features, goal_logits
from ahead.core.intent import Phase
from ahead.core.scene import Scene
from ahead.core.transform import Features
from ahead.errors import PluginError
from ahead.plugins import IntentModel, PluginConfig
from ahead_plugins.intent.learned import resolve_model


class GoalConfig(PluginConfig):
    type: Literal["goal"] = "goal"
    params: Path = Field(
        default=Path("weights/goal.json"),
        description="fitted weights and filter time constants (`ahead goal fit --out FILE`)",
    )


class GoalIntent(IntentModel):
    name = "goal"
    Config = GoalConfig

    def __init__(self, config: PluginConfig) -> None:
        super().__init__(config)
        if not isinstance(config, GoalConfig):
            raise PluginError(f"intent plugin 'goal' needs a GoalConfig, not {type(config).__name__}")
        path = resolve_model(config.params, "params")
        try:
            self.model = GoalModel.load(path)
        except (ValueError, KeyError, TypeError) as exc:
            raise PluginError(f"intent.params: {exc}") from None
        self.filters = PhaseFilters({p.value: self.model.params(p.value).tau_s for p in Phase})

    def reset(self) -> None:
        self.filters.reset()

    def set_scene(self, scene: Scene) -> None:
        self.reset()  # the candidates changed: the filtered evidence was about the old ones

    def predict(self, features: Features, phase: Phase) -> npt.NDArray[np.float64]:
        entities, mask = features.candidates(phase)
        if not mask.any():
            return np.zeros(0)
        f = goal_features(features.hand, features.head, entities[mask, :3])
        return self.filters.update(phase.value, features.t, goal_logits(f, self.model.params(phase.value)))
