"""ONNX export: one self-contained file per phase that onnxruntime runs exactly as torch does."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import onnx
import pytest
import torch

from ahead.core.resampler import Resampler, Window
from ahead.core.scene import Scene
from ahead.core.transform import Features, HeadCentric
from ahead.model.export import FORMAT, check_onnx_against_torch, export_onnx
from ahead.model.net import IntentNet, ModelArgs, Target, UnifiedNet
from ahead.protocol.convert import frame_to_sample
from ahead.protocol.messages import Frame
from ahead.scene_io import load_scene
from ahead.synth.scripted import scripted_trials

ROOT = Path(__file__).resolve().parent.parent.parent
SMALL = {"dim": 32, "heads": 4, "hidden": 32}
CASES: list[tuple[str, Target]] = [
    ("decoupled", "object"),
    ("decoupled", "slot"),
    ("unified", "object"),
    ("unified", "slot"),
]

Exported = dict[tuple[str, str], tuple[IntentNet | UnifiedNet, Path]]


def small_net(kind: str, target: Target, seed: int = 0) -> IntentNet | UnifiedNet:
    torch.manual_seed(seed)
    if kind == "decoupled":
        return IntentNet(ModelArgs(target=target, **SMALL))
    return UnifiedNet(ModelArgs(kind="unified", target=None, **SMALL))


# Four dynamo exports in one module fixture: a loaded 2-core machine needs more than the default 120 s.
pytestmark = [pytest.mark.usefixtures("one_torch_thread"), pytest.mark.timeout(600)]


@pytest.fixture(scope="module")
def exported(tmp_path_factory: pytest.TempPathFactory) -> Exported:
    """Each case exported once for the whole module (an export takes seconds)."""
    out = tmp_path_factory.mktemp("onnx")
    unified = small_net("unified", "object", seed=1)
    result: Exported = {}
    for kind, target in CASES:
        net = unified if kind == "unified" else small_net(kind, target)
        assert net.training  # export must not leave the model in eval mode
        path = export_onnx(net, target, out / f"{kind}-{target}.onnx", metadata={"ahead.run": f"{kind}"})
        assert net.training
        result[(kind, target)] = (net, path)
    return result


def random_batch(
    batch: int, entity_dim: int, seed: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    hand = rng.normal(0.0, 0.3, (batch, 30, 21, 3)).astype(np.float32)
    head = rng.normal(0.0, 0.5, (batch, 30, 6)).astype(np.float32)
    entities = rng.normal(0.0, 0.5, (batch, 10, entity_dim)).astype(np.float32)
    mask = rng.random((batch, 10)) < 0.5  # any pattern, not only a prefix
    mask[np.arange(batch), rng.integers(0, 10, batch)] = True  # at least one valid candidate per row
    return hand, head, entities, mask


@pytest.mark.parametrize(("kind", "target"), CASES)
def test_onnx_matches_torch_at_any_batch(exported: Exported, kind: str, target: Target) -> None:
    net, path = exported[(kind, target)]
    dim = 27 if target == "object" else 4
    for batch in (1, 3, 17):
        diff = check_onnx_against_torch(net, target, path, random_batch(batch, dim, seed=batch))
        assert diff <= 1e-5, (kind, target, batch, diff)


def served_windows(scene: Scene, count: int) -> list[Features]:
    """Features exactly as the service computes them from a scripted pick-and-place."""
    frames = [
        m for m in scripted_trials(scene, [(scene.object_ids[1], scene.slot_ids[2])]) if isinstance(m, Frame)
    ]
    resampler, transform = Resampler(), HeadCentric()
    served = [
        transform(w, scene) for f in frames if isinstance(w := resampler.push(frame_to_sample(f)), Window)
    ]
    return [served[i] for i in np.linspace(0, len(served) - 1, count).astype(int)]


@pytest.fixture(scope="module")
def windows() -> list[Features]:
    return served_windows(load_scene(ROOT / "configs" / "scenes" / "tabletop.yaml"), 5)


@pytest.mark.parametrize(("kind", "target"), CASES)
def test_onnx_matches_torch_on_real_windows(
    exported: Exported, windows: list[Features], kind: str, target: Target
) -> None:
    net, path = exported[(kind, target)]
    entities = [w.objects if target == "object" else w.slots for w in windows]
    masks = [w.object_mask if target == "object" else w.slot_mask for w in windows]
    inputs = {
        "hand": np.stack([w.hand for w in windows]),
        "head": np.stack([w.head for w in windows]),
        "entities": np.stack(entities),
        "mask": np.stack(masks),
    }
    assert np.abs(inputs["hand"]).max() > 0.05  # real head-centric coordinates, not zeros
    assert check_onnx_against_torch(net, target, path, inputs) <= 1e-5
    # One window at a time, the way the plugin runs it.
    one = {k: v[2:3] for k, v in inputs.items()}
    assert check_onnx_against_torch(net, target, path, one) <= 1e-5


def test_one_file_with_metadata_and_named_io(exported: Exported) -> None:
    for (kind, target), (net, path) in exported.items():
        assert [p.name for p in path.parent.iterdir() if p.name.startswith(path.name)] == [path.name]
        assert not path.with_name(path.name + ".data").exists()
        model = onnx.load(str(path), load_external_data=False)
        assert not any(t.external_data for t in model.graph.initializer)
        meta = {p.key: p.value for p in model.metadata_props}
        assert meta["ahead.format"] == FORMAT and meta["ahead.version"] == "1"
        assert meta["ahead.target"] == target
        assert ModelArgs.model_validate_json(meta["ahead.model_args"]) == net.args
        assert meta["ahead.run"] == kind
        inputs = {i.name: i.type.tensor_type for i in model.graph.input}
        assert list(inputs) == ["hand", "head", "entities", "mask"]
        assert inputs["mask"].elem_type == onnx.TensorProto.BOOL
        assert inputs["hand"].elem_type == onnx.TensorProto.FLOAT
        dims = [d.dim_value or d.dim_param for d in inputs["entities"].shape.dim]
        assert isinstance(dims[0], str) and dims[1:] == [10, 27 if target == "object" else 4]
        assert [o.name for o in model.graph.output] == ["probs", "logits"]


def test_wrong_target_is_refused(tmp_path: Path) -> None:
    net = small_net("decoupled", "object")
    with pytest.raises(ValueError, match="predicts objects"):
        export_onnx(net, "slot", tmp_path / "x.onnx")
    with pytest.raises(ValueError, match="'object' or 'slot'"):
        export_onnx(net, "hand", tmp_path / "x.onnx")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="set by the exporter"):
        export_onnx(net, "object", tmp_path / "x.onnx", metadata={"ahead.target": "slot"})
    assert not list(tmp_path.iterdir())
