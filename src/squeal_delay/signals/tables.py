"""Signals in tables: CSV/TSV text (any delimiter, decimal comma, BOM, Windows-1252), Parquet and NPY."""

from __future__ import annotations

import io
import re
from pathlib import Path

import numpy as np

from squeal_delay.io import decode_utf8
from squeal_delay.signals.samples import (
    TIME_UNITS,
    Recording,
    _check_samples,
    _check_text_size,
    _choose,
    _error,
    _is_time_name,
    _uniform_rate,
    time_unit_of,
)


def _decode(path: Path) -> str:

    data = path.read_bytes()
    text, problem = decode_utf8(data)
    if text is None:  # Excel in Western Europe writes Windows-1252; only the header's names are not ASCII
        text = data.decode("cp1252", errors="replace")
    if "\x00" in text[:4096]:
        _error(path, "holds NUL bytes: not a text table (is it a binary file with a .csv ending?)")
    return text


def _sniff(path, lines: list[str]) -> tuple[str, str]:
    """The delimiter (``,``, ``;``, tab, or None for runs of spaces) and the decimal mark of a table's lines."""
    header, data = lines[0], lines[1:6]
    for delimiter in ("\t", ";", ",", "|"):
        count = header.count(delimiter)
        if count and all(line.count(delimiter) == count for line in data):
            break
    else:
        if len(header.split()) > 1 and all(len(line.split()) == len(header.split()) for line in data):
            delimiter = None
        else:
            _error(
                path,
                "no delimiter found: a table needs a header line and columns separated by commas, semicolons, "
                "tabs or spaces, the same number on every line",
            )
    decimal = "."
    if delimiter != "," and any(re.search(r"\d,\d", line) for line in data):
        decimal = ","
    return delimiter, decimal


def _resolution(cells, unit_s: float, decimal: str) -> float:
    """The step the time stamps were written to, in s: 10^-d for the most decimals d any stamp shows (scaled by its
    exponent). A writer that drops trailing zeros writes 0.5 for 0.500000, exact at the other stamps' d."""
    text = cells.str.strip()
    mantissa = text.str.extract(r"^[+-]?\d*(?:[.,](\d*))?(?:[eE]([+-]?\d+))?$")
    decimals = mantissa[0].fillna("").str.len().to_numpy(dtype=float)
    exponent = mantissa[1].fillna("0").astype(float).to_numpy()
    return float(np.min(10.0 ** (exponent - decimals))) * unit_s


def _numbers(path, raw, name: str, decimal: str) -> np.ndarray:
    """Column ``raw`` (text cells) as finite floats, or a message naming the first cell that is not a number."""
    import pandas as pd

    text = raw.str.strip()
    if decimal == ",":
        text = text.str.replace(",", ".", regex=False)
    values = pd.to_numeric(text, errors="coerce").to_numpy(dtype=float)
    missing = raw.isna().to_numpy() | (text == "").to_numpy()
    spelled_nan = text.str.lower().isin(["nan", "+nan", "-nan"]).to_numpy()
    bad_text = np.isnan(values) & ~missing & ~spelled_nan
    if missing.any() or bad_text.any():
        first = int(np.argmax(missing | bad_text))
        shown = "an empty cell" if missing[first] else f"{str(raw.iloc[first])[:40]!r}"
        _error(path, f"column {name!r} holds {shown} at row {first + 1} (line {first + 2}), not a number")
    bad = ~np.isfinite(values)
    if bad.any():
        first = int(np.argmax(bad))
        _error(
            path,
            f"{int(bad.sum())} value(s) in column {name!r} are NaN or infinite (the first, {float(values[first])!r}, "
            f"at row {first + 1}, line {first + 2})",
        )
    return values


