"""The relational variant of the intent model: every candidate judged by its relation to the hand and head.

The paper's network (net.py) encodes the hand on its own and leaves the model to discover, from
absolute head-centric coordinates, how the palm relates to each candidate. On five participants it
learns the layouts instead, and on people it never saw it barely beats Nearest (issue 11). This
variant keeps the paper's inputs, phases, fusion by attention and masked softmax, and changes what
a candidate token is made of:

(A') **Relative motion features per candidate and key frame**: the candidate seen from the palm
     (offset, distance), the palm velocity's cosine and closing speed toward it, and the head ray's
     cosine toward it, at six key frames of the 0.5 s window. They do not depend on where the scene
     stands, and the same features describe objects and slots.
(B') **Candidate geometry**: the object's corners about its centroid, or the slot's radius.
(C') **Context**: the candidate's distance and head angle relative to the best of the scene, and a
     window token (palm and head path, grip aperture) added to every candidate token.
(D') **Fusion**: self-attention between the candidate tokens (padding masked): which candidate is
     meant depends on which others are near it.
(E') **Head with a goal prior**: an MLP logit plus a linear logit over the goal features of
     :mod:`ahead.core.goal` (distance, progress, heading, head ray), so the network starts from the
     training-free baseline's evidence and learns what to add to it.

Candidates carry no positional encoding: the model is equivariant to their order.
"""

from __future__ import annotations

import torch
from torch import Tensor, nn

from ahead.core.goal import LOG_EPS, SPEED_GATE, VELOCITY_FRAMES, WINDOW_S
from ahead.core.hand import JOINTS21_NAMES, PALM21
from ahead.model.layers import Block, mlp

THUMB_TIP21 = JOINTS21_NAMES.index("thumb_tip")
INDEX_TIP21 = JOINTS21_NAMES.index("index_tip")
WRIST21 = JOINTS21_NAMES.index("wrist")
PER_FRAME = 7  # offset (3), distance, heading cosine, closing speed, head-ray cosine
GOAL = 5  # the goal features of ahead.core.goal, in its order


def keyframes(frames: int, count: int) -> list[int]:
    """``count`` frame indices spread over the window, the last frame included, none before the
    velocity's reach."""
    step = (frames - 1 - VELOCITY_FRAMES) / max(count - 1, 1)
    return [round(frames - 1 - step * (count - 1 - k)) for k in range(count)]


def _unit_dot(a: Tensor, b: Tensor) -> Tensor:
    """Cosine between a (..., 3) and b (..., 3), 0 where either is ~0."""
    num = (a * b).sum(-1)
    return num / (a.norm(dim=-1).clamp_min(1e-6) * b.norm(dim=-1).clamp_min(1e-6))


