"""The simulated Quest over a real WebSocket: against `serve`, and driving a data-collection session."""

from __future__ import annotations

import asyncio
import json
from pathlib import Path
from typing import Any

import pytest

from ahead.collect.stage import run_collect
from ahead.data.dataset import MANIFEST, load_episodes
from ahead.data.windows import WindowPhase, make_windows
from ahead.synth.participants import participant
from ahead.synth.quest import SimulatedQuest

pytestmark = pytest.mark.asyncio


async def test_quest_against_serve(running_service: Any) -> None:
    async with running_service() as service:
        quest = SimulatedQuest(service.url, participant("p2"), speed=0, seed=4)
        report = await quest.run(trials=2)
        await service.pipeline.drain()
        frames = service.counters["frames"]
    assert report.mode == "serve" and len(report.trials) == 2
    assert report.errors == []
    assert report.intents == frames > 300


@pytest.mark.parametrize("interface", ["ui", "dwell"])
async def test_quest_interfaces_are_valid_protocol(running_service: Any, interface: str) -> None:
    async with running_service() as service:
        report = await SimulatedQuest(
            service.url,
            participant("p1"),
            interface=interface,  # type: ignore[arg-type]
            speed=0,
            seed=1,
        ).run(trials=1)
    assert report.errors == []
    if interface == "ui":
        assert [s.action for s in report.trials[0].selects] == ["select", "execute", "select", "execute"]


async def test_collect_session_driven_by_the_quest_gives_a_dataset(make_config: Any, tmp_path: Path) -> None:
    out = tmp_path / "collected"
    url: asyncio.Future[str] = asyncio.get_running_loop().create_future()
    collect = asyncio.create_task(
        run_collect(
            make_config(), participant="p9", scenes=2, trials=2, out=out, seed=5, on_ready=url.set_result
        )
    )
    quest = SimulatedQuest(await url, participant("p3"), speed=0, seed=11, redo_rate=0.4)
    report = await asyncio.wait_for(quest.run(), timeout=60)
    written = await asyncio.wait_for(collect, timeout=10)
    assert report.mode == "collect" and report.errors == []
    assert report.redos >= 1  # seed 11 redoes at least once: the redone take must not survive
    assert written == 4 == len(report.trials)
    manifest = json.loads((out / MANIFEST).read_text())
    assert manifest["source"] == "collect" and len(manifest["episodes"]) == 4
    files = sorted(p.relative_to(out) for p in out.rglob("*.mcap"))
    assert [Path(e["file"]) for e in manifest["episodes"]] == files
    episodes = load_episodes(out)
    assert len(episodes) == 4 and {e.participant for e in episodes} == {"p9"}
    for ep, motion in zip(
        sorted(episodes, key=lambda e: (e.info.scene_index, e.info.trial_index)), report.trials, strict=True
    ):
        assert (ep.info.object_id, ep.info.slot_id) == (motion.object_id, motion.slot_id)
        assert ep.t_grasp == pytest.approx(motion.t_grasp)
    windows = make_windows(episodes)
    assert {WindowPhase(p) for p in windows.phase} == set(WindowPhase)
