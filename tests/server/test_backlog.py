"""The shedding rule (``ahead.server.backlog.Backlog``), without an event loop: of each run of frames
queued together, only the newest is handled; events and selects are never shed and keep their order."""

from __future__ import annotations

from ahead.server.backlog import Backlog, Ready


def _run(arrivals: list[tuple[str, bool]], enabled: bool = True) -> tuple[list[str], list[str], list[int]]:
    """Feed ``(name, more)`` arrivals (a name starting with "e" is an event, the rest frames; ``more``:
    another message was already queued behind it) the way the ingest does; what the pipeline got, in
    order, the first and last shed frame of each run, and the shed count handed on with each frame."""
    backlog: Backlog[str] = Backlog(enabled)
    handled: list[str] = []
    shed: list[str] = []
    counts: list[int] = []

    def hand_on(ready: Ready[str] | None) -> None:
        if ready is not None:
            handled.append(ready.frame)
            counts.append(ready.shed)
            assert (ready.first_shed is None) == (ready.last_shed is None) == (ready.shed == 0)
            shed.extend(x for x in (ready.first_shed, ready.last_shed) if x is not None)

    for name, more in arrivals:
        if name.startswith("e"):
            hand_on(backlog.flush())
            handled.append(name)
        else:
            hand_on(backlog.frame(name, more))
    return handled, shed, counts


def test_quiet_frames_are_all_handled_at_once() -> None:
    handled, shed, counts = _run([("f1", False), ("f2", False), ("f3", False)])
    assert handled == ["f1", "f2", "f3"] and shed == [] and counts == [0, 0, 0]


def test_of_a_backlog_only_the_newest_frame_is_handled() -> None:
    backlog = [("f1", True), ("f2", True), ("f3", True), ("f4", False)]
    handled, shed, counts = _run(backlog)
    assert handled == ["f4"] and shed == ["f1", "f3"] and counts == [3]  # f1 to f3 shed


def test_the_newest_frame_before_an_event_goes_before_it_and_nothing_after_is_lost() -> None:
    arrivals = [("f1", True), ("f2", True), ("e1", True), ("f3", True), ("f4", True), ("e2", True)]
    arrivals += [("f5", False)]
    handled, shed, counts = _run(arrivals)
    assert handled == ["f2", "e1", "f4", "e2", "f5"]
    assert shed == ["f1", "f1", "f3", "f3"] and counts == [1, 1, 0]


def test_events_back_to_back_and_a_frame_alone_between_them_are_kept() -> None:
    handled, shed, _ = _run([("e1", True), ("e2", True), ("f1", True), ("e3", True), ("e4", False)])
    assert handled == ["e1", "e2", "f1", "e3", "e4"] and shed == []


def test_the_total_counts_every_shed_frame_of_the_session() -> None:
    backlog: Backlog[int] = Backlog(True)
    for k in range(5):
        backlog.frame(k, more=True)
    ready = backlog.flush()
    assert ready is not None and (ready.frame, ready.shed, ready.first_shed, ready.last_shed) == (4, 4, 0, 3)
    assert backlog.flush() is None  # nothing held twice
    for k in range(3):
        backlog.frame(k, more=k < 2)
    assert backlog.shed_total == 4 + 2 and backlog.held is None


def test_disabled_it_hands_every_frame_on_however_much_is_queued() -> None:
    handled, shed, counts = _run([("f1", True), ("f2", True), ("e1", True), ("f3", True)], enabled=False)
    assert handled == ["f1", "f2", "e1", "f3"] and shed == [] and counts == [0, 0, 0]
