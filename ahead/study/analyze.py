"""``ahead study analyze``: the statistics of a real user study, from its ratings CSV (and React).

The study is the paper's (IV-B): within-subject, every participant rates every condition. The ratings CSV
comes in one of two layouts, told apart by its header:

* long: ``participant,condition,measure,value``, one row per participant x condition x measure;
* wide: ``participant,condition,<measure>,<measure>,...``, one row per participant x condition.

A measure is a Likert scale by any name (``naturalness``, ``trust``, ...), a NASA-TLX subscale
(``tlx_mental``, ``tlx_physical``, ``tlx_temporal``, ``tlx_performance``, ``tlx_effort``,
``tlx_frustration``: the raw TLX is computed as their mean) or a precomputed raw ``tlx``, or a React time
in seconds (``react_obj_s``, ``react_slot_s``), which can also come from ``--react`` (a CSV of those two
columns, or the JSON of ``ahead report``). An empty cell is a missing value.

Every measure gets mean ± SD per condition, Friedman's test with Kendall's W, and Holm-corrected Wilcoxon
signed-rank tests between all pairs of conditions (ahead.study.stats); the report reuses the simulated
study's Table III and plots (ahead.study.report). Reading is strict: anything Friedman cannot use (an
unknown condition, a duplicate, a value out of range, a participant missing a condition) is a
StudyDataError naming the row, the column and the fix.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass, field, replace
from itertools import combinations
from pathlib import Path
from typing import Any, Final, Literal

import numpy as np

from ahead.errors import StudyDataError
from ahead.study.design import CONDITIONS, LABELS, LIKERT_RANGE, TLX_RANGE
from ahead.study.report import box_plots, friedman_table, posthoc_table, react_table
from ahead.study.stats import PairTest, describe, friedman, posthoc_wilcoxon

KEYS: Final = ("participant", "condition")
LONG: Final = (*KEYS, "measure", "value")
TLX: Final = "tlx"
TLX_SUBSCALES: Final = (
    "tlx_mental",
    "tlx_physical",
    "tlx_temporal",
    "tlx_performance",
    "tlx_effort",
    "tlx_frustration",
)
REACT: Final = {"react_obj_s": "React_obj [s]", "react_slot_s": "React_slot [s]"}
LISTED: Final = 5  # an error names this many participants, then counts the rest

Kind = Literal["likert", "tlx", "react"]


@dataclass(frozen=True)
class Cell:
    """One value of the study: a participant's rating (or React) of one measure in one condition."""

    participant: str
    condition: str
    measure: str
    value: float | None  # None: an empty cell, a missing value
    row: str  # where it came from, for messages: "ratings.csv line 7", "report.json react[3]"
    column: str

    @property
    def where(self) -> str:
        return f"{self.row}, column {self.column}"


@dataclass(frozen=True)
class Options:
    """How to read the study: its conditions in Table III's order (B1, B2, ...), the rating scales' ranges,
    which Likert scales are better low (for bolding), and whether incomplete participants are left out."""

    conditions: tuple[str, ...] = CONDITIONS
    likert_range: tuple[float, float] = LIKERT_RANGE
    tlx_range: tuple[float, float] = TLX_RANGE
    # standard: NASA-TLX's performance runs from 0 = perfect to 100 = failure, like the other five
    # subscales; reversed: 100 = perfect (how the paper reports it), flipped before the raw-TLX mean.
    tlx_performance: Literal["standard", "reversed"] = "standard"
    lower_better: frozenset[str] = frozenset()
    drop_incomplete: bool = False


@dataclass(frozen=True)
class Measure:
    name: str  # as in the CSV (lower case)
    label: str  # Table III's row
    kind: Kind
    higher_is_better: bool
    data: np.ndarray  # (N participants x k conditions), columns in Options.conditions order


@dataclass(frozen=True)
class Study:
    participants: list[str]
    conditions: tuple[str, ...]
    labels: list[str]  # display names of the conditions
    measures: list[Measure]
    dropped: dict[str, str] = field(default_factory=dict)  # participant -> what was missing
    warnings: list[str] = field(default_factory=list)


def kind_of(measure: str) -> Kind:
    if measure in REACT:
        return "react"
    return "tlx" if measure == TLX or measure.startswith("tlx_") else "likert"


