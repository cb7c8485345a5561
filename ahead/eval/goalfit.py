"""The ``goal`` baseline offline: its predictions over a WindowSet, and the fit of its few parameters.

The weights of :data:`ahead.core.goal.FEATURES` are a multinomial logistic regression over the
candidates (maximum likelihood, L-BFGS, a little L2), fitted per phase on training participants only;
the filter's time constant is then chosen on the same windows from a short grid by the likelihood of
the filtered posterior. Nothing is fitted on evaluation participants.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.optimize import minimize

from ahead.core.goal import FEATURES, GoalModel, GoalParams, goal_features, goal_logits
from ahead.data.windows import WindowPhase, WindowSet

TAUS_S = (0.0, 0.05, 0.1, 0.2, 0.3, 0.5)
L2 = 1e-3


def _rows(windows: WindowSet, target: str) -> npt.NDArray[np.bool_]:
    pre = windows.phase == WindowPhase.PRE_GRASP
    return np.asarray(pre if target == "object" else ~pre)


def _features(windows: WindowSet, target: str, idx: npt.NDArray[np.intp]) -> npt.NDArray[np.float64]:
    entities, _, _ = windows.candidates(target)
    out = np.empty((len(idx), entities.shape[1], len(FEATURES)))
    for s in range(0, len(idx), 20000):  # bounded memory on large sets
        i = idx[s : s + 20000]
        out[s : s + len(i)] = goal_features(windows.hand[i], windows.head[i], entities[i, :, :3])
    return out


def filtered(
    logits: npt.NDArray[np.float64],
    mask: npt.NDArray[np.bool_],
    episode: npt.NDArray[np.int64],
    t_end: npt.NDArray[np.float64],
    tau_s: float,
) -> npt.NDArray[np.float64]:
    """Posterior of each window after the filter of :class:`ahead.core.goal.GoalFilter`, run along each
    episode's consecutive windows (rows in time order per episode), vectorised across episodes."""
    z = np.where(mask, logits, -1e9)
    if tau_s > 0 and len(z):
        starts = np.r_[True, episode[1:] != episode[:-1]]
        state = z.copy()
        keep = np.exp(-np.clip(np.diff(t_end, prepend=t_end[0]), 0.0, None) / tau_s)
        keep[starts] = 0.0
        for k in range(1, len(z)):  # a plain recursion; ~1 us a row
            if keep[k] > 0.0:
                state[k] = keep[k] * state[k - 1] + (1.0 - keep[k]) * z[k]
        z = np.where(mask, state, -1e9)
    z = z - z.max(axis=1, keepdims=True)
    e = np.exp(z)
    out: npt.NDArray[np.float64] = e / e.sum(axis=1, keepdims=True)
    return out


def goal_probs(
    windows: WindowSet, target: str, rows: npt.NDArray[np.bool_], model: GoalModel
) -> npt.NDArray[np.float32]:
    """The filtered posterior (len(rows), 10) of the ``rows`` windows (stride-1 windows of whole
    episodes, as the service would see them frame by frame)."""
    idx = np.flatnonzero(rows)
    params = model.params(target)
    _, mask, _ = windows.candidates(target)
    logits = goal_logits(_features(windows, target, idx), params)
    return filtered(logits, mask[idx], windows.episode[idx], windows.t_end[idx], params.tau_s).astype(
        np.float32
    )


def _nll(
    w: npt.NDArray[np.float64],
    f: npt.NDArray[np.float64],
    mask: npt.NDArray[np.bool_],
    y: npt.NDArray[np.int64],
) -> tuple[float, npt.NDArray[np.float64]]:
    z = np.where(mask, f @ w, -1e9)
    z = z - z.max(axis=1, keepdims=True)
    p = np.exp(z)
    p /= p.sum(axis=1, keepdims=True)
    n = len(y)
    loss = -np.log(np.maximum(p[np.arange(n), y], 1e-12)).mean() + L2 * float(w @ w)
    onehot = np.zeros_like(p)
    onehot[np.arange(n), y] = 1.0
    grad = np.einsum("bn,bnk->k", p - onehot, f) / n + 2 * L2 * w
    return float(loss), grad


def fit_phase(windows: WindowSet, target: str, *, stride: int = 3) -> tuple[GoalParams, dict[str, Any]]:
    rows = _rows(windows, target)
    idx_all = np.flatnonzero(rows)
    idx = idx_all[::stride]
    _, mask, tgt = windows.candidates(target)
    f = _features(windows, target, idx)
    res = minimize(
        _nll, np.array(GoalParams().weights), args=(f, mask[idx], tgt[idx]), jac=True, method="L-BFGS-B"
    )
    weights = tuple(float(x) for x in res.x)
    logits = goal_logits(_features(windows, target, idx_all), GoalParams(weights, 0.0))
    scores = {}
    for tau in TAUS_S:
        p = filtered(logits, mask[idx_all], windows.episode[idx_all], windows.t_end[idx_all], tau)
        scores[tau] = float(-np.log(np.maximum(p[np.arange(len(idx_all)), tgt[idx_all]], 1e-12)).mean())
    tau = min(scores, key=lambda k: scores[k])
    return GoalParams(weights, tau), {
        "nll_by_tau": scores,
        "windows": len(idx_all),
        "converged": bool(res.success),
    }


def fit_goal(windows: WindowSet, *, exclude: Sequence[str] = (), source: str = "") -> GoalModel:
    """Fit both phases on ``windows`` minus the ``exclude`` participants."""
    keep = ~np.isin(windows.participant, list(exclude))
    train = windows.select(keep) if not keep.all() else windows
    obj, obj_info = fit_phase(train, "object")
    slot, slot_info = fit_phase(train, "slot")
    about = {
        "source": source,
        "participants": sorted(set(train.participant.tolist())),
        "object": obj_info,
        "slot": slot_info,
    }
    return GoalModel(object=obj, slot=slot, about=about)
