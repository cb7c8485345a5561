"""The intent model of paper III-C: hand encoder (A), entity encoder (B/C), fusion (D), head (E).

``IntentNet`` is one phase-specific model (the *Decoupled* design trains one for objects and one for
slots). ``UnifiedNet`` shares the hand encoder between an object and a slot branch. Both take
head-centric windows exactly as :class:`ahead.core.transform.Features` holds them, batched, and
return masked logits: padded candidates get -1e4, so a softmax gives them no probability.
"""

from __future__ import annotations

from typing import Literal

import torch
from pydantic import BaseModel, ConfigDict, Field
from torch import Tensor, nn

from ahead.core.scene import MAX_ENTITIES, OBJECT_DIM, SLOT_DIM
from ahead.model.layers import Block, GATv2, hand_edges, mlp, sinusoidal

Target = Literal["object", "slot"]
ENTITY_DIM: dict[str, int] = {"object": OBJECT_DIM, "slot": SLOT_DIM}
HEAD_DIM = 6
MASKED = -1e4


class ModelArgs(BaseModel):
    """Everything needed to rebuild a model; stored in every checkpoint. Defaults are the paper's."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    kind: Literal["decoupled", "unified", "relational"] = Field(
        default="decoupled",
        description="decoupled/unified: the paper's networks; relational: the candidate-relative variant "
        "(ahead/model/relational.py), one model per phase like decoupled",
    )
    target: Target | None = Field(default="object", description="decoupled only: what it predicts")
    dim: int = Field(default=128, description="D, feature size of every block")
    heads: int = Field(default=4, description="attention heads (GATv2 and fusion)")
    hidden: int = Field(default=128, description="MLP hidden size")
    dropout: float = 0.1
    fusion_layers: int = Field(default=1, ge=1, description="layers of each attention in the fusion")
    norm_first: bool = Field(
        default=True, description="pre-norm attention blocks (train faster from scratch)"
    )
    position_scale: float = Field(
        default=10.0,
        gt=0,
        description="model units per metre of every position: cm-scale gaps become visible",
    )
    frames: int = 30
    max_entities: int = MAX_ENTITIES
    relational_layers: int = Field(default=2, ge=0, description="relational: candidate self-attention layers")
    keyframes: int = Field(default=6, ge=2, le=30, description="relational: key frames of the window")
    goal_prior: bool = Field(default=True, description="relational: add the linear goal-feature logit")


class HandEncoder(nn.Module):
    """(A): two GATv2 layers per frame, mean over joints, concat head features, MLP -> (B, T, D)."""

    def __init__(self, args: ModelArgs) -> None:
        super().__init__()
        src, dst = hand_edges()
        self.gat1 = GATv2(3, args.dim, args.heads, src, dst)
        self.gat2 = GATv2(args.dim, args.dim, args.heads, src, dst)
        self.drop = nn.Dropout(args.dropout)
        self.mlp = mlp([args.dim + HEAD_DIM, args.hidden, args.dim], args.dropout)
        self.scale = args.position_scale

    def forward(self, hand: Tensor, head: Tensor) -> Tensor:
        if self.scale != 1.0:  # positions only: the head's forward ray is a unit direction
            hand = hand * self.scale
            head = torch.cat([head[..., :3] * self.scale, head[..., 3:]], dim=-1)
        z = self.drop(torch.relu(self.gat1(hand)))
        z = torch.relu(self.gat2(z))  # (B, T, J, D)
        e = z.mean(dim=-2)  # (B, T, D)
        return self.mlp(torch.cat([e, head], dim=-1))


class Branch(nn.Module):
    """(B/C) + (D) + (E) for one kind of candidate: entity MLP, attention fusion, one logit each."""

    hand_pos: Tensor
    entity_pos: Tensor

    def __init__(self, args: ModelArgs, entity_dim: int) -> None:
        super().__init__()
        d = args.dim
        self.entities = mlp([entity_dim, args.hidden, args.hidden, d], args.dropout)
        self.register_buffer("hand_pos", sinusoidal(args.frames, d), persistent=False)
        self.register_buffer("entity_pos", sinusoidal(args.max_entities, d), persistent=False)
        layers = range(args.fusion_layers)
        self.hand_self = nn.ModuleList(
            Block(d, args.heads, args.hidden, args.dropout, args.norm_first) for _ in layers
        )
        self.entity_self = nn.ModuleList(
            Block(d, args.heads, args.hidden, args.dropout, args.norm_first) for _ in layers
        )
        self.cross = nn.ModuleList(
            Block(d, args.heads, args.hidden, args.dropout, args.norm_first) for _ in layers
        )
        self.head = mlp([d, args.hidden, 1], args.dropout, last_activation=False)
        self.scale = args.position_scale  # every entity feature is a length (corners, centre, radius)
        # Pre-norm blocks leave their output un-normalised: close each stream with a LayerNorm.
        self.hand_norm = nn.LayerNorm(d) if args.norm_first else nn.Identity()
        self.out_norm = nn.LayerNorm(d) if args.norm_first else nn.Identity()

    def forward(self, hand: Tensor, entities: Tensor, mask: Tensor) -> Tensor:
        x = hand + self.hand_pos
        for block in self.hand_self:
            x = block(x, x)
        x = self.hand_norm(x)
        e = self.entities(entities * self.scale if self.scale != 1.0 else entities) + self.entity_pos
        for block in self.entity_self:
            e = block(e, e, mask)
        for block in self.cross:
            e = block(e, x)  # entities (queries) attend over the hand sequence (keys, values)
        logits = self.head(self.out_norm(e)).squeeze(-1)
        return logits.masked_fill(~mask, MASKED)


class IntentNet(nn.Module):
    """A phase-specific model: logits over objects (pre-grasp) or slots (post-grasp).

    ``kind="decoupled"`` is the paper's network (A)-(E); ``kind="relational"`` the candidate-relative
    variant of :mod:`ahead.model.relational`, with the same inputs and outputs.
    """

    def __init__(self, args: ModelArgs) -> None:
        super().__init__()
        if args.kind not in ("decoupled", "relational") or args.target is None:
            raise ValueError("IntentNet is a per-phase model: kind='decoupled' or 'relational', and a target")
        self.args = args
        if args.kind == "relational":
            from ahead.model.relational import RelationalCore

            self.core = RelationalCore(
                ENTITY_DIM[args.target],
                frames=args.frames,
                dim=args.dim,
                heads=args.heads,
                hidden=args.hidden,
                dropout=args.dropout,
                layers=args.relational_layers,
                keys=args.keyframes,
                position_scale=args.position_scale,
                goal_prior=args.goal_prior,
            )
        else:
            self.hand = HandEncoder(args)
            self.branch = Branch(args, ENTITY_DIM[args.target])

    def forward(self, hand: Tensor, head: Tensor, entities: Tensor, mask: Tensor) -> Tensor:
        if self.args.kind == "relational":
            return self.core(hand, head, entities, mask).masked_fill(~mask, MASKED)
        return self.branch(self.hand(hand, head), entities, mask)


class UnifiedNet(nn.Module):
    """One hand encoder, trained by both branches; supervision is routed by phase."""

    def __init__(self, args: ModelArgs) -> None:
        super().__init__()
        if args.kind != "unified":
            raise ValueError("UnifiedNet needs kind='unified'")
        self.args = args
        self.hand = HandEncoder(args)
        self.object = Branch(args, OBJECT_DIM)
        self.slot = Branch(args, SLOT_DIM)

    def forward(self, hand: Tensor, head: Tensor, entities: Tensor, mask: Tensor, target: Target) -> Tensor:
        branch = self.object if target == "object" else self.slot
        return branch(self.hand(hand, head), entities, mask)

    def both(
        self,
        hand: Tensor,
        head: Tensor,
        objects: Tensor,
        object_mask: Tensor,
        slots: Tensor,
        slot_mask: Tensor,
    ) -> tuple[Tensor, Tensor]:
        """Both branches over one shared encoding (what training uses)."""
        encoded = self.hand(hand, head)
        return self.object(encoded, objects, object_mask), self.slot(encoded, slots, slot_mask)


class PhaseView(nn.Module):
    """One target's forward as a 4-input module (what ONNX export and evaluation call)."""

    def __init__(self, net: nn.Module, target: Target) -> None:
        super().__init__()
        self.net, self.target = net, target

    def forward(self, hand: Tensor, head: Tensor, entities: Tensor, mask: Tensor) -> Tensor:
        if isinstance(self.net, UnifiedNet):
            return self.net(hand, head, entities, mask, self.target)
        return self.net(hand, head, entities, mask)


def build(args: ModelArgs) -> IntentNet | UnifiedNet:
    return UnifiedNet(args) if args.kind == "unified" else IntentNet(args)
