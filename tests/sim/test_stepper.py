"""The wall clock's pacing, I/O-free: the wall time is passed in."""

from __future__ import annotations

import pytest

from ahead.pipeline.recent import Recent
from ahead.sim.stepper import WallClock

DT = 0.008


def test_on_time_periods_run_to_the_wall_and_say_when_the_next_is_due() -> None:
    clock = WallClock(sim_t=2.0, now=100.0, dt=DT, max_catch_up_s=0.05, lateness=Recent(10, float))
    target, slip = clock.begin(100.0, 2.0)
    assert (target, slip) == (2.0, 0.0)
    assert clock.next_due(2.0) == pytest.approx(100.0 + DT)
    target, slip = clock.begin(100.0 + DT + 0.001, 2.0)  # a millisecond late
    assert target == pytest.approx(2.0 + DT + 0.001) and slip == 0.0
    assert clock.lateness_s.latest(2).tolist() == pytest.approx([0.0, 0.001])
    assert clock.sim_time_at(101.0) == pytest.approx(3.0)


def test_beyond_one_slice_behind_simulated_time_slips() -> None:
    clock = WallClock(sim_t=0.0, now=0.0, dt=DT, max_catch_up_s=0.05, lateness=Recent(10, float))
    clock.begin(0.0, 0.0)
    clock.next_due(0.0)
    target, slip = clock.begin(0.6, 0.0)  # starved for 0.6 s
    assert target == pytest.approx(0.05) and slip == pytest.approx(0.55)
    assert clock.slipped_s == pytest.approx(0.55)
    assert clock.sim_time_at(0.7) == pytest.approx(0.15)  # the wall maps to simulated time less the slip
    assert clock.next_due(0.05) == pytest.approx(0.6 + DT)


def test_periods_wait_while_a_frame_is_on_its_way_but_are_never_starved() -> None:
    """While the frame path is busy each period waits (at least MAX_YIELD_S: a timed wait never returns
    early), yet periods go on (bounded: a stalled frame path cannot stall the arm); idle, they run at once."""
    import itertools
    import threading
    import time

    from ahead.sim.stepper import MAX_YIELD_S, PhysicsThread

    calls: list[float] = []

    def period(now: float) -> float:
        calls.append(time.perf_counter())
        return now  # the next period is due at once

    physics = PhysicsThread(period, threading.Lock())
    physics.start()
    try:
        physics.frame_path(True)
        time.sleep(0.01)  # a period that began before the frame may still finish
        busy_from = len(calls)
        time.sleep(0.12)
        busy = calls[busy_from:]
        physics.frame_path(False)
        time.sleep(0.02)
        idle = calls[len(busy) + busy_from :]
    finally:
        physics.stop(timeout=2.0)
    assert len(busy) >= 2, "periods starved while the frame path was busy"
    gaps = [b - a for a, b in itertools.pairwise(busy)]
    assert min(gaps) >= 0.9 * MAX_YIELD_S
    assert len(idle) > len(busy), "idle periods did not run at once"
