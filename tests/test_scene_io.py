"""Scene files: YAML, JSON and recordings, with errors that name the field."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ahead.errors import ConfigError
from ahead.protocol.convert import scene_to_msg
from ahead.recording import Recorder
from ahead.scene_io import load_scene

TABLETOP = Path(__file__).resolve().parent.parent / "configs" / "scenes" / "tabletop.yaml"


def test_tabletop_is_within_the_paper_ranges() -> None:
    scene = load_scene(TABLETOP)
    assert 5 <= len(scene.objects) <= 10 and 5 <= len(scene.slots) <= 10
    for o in scene.objects:
        assert -0.40 <= o.position[0] <= 0.40 and -0.35 <= o.position[2] <= 0.30
        assert min(o.size[0], o.size[2]) >= 0.040 and max(o.size[0], o.size[2]) <= 0.065
        assert 0.05 <= o.size[1] <= 0.13
        assert np.isclose(o.position[1], o.size[1] / 2)  # resting on the table
    for a in scene.slots:
        assert a.radius == 0.15 and a.centre[2] > -0.375  # never on the near edge
        for b in scene.slots:
            if a is not b:
                assert np.linalg.norm(a.centre - b.centre) >= a.radius + b.radius


def test_json_and_recording_round_trip(tmp_path: Path) -> None:
    scene = load_scene(TABLETOP)
    msg = scene_to_msg(scene)
    (tmp_path / "s.json").write_text(json.dumps(msg.model_dump(exclude={"type"})))
    assert load_scene(tmp_path / "s.json").object_ids == scene.object_ids
    with Recorder(tmp_path / "r.mcap") as rec:
        rec.write("/scene", msg)
    again = load_scene(tmp_path / "r.mcap")
    assert np.allclose(again.object_descriptors, scene.object_descriptors)


def test_errors_name_the_field(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("objects:\n  - {id: a, position: [0, 0, 0], rotation: [0, 0, 0, 1]}\nslots: []\n")
    with pytest.raises(ConfigError, match=r"objects\.0\.size: Field required"):
        load_scene(bad)
    dup = tmp_path / "dup.yaml"
    dup.write_text(
        "objects: []\nslots:\n  - {id: s, centre: [0, 0, 0], radius: 0.1}\n"
        "  - {id: s, centre: [1, 0, 0], radius: 0.1}\n"
    )
    with pytest.raises(ConfigError, match="unique"):
        load_scene(dup)
    with pytest.raises(ConfigError, match="does not exist"):
        load_scene(tmp_path / "nope.yaml")
    with Recorder(tmp_path / "empty.mcap"):
        pass
    with pytest.raises(ConfigError, match="no /scene message"):
        load_scene(tmp_path / "empty.mcap")
