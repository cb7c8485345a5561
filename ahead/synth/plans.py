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

from dataclasses import dataclass, field, replace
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
from ahead.synth._common import UP, X_AXIS, Z_AXIS, heading, lognormal, unit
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
from ahead.synth.submovements import Move, Step, homing, hover_moves, reach_moves, transport_moves

HESITATION_RADIUS_M: Final = 0.30  # distractors this close to the target can draw a hesitation
DROP_SETTLE: Final = 0.5  # a drop release settles this much of the usual time before letting go
MIND_SWITCH: Final = (0.3, 0.7)  # a change of mind redirects the movement at this fraction of it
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
    changed_mind_toward: str | None = None  # the object a change of mind first reached for
    hovered_toward: str | None = None  # the near object a reach hovered between the target and
    slot_changed_mind_toward: str | None = None  # the slot a change of mind first carried toward
    slot_hovered_toward: str | None = None  # the near slot a carry hovered between the target and
    object_rest: FloatArray | None = None  # a drop release: where the item settles, in the slot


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
    if p.hold_offset_m > 0:  # a controller's grip point: the palm stays back, the item ahead of it
        ahead_of_palm = rotate(grasp.rotation, Z_AXIS) * p.hold_offset_m * rng.uniform(0.85, 1.15)
        grasp = replace(grasp, palm=grasp.palm - ahead_of_palm)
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
    mind, near = _other_object(p, rng, scene, obj) if distractor is None else (None, None)
    # Aperture and finger curl (Jeannerod 1984): open with the reach, peak at 60-70%, close on it.
    shape = reach_grip(p, rng, grasp)
    hover, hover_rot = grasp.palm, grasp.rotation
    if dwell:
        hover, hover_rot = _dwell_hover(p, rng, obj, grasp, shape.max_aperture, shape.reach_curl)
    width = float(min(obj.size[0], obj.size[2]))
    first = distractor or mind
    detour = None if first is None else hover + (first.position - obj.position)
    if near is not None:
        between = hover + 0.5 * (near.position - obj.position) + UP * rng.uniform(0.03, 0.07)
        toward = unit(near.position - obj.position)
        moves, t_arrive, t_switch = hover_moves(p, rng, t_move, start, between, toward, hover, width, 0.0)
        corrections = 0
        if p.homing_m > 0:
            moves, t_arrive = homing(p, rng, moves, 0.0)
        gaze.append((t_head, 0.5 * (near.position + obj.position)))
        gaze.append((max(t_switch - rng.uniform(0.0, 0.1), t_head + 0.15), obj.position.copy()))
    else:
        switch = MIND_SWITCH if mind is not None else (0.32, 0.58)
        moves, t_arrive, t_switch, corrections = reach_moves(
            p, rng, t_move, start, hover, width, detour, switch
        )
        if first is not None:
            gaze.append((t_head, first.position.copy()))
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
    held = rotate(place_rot, offset_local)
    drop = p.release_height_m > 0 or p.release_beside_m > 0
    if drop:  # release above and beside the slot; the item drops and settles into it
        palm_goal, rest = _drop_goal(p, rng, slot, held, float(obj.size[1]), grasp.palm)
    else:
        palm_goal, rest = _slot_goal(rng, slot, held, float(obj.size[1])), None
    slot_mind, slot_near = _other_slot(p, rng, scene, slot)
    t_switch_slot = -1.0
    if slot_near is not None:
        between = palm_goal + 0.5 * (slot_near.centre - slot.centre)
        between[1] = max(between[1], palm_goal[1]) + rng.uniform(0.02, 0.06)  # above the cells
        toward = unit(slot_near.centre - slot.centre)
        height = p.lift_m * rng.uniform(0.6, 1.4)
        t_moves, t_arrive_slot, t_switch_slot = hover_moves(
            p, rng, t_lift, grasp.palm, between, toward, palm_goal, slot.radius, height
        )
        c2 = 0
        if p.homing_m > 0:
            t_moves, t_arrive_slot = homing(p, rng, t_moves, 0.25)
    else:
        slot_detour = None if slot_mind is None else palm_goal + (slot_mind.centre - slot.centre)
        t_moves, t_arrive_slot, c2 = transport_moves(
            p, rng, t_lift, grasp.palm, palm_goal, slot.radius, True, slot_detour
        )
        if slot_detour is not None:
            t_switch_slot = t_moves[1].t0  # the redirecting sub-movement
    moves += t_moves
    rot_steps.append((t_lift, t_arrive_slot - t_lift, place_rot))
    t_gaze_slot = max(t_grasp_c + p.gaze_to_slot_s + rng.normal(0.0, 0.1), gaze[-1][0] + 0.3)
    first_slot = slot_mind or slot_near
    if first_slot is None:
        gaze.append((t_gaze_slot, slot.centre + rng.normal(0.0, 0.3 * slot.radius, 3)))
    else:
        look = first_slot.centre if slot_mind is not None else 0.5 * (slot.centre + first_slot.centre)
        gaze.append((t_gaze_slot, look + rng.normal(0.0, 0.3 * slot.radius, 3)))
        t_back = max(t_switch_slot - rng.uniform(0.0, 0.15), t_gaze_slot + 0.15)
        gaze.append((t_back, slot.centre + rng.normal(0.0, 0.3 * slot.radius, 3)))
    settle = p.settle_s * lognormal(rng, 0.35)
    if drop:
        settle *= DROP_SETTLE  # letting go above the slot takes less care than setting down in it
    t_end = t_arrive_slot + max(0.08, settle)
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
        changed_mind_toward=None if mind is None else mind.id,
        hovered_toward=None if near is None else near.id,
        slot_changed_mind_toward=None if slot_mind is None else slot_mind.id,
        slot_hovered_toward=None if slot_near is None else slot_near.id,
        object_rest=rest,
    )


