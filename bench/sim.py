"""How much faster than real time the simulator runs unpaced: MuJoCo physics (UR10e, gripper, the six
study boxes) with the motion layer (Ruckig + Pinocchio IK at 125 Hz) doing pick-and-places.

Baseline in the same run: the physics alone (the same steps, no motion layer), so the ratio shows what
the control stack costs on top.

    python bench/sim.py [--cycles 3] [--out bench/results/sim.json]

Target (issue 5): at least 10x faster than real time unpaced.
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from ahead.config import load_config  # noqa: E402
from ahead.control.robot_scene import RobotScene  # noqa: E402
from ahead.motion import ur10e  # noqa: E402
from ahead.motion.executor import GripperState, MotionConfig, MotionExecutor  # noqa: E402
from ahead.motion.goals import GraspGoal, HoverGoal, PlaceGoal  # noqa: E402
from ahead.motion.kinematics import UR10eKinematics  # noqa: E402
from ahead.sim.model import SimObject, SimSlot  # noqa: E402
from ahead.sim.world import SimWorld  # noqa: E402
from ahead.synth.scenes import study_layout  # noqa: E402


def world_and_scene() -> tuple[SimWorld, RobotScene]:
    scene = RobotScene.build(study_layout(), load_config().calibration.build())
    objects = [SimObject(o.id, tuple(o.centre), tuple(o.size), o.yaw) for o in scene.objects]  # type: ignore[arg-type]
    slots = [SimSlot(s.id, tuple(s.centre), s.radius) for s in scene.slots]  # type: ignore[arg-type]
    return SimWorld(objects, slots, ur10e.HOME_Q), scene


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cycles", type=int, default=3, help="pick-and-places (objects i -> slots i)")
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "sim.json")
    args = ap.parse_args()

    world, scene = world_and_scene()
    config = MotionConfig()
    ex = MotionExecutor(config, UR10eKinematics(), ur10e.HOME_Q)
    dt = config.dt
    start = time.perf_counter()
    ticks, placed = 0, 0
    for k in range(args.cycles):
        obj, slot = scene.objects[k], scene.slots[k]
        ex.goal(HoverGoal(obj.centre))
        ex.goal(GraspGoal(obj.id, obj.centre, obj.size, obj.yaw))
        ex.goal(PlaceGoal(slot.id, slot.centre, slot.radius))
        while True:
            g = GripperState(world.gripper_width(), world.holding() is not None, world.gripper_moving())
            sp = ex.tick(world.q, g)
            world.set_joint_targets(sp.q, sp.qd)
            world.set_gripper(sp.gripper_width_m)
            world.advance(dt)
            ticks += 1
            events = ex.events()
            if any(kind == "placed" for _, kind, _ in events):
                placed += world.object_in_slot(obj.id, slot.id)
                break
            if world.time > 60.0 * (k + 1):
                break
    wall = time.perf_counter() - start
    sim_s = world.time

    physics, _ = world_and_scene()
    steps = round(sim_s / physics.timestep)
    t0 = time.perf_counter()
    physics.step(steps)
    physics_wall = time.perf_counter() - t0

    result = {
        "machine": f"{platform.machine()}, python {platform.python_version()}",
        "cycles": args.cycles,
        "objects_in_their_slots": placed,
        "simulated_s": round(sim_s, 2),
        "wall_s": round(wall, 3),
        "real_time_factor": round(sim_s / wall, 1),
        "control_ticks": ticks,
        "tick_us_mean": round(1e6 * wall / ticks, 1),
        "baseline_physics_only_real_time_factor": round(sim_s / physics_wall, 1),
        "ratio_full_over_physics_only": round(physics_wall / wall, 2),
        "target": "real_time_factor >= 10",
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=1))
    print(json.dumps(result, indent=1))
    if placed != args.cycles:
        raise SystemExit(f"only {placed} of {args.cycles} objects ended in their slots")


if __name__ == "__main__":
    main()
