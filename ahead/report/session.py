"""One recorded session as the report reads it: the frames as arrays, the server's messages as dicts,
the scenes in effect, the metadata; and the session's frame statistics (rate, gaps, tracking losses).

:func:`session_from_messages` is pure (a list of ``(topic, message)`` pairs in file order, as
:func:`ahead.recording.read_messages` yields them); :func:`load_session` reads a file.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Final

import numpy as np

from ahead.core.geometry import FloatArray
from ahead.errors import RecordingError

__all__ = [
    "GAP_FACTOR",
    "TOPICS",
    "FrameStats",
    "Session",
    "frame_stats",
    "load_session",
    "session_from_messages",
]

#: The topics the report reads (``/hello`` only for its client name and tracking rate).
TOPICS: Final = (
    "/hello",
    "/welcome",
    "/scene",
    "/frame",
    "/event",
    "/select",
    "/intent",
    "/controller",
    "/robot",
    "/cue",
    "/error",
)
GAP_FACTOR: Final = 2.0  # a frame interval above this many nominal intervals is a gap


@dataclass(eq=False)
class Session:
    """A recording's content. Times are the headset clock (s); positions the Unity world frame (m)."""

    name: str  # the file's stem, or what the caller calls it
    path: str | None
    complete: bool  # False: the recording was cut short (read up to the cut)
    metadata: dict[str, str]
    hello: dict[str, Any] | None
    welcome: dict[str, Any] | None
    t: FloatArray  # (N,) frame times, in arrival (file) order
    palm: FloatArray  # (N, 3) the palm joint of each frame
    tracked: np.ndarray[Any, np.dtype[np.bool_]]  # (N,)
    scenes: list[tuple[float, dict[str, Any]]]  # (headset time from which it holds, scene message)
    events: list[dict[str, Any]] = field(default_factory=list)
    selects: list[dict[str, Any]] = field(default_factory=list)
    intents: list[dict[str, Any]] = field(default_factory=list)
    controller: list[dict[str, Any]] = field(default_factory=list)
    robot: list[dict[str, Any]] = field(default_factory=list)
    cues: list[dict[str, Any]] = field(default_factory=list)
    errors: list[dict[str, Any]] = field(default_factory=list)

    @property
    def client(self) -> str | None:
        name = self.metadata.get("client") or (self.hello or {}).get("client")
        return None if name is None else str(name)

    @property
    def interface(self) -> str:
        return self.metadata.get("interface") or str((self.welcome or {}).get("interface") or "?")

    @property
    def intent(self) -> str:
        return self.metadata.get("intent") or str((self.welcome or {}).get("intent") or "?")

    @property
    def robot_name(self) -> str:
        return self.metadata.get("robot") or str((self.welcome or {}).get("robot") or "none")

    @property
    def condition(self) -> str:
        """The session's condition: its interface and intent plugin, e.g. ``headset/ahead``."""
        return f"{self.interface}/{self.intent}"

    def scene_at(self, t: float) -> dict[str, Any] | None:
        """The scene in effect at headset time ``t`` (the first one before any frame)."""
        current = self.scenes[0][1] if self.scenes else None
        for since, scene in self.scenes:
            if since <= t:
                current = scene
        return current


def session_from_messages(
    messages: Iterable[tuple[str, Mapping[str, Any]]],
    *,
    name: str = "session",
    path: str | None = None,
    complete: bool = True,
    metadata: Mapping[str, str] | None = None,
) -> Session:
    """Sort a recording's messages (in file order) into a :class:`Session`.

    A scene holds from the headset time of the last frame, event or robot state recorded before it
    (scene messages carry no time of their own). Frames without a palm joint are skipped.
    """
    hello: dict[str, Any] | None = None
    welcome: dict[str, Any] | None = None
    t: list[float] = []
    palm: list[list[float]] = []
    tracked: list[bool] = []
    scenes: list[tuple[float, dict[str, Any]]] = []
    lists: dict[str, list[dict[str, Any]]] = {
        k: [] for k in ("/event", "/select", "/intent", "/controller", "/robot", "/cue", "/error")
    }
    now = -math.inf
    for topic, raw in messages:
        m = dict(raw)
        if topic == "/frame":
            joints = m.get("joints") or []
            if not joints or not isinstance(m.get("t"), int | float):
                continue
            t.append(float(m["t"]))
            palm.append([float(v) for v in joints[0]])
            tracked.append(bool(m.get("tracked", True)))
            now = float(m["t"])
        elif topic == "/scene":
            scenes.append((now, m))
        elif topic == "/hello":
            hello = hello or m
        elif topic == "/welcome":
            welcome = welcome or m
        elif topic in lists:
            lists[topic].append(m)
            if topic in ("/event", "/select", "/robot") and isinstance(m.get("t"), int | float):
                now = max(now, float(m["t"]))
    for key in ("/event", "/select", "/intent", "/controller", "/robot"):
        lists[key].sort(key=lambda m: float(m.get("t", 0.0)))  # stable: file order among equal times
    order = np.argsort(np.array(t, dtype=np.float64), kind="stable")  # a headset's clock may step back
    return Session(
        name=name,
        path=path,
        complete=complete,
        metadata=dict(metadata or {}),
        hello=hello,
        welcome=welcome,
        t=np.array(t, dtype=np.float64)[order],
        palm=np.array(palm, dtype=np.float64).reshape(-1, 3)[order],
        tracked=np.array(tracked, dtype=bool)[order],
        scenes=scenes,
        events=lists["/event"],
        selects=lists["/select"],
        intents=lists["/intent"],
        controller=lists["/controller"],
        robot=lists["/robot"],
        cues=lists["/cue"],
        errors=lists["/error"],
    )


