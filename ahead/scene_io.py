"""Load a scene from a YAML or JSON file (the ``scene`` message without ``type``) or a recording."""

from __future__ import annotations

import json
from pathlib import Path

import yaml
from pydantic import ValidationError

from ahead.core.scene import Scene
from ahead.errors import ConfigError
from ahead.protocol.convert import scene_from_msg
from ahead.protocol.messages import SceneMsg


def load_scene(path: Path) -> Scene:
    path = Path(path)
    if not path.exists():
        raise ConfigError(f"scene file {path} does not exist; pass --scene with a .yaml, .json or .mcap file")
    if path.suffix == ".mcap":
        from ahead.recording import read_messages

        for rec in read_messages(path, topics={"/scene"}):
            return _validate(rec.data, f"{path} (topic /scene)")
        raise ConfigError(f"recording {path} has no /scene message to take the scene from")
    try:
        data = json.loads(path.read_text()) if path.suffix == ".json" else yaml.safe_load(path.read_text())
    except (ValueError, yaml.YAMLError) as exc:
        raise ConfigError(f"scene file {path} cannot be parsed: {exc}") from None
    if not isinstance(data, dict):
        raise ConfigError(f"scene file {path} must hold a mapping with 'objects' and 'slots'")
    return _validate(data, str(path))


def _validate(data: dict[str, object], where: str) -> Scene:
    try:
        msg = SceneMsg.model_validate({**data, "type": "scene"})
        return scene_from_msg(msg)
    except ValidationError as exc:
        errs = "; ".join(
            f"{'.'.join(str(p) for p in e['loc'])}: {e['msg']}" for e in exc.errors(include_url=False)
        )
        raise ConfigError(f"invalid scene in {where}: {errs}") from None
    except ValueError as exc:  # Scene's own checks (duplicate ids, too many entities)
        raise ConfigError(f"invalid scene in {where}: {exc}") from None