def label_of(measure: str) -> str:
    if measure in REACT:
        return REACT[measure]
    if measure == TLX:
        return "Raw TLX"
    if measure.startswith("tlx_"):
        return "TLX " + measure.removeprefix("tlx_")
    text = measure.replace("_", " ")
    return text[:1].upper() + text[1:]


# --- reading ------------------------------------------------------------------------------------------


def _read_text(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8-sig")  # a spreadsheet's BOM is not part of the header
    except FileNotFoundError:
        raise StudyDataError(f"{path} does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise StudyDataError(f"{path}: cannot read it as UTF-8 text ({exc})") from None


def _number(text: str, where: str) -> float | None:
    text = text.strip()
    if not text:
        return None
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise StudyDataError(
            f"{where}: {text!r} is not a number; write a value such as 5 or 5.5 (leave it empty if missing)"
        )
    return value


def read_table(path: Path) -> tuple[str, list[Cell]]:
    """The cells of a long or wide CSV (see the module docstring), and which layout it was."""
    reader = csv.reader(io.StringIO(_read_text(path), newline=""))
    try:
        rows = [(reader.line_num, [c.strip() for c in row]) for row in reader]
    except csv.Error as exc:
        raise StudyDataError(f"{path.name} line {reader.line_num}: not a CSV row ({exc})") from None
    rows = [(line, row) for line, row in rows if any(row)]  # blank lines are no rows
    if not rows:
        raise StudyDataError(f"{path} is empty: it needs a header (participant,condition,measure,value)")
    line, header = rows[0]
    header = [h.lower() for h in header]
    if "" in header:
        raise StudyDataError(
            f"{path.name} line {line}: column {header.index('') + 1} has no name in the header"
        )
    twice = sorted({h for h in header if header.count(h) > 1})
    if twice:
        raise StudyDataError(f"{path.name} line {line}: column {twice[0]!r} is named twice in the header")
    lacking = [k for k in KEYS if k not in header]
    if lacking:
        raise StudyDataError(
            f"{path.name} line {line}: no {' or '.join(lacking)} column; the header is "
            "participant,condition,measure,value (long) or participant,condition,<measure>,... (wide)"
        )
    layout = "long" if {"measure", "value"} & set(header) else "wide"
    if layout == "long" and sorted(header) != sorted(LONG):
        odd = [h for h in header if h not in LONG] or [f"no {h}" for h in LONG if h not in header]
        raise StudyDataError(
            f"{path.name} line {line}: the long layout has exactly the columns {','.join(LONG)} "
            f"({', '.join(odd)}); for one column a measure, write participant,condition,<measure>,..."
        )
    if layout == "wide" and len(header) == len(KEYS):
        raise StudyDataError(f"{path.name} line {line}: no measure columns after participant,condition")
    at = {h: i for i, h in enumerate(header)}
    cells: list[Cell] = []
    for line, row in rows[1:]:
        where = f"{path.name} line {line}"
        if len(row) != len(header):
            raise StudyDataError(
                f"{where}: {len(row)} cells for the header's {len(header)} columns; give each row one cell "
                "a column (an empty cell for a missing value)"
            )
        for key in KEYS:
            if not row[at[key]]:
                raise StudyDataError(f"{where}, column {key}: empty; every row names its {key}")
        who, condition = row[at["participant"]], row[at["condition"]]
        if layout == "long":
            measure = row[at["measure"]].lower()
            if not measure:
                raise StudyDataError(f"{where}, column measure: empty; name the measure, e.g. trust")
            value = _number(row[at["value"]], f"{where}, column value")
            cells.append(Cell(who, condition, measure, value, where, "value"))
        else:
            for name in (h for h in header if h not in KEYS):
                cells.append(
                    Cell(who, condition, name, _number(row[at[name]], f"{where}, column {name}"), where, name)
                )
    if not cells:
        raise StudyDataError(f"{path.name}: a header but no data rows")
    return layout, cells


def react_from_report(doc: Any, source: str = "report.json") -> list[Cell]:
    """React per participant and condition from the JSON of ``ahead report``.

    The shape this adapter reads (the report pools each participant's trials per condition; other keys, in
    the document and in the records, e.g. trial counts, are ignored; a null React is a missing value)::

        {"react": [{"participant": "p01", "condition": "ahead", "react_obj_s": 0.91, "react_slot_s": 0.78},
                   ...]}
    """
    records = doc.get("react") if isinstance(doc, dict) else None
    if not isinstance(records, list):
        raise StudyDataError(
            f'{source}: no "react" list of {{participant, condition, react_obj_s, react_slot_s}} records; '
            "is it the JSON of `ahead report`? (or pass --react react.csv)"
        )
    cells: list[Cell] = []
    for i, record in enumerate(records):
        row = f"{source} react[{i}]"
        if not isinstance(record, dict):
            raise StudyDataError(f"{row}: not a {{participant, condition, react_obj_s, react_slot_s}} object")
        keys: list[str] = []
        for key in KEYS:
            value = record.get(key)
            if isinstance(value, bool) or not isinstance(value, str | int) or not str(value).strip():
                raise StudyDataError(f"{row}, {key}: {value!r}; every record names its {key}")
            keys.append(str(value).strip())
        measures = [m for m in REACT if m in record]
        if not measures:
            raise StudyDataError(f"{row}: neither react_obj_s nor react_slot_s")
        for m in measures:
            v = record[m]
            if v is not None and (
                isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v)
            ):
                raise StudyDataError(f"{row}, column {m}: {v!r} is not a time in seconds (null if missing)")
            cells.append(Cell(keys[0], keys[1], m, None if v is None else float(v), row, m))
    return cells


def read_react(path: Path) -> list[Cell]:
    """React from ``--react``: the JSON of ``ahead report``, or a CSV participant,condition,react_obj_s,..."""
    if path.suffix.lower() == ".json":
        try:
            doc = json.loads(_read_text(path))
        except json.JSONDecodeError as exc:
            raise StudyDataError(f"{path}: not valid JSON ({exc})") from None
        cells = react_from_report(doc, path.name)
    elif path.suffix.lower() == ".csv":
        cells = read_table(path)[1]
    else:
        raise StudyDataError(
            f"--react {path}: give the JSON of `ahead report` (.json) or a CSV "
            "participant,condition,react_obj_s,react_slot_s (.csv)"
        )
    other = [c for c in cells if c.measure not in REACT]
    if other:
        raise StudyDataError(
            f"{other[0].where}: {other[0].measure!r} is not a React measure; the React file holds "
            "react_obj_s and react_slot_s (ratings go into the ratings CSV)"
        )
    return cells


# --- checking and tabulating --------------------------------------------------------------------------


def _some(items: Sequence[str], sep: str = "; ") -> str:
    """The first few items, then how many more."""
    more = len(items) - LISTED
    return sep.join(items[:LISTED]) + (f" and {more} more" if more > 0 else "")


def _conditions(cells: Iterable[Cell], conditions: Sequence[str]) -> list[Cell]:
    """The cells with their condition spelled as in ``conditions`` (matched regardless of case)."""
    by_name = {c.lower(): c for c in conditions}
    unknown: dict[str, Cell] = {}
    out: list[Cell] = []
    for cell in cells:
        name = by_name.get(cell.condition.lower())
        if name is None:
            unknown.setdefault(cell.condition, cell)
        else:
            out.append(replace(cell, condition=name))
    if unknown:
        named = [f"{name!r} ({cell.row})" for name, cell in unknown.items()]
        raise StudyDataError(
            f"unknown condition {_some(named)}; the conditions are {','.join(conditions)}: "
            "fix the name, or pass --conditions with yours in Table III's order"
        )
    return out


def _check_measures(cells: Sequence[Cell], options: Options) -> list[str]:
    """Unknown TLX subscales, both TLX forms, ranges; returns warnings (an incomplete set of subscales)."""
    names = list(dict.fromkeys(c.measure for c in cells))
    for cell in cells:
        if cell.measure.startswith("tlx_") and cell.measure not in TLX_SUBSCALES:
            raise StudyDataError(
                f"{cell.where}: unknown NASA-TLX subscale {cell.measure!r}; the six are "
                f"{','.join(TLX_SUBSCALES)} (or give the raw TLX as tlx)"
            )
    subscales = [m for m in TLX_SUBSCALES if m in names]
    if subscales and TLX in names:
        raise StudyDataError(
            "both NASA-TLX subscales and a precomputed tlx: the raw TLX is computed from the six "
            "subscales, so leave out the tlx measure (or the subscales)"
        )
    warnings = []
    if subscales and len(subscales) < len(TLX_SUBSCALES):
        missing = [m for m in TLX_SUBSCALES if m not in subscales]
        warnings.append(
            f"NASA-TLX: {len(subscales)} of the six subscales (no {', '.join(missing)}): each is analysed, "
            "the raw TLX is not computed"
        )
    for name in sorted(options.lower_better):
        if name not in names:
            raise StudyDataError(f"--lower-better {name}: no such measure (the measures: {', '.join(names)})")
    ranges = {"likert": (*options.likert_range, "--likert-range"), "tlx": (*options.tlx_range, "--tlx-range")}
    for cell in cells:
        if cell.value is None:
            continue
        kind = kind_of(cell.measure)
        if kind == "react":
            if cell.value < 0:
                raise StudyDataError(
                    f"{cell.where}: React {cell.value:g} s is negative; it is a time in seconds"
                )
            continue
        lo, hi, flag = ranges[kind]
        if not lo <= cell.value <= hi:
            scale = "Likert" if kind == "likert" else "NASA-TLX"
            raise StudyDataError(
                f"{cell.where}: {cell.measure} = {cell.value:g} is outside the {scale} range {lo:g}-{hi:g}; "
                f"fix the value, or pass {flag} LO,HI for your scale"
            )
    return warnings


def _missing(
    cells: Mapping[tuple[str, str, str], Cell],
    participants: Sequence[str],
    conditions: Sequence[str],
    measures: Sequence[str],
) -> tuple[dict[str, list[str]], dict[str, list[str]]]:
    """Per participant: the conditions with no row at all, and the measure-in-condition values missing."""
    seen = {(p, c) for p, c, _ in cells}
    lacking: dict[str, list[str]] = {}
    holes: dict[str, list[str]] = {}
    for p in participants:
        absent = [c for c in conditions if (p, c) not in seen]
        if absent:
            lacking[p] = absent
        for c in (c for c in conditions if c not in absent):
            for m in measures:
                cell = cells.get((p, c, m))
                if cell is None:
                    holes.setdefault(p, []).append(f"{m} in {c}")
                elif cell.value is None:
                    holes.setdefault(p, []).append(f"{m} in {c} (empty in {cell.row})")
    return lacking, holes


def tabulate(cells: Sequence[Cell], options: Options) -> Study:
    """Check the cells and arrange them into one (participants x conditions) array per measure."""
    conditions = options.conditions
    if len(conditions) < 3:
        raise StudyDataError(
            f"--conditions: Friedman's test needs at least 3 conditions, got {len(conditions)}"
        )
    cells = _conditions(cells, conditions)
    first: dict[tuple[str, str, str], Cell] = {}
    for cell in cells:
        key = (cell.participant, cell.condition, cell.measure)
        if key in first:
            raise StudyDataError(
                f"{cell.row}: duplicate of {first[key].row} (participant {key[0]}, condition {key[1]}, "
                f"measure {key[2]}); keep one of the two"
            )
        first[key] = cell
    warnings = _check_measures(cells, options)
    used = {c.condition for c in cells}
    unused = [c for c in conditions if c not in used]
    if unused:
        raise StudyDataError(
            f"condition {', '.join(unused)} has no rows; pass --conditions with the conditions you ran "
            f"(now {','.join(conditions)})"
        )
    participants = list(dict.fromkeys(c.participant for c in cells))
    names = list(dict.fromkeys(c.measure for c in cells))
    lacking, holes = _missing(first, participants, conditions, names)
    incomplete = [p for p in participants if p in lacking or p in holes]
    dropped: dict[str, str] = {}
    if incomplete:
        parts = []
        if lacking:
            parts.append(
                "unbalanced design: "
                + _some([f"{p} has no rows for {', '.join(cs)}" for p, cs in lacking.items()])
            )
        if holes:
            parts.append("missing values: " + _some([f"{p}: {', '.join(h)}" for p, h in holes.items()]))
        if not options.drop_incomplete:
            raise StudyDataError(
                "; ".join(parts) + ". Friedman's test needs every participant's value in every condition: "
                f"add them, or pass --drop-incomplete to leave out {_some(incomplete, ', ')}"
            )
        for p in incomplete:
            what = ([f"no rows for {', '.join(lacking[p])}"] if p in lacking else []) + holes.get(p, [])
            dropped[p] = ", ".join(what)
        warnings.append(
            f"--drop-incomplete: left out {len(incomplete)} participant(s) with missing data: "
            + _some([f"{p}: {what}" for p, what in dropped.items()])
        )
        participants = [p for p in participants if p not in dropped]
        if len(participants) < 2:
            raise StudyDataError(
                f"only {len(participants)} participant(s) with complete data; Friedman's test needs 2 or more"
            )
    arrays = {
        m: np.array([[first[(p, c, m)].value for c in conditions] for p in participants], dtype=float)
        for m in names
    }
    if all(m in arrays for m in TLX_SUBSCALES):
        lo, hi = options.tlx_range
        subscales = [arrays[m] for m in TLX_SUBSCALES]
        if options.tlx_performance == "reversed":
            subscales[TLX_SUBSCALES.index("tlx_performance")] = lo + hi - arrays["tlx_performance"]
        arrays[TLX] = np.mean(subscales, axis=0)
    order = [m for m in names if kind_of(m) == "likert"]
    order += [m for m in (*TLX_SUBSCALES, TLX) if m in arrays]
    order += [m for m in REACT if m in arrays]

    def better_high(m: str) -> bool:
        if kind_of(m) == "likert":
            return m not in options.lower_better
        return m == "tlx_performance" and options.tlx_performance == "reversed"

    measures = [Measure(m, label_of(m), kind_of(m), better_high(m), arrays[m]) for m in order]
    labels = [LABELS.get(c.lower(), c) for c in conditions]
    return Study(participants, conditions, labels, measures, dropped, warnings)


# --- statistics and report ----------------------------------------------------------------------------


def _higher(test: PairTest, a_minus_b: np.ndarray) -> str:
    """``"A > B"``: which of a pair has the higher values (the median of the differences, else their mean)."""
    sign = np.sign(test.median_diff) or np.sign(np.mean(a_minus_b))
    return f"{test.a} > {test.b}" if sign > 0 else f"{test.b} > {test.a}"


def analyze(study: Study) -> dict[str, Any]:
    """Every measure's description, omnibus test and post-hoc tests, as ``analysis.json`` holds them.

    Post-hoc tests are computed for every measure; ``differ`` lists the pairs that differ (Holm-corrected
    p < 0.05) only where the omnibus test is significant, as the paper reports them.
    """
    measures = []
    for m in study.measures:
        f = friedman(m.data)
        tests = posthoc_wilcoxon(m.data, study.labels)
        pairs = combinations(range(len(study.labels)), 2)  # posthoc_wilcoxon's order
        differ = [
            _higher(t, m.data[:, i] - m.data[:, j])
            for t, (i, j) in zip(tests, pairs, strict=True)
            if f.significant and t.significant
        ]
        measures.append(
            {
                "name": m.name,
                "label": m.label,
                "kind": m.kind,
                "higher_is_better": m.higher_is_better,
                "conditions": {
                    c: dict(zip(("mean", "sd"), describe(m.data[:, j]), strict=True))
                    for j, c in enumerate(study.conditions)
                },
                "friedman": {**asdict(f), "df": f.k - 1},
                "posthoc": [asdict(t) for t in tests],
                "differ": differ,
                "values": {
                    p: dict(zip(study.conditions, row, strict=True))
                    for p, row in zip(study.participants, m.data.tolist(), strict=True)
                },
            }
        )
    return {
        "participants": study.participants,
        "dropped": study.dropped,
        "conditions": [
            {"name": c, "label": lab} for c, lab in zip(study.conditions, study.labels, strict=True)
        ],
        "alpha": 0.05,
        "measures": measures,
        "warnings": study.warnings,
    }


@dataclass(frozen=True)
class Report:
    table: str  # Table III, markdown (what the terminal shows)
    differ: list[str]  # one line per measure with an omnibus effect: the pairs that differ
    path: Path  # report.md
    analysis: dict[str, Any]


def write_report(
    study: Study, out: Path, *, sources: Sequence[Path], options: Options, layout: str = "long"
) -> Report:
    """Write ``report.md`` (Table III, omnibus and post-hoc tests), ``analysis.json`` and ``boxplots.png``."""
    out.mkdir(parents=True, exist_ok=True)
    analysis = analyze(study)
    analysis["sources"] = [str(s) for s in sources]
    analysis["layout"] = layout
    analysis["options"] = {
        "likert_range": list(options.likert_range),
        "tlx_range": list(options.tlx_range),
        "tlx_performance": options.tlx_performance,
        "lower_better": sorted(options.lower_better),
    }
    data = {m.label: m.data for m in study.measures}
    best_high = {m.label for m in study.measures if m.higher_is_better}
    table = react_table(data, study.labels, higher_is_better=best_high)
    plot = box_plots(
        data,
        study.labels,
        out / "boxplots.png",
        columns=4,
        title="User study: per-participant values by condition",
    )
    differ = [
        f"{m['label']}: " + (", ".join(m["differ"]) or "no pair survives Holm's correction")
        for m in analysis["measures"]
        if m["friedman"]["significant"]
    ]
    n, k = len(study.participants), len(study.conditions)
    blocks = ", ".join(f"B{j + 1} = {name}" for j, name in enumerate(study.labels))
    (llo, lhi), (tlo, thi) = options.likert_range, options.tlx_range
    reversed_note = f" (performance reversed: {thi:g} = perfect, flipped for the raw TLX)"
    scales = f"Likert range {llo:g}-{lhi:g}, NASA-TLX {tlo:g}-{thi:g}" + (
        reversed_note if options.tlx_performance == "reversed" else ""
    )
    files = ", ".join(f"`{s.name}`" for s in sources)
    lines = [
        "# User study: ratings by condition (paper IV-B, Table III)",
        "",
        f"{n} participants x {k} conditions ({blocks}), within-subject; from {files} ({layout} layout, "
        f"`ahead study analyze`). {scales}.",
        "",
    ]
    if study.dropped:
        lines += [
            f"Left out (`--drop-incomplete`): {'; '.join(f'{p}: {w}' for p, w in study.dropped.items())}.",
            "",
        ]
    lines += [
        "## Table III: mean ± SD per condition, Friedman test",
        "",
        table,
        "Bold: the best mean (the highest rating, the lowest NASA-TLX demand and React time). χ²: Friedman's "
        f"statistic with {k - 1} degrees of freedom (tie-corrected), W Kendall's W = χ² / (N (k - 1)), "
        "Sig. at alpha = 0.05.",
        "",
        "## Omnibus tests",
        "",
        friedman_table(data, study.labels),
        "## Pairs that differ (Wilcoxon signed-rank, Holm-corrected, where the omnibus test is significant)",
        "",
        *([f"- {line}" for line in differ] or ["No measure has a significant omnibus effect."]),
        "",
        "`A > B`: A's values are higher (the median of the paired differences, or their mean where that "
        "median is 0).",
        "",
        "## Post-hoc tests",
        "",
        posthoc_table(data, study.labels),
        f"![Ratings per condition]({plot.name})",
        "",
    ]
    if study.warnings:
        lines += ["## Warnings", "", *[f"- {w}" for w in study.warnings], ""]
    path = out / "report.md"
    path.write_text("\n".join(lines))
    (out / "analysis.json").write_text(json.dumps(analysis, indent=1))
    return Report(table, differ, path, analysis)


def default_out(csv_path: Path) -> Path:
    """Next to the CSV: ``ratings.csv`` -> ``ratings-analysis/``."""
    return csv_path.with_name(f"{csv_path.stem}-analysis")


def run_analysis(
    ratings: Path, *, react: Path | None = None, out: Path | None = None, options: Options | None = None
) -> tuple[Study, Report]:
    """Read, check, test and report; the whole ``ahead study analyze``."""
    options = options or Options()
    layout, cells = read_table(ratings)
    if react is not None:
        cells += read_react(react)
    study = tabulate(cells, options)
    sources = [ratings] if react is None else [ratings, react]
    return study, write_report(
        study, out or default_out(ratings), sources=sources, options=options, layout=layout
    )
