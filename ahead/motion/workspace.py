"""Where the TCP may be sent: a box in the robot base frame minus the columns the arm cannot reach.

A tool-down UR cannot put its TCP over its own base (the wrist would cross the shoulder axis), nor
beyond its reach, so horizontal distance from the base z axis is kept within [min_radius, max_radius].
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, model_validator

from ahead.core.geometry import FloatArray

Vec3 = tuple[float, float, float]


class Workspace(BaseModel):
    """Axis-aligned box (metres, base frame) and an annulus about the base axis."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    min: Vec3 = (-1.2, -1.2, 0.0)
    max: Vec3 = (1.2, 1.2, 1.0)
    min_radius: float = 0.25
    max_radius: float = 1.15

    @model_validator(mode="after")
    def _check(self) -> Workspace:
        if not all(lo < hi for lo, hi in zip(self.min, self.max, strict=True)):
            raise ValueError(f"workspace min {self.min} must be below max {self.max} on every axis")
        if not 0.0 <= self.min_radius < self.max_radius:
            raise ValueError(
                "workspace radii must satisfy 0 <= min_radius < max_radius, "
                f"got {self.min_radius}, {self.max_radius}"
            )
        return self

    def clamp(self, point: npt.ArrayLike) -> tuple[FloatArray, bool]:
        """The nearest allowed point (box first, then radius) and whether ``point`` had to move."""
        p = np.asarray(point, dtype=np.float64).reshape(3)
        if not np.all(np.isfinite(p)):
            raise ValueError(f"workspace.clamp needs 3 finite numbers, got {point!r}")
        out: FloatArray = np.clip(p, self.min, self.max)
        r = math.hypot(out[0], out[1])
        if r > self.max_radius:
            out[:2] *= self.max_radius / r
        elif r < self.min_radius:
            # Straight out from the base axis; exactly on the axis there is no direction, so take +x (front).
            direction = out[:2] / r if r > 1e-9 else np.array([1.0, 0.0])
            out[:2] = direction * self.min_radius
        # Pushing along the radius can leave a narrow box; the box wins (the arm can still refuse it).
        out = np.clip(out, self.min, self.max)
        return out, bool(np.any(np.abs(out - p) > 1e-12))

    def reason(self, point: npt.ArrayLike) -> str | None:
        """Why ``point`` is outside the workspace, in words, or None inside."""
        p = np.asarray(point, dtype=np.float64).reshape(3)
        why = [
            f"{axis} {p[i]:.3f} outside [{self.min[i]:.3f}, {self.max[i]:.3f}]"
            for i, axis in enumerate("xyz")
            if not self.min[i] <= p[i] <= self.max[i]
        ]
        r = math.hypot(p[0], p[1])
        if r < self.min_radius:
            why.append(f"radius {r:.3f} < {self.min_radius:.3f} (over the base)")
        elif r > self.max_radius:
            why.append(f"radius {r:.3f} > {self.max_radius:.3f}")
        return "; ".join(why) or None

    def route(self, start: npt.ArrayLike, end: npt.ArrayLike) -> list[FloatArray]:
        """Waypoints after ``start`` up to ``end`` whose straight legs keep ``min_radius`` off the base axis.

        Usually just ``[end]``. A move that would cut across the column over the base instead goes out
        radially, round the base on chords of a circle, and in again, at the higher of the two heights.
        """
        a, b = (np.asarray(p, dtype=np.float64).reshape(3) for p in (start, end))
        if _clearance(a[:2], b[:2]) >= self.min_radius - 1e-9:
            return [b.copy()]
        r1, r2 = math.hypot(a[0], a[1]), math.hypot(b[0], b[1])
        big = min(max(r1, r2, 2.0 * self.min_radius), self.max_radius)
        t1, t2 = math.atan2(a[1], a[0]), math.atan2(b[1], b[0])
        sweep = math.remainder(t2 - t1, 2.0 * math.pi)  # the shorter way round
        chord = 2.0 * math.acos(min(self.min_radius / big, 1.0))  # widest chord that stays clear
        n = max(1, math.ceil(abs(sweep) / max(chord, 1e-3)))
        z = max(a[2], b[2])
        out = [
            np.array([big * math.cos(t1 + sweep * k / n), big * math.sin(t1 + sweep * k / n), z])
            for k in range(n + 1)
        ]
        out.append(b.copy())
        return [p for i, p in enumerate(out) if np.linalg.norm(p - (a if i == 0 else out[i - 1])) > 1e-6]


def _clearance(a: FloatArray, b: FloatArray) -> float:
    """Distance from the origin to the 2-D segment ab."""
    d = b - a
    n2 = float(d @ d)
    t = 0.0 if n2 < 1e-18 else min(max(-float(a @ d) / n2, 0.0), 1.0)
    return float(np.linalg.norm(a + t * d))
