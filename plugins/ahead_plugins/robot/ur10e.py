"""The ``ur10e`` robot: a real UR10e (or `ahead emulate ur10e`) over RTDE, with a Robotiq 2F-85.

Start-up refuses unless the arm is powered, RUNNING, in NORMAL safety and in remote control
(``ahead.ur.safety.preflight``). It then uploads the servo program (``ahead.ur.urscript``), which arms
the RTDE watchdog, and runs a control loop at ``control_hz``: the motion layer (the same Ruckig and
Pinocchio primitives as the simulator) turns goals into joint set-points, every set-point passes the
safety guard (joint limits and speeds, workspace, TCP speed and acceleration) and is written to the
input registers with the watchdog kick.

When things go wrong the arm holds and nothing resumes by itself:

* a protective stop (or any non-NORMAL safety mode, or the program stopping): the driver stops
  commanding, drops every goal and publishes the state; motion needs the stop cleared on the pendant,
  a reconnect and a fresh goal;
* a lost RTDE connection: the controller's watchdog stops the program within 1 / watchdog_hz; the
  driver reconnects with back-off, re-uploads the program and waits for a fresh goal;
* a set-point the guard refuses: nothing is sent, the driver holds and logs why.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import time
from collections import deque
from collections.abc import Sequence
from typing import TYPE_CHECKING, Literal

import numpy as np
from pydantic import Field

from ahead.control.robot_scene import RobotScene
from ahead.core.geometry import matrix_to_quat
from ahead.errors import RobotError
from ahead.motion import ur10e
from ahead.motion.executor import GripperState, MotionConfig, MotionExecutor
from ahead.motion.goals import HoldGoal
from ahead.motion.kinematics import UR10eKinematics
from ahead.pipeline.items import GoalOut, IntentOut, SessionEnded, SessionStarted
from ahead.plugins import PluginConfig, RobotPlugin
from ahead.protocol.messages import Gripper, Pose, RobotMsg
from ahead.ur.safety import SafetyLimits, SafetyMode, SetpointGuard, preflight

if TYPE_CHECKING:
    from ahead.ur.robotiq import RobotiqGripper
    from ahead.ur.rtde.client import RTDEClient
    from ahead.ur.rtde.codec import Recipe, Value

log = logging.getLogger(__name__)

OUTPUTS = ("actual_q", "actual_TCP_pose", "robot_mode", "safety_mode", "runtime_state")
PLAYING = 2


class UR10eConfig(PluginConfig):
    type: Literal["ur10e"] = "ur10e"
    host: str = Field(default="127.0.0.1", description="the controller's address")
    rtde_port: int = 30004
    secondary_port: int = 30002
    dashboard_port: int = 29999
    gripper_port: int = 63352
    motion: MotionConfig = Field(default_factory=lambda: MotionConfig(control_hz=500.0))
    safety: SafetyLimits = Field(default_factory=SafetyLimits)
    setpoint_register: int = Field(default=24, ge=24, le=42, description="six input double registers")
    command_register: int = Field(default=24, ge=24, le=47, description="int register: command + watchdog")
    watchdog_hz: float = Field(default=10.0, gt=0, description="the program stops if not kicked this often")
    gain: float = Field(default=300, ge=100, le=2000, description="servoj gain")
    lookahead: float = Field(default=0.1, ge=0.03, le=0.2, description="servoj lookahead time, s")
    gripper_force: int = Field(default=100, ge=0, le=255)
    gripper_speed: int = Field(default=200, ge=0, le=255)
    state_hz: float = Field(default=30.0, gt=0, le=500)
    reconnect_s: tuple[float, float] = Field(default=(0.5, 8.0), description="back-off: first and longest")


class UR10eRobot(RobotPlugin):
    name = "ur10e"
    Config = UR10eConfig

    def __init__(self, config: PluginConfig) -> None:
        super().__init__(config)
        assert isinstance(config, UR10eConfig)
        self.cfg = config
        self.kin = UR10eKinematics()
        self.state: dict[str, Value] = {}
        self.status = "disconnected"  # what the arm is doing, for the robot message
        self.log: list[tuple[float, str, str]] = []
        self._task: asyncio.Task[None] | None = None
        self._gripper_task: asyncio.Task[None] | None = None
        self._gripper_state = GripperState(ur10e.GRIPPER_STROKE_M, False, False)
        self._gripper_cmd: float | None = None
        self._executor: MotionExecutor | None = None
        self._last_frame: tuple[float, float] | None = None
        self._next_state = 0.0
        self._stopping = False
        self.periods_s: deque[float] = deque(maxlen=100_000)  # between set-points (bench/servo.py)

    # ------------------------------------------------------------------ lifecycle

    async def start(self, scene: RobotScene) -> None:
        from ahead.ur.dashboard import DashboardClient  # the hardware stack only when it is used
        from ahead.ur.robotiq import RobotiqGripper

        self.scene = scene
        cfg = self.cfg
        async with DashboardClient(cfg.host, cfg.dashboard_port) as dash:
            remote = await dash.is_in_remote_control()
        self.rtde: RTDEClient
        self.setpoints: Recipe
        self.rtde, self.setpoints = await self._connect_rtde()
        problems = preflight(self._mode("robot_mode"), self._mode("safety_mode"), remote)
        if problems:
            await self.rtde.close()
            raise RobotError("the UR10e is not ready: " + "; ".join(problems))
        self.gripper: RobotiqGripper = RobotiqGripper(cfg.host, cfg.gripper_port)
        await self.gripper.connect()
        await self.gripper.activate()
        await self._upload()
        self._task = asyncio.create_task(self._control(), name="ur10e-control")
        self._gripper_task = asyncio.create_task(self._gripper_loop(), name="ur10e-gripper")

    async def stop(self) -> None:
        self._stopping = True
        tasks = [t for t in (self._task, self._gripper_task) if t is not None]
        for task in tasks:
            task.cancel()
        if tasks:
            # Bounded: on Python 3.11 asyncio.wait_for (inside the gripper client) can swallow a
            # cancellation; the loops also end on their own once they see _stopping.
            await asyncio.wait(tasks, timeout=2.0)
        self._task = self._gripper_task = None
        with contextlib.suppress(Exception):
            await self.rtde.send(self.setpoints, self._registers(None, command=2))  # end the program
        with contextlib.suppress(Exception):
            await self.rtde.close()
        with contextlib.suppress(Exception):
            await self.gripper.close()

    # ------------------------------------------------------------------ connection

    async def _connect_rtde(self) -> tuple[RTDEClient, Recipe]:
        from ahead.ur.rtde.client import RTDEClient

        cfg = self.cfg
        rtde = RTDEClient(cfg.host, cfg.rtde_port)
        await rtde.connect()
        await rtde.setup_outputs(list(OUTPUTS), frequency=cfg.motion.control_hz)
        names = [f"input_double_register_{cfg.setpoint_register + k}" for k in range(6)]
        setpoints = await rtde.setup_inputs([*names, f"input_int_register_{cfg.command_register}"])
        await rtde.start()
        self.state = dict(await rtde.receive(timeout=2.0))
        return rtde, setpoints

    async def _upload(self) -> None:
        from ahead.ur.urscript import servo_program, upload_program

        cfg = self.cfg
        program = servo_program(
            setpoint_register=cfg.setpoint_register,
            watchdog_register=cfg.command_register,
            watchdog_hz=cfg.watchdog_hz,
            gain=cfg.gain,
            lookahead=cfg.lookahead,
            dt=1.0 / cfg.motion.control_hz,
        )
        q = np.array(self._measured())
        # Kick the watchdog with a hold (command 0, set-points = where the arm is) before it is armed.
        await self.rtde.send(self.setpoints, self._registers(q, command=0))
        await upload_program(program, host=cfg.host, port=cfg.secondary_port)
        deadline = time.monotonic() + 3.0
        while self.state.get("runtime_state") != PLAYING:
            if time.monotonic() > deadline:
                raise RobotError("the servo program did not start: check the pendant for an error popup")
            await self.rtde.send(self.setpoints, self._registers(q, command=0))
            self.state = dict(await self.rtde.receive(timeout=1.0))
        self._executor = MotionExecutor(self.cfg.motion, self.kin, q)
        self.guard = SetpointGuard(self.cfg.safety, self.cfg.motion.dt, self.kin)
        self.guard.reset(q)
        self.status = "idle"
        log.info("ur10e: servo program playing; control loop at %.0f Hz", self.cfg.motion.control_hz)

    def _registers(self, q: Sequence[float] | np.ndarray | None, *, command: int) -> dict[str, Value]:
        """The input package: six set-points (``None``: where the arm is) and the command/watchdog kick."""
        cfg = self.cfg
        if q is None:
            q = self._measured()
        values: dict[str, Value] = {f"input_int_register_{cfg.command_register}": command}
        values |= {f"input_double_register_{cfg.setpoint_register + k}": float(q[k]) for k in range(6)}
        return values

    def _mode(self, name: str) -> int:
        value = self.state.get(name)
        if not isinstance(value, int):
            raise RobotError(f"no {name} from the controller yet")
        return value

    def _measured(self) -> list[float]:
        q = self.state.get("actual_q")
        if not isinstance(q, tuple):
            raise RobotError("no joint state from the controller yet")
        return [float(v) for v in q]

    # ------------------------------------------------------------------ control

    async def _control(self) -> None:
        backoff = self.cfg.reconnect_s[0]
        while not self._stopping:
            try:
                await self._servo()
            except RobotError as exc:
                self._executor, self.status = None, "disconnected"
                log.error(
                    "ur10e: %s; reconnecting in %.1f s (motion resumes only on a fresh goal)", exc, backoff
                )
                with contextlib.suppress(Exception):
                    await self.rtde.close()
                await asyncio.sleep(backoff)
                backoff = min(2 * backoff, self.cfg.reconnect_s[1])
                try:
                    self.rtde, self.setpoints = await self._connect_rtde()
                    if self._mode("safety_mode") != SafetyMode.NORMAL:
                        raise RobotError(f"safety mode {self.state['safety_mode']}: clear it on the pendant")
                    await self._upload()
                    backoff = self.cfg.reconnect_s[0]
                except (RobotError, OSError) as again:
                    log.error("ur10e: reconnect failed: %s", again)

    async def _servo(self) -> None:
        """The loop: one RTDE output package in, one set-point out, until something goes wrong."""
        last = time.perf_counter()
        while True:
            self.state = dict(await self.rtde.receive(timeout=0.5))
            now = time.perf_counter()
            self.periods_s.append(now - last)
            last = now
            if self._mode("safety_mode") != SafetyMode.NORMAL:
                self.status = "protective_stop"
                raise RobotError(f"safety mode {self.state['safety_mode']} (protective stop?): holding")
            if self.state.get("runtime_state") != PLAYING:
                raise RobotError("the servo program stopped (watchdog or pendant)")
            ex = self._executor
            if ex is None:
                continue
            q = np.array(self._measured())
            sp = ex.tick(q, self._gripper_state)
            try:
                target = self.guard.check(sp.q)
            except RobotError as exc:
                # Nothing is sent; the motion layer restarts from where the arm is, with no goal.
                log.error("ur10e: set-point refused: %s; holding until a fresh goal", exc)
                self._executor = MotionExecutor(self.cfg.motion, self.kin, q)
                self.guard.reset(q)
                await self.rtde.send(self.setpoints, self._registers(q, command=0))
                continue
            await self.rtde.send(self.setpoints, self._registers(target, command=1))
            self.status = sp.phase
            self._gripper_cmd = sp.gripper_width_m
            for t, kind, ident in ex.events():
                self.log.append((t, kind, ident))

    async def _gripper_loop(self) -> None:
        sent: float | None = None
        while not self._stopping:
            with contextlib.suppress(RobotError):
                cmd = self._gripper_cmd
                if cmd is not None and cmd != sent:
                    await self.gripper.move(
                        width_m=min(max(cmd, 0.0), ur10e.GRIPPER_STROKE_M),
                        speed=self.cfg.gripper_speed,
                        force=self.cfg.gripper_force,
                    )
                    sent = cmd
                status = await self.gripper.status()
                self._gripper_state = GripperState(status.width_m, status.grasp_detected, status.moving)
            await asyncio.sleep(0.02)

    # ------------------------------------------------------------------ pipeline

    async def handle(self, item: object) -> Sequence[object]:
        if isinstance(item, GoalOut):
            if self._executor is None:
                log.warning("ur10e: goal ignored: the arm is not under control (%s)", self.status)
            else:
                self._executor.goal(item.goal)
            return ()
        if isinstance(item, IntentOut):
            self._last_frame = (item.message.t, time.perf_counter())
            if item.message.t >= self._next_state and self.state:
                self._next_state = item.message.t + 1.0 / self.cfg.state_hz
                return (self.state_message(),)
            return ()
        if isinstance(item, SessionStarted):
            self._next_state = 0.0
        elif isinstance(item, SessionEnded) and self._executor is not None:
            self._executor.goal(HoldGoal())  # the operator left: hold and drop what is queued
        return ()

    def state_message(self) -> RobotMsg:
        cal = self.scene.calibration
        q = self._measured()
        pos, rot = self.kin.fk(np.array(q))
        p = cal.point_to_headset(pos)
        quat = cal.rotation_to_headset(matrix_to_quat(rot))
        t = self._last_frame[0] + (time.perf_counter() - self._last_frame[1]) if self._last_frame else 0.0
        g = self._gripper_state
        return RobotMsg.model_construct(
            t=t,
            joints=(q[0], q[1], q[2], q[3], q[4], q[5]),
            tcp=Pose.model_construct(
                position=(float(p[0]), float(p[1]), float(p[2])),
                rotation=(float(quat[0]), float(quat[1]), float(quat[2]), float(quat[3])),
            ),
            gripper=Gripper.model_construct(width_m=g.width_m, holding=g.holding),
            state=self.status,
            holding_id=self._executor.holding_id if self._executor is not None else None,
        )
