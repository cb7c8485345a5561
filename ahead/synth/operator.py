"""Synthetic operators: human-like hand and head motion for the AHEAD pick-and-place trials.

A ``SyntheticOperator`` performs one trial at a time, from the start signal to the release, the span
the paper records (III-B.2), and returns it as arrays (``TrialMotion``) that can also be streamed as
protocol messages. The model follows the motor-control literature; ``docs/operator.md`` describes it
with references. In short:

* the palm moves by superimposed minimum-jerk sub-movements (Flash & Hogan 1985; Flash & Henis 1991)
  along bowed paths, with Fitts-like movement times, a slightly early speed peak, corrective
  sub-movements near the end (Meyer et al. 1988; Elliott et al. 2001/2010), and occasional
  hesitations that first head for a neighbouring object and are then redirected (``submovements``);
* the grip aperture opens to the grasped width plus a margin, peaking at 60-70% of the reach, and
  closes on the object (Jeannerod 1984; Marteniuk et al. 1990); the wrist turns toward the grasp
  orientation on the way, which depends on the arm's approach direction and, partly, the object's yaw
  (``grip``);
* the head turns toward each target before the hand moves, only partway (the eyes do the rest), and
  moves on to the slot around the grasp (Land & Hayhoe 2001; Pelz et al. 2001; Johansson et al. 2001;
  Freedman & Sparks 1997) (``gaze``);
* the transport lifts the object and is more variable than the reach (larger and less regular bows,
  overshoots and corrections near the slot), as the paper observes (IV-A, Discussion);
* the trunk leans toward far targets, the head sways, the hand trembles, and the headset adds joint
  noise, timestamp jitter, dropped and repeated frames and short tracking dropouts (``tracking``).

``plans`` turns a trial into such a continuous-time plan for each interface; this module draws the
body, renders the plan into frames and events, and carries the hand, wrist and gaze from one trial or
rest to the next.

Everything is drawn from one ``numpy.random.Generator``: a seed and the sequence of calls fix the
output. The heavy parts are vectorised over the frames of a trial.

Times are headset seconds; positions are in the Unity world frame (x right, y up, z forward, metres,
the table top at y = 0, the operator at the near edge facing +z).
"""

from __future__ import annotations

from typing import Final

import numpy as np

from ahead.core.geometry import FloatArray, quat_conjugate, rotate
from ahead.core.hand import PALM
from ahead.core.scene import Cuboid, Scene, Sphere
from ahead.protocol.messages import Event, Select
from ahead.synth._common import lognormal, sinusoids
from ahead.synth.gaze import body, head_motion, initial_gaze
from ahead.synth.grip import (
    INDEX_TIP,
    RIGID_APERTURE,
    RIGID_CURL,
    TABLE_CLEARANCE_M,
    THUMB_TIP,
    clear_table,
    rest_aperture,
    rest_curl,
    rest_pose,
)
from ahead.synth.motion import BoolArray, IdleMotion, Interface, TrialMotion
from ahead.synth.participants import Participant
from ahead.synth.plans import (
    CUE_HEIGHT_M,
    DWELL_RADIUS_M,
    DWELL_THRESHOLD_S,
    HESITATION_RADIUS_M,
    UI_DELAY_S,
    Plan,
    plan_grasp,
    plan_ui,
)
from ahead.synth.submovements import (
    REACH_A_S,
    REACH_B_S,
    TRANSPORT_A_S,
    TRANSPORT_B_S,
    Move,
    bow,
    eval_moves,
    eval_rotation,
    eval_steps,
)
from ahead.synth.tracking import (
    DROP_BURST_FRAMES,
    DROPOUT_S,
    DROPPED_FRAME_P,
    HEAD_NOISE_M,
    HEAD_NOISE_RAD,
    JITTER_SD_S,
    MIN_RATE_HZ,
    REPEATED_FRAME_P,
    frame_grid,
    hand_signals,
)

__all__ = [
    "CUE_HEIGHT_M",
    "DROPOUT_S",
    "DROPPED_FRAME_P",
    "DROP_BURST_FRAMES",
    "DWELL_RADIUS_M",
    "DWELL_THRESHOLD_S",
    "HEAD_NOISE_M",
    "HEAD_NOISE_RAD",
    "HESITATION_RADIUS_M",
    "INDEX_TIP",
    "JITTER_SD_S",
    "MIN_RATE_HZ",
    "ONSET_RADIUS_M",
    "REACH_A_S",
    "REACH_B_S",
    "REPEATED_FRAME_P",
    "RIGID_APERTURE",
    "RIGID_CURL",
    "TABLE_CLEARANCE_M",
    "THUMB_TIP",
    "TRANSPORT_A_S",
    "TRANSPORT_B_S",
    "UI_DELAY_S",
    "BoolArray",
    "IdleMotion",
    "Interface",
    "SyntheticOperator",
    "TrialMotion",
]

