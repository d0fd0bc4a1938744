"""Tab-separated sheets checked against a JSON schema: the mode sheet and the recording sheet.

A sheet has a header line naming its columns (in any order) and one row per item; blank lines and lines
starting with ``#`` are skipped. :func:`read_sheet` checks it against the schema of one row and names the
row, the line and the column of any problem. Columns whose schema type is a number are read as numbers
(finite ones), the others as text; an empty cell is an error in a required column and absent otherwise.
"""

from __future__ import annotations

import csv
import math
import re
from pathlib import Path

import jsonschema

from squeal_delay.io import decode_utf8, input_file_problem

__all__ = ["MAX_SHEET_ROWS", "MAX_SHEET_BYTES", "read_sheet"]

#: The most rows a sheet may hold.
MAX_SHEET_ROWS = 1_000_000

#: The largest sheet read (a row is about 50 bytes).
MAX_SHEET_BYTES = 256 * 2**20


def _types(prop: dict) -> set:
    t = prop.get("type", "string")
    return {t} if isinstance(t, str) else set(t)


def _is_number(prop: dict) -> bool:
    return bool(_types(prop) & {"number", "integer"})


def _number(text: str):
    try:
        return float(text)
    except ValueError:
        return text


def _quick_checks(schema: dict):
    """Per-column predicates equivalent to the schema's checks of one cell, or None if the schema uses a
    keyword they do not cover (then every row goes through jsonschema). A row that passes them all would pass
    jsonschema; a row that fails one goes through jsonschema for its message."""
    checks = {}
    known = {
        "type",
        "description",
        "minimum",
        "maximum",
        "exclusiveMinimum",
        "exclusiveMaximum",
        "pattern",
        "maxLength",
        "minLength",
    }
    for name, prop in schema["properties"].items():
        if set(prop) - known:
            return None
        types = _types(prop)
        if types & {"integer", "boolean", "object", "array"}:
            return None
        if "number" in types:
            lo, hi = prop.get("minimum", -math.inf), prop.get("maximum", math.inf)
            xlo, xhi = prop.get("exclusiveMinimum", -math.inf), prop.get("exclusiveMaximum", math.inf)

            def check(v, lo=lo, hi=hi, xlo=xlo, xhi=xhi):
                return type(v) is float and lo <= v <= hi and xlo < v < xhi

        else:
            pattern = re.compile(prop["pattern"]) if "pattern" in prop else None
            shortest, longest = prop.get("minLength", 0), prop.get("maxLength", math.inf)

            def check(v, pattern=pattern, shortest=shortest, longest=longest):
                return (
                    type(v) is str
                    and shortest <= len(v) <= longest
                    and (pattern is None or pattern.search(v) is not None)
                )

        checks[name] = check
    return checks


#: The endings of the files the pipeline writes. A run name (a mode, a recording) names a folder of results beside
#: such files (``results/modes/propensity.csv``), so it may not end in one.
RESERVED_ENDINGS = (".csv", ".json", ".parquet", ".npy", ".png", ".svg", ".ipynb", ".html", ".md", ".log")

# a name ending in a part repeated 20 times or more ("aaaa...", "m" and 20 zeros): Snakemake takes such a wildcard
# for a rule that feeds itself and stops (PeriodicWildcardError)
_PERIODIC_TAIL = re.compile(r"((.+?)\2{19,})$")


def run_name_problem(name: str) -> str | None:
    """Why ``name`` cannot name a run (a mode of a mode sheet, a recording of a recording sheet) in the results
    layout, or None: it ends in the ending of a file the pipeline writes, or in a part repeated 20 times or more."""
    lowered = name.lower()
    ending = next((e for e in RESERVED_ENDINGS if lowered.endswith(e)), None)
    if ending is not None:
        return f"ends in {ending}, which would name a folder of results as one of the pipeline's files: rename it"
    periodic = _PERIODIC_TAIL.search(name)
    if periodic is not None:
        return (
            f"ends in {periodic.group(2)!r} repeated {len(periodic.group(1)) // len(periodic.group(2))} times, which "
            "Snakemake takes for a rule feeding itself: rename it"
        )
    return None


