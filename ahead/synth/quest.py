"""A simulated Quest: a synthetic operator that speaks the headset protocol over a real WebSocket.

With a server that cues trials (``ahead collect``, ``welcome.mode == "collect"``) it follows the cues:
start signal, the trial, then redo or advance, until the collection is done. With any other server it
performs ``trials`` trials of its own choosing, with rests in between, as one continuous stream.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel

from ahead.client import ClientError, HeadsetClient, Received
from ahead.protocol.convert import scene_from_msg
from ahead.protocol.messages import Event, Frame, SceneMsg
from ahead.synth.operator import Interface, SyntheticOperator, TrialMotion
from ahead.synth.participants import Participant
from ahead.synth.participants import participant as find_participant

log = logging.getLogger(__name__)

REST_S = 0.8  # idle before each trial: long enough for a full 0.5 s window before the start signal
CUE_TIMEOUT_S = 30.0


@dataclass
class QuestReport:
    mode: str
    trials: list[TrialMotion] = field(default_factory=list)
    redos: int = 0
    intents: int = 0
    errors: list[dict[str, Any]] = field(default_factory=list)


class SimulatedQuest:
    def __init__(
        self,
        url: str,
        person: Participant,
        *,
        interface: Interface = "natural",
        speed: float = 1.0,
        seed: int = 0,
        redo_rate: float = 0.0,
        targets: Literal["random", "paired"] = "random",
        auth_token: str | None = None,
        rate_hz: float = 60.0,
    ) -> None:
        self.url = url
        self.person = person
        self.interface: Interface = interface
        self.speed = speed
        self.redo_rate = redo_rate
        self.targets = targets
        self.rng = np.random.default_rng(seed)
        self.operator = SyntheticOperator(person, rate_hz=rate_hz, seed=seed)
        self.client = HeadsetClient(
            url, client=f"ahead simulated quest ({person.id})", tracking_hz=rate_hz, auth_token=auth_token
        )
        self.t = 1000.0  # the headset clock
        self.palm: np.ndarray | None = None  # where to rest next (None: a fresh rest pose each time)
        self.frames_sent = 0

    async def run(self, trials: int = 6) -> QuestReport:
        async with self.client as client:
            assert client.received.welcome is not None
            mode = client.received.welcome.get("mode", "serve")
            report = QuestReport(mode)
            if mode == "collect":
                await self._collect(report)
            else:
                await self._serve(report, trials)
            # Every frame is answered with an intent: wait for the last ones before hanging up.
            await client.wait_for_intents(self.frames_sent, timeout=10.0)
            report.intents = len(client.received.intents)
            report.errors = list(client.received.errors)
        return report

    # ------------------------------------------------------------------ modes

    async def _serve(self, report: QuestReport, trials: int) -> None:
        scene = self._scene()
        n_obj, n_slot = len(scene.objects), len(scene.slots)
        if not n_obj or not n_slot:
            raise ClientError("the server's scene has no objects or no slots to work with")
        objects = self.rng.permutation(n_obj)
        slots = self.rng.permutation(n_slot)
        for k in range(trials):
            if self.targets == "paired":
                obj, slot = scene.object_ids[k % n_obj], scene.slot_ids[k % min(n_obj, n_slot)]
            else:
                obj, slot = scene.object_ids[objects[k % n_obj]], scene.slot_ids[slots[k % n_slot]]
            report.trials.append(await self._perform(obj, slot, start_signal=False))
        await self._stream(self.operator.rest(self.t, REST_S).messages())

    async def _collect(self, report: QuestReport) -> None:
        client = self.client
        await client.wait_until(lambda r: bool(r.cues), CUE_TIMEOUT_S)
        while True:
            cue = client.received.cues[-1]
            if cue["state"] == "done":
                return
            if cue["state"] != "idle":
                raise ClientError(f"expected an idle cue before a trial, got {cue['state']!r}")
            motion = await self._perform(cue["object_id"], cue["slot_id"], start_signal=True)
            await client.wait_until(_latest_cue_is("confirm"), CUE_TIMEOUT_S)
            redo = bool(self.rng.random() < self.redo_rate)
            report.redos += redo
            if not redo:
                report.trials.append(motion)
            await self._control("trial_redo" if redo else "trial_advance")
            await client.wait_until(_more_cues_than(len(client.received.cues)), CUE_TIMEOUT_S)

    # ------------------------------------------------------------------ motion

    def _scene(self) -> Any:
        assert self.client.received.scene is not None
        return scene_from_msg(SceneMsg.model_validate(self.client.received.scene))

    async def _perform(self, object_id: str, slot_id: str, *, start_signal: bool) -> TrialMotion:
        idle = self.operator.rest(self.t, REST_S, palm=self.palm)
        t0 = float(idle.times[-1]) + 1.0 / 60.0
        motion = self.operator.trial(
            self._scene(), object_id, slot_id, t0=t0, start_palm=idle.end_palm, interface=self.interface
        )
        start: list[BaseModel] = [Event(t=t0, kind="trial_start")] if start_signal else []
        await self._stream([*idle.messages(), *start, *motion.messages()])
        log.info("trial %s -> %s done in %.2f s", object_id, slot_id, motion.t_release - motion.t_start)
        return motion

    async def _control(self, kind: Literal["trial_redo", "trial_advance"]) -> None:
        idle = self.operator.rest(self.t, 0.3, palm=self.palm)
        await self._stream([*idle.messages(), Event(t=float(idle.times[-1]), kind=kind)])

    async def _stream(self, messages: Sequence[BaseModel]) -> None:
        if not messages:
            return
        await self.client.stream(((float(m.t), m) for m in messages), self.speed)  # type: ignore[attr-defined]
        self.frames_sent += sum(isinstance(m, Frame) for m in messages)
        self.t = float(messages[-1].t) + 1.0 / 60.0  # type: ignore[attr-defined]


def _latest_cue_is(state: str) -> Callable[[Received], bool]:
    return lambda r: bool(r.cues) and r.cues[-1]["state"] == state


def _more_cues_than(n: int) -> Callable[[Received], bool]:
    return lambda r: len(r.cues) > n


async def run_operator(
    url: str,
    *,
    participant: str,
    trials: int,
    interface: Interface,
    speed: float,
    seed: int,
    redo_rate: float,
    auth_token: str | None,
) -> int:
    """`ahead operator`: run a simulated Quest against a server and print what happened."""
    quest = SimulatedQuest(
        url,
        find_participant(participant),
        interface=interface,
        speed=speed,
        seed=seed,
        redo_rate=redo_rate,
        auth_token=auth_token,
    )
    report = await quest.run(trials)
    durations = [m.t_release - m.t_start for m in report.trials]
    print(
        f"simulated quest ({quest.person.id}, {interface}) on a {report.mode} server: "
        f"{len(report.trials)} trials"
        + (f", {report.redos} redone" if report.redos else "")
        + (f", mean {np.mean(durations):.2f} s" if durations else "")
        + f"; {report.intents} intents and {len(report.errors)} errors received"
    )
    for e in report.errors[:5]:
        print(f"  error {e['code']} at {e['field']}: {e['message']}")
    return 1 if report.errors else 0
