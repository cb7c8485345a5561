"""Batches of windows: torch views of a WindowSet, the augmentation of a batch, and a batch's loss.

Augmentation, for people and motion the model has not seen: a random rotation of the whole window
about the head's vertical axis (the head-centric frame turns with the head, so an operator who turns
their head further than our synthetic ones puts the scene at other bearings), tracking noise on the
joints, and a random order of the candidates (the entity tokens carry positional encodings; the
order of a scene's objects means nothing).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
import torch
from pydantic import BaseModel, ConfigDict, Field
from torch import Tensor

from ahead.data.windows import WindowPhase, WindowSet
from ahead.model.net import IntentNet, UnifiedNet


class AugmentConfig(BaseModel):
    """How training batches are varied (``augment`` of the training config)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    yaw_deg: float = Field(
        default=45.0,
        ge=0,
        description="uniform rotation about the head's up axis: people turn their heads differently",
    )
    joint_noise_m: float = Field(default=0.002, ge=0, description="per-joint Gaussian tracking noise")
    permute: bool = Field(default=True, description="shuffle the order of the valid candidates")


class Tensors:
    """Zero-copy torch views of a WindowSet and the batch preparation (augmentation) on them."""

    def __init__(self, windows: WindowSet, weight: npt.NDArray[np.float32] | None = None) -> None:
        """``weight`` (W,): each window's loss weight (None: all 1)."""
        self.weight = torch.from_numpy(weight) if weight is not None else None
        self.hand = torch.from_numpy(windows.hand)
        self.head = torch.from_numpy(windows.head)
        self.objects = torch.from_numpy(windows.objects)
        self.object_mask = torch.from_numpy(windows.object_mask)
        self.slots = torch.from_numpy(windows.slots)
        self.slot_mask = torch.from_numpy(windows.slot_mask)
        self.object_target = torch.from_numpy(windows.object_target)
        self.slot_target = torch.from_numpy(windows.slot_target)
        self.pre = torch.from_numpy(windows.phase == WindowPhase.PRE_GRASP)

    def batch(self, idx: Tensor, aug: AugmentConfig | None, gen: torch.Generator | None) -> dict[str, Tensor]:
        hand = self.hand[idx].clone()
        head = self.head[idx].clone()
        objects = self.objects[idx].clone()
        slots = self.slots[idx].clone()
        object_mask, slot_mask = self.object_mask[idx], self.slot_mask[idx]
        object_target, slot_target = self.object_target[idx], self.slot_target[idx]
        if aug is not None:
            n = idx.numel()
            if aug.yaw_deg > 0:
                yaw = (torch.rand(n, generator=gen) * 2 - 1) * math.radians(aug.yaw_deg)
                hand = rotate_yaw(hand, yaw)
                head = torch.cat([rotate_yaw(head[..., :3], yaw), rotate_yaw(head[..., 3:], yaw)], dim=-1)
                objects = rotate_yaw(objects.unflatten(-1, (-1, 3)), yaw).flatten(-2)
                slots = torch.cat([rotate_yaw(slots[..., :3], yaw), slots[..., 3:]], dim=-1)
            if aug.joint_noise_m > 0:
                hand = hand + torch.randn(hand.shape, generator=gen) * aug.joint_noise_m
            if aug.permute:
                objects, object_mask, object_target = permute_candidates(
                    objects, object_mask, object_target, gen
                )
                slots, slot_mask, slot_target = permute_candidates(slots, slot_mask, slot_target, gen)
        out = {
            "hand": hand,
            "head": head,
            "objects": objects,
            "object_mask": object_mask,
            "slots": slots,
            "slot_mask": slot_mask,
            "object_target": object_target,
            "slot_target": slot_target,
            "pre": self.pre[idx],
        }
        if self.weight is not None:
            out["weight"] = self.weight[idx]
        return out


def near_weights(
    windows: WindowSet, target: str, weight: float, band: tuple[float, float]
) -> npt.NDArray[np.float32] | None:
    """Loss weights (W,): ``weight`` where the palm is ``band`` metres from the window's true target
    (the object before the grasp, the slot after it; ``target`` "unified" takes each window's own)."""
    if weight == 1.0:
        return None
    pre = windows.phase == WindowPhase.PRE_GRASP
    if target == "object":
        d = windows.dist_object
    elif target == "slot":
        d = windows.dist_slot
    else:
        d = np.where(pre, windows.dist_object, windows.dist_slot)
    near = (d >= band[0]) & (d < band[1])
    return np.where(near, weight, 1.0).astype(np.float32)


def rotate_yaw(points: Tensor, yaw: Tensor) -> Tensor:
    """Rotate (n, ..., 3) points about y by yaw (n,): y is up in the head-centric frame, whose axes are
    the head's own (Unity's: x right, y up, z forward)."""
    c, s = torch.cos(yaw), torch.sin(yaw)
    shape = (-1,) + (1,) * (points.dim() - 2)
    c, s = c.view(shape), s.view(shape)
    x, y, z = points.unbind(-1)
    return torch.stack([c * x + s * z, y, c * z - s * x], dim=-1)


def permute_candidates(
    entities: Tensor, mask: Tensor, target: Tensor, gen: torch.Generator | None
) -> tuple[Tensor, Tensor, Tensor]:
    """Shuffle the valid candidates of each row (padding stays last) and follow the target."""
    keys = torch.rand(mask.shape, generator=gen).masked_fill(~mask, 2.0)
    order = keys.argsort(dim=1)  # new position -> old index
    entities = entities.gather(1, order.unsqueeze(-1).expand_as(entities))
    mask = mask.gather(1, order)
    target = (order == target.unsqueeze(1)).int().argmax(dim=1)
    return entities, mask, target


def batch_loss(net: IntentNet | UnifiedNet, b: dict[str, Tensor]) -> tuple[Tensor, Tensor, int]:
    """Summed cross-entropy (each window times its ``weight`` where the batch has one), number of
    correct Top-1 predictions, and windows in the batch."""
    weight = b.get("weight")

    def ce(logits: Tensor, target: Tensor, reduction: str = "sum", rows: Tensor | None = None) -> Tensor:
        loss = torch.nn.functional.cross_entropy(logits, target, reduction="none")
        if weight is not None:
            loss = loss * (weight if rows is None else weight[rows])
        return loss.sum()

    n = int(b["hand"].shape[0])
    if isinstance(net, UnifiedNet):
        encoded = net.hand(b["hand"], b["head"])
        pre = b["pre"]
        loss = encoded.new_zeros(())
        correct = torch.zeros((), dtype=torch.long, device=encoded.device)
        for rows, branch, ent, mask, tgt in (
            (pre, net.object, "objects", "object_mask", "object_target"),
            (~pre, net.slot, "slots", "slot_mask", "slot_target"),
        ):
            if bool(rows.any()):
                logits = branch(encoded[rows], b[ent][rows], b[mask][rows]).float()
                loss = loss + ce(logits, b[tgt][rows], rows=rows)
                correct = correct + (logits.argmax(1) == b[tgt][rows]).sum()
        return loss, correct, n
    target = net.args.target
    ent, mask, tgt = (
        ("objects", "object_mask", "object_target")
        if target == "object"
        else ("slots", "slot_mask", "slot_target")
    )
    logits = net(b["hand"], b["head"], b[ent], b[mask]).float()
    return ce(logits, b[tgt], reduction="sum"), (logits.argmax(1) == b[tgt]).sum(), n
