"""The config YAML output of ``ahead calibrate base``: the ``calibration:`` block of ``T_base_Wr`` (the
right-handed headset world in the robot base, ``transforms.calibration_pose``). The ``--out`` YAML gets
its ``calibration:`` block replaced (or added), the rest of the file kept byte for byte, with the method,
date and residuals as comments (the block itself takes only ``translation`` and ``rotation``).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path
from typing import Final

import numpy as np
import yaml

from ahead.core.geometry import FloatArray
from ahead.errors import PerceptionError
from ahead.perception.transforms import calibration_from_pose

__all__ = ["calibration_block", "merge_calibration_block"]


# ------------------------------------------------------------------------------------- the calibration YAML

_HEADER: Final = '# headset world -> robot base, see docs/protocol.md "Frames"'


def calibration_block(t_base_wr: FloatArray, notes: Sequence[str] = ()) -> str:
    """The ``calibration:`` YAML block of T_base_Wr (translation, rotation x, y, z, w with w >= 0), with
    ``notes`` as comment lines."""
    cal = calibration_from_pose(t_base_wr)
    q = np.asarray(cal.rotation, dtype=np.float64)
    q = -q if q[3] < 0 else q
    lines = [f"calibration:             {_HEADER}"]
    lines += [f"  # {n}" for n in notes]
    lines.append("  translation: [" + ", ".join(f"{v:.6f}" for v in cal.translation) + "]")
    lines.append("  rotation: [" + ", ".join(f"{v:.9f}" for v in q) + "]")
    return "\n".join(lines) + "\n"


def merge_calibration_block(text: str | None, block: str) -> str:
    """``text`` (a YAML file, or None for a new one) with its top-level ``calibration:`` block replaced by
    ``block`` (or ``block`` appended); every other line stays as it was. Refuses a file where the block
    cannot be replaced cleanly (the parsed result is checked against the original)."""
    if text is None or not text.strip():
        return "# AHEAD config: the calibration block written by `ahead calibrate base`\n" + block
    try:
        before = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise PerceptionError(
            f"the config is not valid YAML ({exc}): fix it or write to a new --out"
        ) from exc
    if before is None:  # comments only
        before = {}
    if not isinstance(before, dict):
        raise PerceptionError("the config's top level is not a mapping: write the calibration to a new --out")
    lines = text.splitlines(keepends=True)
    starts = [i for i, line in enumerate(lines) if re.match(r"calibration\s*:", line)]
    if len(starts) > 1:
        raise PerceptionError("the config has more than one top-level `calibration:` key: remove all but one")
    if starts:
        i = starts[0]
        j = i + 1
        while j < len(lines) and (not lines[j].strip() or lines[j][0] in " \t"):
            j += 1
        while j > i + 1 and not lines[j - 1].strip():
            j -= 1
        merged = "".join([*lines[:i], block, *lines[j:]])
    else:
        merged = text + ("" if text.endswith("\n") else "\n") + block
    try:
        after = yaml.safe_load(merged)
    except yaml.YAMLError:
        after = None
    wanted = yaml.safe_load(block)["calibration"]
    rest_before = {k: v for k, v in before.items() if k != "calibration"}
    if (
        not isinstance(after, dict)
        or after.get("calibration") != wanted
        or {k: v for k, v in after.items() if k != "calibration"} != rest_before
    ):
        raise PerceptionError(
            "cannot replace the config's `calibration:` block without touching the rest (is it followed by "
            "unindented lines?): write to a new --out and copy the block by hand"
        )
    return merged


def _write_calibration(path: Path, block: str) -> None:
    text = path.read_text() if path.is_file() else None
    merged = merge_calibration_block(text, block)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(merged)
