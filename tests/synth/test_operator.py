"""The synthetic operator: motor-control statistics, events, interfaces, tracking artefacts, protocol."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest

from ahead.core.geometry import FloatArray, rotate
from ahead.core.hand import NUM_OPENXR_JOINTS, OPENXR_JOINTS, PALM
from ahead.core.scene import Cuboid, Scene
from ahead.protocol.messages import MAX_ABS_POSITION_M, Event, Frame, Select
from ahead.scene_io import load_scene
from ahead.synth import hand_model
from ahead.synth.operator import (
    CUE_HEIGHT_M,
    DWELL_RADIUS_M,
    HESITATION_RADIUS_M,
    IdleMotion,
    Interface,
    SyntheticOperator,
    TrialMotion,
)
from ahead.synth.participants import (
    BROAD_POPULATION,
    PARTICIPANTS,
    POPULATION,
    participant,
    random_participant,
)

ROOT = Path(__file__).resolve().parents[2]
THUMB_TIP = OPENXR_JOINTS.index("thumb_tip")
INDEX_TIP = OPENXR_JOINTS.index("index_tip")
N_PER_PARTICIPANT = 50


@pytest.fixture(scope="module")
def scene() -> Scene:
    return load_scene(ROOT / "configs" / "scenes" / "tabletop.yaml")


def _run(scene: Scene, pid: str, n: int, seed: int, interface: Interface = "natural") -> list[TrialMotion]:
    op = SyntheticOperator(participant(pid), seed=seed)
    pick = np.random.default_rng(seed + 1000)
    out = []
    for i in range(n):
        obj = scene.object_ids[pick.integers(len(scene.object_ids))]
        slot = scene.slot_ids[pick.integers(len(scene.slot_ids))]
        out.append(op.trial(scene, obj, slot, t0=10.0 + 20.0 * i, interface=interface))
    return out


@pytest.fixture(scope="module")
def natural(scene: Scene) -> dict[str, list[TrialMotion]]:
    return {pid: _run(scene, pid, N_PER_PARTICIPANT, seed=11 + k) for k, pid in enumerate(PARTICIPANTS)}


@pytest.fixture(scope="module")
def every_trial(natural: dict[str, list[TrialMotion]]) -> list[TrialMotion]:
    return [tm for trials in natural.values() for tm in trials]


def _obj(scene: Scene, ident: str) -> Cuboid:
    return next(o for o in scene.objects if o.id == ident)


def _smooth(x: FloatArray, k: int = 5) -> FloatArray:
    kernel = np.ones(k) / k
    padded = np.pad(x, ((k // 2, k // 2), (0, 0)), mode="edge")
    out: FloatArray = np.stack(
        [np.convolve(padded[:, c], kernel, "valid") for c in range(x.shape[1])], axis=1
    )
    return out


def _palm_speed(tm: TrialMotion) -> FloatArray:
    palm = _smooth(tm.joints[:, PALM])
    out: FloatArray = np.linalg.norm(np.gradient(palm, tm.times, axis=0), axis=1)
    return out


def _reach(tm: TrialMotion) -> tuple[float, float]:
    """(kinematic onset, time of peak speed) of the reach: the last time below 10% of the peak before it."""
    speed = _palm_speed(tm)
    window = tm.times <= tm.t_grasp
    i_peak = int(np.argmax(np.where(window, speed, -1.0)))
    below = np.flatnonzero(speed[:i_peak] < 0.1 * speed[i_peak])
    i_on = int(below[-1]) if below.size else 0
    return float(tm.times[i_on]), float(tm.times[i_peak])


def _aperture(tm: TrialMotion) -> FloatArray:
    a = np.linalg.norm(tm.joints[:, THUMB_TIP] - tm.joints[:, INDEX_TIP], axis=1)
    out: FloatArray = _smooth(a[:, None])[:, 0]
    return out


def _head_heading(tm: TrialMotion) -> FloatArray:
    fwd = rotate(tm.head_rotation, np.array([0.0, 0.0, 1.0]))
    out: FloatArray = np.degrees(np.arctan2(fwd[:, 0], fwd[:, 2]))
    return out


def _at(tm: TrialMotion, t: float) -> int:
    return int(np.searchsorted(tm.times, t))


def _box_distance(p: FloatArray, obj: Cuboid) -> float:
    local = rotate(obj.rotation * np.array([-1.0, -1.0, -1.0, 1.0]), p - obj.position)
    return float(np.linalg.norm(np.maximum(np.abs(local) - 0.5 * obj.size, 0.0)))


def _max_deviation(path: FloatArray) -> tuple[float, float]:
    """(max distance from the chord, max signed horizontal-lateral offset), both over the chord length."""
    chord = path[-1] - path[0]
    length = float(np.linalg.norm(chord))
    u = chord / length
    rel = path - path[0]
    perp = rel - np.outer(rel @ u, u)
    side = np.cross(np.array([0.0, 1.0, 0.0]), u)
    side = side / max(float(np.linalg.norm(side)), 1e-9)
    lateral = perp @ side
    return float(np.linalg.norm(perp, axis=1).max() / length), float(
        lateral[np.argmax(np.abs(lateral))] / length
    )


# --------------------------------------------------------------------------- motor-control findings


def test_speed_profile_is_bell_shaped_with_an_early_peak(every_trial: list[TrialMotion]) -> None:
    fractions = []
    for tm in every_trial:
        onset, peak = _reach(tm)
        fractions.append((peak - onset) / (tm.t_grasp - onset))
    f = np.array(fractions)
    assert 0.3 <= np.median(f) <= 0.6, np.median(f)
    assert np.mean((f >= 0.2) & (f <= 0.7)) >= 0.85


def test_reach_duration_grows_with_distance(scene: Scene) -> None:
    op = SyntheticOperator(PARTICIPANTS["p3"], seed=5)
    pick = np.random.default_rng(6)
    distance, duration = [], []
    for i in range(100):
        start = np.array([pick.uniform(-0.2, 0.4), pick.uniform(0.12, 0.3), pick.uniform(-0.65, -0.3)])
        obj = scene.object_ids[pick.integers(len(scene.object_ids))]
        tm = op.trial(scene, obj, "slot_3", t0=1.0 + 20 * i, start_palm=start)
        onset, _ = _reach(tm)
        distance.append(np.linalg.norm(tm.joints[_at(tm, tm.t_grasp), PALM] - tm.joints[0, PALM]))
        duration.append(tm.t_grasp - onset)
    slope = np.polyfit(distance, duration, 1)[0]
    r = np.corrcoef(distance, duration)[0, 1]
    assert slope > 0.1, slope  # seconds per metre (Fitts: ~0.3-0.6 here, with trial-to-trial scatter)
    assert r > 0.2, r


def test_head_turns_toward_the_target_before_the_hand_leaves(every_trial: list[TrialMotion]) -> None:
    ahead, considered = 0, 0
    for tm in every_trial:
        heading = _head_heading(tm)
        change = heading[_at(tm, tm.t_grasp - 0.15)] - heading[0]
        if abs(change) < 8.0:  # already looking that way: no turn to measure
            continue
        considered += 1
        ahead += (heading[_at(tm, tm.t_onset)] - heading[0]) / change > 0.5
    assert considered >= 80
    assert ahead / considered >= 0.75


def test_head_turns_only_partway_and_imperfectly(scene: Scene, every_trial: list[TrialMotion]) -> None:
    off_target = []
    for tm in every_trial:
        i = _at(tm, tm.t_grasp - 0.2)
        forward = rotate(tm.head_rotation[i], np.array([0.0, 0.0, 1.0]))
        to_obj = _obj(scene, tm.object_id).position - tm.head_position[i]
        cos = forward @ to_obj / np.linalg.norm(to_obj)
        off_target.append(np.degrees(np.arccos(np.clip(cos, -1, 1))))
    off = np.array(off_target)
    assert np.median(off) > 5.0  # the eyes do the rest of the gaze shift
    assert np.percentile(off, 90) < 40.0  # but the head is broadly oriented toward it
    # No perfect head cue: some trials show no early head turn at all.
    no_lead = [abs(_head_heading(tm)[_at(tm, tm.t_onset)] - _head_heading(tm)[0]) < 3.0 for tm in every_trial]
    assert np.mean(no_lead) >= 0.05


def test_peak_aperture_scales_with_width_and_comes_late_in_the_reach(every_trial: list[TrialMotion]) -> None:
    width, peak, timing = [], [], []
    for tm in every_trial:
        onset, _ = _reach(tm)
        window = (tm.times >= onset) & (tm.times <= tm.t_grasp)
        ap = _aperture(tm)
        i = int(np.argmax(np.where(window, ap, -1.0)))
        width.append(tm.grip_width)
        peak.append(ap[i])
        timing.append((tm.times[i] - onset) / (tm.t_grasp - onset))
    slope = np.polyfit(width, peak, 1)[0]
    assert 0.4 < slope < 1.8, slope
    assert np.all(np.array(peak) > np.array(width))  # the hand opens wider than the object
    assert 0.55 <= np.median(timing) <= 0.8, np.median(timing)


def test_transport_paths_vary_more_than_reaches(every_trial: list[TrialMotion]) -> None:
    reach_dev, transport_dev, reach_lat, transport_lat = [], [], [], []
    for tm in every_trial:
        palm = tm.joints[:, PALM]
        i_move, i_grasp = _at(tm, tm.t_move), _at(tm, tm.t_grasp)
        d, lat = _max_deviation(palm[i_move : i_grasp + 1])
        reach_dev.append(d)
        reach_lat.append(lat)
        d, lat = _max_deviation(palm[i_grasp:])
        transport_dev.append(d)
        transport_lat.append(lat)
    assert np.median(transport_dev) > 1.3 * np.median(reach_dev)

    def iqr(x: list[float]) -> float:
        q1, q3 = np.percentile(x, [25, 75])
        return float(q3 - q1)

    assert iqr(transport_lat) > 1.2 * iqr(reach_lat)  # sideways bows of either sign


def test_hesitations_occur_at_the_configured_rate_and_head_for_the_distractor(
    scene: Scene, natural: dict[str, list[TrialMotion]]
) -> None:
    trials = natural["p4"] + _run(scene, "p4", 110, seed=77)
    centres = {o.id: o.position for o in scene.objects}

    def eligible(tm: TrialMotion) -> bool:
        c = centres[tm.object_id]
        return any(
            k != tm.object_id and np.linalg.norm((p - c)[[0, 2]]) <= HESITATION_RADIUS_M
            for k, p in centres.items()
        )

    pool = [tm for tm in trials if eligible(tm)]
    rate = np.mean([tm.hesitated_toward is not None for tm in pool])
    assert abs(rate - PARTICIPANTS["p4"].hesitation_rate) < 0.12, rate
    p1_rate = np.mean([tm.hesitated_toward is not None for tm in natural["p1"]])
    assert p1_rate < rate
    # The early reach really heads for the distractor: the hand's direction at a third of the reach.
    toward = []
    for tm in pool:
        if tm.hesitated_toward is None:
            continue
        start = tm.joints[0, PALM]
        early = tm.joints[_at(tm, tm.t_move + 0.33 * (tm.t_grasp - tm.t_move)), PALM] - start
        to_d = centres[tm.hesitated_toward] - start
        to_t = centres[tm.object_id] - start
        cos = [early @ v / (np.linalg.norm(early) * np.linalg.norm(v)) for v in (to_d, to_t)]
        toward.append(cos[0] > cos[1])
    assert np.mean(toward) >= 0.6


def test_corrections_are_present(every_trial: list[TrialMotion]) -> None:
    corrections = np.array([tm.corrections for tm in every_trial])
    assert 0.2 < np.mean(corrections > 0) < 0.95


# --------------------------------------------------------------------------------- events, timing


def test_events_are_ordered_and_located(scene: Scene, every_trial: list[TrialMotion]) -> None:
    slots = {s.id: s for s in scene.slots}
    for tm in every_trial:
        assert [e.kind for e in tm.events] == ["grasp", "slot_entry", "release"]
        grasp, entry, release = tm.events
        assert grasp.object_id == release.object_id == tm.object_id and entry.slot_id == tm.slot_id
        assert tm.t_start < tm.t_onset < grasp.t < entry.t < release.t
        assert (tm.t_grasp, tm.t_slot_entry, tm.t_release) == (grasp.t, entry.t, release.t)
        assert tm.t_release == tm.times[-1] and tm.t_start == tm.times[0]
        obj = _obj(scene, tm.object_id)
        i = _at(tm, grasp.t)
        assert _box_distance(tm.joints[i, PALM], obj) < 0.09  # the palm is over the object
        assert np.linalg.norm(tm.joints[i, PALM] - obj.position) < 0.16
        for tip in (THUMB_TIP, INDEX_TIP):  # the fingertips on its faces
            assert _box_distance(tm.joints[i, tip], obj) < 0.035
        slot = slots[tm.slot_id]
        assert np.linalg.norm(tm.object_position[_at(tm, entry.t)] - slot.centre) <= slot.radius
        assert np.linalg.norm(tm.object_position[_at(tm, entry.t) - 1] - slot.centre) > slot.radius
        end_palm = np.linalg.norm(tm.joints[-1, PALM] - slot.centre)
        assert end_palm <= slot.radius  # anywhere inside, not at the centre
    ends = [np.linalg.norm(tm.joints[-1, PALM] - slots[tm.slot_id].centre) for tm in every_trial]
    assert np.std(ends) > 0.01 and np.min(ends) < np.mean(ends) - 0.01


def test_trial_durations_match_the_paper(natural: dict[str, list[TrialMotion]]) -> None:
    means = {pid: np.mean([tm.t_release - tm.t_start for tm in trials]) for pid, trials in natural.items()}
    assert 3.2 <= np.mean(list(means.values())) <= 4.2, means  # paper III-B.2: 3.7 s on average
    assert all(2.2 <= m <= 5.2 for m in means.values()), means


def test_timestamps_are_strictly_increasing_with_realistic_jitter(every_trial: list[TrialMotion]) -> None:
    gaps, long_gaps, repeats = [], 0, 0
    for tm in every_trial:
        dt = np.diff(tm.times)
        assert np.all(dt > 0)
        gaps.append(dt)
        long_gaps += int(np.sum(dt > 1.6 / 60))
        same = np.all(tm.joints[1:] == tm.joints[:-1], axis=(1, 2)) & tm.tracked[1:] & tm.tracked[:-1]
        repeats += int(same.sum())
    dt = np.concatenate(gaps)
    normal = dt[dt < 1.5 / 60]
    assert abs(np.median(normal) - 1 / 60) < 0.0005
    assert 0.0005 < np.std(normal) < 0.004  # a few milliseconds of jitter
    assert long_gaps > 0 and repeats > 0  # dropped and repeated tracking frames


def test_dropouts_hold_the_last_tracked_joints(natural: dict[str, list[TrialMotion]]) -> None:
    trials = natural["p5"]
    with_dropout = 0
    for tm in trials:
        untracked = ~tm.tracked
        if not untracked.any():
            continue
        with_dropout += 1
        edges = np.flatnonzero(np.diff(np.concatenate([[0], untracked.astype(int), [0]])))
        for a, b in zip(edges[::2], edges[1::2], strict=True):
            assert 0.02 <= tm.times[b - 1] - tm.times[a - 1] <= 0.36  # 50-300 ms, give or take a frame
            assert np.array_equal(tm.joints[a:b], np.broadcast_to(tm.joints[a - 1], tm.joints[a:b].shape))
        for e in tm.events:
            assert tm.tracked[_at(tm, e.t)]
    assert with_dropout >= 0.3 * len(trials)
    assert all(tm.tracked.all() for tm in natural["p1"][:5]) or PARTICIPANTS["p1"].dropout_rate > 0


def test_everything_is_finite_and_within_protocol_bounds(every_trial: list[TrialMotion]) -> None:
    for tm in every_trial:
        n = tm.times.shape[0]
        assert tm.joints.shape == (n, NUM_OPENXR_JOINTS, 3)
        assert tm.tracked.shape == (n,) and tm.tracked.dtype == bool
        assert tm.head_position.shape == (n, 3) and tm.head_rotation.shape == (n, 4)
        for arr in (tm.times, tm.joints, tm.head_position, tm.head_rotation, tm.object_position):
            assert np.all(np.isfinite(arr))
        assert np.abs(tm.joints).max() <= MAX_ABS_POSITION_M and np.abs(tm.head_position).max() <= 10
        assert np.allclose(np.linalg.norm(tm.head_rotation, axis=1), 1.0, atol=1e-9)
        # Nothing under the table but tracking noise: the pose is kept 4 mm clear, the noise is not.
        noise = PARTICIPANTS[tm.participant].tracking_noise_m
        assert tm.joints[:, :, 1].min() > -10 * noise, (tm.participant, tm.joints[:, :, 1].min())


def test_skeleton_has_plausible_constant_bone_lengths(natural: dict[str, list[TrialMotion]]) -> None:
    for pid in ("p4", "p5"):
        scale = PARTICIPANTS[pid].hand_scale
        reference = hand_model.bone_lengths(hand_model.local_hand(0.06, scale, 0.3))
        for tm in natural[pid][:10]:
            lengths = hand_model.bone_lengths(tm.joints)
            assert np.all(np.abs(np.median(lengths, axis=0) - reference) < 0.003)
            assert np.all(np.std(lengths, axis=0) < 0.004)
            assert lengths.min() > 0.006 and lengths.max() < 0.09


# ------------------------------------------------------------------------------ people differ


def test_participants_differ_measurably(natural: dict[str, list[TrialMotion]]) -> None:
    def mean(pid: str, f: object) -> float:
        return float(np.mean([f(tm) for tm in natural[pid]]))  # type: ignore[operator]

    reach = {pid: mean(pid, lambda tm: tm.t_grasp - tm.t_onset) for pid in PARTICIPANTS}
    assert reach["p2"] > 1.3 * reach["p1"]

    def head_lead(tm: TrialMotion) -> float:
        heading = _head_heading(tm)
        change = heading[_at(tm, tm.t_grasp - 0.15)] - heading[0]
        if abs(change) < 5.0:
            return np.nan
        half = np.flatnonzero((heading - heading[0]) / change > 0.5)
        return float(tm.t_onset - tm.times[half[0]]) if half.size else np.nan

    leads = {pid: np.nanmean([head_lead(tm) for tm in natural[pid]]) for pid in ("p1", "p3")}
    assert leads["p3"] > leads["p1"] + 0.15, leads
    span = {
        pid: mean(pid, lambda tm: np.linalg.norm(tm.joints[0, 15] - tm.joints[0, 1])) for pid in PARTICIPANTS
    }
    assert span["p5"] > span["p4"] * 1.1  # hand size
    drop = {pid: mean(pid, lambda tm: np.mean(~tm.tracked)) for pid in PARTICIPANTS}
    assert drop["p5"] > 3 * drop["p1"]


def test_participant_lookup_and_population() -> None:
    assert participant("p3") is PARTICIPANTS["p3"]
    assert participant("random:7") == participant("random:7")
    assert participant("random:7") != participant("random:8")
    with pytest.raises(ValueError, match=r"p1, p2, p3, p4, p5, lab1, random:<seed>"):
        participant("p6")
    # the fine-tuning stand-in is unlike the training population: outside its ranges in several traits
    lab1 = participant("lab1")
    outside = [n for n, (lo, hi) in BROAD_POPULATION.items() if not lo <= getattr(lab1, n) <= hi]
    assert len(outside) >= 3, outside
    rng = np.random.default_rng(0)
    for _ in range(20):
        rp = random_participant(rng)
        for name, (lo, hi) in POPULATION.items():
            assert lo <= getattr(rp, name) <= hi
    for p in PARTICIPANTS.values():  # the population covers the five
        for name, (lo, hi) in POPULATION.items():
            assert lo <= getattr(p, name) <= hi


def test_random_participants_generate_valid_trials(scene: Scene) -> None:
    for seed in range(3):
        op = SyntheticOperator(participant(f"random:{seed}"), seed=seed)
        tm = op.trial(scene, "blue_box", "slot_2", t0=0.0)
        assert [e.kind for e in tm.events] == ["grasp", "slot_entry", "release"]
        assert np.all(np.isfinite(tm.joints))


# ---------------------------------------------------------------------------------- determinism


def test_same_seed_same_trial_different_seed_different(scene: Scene) -> None:
    def make(seed: int) -> TrialMotion:
        return SyntheticOperator(PARTICIPANTS["p2"], seed=seed).trial(scene, "green_box", "slot_4", t0=3.0)

    a, b, c = make(1), make(1), make(2)
    for name in ("times", "joints", "tracked", "head_position", "head_rotation", "object_position"):
        assert np.array_equal(getattr(a, name), getattr(b, name))
    assert a.events == b.events
    assert a.joints.shape != c.joints.shape or not np.array_equal(a.joints, c.joints)


# ----------------------------------------------------------------------------------- interfaces


def test_ui_interface_selects_instead_of_grasping(scene: Scene) -> None:
    slots = {s.id: s for s in scene.slots}
    for tm in _run(scene, "p2", 12, seed=3, interface="ui"):
        assert tm.events == []
        assert [(s.target, s.action) for s in tm.selects] == [
            ("object", "select"),
            ("object", "execute"),
            ("slot", "select"),
            ("slot", "execute"),
        ]
        assert [s.id for s in tm.selects] == [tm.object_id, tm.object_id, tm.slot_id, tm.slot_id]
        times = [s.t for s in tm.selects]
        assert times == sorted(times) and times[1] - times[0] >= 0.45 and times[3] - times[2] >= 0.45
        assert tm.t_grasp == times[1] and tm.t_release == times[3] == tm.times[-1]
        ap = np.linalg.norm(tm.joints[:, THUMB_TIP] - tm.joints[:, INDEX_TIP], axis=1)
        obj = _obj(scene, tm.object_id)
        cue = obj.position + np.array([0.0, 0.5 * obj.size[1] + CUE_HEIGHT_M, 0.0])
        pinch_at = 0.5 * (tm.joints[:, THUMB_TIP] + tm.joints[:, INDEX_TIP])
        # a pinch at the cue sphere opens the menu before the selection...
        before = (tm.times < times[0] - 0.3) & (ap < 0.03)
        assert before.any() and np.linalg.norm(pinch_at[before] - cue, axis=1).min() < 0.05
        # ...which is a pinch on the menu's panel, next to the cue
        i = _at(tm, times[0])
        assert ap[i] < 0.03 and 0.04 < np.linalg.norm(pinch_at[i] - cue) < 0.16
        i = _at(tm, times[2])
        assert ap[i] < 0.03
        slot = slots[tm.slot_id]
        assert np.linalg.norm(tm.joints[i, PALM] - slot.centre) < slot.radius + 0.15


def test_dwell_interface_hovers_near_the_object_before_grasping(scene: Scene) -> None:
    for tm in _run(scene, "p5", 12, seed=4, interface="dwell"):
        assert [e.kind for e in tm.events] == ["grasp", "slot_entry", "release"]
        centre = _obj(scene, tm.object_id).position
        i_grasp = _at(tm, tm.t_grasp)
        near = np.linalg.norm(tm.joints[: i_grasp + 1, PALM] - centre, axis=1) <= DWELL_RADIUS_M
        best, start = 0.0, None
        for k in range(i_grasp + 1):
            if not near[k]:
                start = None
                continue
            start = k if start is None else start
            if tm.t_grasp - tm.times[k] <= 0.6:  # a dwell that ends just before the grasp
                best = max(best, float(tm.times[k] - tm.times[start]))
        assert best >= 1.0, best


# ------------------------------------------------------------------------------- protocol, rest


def test_messages_are_valid_protocol_objects_in_time_order(scene: Scene) -> None:
    op = SyntheticOperator(PARTICIPANTS["p5"], seed=9)
    interfaces: tuple[Interface, ...] = ("natural", "ui")
    for interface in interfaces:
        tm = op.trial(scene, "cyan_box", "slot_1", t0=50.0, interface=interface)
        msgs = tm.messages()
        frames = [m for m in msgs if isinstance(m, Frame)]
        assert len(frames) == tm.times.shape[0]
        assert [m.t for m in msgs] == sorted(m.t for m in msgs)
        for f in frames[:: max(1, len(frames) // 20)]:
            assert Frame.model_validate(f.model_dump()) == f
            assert len(f.joints) == 26
        assert [f.tracked for f in frames] == tm.tracked.tolist()
        others = [m for m in msgs if not isinstance(m, Frame)]
        expected: list[Event | Select] = [*tm.events, *tm.selects]
        assert others == sorted(expected, key=lambda m: m.t)
        for previous, m in itertools.pairwise(msgs):
            if not isinstance(m, Frame):  # an event or select follows the frame it happened in
                assert previous.t == m.t


def test_rest_returns_the_hand_and_chains_trials(scene: Scene) -> None:
    op = SyntheticOperator(PARTICIPANTS["p1"], seed=2)
    tm = op.trial(scene, "red_box", "slot_5", t0=1.0)
    idle = op.rest(tm.t_release + 1 / 60, 2.0)
    assert isinstance(idle, IdleMotion)
    assert np.linalg.norm(idle.joints[0, PALM] - tm.joints[-1, PALM]) < 0.03
    assert np.linalg.norm(idle.joints[-1, PALM] - idle.end_palm) < 0.03
    assert np.all(np.diff(idle.times) > 0) and idle.times[-1] - idle.times[0] <= 2.0
    assert all(isinstance(f, Frame) for f in idle.messages())
    nxt = op.trial(scene, "blue_box", "slot_2", t0=idle.times[-1] + 1 / 60, start_palm=idle.end_palm)
    assert np.linalg.norm(nxt.joints[0, PALM] - idle.joints[-1, PALM]) < 0.03


def test_bad_arguments_are_refused(scene: Scene) -> None:
    op = SyntheticOperator(PARTICIPANTS["p1"], seed=0)
    with pytest.raises(ValueError, match="red_box"):
        op.trial(scene, "nope", "slot_1", t0=0.0)
    with pytest.raises(ValueError, match="slot_1"):
        op.trial(scene, "red_box", "nope", t0=0.0)
    with pytest.raises(ValueError, match="rate_hz"):
        SyntheticOperator(PARTICIPANTS["p1"], rate_hz=500.0)


# ----------------------------------------------------------------------------------- hand model


def test_hand_model_meets_the_requested_aperture_and_pose() -> None:
    rng = np.random.default_rng(0)
    n = 50
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    palm = rng.uniform(-0.5, 0.5, (n, 3))
    for scale in (0.9, 1.0, 1.1):
        lo, hi = hand_model.aperture_range(scale)
        aperture = rng.uniform(lo, hi, n)
        j = hand_model.hand_joints(palm, q, aperture, scale, rng.uniform(0, 1, n))
        assert j.shape == (n, 26, 3)
        assert np.allclose(np.linalg.norm(j[:, THUMB_TIP] - j[:, INDEX_TIP], axis=1), aperture, atol=5e-4)
        assert np.allclose(j[:, PALM], palm)
        # Fingers along the frame's +z, the palm on its -y side.
        knuckle = j[:, OPENXR_JOINTS.index("middle_proximal")] - j[:, PALM]
        assert np.all(np.einsum("ni,ni->n", knuckle, rotate(q, np.array([0.0, 0.0, 1.0]))) > 0.03 * scale)
        fist = hand_model.hand_joints(palm, q, lo, scale, 1.0)
        tip = fist[:, OPENXR_JOINTS.index("middle_tip")] - fist[:, PALM]
        assert np.all(np.einsum("ni,ni->n", tip, rotate(q, hand_model.PALM_NORMAL)) > 0.02)
    single = hand_model.hand_joints(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), 0.05)
    assert single.shape == (26, 3)
    # Identity rotation: a right hand palm down, fingers forward, thumb on the left (-x).
    assert single[THUMB_TIP, 0] < single[OPENXR_JOINTS.index("little_tip"), 0]
