"""The ``ahead`` intent plugin serves exported ONNX models with onnxruntime alone."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import onnx
import pytest
import torch
from ahead_plugins.intent import learned
from ahead_plugins.intent.learned import AheadConfig, AheadIntent

from ahead.core.resampler import Resampler, Window
from ahead.core.transform import Features, HeadCentric
from ahead.errors import ConfigError, PluginError
from ahead.model.export import export_onnx
from ahead.model.net import IntentNet, ModelArgs, Target
from ahead.plugins import INTENT, Phase
from ahead.protocol.convert import frame_to_sample
from ahead.protocol.messages import Frame
from ahead.scene_io import load_scene
from ahead.synth.scripted import scripted_trials

ROOT = Path(__file__).resolve().parent.parent.parent
TABLETOP = ROOT / "configs" / "scenes" / "tabletop.yaml"

Models = dict[Phase, tuple[IntentNet, Path]]


pytestmark = pytest.mark.usefixtures("one_torch_thread")


@pytest.fixture(scope="module")
def models(tmp_path_factory: pytest.TempPathFactory) -> Models:
    """A small decoupled object model and slot model, exported once for the module."""
    out = tmp_path_factory.mktemp("weights")
    result: Models = {}
    for seed, phase in enumerate(Phase):
        target: Target = "object" if phase is Phase.OBJECT else "slot"
        torch.manual_seed(seed)
        net = IntentNet(ModelArgs(target=target, dim=32, heads=4, hidden=32)).eval()
        result[phase] = (net, export_onnx(net, target, out / f"ahead-{target}.onnx"))
    return result


@pytest.fixture(scope="module")
def windows() -> list[Features]:
    """Features as the service computes them, along a scripted pick-and-place."""
    scene = load_scene(TABLETOP)
    frames = [
        m for m in scripted_trials(scene, [(scene.object_ids[2], scene.slot_ids[4])]) if isinstance(m, Frame)
    ]
    resampler, transform = Resampler(), HeadCentric()
    served = [
        transform(w, scene) for f in frames if isinstance(w := resampler.push(frame_to_sample(f)), Window)
    ]
    return [served[i] for i in np.linspace(0, len(served) - 1, 4).astype(int)]


def plugin_for(models: Models, **extra: object) -> AheadIntent:
    """The model alone (no fusion gate, no adaptation) unless ``extra`` says otherwise."""
    extra = {"fusion": None, "adapt": False, **extra}
    config = AheadConfig(object_model=models[Phase.OBJECT][1], slot_model=models[Phase.SLOT][1], **extra)
    return AheadIntent(config)


def torch_probs(net: IntentNet, f: Features, phase: Phase) -> np.ndarray:
    entities, mask = (f.objects, f.object_mask) if phase is Phase.OBJECT else (f.slots, f.slot_mask)
    arrays = (f.hand, f.head, entities, mask)
    with torch.no_grad():
        logits = net(*(torch.from_numpy(np.array(a)[None]) for a in arrays))[0]
    return torch.softmax(logits[torch.from_numpy(np.array(mask))].double(), dim=0).numpy()


def with_masks(f: Features, objects: int, slots: int) -> Features:
    return Features(
        t=f.t,
        hand=f.hand,
        head=f.head,
        objects=f.objects,
        object_mask=np.arange(10) < objects,
        slots=f.slots,
        slot_mask=np.arange(10) < slots,
    )


def test_predict_matches_the_torch_model_in_each_phase(models: Models, windows: list[Features]) -> None:
    plugin = plugin_for(models, smooth_s=0.0)
    for f in windows:
        for phase in Phase:
            probs = plugin.predict(f, phase)
            assert probs.dtype == np.float64 and probs.shape == (6,)
            assert abs(probs.sum() - 1.0) < 1e-12 and (probs >= 0).all()
            # Each phase is served by its own model: it matches that model, not the other one.
            assert np.abs(probs - torch_probs(models[phase][0], f, phase)).max() <= 1e-5
    f = with_masks(windows[0], objects=3, slots=5)
    for phase, n in ((Phase.OBJECT, 3), (Phase.SLOT, 5)):
        probs = plugin.predict(f, phase)
        assert probs.shape == (n,)
        assert np.abs(probs - torch_probs(models[phase][0], f, phase)).max() <= 1e-5


def test_no_candidates_gives_an_empty_distribution(models: Models, windows: list[Features]) -> None:
    plugin = plugin_for(models, threads=2)
    f = with_masks(windows[1], objects=0, slots=0)
    assert plugin.predict(f, Phase.OBJECT).shape == (0,)
    assert plugin.predict(f, Phase.SLOT).shape == (0,)


def test_a_missing_model_names_the_key_and_the_fix(tmp_path: Path, models: Models) -> None:
    missing = tmp_path / "nope.onnx"
    with pytest.raises(PluginError, match=r"intent\.object_model: no model at .*nope\.onnx.*ahead export"):
        AheadIntent(AheadConfig(object_model=missing, slot_model=models[Phase.SLOT][1]))
    with pytest.raises(PluginError, match=r"intent\.slot_model: no model at"):
        AheadIntent(AheadConfig(object_model=models[Phase.OBJECT][1], slot_model=Path("weights/nope.onnx")))


def test_relative_paths_resolve_from_the_cwd_then_the_repository(
    models: Models, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    folder = models[Phase.OBJECT][1].parent
    monkeypatch.chdir(folder)
    AheadIntent(AheadConfig(object_model=Path("ahead-object.onnx"), slot_model=Path("ahead-slot.onnx")))
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(learned, "ROOT", folder.parent)
    rel = Path(folder.name)
    AheadIntent(
        AheadConfig(object_model=rel / "ahead-object.onnx", slot_model=rel / "ahead-slot.onnx", fusion=None)
    )


def test_a_model_for_the_other_phase_is_refused(models: Models) -> None:
    slot = models[Phase.SLOT][1]
    with pytest.raises(PluginError, match=r"intent\.object_model: .* predicts 'slot' candidates"):
        AheadIntent(AheadConfig(object_model=slot, slot_model=slot))


def test_a_foreign_onnx_file_is_refused(tmp_path: Path, models: Models) -> None:
    x = onnx.helper.make_tensor_value_info("x", onnx.TensorProto.FLOAT, [1])
    y = onnx.helper.make_tensor_value_info("y", onnx.TensorProto.FLOAT, [1])
    graph = onnx.helper.make_graph([onnx.helper.make_node("Identity", ["x"], ["y"])], "g", [x], [y])
    path = tmp_path / "foreign.onnx"
    onnx.save(onnx.helper.make_model(graph, opset_imports=[onnx.helper.make_opsetid("", 18)]), str(path))
    with pytest.raises(PluginError, match="not an AHEAD intent model"):
        AheadIntent(AheadConfig(object_model=path, slot_model=models[Phase.SLOT][1]))
    garbage = tmp_path / "garbage.onnx"
    garbage.write_bytes(b"not a model")
    with pytest.raises(PluginError, match=r"intent\.object_model: .* not a readable ONNX model"):
        AheadIntent(AheadConfig(object_model=garbage, slot_model=models[Phase.SLOT][1]))


def test_serving_does_not_import_torch(models: Models) -> None:
    code = textwrap.dedent(
        f"""
        import sys
        import numpy as np
        from pathlib import Path
        from ahead.core.transform import Features
        from ahead.plugins import INTENT, Phase
        from ahead_plugins.intent.learned import AheadConfig, AheadIntent
        plugin = AheadIntent(AheadConfig(object_model=Path({str(models[Phase.OBJECT][1])!r}),
                                         slot_model=Path({str(models[Phase.SLOT][1])!r})))
        f = Features(t=0.0, hand=np.ones((30, 21, 3), np.float32), head=np.ones((30, 6), np.float32),
                     objects=np.ones((10, 27), np.float32), object_mask=np.arange(10) < 4,
                     slots=np.ones((10, 4), np.float32), slot_mask=np.arange(10) < 2)
        assert plugin.predict(f, Phase.OBJECT).shape == (4,)
        assert plugin.predict(f, Phase.SLOT).shape == (2,)
        assert "ahead" in INTENT.names()
        assert "torch" not in sys.modules, "serving imported torch"
        print("ok")
        """
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "ok"


def test_found_through_the_registry(models: Models) -> None:
    assert INTENT.get("ahead") is AheadIntent
    spec = {
        "type": "ahead",
        "object_model": str(models[Phase.OBJECT][1]),
        "slot_model": str(models[Phase.SLOT][1]),
        "threads": 1,
    }
    config = INTENT.config(spec, "intent")
    assert isinstance(config, AheadConfig) and config.object_model == models[Phase.OBJECT][1]
    assert isinstance(INTENT.create(config), AheadIntent)
    with pytest.raises(ConfigError, match=r"intent\.threads: Input should be greater than or equal to 1"):
        INTENT.config({**spec, "threads": 0}, "intent")
    with pytest.raises(ConfigError, match=r"intent\.object_modle: Extra inputs are not permitted"):
        INTENT.config({**spec, "object_modle": "x.onnx"}, "intent")
    defaults = AheadConfig()
    assert defaults.object_model == Path("weights/ahead-object.onnx")
    assert defaults.slot_model == Path("weights/ahead-slot.onnx")


def test_smoothing_averages_log_probabilities_over_time_and_restarts(
    models: Models, windows: list[Features]
) -> None:
    raw, smooth = plugin_for(models, smooth_s=0.0), plugin_for(models, smooth_s=0.2)
    a, b = windows[0], windows[-1]
    # the first frame of a phase is the model's own answer
    assert np.allclose(smooth.predict(a, Phase.OBJECT), raw.predict(a, Phase.OBJECT))
    later = Features(**{**vars(b), "t": a.t + 0.05})
    mixed = smooth.predict(later, Phase.OBJECT)
    keep = np.exp(-0.05 / 0.2)
    want = np.exp(
        keep * np.log(raw.predict(a, Phase.OBJECT)) + (1 - keep) * np.log(raw.predict(b, Phase.OBJECT))
    )
    assert np.allclose(mixed, want / want.sum(), atol=1e-9)
    # a new phase, or a new scene, starts afresh
    assert np.allclose(smooth.predict(later, Phase.SLOT), raw.predict(later, Phase.SLOT))
    smooth.set_scene(load_scene(TABLETOP))
    assert np.allclose(smooth.predict(later, Phase.OBJECT), raw.predict(later, Phase.OBJECT))
