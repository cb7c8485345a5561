"""The distance-gated preview/commit policy on scripted probability streams (III-D)."""

from __future__ import annotations

import numpy as np
import pytest

from ahead.control.policy import Latch, PhasePolicy, PolicyConfig, State
from ahead.errors import ControllerError
from ahead.plugins import Steering

CENTROIDS = {
    "a": np.array([0.0, 0.04, 0.0]),
    "b": np.array([0.10, 0.04, 0.0]),
    "c": np.array([0.20, 0.04, 0.0]),
    "d": np.array([0.25, 0.04, 0.05]),
    "far": np.array([0.9, 0.04, 0.0]),
}
IDS = tuple(CENTROIDS)


def probs(**p: float) -> list[float]:
    rest = (1.0 - sum(p.values())) / (len(IDS) - len(p))
    return [p.get(i, rest) for i in IDS]


def gated(d_top1: float | None = 0.08, d_top3: float | None = 0.25) -> PhasePolicy:
    return PhasePolicy(CENTROIDS, d_top1, d_top3, Steering.GATED)


def palm_at(id: str, distance: float) -> np.ndarray:
    return CENTROIDS[id] + np.array([0.0, distance, 0.0])  # straight above: distance is exact


def test_neighbourhood_is_top3_nearest_within_r_nbr() -> None:
    p = gated()
    assert p.neighbourhood("a") == ("a", "b", "c")
    assert p.neighbourhood("c") == ("c", "d", "b")
    assert p.neighbourhood("far") == ("far",)  # nothing else within 0.3 m


def test_idle_preview_commit_as_the_palm_approaches() -> None:
    p = gated()
    assert p.step(0.00, IDS, probs(a=0.7), palm_at("a", 0.5)) is None  # far: idle
    d = p.step(0.02, IDS, probs(a=0.7), palm_at("a", 0.2))
    assert d is not None and d.state is State.PREVIEW and d.previous is State.IDLE
    assert d.candidates == ("a", "b", "c") and "d_top3" in d.reason
    assert d.point is not None and np.allclose(d.point, np.mean([CENTROIDS[i] for i in "abc"], axis=0))
    assert p.step(0.04, IDS, probs(a=0.7), palm_at("a", 0.15)) is None  # same set: no transition
    d = p.step(0.06, IDS, probs(a=0.7), palm_at("a", 0.05))
    assert d is not None and d.state is State.COMMIT and d.target_id == "a" and "d_top1" in d.reason
    assert d.point is not None and np.allclose(d.point, CENTROIDS["a"])
    assert [h.state for h in p.history] == [State.PREVIEW, State.COMMIT]


def test_no_commit_without_a_latch_even_inside_d_top1() -> None:
    p = gated()
    d = p.step(0.0, IDS, probs(a=0.5), palm_at("a", 0.02))  # top-1 at 0.5 < 0.65: preview only
    assert d is not None and d.state is State.PREVIEW
    assert p.step(0.02, IDS, probs(a=0.5), palm_at("a", 0.02)) is None
    d = p.step(0.04, IDS, probs(a=0.66), palm_at("a", 0.02))
    assert d is not None and d.state is State.COMMIT


def test_without_d_top1_the_policy_previews_but_never_commits() -> None:
    p = gated(d_top1=None)
    states = [p.step(t, IDS, probs(a=0.99), palm_at("a", 0.01)) for t in np.arange(0, 1, 0.01)]
    assert [d.state for d in states if d is not None] == [State.PREVIEW]


