"""The learned model fused with the training-free cues, weighted by how close the palm is (issue 22).

A learned model trained on synthetic people learns how *they* finish a movement; real people release
above and beside the target, and near it the palm's distance says more than the model does. So the
served log-score of candidate i is a product of experts whose weights depend on the palm's distance
``r`` to the nearest candidate (the only proximity the service knows without the answer):

    z_i = sum_f w_f(r) * x_if,    x_i = [log p_model(i), goal features of i (ahead.core.goal),
                                        end-point features of i (where the palm ends near it)]
    w(r) = sum_k phi_k(r) W_k     (phi: hat functions on ``knots``, piecewise linear in r)

With ``w = (1, 0, ...)`` this is the model alone; with ``w = (0, goal weights)`` it is ``goal``, so
the fit can always fall back on the cue where the model is weaker, bin by bin.

Two things hold by construction, whatever the fit or the per-operator refit learns:

* the model's probability enters as ``log(p + MODEL_EPS)``: a model that is sure (p = 1e-9 for the
  true target, as a model trained on other people can be) cannot veto the cues by twenty nats;
* near the candidates the goal baseline's own log-score is added at full weight (the *floor*):
  ``z_i += c(r) * goal_logit_i`` with ``c = 1`` within ``floor_m[0]`` of a candidate, fading to 0 at
  ``floor_m[1]``. Where the palm is almost there, the served posterior is at least a product of the
  model and ``goal``, never the model alone;
* within :data:`HOLD_BELOW_M` of a candidate the global fit leaves the model alone (its rows are not
  fitted): what the fit learned on synthetic people never reaches the last 0.3 m of a movement.

The weights ``W`` (K x F, a few dozen numbers per phase) are a multinomial logistic regression over
the candidates fitted on people none of the models trained on (``ahead fusion fit``), and refitted per
operator, pulled towards the global fit, by the online adapter (:mod:`ahead.core.adapt`). Numpy (and
scipy to fit).
Why these numbers, measured per distance bin: docs/model.md "Near the target".
"""

from __future__ import annotations

import json
import math
from bisect import bisect_right
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any, Final

import numpy as np
import numpy.typing as npt

from ahead.core.goal import FEATURES as GOAL_FEATURES
from ahead.core.goal import LOG_EPS, SPEED_GATE, VELOCITY_FRAMES, WINDOW_S
from ahead.core.hand import PALM21

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

#: Where the palm ends relative to the target, per candidate: the unit vector from the palm to it
#: (head-centric x, y, z), and how far it lies along the window's net displacement (the approach).
#: Weighted by distance they learn a person's end-point habit: a release above the slot (the target
#: lies below the palm), an item held ahead of the palm, a hand that stops short (the target lies
#: ahead along the approach).
ENDPOINT_FEATURES: Final = ("dir_x", "dir_y", "dir_z", "approach")
APPROACH_GATE_M: Final = 0.05  # the approach term counts half after a net move of 5 cm in the window
#: Per-candidate inputs, in order: the model's log-probability, the goal features, the end-point ones.
FEATURES: Final = ("model_logp", *GOAL_FEATURES, *ENDPOINT_FEATURES)
#: Knots of the distance gate (m): finer near the target, where the cues differ most.
KNOTS_M: Final = (0.0, 0.08, 0.16, 0.26, 0.40, 0.65)
MODEL_EPS: Final = 0.01  # log(p + eps): a model certain of 0 is not infinitely sure
FLOOR_M: Final = (0.05, 0.15)  # the goal floor: full weight within 5 cm of a candidate, none beyond 15
#: The global gate holds the model alone (plus the floor) where the palm is within 0.40 m of a
#: candidate: fitted there on 80 synthetic validation people, the gate traded 0.03-0.07 object Top-1 at
#: 0.20-0.30 m from the target on most held-out sets for gains far away, invisible on the people it was
#: fitted on (docs/model.md "Near the target"). The per-operator refit may still move those rows.
HOLD_BELOW_M: Final = 0.40
FORMAT: Final = "ahead-fusion"


def identity_weights(knots: tuple[float, ...] = KNOTS_M) -> FloatArray:
    """``W`` of the model alone: weight 1 on its log-probability at every distance."""
    w = np.zeros((len(knots), len(FEATURES)))
    w[:, 0] = 1.0
    return w


