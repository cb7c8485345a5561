"""The distance-gated fusion of the learned model with the goal cues (ahead.core.fusion)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ahead.core.fusion import (
    ENDPOINT_FEATURES,
    FEATURES,
    FLOOR_M,
    HOLD_BELOW_M,
    KNOTS_M,
    MODEL_EPS,
    FusionModel,
    FusionParams,
    endpoint_features,
    fit_fusion,
    floor_ramp,
    frame_inputs,
    frame_logits,
    fused_logits,
    fusion_inputs,
    gate_basis,
    gate_distance,
    identity_weights,
    log_softmax,
)
from ahead.core.goal import goal_features


def test_the_gate_basis_interpolates_between_knots_and_sums_to_one() -> None:
    r = np.array([-1.0, 0.0, 0.04, 0.08, 0.2, 5.0])
    phi = gate_basis(r)
    assert phi.shape == (6, len(KNOTS_M))
    assert np.allclose(phi.sum(axis=1), 1.0)
    assert np.allclose(phi[0], phi[1]) and phi[1, 0] == 1.0  # clipped below the first knot
    assert np.allclose(phi[2, :2], [0.5, 0.5])  # half way between 0 and 0.08 m
    assert phi[3, 1] == 1.0 and phi[-1, -1] == 1.0


def test_identity_weights_serve_the_model_alone() -> None:
    rng = np.random.default_rng(0)
    logp = np.log(rng.dirichlet(np.ones(4), size=7))
    x = fusion_inputs(logp, rng.normal(size=(7, 4, 5)), rng.normal(size=(7, 4, 4)))
    assert x.shape == (7, 4, len(FEATURES))
    z = fused_logits(x, rng.uniform(0, 1, size=7), FusionParams.identity())
    assert np.allclose(z, np.log(np.exp(logp) + MODEL_EPS))


def test_a_model_certain_of_zero_is_floored_not_infinite() -> None:
    x = fusion_inputs(np.array([0.0, -np.inf]), np.zeros((2, 5)), np.zeros((2, 4)))
    assert np.isfinite(x).all() and np.isclose(x[1, 0], np.log(MODEL_EPS))


def test_endpoint_features_point_at_the_candidate_and_along_the_approach() -> None:
    hand = np.zeros((30, 21, 3))
    hand[:, 0, 2] = np.linspace(-0.3, 0.0, 30)  # the palm moved 30 cm along +z and is at the origin
    centres = np.array([[0.0, -0.1, 0.0], [0.0, 0.0, 0.2], [0.0, 0.0, -0.2]])
    f = endpoint_features(hand, centres)
    assert f.shape == (3, len(ENDPOINT_FEATURES))
    assert np.allclose(f[0, :3], [0, -1, 0]) and abs(f[0, 3]) < 1e-9  # below: across the approach
    gate = 0.3 / (0.3 + 0.05)
    assert np.isclose(f[1, 3], gate) and np.isclose(f[2, 3], -gate)  # ahead / behind
    still = np.zeros((30, 21, 3))
    assert np.allclose(endpoint_features(still, centres)[:, 3], 0.0)  # no approach without a move


def test_gate_distance_is_the_nearest_valid_candidate() -> None:
    x = np.zeros((1, 3, len(FEATURES)))
    x[0, :, 1] = [0.5, 0.05, 0.3]
    assert gate_distance(x)[0] == pytest.approx(0.05)
    assert gate_distance(x, np.array([[True, False, True]]))[0] == pytest.approx(0.3)


def synthetic(n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Windows where the model is right far from the candidates and wrong near them, where the palm's
    distance (goal feature 0) gives the target away: only a distance-dependent gate gets both."""
    cands = 5
    y = rng.integers(0, cands, size=n)
    near = rng.uniform(size=n) < 0.5
    d = rng.uniform(0.3, 0.8, size=(n, cands))
    d[near, :] = rng.uniform(0.12, 0.3, size=(int(near.sum()), cands))
    d[np.arange(n), y] = np.where(near, rng.uniform(0.0, 0.05, size=n), d[np.arange(n), y])
    logits = rng.normal(size=(n, cands))
    right = np.where(near, rng.integers(0, cands, size=n), y)  # near the target the model guesses
    logits[np.arange(n), right] += 3.0
    logp = logits - np.log(np.exp(logits).sum(axis=1, keepdims=True))
    goal = np.zeros((n, cands, 5))
    goal[..., 0] = d
    goal[..., 1] = np.log(d + 0.02)
    return fusion_inputs(logp, goal, np.zeros((n, cands, 4))), np.ones((n, cands), dtype=bool), y