def _read_csv(path: Path, rate, channel, time_unit, time_column) -> Recording:
    import csv

    import pandas as pd

    _check_text_size(path)
    text = _decode(path)
    lines = [line for line in text.splitlines() if line.strip()]
    if not lines:
        _error(path, "no header line")
    delimiter, decimal = _sniff(path, lines)
    if delimiter is None:
        header = lines[0].split()
    else:
        try:
            header = next(csv.reader([lines[0]], delimiter=delimiter, skipinitialspace=True))
        except csv.Error as err:
            _error(path, f"not readable as CSV ({err})")
    header = [h.strip() for h in header]
    if all(re.fullmatch(r"[+-]?[\d.,eE+-]+", h) for h in header):
        _error(path, "the first line holds numbers, not column names: add a header line (time first, e.g. t_s,v)")
    seen = set()
    for name in header:
        if name in seen:
            _error(path, f"the column name {name!r} appears twice in the header: give each column its own name")
        seen.add(name)
    if time_column is not None and time_column in header:
        tcol = time_column
    else:
        tcol = next((h for h in header if _is_time_name(h)), None)
    if tcol is None and rate is None:
        _error(
            path,
            f"no time column (a column named like t_s, time, 'Time [ms]' or time_us) among "
            f"{', '.join(map(repr, header))}, and no sampling rate given",
            "--sampling-rate-hz",
        )
    vcol = _choose(path, header, channel, skip=(tcol,) if tcol else ())
    if len(lines) < 2:
        _error(path, "no data rows")
    _check_samples(path, len(lines) - 1)
    usecols = [c for c in (tcol, vcol) if c is not None]
    try:
        frame = pd.read_csv(
            io.StringIO(text),
            sep=r"\s+" if delimiter is None else delimiter,
            header=0,
            names=header,
            usecols=usecols,
            dtype=str,
            keep_default_na=False,
            na_values=[""],
            skipinitialspace=True,
            skip_blank_lines=True,
            engine="c" if delimiter is not None else "python",
        )
    except (pd.errors.EmptyDataError, pd.errors.ParserError, ValueError) as err:
        _error(path, f"not readable as CSV ({str(err).strip().splitlines()[-1][:200]})")
    if frame.empty:
        _error(path, "no data rows")
    values = _numbers(path, frame[vcol], vcol, decimal)
    if tcol is None:
        return Recording(values, rate, vcol)
    unit = time_unit or time_unit_of(tcol) or "s"
    scale = TIME_UNITS[unit]
    t = _numbers(path, frame[tcol], tcol, decimal) * scale
    resolution = _resolution(frame[tcol], scale, decimal)
    return Recording(values, _uniform_rate(path, t, tcol, resolution, rate), vcol)


def _read_parquet(path: Path, rate, channel, time_unit, time_column) -> Recording:
    import pyarrow.parquet as pq

    try:
        handle = pq.ParquetFile(path)
        names = list(handle.schema_arrow.names)
        rows = handle.metadata.num_rows
    except Exception as err:  # pyarrow raises several kinds for a damaged file
        _error(path, f"not a readable Parquet file ({err.__class__.__name__})")
    if not names:
        _error(path, "the table has no columns")
    if len(set(names)) != len(names):
        twice = next(n for n in names if names.count(n) > 1)
        _error(path, f"the column name {twice!r} appears twice")
    _check_samples(path, rows)
    tcol = time_column if time_column in names else next((n for n in names if _is_time_name(n)), None)
    vcol = _choose(path, names, channel, skip=(tcol,) if tcol else ())
    try:
        table = handle.read(columns=[c for c in (tcol, vcol) if c is not None])
        raw = table.column(vcol).to_numpy()
        t = table.column(tcol).to_numpy() if tcol else None
    except Exception as err:
        _error(path, f"not a readable Parquet file ({err.__class__.__name__})")
    for name, data in ((vcol, raw), (tcol, t)):
        if data is not None and not (np.issubdtype(data.dtype, np.floating) or np.issubdtype(data.dtype, np.integer)):
            kind = "text or other objects" if data.dtype == object else f"{data.dtype} values"
            _error(path, f"column {name!r} holds {kind}, not numbers")
    values = np.asarray(raw, dtype=float)
    if t is None:
        return Recording(values, rate, vcol)
    t = np.asarray(t, dtype=float) * TIME_UNITS[time_unit or time_unit_of(tcol) or "s"]
    bad = ~np.isfinite(t)
    if bad.any():
        _error(path, f"the time column {tcol!r} is not finite at row {int(np.argmax(bad)) + 1}")
    return Recording(values, _uniform_rate(path, t, tcol, 0.0, rate), vcol)


def _read_npy(path: Path, rate, channel, time_unit, time_column) -> Recording:
    with open(path, "rb") as handle:  # the header first: its shape must fit the file and the limit
        try:
            version = np.lib.format.read_magic(handle)
            reader = np.lib.format.read_array_header_1_0 if version == (1, 0) else np.lib.format.read_array_header_2_0
            shape, _, dtype = reader(handle)
        except ValueError as err:
            _error(path, f"not a readable NPY file ({err})")
        offset = handle.tell()
    if len(shape) != 1:
        _error(path, f"expected a 1-D array, found shape {shape}")
    if dtype.hasobject:
        _error(path, f"the array holds {dtype} values, not numbers")
    _check_samples(path, shape[0])
    needed = shape[0] * dtype.itemsize
    held = path.stat().st_size - offset
    if held < needed:
        _error(path, f"the file is truncated: its header declares {shape[0]} samples ({needed} bytes), it holds {held}")
    try:
        data = np.load(path, allow_pickle=False)
    except ValueError as err:
        _error(path, f"not a readable NPY file ({err})")
    if np.iscomplexobj(data):
        _error(path, "the array is complex: give the real signal (its imaginary part would be lost)")
    if not (np.issubdtype(data.dtype, np.floating) or np.issubdtype(data.dtype, np.integer)):
        _error(path, f"the array holds {data.dtype} values, not numbers")
    if rate is None:
        _error(path, "an NPY file carries no sampling rate: give one", "--sampling-rate-hz")
    return Recording(data.astype(float), rate, "array")
