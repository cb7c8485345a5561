"""A live session's load: how old each frame is when it is handled, and when the session is overloaded.

I/O-free; the service feeds it every frame it hands to the pipeline (with the frames shed before it)
and acts on what it returns.

**A frame's age** is estimated from its arrival, never by comparing clocks: its *lag*, arrival
(server monotonic) minus its headset ``t``, is a constant clock offset plus the time it spent on the
way. The session's least lag so far is the offset plus the fastest trip, so a frame's lag above that
least is how late it came, and the time since it arrived is how long it waited in the service:

    age = (arrival - t) - least lag of the session + (now - arrival)

The least may creep up by ``DRIFT`` seconds per second (100 ppm, more than two quartz clocks drift
apart), so that a headset clock a little slower than the server's is not mistaken, after an hour, for
a late link. A frame older than ``hold_after_s`` (``controller.hold_after_s``) holds the arm: the
intent is still answered, the controller does not act on a hand that old, and the next fresh frame
resumes it. The service's watchdog covers frames that stop; this covers frames that come, but late.

**Overloaded** is a sustained state, judged over the last ``window_s`` of arrivals: at least
``shed_share`` of the window's frames were shed (and at least ``MIN_FRAMES`` arrived), or a frame
handled in it was older than ``hold_after_s``. It ends (recovered) once the window holds no late frame
and less than half that share of shed ones: at least a window after the last late frame.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Final

DRIFT: Final = 1e-4  # s/s the least lag may rise by: headset and server clocks drift apart this much
MIN_FRAMES: Final = 10  # a window with fewer frames says nothing about shedding


@dataclass(frozen=True, slots=True)
class LoadChange:
    """The session became overloaded (``overloaded``) or recovered; the figures of its window."""

    overloaded: bool
    t: float
    frames: int
    shed: int
    late: int  # handled frames in the window older than hold_after_s (the arm held for them)
    age_s: float
    message: str


class FrameAge:
    """The age of each frame from its arrival (see the module docstring); times in seconds."""

    def __init__(self) -> None:
        self._least: float | None = None
        self._least_at = 0.0  # arrival of the frame that set or last raised it

    def age(self, t: float, arrival: float, now: float) -> float:
        lag = arrival - t
        least = self._least
        if least is not None:
            least = least + DRIFT * max(0.0, arrival - self._least_at)
        if least is None or lag <= least:
            least = lag
        self._least, self._least_at = least, arrival
        return max(0.0, lag - least) + max(0.0, now - arrival)


class LoadMonitor:
    """Overloaded or not, from the frames handled and shed (see the module docstring)."""

    def __init__(self, hold_after_s: float, window_s: float, shed_share: float) -> None:
        self.hold_after_s = hold_after_s
        self.window_s = window_s
        self.shed_share = shed_share
        self.ages = FrameAge()
        self.overloaded = False
        # (arrival, frames, shed, late): one entry per handled frame, with the frames shed before it
        self._window: deque[tuple[float, int, int, bool]] = deque()
        self._frames = 0
        self._shed = 0
        self._late = 0

    def frame(self, t: float, arrival: float, now: float, shed: int) -> tuple[float, LoadChange | None]:
        """A frame handed to the pipeline, ``shed`` frames shed before it (its run); its age, and the
        change of state it causes, if any."""
        age = self.ages.age(t, arrival, now)
        late = age > self.hold_after_s
        window = self._window
        window.append((arrival, shed + 1, shed, late))
        self._frames += shed + 1
        self._shed += shed
        self._late += late
        while window[0][0] < arrival - self.window_s:
            _, n, s, old = window.popleft()
            self._frames -= n
            self._shed -= s
            self._late -= old
        share = self._shed / self._frames
        if not self.overloaded:
            if self._late == 0 and (self._frames < MIN_FRAMES or share < self.shed_share):
                return age, None
            self.overloaded = True
            return age, self._change(t, age, self._why(age))
        if self._late > 0 or share >= self.shed_share / 2:
            return age, None
        self.overloaded = False
        return age, self._change(
            t, age, f"recovered: no frame late and few shed for {self.window_s:g} s; the robot follows again"
        )

    def hold_reason(self, age: float) -> str | None:
        """Why the arm holds for a frame this old (the controller's reason), None: fresh enough."""
        if age <= self.hold_after_s:
            return None
        return f"frame {age:.2f} s late (controller.hold_after_s = {self.hold_after_s:g} s)"

    def _why(self, age: float) -> str:
        parts = []
        if self._shed:
            parts.append(f"{self._shed} of the last {self._frames} frames shed (the newest is handled first)")
        if self._late:
            parts.append(
                f"frames arrive {age:.2f} s late (controller.hold_after_s = {self.hold_after_s:g} s): "
                "the robot holds until fresh frames arrive"
            )
        return (
            "the service is overloaded: "
            + "; ".join(parts)
            + ". Check the Wi-Fi (5 GHz, near the router) and the server's CPU"
        )

    def _change(self, t: float, age: float, message: str) -> LoadChange:
        return LoadChange(self.overloaded, t, self._frames, self._shed, self._late, age, message)