def test_hysteresis_switches_only_after_the_challenger_holds_for_0_1_s() -> None:
    p = gated(d_top1=0.3)
    palm = np.array([0.05, 0.06, 0.0])  # between a and b, within d_top1 of both
    d = p.step(0.0, IDS, probs(a=0.8), palm)
    assert d is not None and d.state is State.COMMIT and d.target_id == "a"
    # b above 0.65 for 0.08 s, then a dip: no switch, and the timer restarts
    for t in (0.01, 0.03, 0.05, 0.07, 0.09):
        assert p.step(t, IDS, probs(b=0.7), palm) is None
    assert p.step(0.10, IDS, probs(b=0.6), palm) is None
    decisions = [p.step(t, IDS, probs(b=0.7), palm) for t in np.arange(0.11, 0.30, 0.01)]
    switched = [d for d in decisions if d is not None]
    assert len(switched) == 1 and switched[0].target_id == "b" and switched[0].state is State.COMMIT
    assert switched[0].t == pytest.approx(0.21)  # 0.1 s after the challenger's new run began
    assert "held above 0.65 for 0.1 s" in switched[0].reason


def test_hysteresis_needs_the_same_challenger_throughout() -> None:
    latch = Latch(0.65, 0.1)
    assert latch.update(0.0, IDS, probs(a=0.9)) == "a"
    for k, t in enumerate(np.arange(0.01, 0.5, 0.01)):  # b and c take turns above 0.65
        assert latch.update(float(t), IDS, probs(b=0.7) if k % 5 < 3 else probs(c=0.7)) == "a"


def test_recovery_after_a_wrong_preview() -> None:
    p = gated()
    d = p.step(0.0, IDS, probs(far=0.9), palm_at("far", 0.2))
    assert d is not None and d.state is State.PREVIEW and d.candidates == ("far",)
    # The hand turns toward c. The latch keeps "far" for 0.1 s, whose distance now says idle; then the
    # latch moves to c and a new preview follows.
    decisions = [p.step(0.01 * k, IDS, probs(c=0.9), palm_at("c", 0.2)) for k in range(1, 15)]
    out = [d for d in decisions if d is not None]
    assert out[0].state is State.IDLE and out[0].t == pytest.approx(0.01)
    assert out[1].state is State.PREVIEW and out[1].candidates == ("c", "d", "b")
    assert out[1].t == pytest.approx(0.11)
    d = p.step(0.2, IDS, probs(c=0.9), palm_at("c", 0.03))
    assert d is not None and d.state is State.COMMIT and d.target_id == "c"


def test_a_commit_is_dropped_when_the_palm_leaves() -> None:
    p = gated()
    p.step(0.0, IDS, probs(a=0.9), palm_at("a", 0.05))
    assert p.state is State.COMMIT
    assert p.step(0.01, IDS, probs(a=0.9), palm_at("a", 0.5)) is None  # must stay away leave_s (0.1 s)
    d = None
    for t in np.arange(0.02, 0.2, 0.01):
        d = d or p.step(float(t), IDS, probs(a=0.9), palm_at("a", 0.5))
    assert d is not None and d.state is State.IDLE and d.previous is State.COMMIT


def test_preview_falls_back_to_idle_beyond_d_top3() -> None:
    p = gated()
    p.step(0.0, IDS, probs(a=0.5), palm_at("a", 0.2))
    d = p.step(0.02, IDS, probs(a=0.5), palm_at("a", 0.3))
    assert d is not None and d.state is State.IDLE and d.point is None


def test_follow_commits_to_every_new_top1() -> None:
    p = PhasePolicy(CENTROIDS, None, None, Steering.FOLLOW)
    seq = ["a", "a", "b", "b", "a"]
    out = [p.step(0.01 * k, IDS, probs(**{i: 1.0}), palm_at(i, 0.3)) for k, i in enumerate(seq)]
    assert [d.target_id if d else None for d in out] == ["a", None, "b", None, "a"]


def test_select_commits_only_to_the_selection() -> None:
    p = PhasePolicy(CENTROIDS, 0.08, 0.25, Steering.SELECT)
    assert p.step(0.0, IDS, probs(a=0.99), palm_at("a", 0.0)) is None
    d = p.step(0.1, IDS, probs(a=0.99), palm_at("a", 0.0), selected="c")
    assert d is not None and d.state is State.COMMIT and d.target_id == "c" and "selected" in d.reason