def top1(x: np.ndarray, mask: np.ndarray, y: np.ndarray, params: FusionParams) -> float:
    z = log_softmax(fused_logits(x, gate_distance(x, mask), params), mask)
    return float((z.argmax(axis=1) == y).mean())


def test_the_fit_leans_on_distance_near_and_on_the_model_far() -> None:
    rng = np.random.default_rng(1)
    x, mask, y = synthetic(3000, rng)
    params = fit_fusion(x, mask, y)
    xt, mt, yt = synthetic(2000, rng)
    r = gate_distance(xt, mt)
    near, far = r < 0.08, r > 0.25
    fused, alone = top1(xt, mt, yt, params), top1(xt, mt, yt, FusionParams.identity())
    assert fused > alone + 0.3
    z = fused_logits(xt, r, params)
    assert (z[near].argmax(axis=1) == yt[near]).mean() > 0.95  # distance wins where it is strong
    assert (z[far].argmax(axis=1) == yt[far]).mean() > 0.9  # the model still wins far away
    w = params.matrix
    assert w[0, 1] < -1 or w[0, 2] < -1  # near: a closer candidate scores higher
    assert w[-1, 0] > 0.5  # far: the model's log-probability keeps its weight


def test_held_rows_stay_at_the_model_alone_and_the_rest_still_learn() -> None:
    rng = np.random.default_rng(1)
    x, mask, y = synthetic(3000, rng)
    held = fit_fusion(x, mask, y, hold_below_m=HOLD_BELOW_M)
    knots = np.asarray(held.knots)
    w = held.matrix
    assert np.array_equal(w[knots < HOLD_BELOW_M], identity_weights()[knots < HOLD_BELOW_M])
    assert np.abs(w[knots >= HOLD_BELOW_M] - identity_weights()[knots >= HOLD_BELOW_M]).max() > 0.1
    # near a candidate the served score is the model's own (no floor in this fit)
    xt, mt, _ = synthetic(500, rng)
    r = gate_distance(xt, mt)
    near = r < knots[knots < HOLD_BELOW_M].max()
    assert np.allclose(fused_logits(xt, r, held)[near], xt[near][..., 0])
    # holding every row is the prior itself
    assert fit_fusion(x, mask, y, hold_below_m=10.0) == FusionParams.identity()


def test_a_strong_prior_keeps_the_fit_at_the_prior() -> None:
    rng = np.random.default_rng(2)
    x, mask, y = synthetic(500, rng)
    prior = FusionParams.identity()
    pulled = fit_fusion(x, mask, y, prior=prior, l2=1e4)
    assert np.abs(pulled.matrix - identity_weights()).max() < 1e-2


def test_a_fit_without_windows_is_the_prior() -> None:
    prior = FusionParams.from_matrix(identity_weights() * 2)
    empty = np.zeros((0, 3, len(FEATURES)))
    assert fit_fusion(empty, np.zeros((0, 3), bool), np.zeros(0, np.int64), prior=prior) == prior


def test_the_model_file_round_trips_and_a_wrong_one_names_the_fix(tmp_path: Path) -> None:
    w = identity_weights()
    w[0, 1] = -3.0
    model = FusionModel(object=FusionParams.from_matrix(w), about={"source": "data/val"})
    path = tmp_path / "fusion.json"
    model.save(path)
    back = FusionModel.load(path)
    assert back.object == model.object and back.slot == FusionParams.identity()
    assert back.about == {"source": "data/val"}
    with pytest.raises(ValueError, match=r"does not exist; fit one with `ahead fusion fit"):
        FusionModel.load(tmp_path / "nope.json")
    (tmp_path / "bad.json").write_text("{")
    with pytest.raises(ValueError, match="is not JSON"):
        FusionModel.load(tmp_path / "bad.json")
    data = json.loads(path.read_text())
    data["features"] = ["model_logp"]
    (tmp_path / "old.json").write_text(json.dumps(data))
    with pytest.raises(ValueError, match="is not a fusion model with features"):
        FusionModel.load(tmp_path / "old.json")


def test_params_refuse_the_wrong_shape_and_unordered_knots() -> None:
    with pytest.raises(ValueError, match=r"expected 6 x 10"):
        FusionParams(((1.0,),))
    with pytest.raises(ValueError, match="finite"):
        FusionParams.from_matrix(identity_weights() * np.nan)
    with pytest.raises(ValueError, match="increase strictly"):
        FusionParams.from_matrix(np.ones((2, len(FEATURES))), knots=(0.2, 0.1))


