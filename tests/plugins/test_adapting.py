"""The ``ahead`` plugin's adapter: each finished trial refits the operator's gate in a worker process,
the operator's log outlives the session, and a new operator starts from the global gate."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from ahead_plugins.intent.adapting import Adapter

from ahead.client import HeadsetClient
from ahead.core.adapt import AdaptConfig, OperatorLog
from ahead.core.fusion import FusionModel, FusionParams
from ahead.core.intent import Phase
from ahead.protocol.messages import Frame
from ahead.synth.scripted import scripted_trials
from tests.polling import until

CANDS = 6


def frame_inputs(rng: np.random.Generator, target: int, near: bool) -> tuple[Any, ...]:
    """One frame's model probabilities and geometry: the model points at the target's neighbour while
    the palm (joint 0 of the newest hand frame) is right at the target."""
    probs = np.full(CANDS, 0.02)
    probs[(target + 1) % CANDS] = 1.0
    probs /= probs.sum()
    centres = rng.uniform(-0.4, 0.4, size=(CANDS, 3)).astype(np.float32)
    hand = np.zeros((30, 21, 3), np.float32)
    hand[:, 0] = centres[target] + (0.01 if near else 0.3)
    head = np.zeros((30, 6), np.float32)
    head[:, 5] = -1.0
    return probs, hand, head, centres


def play_trials(adapter: Adapter, rng: np.random.Generator, count: int) -> None:
    for _ in range(count):
        target = int(rng.integers(0, CANDS))
        for k in range(12):
            adapter.scores(Phase.OBJECT, *frame_inputs(rng, target, near=k >= 4))
        adapter.outcome(Phase.OBJECT, target, CANDS)


@pytest.fixture
def adapter(tmp_path: Path) -> Any:
    a = Adapter(FusionModel(), adapt=True, directory=tmp_path / "operators", config=AdaptConfig(min_trials=3))
    yield a
    a.close()


def test_finished_trials_adapt_the_gate_and_persist_per_operator(adapter: Adapter, tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    adapter.set_operator("alice")
    play_trials(adapter, rng, 5)
    adapter.wait(timeout=120.0)  # the worker runs at nice 19: slow on a busy machine
    decision = adapter.decisions["object"]
    assert decision is not None and decision.trials == 5 and decision.applied, decision
    assert adapter.serving["object"] != FusionParams.identity()
    assert adapter.serving["slot"] == FusionParams.identity()  # no slot phase finished
    saved = OperatorLog.load(tmp_path / "operators" / "alice.npz")
    assert len(saved.trials["object"]) == 5 and saved.name == "alice"
    # the served scores now follow the palm where the model is wrong
    target = 2
    z = adapter.scores(Phase.OBJECT, *frame_inputs(rng, target, near=True))
    assert int(np.argmax(z)) == target

    # a new operator starts from the global gate; alice again starts adapted from her log
    adapter.set_operator("bob")
    assert adapter.serving["object"] == FusionParams.identity() and not adapter.log.trials["object"]
    adapter.set_operator("alice")
    assert len(adapter.log.trials["object"]) == 5
    adapter.wait(timeout=120.0)  # the worker runs at nice 19: slow on a busy machine
    assert adapter.decisions["object"] is not None and adapter.decisions["object"].applied


def test_without_a_name_it_adapts_within_the_session_only(adapter: Adapter, tmp_path: Path) -> None:
    adapter.set_operator(None)
    play_trials(adapter, np.random.default_rng(1), 4)
    adapter.wait(timeout=120.0)  # the worker runs at nice 19: slow on a busy machine
    assert adapter.decisions["object"] is not None and adapter.decisions["object"].trials == 4
    assert not (tmp_path / "operators").exists()
    adapter.set_operator(None)  # the next unnamed session starts afresh
    assert not adapter.log.trials["object"] and adapter.serving["object"] == FusionParams.identity()


def test_an_abandoned_phase_and_another_scenes_windows_are_not_learned(adapter: Adapter) -> None:
    rng = np.random.default_rng(2)
    adapter.set_operator(None)
    for k in range(5):
        adapter.scores(Phase.OBJECT, *frame_inputs(rng, 1, near=k > 2))
    adapter.outcome(Phase.OBJECT, None, CANDS)  # abandoned
    for k in range(5):
        adapter.scores(Phase.OBJECT, *frame_inputs(rng, 1, near=k > 2))
    adapter.outcome(Phase.OBJECT, 1, CANDS + 2)  # the scene changed under the windows
    assert not adapter.log.trials["object"]


def test_adapt_off_serves_the_global_gate_and_keeps_nothing(tmp_path: Path) -> None:
    gate = FusionModel(object=FusionParams.from_matrix(FusionParams.identity().matrix * 2))
    a = Adapter(gate, adapt=False, directory=tmp_path / "operators")
    a.set_operator("alice")
    play_trials(a, np.random.default_rng(3), 4)
    assert a._pool is None and not a.log.trials["object"] and a.serving["object"] == gate.object
    assert not (tmp_path / "operators").exists()


def test_an_unreadable_log_is_moved_aside_and_the_operator_starts_afresh(
    adapter: Adapter, tmp_path: Path
) -> None:
    folder = tmp_path / "operators"
    folder.mkdir()
    (folder / "carol.npz").write_bytes(b"garbage")
    adapter.set_operator("carol")
    assert (folder / "carol.npz.unreadable").read_bytes() == b"garbage"
    assert not (folder / "carol.npz").exists() and not adapter.log.trials["object"]


# ------------------------------------------------------------------------- through the service


def trials(scene: Any, count: int, start: float) -> list[Any]:
    pairs = [(scene.object_ids[k % 3], scene.slot_ids[(k + 1) % 4]) for k in range(count)]
    return list(scripted_trials(scene, pairs, t0=start))


def kept(path: Path) -> list[int]:
    if not path.exists():
        return [0, 0]
    log = OperatorLog.load(path)
    return [len(log.trials["object"]), len(log.trials["slot"])]


async def test_a_named_operators_trials_reach_their_next_session(
    running_service: Any, scene: Any, tmp_path: Path
) -> None:
    path = tmp_path / "operators" / "dana.npz"
    async with running_service(intent__adapt_dir=str(path.parent)) as service:
        assert service.intent.name == "ahead"  # the shipped model, its fusion gate, adaptation on
        for count, start, total in ((2, 10.0, [2, 2]), (1, 100.0, [3, 3])):
            async with HeadsetClient(service.url, operator="dana") as client:
                messages = trials(scene, count, start)
                await client.send_all(messages)
                await client.wait_for_intents(sum(isinstance(m, Frame) for m in messages))
                assert client.received.errors == []
            # the second session started from the first one's log: its trial is added to those
            await until(lambda total=total: kept(path) == total, f"dana's log to hold {total} trials", 120.0)
        async with HeadsetClient(service.url) as client:  # unnamed: nothing kept
            messages = trials(scene, 1, 200.0)
            await client.send_all(messages)
            await client.wait_for_intents(sum(isinstance(m, Frame) for m in messages))
    assert sorted(p.name for p in path.parent.iterdir()) == ["dana.npz"]
    assert kept(path) == [3, 3]


def test_a_killed_worker_is_replaced_and_gets_the_whole_log_again(adapter: Adapter, tmp_path: Path) -> None:
    import os
    import signal
    from concurrent.futures.process import BrokenProcessPool

    rng = np.random.default_rng(5)
    adapter.set_operator("erin")
    play_trials(adapter, rng, 3)
    adapter.wait(timeout=120.0)  # the worker runs at nice 19: slow on a busy machine
    assert adapter._pool is not None
    pids = [p.pid for p in adapter._pool._processes.values()]  # the one worker
    os.kill(pids[0], signal.SIGKILL)
    # the next trial's refit finds the pool broken; a fresh worker gets the whole log, the trial included
    for _ in range(10):
        try:
            play_trials(adapter, rng, 1)
            adapter.wait(timeout=120.0)  # a fresh interpreter on a busy machine
        except BrokenProcessPool:  # the refit that was in flight when the worker died
            continue
        if adapter.decisions["object"] is not None and adapter.decisions["object"].trials >= 4:
            break
    saved = OperatorLog.load(tmp_path / "operators" / "erin.npz").trials["object"]
    kept = adapter.log.trials["object"]
    assert [t.target for t in saved] == [t.target for t in kept] and len(kept) >= 4
    assert all(np.array_equal(a.x, b.x) for a, b in zip(saved, kept, strict=True))
