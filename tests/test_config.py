"""Config files and overrides: strict keys, plugin blocks, paths, security rules."""

from __future__ import annotations

import re
import typing
from collections.abc import Iterator
from pathlib import Path

import pytest
from pydantic import BaseModel

from ahead.config import AheadConfig, load_config
from ahead.errors import ConfigError

ROOT = Path(__file__).resolve().parent.parent


def test_default_config_loads_and_matches_the_paper() -> None:
    cfg = load_config(ROOT / "configs" / "default.yaml")
    assert (cfg.window.frames, cfg.window.seconds) == (30, 0.5)
    assert cfg.server.host == "127.0.0.1"
    assert cfg.intent["type"] == "ahead"  # the shipped weights serve by default
    assert cfg.intent_config().object_model.name == "ahead-object.onnx"  # type: ignore[attr-defined]
    assert cfg.robot is None
    assert cfg.scene is not None and cfg.scene.exists()


def test_unknown_key_is_an_error_naming_it(tmp_path: Path) -> None:
    path = tmp_path / "c.yaml"
    path.write_text("window:\n  frmes: 30\n")
    with pytest.raises(ConfigError, match=r"window\.frmes: Extra inputs are not permitted"):
        load_config(path)


def test_overrides_win_over_the_file() -> None:
    cfg = load_config(ROOT / "configs" / "default.yaml", {"window.max_gap_s": 0.2, "server.port": 9001})
    assert cfg.window.max_gap_s == 0.2 and cfg.server.port == 9001


def test_plugin_blocks_are_validated_by_the_plugin() -> None:
    with pytest.raises(
        ConfigError,
        match=r"intent\.type: unknown intent plugin 'magic'; available: ahead, goal, nearest",
    ):
        load_config(None, {"intent": {"type": "magic"}})
    moved = r"intent\.type: 'ui' is not an intent plugin any more: .*interface"
    with pytest.raises(ConfigError, match=moved):
        load_config(None, {"intent": {"type": "ui"}})
    with pytest.raises(ConfigError, match=r"interface\.type: unknown interface plugin 'magic'"):
        load_config(None, {"interface": {"type": "magic"}})
    with pytest.raises(ConfigError, match=r"interface\.dwell_s: Input should be greater than 0"):
        load_config(None, {"interface": {"type": "dwell", "dwell_s": 0}})
    with pytest.raises(ConfigError, match=r"intent\.radius: Extra inputs"):
        load_config(None, {"intent": {"type": "nearest", "radius": 1}})
    with pytest.raises(ConfigError, match=r"robot\.gain: Input should be greater than or equal to 100"):
        load_config(None, {"robot": {"type": "ur10e", "gain": 5}})
    with pytest.raises(ConfigError, match=r"robot\.clock: Input should be 'wall' or 'headset'"):
        load_config(None, {"robot": {"type": "sim", "clock": "sundial"}})
    with pytest.raises(ConfigError, match=r"robot\.motion\.h_clear: Input should be greater than 0"):
        load_config(None, {"robot": {"type": "sim", "motion": {"h_clear": -1}}})


def test_relative_scene_is_resolved_next_to_the_config(tmp_path: Path) -> None:
    (tmp_path / "scenes").mkdir()
    (tmp_path / "scenes" / "s.yaml").write_text("objects: []\nslots: []\n")
    (tmp_path / "c.yaml").write_text("scene: scenes/s.yaml\n")
    assert load_config(tmp_path / "c.yaml").scene == tmp_path / "scenes" / "s.yaml"


def test_bad_yaml_and_missing_file(tmp_path: Path) -> None:
    (tmp_path / "bad.yaml").write_text("server: [unclosed\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_config(tmp_path / "bad.yaml")
    with pytest.raises(ConfigError, match="does not exist"):
        load_config(tmp_path / "missing.yaml")


def test_calibration_must_be_a_unit_quaternion() -> None:
    with pytest.raises(ConfigError, match="unit quaternion"):
        load_config(None, {"calibration.rotation": [0, 0, 0, 2]})
    cal = load_config(None, {"calibration.translation": [0.1, 0.2, 0.3]}).calibration.build()
    assert cal.point_to_robot([0.0, 0.0, 0.0]).tolist() == [0.1, 0.2, 0.3]


def _keys(model: type[BaseModel], prefix: str = "") -> Iterator[str]:
    """Every key of a config model, nested blocks included (dotted)."""
    for name, info in model.model_fields.items():
        yield prefix + name
        for arg in typing.get_args(info.annotation) or (info.annotation,):
            if isinstance(arg, type) and issubclass(arg, BaseModel):
                yield from _keys(arg, f"{prefix}{name}.")


def test_the_default_config_documents_every_key() -> None:
    """configs/default.yaml says it documents every key: each is there, set or in a comment (issue 26:
    the opencv camera's fps, realtime and loop were missing)."""
    from plugins.ahead_plugins.camera.opencv import OpenCvCameraConfig
    from plugins.ahead_plugins.robot.sim import SimConfig

    text = (ROOT / "configs" / "default.yaml").read_text()

    def documented(key: str) -> bool:
        return re.search(rf"(^|[\s{{,#]){re.escape(key.split('.')[-1])}:", text, flags=re.M) is not None

    keys = [*_keys(AheadConfig), *(f"perception.camera.{k}" for k in OpenCvCameraConfig.model_fields)]
    keys += [f"robot.{k}" for k in ("video", "video_size", "video_camera", "physics")]  # the sim's
    assert SimConfig.model_fields["video_size"].default == (1280, 720)
    missing = [k for k in keys if not documented(k)]
    assert not missing, f"configs/default.yaml does not document {missing}"


def test_fill_sets_a_key_only_where_nothing_set_it(tmp_path: Path) -> None:
    """`ahead demo --set robot.video=x.mp4` needs no robot.type: the demo fills in the simulator."""
    cfg = load_config(ROOT / "configs" / "default.yaml", {"robot.video": "x.mp4"}, fill={"robot.type": "sim"})
    assert cfg.robot == {"video": "x.mp4", "type": "sim"}
    assert load_config(None, fill={"robot.type": "sim"}).robot == {"type": "sim"}
    (tmp_path / "c.yaml").write_text("robot: {type: ur10e}\n")
    assert load_config(tmp_path / "c.yaml", fill={"robot.type": "sim"}).robot == {"type": "ur10e"}
