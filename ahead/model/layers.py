"""Building blocks of the intent model, in plain torch so that they export cleanly to ONNX.

GATv2 runs over the fixed 21-joint hand tree. The graph never changes, so every gather and scatter over
it is a MatMul with a constant matrix: exact, cheap to differentiate, and it exports as MatMul
(FACTS.md: scatter with duplicate indices is where exporters go wrong). GATv2Reference is the previous,
edge-list implementation (any graph), kept as the reference the benchmark and the tests compare with.
"""

from __future__ import annotations

import itertools
import math

import torch
from torch import Tensor, nn

from ahead.core.hand import EDGES21, NUM_JOINTS


def hand_edges() -> tuple[Tensor, Tensor]:
    """``(source, target)`` indices of the directed hand graph: both directions of every tree edge and a
    self loop per joint (GATv2 attends over a node's neighbours and itself)."""
    pairs = [(a, b) for a, b in EDGES21] + [(b, a) for a, b in EDGES21]
    pairs += [(j, j) for j in range(NUM_JOINTS)]
    src = torch.tensor([p[0] for p in pairs], dtype=torch.long)
    dst = torch.tensor([p[1] for p in pairs], dtype=torch.long)
    return src, dst


def forest_parents(src: Tensor, dst: Tensor, nodes: int) -> Tensor:
    """Parent of every node (a root is its own parent) of the forest that ``(src, dst)`` describes:
    every undirected edge in both directions plus one self loop per node, nothing else. Roots are the
    lowest index of each tree; which node is the root does not change the layer's function."""
    pairs = list(zip(src.tolist(), dst.tolist(), strict=True))
    directed = set(pairs)
    if len(directed) != len(pairs):
        raise ValueError("duplicate edges")
    if any((j, j) not in directed for j in range(nodes)):
        raise ValueError("every node needs a self loop")
    neighbours: list[list[int]] = [[] for _ in range(nodes)]
    for a, b in directed:
        if a != b:
            if (b, a) not in directed:
                raise ValueError(f"edge {a}->{b} without {b}->{a}: the graph must be undirected")
            neighbours[b].append(a)
    parent = list(range(nodes))
    seen = [False] * nodes
    for root in range(nodes):
        if seen[root]:
            continue
        seen[root], queue = True, [root]
        while queue:
            a = queue.pop()
            for b in sorted(neighbours[a]):
                if b == parent[a]:
                    continue
                if seen[b]:
                    raise ValueError("the graph has a cycle: GATv2 needs a forest (use GATv2Reference)")
                seen[b], parent[b] = True, a
                queue.append(b)
    return torch.tensor(parent, dtype=torch.long)