def load_session(path: str | Path) -> Session:
    """Read a recording (a truncated one up to its cut). Raises RecordingError naming the file when
    it is missing, not MCAP or corrupt."""
    from ahead.recording import METADATA_NAME, read_messages, summarize

    p = Path(path)
    summary = summarize(p)
    messages = ((m.topic, m.data) for m in read_messages(p, TOPICS))
    try:
        return session_from_messages(
            messages,
            name=p.stem,
            path=str(p),
            complete=summary.complete,
            metadata=summary.metadata.get(METADATA_NAME, {}),
        )
    except (KeyError, TypeError, ValueError, IndexError) as exc:
        raise RecordingError(f"{p}: a message is not what an AHEAD recorder writes ({exc})") from exc


# --------------------------------------------------------------------------------------- frames


@dataclass
class FrameStats:
    """A session's frames: how many, at what rate, the gaps between them and the tracking losses."""

    frames: int
    duration_s: float  # first to last frame, headset clock
    rate_hz: float | None  # (frames - 1) / duration
    nominal_hz: float | None  # the hello's tracking_hz, else the median frame interval's
    median_dt_s: float | None
    gap_threshold_s: float | None  # GAP_FACTOR nominal intervals
    gaps: list[dict[str, float]]  # {"t": at the frame after the gap, "dt": its length}
    gap_time_s: float
    max_gap_s: float
    tracked_fraction: float | None
    losses: list[dict[str, float]]  # runs of untracked frames: {"t0", "t1", "frames", "duration_s"}
    lost_time_s: float
    longest_loss_s: float

    def to_json(self) -> dict[str, Any]:
        return {k: v for k, v in self.__dict__.items()}


def frame_stats(session: Session, *, gap_factor: float = GAP_FACTOR) -> FrameStats:
    """Rate, gaps (an interval above ``gap_factor`` nominal ones) and tracking-loss runs of a session.

    A loss lasts from its first untracked frame to the next tracked one (or its own last frame when the
    session ends untracked).
    """
    t, tracked = session.t, session.tracked
    n = int(t.shape[0])
    dt = np.diff(t) if n > 1 else np.zeros(0)
    duration = float(t[-1] - t[0]) if n > 1 else 0.0
    median = float(np.median(dt[dt > 0])) if np.any(dt > 0) else None
    hz = (session.hello or {}).get("tracking_hz")
    nominal = float(hz) if isinstance(hz, int | float) and hz > 0 else (1.0 / median if median else None)
    threshold = gap_factor / nominal if nominal else None
    gaps: list[dict[str, float]] = []
    if threshold is not None:
        for i in np.flatnonzero(dt > threshold):
            gaps.append({"t": float(t[i + 1]), "dt": float(dt[i])})
    losses: list[dict[str, float]] = []
    k = 0
    while k < n:
        if tracked[k]:
            k += 1
            continue
        j = k
        while j + 1 < n and not tracked[j + 1]:
            j += 1
        t1 = float(t[j + 1]) if j + 1 < n else float(t[j])
        losses.append({"t0": float(t[k]), "t1": t1, "frames": j - k + 1, "duration_s": t1 - float(t[k])})
        k = j + 1
    return FrameStats(
        frames=n,
        duration_s=duration,
        rate_hz=(n - 1) / duration if duration > 0 else None,
        nominal_hz=nominal,
        median_dt_s=median,
        gap_threshold_s=threshold,
        gaps=gaps,
        gap_time_s=float(sum(g["dt"] for g in gaps)),
        max_gap_s=float(dt.max()) if dt.size else 0.0,
        tracked_fraction=float(tracked.mean()) if n else None,
        losses=losses,
        lost_time_s=float(sum(x["duration_s"] for x in losses)),
        longest_loss_s=float(max((x["duration_s"] for x in losses), default=0.0)),
    )