def test_illegal_transitions_raise() -> None:
    p = gated()
    with pytest.raises(ControllerError, match="idle -> idle"):
        p._go(0.0, State.IDLE, None, "nothing")
    with pytest.raises(ControllerError, match="not a candidate"):
        p._go(0.0, State.COMMIT, "ghost", "typo")


def test_config_defaults_are_the_papers() -> None:
    c = PolicyConfig()
    assert (c.latch, c.switch_s, c.r_nbr, c.neighbours) == (0.65, 0.1, 0.3, 3)


def test_commit_p_keeps_a_stale_latch_from_committing() -> None:
    """A latch outlives its evidence; with ``commit_p`` a commit also needs it probable now."""
    paper = gated()
    gate = PhasePolicy(CENTROIDS, 0.08, 0.25, Steering.GATED, PolicyConfig(commit_p=0.95))
    for p in (paper, gate):
        p.step(0.0, IDS, probs(b=0.7), palm_at("b", 0.5))  # b latched while the palm is far
    # the evidence has moved to a (below the latch, so b stays latched); the palm passes near b
    now = probs(a=0.5, b=0.3)
    d = paper.step(0.1, IDS, now, palm_at("b", 0.05))
    assert d is not None and d.state is State.COMMIT and d.target_id == "b"  # the paper's rule commits
    d = gate.step(0.1, IDS, now, palm_at("b", 0.05))
    assert d is None or d.state is not State.COMMIT  # the gate waits
    d = gate.step(0.2, IDS, probs(b=0.97), palm_at("b", 0.05))
    assert d is not None and d.state is State.COMMIT and d.target_id == "b"  # real evidence commits


def test_commit_speed_waits_for_a_hand_that_slows_down() -> None:
    """A change of mind redirects a hand in full flight: with ``commit_speed`` a commit waits until
    the palm slows, while the preview (the robot's first motion) is left alone."""
    gate = PhasePolicy(CENTROIDS, 0.08, 0.25, Steering.GATED, PolicyConfig(commit_speed=0.2))
    sure = probs(b=0.97)
    t, decisions = 0.0, []
    # 0.5 m/s straight down onto b, 90 Hz: within d_top1 from 0.08 m on, still fast
    for k in range(90):
        t = k / 90
        d = gate.step(t, IDS, sure, palm_at("b", max(0.3 - 0.5 * t, 0.04)))
        decisions.append(d)
        if d is not None:
            assert d.state is not State.COMMIT or 0.3 - 0.5 * t <= 0.04, "committed in full flight"
    assert gate.state is State.COMMIT and gate.target_id == "b"  # the stopped palm commits
    commit = next(d for d in decisions if d is not None and d.state is State.COMMIT)
    # within d_top1 (0.08 m) from 0.44 s on, but at 0.5 m/s until it stopped at 0.52 s
    assert commit.t > (0.3 - 0.04) / 0.5
    assert any(d is not None and d.state is State.PREVIEW for d in decisions)  # the preview came first


def test_commit_speed_is_a_displacement_not_a_frame_difference() -> None:
    """Millimetres of tracking jitter at 90 Hz are 0.2-0.4 m/s frame to frame; over 0.1 s they are
    a few cm/s, so a still, jittering palm commits."""
    rng = np.random.default_rng(0)
    gate = PhasePolicy(CENTROIDS, 0.08, 0.25, Steering.GATED, PolicyConfig(commit_speed=0.1))
    for k in range(30):
        palm = palm_at("b", 0.05) + rng.normal(0.0, 0.002, 3)
        gate.step(k / 90, IDS, probs(b=0.97), palm)
    assert gate.state is State.COMMIT


def test_commit_speed_none_is_the_rule_without_it() -> None:
    p = gated()
    d = p.step(0.0, IDS, probs(b=0.97), palm_at("b", 0.05))
    assert d is not None and d.state is State.COMMIT  # no speed needed, no history needed
