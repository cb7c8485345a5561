"""A camera's intrinsics (K, distortion, image size) and, once registered, its pose in the robot base.

The file is JSON (``ahead calibrate camera`` writes it; ``ahead calibrate base`` adds ``T_base_cam``):

    {"camera_matrix": [[fx, 0, cx], [0, fy, cy], [0, 0, 1]], "distortion": [k1, k2, p1, p2, k3],
     "image_size": [width, height], "rms_px": 0.31, "T_base_cam": [[...4x4...]] or null, ...}
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ahead.core.geometry import FloatArray
from ahead.errors import PerceptionError

__all__ = ["Intrinsics", "load_intrinsics"]


@dataclass(frozen=True, eq=False)
class Intrinsics:
    camera_matrix: FloatArray  # (3, 3)
    distortion: FloatArray  # (k,) OpenCV order
    image_size: tuple[int, int]  # width, height in pixels
    rms_px: float | None = None  # the calibration's reprojection error
    T_base_cam: FloatArray | None = None  # (4, 4) the camera in the robot base, once registered
    extra: dict[str, Any] = field(default_factory=dict)  # what the calibration also reported

    def __post_init__(self) -> None:
        k = np.asarray(self.camera_matrix, dtype=np.float64)
        d = np.asarray(self.distortion, dtype=np.float64).reshape(-1)
        if k.shape != (3, 3) or not np.all(np.isfinite(k)) or k[0, 0] <= 0 or k[1, 1] <= 0:
            raise PerceptionError(
                f"camera_matrix must be a 3x3 matrix with fx, fy > 0, got {self.camera_matrix!r}"
            )
        if d.size not in (0, 4, 5, 8, 12, 14) or not np.all(np.isfinite(d)):
            raise PerceptionError(f"distortion must have 4, 5, 8, 12 or 14 finite coefficients, got {d.size}")
        w, h = self.image_size
        if w <= 0 or h <= 0:
            raise PerceptionError(f"image_size must be positive [width, height], got {self.image_size!r}")
        object.__setattr__(self, "camera_matrix", k)
        object.__setattr__(self, "distortion", d)
        object.__setattr__(self, "image_size", (int(w), int(h)))
        if self.T_base_cam is not None:
            t = np.asarray(self.T_base_cam, dtype=np.float64)
            if t.shape != (4, 4) or not np.allclose(t[3], [0, 0, 0, 1]):
                raise PerceptionError("T_base_cam must be a 4x4 rigid transform")
            if not np.allclose(t[:3, :3] @ t[:3, :3].T, np.eye(3), atol=1e-4):
                raise PerceptionError(
                    "T_base_cam's rotation is not orthonormal: re-run `ahead calibrate base`"
                )
            object.__setattr__(self, "T_base_cam", t)

    @classmethod
    def pinhole(cls, fx: float, fy: float, cx: float, cy: float, size: tuple[int, int]) -> Intrinsics:
        """An ideal camera without distortion (a rendered one)."""
        return cls(np.array([[fx, 0, cx], [0, fy, cy], [0, 0, 1.0]]), np.zeros(5), size)

    def scaled_to(self, size: tuple[int, int]) -> Intrinsics:
        """The same camera at another resolution (same aspect ratio)."""
        sx, sy = size[0] / self.image_size[0], size[1] / self.image_size[1]
        if abs(sx - sy) > 1e-3:
            raise PerceptionError(
                f"frames are {size[0]}x{size[1]} but the calibration is "
                f"{self.image_size[0]}x{self.image_size[1]} (another aspect ratio): "
                "calibrate this resolution with `ahead calibrate camera`"
            )
        k = self.camera_matrix.copy()
        k[0] *= sx
        k[1] *= sy
        return Intrinsics(k, self.distortion, size, self.rms_px, self.T_base_cam, dict(self.extra))

    def with_pose(self, t_base_cam: FloatArray) -> Intrinsics:
        return Intrinsics(
            self.camera_matrix, self.distortion, self.image_size, self.rms_px, t_base_cam, dict(self.extra)
        )

    def to_json(self) -> dict[str, Any]:
        return {
            "camera_matrix": self.camera_matrix.tolist(),
            "distortion": self.distortion.tolist(),
            "image_size": list(self.image_size),
            "rms_px": self.rms_px,
            "T_base_cam": None if self.T_base_cam is None else self.T_base_cam.tolist(),
            **self.extra,
        }

    def save(self, path: str | Path) -> Path:
        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(json.dumps(self.to_json(), indent=2) + "\n")
        return p


def load_intrinsics(path: str | Path) -> Intrinsics:
    """Read a camera file; a missing file or a bad field is a PerceptionError naming it and the fix."""
    p = Path(path)
    if not p.is_file():
        raise PerceptionError(f"camera calibration {p} not found: run `ahead calibrate camera --out {p}`")
    try:
        data = json.loads(p.read_text())
    except json.JSONDecodeError as exc:
        raise PerceptionError(
            f"camera calibration {p} is not JSON ({exc}): re-run `ahead calibrate camera`"
        ) from exc
    if not isinstance(data, dict):
        raise PerceptionError(f"camera calibration {p} must be a JSON object")
    missing = [k for k in ("camera_matrix", "distortion", "image_size") if k not in data]
    if missing:
        raise PerceptionError(
            f"camera calibration {p} lacks {', '.join(missing)}: re-run `ahead calibrate camera`"
        )
    known = {"camera_matrix", "distortion", "image_size", "rms_px", "T_base_cam"}
    try:
        return Intrinsics(
            camera_matrix=np.asarray(data["camera_matrix"], dtype=np.float64),
            distortion=np.asarray(data["distortion"], dtype=np.float64),
            image_size=(int(data["image_size"][0]), int(data["image_size"][1])),
            rms_px=data.get("rms_px"),
            T_base_cam=None
            if data.get("T_base_cam") is None
            else np.asarray(data["T_base_cam"], dtype=np.float64),
            extra={k: v for k, v in data.items() if k not in known},
        )
    except PerceptionError as exc:
        raise PerceptionError(f"camera calibration {p}: {exc}") from exc
    except (TypeError, ValueError, IndexError) as exc:
        raise PerceptionError(f"camera calibration {p}: a field has the wrong shape ({exc})") from exc
