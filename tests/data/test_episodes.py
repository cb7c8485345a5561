"""Episodes and windows: written like sessions, read back, labelled by phase."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ahead.client import HeadsetClient
from ahead.core.resampler import Resampler, Window
from ahead.core.transform import HeadCentric
from ahead.data.episode import TrialInfo, read_episodes, write_episode
from ahead.data.windows import WindowPhase, WindowSet, episode_windows, make_windows
from ahead.protocol.convert import frame_to_sample
from ahead.protocol.messages import Event, Frame
from ahead.synth.scripted import scripted_trials


def write_scripted(tmp_path: Path, scene: Any, obj: str = "red_box", slot: str = "slot_1") -> Path:
    messages = list(scripted_trials(scene, [(obj, slot)]))
    info = TrialInfo(
        participant="px",
        scene_index=2,
        trial_index=1,
        object_id=obj,
        slot_id=slot,
        t_start=messages[0].t,
        source="synthetic",
    )
    path = tmp_path / "ep.mcap"
    write_episode(path, info, scene, messages)
    return path


def test_episode_round_trip(tmp_path: Path, scene: Any) -> None:
    path = write_scripted(tmp_path, scene)
    (ep,) = read_episodes(path)
    messages = list(scripted_trials(scene, [("red_box", "slot_1")]))
    grasp = next(m for m in messages if isinstance(m, Event) and m.kind == "grasp")
    release = next(m for m in messages if isinstance(m, Event) and m.kind == "release")
    frames = [m for m in messages if isinstance(m, Frame) and m.t <= release.t]  # the episode ends there
    assert ep.participant == "px" and ep.info.scene_index == 2
    assert ep.object_index == 0 and ep.slot_index == 0
    assert ep.t_grasp == grasp.t
    assert len(ep.times) == len(frames)
    assert np.allclose(ep.joints[5], np.asarray(frames[5].joints))
    assert ep.scene.object_ids == scene.object_ids


def test_windows_match_the_service_pipeline(tmp_path: Path, scene: Any) -> None:
    """Training windows are exactly what the serving path computes for the same frames."""
    (ep,) = read_episodes(write_scripted(tmp_path, scene))
    ws = episode_windows(ep, stride=1)
    frames = [m for m in scripted_trials(scene, [("red_box", "slot_1")]) if isinstance(m, Frame)]
    frames = [f for f in frames if f.t <= ep.t_release]
    resampler, transform = Resampler(), HeadCentric()
    served = []
    for f in frames:
        w = resampler.push(frame_to_sample(f))
        if isinstance(w, Window):
            served.append(transform(w, scene))
    assert len(served) == len(ws)
    assert np.allclose(ws.hand[10], served[10].hand, atol=1e-6)
    assert np.allclose(ws.objects[-1], served[-1].objects, atol=1e-6)


def test_phase_labels_follow_the_grasp(tmp_path: Path, scene: Any) -> None:
    (ep,) = read_episodes(write_scripted(tmp_path, scene))
    ws = episode_windows(ep, stride=1)
    span = 29 / 60
    pre = ws.phase == WindowPhase.PRE_GRASP
    cross = ws.phase == WindowPhase.CROSS_OVER
    post = ws.phase == WindowPhase.POST_GRASP
    assert pre.any() and cross.any() and post.any()
    assert np.all(ws.t_end[pre] < ep.t_grasp)
    assert np.all(ws.t_end[post] - span > ep.t_grasp)
    assert np.all((ws.t_end[cross] >= ep.t_grasp) & (ws.t_end[cross] - span <= ep.t_grasp))
    # Phases come in order: pre, then cross-over, then post.
    assert np.all(np.diff(ws.phase) >= 0)
    assert np.all(ws.object_target == 0) and np.all(ws.slot_target == 0)
    assert ws.dist_object[pre][-1] < 0.1  # the palm is at the object just before the grasp


def test_stride_and_save_load(tmp_path: Path, scene: Any) -> None:
    (ep,) = read_episodes(write_scripted(tmp_path, scene))
    all_w = episode_windows(ep, stride=1)
    five = episode_windows(ep, stride=5)
    assert len(five) == (len(all_w) + 4) // 5
    assert np.allclose(five.t_end, all_w.t_end[::5])
    five.save(tmp_path / "w.npz")
    again = WindowSet.load(tmp_path / "w.npz")
    assert len(again) == len(five) and np.array_equal(again.participant, five.participant)
    both = WindowSet.concat([five, five])
    assert len(both) == 2 * len(five) and both.episode.max() == 1


@pytest.mark.asyncio
async def test_a_live_session_recording_splits_into_episodes(
    running_service: Any, scene: Any, tmp_path: Path
) -> None:
    trials = [("red_box", "slot_1"), ("blue_box", "slot_2")]
    messages = list(scripted_trials(scene, trials))
    async with running_service() as service, HeadsetClient(service.url) as client:
        await client.stream(((m.t, m) for m in messages), speed=0)
        await client.wait_for_intents(sum(isinstance(m, Frame) for m in messages))
    (recording,) = (tmp_path / "recordings").glob("*.mcap")
    episodes = read_episodes(recording)
    assert [(e.info.object_id, e.info.slot_id) for e in episodes] == trials
    assert all(e.info.source == "session" for e in episodes)
    assert episodes[1].times[0] > episodes[0].t_release
    assert len(make_windows(episodes)) > 50