class GATv2(nn.Module):
    """One GATv2 layer (Brody et al. 2022) with ``heads`` concatenated heads, over a fixed forest
    (the hand tree: every edge both ways and a self loop per node).

    ``e_ij = a^T LeakyReLU(W_s x_j + W_t x_i)``; ``alpha_ij`` is the softmax of ``e_ij`` over the edges
    into ``i``; ``out_i = sum_j alpha_ij W_s x_j + b``.

    Written for a CPU, where this layer's cost is memory traffic, not arithmetic. In a forest every
    edge into node ``i`` is one of three kinds, each aligned with a node: its self loop (``j = i``),
    the edge from its parent (``j = p(i)``) and the edge from ``i`` to its parent (target ``p(i)``).
    So the edge scores are three node-sized tensors built from ``W_s x``, ``W_t x`` and the same at the
    parents (one small MatMul with a constant one-hot matrix, no Gather/Scatter: its gradient is a
    MatMul too), and no edge list, scatter or per-edge gather is needed. A root has no parent: its two
    parent slots equal its self loop's score and get weight 0. The per-head dot with ``att`` is one
    MatMul against a block-diagonal (D, H) matrix. For a narrow input (the first layer, 3-D joints)
    the three edge sums come straight out of one GEMM on ``[x, x_parent]``, which is cheaper than
    writing and re-reading ``W_s x`` and ``W_t x``. The softmax and the weighted sum run on a dense
    (heads x nodes x nodes) attention matrix per graph (one small batched MatMul). Same parameters
    (``lin.weight``, ``att``, ``bias``) and the same function as :class:`GATv2Reference`.
    """

    gather: Tensor
    spread: Tensor
    slot_mask: Tensor
    head_mask: Tensor

    #: Inputs at most this wide take the direct path (edge sums from one GEMM on ``[x, x_parent]``).
    DIRECT_MAX_IN = 8

    def __init__(self, in_dim: int, out_dim: int, heads: int, src: Tensor, dst: Tensor) -> None:
        super().__init__()
        if out_dim % heads:
            raise ValueError(f"out_dim {out_dim} is not a multiple of heads {heads}")
        self.heads, self.head_dim = heads, out_dim // heads
        self.nodes = n = int(torch.max(torch.cat([src, dst]))) + 1
        self.in_dim, self.out_dim = in_dim, out_dim
        self.direct = in_dim <= self.DIRECT_MAX_IN
        self.lin = nn.Linear(in_dim, 2 * out_dim, bias=False)  # W_s and W_t stacked, as before
        self.att = nn.Parameter(torch.empty(heads, self.head_dim))
        self.bias = nn.Parameter(torch.zeros(out_dim))
        parent = forest_parents(src, dst, n)
        nodes = torch.arange(n)
        root = parent == nodes
        # (gather @ v)[i] = v[parent(i)]
        self.register_buffer("gather", nn.functional.one_hot(parent, n).float(), persistent=False)
        # Score slots (k, i): k = 0 self loop i -> i, 1 parent(i) -> i, 2 i -> parent(i). Row k*n + i
        # of ``spread`` puts that slot's weight at (target, source) of a flattened (n x n) matrix.
        target = torch.cat([nodes, nodes, parent])
        source = torch.cat([nodes, parent, nodes])
        spread = torch.zeros(3 * n, n * n)
        spread[torch.arange(3 * n), target * n + source] = 1.0
        self.register_buffer("spread", spread, persistent=False)
        slot_mask = torch.ones(3, n, 1)
        slot_mask[1:, root] = 0.0  # a root has no parent edges
        self.register_buffer("slot_mask", slot_mask, persistent=False)
        heads_of = torch.arange(out_dim) // self.head_dim
        self.register_buffer("head_mask", nn.functional.one_hot(heads_of, heads).float(), persistent=False)
        for half in self.lin.weight.data.chunk(2, dim=0):
            nn.init.xavier_uniform_(half)
        nn.init.xavier_uniform_(self.att)

    def forward(self, x: Tensor) -> Tensor:
        """``x`` (..., nodes, in_dim) -> (..., nodes, out_dim).

        Under CPU autocast the layer still runs in float32: its work is memory-bound elementwise ops
        and thin MatMuls, which bfloat16 makes slower on CPUs without native bf16 arithmetic (the
        whole model trained 1.8x faster under bf16 autocast with this layer in float32 on the 2-core
        training machine, ``bench/train.py``), and the result is float32 either way (the bias add
        promotes it).
        """
        if x.device.type == "cpu" and torch.is_autocast_enabled("cpu"):
            with torch.autocast("cpu", enabled=False):
                return self._forward(x.float())
        return self._forward(x)

    def _forward(self, x: Tensor) -> Tensor:
        h, c, n, d = self.heads, self.head_dim, self.nodes, self.out_dim
        att = self.head_mask * self.att.reshape(-1, 1)  # (D, H) block-diagonal: per-head dot products
        w_s, w_t = self.lin.weight.split(d, dim=0)
        if self.direct:
            # [W_s x + W_t x, W_s x_p + W_t x, W_s x + W_t x_p] from one GEMM on [x, x_p].
            zero = torch.zeros_like(w_s)
            w_edge = torch.cat(
                [torch.cat([w_s + w_t, zero], 1), torch.cat([w_t, w_s], 1), torch.cat([w_s, w_t], 1)]
            )
            u = nn.functional.linear(torch.cat([x, self.gather @ x], dim=-1), w_edge)
            e = (nn.functional.leaky_relu(u.unflatten(-1, (3, d)), 0.2) @ att).transpose(-2, -3)
            xs = nn.functional.linear(x, w_s)
        else:
            xs, xt = nn.functional.linear(x, w_s), nn.functional.linear(x, w_t)
            xs_p, xt_p = self.gather @ xs, self.gather @ xt
            e = torch.stack(
                [nn.functional.leaky_relu(u, 0.2) @ att for u in (xs + xt, xs_p + xt, xs + xt_p)], dim=-3
            )
        # e: (..., 3, N, H). One constant per graph and head leaves every softmax unchanged and keeps
        # exp finite; a root's parent slots hold its self-loop score, so the maximum is a real one.
        w = torch.exp(e - e.amax(dim=(-3, -2), keepdim=True)) * self.slot_mask
        lead = w.shape[:-3]
        dense = (w.flatten(-3, -2).transpose(-1, -2).contiguous() @ self.spread).reshape(-1, n, n)
        # Row i: weights of the edges into node i (0 off the graph); every node has its self loop, the
        # epsilon only guards rows whose weights all underflowed.
        alpha = dense / (dense.sum(dim=-1, keepdim=True) + 1e-20)
        values = xs.unflatten(-1, (h, c)).transpose(-2, -3).reshape(-1, n, c)
        out = torch.bmm(alpha, values)
        if out.requires_grad:
            # bmm's backward falls back to one matmul per graph when its incoming gradient is strided
            # (as the transpose below makes it): ten times slower. A contiguous copy avoids that.
            out.register_hook(torch.Tensor.contiguous)
        out = out.reshape(*lead, h, n, c)  # (..., H, N, C)
        return out.transpose(-2, -3).flatten(-2) + self.bias


