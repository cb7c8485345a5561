"""The relational variant: its goal features match the numpy baseline's, it ignores candidate order
and padding, and it exports to ONNX with the paper model's interface."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from ahead.core.goal import goal_features
from ahead.model.net import ModelArgs, build
from ahead.model.relational import keyframes

SMALL = {"kind": "relational", "dim": 16, "heads": 2, "hidden": 16, "dropout": 0.0}


def _inputs(target: str, b: int = 4, seed: int = 0) -> tuple[torch.Tensor, ...]:
    g = torch.Generator().manual_seed(seed)
    t = torch.linspace(0, 1, 30)[None, :, None, None]
    hand = torch.randn(b, 1, 21, 3, generator=g) * 0.05 + t * torch.randn(b, 1, 1, 3, generator=g) * 0.2
    head = torch.cat(
        [torch.randn(b, 30, 3, generator=g) * 0.01, torch.tensor([0.0, 0.0, 1.0]).expand(b, 30, 3)], -1
    )
    dim = 27 if target == "object" else 4
    entities = torch.randn(b, 10, dim, generator=g) * 0.3
    mask = torch.zeros(b, 10, dtype=torch.bool)
    mask[:, :6] = True
    return hand, head, entities, mask


def test_keyframes_end_at_the_last_frame_and_leave_room_for_the_velocity() -> None:
    k = keyframes(30, 6)
    assert k[-1] == 29 and k[0] >= 3 and k == sorted(set(k)) and len(k) == 6


@pytest.mark.parametrize("target", ["object", "slot"])
def test_goal_features_in_torch_equal_the_baselines(target: str) -> None:
    net = build(ModelArgs(target=target, **SMALL))  # type: ignore[arg-type]
    hand, head, entities, _ = _inputs(target)
    mine = net.core.goal_features(hand, head, entities[..., :3]).numpy()
    theirs = goal_features(hand.numpy(), head.numpy(), entities[..., :3].numpy())
    assert np.allclose(mine, theirs, atol=1e-5)


@pytest.mark.parametrize("target", ["object", "slot"])
def test_order_of_candidates_and_padding_do_not_matter(target: str) -> None:
    torch.manual_seed(0)
    net = build(ModelArgs(target=target, **SMALL)).eval()  # type: ignore[arg-type]
    hand, head, entities, mask = _inputs(target)
    with torch.no_grad():
        out = net(hand, head, entities, mask)
        order = torch.tensor([3, 0, 5, 1, 4, 2, 6, 7, 8, 9])
        permuted = net(hand, head, entities[:, order], mask[:, order])
        junk = entities.clone()
        junk[:, 6:] = 5.0  # whatever the padding holds
        padded = net(hand, head, junk, mask)
    assert torch.allclose(permuted, out[:, order], atol=1e-5)
    assert torch.allclose(padded[:, :6], out[:, :6], atol=1e-5)
    assert torch.all(out[:, 6:] <= -1e3)


def test_it_trains_and_exports_like_the_paper_model(tmp_path: Path) -> None:
    import onnxruntime as ort

    from ahead.model.export import export_onnx

    torch.manual_seed(0)
    net = build(ModelArgs(target="slot", **SMALL))
    hand, head, entities, mask = _inputs("slot", b=32)
    target = torch.zeros(32, dtype=torch.long)
    opt = torch.optim.AdamW(net.parameters(), lr=3e-3)
    first = None
    for _ in range(30):
        loss = torch.nn.functional.cross_entropy(net(hand, head, entities, mask), target)
        first = float(loss.detach()) if first is None else first
        opt.zero_grad()
        loss.backward()
        opt.step()
    assert float(loss.detach()) < 0.5 * first
    net.eval()
    path = export_onnx(net, "slot", tmp_path / "slot.onnx")
    session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    feeds = {
        "hand": hand[:1].numpy(),
        "head": head[:1].numpy(),
        "entities": entities[:1].numpy(),
        "mask": mask[:1].numpy(),
    }
    probs = session.run(["probs"], feeds)[0]
    with torch.no_grad():
        want = torch.softmax(net(hand[:1], head[:1], entities[:1], mask[:1]), -1).numpy()
    assert np.allclose(probs, want, atol=1e-4)
