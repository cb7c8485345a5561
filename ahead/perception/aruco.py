"""OpenCV's ArUco objects for a layout (OpenCV 5's object API: ArucoDetector, CharucoBoard,
CharucoDetector), and the detection result as plain arrays.

Detection parameters: corner refinement to sub-pixel (CORNER_REFINE_SUBPIX), which the pose accuracy
needs at 0.6-1.2 m; everything else is OpenCV's default.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import cv2
import numpy as np

from ahead.core.geometry import FloatArray
from ahead.perception.layout import BoardSpec, MarkerLayout

__all__ = [
    "Detections",
    "charuco_board",
    "charuco_detector",
    "detect_markers",
    "dictionary",
    "id_ranges",
    "marker_detector",
]


@lru_cache(maxsize=8)
def dictionary(name: str) -> Any:
    return cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, name))


def _parameters() -> Any:
    params = cv2.aruco.DetectorParameters()
    params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
    return params


def marker_detector(layout: MarkerLayout) -> Any:
    return cv2.aruco.ArucoDetector(dictionary(layout.dictionary), _parameters())


def charuco_board(board: BoardSpec, dictionary_name: str) -> Any:
    """The board with its markers numbered from ``board.first_id``."""
    ids = np.array(board.ids, dtype=np.int32)
    return cv2.aruco.CharucoBoard(board.squares, board.square, board.marker, dictionary(dictionary_name), ids)


def charuco_detector(layout: MarkerLayout) -> Any:
    params = cv2.aruco.CharucoParameters()
    return cv2.aruco.CharucoDetector(
        charuco_board(layout.board, layout.dictionary), params, _parameters(), cv2.aruco.RefineParameters()
    )


@dataclass(frozen=True)
class Detections:
    """Markers found in one image: ``ids`` (n,) and ``corners`` (n, 4, 2) pixels, OpenCV's corner order."""

    ids: np.ndarray
    corners: FloatArray

    def __len__(self) -> int:
        return int(self.ids.size)


def detect_markers(detector: Any, image: np.ndarray) -> Detections:
    """All markers of the detector's dictionary in a BGR or grey image."""
    grey = image if image.ndim == 2 else cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
    corners, ids, _ = detector.detectMarkers(grey)
    if ids is None or len(ids) == 0:
        return Detections(np.zeros(0, dtype=np.int64), np.zeros((0, 4, 2)))
    return Detections(
        ids.reshape(-1).astype(np.int64), np.asarray(corners, dtype=np.float64).reshape(-1, 4, 2)
    )


def id_ranges(ids: Sequence[int]) -> str:
    """Marker ids for a message: [1, 2, 3, 7] -> '1-3, 7'; none -> 'none'."""
    ordered = sorted(set(ids))
    if not ordered:
        return "none"
    out: list[str] = []
    start = prev = ordered[0]
    for i in [*ordered[1:], None]:
        if i is not None and i == prev + 1:
            prev = i
            continue
        out.append(str(start) if start == prev else f"{start}-{prev}")
        if i is not None:
            start = prev = i
    return ", ".join(out)