def test_the_floor_adds_the_goal_score_near_a_candidate_and_the_fit_keeps_it() -> None:
    assert np.allclose(floor_ramp(np.array([0.0, 0.05, 0.10, 0.15, 0.5]), (0.05, 0.15)), [1, 1, 0.5, 0, 0])
    near, far = FLOOR_M
    assert np.allclose(floor_ramp(np.array([0.0, near, (near + far) / 2, far, 1.0])), [1, 1, 0.5, 0, 0])
    floor = np.zeros(len(FEATURES))
    floor[1] = -40.0  # a goal baseline that weighs distance at 4 nats per 10 cm
    params = FusionParams.from_matrix(identity_weights(), floor=floor)
    x = fusion_inputs(np.log([0.98, 0.02]), np.zeros((2, 5)), np.zeros((2, 4)))
    x[:, 1] = [0.12, 0.02]  # the model is sure of 0, the palm is 2 cm from 1
    z = fused_logits(x, gate_distance(x), params)
    assert int(np.argmax(z)) == 1  # near the target the distance is heard, whatever the model says
    x[:, 1] = [FLOOR_M[1] + 0.12, FLOOR_M[1]]
    assert np.allclose(fused_logits(x, gate_distance(x), params), x[:, 0])  # far away: the model alone
    rng = np.random.default_rng(3)
    xs, mask, y = synthetic(400, rng)
    fitted = fit_fusion(xs, mask, y, prior=params)
    assert fitted.floor == params.floor and fitted.floor_m == FLOOR_M and fitted.knots == params.knots
    with pytest.raises(ValueError, match="floor_m"):
        FusionParams.from_matrix(identity_weights(), floor_m=(0.2, 0.1))


def test_the_shipped_gate_holds_the_model_alone_near_the_candidates() -> None:
    """weights/fusion.json as `make fusion` fits it: near a candidate the served score is the model's
    plus the goal floor (docs/model.md "Near the target"), in both phases."""
    shipped = FusionModel.load(Path(__file__).resolve().parents[2] / "weights" / "fusion.json")
    for target in ("object", "slot"):
        params = shipped.params(target)
        held = np.asarray(params.knots) < HOLD_BELOW_M
        assert held.any() and not held.all()
        assert np.array_equal(params.matrix[held], identity_weights(params.knots)[held])
        assert params.floor_m == FLOOR_M and np.any(np.asarray(params.floor) != 0)
        assert shipped.about[target]["hold_below_m"] == HOLD_BELOW_M


def test_the_frame_paths_single_window_inputs_and_logits_are_the_batched_ones() -> None:
    # The service computes one window at a time with frame_inputs / frame_logits; the fit and every
    # evaluation use the batched functions. They must give the same numbers, including a hand at rest
    # (no speed, no displacement), a candidate at the palm, a model certain of 0, and the shipped gate.
    rng = np.random.default_rng(3)
    shipped = FusionModel.load(Path(__file__).resolve().parents[2] / "weights" / "fusion.json")
    gates = [shipped.slot, FusionParams.identity()]
    gates.append(
        FusionParams.from_matrix(rng.normal(size=(len(KNOTS_M), len(FEATURES))), floor=rng.normal(size=10))
    )
    worst = 0.0
    for trial in range(300):
        n = int(rng.integers(1, 11))
        hand = rng.normal(0.0, 0.3, (30, 21, 3)).astype(np.float32)
        if trial % 5 == 0:
            hand[:] = hand[0]
        head = rng.normal(0.0, 1.0, (30, 6)).astype(np.float32)
        centres = rng.normal(0.0, 0.4, (n, 3)).astype(np.float32)
        if trial % 7 == 0:
            centres[0] = hand[-1, 0]
        probs = rng.dirichlet(np.ones(n))
        probs[0] = 0.0 if trial % 3 == 0 else probs[0]
        logp = np.log(np.maximum(probs, 1e-12))
        batched = fusion_inputs(logp, goal_features(hand, head, centres), endpoint_features(hand, centres))
        single = frame_inputs(probs, hand, head, centres)
        worst = max(worst, float(np.abs(batched - single).max()))
        for params in gates:
            z = fused_logits(batched, gate_distance(batched), params)
            worst = max(worst, float(np.abs(z - frame_logits(single, params)).max()))
    assert worst < 1e-9
