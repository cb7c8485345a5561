"""Trial plans: what the palm, fingers, wrist and head are to do in one trial, in continuous time.

A plan is a list of sub-movements, aperture, curl and wrist steps, fixations and the key times,
relative to the start signal; ``ahead.synth.operator`` renders it into frames. Natural and dwell trials
reach (after a reaction time, maybe after a glance at another object, maybe hesitating toward a
neighbour of the target), grasp, hold briefly, carry the object into the slot and settle; a dwell
trial first hovers with the hand open over the object past the dwell threshold. A UI trial pinches
at the object's cue sphere to open its menu, selects and executes on the menu's panel, and does the
same in the slot (IV-B: "triggered via UI panels").
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Final

import numpy as np

from ahead.core.geometry import (
    FloatArray,
    quat_conjugate,
    quat_from_axis_angle,
    quat_multiply,
    rotate,
)
from ahead.core.scene import Cuboid, Scene, Sphere
from ahead.synth._common import UP, X_AXIS, heading, lognormal, unit
from ahead.synth.gaze import Fixation, head_turn_time, scan
from ahead.synth.grip import (
    TABLE_CLEARANCE_M,
    Grasp,
    grasp_pose,
    grip_steps,
    hand_rotation,
    place_rotation,
    reach_grip,
    rest_aperture,
    rest_curl,
)
from ahead.synth.hand_model import aperture_range, hand_joints, pinch_point_local
from ahead.synth.motion import Interface
from ahead.synth.participants import Participant
from ahead.synth.submovements import Move, Step, reach_moves, transport_moves

HESITATION_RADIUS_M: Final = 0.30  # distractors this close to the target can draw a hesitation
CUE_HEIGHT_M: Final = 0.10  # the target cue sphere floats this far above the object's top (III-B.2)
DWELL_THRESHOLD_S: Final = 1.0  # the Dwell baseline selects after this long near an object (IV-B)
DWELL_RADIUS_M: Final = 0.10  # "near": palm to object centroid, what the dwell interface keeps to
UI_DELAY_S: Final = (0.5, 1.5)  # reading and operating a UI panel: menu -> select -> execute

PlannedSelect = tuple[float, str, str, str]  # (t, target, id, action)


@dataclass
class Plan:
    """The continuous-time plan of one trial (times relative to the start signal)."""

    moves: list[Move]
    rot_steps: list[Step]
    aperture_steps: list[Step]
    curl_steps: list[Step]
    gaze: list[Fixation]
    t_move: float
    t_head_turn: float
    t_contact: float  # natural/dwell: the hand closes on the object (UI: the object's execute)
    t_arrive_slot: float
    t_end: float  # earliest release
    hesitated_toward: str | None
    corrections: int
    grasp: Grasp
    rest_aperture: float
    rest_curl: float
    selects: list[PlannedSelect] = field(default_factory=list)


def reaction(p: Participant, rng: np.random.Generator) -> float:
    """When the hand starts after the start signal."""
    return max(0.2, p.reaction_s * lognormal(rng, 0.25))


def plan_grasp(
    p: Participant,
    rng: np.random.Generator,
    scene: Scene,
    obj: Cuboid,
    slot: Sphere,
    start: FloatArray,
    shoulder: FloatArray,
    interface: Interface,
) -> Plan:
    """Natural and dwell trials: reach (maybe hesitating), grasp, carry, settle."""
    dwell = interface == "dwell"
    grasp = grasp_pose(p, rng, obj, shoulder)
    t_move = reaction(p, rng)
    t_head = head_turn_time(p, rng, t_move)
    gaze: list[Fixation] = []
    if rng.random() < p.scan_rate:
        seen = scan(rng, scene, obj.id)
        if seen is not None:
            t_scan = min(rng.uniform(0.12, 0.25), max(t_head - 0.3, 0.1))
            gaze.append((t_scan, seen))
            t_head = max(t_head, t_scan + rng.uniform(0.25, 0.45))
    distractor = _distractor(p, rng, scene, obj)
    # Aperture and finger curl (Jeannerod 1984): open with the reach, peak at 60-70%, close on it.
    shape = reach_grip(p, rng, grasp)
    hover, hover_rot = grasp.palm, grasp.rotation
    if dwell:
        hover, hover_rot = _dwell_hover(p, rng, obj, grasp, shape.max_aperture, shape.reach_curl)
    detour = None if distractor is None else hover + (distractor.position - obj.position)
    moves, t_arrive, t_switch, corrections = reach_moves(
        p, rng, t_move, start, hover, float(min(obj.size[0], obj.size[2])), detour
    )
    if distractor is not None:
        gaze.append((t_head, distractor.position.copy()))
        gaze.append((max(t_switch - rng.uniform(0.0, 0.15), t_head + 0.15), obj.position.copy()))
    else:
        gaze.append((t_head, obj.position.copy()))
    t_contact = t_arrive + rng.uniform(0.0, 0.06)
    t_final, dur_final = t_contact, 0.0
    if dwell:
        t_final = t_arrive + rng.uniform(1.1, 1.4)  # hover past the 1 s dwell threshold
        dur_final = rng.uniform(0.22, 0.35)
        moves.append(Move(t_final, dur_final, grasp.palm - hover))
        t_contact = t_final + dur_final + rng.uniform(0.0, 0.05)
        reach_span = t_arrive - t_move
    else:
        reach_span = t_contact - t_move
    ap_steps, curl_steps = grip_steps(p, rng, grasp, shape, t_move, reach_span, t_contact, dwell)
    # The wrist turns toward the grasp orientation during the reach, done by ~80% of it.
    rot_steps = [(t_move + 0.05 * reach_span, 0.8 * reach_span, hover_rot)]
    if dwell:
        rot_steps.append((t_final, dur_final, grasp.rotation))
    # Transport: the object goes into the slot, the palm with it; both end inside the sphere.
    t_grasp_c = t_contact + rng.uniform(0.0, 0.04)
    t_lift = t_grasp_c + p.grasp_dwell_s * lognormal(rng, 0.3)
    place_rot = place_rotation(rng, grasp, slot, shoulder)
    offset = obj.position - grasp.palm  # held object relative to the palm, world, at the grasp
    offset_local = rotate(quat_conjugate(grasp.rotation), offset)
    palm_goal = _slot_goal(rng, slot, rotate(place_rot, offset_local), float(obj.size[1]))
    t_moves, t_arrive_slot, c2 = transport_moves(p, rng, t_lift, grasp.palm, palm_goal, slot.radius, True)
    moves += t_moves
    rot_steps.append((t_lift, t_arrive_slot - t_lift, place_rot))
    t_gaze_slot = max(t_grasp_c + p.gaze_to_slot_s + rng.normal(0.0, 0.1), gaze[-1][0] + 0.3)
    gaze.append((t_gaze_slot, slot.centre + rng.normal(0.0, 0.3 * slot.radius, 3)))
    t_end = t_arrive_slot + max(0.08, p.settle_s * lognormal(rng, 0.35))
    return Plan(
        moves=moves,
        rot_steps=rot_steps,
        aperture_steps=ap_steps,
        curl_steps=curl_steps,
        gaze=gaze,
        t_move=t_move,
        t_head_turn=t_head,
        t_contact=t_grasp_c,
        t_arrive_slot=t_arrive_slot,
        t_end=t_end,
        hesitated_toward=None if distractor is None else distractor.id,
        corrections=corrections + c2,
        grasp=grasp,
        rest_aperture=shape.rest_aperture,
        rest_curl=shape.rest_curl,
    )


def _distractor(p: Participant, rng: np.random.Generator, scene: Scene, obj: Cuboid) -> Cuboid | None:
    """The neighbour of the target a hesitating reach first heads for, or None (no hesitation)."""
    neighbours = [
        o
        for o in scene.objects
        if o.id != obj.id and np.linalg.norm((o.position - obj.position)[[0, 2]]) <= HESITATION_RADIUS_M
    ]
    hesitate = bool(neighbours) and rng.random() < p.hesitation_rate
    return neighbours[rng.integers(len(neighbours))] if hesitate else None


def _dwell_hover(
    p: Participant, rng: np.random.Generator, obj: Cuboid, grasp: Grasp, aperture: float, curl: float
) -> tuple[FloatArray, FloatArray]:
    """Palm and hand orientation of a dwell hover: the hand open and a little flatter over the object,
    the palm within the dwell radius of its centre and the fingers clear of the table."""
    lateral = rotate(grasp.rotation, X_AXIS)
    away = grasp.palm - obj.position
    distance = min(float(np.linalg.norm(away)), rng.uniform(0.05, 0.07))
    flatten = rng.uniform(15.0, 25.0)
    hover, hover_rot = grasp.palm, grasp.rotation
    for extra in (0.0, 10.0, 20.0, 30.0, 40.0):  # flatter still for low objects and big hands
        tilt = quat_from_axis_angle(lateral, -np.radians(flatten + extra), normalize=False)
        hover_rot = quat_multiply(tilt, grasp.rotation)
        hover = obj.position + unit(away) * distance
        lowest = float(np.min(hand_joints(hover, hover_rot, aperture, p.hand_scale, curl)[:, 1]))
        hover = hover + UP * max(0.0, TABLE_CLEARANCE_M + 0.004 - lowest)
        if np.linalg.norm(hover - obj.position) <= 0.08:
            break
    return hover, hover_rot


def _slot_goal(rng: np.random.Generator, slot: Sphere, offset: FloatArray, obj_height: float) -> FloatArray:
    """Palm goal such that palm and held object (palm + ``offset``) both end inside the slot."""
    room = max(0.0, slot.radius - 0.5 * float(np.linalg.norm(offset)) - 0.01)
    direction = unit(rng.normal(0.0, 1.0, 3))
    mid = slot.centre + direction * room * rng.uniform(0.2, 0.8)
    obj = mid + 0.5 * offset
    lift = max(0.0, 0.5 * obj_height + 0.02 - obj[1])  # not through the table
    out: FloatArray = mid - 0.5 * offset + UP * lift
    return out


def plan_ui(
    p: Participant,
    rng: np.random.Generator,
    obj: Cuboid,
    slot: Sphere,
    start: FloatArray,
    shoulder: FloatArray,
) -> Plan:
    """UI trials: pinch at the cue sphere to open its menu, select then execute on the menu's panel;
    then the same in the slot."""
    scale = p.hand_scale
    lo, hi = aperture_range(scale)
    rest_ap = rest_aperture(rng, scale)
    curl0 = rest_curl(rng)
    cue = obj.position + UP * (0.5 * obj.size[1] + CUE_HEIGHT_M)
    t_move = reaction(p, rng)
    t_head = head_turn_time(p, rng, t_move)
    gaze: list[Fixation] = [(t_head, cue.copy())]
    pinch_rot = hand_rotation(
        heading(cue - shoulder) + np.radians(rng.normal(-10.0, 8.0)),
        np.radians(rng.normal(25.0, 6.0)),
        np.radians(rng.normal(15.0, 8.0)),
    )
    pinch_ap = lo * rng.uniform(1.0, 1.3)
    curl = float(np.clip(p.grip_curl + 0.2 + rng.normal(0.0, 0.08), 0.0, 0.9))
    at_cue = cue + rng.normal(0.0, 0.01, 3) - rotate(pinch_rot, pinch_point_local(pinch_ap, scale, curl))
    moves, t_arrive, _, corrections = reach_moves(p, rng, t_move, start, at_cue, 0.04, None)
    pre = float(np.clip(rng.uniform(0.05, 0.07) * scale, lo, hi))
    selects: list[PlannedSelect] = []
    ap_steps: list[Step] = [(t_move, 0.6 * (t_arrive - t_move), np.array([pre - rest_ap]))]

    def pinch(t: float) -> float:
        """A brief pinch from the pre-shaped hand starting at ``t``; returns the time the fingers meet."""
        close = rng.uniform(0.12, 0.2)
        ap_steps.append((t, close, np.array([pinch_ap - pre])))
        ap_steps.append((t + close + rng.uniform(0.06, 0.12), 0.2, np.array([pre - pinch_ap])))
        return t + close

    def select_and_execute(t_sel: float, target: str, ident: str) -> float:
        """Pinch the panel at ``t_sel`` to select, then again after a UI delay to execute; returns the
        execute time."""
        pinch(t_sel - 0.17)
        selects.append((t_sel, target, ident, "select"))
        t_exec = t_sel + rng.uniform(*UI_DELAY_S)
        pinch(t_exec - 0.17)
        selects.append((t_exec, target, ident, "execute"))
        return t_exec

    # The pinch at the cue sphere opens the object's menu (in the headset, no message); the
    # selection and then the grasp are pinches on the menu's panel (IV-B: "triggered via UI panels").
    t_open = pinch(t_arrive - rng.uniform(0.0, 0.05))
    panel = cue + np.array([0.0, 0.04, -0.08]) + rng.normal(0.0, 0.01, 3)
    gaze.append((t_open + rng.uniform(0.05, 0.2), panel))
    t_sel = t_open + rng.uniform(*UI_DELAY_S)
    poke = rng.uniform(0.25, 0.35)
    moves.append(Move(t_sel - poke - 0.15, poke, panel - cue + rng.normal(0.0, 0.01, 3)))
    t_exec = select_and_execute(t_sel, "object", obj.id)
    here = start + sum((m.delta for m in moves), np.zeros(3))
    place_rot = place_rotation(rng, Grasp(here, pinch_rot, pre, 0.0, curl), slot, shoulder)
    goal = slot.centre + unit(rng.normal(0.0, 1.0, 3)) * slot.radius * rng.uniform(0.1, 0.6)
    goal[1] = max(goal[1], 0.08)
    t_go = t_exec + rng.uniform(0.1, 0.3)
    t_moves, t_arrive_slot, c2 = transport_moves(p, rng, t_go, here, goal, slot.radius, False)
    moves += t_moves
    t_gaze_slot = max(t_exec + rng.normal(0.0, 0.12), gaze[-1][0] + 0.3)
    gaze.append((t_gaze_slot, slot.centre + rng.normal(0.0, 0.3 * slot.radius, 3)))
    t_open2 = pinch(t_arrive_slot + rng.uniform(0.0, 0.15))  # opens the slot's menu
    slot_panel = goal + np.array([0.0, 0.04, -0.08])
    gaze.append((t_open2 + rng.uniform(0.05, 0.2), slot_panel))
    t_sel2 = t_open2 + rng.uniform(*UI_DELAY_S)
    moves.append(Move(t_sel2 - poke - 0.15, poke, slot_panel - goal + rng.normal(0.0, 0.01, 3)))
    t_exec2 = select_and_execute(t_sel2, "slot", slot.id)
    reach_span = t_arrive - t_move
    rot_steps = [
        (t_move + 0.05 * reach_span, 0.8 * reach_span, pinch_rot),
        (t_go, t_arrive_slot - t_go, place_rot),
    ]
    curl_steps = [(t_move, reach_span, np.array([curl - curl0]))]
    return Plan(
        moves=moves,
        rot_steps=rot_steps,
        aperture_steps=ap_steps,
        curl_steps=curl_steps,
        gaze=gaze,
        t_move=t_move,
        t_head_turn=t_head,
        t_contact=t_exec,
        t_arrive_slot=t_arrive_slot,
        t_end=t_exec2,
        hesitated_toward=None,
        corrections=corrections + c2,
        grasp=Grasp(at_cue, pinch_rot, pinch_ap, 0.0, curl),
        rest_aperture=rest_ap,
        rest_curl=curl0,
        selects=selects,
    )
