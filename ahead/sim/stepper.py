"""The simulator on the wall clock: real-time pacing (``WallClock``, I/O-free) and the thread that steps
the physics off the event loop (``PhysicsThread``), publishing what readers see as one ``Snapshot``.

Why a thread, and not the event loop or a process (2-core VM shared with other work; bench/physics.py
-> bench/results/physics.json, bench/pipeline.py's ``robot`` section -> bench/results/pipeline.json):

* The mujoco bindings release the GIL in ``mj_step``, ``mj_forward`` and every ``mj_*``/``mjr_*``
  function bound with ``Def`` (pybind11 ``call_guard<gil_scoped_release>``, python/mujoco/functions.h;
  ``mj_step`` has its own guard in functions.cc; ``mjr_render`` through ``Def`` and ``mjr_readPixels``
  around the call, render.cc). Measured: one ``mj_step(nstep=30000)`` (1.1 s) in a thread stalled the
  main thread's pure-Python loop for 4 ms at most, eight 1280x720 renders (0.9 s) for 0.3 ms; a C
  call that keeps the GIL (``re``) stalled it for the whole 2 s. Making a ``Renderer`` does hold it
  (``mjr_makeContext`` in a constructor without a release: 0.2 s of a 0.45 s make), so the thread
  makes its renderer before the service serves.
* What the thread still holds the GIL for is the Python of a control period: the motion layer (Ruckig,
  IK), the world's queries and the snapshot, 0.39 ms of each 8 ms period (0.23 ms more is MuJoCo,
  GIL free). A frame waits at most for one stretch of it between two MuJoCo calls, never for a
  catch-up or a video frame.
* Frame path at 90 Hz with the learned model (bench/physics.py, p99 of 3 x 10 s, quiet / two CPU hogs):
  no robot 5.2 / 8.7 ms, physics on the loop 5.9 / 10.7 ms, thread 6.1 / 9.1 ms, process 4.3 / 8.3 ms.
  The process frees the GIL but its pipe is on the frame path's loop: a goal's send 0.14-0.2 ms
  (p50), each snapshot's drain 0.22-0.25 ms (125 a second); in the whole service under load (load 4-6)
  those reached 16 ms and 27 ms (p99) and its round trips were worse than the thread's. It also costs
  a second interpreter, pickled goals and states, and the live ``SimWorld`` for tests and tools. The
  loop fell behind in the service: 1-2.7 s of simulated time slipped per 15 s run quiet, up to 20 s
  beside the hogs, where the thread kept 125 Hz; filming, the loop's round trip p99 was 0.65 s, the
  thread's 8.6 ms.

* The frame comes first: a period waits while a frame is on its way through the pipeline
  (``PhysicsThread.frame_path``, at most ``MAX_YIELD_S``). Without it a period's Python took the GIL
  whenever the frame path let go of it (ONNX Runtime, socket sends) and the frame then waited for the
  period. bench/pipeline.py ``robot``, quiet (a run before, a run after; each the mean of two 20 s
  sessions): thread p50 2.86 -> 2.42 ms, p99 4.38 -> 3.50 ms, round trip p99 5.23 -> 4.61 ms; in the
  same runs the loop's p99 was 3.53 / 3.50 ms and without a robot 3.24 / 3.40 ms.

* What is left: a frame that arrives while a period's Python runs (0.9 ms of each 8 ms period with the
  GIL held: the motion layer's tick 0.4 ms, the snapshot 0.2 ms) waits for it. Quiet, the thread's
  frame path p99 was 0.6-0.9 ms above the same session without a robot in three alternated runs
  (p50 equal), and level with it in five later ones (2.92-3.09 ms against 2.97-3.40 ms), when the VM
  ran faster. Tried and not kept, each alternated with the code before it in the same runs: letting
  a period under way wait for the frame between its parts, a 0.5 ms GIL switch interval, and raising
  the frame signal when the message arrives instead of when the pipeline takes it; none moved the
  p99 beyond the run-to-run spread.

In the ``headset`` clock none of this runs: the physics follows the frames in line, deterministically.
"""

from __future__ import annotations

import logging
import math
import threading
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from ahead.core.geometry import FloatArray
from ahead.errors import RobotError
from ahead.motion.arm import ArmState
from ahead.pipeline.recent import Recent

log = logging.getLogger(__name__)

WARN_EVERY_S = 10.0  # at most one "behind the wall clock" warning this often...
WARN_SLIP_S = 0.1  # ...and only once this much more simulated time has slipped since the last
# A period waits while a frame is on its way through the pipeline (``PhysicsThread.frame_path``), at
# most this long: half a control period at 125 Hz, so a stalled frame path cannot stall the arm.
MAX_YIELD_S = 0.004


@dataclass(frozen=True, slots=True)
class Snapshot:
    """What the physics thread published after its latest control period; readers take it whole."""

    time: float  # simulated time, s
    wall: float  # time.perf_counter() when taken
    state: ArmState
    object_poses: Mapping[str, FloatArray]  # box centres, robot base frame
    log: tuple[tuple[float, str, str], ...]  # (headset time, event, id), ArmMotion.log