def _other_object(
    p: Participant, rng: np.random.Generator, scene: Scene, obj: Cuboid
) -> tuple[Cuboid | None, Cuboid | None]:
    """(an object a change of mind first reaches for, any other one; a near one a hesitating reach
    hovers between the target and), at most one of them; no draws for a person without either trait."""
    others = [o for o in scene.objects if o.id != obj.id]
    if p.mind_change_rate > 0 and others and rng.random() < p.mind_change_rate:
        return others[rng.integers(len(others))], None
    near = [o for o in others if np.linalg.norm((o.position - obj.position)[[0, 2]]) <= HESITATION_RADIUS_M]
    if p.hover_rate > 0 and near and rng.random() < p.hover_rate:
        return None, near[rng.integers(len(near))]
    return None, None


def _other_slot(
    p: Participant, rng: np.random.Generator, scene: Scene, slot: Sphere
) -> tuple[Sphere | None, Sphere | None]:
    """The same for a carry: (a slot a change of mind first heads for, a near slot to hover over)."""
    others = [s for s in scene.slots if s.id != slot.id]
    if p.mind_change_rate > 0 and others and rng.random() < p.mind_change_rate:
        return others[rng.integers(len(others))], None
    near = [s for s in others if np.linalg.norm(s.centre - slot.centre) <= HESITATION_RADIUS_M]
    if p.hover_rate > 0 and near and rng.random() < p.hover_rate:
        return None, near[rng.integers(len(near))]
    return None, None


def _drop_goal(
    p: Participant,
    rng: np.random.Generator,
    slot: Sphere,
    offset: FloatArray,
    obj_height: float,
    start: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """(palm goal, where the item settles) of a drop release: the item let go ``release_height_m``
    above the slot's centre and about ``release_beside_m`` beside it, mostly on the side the carry
    comes from (the hand stops short and lets it drop); it settles near the centre, inside the slot."""
    direction = heading(start - slot.centre) + rng.vonmises(0.0, 1.0)
    beside = p.release_beside_m * lognormal(rng, 0.5)
    height = p.release_height_m * rng.uniform(0.6, 1.4)
    item = slot.centre + beside * np.array([np.sin(direction), 0.0, np.cos(direction)]) + UP * height
    item[1] = max(item[1], 0.5 * obj_height + 0.02)  # not through the table
    settle_dir = rng.uniform(0.0, 2 * np.pi)
    rest = slot.centre + 0.3 * slot.radius * rng.uniform(0.0, 1.0) * np.array(
        [np.sin(settle_dir), 0.0, np.cos(settle_dir)]
    )
    rest[1] = float(
        np.clip(0.5 * obj_height, slot.centre[1] - 0.5 * slot.radius, slot.centre[1] + 0.5 * slot.radius)
    )
    palm: FloatArray = item - offset
    return palm, rest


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