class GATv2Reference(nn.Module):
    """The previous GATv2 implementation, over any fixed graph: kept as the reference that
    ``bench/train.py`` and the tests measure :class:`GATv2` against (same parameters, same function).

    ``e_ij = a^T LeakyReLU(W_s x_j + W_t x_i)``; ``alpha_ij`` is the softmax of ``e_ij`` over the edges
    into ``i``; ``out_i = sum_j alpha_ij W_s x_j + b``.

    Written for speed on a CPU: the edge weights are scattered into a dense (nodes x nodes) attention
    matrix per head (each edge has its own entry), so aggregation is one small batched matmul instead
    of an edge-sized product.
    """

    src: Tensor
    dst: Tensor
    flat: Tensor
    spread: Tensor
    head_mask: Tensor

    def __init__(self, in_dim: int, out_dim: int, heads: int, src: Tensor, dst: Tensor) -> None:
        super().__init__()
        if out_dim % heads:
            raise ValueError(f"out_dim {out_dim} is not a multiple of heads {heads}")
        self.heads, self.head_dim = heads, out_dim // heads
        self.nodes = int(torch.max(torch.cat([src, dst]))) + 1
        self.out_dim = out_dim
        self.lin = nn.Linear(in_dim, 2 * out_dim, bias=False)  # W_s and W_t stacked: one GEMM for both
        self.att = nn.Parameter(torch.empty(heads, self.head_dim))
        self.bias = nn.Parameter(torch.zeros(out_dim))
        # Position of each edge (dst, src) in a flattened (nodes x nodes) attention matrix; unique.
        self.register_buffer("src", src, persistent=False)
        self.register_buffer("dst", dst, persistent=False)
        self.register_buffer("flat", dst * self.nodes + src, persistent=False)
        spread = torch.zeros(src.numel(), self.nodes * self.nodes)  # the same map as a one-hot matrix
        spread[torch.arange(src.numel()), dst * self.nodes + src] = 1.0
        self.register_buffer("spread", spread, persistent=False)
        heads_of = torch.arange(out_dim) // self.head_dim
        self.register_buffer("head_mask", nn.functional.one_hot(heads_of, heads).float(), persistent=False)
        for half in self.lin.weight.data.chunk(2, dim=0):
            nn.init.xavier_uniform_(half)
        nn.init.xavier_uniform_(self.att)

    def forward(self, x: Tensor) -> Tensor:
        """``x`` (..., nodes, in_dim) -> (..., nodes, out_dim)."""
        h, c, n = self.heads, self.head_dim, self.nodes
        xs, xt = self.lin(x).split(self.out_dim, dim=-1)  # (..., N, D) each: W_s x and W_t x
        z = nn.functional.leaky_relu(xs.index_select(-2, self.src) + xt.index_select(-2, self.dst), 0.2)
        if self.training:
            e = (z.unflatten(-1, (h, c)) * self.att).sum(-1)  # (..., E, H)
        else:  # the same per-head dot products as one MatMul with a block-diagonal (D, H) matrix
            e = z @ (self.head_mask * self.att.reshape(-1, 1))
        # Subtracting one constant per graph leaves every target's softmax unchanged and keeps exp finite.
        w = torch.exp(e - e.amax(dim=-2, keepdim=True)).transpose(-1, -2)  # (..., H, E)
        lead = w.shape[:-1]
        if self.training:  # scatter has the cheaper backward
            dense = w.new_zeros(*lead, n * n).scatter(-1, self.flat.expand(*lead, -1), w)
        else:  # a small MatMul runs faster than ScatterElements in ONNX Runtime; identical values
            dense = w @ self.spread
        dense = dense.reshape(-1, n, n)  # row i: weights of the edges into node i, 0 off the graph
        # Every node has a self loop; the epsilon only guards rows whose weights all underflowed.
        alpha = dense / (dense.sum(dim=-1, keepdim=True) + 1e-20)
        values = xs.unflatten(-1, (h, c)).transpose(-2, -3).reshape(-1, n, c)
        out = torch.bmm(alpha, values)
        if out.requires_grad:
            # bmm's backward falls back to one matmul per graph when its incoming gradient is strided
            # (as the transpose below makes it): ten times slower. A contiguous copy avoids that.
            out.register_hook(torch.Tensor.contiguous)
        out = out.reshape(*lead, n, c)  # (..., H, N, C)
        return out.transpose(-2, -3).flatten(-2) + self.bias


