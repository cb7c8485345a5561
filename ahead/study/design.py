"""The study's design (paper IV-B): its four conditions (B1-B4 of Table III) and its rating scales.

A light module (no imports), so that ``ahead study analyze``'s parser can offer these as defaults without
loading numpy or the simulated study. ``ahead.study.run`` holds the same conditions; a test keeps them equal.
"""

from __future__ import annotations

from typing import Final

CONDITIONS: Final = ("ui", "dwell", "nearest", "ahead")
LABELS: Final = {"ui": "UI", "dwell": "Dwell", "nearest": "Nearest", "ahead": "AHEAD"}
LIKERT_RANGE: Final = (0.0, 10.0)  # "within-subject Likert ratings (0-10)" (IV-B, User Study Results)
TLX_RANGE: Final = (0.0, 100.0)  # "NASA-TLX ratings (0-100)"