ONSET_RADIUS_M: Final = 0.10  # onset: the palm leaves this sphere around its start position (IV-B)


class SyntheticOperator:
    """A synthetic person performing pick-and-place trials in a scene (see the module docstring)."""

    def __init__(
        self,
        participant: Participant,
        *,
        rate_hz: float = 60.0,
        seed: int | None = None,
        rigid_hand: bool = False,
        drop_bursts_per_s: float = 0.0,
    ) -> None:
        """``rigid_hand``: the fingers keep one shape (a hand holding a controller streams a rigid hand);
        ``drop_bursts_per_s``: bursts of 2-8 consecutive frames that never arrive (Wi-Fi stalls)."""
        if not MIN_RATE_HZ <= rate_hz <= 120.0:
            raise ValueError(f"rate_hz must be within {MIN_RATE_HZ:g}-120 Hz, got {rate_hz}")
        if not drop_bursts_per_s >= 0.0:
            raise ValueError(f"drop_bursts_per_s must be >= 0, got {drop_bursts_per_s}")
        self.participant = participant
        self.rate_hz = float(rate_hz)
        self.rigid_hand = rigid_hand
        self.drop_bursts_per_s = float(drop_bursts_per_s)
        self.rng = np.random.default_rng(seed)
        self._last_palm: FloatArray | None = None
        self._last_rotation: FloatArray | None = None
        self._last_gaze: FloatArray | None = None

    # ----------------------------------------------------------------------------------- trial

    def trial(
        self,
        scene: Scene,
        object_id: str,
        slot_id: str,
        *,
        t0: float,
        start_palm: FloatArray | None = None,
        interface: Interface = "natural",
    ) -> TrialMotion:
        """Perform one trial: ``object_id`` into ``slot_id``, the start signal at headset time ``t0``.

        ``start_palm`` (3,): where the palm rests at the start (default: a fresh rest pose near the
        body). ``interface``: "natural" (grasp, carry, release), "dwell" (hover >= 1.1 s near the object
        before grasping) or "ui" (pinch at the cue sphere and the slot, select and execute in UI panels).
        """
        objects = {o.id: o for o in scene.objects}
        slots = {s.id: s for s in scene.slots}
        if object_id not in objects:
            raise ValueError(f"object {object_id!r} is not in the scene; objects: {', '.join(objects)}")
        if slot_id not in slots:
            raise ValueError(f"slot {slot_id!r} is not in the scene; slots: {', '.join(slots)}")
        if interface not in ("natural", "ui", "dwell"):
            raise ValueError(f"interface must be 'natural', 'ui' or 'dwell', got {interface!r}")
        if t0 < 0:
            raise ValueError(f"t0 must be a headset time >= 0, got {t0}")
        p, rng = self.participant, self.rng
        obj, slot = objects[object_id], slots[slot_id]
        eye, pivot, shoulder = body(p, rng)
        rest_palm, rest_rot = rest_pose(p, rng, eye)
        start = rest_palm if start_palm is None else np.asarray(start_palm, dtype=np.float64).reshape(3)
        if interface == "ui":
            plan = plan_ui(p, rng, obj, slot, start, shoulder)
        else:
            plan = plan_grasp(p, rng, scene, obj, slot, start, shoulder, interface)
        return self._render_trial(
            scene, obj, slot, plan, start, rest_rot, eye, pivot, shoulder, t0, interface
        )

    def _render_trial(
        self,
        scene: Scene,
        obj: Cuboid,
        slot: Sphere,
        plan: Plan,
        start: FloatArray,
        rest_rot: FloatArray,
        eye: FloatArray,
        pivot: FloatArray,
        shoulder: FloatArray,
        t0: float,
        interface: Interface,
    ) -> TrialMotion:
        """Frames of ``plan`` from the start signal at ``t0`` to the release (UI: the slot's execute)."""
        p, rng = self.participant, self.rng
        rel, repeated = frame_grid(rng, self.rate_hz, plan.t_end + 0.6, self.drop_bursts_per_s)
        rot = eval_rotation(rel, rest_rot, plan.rot_steps)
        ap = eval_steps(rel, np.array([plan.rest_aperture]), plan.aperture_steps)[:, 0]
        curl = eval_steps(rel, np.array([plan.rest_curl]), plan.curl_steps)[:, 0]
        palm = clear_table(eval_moves(rel, start, plan.moves), rot, ap, curl, p.hand_scale, self.rate_hz)
        obj_pos = np.broadcast_to(obj.position, palm.shape).copy()
        events: list[tuple[int, str]] = []
        selects: list[tuple[int, str, str, str]] = []
        i_entry: int | None = None
        if interface == "ui":
            selects = [(int(np.searchsorted(rel, t)), tgt, ident, act) for t, tgt, ident, act in plan.selects]
            i_grasp, i_end = selects[1][0], selects[3][0]
        else:
            i_grasp = int(np.searchsorted(rel, plan.t_contact))
            entered = _carry(obj, slot, rel, palm, rot, i_grasp, obj_pos)
            if plan.object_rest is None:
                i_entry = entered if entered is not None else int(np.searchsorted(rel, plan.t_arrive_slot))
                t_release = max(plan.t_end, float(rel[i_entry]) + 0.15)
                i_end = int(np.searchsorted(rel, t_release))
            else:  # a drop release: the item may enter the slot's sphere only as it falls, after the
                # release; slot_entry then names the slot it settles in, at the release at the latest
                i_end = min(int(np.searchsorted(rel, plan.t_end)), rel.shape[0] - 1)
                i_entry = entered if entered is not None and entered <= i_end else i_end
            events = [(i_grasp, "grasp"), (i_entry, "slot_entry"), (i_end, "release")]
        i_end = min(i_end, rel.shape[0] - 1)
        keep = slice(0, i_end + 1)
        rel, repeated, palm, rot, obj_pos = rel[keep], repeated[keep], palm[keep], rot[keep], obj_pos[keep]
        ap, curl = ap[keep], curl[keep]
        protect = [i for i, _ in events] + [i for i, *_ in selects]
        repeated[protect] = False
        joints, tracked = hand_signals(
            p, rng, self.rate_hz, rel, palm, rot, ap, curl, protect, repeated, rigid_hand=self.rigid_hand
        )
        gaze0 = initial_gaze(rng, scene, obj.position, eye, self._last_gaze)
        head_p, head_q = head_motion(p, rng, rel, gaze0, plan.gaze, eye, pivot, shoulder, palm)
        times = t0 + rel
        moved = np.linalg.norm(joints[:, PALM] - joints[0, PALM], axis=-1) > ONSET_RADIUS_M
        i_onset = int(np.argmax(moved)) if moved.any() else int(np.searchsorted(rel, plan.t_move))
        self._last_palm = palm[-1].copy()
        self._last_rotation = rot[-1].copy()
        self._last_gaze = plan.gaze[-1][1].copy()
        return TrialMotion(
            participant=p.id,
            object_id=obj.id,
            slot_id=slot.id,
            times=times,
            joints=joints,
            tracked=tracked,
            head_position=head_p,
            head_rotation=head_q,
            events=_events(times, events, obj, slot),
            selects=_selects(times, selects),
            t_start=float(times[0]),
            t_onset=float(times[i_onset]),
            t_grasp=float(times[i_grasp]),
            t_release=float(times[-1]),
            interface=interface,
            t_move=t0 + plan.t_move,
            t_head_turn=t0 + plan.t_head_turn,
            t_slot_entry=None if i_entry is None else float(times[i_entry]),
            hesitated_toward=plan.hesitated_toward,
            corrections=plan.corrections,
            grip_width=plan.grasp.width,
            object_position=obj_pos,
            changed_mind_toward=plan.changed_mind_toward,
            hovered_toward=plan.hovered_toward,
            slot_changed_mind_toward=plan.slot_changed_mind_toward,
            slot_hovered_toward=plan.slot_hovered_toward,
            object_rest=None if plan.object_rest is None else plan.object_rest.copy(),
        )

    # ----------------------------------------------------------------------------------- rest

    def rest(self, t0: float, duration: float, *, palm: FloatArray | None = None) -> IdleMotion:
        """Frames of waiting between trials, from headset time ``t0`` for ``duration`` seconds.

        After a trial the hand first returns from where it released to a rest pose near the body
        (``palm``, or a fresh one) at a natural pace, then idles there with drift and tremor; the head
        drifts back toward the middle of the workspace. A window shorter than the return ends with the
        hand still on its way, and the next call carries on from there. ``IdleMotion.end_palm`` is
        where the palm is at the last frame: pass it as the next trial's ``start_palm`` for a
        continuous stream.
        """
        if duration <= 0:
            raise ValueError(f"duration must be > 0, got {duration}")
        if t0 < 0:
            raise ValueError(f"t0 must be a headset time >= 0, got {t0}")
        p, rng = self.participant, self.rng
        eye, pivot, shoulder = body(p, rng)
        rest_palm, rest_rot = rest_pose(p, rng, eye)
        end = rest_palm if palm is None else np.asarray(palm, dtype=np.float64).reshape(3)
        start = end if self._last_palm is None else self._last_palm
        start_rot = rest_rot if self._last_rotation is None else self._last_rotation
        rel, repeated = frame_grid(rng, self.rate_hz, duration, self.drop_bursts_per_s)
        rel = rel[rel <= duration]
        repeated = repeated[: rel.shape[0]]
        dist = float(np.linalg.norm(end - start))
        t_back = rng.uniform(0.05, 0.25)
        dur = max(0.3, p.speed * (0.5 + 0.9 * dist) * lognormal(rng, 0.1))  # at a natural pace, even
        # when the window is shorter: then the hand is still on its way at the end (see end_palm)
        moves = (
            [Move(t_back, dur, end - start, bow(rng, end - start, 0.1 * dist, 1.0))] if dist > 1e-4 else []
        )
        palm_t = eval_moves(rel, start, moves) + sinusoids(rng, rel, 3, 0.004, 0.05, 0.3)
        rot = eval_rotation(rel, start_rot, [(t_back, dur, rest_rot)])
        ap0 = rest_aperture(rng, p.hand_scale)
        ap = np.full(rel.shape[0], ap0) + 0.002 * sinusoids(rng, rel, 1, 1.0, 0.1, 0.4)[:, 0]
        curl = np.full(rel.shape[0], rest_curl(rng))
        joints, tracked = hand_signals(
            p, rng, self.rate_hz, rel, palm_t, rot, ap, curl, [], repeated, rigid_hand=self.rigid_hand
        )
        gaze0 = self._last_gaze if self._last_gaze is not None else np.array([0.0, 0.0, 0.0])
        look = np.array([rng.normal(0.0, 0.2), 0.0, rng.normal(-0.02, 0.12)])
        gaze = [(rng.uniform(0.1, 0.6) * min(duration, 1.5), look)]
        head_p, head_q = head_motion(p, rng, rel, gaze0, gaze, eye, pivot, shoulder, palm_t)
        self._last_palm = palm_t[-1].copy()
        self._last_rotation = rot[-1].copy()
        self._last_gaze = look
        return IdleMotion(
            participant=p.id,
            times=t0 + rel,
            joints=joints,
            tracked=tracked,
            head_position=head_p,
            head_rotation=head_q,
            end_palm=palm_t[-1].copy(),
        )


