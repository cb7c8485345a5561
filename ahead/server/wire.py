"""Domain values -> protocol messages: the only place the pipeline's outputs become wire messages.

Built with ``model_construct`` from values the stages have already checked (finite probabilities,
ids from the scene, poses from the calibration): re-validating them would cost the hot path.
"""

from __future__ import annotations

from ahead.control.controller import Transition
from ahead.core.frames import Calibration
from ahead.core.geometry import matrix_to_quat
from ahead.core.intent import Prediction
from ahead.motion.arm import ArmState
from ahead.protocol.messages import ControllerMsg, Gripper, Intent, LoadMsg, Pose, RobotMsg
from ahead.server.load import LoadChange


def prediction_to_msg(p: Prediction) -> Intent:
    return Intent.model_construct(
        t=p.t,
        phase=p.phase.value,
        ready=p.ready,
        hold_reason=None if p.hold is None else p.hold.value,
        candidates=list(p.candidates),
        probs=[round(v, 6) for v in p.probs],
        top1=p.top1,
        selected=p.selected,
        plugin=p.model,
    )


def transition_to_msg(tr: Transition) -> ControllerMsg:
    target = None if tr.target is None else (float(tr.target[0]), float(tr.target[1]), float(tr.target[2]))
    return ControllerMsg.model_construct(
        t=tr.t,
        phase=tr.phase.value,
        state=tr.state,
        previous=tr.previous,
        target_id=tr.target_id,
        target=target,
        candidates=None if tr.candidates is None else list(tr.candidates),
        reason=tr.reason,
    )


def arm_to_msg(state: ArmState, t: float, calibration: Calibration) -> RobotMsg:
    """The arm's state in the headset frame, stamped ``t`` (headset time)."""
    p = calibration.point_to_headset(state.tcp_position)
    q = calibration.rotation_to_headset(matrix_to_quat(state.tcp_rotation))
    return RobotMsg.model_construct(
        t=t,
        joints=state.q,
        tcp=Pose.model_construct(
            position=(float(p[0]), float(p[1]), float(p[2])),
            rotation=(float(q[0]), float(q[1]), float(q[2]), float(q[3])),
        ),
        gripper=Gripper.model_construct(width_m=state.gripper_width_m, holding=state.gripper_holding),
        state=state.status,
        holding_id=state.holding_id,
    )


def load_to_msg(change: LoadChange) -> LoadMsg:
    return LoadMsg(
        t=change.t,
        overloaded=change.overloaded,
        frames=change.frames,
        shed=change.shed,
        late=change.late,
        age_s=round(change.age_s, 4),
        message=change.message,
    )