def read_sheet(path, schema: dict, what: str, key: str, error, max_rows: int = MAX_SHEET_ROWS) -> list[dict]:
    """The rows of the tab-separated sheet ``path`` as dicts, checked against ``schema`` (one row's schema).

    ``what`` names the sheet in messages ("mode sheet"), ``key`` the column whose values must be unique,
    ``error`` the exception class raised (its message names the file, the row, the line and the column).
    """

    def fail(problem):
        raise error(f"{path}: {problem}")

    if str(path).strip() == "":
        raise error(f"the {what} path is empty: give a tab-separated {what}")
    path = Path(path)
    problem = input_file_problem(path)
    if problem is not None and problem != "the file is empty":
        fail(problem)
    size = path.stat().st_size
    if size > MAX_SHEET_BYTES:
        fail(f"a {size / 2**20:.0f} MB sheet is more than the {MAX_SHEET_BYTES >> 20} MB allowed")
    text, problem = decode_utf8(path.read_bytes())
    if problem is not None:
        fail(problem)
    # only \n and \r\n end a row: str.splitlines would also split at U+2028, U+0085 and the like inside a label
    rows = (line.removesuffix("\r") for line in text.split("\n"))
    lines = [(i + 1, line) for i, line in enumerate(rows) if line.strip() and not line.startswith("#")]
    allowed = schema["properties"]
    required = list(schema.get("required", []))
    optional = [c for c in allowed if c not in required]
    columns_text = f"columns {', '.join(required)}" + (f" and optionally {', '.join(optional)}" if optional else "")
    if not lines:
        fail(f"the sheet is empty: it needs a header line and at least one row ({columns_text})")
    header_line, header = lines[0]
    columns = [c.strip() for c in header.split("\t")]
    if len(columns) == 1:
        for name, sep in (("commas", ","), ("semicolons", ";"), ("spaces", " ")):
            if sep in header.strip():
                fail(
                    f"line {header_line}: the header is separated by {name}; a {what} is tab-separated ({columns_text})"
                )
    unknown = [c for c in columns if c not in allowed]
    if unknown:
        fail(f"line {header_line}: unknown column(s) {', '.join(map(repr, unknown))}; allowed: {', '.join(allowed)}")
    missing = [c for c in required if c not in columns]
    if missing:
        fail(
            f"line {header_line}: missing column(s) {', '.join(map(repr, missing))}; a {what} needs "
            f"{', '.join(required)}" + (f" (and may have {', '.join(optional)})" if optional else "")
        )
    duplicated = sorted({c for c in columns if columns.count(c) > 1})
    if duplicated:
        fail(f"line {header_line}: column(s) {', '.join(map(repr, duplicated))} appear more than once")
    if len(lines) == 1:
        fail(f"the sheet has a header but no {key}")
    if len(lines) - 1 > max_rows:
        fail(f"{len(lines) - 1} rows, more than the {max_rows} a {what} may hold")
    validator = jsonschema.Draft202012Validator(schema)
    quick = _quick_checks(schema)
    numeric = {c for c in columns if _is_number(allowed[c])}
    records, seen = [], {}
    for row, (line_no, line) in enumerate(lines[1:], start=1):
        cells = next(csv.reader([line], delimiter="\t"))
        where = f"row {row} (line {line_no})"
        if len(cells) != len(columns):
            fail(f"{where}: {len(cells)} cells where the header has {len(columns)} columns (tab-separated)")
        record = {}
        for name, cell in zip(columns, cells):
            cell = cell.strip()
            if cell == "":
                if name in required and name in numeric:
                    fail(f"{where}, column '{name}': empty; {allowed[name]['description']}")
                if name in required:
                    record[name] = cell
                continue
            record[name] = _number(cell) if name in numeric else cell
        passes = quick is not None and all(k in quick and quick[k](v) for k, v in record.items())
        for err in (
            [] if passes else sorted(validator.iter_errors(record), key=lambda e: list(map(str, e.absolute_path)))
        ):
            column = err.absolute_path[0] if err.absolute_path else None
            if column is None:
                fail(f"{where}: {err.message}")
            shown = record[column]
            problem = "text where a number belongs" if isinstance(shown, str) and column in numeric else err.message
            fail(
                f"{where}, column '{column}': {shown!r} is not allowed ({problem}); allowed: "
                f"{allowed[column]['description']}"
            )
        for name in numeric:
            if name in record and not math.isfinite(record[name]):
                fail(f"{where}, column '{name}': {record[name]!r} is not finite")
        problem = run_name_problem(str(record[key]))
        if problem is not None:
            fail(f"{where}, column '{key}': {record[key]!r} {problem}")
        if record[key] in seen:
            fail(
                f"{where}, column '{key}': {record[key]!r} is also the name of row {seen[record[key]]}; "
                f"{key} names must be unique"
            )
        seen[record[key]] = row
        records.append(record)
    return records
