"""The model's building blocks against their definitions, written out the slow way."""

from __future__ import annotations

import math

import pytest
import torch

from ahead.core.hand import EDGES21, NUM_JOINTS
from ahead.model.layers import GATv2, GATv2Reference, forest_parents, hand_edges, sinusoidal
from ahead.model.net import ModelArgs, PhaseView, UnifiedNet, build


@pytest.fixture(autouse=True)
def _one_thread() -> None:
    torch.manual_seed(0)


def _gatv2_reference(layer: GATv2 | GATv2Reference, x: torch.Tensor) -> torch.Tensor:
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


@pytest.mark.parametrize("cls", [GATv2, GATv2Reference])
@pytest.mark.parametrize("in_dim", [3, 16])  # GATv2: the direct path (narrow input) and the gather path
@pytest.mark.parametrize("training", [True, False])
def test_gatv2_matches_its_definition(cls: type[GATv2 | GATv2Reference], in_dim: int, training: bool) -> None:
    src, dst = hand_edges()
    layer = cls(in_dim, 16, 4, src, dst)
    with torch.no_grad():
        layer.att.mul_(5.0)  # sharper attention than at initialisation, so a wrong softmax shows
        layer.bias.normal_()
    layer.train(training)
    x = torch.randn(2, 3, NUM_JOINTS, in_dim)
    got = layer(x)
    for b in range(2):
        for t in range(3):
            torch.testing.assert_close(got[b, t], _gatv2_reference(layer, x[b, t]), atol=1e-5, rtol=1e-5)


def _forward_and_grads(
    layer: GATv2 | GATv2Reference, x: torch.Tensor, weights: torch.Tensor
) -> list[torch.Tensor]:
    layer.zero_grad()
    x = x.clone().requires_grad_()
    y = layer(x)
    (y * weights).sum().backward()
    grads = [p.grad for p in (layer.lin.weight, layer.att, layer.bias)]
    assert x.grad is not None and all(g is not None for g in grads)
    return [y.detach(), x.grad, *(g for g in grads if g is not None)]


@pytest.mark.parametrize("in_dim", [3, 16, 128])
@pytest.mark.parametrize("training", [True, False])
def test_gatv2_equals_the_reference_implementation_forward_and_gradients(in_dim: int, training: bool) -> None:
    src, dst = hand_edges()
    ref = GATv2Reference(in_dim, 32, 4, src, dst)
    with torch.no_grad():
        ref.att.mul_(5.0)
        ref.bias.normal_()
    new = GATv2(in_dim, 32, 4, src, dst)
    assert new.state_dict().keys() == ref.state_dict().keys() == {"lin.weight", "att", "bias"}
    new.load_state_dict(ref.state_dict())  # checkpoints of the previous implementation load as they are
    new.train(training)
    ref.train(training)
    x = torch.randn(3, 5, NUM_JOINTS, in_dim)
    weights = torch.randn(3, 5, NUM_JOINTS, 32)  # a loss that reaches every output differently
    # float32: equal within rounding (gradients of size ~100 summed in another order differ by ~1e-4)
    for a, b in zip(_forward_and_grads(new, x, weights), _forward_and_grads(ref, x, weights), strict=True):
        torch.testing.assert_close(a, b, atol=2e-4 * float(b.abs().max()), rtol=0)
    # float64: the same function, to rounding
    new, ref, x, weights = new.double(), ref.double(), x.double(), weights.double()
    got, expected = _forward_and_grads(new, x, weights), _forward_and_grads(ref, x, weights)
    for name, a, b in zip(("out", "x", "lin.weight", "att", "bias"), got, expected, strict=True):
        torch.testing.assert_close(a, b, atol=1e-10, rtol=1e-10, msg=name)


def test_gatv2_on_another_forest_equals_the_reference() -> None:
    # Two trees, roots not at index 0 once re-rooted: 0-3, 3-1, 3-4, 4-2 and 5-6.
    tree = [(0, 3), (3, 1), (3, 4), (4, 2), (5, 6)]
    pairs = tree + [(b, a) for a, b in tree] + [(j, j) for j in range(7)]
    src = torch.tensor([p[0] for p in pairs])
    dst = torch.tensor([p[1] for p in pairs])
    assert forest_parents(src, dst, 7).tolist() == [0, 3, 4, 0, 3, 5, 5]
    ref = GATv2Reference(4, 8, 2, src, dst)
    with torch.no_grad():
        ref.att.mul_(5.0)
    new = GATv2(4, 8, 2, src, dst)
    new.load_state_dict(ref.state_dict())
    new, ref = new.double(), ref.double()
    x = torch.randn(6, 7, 4, dtype=torch.float64)
    weights = torch.randn(6, 7, 8, dtype=torch.float64)
    for a, b in zip(_forward_and_grads(new, x, weights), _forward_and_grads(ref, x, weights), strict=True):
        torch.testing.assert_close(a, b, atol=1e-10, rtol=1e-10)


@pytest.mark.parametrize(
    "pairs",
    [
        [(0, 1), (1, 0), (1, 2), (2, 1), (2, 0), (0, 2)],  # a cycle
        [(0, 1)],  # one direction only
        [(0, 1), (1, 0)],  # no self loops
    ],
)
def test_gatv2_needs_an_undirected_forest_with_self_loops(pairs: list[tuple[int, int]]) -> None:
    loops = [(j, j) for j in range(3)] if len(pairs) != 2 else []
    src = torch.tensor([p[0] for p in pairs + loops])
    dst = torch.tensor([p[1] for p in pairs + loops])
    with pytest.raises(ValueError):
        GATv2(3, 4, 2, src, dst)
    GATv2Reference(3, 4, 2, src, dst)  # the general implementation takes any graph


def test_gatv2_runs_in_float32_under_cpu_autocast() -> None:
    src, dst = hand_edges()
    layer = GATv2(3, 16, 4, src, dst)
    x = torch.randn(2, 3, NUM_JOINTS, 3)
    with torch.autocast("cpu", dtype=torch.bfloat16):
        got = layer(x)
    assert got.dtype == torch.float32
    torch.testing.assert_close(got, layer(x))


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
