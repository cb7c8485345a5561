"""Small pieces the synthetic-operator modules share: world axes, directions, headings, random factors.

They are kept apart so that the concept modules (``submovements``, ``grip``, ``gaze``, ``tracking``,
``plans``) can import them without importing one another.
"""

from __future__ import annotations

from typing import Final

import numpy as np

from ahead.core.geometry import FloatArray

UP: Final = np.array([0.0, 1.0, 0.0])
X_AXIS: Final = np.array([1.0, 0.0, 0.0])
Z_AXIS: Final = np.array([0.0, 0.0, 1.0])


def unit(v: FloatArray) -> FloatArray:
    out: FloatArray = v / max(float(np.linalg.norm(v)), 1e-9)
    return out


def heading(v: FloatArray) -> float:
    """Heading of a vector's horizontal part: angle from +z toward +x."""
    return float(np.arctan2(v[0], v[2]))


def wrap(a: float) -> float:
    """An angle wrapped into [-pi, pi)."""
    return float((a + np.pi) % (2 * np.pi) - np.pi)


def lognormal(rng: np.random.Generator, sd: float) -> float:
    """A mean-one log-normal factor."""
    return float(np.exp(rng.normal(-0.5 * sd * sd, sd)))


def sinusoids(
    rng: np.random.Generator, t: FloatArray, m: int, amplitude: float, f_lo: float, f_hi: float, k: int = 3
) -> FloatArray:
    """(n, m) sum of ``k`` random sinusoids per channel with RMS ~``amplitude``: slow sway and drift."""
    freq = rng.uniform(f_lo, f_hi, (k, m))
    phase = rng.uniform(0, 2 * np.pi, (k, m))
    amp = amplitude * np.sqrt(2.0 / k) * rng.uniform(0.6, 1.4, (k, m))
    out: FloatArray = np.sum(amp * np.sin(2 * np.pi * freq * t[:, None, None] + phase), axis=1)
    return out
