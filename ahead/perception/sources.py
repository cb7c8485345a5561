"""Frames from a camera spec: a device index (``0``), a stream URL (``rtsp://``, ``http://``, ...), a video
file or a folder of images (``.png``, ``.jpg``, ``.jpeg``, ``.bmp``, in name order).

``open_source(spec)`` opens it at once (so a wrong spec fails before any work, with a PerceptionError that
says what to check) and returns a ``FrameSource``: an iterator of ``(t_seconds, BGR image)`` that is also a
context manager releasing the device. ``t`` is seconds since the source was opened for a camera or
stream, the frame's timestamp in a video, and ``index / fps`` for a folder of images.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from pathlib import Path
from types import TracebackType
from typing import Any, Final

import cv2
import numpy as np

from ahead.errors import PerceptionError

__all__ = ["IMAGE_SUFFIXES", "STREAM_SCHEMES", "FrameSource", "open_source"]

IMAGE_SUFFIXES: Final = (".png", ".jpg", ".jpeg", ".bmp")
STREAM_SCHEMES: Final = ("rtsp://", "rtsps://", "rtmp://", "http://", "https://", "udp://", "tcp://")

Frame = tuple[float, np.ndarray]


class FrameSource(Iterator[Frame]):
    """An open source of frames; iterate it for ``(t_seconds, BGR image)``, ``close()`` when done."""

    def __init__(self, description: str, frames: Iterator[Frame], close: Callable[[], None]) -> None:
        self.description = description
        self._frames = frames
        self._close = close

    def __next__(self) -> Frame:
        return next(self._frames)

    def close(self) -> None:
        self._close()

    def __enter__(self) -> FrameSource:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"FrameSource({self.description})"


def open_source(spec: str, *, fps: float = 30.0) -> FrameSource:
    """Open a camera index, stream URL, video file or image folder (``fps``: the folder's frame rate)."""
    spec = str(spec).strip()
    if spec.isdigit():
        return _capture(
            int(spec),
            f"camera {spec}",
            f"no camera at index {spec}: is it plugged in and not used by another program? "
            "(Linux: `ls /dev/video*` lists the indices)",
            live=True,
        )
    if spec.lower().startswith(STREAM_SCHEMES):
        return _capture(
            spec, spec, f"cannot open stream {spec}: check the URL and that it is reachable", True
        )
    path = Path(spec).expanduser()
    if path.is_dir():
        return _folder(path, fps)
    if path.is_file():
        return _capture(
            str(path), str(path), f"cannot open video {path}: not a video OpenCV can read", live=False
        )
    raise PerceptionError(
        f"no camera, stream, video or folder {spec!r}: pass a device index (0), a URL "
        "(rtsp://..., http://...), a video file or a folder of images"
    )


def _capture(target: int | str, description: str, fail: str, live: bool) -> FrameSource:
    cap: Any = cv2.VideoCapture(target)
    if not cap.isOpened():
        cap.release()
        raise PerceptionError(fail)
    ok, first = cap.read()
    if not ok or first is None:
        cap.release()
        raise PerceptionError(f"{description} opened but gives no frames")
    t0 = time.monotonic()

    def stamp() -> float:  # when the frame was read (live), or its time in the video
        return time.monotonic() - t0 if live else float(cap.get(cv2.CAP_PROP_POS_MSEC)) / 1000.0

    t_first = stamp()

    def frames() -> Iterator[Frame]:
        t, image = t_first, first
        while True:
            yield t, image
            ok, image = cap.read()
            if not ok or image is None:
                return
            t = stamp()

    return FrameSource(description, frames(), cap.release)


def _folder(path: Path, fps: float) -> FrameSource:
    files = sorted(p for p in path.iterdir() if p.is_file() and p.suffix.lower() in IMAGE_SUFFIXES)
    if not files:
        raise PerceptionError(f"folder {path} has no images ({', '.join(IMAGE_SUFFIXES)})")

    def frames() -> Iterator[Frame]:
        for i, f in enumerate(files):
            image = cv2.imread(str(f), cv2.IMREAD_COLOR)
            if image is None:
                raise PerceptionError(f"cannot read image {f}: not an image OpenCV can decode")
            yield i / fps, image

    return FrameSource(f"{path} ({len(files)} images)", frames(), lambda: None)
