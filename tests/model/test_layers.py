"""The model's building blocks against their definitions, written out the slow way."""

from __future__ import annotations

import math

import pytest
import torch

from ahead.core.hand import EDGES21, NUM_JOINTS
from ahead.model.layers import GATv2, hand_edges, sinusoidal
from ahead.model.net import ModelArgs, PhaseView, UnifiedNet, build


@pytest.fixture(autouse=True)
def _one_thread() -> None:
    torch.manual_seed(0)


def _gatv2_reference(layer: GATv2, x: torch.Tensor) -> torch.Tensor:
    """GATv2 (Brody et al.) node by node, one graph (N, in) -> (N, out)."""
    h, c = layer.heads, layer.head_dim
    xs, xt = layer.lin(x).chunk(2, dim=-1)
    neighbours: dict[int, list[int]] = {i: [i] for i in range(NUM_JOINTS)}
    for a, b in EDGES21:
        neighbours[a].append(b)
        neighbours[b].append(a)
    out = torch.zeros(NUM_JOINTS, h * c)
    for i in range(NUM_JOINTS):
        for k in range(h):
            sl = slice(k * c, (k + 1) * c)
            logits = torch.stack(
                [
                    layer.att[k] @ torch.nn.functional.leaky_relu(xs[j, sl] + xt[i, sl], 0.2)
                    for j in neighbours[i]
                ]
            )
            alpha = torch.softmax(logits, dim=0)
            out[i, sl] = sum(a * xs[j, sl] for a, j in zip(alpha, neighbours[i], strict=True))
    return out + layer.bias


@pytest.mark.parametrize("training", [True, False])
def test_gatv2_matches_its_definition(training: bool) -> None:
    src, dst = hand_edges()
    layer = GATv2(3, 16, 4, src, dst)
    with torch.no_grad():
        layer.att.mul_(5.0)  # sharper attention than at initialisation, so a wrong softmax shows
        layer.bias.normal_()
    layer.train(training)
    x = torch.randn(2, 3, NUM_JOINTS, 3)
    got = layer(x)
    for b in range(2):
        for t in range(3):
            torch.testing.assert_close(got[b, t], _gatv2_reference(layer, x[b, t]), atol=1e-5, rtol=1e-5)


def test_hand_graph_is_the_tree_both_ways_with_self_loops() -> None:
    src, dst = hand_edges()
    pairs = set(zip(src.tolist(), dst.tolist(), strict=True))
    assert len(pairs) == len(src) == 2 * len(EDGES21) + NUM_JOINTS
    assert all((a, b) in pairs and (b, a) in pairs for a, b in EDGES21)


def test_sinusoidal_encoding() -> None:
    pe = sinusoidal(30, 128)
    assert pe.shape == (30, 128)
    assert pe[0, 0::2].abs().max() == 0 and torch.allclose(pe[0, 1::2], torch.ones(64))
    assert math.isclose(float(pe[1, 0]), math.sin(1.0), rel_tol=1e-6)


@pytest.mark.parametrize("norm_first", [False, True])
def test_padded_candidates_change_nothing_and_get_no_probability(norm_first: bool) -> None:
    net = build(ModelArgs(target="object", dim=32, hidden=32, norm_first=norm_first)).eval()
    hand, head = torch.randn(2, 30, 21, 3) * 0.3, torch.randn(2, 30, 6)
    objects = torch.randn(2, 10, 27)
    mask = torch.zeros(2, 10, dtype=torch.bool)
    mask[:, :6] = True
    logits = net(hand, head, objects, mask)
    probs = torch.softmax(logits, -1)
    assert torch.all(probs[:, 6:] < 1e-30)
    # Whatever sits in the padded rows, the valid candidates' logits stay the same.
    garbage = objects.clone()
    garbage[:, 6:] = torch.randn(2, 4, 27) * 10
    torch.testing.assert_close(net(hand, head, garbage, mask)[:, :6], logits[:, :6])


def test_unified_branches_share_the_hand_encoder() -> None:
    net = build(ModelArgs(kind="unified", target=None, dim=32, hidden=32))
    assert isinstance(net, UnifiedNet)
    net.eval()
    hand, head = torch.randn(3, 30, 21, 3), torch.randn(3, 30, 6)
    slots, mask = torch.randn(3, 10, 4), torch.ones(3, 10, dtype=torch.bool)
    objects = torch.randn(3, 10, 27)
    o, s = net.both(hand, head, objects, mask, slots, mask)
    torch.testing.assert_close(PhaseView(net, "slot")(hand, head, slots, mask), s)
    torch.testing.assert_close(PhaseView(net, "object")(hand, head, objects, mask), o)
    with pytest.raises(ValueError, match="decoupled"):
        build(ModelArgs(kind="decoupled", target=None))
