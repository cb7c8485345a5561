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
