"""`ahead study analyze`: published Friedman and Wilcoxon examples through the CSV path, Holm by hand, the
long and wide layouts, NASA-TLX, React (CSV and the `ahead report` JSON), and every input error."""

from __future__ import annotations

import json
from itertools import product
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ahead.cli import _parser, main
from ahead.study import design
from ahead.study.analyze import (
    Options,
    analyze,
    react_from_report,
    read_react,
    read_table,
    run_analysis,
    tabulate,
)
from ahead.study.report import box_plots, friedman_table

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "docs" / "examples"


def _long(path: Path, rows: list[tuple[str, str, str, Any]]) -> Path:
    path.write_text(
        "participant,condition,measure,value\n" + "".join(f"{p},{c},{m},{v}\n" for p, c, m, v in rows)
    )
    return path


def _analyze(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(["study", "analyze", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def _measure(out: Path, name: str) -> dict[str, Any]:
    analysis = json.loads((out / "analysis.json").read_text())
    return next(m for m in analysis["measures"] if m["name"] == name)


# Sprent, P. and Smeeton, N.C., "Applied Nonparametric Statistical Methods", 3rd ed., Chapter 6, Section
# 6.3.2, as worked in scipy's tutorial "Friedman test for repeated samples" (hypothesis_friedmanchisquare):
# the pulse rates (per minute) of seven students before exercise, immediately after and 5 minutes after.
# Published: statistic 10.57142857142857, p-value 0.005063414171757498.
PULSE = {
    "before": [72, 96, 88, 92, 74, 76, 82],
    "after": [120, 120, 132, 120, 101, 96, 112],
    "five": [76, 95, 104, 96, 84, 72, 76],
}


def test_friedman_published_pulse_example_through_the_csv(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    rows = [(f"s{i + 1}", c, "pulse", v) for c, values in PULSE.items() for i, v in enumerate(values)]
    csv = _long(tmp_path / "pulse.csv", rows)
    out = tmp_path / "out"
    argv = [str(csv), "--conditions", "before,after,five", "--likert-range", "0,200", "--out", str(out)]
    code, text, err = _analyze(capsys, *argv)
    assert (code, err) == (0, "")
    f = _measure(out, "pulse")["friedman"]
    assert f["chi2"] == pytest.approx(10.57142857142857, abs=1e-14)
    assert f["p"] == pytest.approx(0.005063414171757498, abs=1e-17)
    assert (f["n"], f["k"], f["df"]) == (7, 3, 2)
    assert f["w"] == pytest.approx(f["chi2"] / (7 * (3 - 1)))
    assert "| Pulse |" in text and "10.57" in text and "0.005" in text  # Table III on the terminal


def test_holm_by_hand_on_the_pulse_posthoc_family(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rows = [(f"s{i + 1}", c, "pulse", v) for c, values in PULSE.items() for i, v in enumerate(values)]
    out = tmp_path / "out"
    argv = ["--conditions", "before,after,five", "--likert-range", "0,200", "--out", str(out)]
    assert _analyze(capsys, str(_long(tmp_path / "pulse.csv", rows)), *argv)[0] == 0
    tests = {(t["a"], t["b"]): t for t in _measure(out, "pulse")["posthoc"]}
    # All seven students are faster right after exercise than before, and than 5 minutes after: the exact
    # two-sided signed-rank p is 2 / 2**7 = 1/64 for both pairs.
    assert tests[("before", "after")]["p"] == tests[("after", "five")]["p"] == 1 / 64
    # before - five = -4, 1, -16, -4, -10, 4, 6: midranks 3, 1, 7, 3, 6, 3, 5, R+ = 1 + 3 + 5 = 9 of 28. The
    # exact p counts the 2**7 equally likely sign patterns with a rank sum as extreme (<= 9 or >= 19).
    ranks = [3, 1, 7, 3, 6, 3, 5]
    sums = [sum(r for r, s in zip(ranks, signs, strict=True) if s) for signs in product((0, 1), repeat=7)]
    p_exact = (sum(v <= 9 for v in sums) + sum(v >= 19 for v in sums)) / 2**7
    assert p_exact == 0.46875 and tests[("before", "five")]["p"] == p_exact
    assert tests[("before", "five")]["statistic"] == 9.0
    # Holm over m = 3: sorted p 1/64, 1/64, 0.46875 -> 3/64, max(3/64, 2/64) = 3/64, max(3/64, 0.46875).
    assert tests[("before", "after")]["p_holm"] == tests[("after", "five")]["p_holm"] == 3 / 64
    assert tests[("before", "five")]["p_holm"] == 0.46875
    assert _measure(out, "pulse")["differ"] == ["after > before", "after > five"]


def test_friedman_scipy_docstring_example(tmp_path: Path) -> None:
    # scipy.stats.friedmanchisquare's docstring: x = default_rng(seed=18).random((6, 10)), six samples
    # (conditions) of ten blocks; published (11.428571428571416, 0.043514520866727614).
    x = np.random.default_rng(seed=18).random((6, 10))
    names = [f"c{i + 1}" for i in range(6)]
    rows = [(f"b{j + 1}", names[i], "score", repr(float(x[i, j]))) for i in range(6) for j in range(10)]
    options = Options(conditions=tuple(names), likert_range=(0.0, 1.0))
    _, report = run_analysis(_long(tmp_path / "x.csv", rows), out=tmp_path / "out", options=options)
    f = report.analysis["measures"][0]["friedman"]
    assert f["chi2"] == pytest.approx(11.428571428571416, abs=1e-13)
    assert f["p"] == pytest.approx(0.043514520866727614, abs=1e-16)
    assert f["w"] == pytest.approx(f["chi2"] / (10 * 5))


def test_wilcoxon_scipy_docstring_example_through_posthoc(tmp_path: Path) -> None:
    # scipy.stats.wilcoxon's docstring: Darwin's cross- minus self-fertilized corn heights (Fisher 1935,
    # quoted there); published two-sided (statistic, p) = (24.0, 0.041259765625), exact.
    d = [6, 8, 14, 16, 23, 24, 28, 29, 41, -48, 49, 56, 60, -67, 75]
    rows = []
    for i, di in enumerate(d):
        rows += [(f"pair{i}", "cross", "height", 100 + di), (f"pair{i}", "self", "height", 100)]
        rows.append((f"pair{i}", "other", "height", 50 + i))
    options = Options(conditions=("cross", "self", "other"), likert_range=(0.0, 200.0))
    _, report = run_analysis(_long(tmp_path / "corn.csv", rows), out=tmp_path / "out", options=options)
    cross_self = report.analysis["measures"][0]["posthoc"][0]
    assert (cross_self["a"], cross_self["b"]) == ("cross", "self")
    assert (cross_self["statistic"], cross_self["p"]) == (24.0, 0.041259765625)


def test_long_and_wide_examples_agree_and_write_the_report(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    long_out = tmp_path / "long"
    react = str(EXAMPLES / "react.csv")
    code, text, err = _analyze(
        capsys, str(EXAMPLES / "ratings.csv"), "--react", react, "--out", str(long_out)
    )
    assert (code, err) == (0, "")
    assert "| Measure | B1 (UI) | B2 (Dwell) | B3 (Nearest) | B4 (AHEAD) | χ² | p | W | Sig. |" in text
    assert "| Raw TLX |" in text and "| React_obj [s] |" in text and "Pairs that differ" in text
    layout, cells = read_table(EXAMPLES / "ratings-wide.csv")
    wide = analyze(tabulate(cells + read_react(EXAMPLES / "react.csv"), Options()))  # no second figure
    long = json.loads((long_out / "analysis.json").read_text())
    assert (long["layout"], layout) == ("long", "wide")
    assert long["measures"] == json.loads(json.dumps(wide["measures"]))
    report = (long_out / "report.md").read_text()
    assert "## Table III" in report and "## Omnibus tests" in report and "## Post-hoc tests" in report
    assert "![Ratings per condition](boxplots.png)" in report
    assert (long_out / "boxplots.png").read_bytes()[:4] == b"\x89PNG"
    names = [m["name"] for m in long["measures"]]
    assert names[:4] == ["naturalness", "efficiency", "understanding", "trust"]
    assert names[4:] == [*design_tlx(), "tlx", "react_obj_s", "react_slot_s"]
    nat = long["measures"][0]
    assert nat["higher_is_better"] and set(nat["conditions"]) == set(design.CONDITIONS)
    assert len(nat["values"]) == 8 and nat["friedman"]["df"] == 3


def design_tlx() -> list[str]:
    return ["tlx_mental", "tlx_physical", "tlx_temporal", "tlx_performance", "tlx_effort", "tlx_frustration"]


def _cells(rows: list[tuple[str, str, str, Any]], tmp_path: Path) -> Any:
    return read_table(_long(tmp_path / "r.csv", rows))[1]


def _complete(measures: dict[str, list[float]], n: int = 3) -> list[tuple[str, str, str, Any]]:
    """n participants, each measure's value per condition shifted by the participant's index."""
    return [
        (f"p{i}", c, m, v[j] + i)
        for i in range(n)
        for m, v in measures.items()
        for j, c in enumerate(design.CONDITIONS)
    ]


def test_raw_tlx_is_the_mean_of_the_six_and_performance_can_be_reversed(tmp_path: Path) -> None:
    tlx = {m: [10.0 * (k + 1)] * 4 for k, m in enumerate(design_tlx())}  # 10, 20, ..., 60 (+ participant)
    cells = _cells(_complete(tlx), tmp_path)
    raw = {m.name: m for m in tabulate(cells, Options()).measures}["tlx"]
    assert raw.label == "Raw TLX" and not raw.higher_is_better
    assert raw.data[:, 0] == pytest.approx([35.0, 36.0, 37.0])
    flipped = {m.name: m for m in tabulate(cells, Options(tlx_performance="reversed")).measures}
    # performance 40 + i becomes 100 - (40 + i) = 60 - i: the six sum to 170 + 5 i + 60 - i
    assert flipped["tlx"].data[:, 0] == pytest.approx([(230 + 4 * i) / 6 for i in range(3)])
    assert flipped["tlx_performance"].higher_is_better


def test_precomputed_tlx_and_partial_subscales(tmp_path: Path) -> None:
    study = tabulate(_cells(_complete({"tlx": [50, 40, 30, 20]}), tmp_path), Options())
    assert [m.name for m in study.measures] == ["tlx"] and study.warnings == []
    partial = tabulate(_cells(_complete({"tlx_mental": [50, 40, 30, 20]}), tmp_path), Options())
    assert [m.name for m in partial.measures] == ["tlx_mental"]
    assert "the raw TLX is not computed" in partial.warnings[0]


def test_react_json_adapter_on_the_expected_report_shape(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # The shape `ahead report` writes (ahead/report/build.py): React pooled per participant and condition,
    # with the session's interface and intent and the trial count beside it.
    records = [
        {
            "participant": f"p{i}",
            "condition": c,
            "react_obj_s": 4.0 - j + 0.1 * i,
            "react_slot_s": 5 - j,
            "interface": "headset",
            "intent": "ahead",
            "trials": 6,
        }
        for i in range(4)
        for j, c in enumerate(design.CONDITIONS)
    ]
    report = tmp_path / "report.json"
    report.write_text(json.dumps({"version": 1, "react": records}))
    ratings = _long(tmp_path / "r.csv", _complete({"trust": [4, 5, 6, 7]}, n=4))
    out = tmp_path / "out"
    code, text, err = _analyze(capsys, str(ratings), "--react", str(report), "--out", str(out))
    assert (code, err) == (0, "")
    obj = _measure(out, "react_obj_s")
    assert obj["label"] == "React_obj [s]" and not obj["higher_is_better"]
    assert obj["conditions"]["ui"]["mean"] == pytest.approx(4.15)
    assert obj["friedman"]["w"] == pytest.approx(1.0)  # every participant ranks the conditions alike
    assert "| React_slot [s] |" in text
    cells = react_from_report({"react": [{"participant": 7, "condition": "ui", "react_obj_s": None}]})
    assert (cells[0].participant, cells[0].value, cells[0].row) == ("7", None, "report.json react[0]")


def test_react_csv_needs_every_participant(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    ratings = _long(tmp_path / "r.csv", _complete({"trust": [5, 6, 7, 8]}, n=3))
    react = tmp_path / "react.csv"
    react.write_text(
        "participant,condition,react_obj_s,react_slot_s\n"
        + "".join(f"p{i},{c},1.0,2.0\n" for i in range(2) for c in design.CONDITIONS)
    )
    code, _, err = _analyze(capsys, str(ratings), "--react", str(react), "--out", str(tmp_path / "o"))
    assert code == 2 and "missing values: p2: react_obj_s in ui, react_slot_s in ui" in err


BAD: list[tuple[str, str, list[str], list[str]]] = [
    (
        "unknown condition",
        "p1,ui,trust,5\np1,Dweel,trust,4\n",
        [],
        [
            "unknown condition 'Dweel' (r.csv line 3)",
            "the conditions are ui,dwell,nearest,ahead",
            "--conditions",
        ],
    ),
    (
        "duplicate",
        "p1,ui,trust,5\np1,UI,trust,3\n",
        [],
        ["r.csv line 3: duplicate of r.csv line 2", "keep one"],
    ),
    ("non-numeric", "p1,ui,trust,five\n", [], ["r.csv line 2, column value: 'five' is not a number"]),
    (
        "out of range",
        "p1,ui,trust,11\n",
        [],
        ["line 2, column value: trust = 11 is outside the Likert range 0-10"],
    ),
    (
        "narrower range",
        "p1,ui,trust,0\n",
        ["--likert-range", "1,7"],
        ["trust = 0 is outside the Likert range 1-7"],
    ),
    ("TLX range", "p1,ui,tlx_effort,120\n", [], ["tlx_effort = 120 is outside the NASA-TLX range 0-100"]),
    ("TLX typo", "p1,ui,tlx_mentl,20\n", [], ["unknown NASA-TLX subscale 'tlx_mentl'", "tlx_mental,"]),
    (
        "both TLX",
        "p1,ui,tlx,20\np1,ui,tlx_mental,20\n",
        [],
        ["both NASA-TLX subscales and a precomputed tlx"],
    ),
    ("negative React", "p1,ui,react_obj_s,-1\n", [], ["React -1 s is negative"]),
    (
        "lower-better typo",
        "p1,ui,trust,5\n",
        ["--lower-better", "trsut"],
        ["--lower-better trsut: no such measure"],
    ),
]


def _study_rows(extra: str) -> str:
    """Two complete participants of trust, then the rows under test."""
    rows = "".join(f"q{i},{c},trust,{j + i}\n" for i in range(2) for j, c in enumerate(design.CONDITIONS))
    return extra + rows


@pytest.mark.parametrize(("case", "rows", "flags", "expected"), BAD, ids=[b[0] for b in BAD])
def test_errors_name_the_row_and_the_fix(
    case: str,
    rows: str,
    flags: list[str],
    expected: list[str],
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    csv = tmp_path / "r.csv"
    csv.write_text("participant,condition,measure,value\n" + _study_rows(rows))
    code, out, err = _analyze(capsys, str(csv), *flags, "--out", str(tmp_path / "out"))
    assert code == 2 and out == "", case
    assert err.startswith("ahead study: error: ") and err.count("\n") == 1, err
    for text in expected:
        assert text in err, (case, err)
    assert not (tmp_path / "out").exists()


def test_missing_cells_and_unbalanced_design_name_the_participants(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    rows = "participant,condition,trust,usability\n"
    rows += "".join(f"p{i},{c},{j},{j + 1}\n" for i in range(3) for j, c in enumerate(design.CONDITIONS))
    rows += "p3,ui,5,\np3,dwell,5,5\np3,nearest,5,5\np3,ahead,5,5\n"  # an empty usability in ui
    rows += "p4,ui,2,2\np4,dwell,3,3\n"  # never ran nearest and ahead
    csv = tmp_path / "wide.csv"
    csv.write_text(rows)
    code, _, err = _analyze(capsys, str(csv), "--out", str(tmp_path / "out"))
    assert code == 2 and err.count("\n") == 1
    assert "unbalanced design: p4 has no rows for nearest, ahead" in err
    assert "missing values: p3: usability in ui (empty in wide.csv line 14)" in err
    assert "--drop-incomplete to leave out p3, p4" in err
    code, text, err = _analyze(capsys, str(csv), "--drop-incomplete", "--out", str(tmp_path / "out"))
    assert code == 0 and text.startswith("3 participants x 4 conditions")
    assert err.startswith("warning: --drop-incomplete: left out 2 participant(s) with missing data: p3: ")
    analysis = json.loads((tmp_path / "out" / "analysis.json").read_text())
    assert analysis["participants"] == ["p0", "p1", "p2"] and set(analysis["dropped"]) == {"p3", "p4"}
    assert (
        "Left out (`--drop-incomplete`): p3: usability in ui" in (tmp_path / "out" / "report.md").read_text()
    )


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("", "is empty"),
        ("participant,measure,value\np1,trust,5\n", "no condition column"),
        ("participant,condition,measure,value,note\np1,ui,trust,5,x\n", "exactly the columns"),
        ("participant,condition,measure,value\np1,ui,trust\n", "line 2: 3 cells for the header's 4 columns"),
        ("participant,condition,trust,trust\np1,ui,5,5\n", "'trust' is named twice"),
        ("participant,condition,measure,value\n,ui,trust,5\n", "line 2, column participant: empty"),
        ("participant,condition\np1,ui\n", "no measure columns"),
    ],
)
def test_malformed_csvs(text: str, expected: str, tmp_path: Path) -> None:
    from ahead.errors import StudyDataError

    csv = tmp_path / "r.csv"
    csv.write_text(text)
    with pytest.raises(StudyDataError, match=expected):
        read_table(csv)


def test_condition_count_and_missing_condition(tmp_path: Path) -> None:
    from ahead.errors import StudyDataError

    cells = _cells(_complete({"trust": [1, 2, 3, 4]}), tmp_path)
    with pytest.raises(StudyDataError, match="at least 3 conditions"):
        tabulate(cells, Options(conditions=("ui", "dwell")))
    with pytest.raises(StudyDataError, match="condition extra has no rows"):
        tabulate(cells, Options(conditions=(*design.CONDITIONS, "extra")))


def test_cli_keeps_the_bare_simulated_study_and_adds_analyze() -> None:
    args = _parser().parse_args(["study", "--participants", "15", "--trials", "6", "--jobs", "2"])
    assert args.func.__name__ == "_study" and args.study_command is None
    assert (args.participants, args.out) == (15, Path("bench/results/study"))
    args = _parser().parse_args(
        ["study", "analyze", "r.csv", "--conditions", "a,b,c", "--likert-range", "1,7"]
    )
    assert args.func.__name__ == "_analyze" and args.study_command == "analyze"
    assert (args.csv, args.conditions, args.likert_range, args.out) == (
        Path("r.csv"),
        ("a", "b", "c"),
        (1.0, 7.0),
        None,
    )
    assert "ahead study --participants 15" in (ROOT / "Makefile").read_text()


def test_design_matches_the_simulated_study() -> None:
    from ahead.study import run

    assert design.CONDITIONS == run.CONDITIONS and design.LABELS == run.LABELS


def test_default_out_is_next_to_the_csv(tmp_path: Path) -> None:
    csv = _long(tmp_path / "ratings.csv", _complete({"trust": [1, 2, 3, 4]}))
    _, report = run_analysis(csv)
    assert report.path == tmp_path / "ratings-analysis" / "report.md"


def test_box_plot_grid_and_friedman_table(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    measures = {f"m{i} [s]": rng.normal(size=(6, 3)) for i in range(3)}
    out = box_plots(measures, ["A", "B", "C"], tmp_path / "grid.png", columns=2, title="grid")
    assert out.read_bytes()[:4] == b"\x89PNG"
    lines = friedman_table(measures, ["A", "B", "C"]).strip().splitlines()
    assert lines[0] == "| Measure | N | k | df | χ² | p | W | Sig. |" and len(lines) == 5
    assert lines[2].startswith("| m0 [s] | 6 | 3 | 2 |")