def mlp(dims: list[int], dropout: float, last_activation: bool = True) -> nn.Sequential:
    """Linear layers with ReLU and dropout between them (and after the last if ``last_activation``)."""
    layers: list[nn.Module] = []
    for k, (a, b) in enumerate(itertools.pairwise(dims)):
        layers.append(nn.Linear(a, b))
        if k < len(dims) - 2 or last_activation:
            layers += [nn.ReLU(), nn.Dropout(dropout)]
    return nn.Sequential(*layers)


def sinusoidal(length: int, dim: int) -> Tensor:
    """The Transformer's fixed positional encoding, (length, dim)."""
    pos = torch.arange(length, dtype=torch.float32).unsqueeze(1)
    freq = torch.exp(torch.arange(0, dim, 2, dtype=torch.float32) * (-math.log(10000.0) / dim))
    pe = torch.zeros(length, dim)
    pe[:, 0::2] = torch.sin(pos * freq)
    pe[:, 1::2] = torch.cos(pos * freq)
    return pe


class Attention(nn.Module):
    """Multi-head attention with an optional key mask (True = attend), written out so it exports as
    plain MatMul and Softmax."""

    def __init__(self, dim: int, heads: int, dropout: float) -> None:
        super().__init__()
        if dim % heads:
            raise ValueError(f"dim {dim} is not a multiple of heads {heads}")
        self.heads = heads
        self.q = nn.Linear(dim, dim)
        self.kv = nn.Linear(dim, 2 * dim)
        self.out = nn.Linear(dim, dim)
        self.drop = nn.Dropout(dropout)

    def forward(self, query: Tensor, memory: Tensor, key_mask: Tensor | None = None) -> Tensor:
        h = self.heads
        q = self.q(query).unflatten(-1, (h, -1)).transpose(1, 2)  # (B, H, Lq, C)
        k, v = self.kv(memory).unflatten(-1, (2, h, -1)).permute(2, 0, 3, 1, 4)  # (B, H, Lk, C) each
        scores = q @ k.transpose(-1, -2) / math.sqrt(q.shape[-1])
        if key_mask is not None:
            scores = scores.masked_fill(~key_mask[:, None, None, :], -1e4)
        attn = self.drop(torch.softmax(scores, dim=-1))
        return self.out((attn @ v).transpose(1, 2).flatten(-2))


class Block(nn.Module):
    """Transformer layer: attention then a feed-forward MLP, each with a residual; post-norm as in
    the original Transformer, or pre-norm (``norm_first``), which trains faster from scratch."""

    def __init__(self, dim: int, heads: int, hidden: int, dropout: float, norm_first: bool = False) -> None:
        super().__init__()
        self.norm_first = norm_first
        self.attn = Attention(dim, heads, dropout)
        self.norm1 = nn.LayerNorm(dim)
        self.ff = nn.Sequential(
            nn.Linear(dim, hidden), nn.ReLU(), nn.Dropout(dropout), nn.Linear(hidden, dim)
        )
        self.norm2 = nn.LayerNorm(dim)
        self.drop = nn.Dropout(dropout)

    def forward(self, x: Tensor, memory: Tensor, key_mask: Tensor | None = None) -> Tensor:
        if self.norm_first:
            q = self.norm1(x)
            kv = q if memory is x else memory
            x = x + self.drop(self.attn(q, kv, key_mask))
            return x + self.drop(self.ff(self.norm2(x)))
        x = self.norm1(x + self.drop(self.attn(x, memory, key_mask)))
        return self.norm2(x + self.drop(self.ff(x)))
