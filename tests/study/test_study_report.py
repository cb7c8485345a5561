"""Table III markdown shape and bolding, the post-hoc section, and the box-plot PNG."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ahead.study.report import box_plots, posthoc_table, react_table

CONDITIONS = ["UI", "Dwell", "Nearest", "AHEAD"]


def _measures() -> dict[str, np.ndarray]:
    rng = np.random.default_rng(0)
    strong = rng.normal(size=(12, 4)) * 0.3 + np.array([4.0, 3.2, 3.0, 1.5])
    null = rng.normal(size=(12, 4)) + 10.0
    return {"React_obj [s]": strong, "React_slot [s]": null}


def _cells(line: str) -> list[str]:
    assert line.startswith("|") and line.endswith("|")
    return [c.strip() for c in line[1:-1].split("|")]


def test_react_table_shape_bold_and_sig() -> None:
    measures = _measures()
    lines = react_table(measures, CONDITIONS).strip().splitlines()
    assert len(lines) == 2 + len(measures)
    rows = [_cells(line) for line in lines]
    n_cols = 1 + len(CONDITIONS) + 4
    assert all(len(r) == n_cols for r in rows)
    assert rows[0] == [
        "Measure",
        "B1 (UI)",
        "B2 (Dwell)",
        "B3 (Nearest)",
        "B4 (AHEAD)",
        "χ²",
        "p",
        "W",
        "Sig.",
    ]
    assert all(c.strip(":") == "---" for c in rows[1])
    for row, data in zip(rows[2:], measures.values(), strict=True):
        bold = [i for i, c in enumerate(row[1:5]) if c.startswith("**") and c.endswith("**")]
        assert bold == [int(np.argmin(data.mean(axis=0)))]
        mean, sd = row[1 + bold[0]].strip("*").split("±")
        assert float(mean) == pytest.approx(data[:, bold[0]].mean(), abs=0.005)
        assert float(sd) == pytest.approx(data[:, bold[0]].std(ddof=1), abs=0.005)
    react_obj, react_slot = rows[2], rows[3]
    assert react_obj[0] == "React_obj [s]" and react_obj[-1] == "✓"
    assert "e-" in react_obj[6]  # p < 1e-3 in scientific notation
    assert react_slot[-1] == "–" and float(react_slot[6]) >= 0.05
    assert 0.0 <= float(react_obj[7]) <= 1.0


def test_react_table_higher_is_better_and_shape_check() -> None:
    data = np.array([[0.9, 0.8, 0.7], [0.95, 0.85, 0.6], [0.9, 0.7, 0.65]])
    row = _cells(
        react_table({"Success [%]": data}, ["A", "B", "C"], higher_is_better={"Success [%]"}).splitlines()[2]
    )
    assert row[1].startswith("**") and not row[3].startswith("**")
    with pytest.raises(ValueError, match="expected"):
        react_table({"x": data}, CONDITIONS)


def test_posthoc_table_lists_significant_measures_only() -> None:
    text = posthoc_table(_measures(), CONDITIONS)
    assert "React_obj [s]" in text and "React_slot [s]" not in text
    assert "UI vs AHEAD" in text and "p (Holm)" in text
    pair_rows = [line for line in text.splitlines() if " vs " in line]
    assert len(pair_rows) == 6 and all(len(_cells(r)) == 6 for r in pair_rows)
    assert "no post-hoc" in posthoc_table({"React_slot [s]": _measures()["React_slot [s]"]}, CONDITIONS)


def test_box_plots_writes_png(tmp_path: Path) -> None:
    paper = {"React_obj [s]": [4.1, 3.3, 3.1, 1.4]}
    out = box_plots(_measures(), CONDITIONS, tmp_path / "fig" / "study.png", paper=paper)
    assert out == tmp_path / "fig" / "study.png"
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000
    with pytest.raises(ValueError, match="paper means"):
        box_plots(_measures(), CONDITIONS, tmp_path / "bad.png", paper={"React_obj [s]": [1.0, 2.0]})


def test_wrong_commits_are_counted_per_commit_and_per_trial() -> None:
    """Issue 22 counts trials with at least one wrong commit; the paper's table counts commits."""
    from ahead.study.command import summarise
    from ahead.study.run import CONDITIONS as KEYS

    def trial(co: list[str], cs: list[str]) -> dict[str, object]:
        return {
            "object_id": "o1",
            "slot_id": "s1",
            "commits_obj": co,
            "commits_slot": cs,
            "react_obj": 0.3,
            "react_slot": 0.4,
            "success": True,
        }

    ahead = [trial(["o2", "o1"], ["s2", "s3", "s1"]), trial(["o1"], ["s1"]), trial([], [])]
    other = [trial(["o1"], ["s1"])]
    rows = [
        {"participant": who, "condition": c, "completion_s": 10.0, "trials": ahead if c == "ahead" else other}
        for who in ("p1", "p2")
        for c in KEYS
    ]
    s = summarise({"participants": ["p1", "p2"], "conditions": rows})["conditions"]["ahead"]
    assert (s["commits"], s["wrong_commits"]) == (14, 6)  # two participants of 7 commits, 3 wrong
    assert (s["trials"], s["wrong_commit_trials"]) == (6, 2)
    assert s["wrong_commit_trial_rate"] == pytest.approx(2 / 6)