def _carry(
    obj: Cuboid,
    slot: Sphere,
    rel: FloatArray,
    palm: FloatArray,
    rot: FloatArray,
    i_grasp: int,
    obj_pos: FloatArray,
) -> int | None:
    """Move the held object with the hand from frame ``i_grasp`` on (``obj_pos``, in place); return the
    frame its centre enters the slot's sphere, or None if it never does."""
    offset = rotate(quat_conjugate(rot[i_grasp]), obj.position - palm[i_grasp])
    obj_pos[i_grasp:] = palm[i_grasp:] + rotate(rot[i_grasp:], offset)
    inside = np.linalg.norm(obj_pos - slot.centre, axis=-1) <= slot.radius
    inside[: i_grasp + 1] = False
    after = np.flatnonzero(inside)
    return int(after[0]) if after.size else None


def _events(times: FloatArray, events: list[tuple[int, str]], obj: Cuboid, slot: Sphere) -> list[Event]:
    """Protocol events from (frame, kind): grasp and release name the object, slot_entry the slot."""
    return [
        Event(t=float(times[i]), kind="grasp", object_id=obj.id)
        if kind == "grasp"
        else Event(t=float(times[i]), kind="slot_entry", slot_id=slot.id)
        if kind == "slot_entry"
        else Event(t=float(times[i]), kind="release", object_id=obj.id)
        for i, kind in events
    ]


def _selects(times: FloatArray, selects: list[tuple[int, str, str, str]]) -> list[Select]:
    """Protocol selects from (frame, target, id, action)."""
    return [
        Select(t=float(times[i]), target="object" if target == "object" else "slot", id=ident, action=action)
        for i, target, ident, action in selects
        if action in ("select", "execute")
    ]