class WallClock:
    """Real time for the simulator, one control period at a time, with the wall time passed in.

    Each period catches simulated time up to the wall, in slices of at most ``max_catch_up_s``: with
    the CPU short (another process, a slow machine) catching up every missed period at once took longer
    each time, up to 7 s of stalls (bench/soak.py). Beyond one slice behind, simulated time slips: the
    arm moves slower than the wall, never jumps.
    """

    def __init__(self, sim_t: float, now: float, dt: float, max_catch_up_s: float, lateness: Recent) -> None:
        self.dt, self.max_catch_up_s = dt, max_catch_up_s
        self.lateness_s = lateness  # how late each period began, seconds (bench/controller.py)
        self.slipped_s = 0.0  # wall-clock time the simulation gave up to stay responsive
        self._start, self._sim_start, self._due = now, sim_t, now
        self._last_warning, self._warned_at = -math.inf, 0.0

    def begin(self, now: float, sim_t: float) -> tuple[float, float]:
        """A period begins at wall time ``now`` with the simulation at ``sim_t``: the simulated time to
        run to, and the time that slipped (0.0 when the simulation kept up)."""
        self.lateness_s.append(now - self._due)
        behind = self._sim_start + (now - self._start) - sim_t
        slip = 0.0
        if behind > self.max_catch_up_s:
            slip = behind - self.max_catch_up_s
            self._start += slip
            self.slipped_s += slip
            # A busy spell now and then costs a few ms of simulated time and says nothing; a machine
            # that cannot keep real time is worth a warning.
            if now - self._last_warning > WARN_EVERY_S and self.slipped_s - self._warned_at >= WARN_SLIP_S:
                self._last_warning, self._warned_at = now, self.slipped_s
                log.warning(
                    "simulator %.0f ms behind the wall clock: simulated time slipped (%.2f s so far); "
                    "the machine is too busy for real time",
                    1e3 * behind,
                    self.slipped_s,
                )
        return self._sim_start + (now - self._start), slip

    def sim_time_at(self, wall: float) -> float:
        """The simulated time that wall time ``wall`` stands for (the slips so far taken off)."""
        return self._sim_start + (wall - self._start)

    def next_due(self, sim_t: float) -> float:
        """The wall time the next period is due, the simulation having reached ``sim_t``."""
        self._due = self._start + (sim_t - self._sim_start) + self.dt
        return self._due


class PhysicsThread:
    """Calls ``period(now)`` (one control period's work; returns the wall time the next is due) in a
    daemon thread of its own, under ``lock``, which it never holds while it waits.

    The frame path never takes ``lock``: it reads the snapshots the periods publish. ``lock`` is for
    whoever must see the live world between two periods (tests, tools: ``SimRobot.inspect``).

    An exception in ``period`` ends the thread; it is logged once, with its traceback, and ``check``
    raises ``RobotError`` with the cause from then on, so the service sees it at its next goal or state.
    ``prepare`` runs in the thread before the first period, ``finish`` as it ends, either way (what the
    thread owns, as GL contexts: making one holds the GIL for 0.2 s, ``mjr_makeContext``, so it is
    made before the service serves, not at the first video frame).
    """

    def __init__(
        self,
        period: Callable[[float], float],
        lock: threading.Lock,
        *,
        prepare: Callable[[], None] | None = None,
        finish: Callable[[], None] | None = None,
        name: str = "sim-physics",
    ) -> None:
        self._period, self._prepare, self._finish = period, prepare, finish
        self._lock = lock
        self._stopping = threading.Event()
        self._prepared = threading.Event()
        self._idle = threading.Event()  # clear while a frame is on its way through the pipeline
        self._idle.set()
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)
        self.error: BaseException | None = None

    def start(self) -> None:
        """Start the thread and wait until it is prepared (blocks: call it off the event loop); raises
        ``RobotError`` if preparing failed."""
        self._thread.start()
        self._prepared.wait()
        self.check()

    def stop(self, timeout: float | None = None) -> None:
        """Ask the loop to end and join it (a period in progress, a video frame included, finishes)."""
        self._stopping.set()
        if self._thread.is_alive() and threading.current_thread() is not self._thread:
            self._thread.join(timeout)

    def frame_path(self, busy: bool) -> None:
        """A frame's path begins (True) or ends (False). The next period waits until it ends (at most
        ``MAX_YIELD_S``): the Python of a period (0.4 ms with the GIL held, Ruckig and the IK included)
        would otherwise run whenever the frame path lets go of the GIL (in ONNX Runtime, in a socket
        send) and the frame would wait for it to finish. A period under way is not interrupted."""
        if busy:
            self._idle.clear()
        else:
            self._idle.set()

    @property
    def alive(self) -> bool:
        return self._thread.is_alive()

    def check(self) -> None:
        """Raise ``RobotError`` if the physics failed."""
        if self.error is not None:
            raise RobotError(
                f"the simulator's physics thread failed: {type(self.error).__name__}: {self.error}; "
                "the simulated arm is stopped: restart the service (the log has the traceback)"
            ) from self.error

    def _run(self) -> None:
        try:
            try:
                if self._prepare is not None:
                    with self._lock:
                        self._prepare()
            finally:
                self._prepared.set()
            while not self._stopping.is_set():
                self._idle.wait(MAX_YIELD_S)
                with self._lock:
                    due = self._period(time.perf_counter())
                self._stopping.wait(max(0.0, due - time.perf_counter()))
        except BaseException as exc:  # kept for check(): never swallowed, logged here once
            self.error = exc
            log.error("the simulator's physics thread failed; the simulated arm stopped", exc_info=exc)
        finally:
            if self._finish is not None:
                try:
                    with self._lock:
                        self._finish()
                except Exception:
                    log.exception("the simulator's physics thread could not clean up")
