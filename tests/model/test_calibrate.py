"""Temperature scaling: the fit finds the temperature that generated the labels, and folding it into
the weights divides the logits by it."""

from __future__ import annotations

import pytest
import torch

from ahead.model.calibrate import fit_temperature, fold_temperature
from ahead.model.net import ModelArgs, build


def test_the_fit_recovers_the_temperature_of_the_labels() -> None:
    g = torch.Generator().manual_seed(0)
    logits = torch.randn(20000, 6, generator=g) * 3
    labels = torch.multinomial(torch.softmax(logits / 2.5, -1), 1, generator=g).squeeze(1)
    assert fit_temperature(logits, labels) == pytest.approx(2.5, rel=0.05)


@pytest.mark.parametrize("kind", ["decoupled", "relational"])
def test_folding_divides_the_logits(kind: str) -> None:
    torch.manual_seed(0)
    net = build(ModelArgs(kind=kind, target="slot", dim=16, heads=2, hidden=16)).eval()  # type: ignore[arg-type]
    hand, head = torch.randn(3, 30, 21, 3) * 0.1, torch.randn(3, 30, 6)
    slots, mask = torch.randn(3, 10, 4), torch.ones(3, 10, dtype=torch.bool)
    with torch.no_grad():
        before = net(hand, head, slots, mask)
        fold_temperature(net, 2.0)  # type: ignore[arg-type]
        after = net(hand, head, slots, mask)
    centred = lambda x: x - x.mean(-1, keepdim=True)  # noqa: E731 - softmax ignores a shared offset
    assert torch.allclose(centred(after), centred(before) / 2.0, atol=1e-4)
