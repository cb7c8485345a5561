"""A live session's load (``ahead.server.load``) without an event loop: each frame's age from its
arrival, and the overloaded state over a window of frames."""

from __future__ import annotations

import pytest

from ahead.server.load import DRIFT, FrameAge, LoadMonitor

HZ = 90.0
OFFSET = 5000.0  # the server's clock minus the headset's: any value, it is never compared


def test_a_steady_stream_is_fresh_whatever_the_clocks_offset() -> None:
    ages = FrameAge()
    for k in range(900):
        t = k / HZ
        arrival = OFFSET + t + 0.003 + 0.002 * (k % 3)  # 3-7 ms on the way, jitter
        assert ages.age(t, arrival, now=arrival + 0.001) <= 0.004 + 0.001 + 1e-9


def test_a_frame_that_came_late_or_waited_is_as_old_as_that() -> None:
    ages = FrameAge()
    for k in range(90):
        ages.age(k / HZ, OFFSET + k / HZ, OFFSET + k / HZ)
    t = 90 / HZ
    assert ages.age(t, OFFSET + t + 0.25, OFFSET + t + 0.25) == pytest.approx(
        0.25, abs=1e-3
    )  # late on the way
    t = 91 / HZ
    assert ages.age(t, OFFSET + t, OFFSET + t + 0.15) == pytest.approx(
        0.15, abs=1e-3
    )  # waited in the service


def test_a_slightly_slow_headset_clock_is_not_taken_for_a_late_link() -> None:
    """The least lag creeps up by DRIFT: a headset clock 50 ppm slow for an hour stays fresh."""
    ages = FrameAge()
    for k in range(0, int(3600 * HZ), 90):
        t = k / HZ
        arrival = OFFSET + t * (1 + DRIFT / 2)
        age = ages.age(t, arrival, arrival)
    assert age < 0.01


def _monitor(window_s: float = 1.0) -> LoadMonitor:
    return LoadMonitor(hold_after_s=0.1, window_s=window_s, shed_share=0.25)


def test_a_burst_of_shed_frames_overloads_until_it_has_left_the_window() -> None:
    load = _monitor()
    for k in range(90):  # a calm second
        t = k / HZ
        assert load.frame(t, OFFSET + t, OFFSET + t, shed=0)[1] is None
    t = 360 / HZ  # a 3 s stall: 269 frames shed for the newest one
    age, change = load.frame(t, OFFSET + t, OFFSET + t + 0.01, shed=269)
    assert change is not None and change.overloaded and load.overloaded
    assert change.shed == 269 and change.frames >= 270 and change.late == 0 and age == pytest.approx(0.01)
    assert "269 of the last" in change.message and "robot holds" not in change.message
    changes = []
    for k in range(361, 361 + 200):
        t = k / HZ
        changes.append((t, load.frame(t, OFFSET + t, OFFSET + t, shed=0)[1]))
    (when, recovered), *others = [(t, c) for t, c in changes if c is not None]
    assert not others and not recovered.overloaded and "recovered" in recovered.message
    assert 1.0 <= when - 360 / HZ <= 1.0 + 2 / HZ  # a window after the burst


def test_a_late_frame_overloads_and_says_the_robot_holds() -> None:
    load = _monitor(window_s=0.5)
    for k in range(30):
        load.frame(k / HZ, OFFSET + k / HZ, OFFSET + k / HZ, shed=0)
    t = 30 / HZ
    age, change = load.frame(t, OFFSET + t + 0.3, OFFSET + t + 0.3, shed=0)
    assert age == pytest.approx(0.3, abs=1e-3) and change is not None and change.overloaded
    assert "0.30 s late" in change.message and "robot holds" in change.message and change.late == 1
    # fresh again: recovered once the late frame has left the window
    out = [load.frame(k / HZ, OFFSET + k / HZ, OFFSET + k / HZ, shed=0)[1] for k in range(31, 31 + 90)]
    assert [c.overloaded for c in out if c is not None] == [False]


def test_a_little_shedding_is_no_overload_and_a_few_frames_say_nothing() -> None:
    load = _monitor()
    for k in range(900):  # one frame in ten shed (for the one after it): 10 %
        t = k / HZ
        if k % 10 != 9:
            assert load.frame(t, OFFSET + t, OFFSET + t, shed=int(k % 10 == 0 and k > 0))[1] is None
    fresh = _monitor()
    assert fresh.frame(0.0, OFFSET, OFFSET, shed=5)[1] is None  # 6 frames: too few to judge


def test_overloaded_it_stays_so_while_a_quarter_is_shed_and_recovers_below_an_eighth() -> None:
    load = _monitor()
    changes = []
    for k in range(0, 3 * 90, 2):  # every other frame shed: 50 %
        t = k / HZ
        changes.append(load.frame(t, OFFSET + t, OFFSET + t, shed=1)[1])
    assert [c.overloaded for c in changes if c is not None] == [True]
    changes = []
    for k in range(270, 270 + 3 * 90, 5):  # one in five shed: 20 %, under the 25 % that overloads
        t = k / HZ
        changes.append(load.frame(t, OFFSET + t, OFFSET + t, shed=1)[1])
    assert all(c is None for c in changes) and load.overloaded  # above half the share: still overloaded
    for k in range(540, 540 + 2 * 90):
        t = k / HZ
        change = load.frame(t, OFFSET + t, OFFSET + t, shed=0)[1]
        if change is not None:
            break
    assert change is not None and not change.overloaded


def test_the_hold_reason_names_the_age_and_the_key() -> None:
    load = _monitor()
    assert load.hold_reason(0.1) is None  # not older than hold_after_s
    assert load.hold_reason(0.42) == "frame 0.42 s late (controller.hold_after_s = 0.1 s)"