class RelationalCore(nn.Module):
    """(A')-(E') for one phase's candidates: ``(hand, head, entities, mask) -> logits (B, N)``."""

    def __init__(
        self,
        entity_dim: int,
        *,
        frames: int,
        dim: int,
        heads: int,
        hidden: int,
        dropout: float,
        layers: int,
        keys: int,
        position_scale: float,
        goal_prior: bool = True,
    ) -> None:
        super().__init__()
        self.frames, self.scale, self.entity_dim = frames, position_scale, entity_dim
        self.register_buffer("keys", torch.tensor(keyframes(frames, keys)), persistent=False)
        self.register_buffer(
            "prev", torch.tensor(keyframes(frames, keys)) - VELOCITY_FRAMES, persistent=False
        )
        self.dt = WINDOW_S / (frames - 1)
        geometry = entity_dim - 3 if entity_dim > 4 else 1
        token_in = keys * PER_FRAME + geometry + 2 + GOAL
        self.token = mlp([token_in, hidden, dim], dropout)
        window_in = keys * 10  # palm from the eye (3), palm velocity (3), head ray (3), aperture (1)
        self.window = mlp([window_in, hidden, dim], dropout)
        self.blocks = nn.ModuleList(
            Block(dim, heads, hidden, dropout, norm_first=True) for _ in range(layers)
        )
        self.norm = nn.LayerNorm(dim)
        self.head = mlp([dim, hidden, 1], dropout, last_activation=False)
        # The ablation without it keeps the layer (same parameters) and leaves it out of the logit.
        self.prior = nn.Linear(GOAL, 1)
        self.use_prior = goal_prior

    keys: Tensor
    prev: Tensor

    def goal_features(self, hand: Tensor, head: Tensor, centres: Tensor) -> Tensor:
        """The features of :func:`ahead.core.goal.goal_features`, in torch: (B, N, 5)."""
        palm = hand[:, :, PALM21]
        now, start = palm[:, -1], palm[:, 0]
        to_c = centres - now[:, None]
        d = to_c.norm(dim=-1)
        d0 = (centres - start[:, None]).norm(dim=-1)
        v = (now - palm[:, -1 - VELOCITY_FRAMES]) / (VELOCITY_FRAMES * self.dt)
        speed = v.norm(dim=-1, keepdim=True)
        heading = speed / (speed + SPEED_GATE) * _unit_dot(to_c, v[:, None])
        head_ray = _unit_dot(centres - head[:, -1, None, :3], head[:, -1, None, 3:])
        return torch.stack([d, torch.log(d + LOG_EPS), d0 - d, heading, head_ray], dim=-1)

    def forward(self, hand: Tensor, head: Tensor, entities: Tensor, mask: Tensor) -> Tensor:
        b, n = entities.shape[:2]
        s = self.scale
        centres = entities[..., :3]  # (B, N, 3)
        palm = hand[:, :, PALM21]  # (B, T, 3)
        p = palm[:, self.keys]  # (B, K, 3)
        v = (p - palm[:, self.prev]) / (VELOCITY_FRAMES * self.dt)  # (B, K, 3) m/s
        eye, ray = head[:, self.keys, :3], head[:, self.keys, 3:]  # (B, K, 3) each
        rel = centres[:, None] - p[:, :, None]  # (B, K, N, 3)
        dist = rel.norm(dim=-1)  # (B, K, N)
        v_k = v[:, :, None].expand_as(rel)
        heading = _unit_dot(rel, v_k)
        closing = (rel * v_k).sum(-1) / dist.clamp_min(1e-6)
        head_cos = _unit_dot(centres[:, None] - eye[:, :, None], ray[:, :, None].expand_as(rel))
        per_frame = torch.cat(
            [rel * s, (dist * s)[..., None], heading[..., None], closing[..., None], head_cos[..., None]], -1
        )  # (B, K, N, 7)
        per_frame = per_frame.permute(0, 2, 1, 3).reshape(b, n, -1)  # (B, N, K * 7)
        if self.entity_dim > 4:  # objects: the corners about the centroid (size and yaw)
            geometry = (entities[..., 3:].unflatten(-1, (-1, 3)) - centres[..., None, :]).flatten(-2) * s
        else:  # slots: the radius
            geometry = entities[..., 3:4] * s
        goal = self.goal_features(hand, head, centres)  # (B, N, 5)
        big = 1e4  # metres: beyond any scene, so padding never wins a min or a max
        d_now = goal[..., 0].masked_fill(~mask, big)
        ray_now = goal[..., 4].masked_fill(~mask, -big)
        context = torch.stack(
            [
                (d_now - d_now.amin(dim=1, keepdim=True)) * s,
                ray_now - ray_now.amax(dim=1, keepdim=True),
            ],
            -1,
        ).masked_fill(~mask[..., None], 0.0)
        tokens = self.token(torch.cat([per_frame, geometry, context, goal], -1))  # (B, N, D)
        aperture = (hand[:, self.keys, THUMB_TIP21] - hand[:, self.keys, INDEX_TIP21]).norm(dim=-1)
        window = torch.cat([(p - eye) * s, v, ray, aperture[..., None] * s], -1).flatten(1)  # (B, K * 10)
        x = tokens + self.window(window)[:, None]
        for block in self.blocks:
            x = block(x, x, mask)
        logits = self.head(self.norm(x)).squeeze(-1)
        return logits + self.prior(goal).squeeze(-1) if self.use_prior else logits