@dataclass(frozen=True)
class FusionParams:
    """One phase's gate: knots (K,) and weights (K, F) of :data:`FEATURES`, and the floor: weights (F,)
    of the fixed near-field term (the goal baseline's, zeros: none) and its ramp ``floor_m``."""

    weights: tuple[tuple[float, ...], ...]
    knots: tuple[float, ...] = KNOTS_M
    floor: tuple[float, ...] = (0.0,) * len(FEATURES)
    floor_m: tuple[float, float] = FLOOR_M

    def __post_init__(self) -> None:
        w = np.asarray(self.weights, dtype=np.float64)
        if w.shape != (len(self.knots), len(FEATURES)):
            raise ValueError(
                f"fusion weights: expected {len(self.knots)} x {len(FEATURES)} "
                f"(knots x {', '.join(FEATURES)}), got shape {w.shape}"
            )
        if not np.all(np.isfinite(w)):
            raise ValueError("fusion weights must be finite")
        if list(self.knots) != sorted(self.knots) or len(set(self.knots)) != len(self.knots):
            raise ValueError(f"fusion knots must increase strictly, got {self.knots}")
        if len(self.floor) != len(FEATURES) or not np.all(np.isfinite(self.floor)):
            raise ValueError(f"fusion floor: expected {len(FEATURES)} finite weights, got {self.floor}")
        if not 0.0 <= self.floor_m[0] < self.floor_m[1]:
            raise ValueError(f"fusion floor_m: expected 0 <= near < far metres, got {self.floor_m}")

    @classmethod
    def from_matrix(
        cls,
        w: FloatArray,
        knots: tuple[float, ...] = KNOTS_M,
        floor: npt.ArrayLike | None = None,
        floor_m: tuple[float, float] = FLOOR_M,
    ) -> FusionParams:
        f = np.zeros(len(FEATURES)) if floor is None else np.asarray(floor, dtype=np.float64)
        return cls(
            tuple(tuple(float(v) for v in row) for row in np.asarray(w)),
            tuple(knots),
            tuple(float(v) for v in f),
            (float(floor_m[0]), float(floor_m[1])),
        )

    @classmethod
    def identity(cls, knots: tuple[float, ...] = KNOTS_M) -> FusionParams:
        return cls.from_matrix(identity_weights(knots), knots)

    def with_weights(self, w: FloatArray) -> FusionParams:
        """The same knots and floor with other gate weights (a refit)."""
        return FusionParams.from_matrix(w, self.knots, self.floor, self.floor_m)

    @property
    def matrix(self) -> FloatArray:
        return np.asarray(self.weights, dtype=np.float64)

    @cached_property
    def _arrays(self) -> tuple[FloatArray, FloatArray]:
        return self.matrix, np.asarray(self.floor, dtype=np.float64)

    def weights_at(self, r: float) -> FloatArray:
        """The weights (F,) that one window at gate distance ``r`` gets: the hat basis of
        :func:`gate_basis` times the matrix, plus :func:`floor_ramp` times the floor."""
        matrix, floor = self._arrays
        knots = self.knots
        x = min(max(r, knots[0]), knots[-1])
        lo = min(max(bisect_right(knots, x) - 1, 0), len(knots) - 2)
        t = (x - knots[lo]) / (knots[lo + 1] - knots[lo])
        near, far = self.floor_m
        ramp = min(max((far - r) / (far - near), 0.0), 1.0)
        out: FloatArray = (1.0 - t) * matrix[lo] + t * matrix[lo + 1] + ramp * floor
        return out

    def to_dict(self) -> dict[str, Any]:
        return {
            "knots": list(self.knots),
            "weights": [list(r) for r in self.weights],
            "floor": list(self.floor),
            "floor_m": list(self.floor_m),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> FusionParams:
        return cls.from_matrix(
            np.asarray(data["weights"], dtype=np.float64),
            tuple(data["knots"]),
            data.get("floor"),
            tuple(data.get("floor_m", FLOOR_M)),
        )


@dataclass(frozen=True)
class FusionModel:
    """Both phases' gates with where they came from (``weights/fusion.json``)."""

    object: FusionParams = field(default_factory=FusionParams.identity)
    slot: FusionParams = field(default_factory=FusionParams.identity)
    about: dict[str, Any] = field(default_factory=dict)

    def params(self, target: str) -> FusionParams:
        return self.object if target == "object" else self.slot

    def save(self, path: Path) -> None:
        data = {
            "format": FORMAT,
            "version": 1,
            "features": list(FEATURES),
            "object": self.object.to_dict(),
            "slot": self.slot.to_dict(),
            "about": self.about,
        }
        Path(path).write_text(json.dumps(data, indent=1) + "\n")

    @classmethod
    def load(cls, path: Path) -> FusionModel:
        try:
            data = json.loads(Path(path).read_text())
        except FileNotFoundError:
            raise ValueError(f"{path} does not exist; fit one with `ahead fusion fit --out {path}`") from None
        except json.JSONDecodeError as exc:
            raise ValueError(f"{path} is not JSON ({exc}); fit one with `ahead fusion fit`") from None
        if data.get("format") != FORMAT or tuple(data.get("features", ())) != FEATURES:
            raise ValueError(
                f"{path} is not a fusion model with features {', '.join(FEATURES)}; "
                "fit one with `ahead fusion fit`"
            )
        return cls(
            object=FusionParams.from_dict(data["object"]),
            slot=FusionParams.from_dict(data["slot"]),
            about=dict(data.get("about", {})),
        )


def gate_basis(r: npt.ArrayLike, knots: tuple[float, ...] = KNOTS_M) -> FloatArray:
    """Hat functions (..., K) of the distance ``r`` (...,): each row sums to 1 (clipped at the ends)."""
    k = np.asarray(knots, dtype=np.float64)
    x = np.clip(np.asarray(r, dtype=np.float64), k[0], k[-1])
    lo = np.clip(np.searchsorted(k, x, side="right") - 1, 0, len(k) - 2)
    t = (x - k[lo]) / (k[lo + 1] - k[lo])  # 0..1 between knot lo and lo + 1
    out: FloatArray = np.zeros((*x.shape, len(k)))
    np.put_along_axis(out, lo[..., None], (1.0 - t)[..., None], axis=-1)
    np.put_along_axis(out, lo[..., None] + 1, t[..., None], axis=-1)
    return out


def endpoint_features(
    hand: npt.NDArray[np.floating[Any]], centres: npt.NDArray[np.floating[Any]]
) -> FloatArray:
    """:data:`ENDPOINT_FEATURES` (..., N, 4) of windows ``hand`` (..., T, 21, 3) and candidate centres
    (..., N, 3), head-centric like :func:`ahead.core.goal.goal_features`."""
    palm = np.asarray(hand[..., PALM21, :], dtype=np.float64)
    now = palm[..., -1, :]
    to_c = np.asarray(centres, dtype=np.float64) - now[..., None, :]
    u = to_c / np.maximum(np.linalg.norm(to_c, axis=-1, keepdims=True), 1e-6)
    moved = now - palm[..., 0, :]
    step = np.linalg.norm(moved, axis=-1, keepdims=True)
    along = np.einsum("...nk,...k->...n", u, moved / np.maximum(step, 1e-6))
    approach = along * (step / (step + APPROACH_GATE_M))
    out: FloatArray = np.concatenate([u, approach[..., None]], axis=-1)
    return out


def fusion_inputs(
    logp_model: npt.ArrayLike, goal_feats: npt.ArrayLike, endpoint: npt.ArrayLike
) -> FloatArray:
    """Per-candidate inputs (..., N, F) from the model's log-probabilities (..., N), the goal features
    (..., N, 5) of :func:`ahead.core.goal.goal_features` and :func:`endpoint_features` (..., N, 4)."""
    lp = np.log(np.exp(np.asarray(logp_model, dtype=np.float64)) + MODEL_EPS)
    parts = [lp[..., None], np.asarray(goal_feats, dtype=np.float64), np.asarray(endpoint, dtype=np.float64)]
    out: FloatArray = np.concatenate(parts, axis=-1)
    return out


def gate_distance(x: FloatArray, mask: BoolArray | None = None) -> FloatArray:
    """``r`` (...): the palm's distance to the nearest valid candidate (goal feature 0 is the distance)."""
    d = x[..., 1]
    if mask is not None:
        d = np.where(mask, d, np.inf)
    out: FloatArray = np.min(d, axis=-1)
    return out


def floor_ramp(r: npt.ArrayLike, floor_m: tuple[float, float] = FLOOR_M) -> FloatArray:
    """The floor's weight ``c(r)``: 1 within ``floor_m[0]``, 0 beyond ``floor_m[1]``, linear between."""
    near, far = floor_m
    out: FloatArray = np.clip((far - np.asarray(r, dtype=np.float64)) / (far - near), 0.0, 1.0)
    return out


def floor_logits(x: FloatArray, r: npt.ArrayLike, params: FusionParams) -> FloatArray:
    """The fixed near-field term (..., N): ``c(r) * x @ floor``."""
    out: FloatArray = floor_ramp(r, params.floor_m)[..., None] * (x @ np.asarray(params.floor))
    return out


def fused_logits(x: FloatArray, r: npt.ArrayLike, params: FusionParams) -> FloatArray:
    """Log-scores (..., N) of inputs ``x`` (..., N, F) at gate distances ``r`` (...)."""
    w = gate_basis(r, params.knots) @ params.matrix  # (..., F)
    out: FloatArray = np.einsum("...nf,...f->...n", x, w) + floor_logits(x, r, params)
    return out


def frame_inputs(
    probs: npt.ArrayLike,
    hand: npt.NDArray[np.floating[Any]],
    head: npt.NDArray[np.floating[Any]],
    centres: npt.NDArray[np.floating[Any]],
) -> FloatArray:
    """:func:`fusion_inputs` (N, F) of one window, from the model's probabilities ``probs`` (N,) over
    the valid candidates: the numbers of the batched functions (to ~1e-15) in a third of their time
    (half the numpy calls, the per-window scalars in plain floats: 70 against 200 us warm, 0.17 against
    0.53 ms in the service). The service computes these for every frame; on the VMs we measured, each
    numpy call on a few values costs several microseconds after the process slept (issue 25). The
    batched functions remain the definition: fits and evaluations use them, and a test holds the two
    together."""
    frames = hand.shape[-3]
    # the palm now, at the window's start and VELOCITY_FRAMES intervals ago; the head's last pose
    pts = np.asarray(hand[(frames - 1, 0, frames - 1 - VELOCITY_FRAMES), PALM21], dtype=np.float64)
    (nx, ny, nz), (sx, sy, sz), (bx, by, bz) = pts.tolist()
    ex, ey, ez, rx, ry, rz = np.asarray(head[-1], dtype=np.float64).tolist()
    c = np.asarray(centres, dtype=np.float64)
    diff = c[:, None, :] - np.array(((nx, ny, nz), (sx, sy, sz), (ex, ey, ez)))  # (N, 3, 3)
    dist = np.sqrt(np.einsum("nik,nik->ni", diff, diff))  # to the palm now, at the start, to the eye
    d = dist[:, 0]
    d_safe = np.maximum(dist, 1e-6)
    k = 1.0 / (VELOCITY_FRAMES * WINDOW_S / (frames - 1))
    vx, vy, vz = (nx - bx) * k, (ny - by) * k, (nz - bz) * k
    speed = math.sqrt(vx * vx + vy * vy + vz * vz)
    mx, my, mz = nx - sx, ny - sy, nz - sz
    step = math.sqrt(mx * mx + my * my + mz * mz)
    ms, ss = max(step, 1e-6), max(speed, 1e-6)
    ray_norm = max(math.sqrt(rx * rx + ry * ry + rz * rz), 1e-6)
    # dot products with the velocity, the window's unit displacement and the head's unit ray
    dots = np.einsum(
        "nik,ik->ni",
        diff[:, (0, 0, 2)],
        np.array(((vx, vy, vz), (mx / ms, my / ms, mz / ms), (rx / ray_norm, ry / ray_norm, rz / ray_norm))),
    )
    out: FloatArray = np.empty((len(c), len(FEATURES)))
    out[:, 0] = np.log(np.maximum(np.asarray(probs, dtype=np.float64), 1e-12) + MODEL_EPS)
    out[:, 1] = d
    out[:, 2] = np.log(d + LOG_EPS)
    out[:, 3] = dist[:, 1] - d
    out[:, 4] = dots[:, 0] * (speed / (speed + SPEED_GATE) / ss) / d_safe[:, 0]
    out[:, 5] = dots[:, 2] / d_safe[:, 2]
    out[:, 6:9] = diff[:, 0] / d_safe[:, :1]
    out[:, 9] = dots[:, 1] / d_safe[:, 0] * (step / (step + APPROACH_GATE_M))
    return out


def frame_logits(x: FloatArray, params: FusionParams) -> FloatArray:
    """:func:`fused_logits` (N,) of one window's inputs ``x`` (N, F) of :func:`frame_inputs`: the gate
    at its distance, the floor folded into the same weights, one product."""
    r = float(x[:, 1].min())
    return x @ params.weights_at(r)


def log_softmax(z: FloatArray, mask: BoolArray) -> FloatArray:
    z = np.where(mask, z, -np.inf)
    m = np.max(z, axis=-1, keepdims=True)
    out: FloatArray = z - m - np.log(np.sum(np.exp(z - m), axis=-1, keepdims=True))
    return out


def _objective(
    flat: FloatArray,
    x: FloatArray,
    phi: FloatArray,
    offset: FloatArray,
    mask: BoolArray,
    y: npt.NDArray[np.int64],
    sample_w: FloatArray,
    prior: FloatArray,
    l2: float,
) -> tuple[float, FloatArray]:
    k, f = prior.shape
    w = flat.reshape(k, f)
    ww = phi @ w  # (B, F)
    z = np.einsum("bnf,bf->bn", x, ww) + offset
    z = np.where(mask, z, -1e9)
    z -= z.max(axis=1, keepdims=True)
    p = np.exp(z)
    p /= p.sum(axis=1, keepdims=True)
    rows = np.arange(len(y))
    total = float(sample_w.sum())
    nll = -float(np.sum(sample_w * np.log(np.maximum(p[rows, y], 1e-12)))) / total
    diff = w - prior
    loss = nll + l2 * float(np.sum(diff * diff))
    err = p
    err[rows, y] -= 1.0
    g_ww = np.einsum("bn,bnf->bf", err * sample_w[:, None], x) / total  # (B, F)
    grad = phi.T @ g_ww + 2.0 * l2 * diff
    return loss, grad.ravel()


def fit_fusion(
    x: FloatArray,
    mask: BoolArray,
    y: npt.NDArray[np.int64],
    *,
    prior: FusionParams | None = None,
    l2: float = 1e-3,
    sample_weight: FloatArray | None = None,
    knots: tuple[float, ...] | None = None,
    floor: npt.ArrayLike | None = None,
    hold_below_m: float = 0.0,
    max_iter: int = 200,
) -> FusionParams:
    """Maximum a-posteriori gate weights on windows ``x`` (B, N, F) with targets ``y`` (B,).

    ``prior``: the weights are pulled towards it with strength ``l2`` (default: the model alone);
    the fit starts there and keeps its knots and floor. Without a prior, ``floor`` (F,) is the fixed
    near-field term (default none). ``sample_weight`` (B,) weighs windows (e.g. each trial equally).
    ``hold_below_m``: the rows of the knots below this distance are not fitted and stay at the prior
    (the global gate holds the model alone there: :data:`HOLD_BELOW_M`)."""
    from scipy.optimize import minimize  # here: serving never fits, and never pays for the import

    if prior is None:
        knots = tuple(knots or KNOTS_M)
        prior = FusionParams.from_matrix(identity_weights(knots), knots, floor)
    w0 = prior.matrix
    free = np.asarray(prior.knots) >= hold_below_m  # the rows the fit may move
    if len(y) == 0 or not free.any():
        return prior
    r = gate_distance(x, mask)
    phi = gate_basis(r, prior.knots)
    offset = floor_logits(x, r, prior)  # fixed: the fit learns around the floor, never removes it
    sw = np.ones(len(y)) if sample_weight is None else np.asarray(sample_weight, dtype=np.float64)
    yy = np.asarray(y, dtype=np.int64)

    def objective(flat: FloatArray) -> tuple[float, FloatArray]:
        w = w0.copy()
        w[free] = flat.reshape(int(free.sum()), -1)
        loss, grad = _objective(w.ravel(), x, phi, offset, mask, yy, sw, w0, l2)
        return loss, grad.reshape(w0.shape)[free].ravel()

    res = minimize(
        objective,
        w0[free].ravel().copy(),
        jac=True,
        method="L-BFGS-B",
        options={"maxiter": max_iter},
    )
    w = w0.copy()
    w[free] = res.x.reshape(int(free.sum()), -1)
    return prior.with_weights(w)


__all__ = [
    "ENDPOINT_FEATURES",
    "FEATURES",
    "FLOOR_M",
    "HOLD_BELOW_M",
    "KNOTS_M",
    "MODEL_EPS",
    "FusionModel",
    "FusionParams",
    "endpoint_features",
    "fit_fusion",
    "floor_logits",
    "floor_ramp",
    "frame_inputs",
    "frame_logits",
    "fused_logits",
    "fusion_inputs",
    "gate_basis",
    "gate_distance",
    "identity_weights",
    "log_softmax",
]
