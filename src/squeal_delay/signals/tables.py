"""Signals in tables: CSV/TSV text (any delimiter, decimal comma, BOM, Windows-1252), Parquet and NPY."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from squeal_delay.errors import SignalError
from squeal_delay.signals.samples import (
    MAX_SIGNAL_SAMPLES,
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

#: Bytes read at a time: the streamed pass that finds the encoding, and the head that holds the header.
_BLOCK_BYTES = 16 * 2**20

#: Rows parsed at a time (runs of spaces), and text parsed at a time (any other delimiter): text cells exist for
#: one chunk only, so memory does not grow with the file's text. Larger chunks are no faster, and the allocator
#: keeps what they leave.
CHUNK_ROWS = 50_000
_CSV_BLOCK_BYTES = 2**20

#: The first bytes read as text, for the header and the lines the delimiter is told from.
_HEAD_BYTES = 2**20


def _encoding(path: Path) -> tuple[str, str, int]:
    """The encoding of the text table ``path`` (UTF-8, with or without a byte-order mark; UTF-16 with its mark, as
    Excel saves "Unicode text"; else Windows-1252, which Excel writes in Western Europe), its first lines as text
    and how many lines it has at most, found in one streamed pass."""
    import codecs

    decoder = codecs.getincrementaldecoder("utf-8")()
    with open(path, "rb") as handle:
        head = handle.read(_BLOCK_BYTES)
        wide = head.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE))
        encoding = "utf-16" if wide else "utf-8"
        block, newlines, returns = head, 0, 0
        while block:
            newlines += block.count(b"\n")
            returns += block.count(b"\r")
            if encoding == "utf-8":
                try:
                    decoder.decode(block)
                except UnicodeDecodeError:
                    encoding = "cp1252"
            block = handle.read(_BLOCK_BYTES)
        if encoding == "utf-8":
            try:
                decoder.decode(b"", final=True)
            except UnicodeDecodeError:
                encoding = "cp1252"
    if encoding == "utf-8" and head.startswith(codecs.BOM_UTF8):
        encoding = "utf-8-sig"
    head = head[:_HEAD_BYTES] if len(head) > _HEAD_BYTES else head
    whole = path.stat().st_size <= len(head)
    if wide:  # whole characters only; the last line may be cut, and only the first are read
        cut = len(head) - len(head) % 2
    else:
        cut = len(head) if whole else head.rfind(b"\n") + 1  # whole lines only
    text = head[: cut or len(head)].decode(encoding, errors="replace")
    if "\x00" in text[:4096]:
        _error(path, "holds NUL bytes: not a text table (is it a binary file with a .csv ending?)")
    return encoding, text, (newlines or returns) + 1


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


def _resolution(cells) -> np.ndarray:
    """The power of ten each time stamp of ``cells`` (a pyarrow string array of numbers) was written to, in its
    unit: -d for a stamp showing d decimals, plus its exponent."""
    import pyarrow as pa
    import pyarrow.compute as pc

    pool = {"memory_pool": pa.system_memory_pool()}  # freed memory goes back at once: the peak stays the floats
    text = pc.utf8_lower(pc.utf8_trim_whitespace(cells, **pool), **pool)  # numbers: _numbers checked them
    marker = pc.find_substring(text, "e", **pool)
    has_exponent = pc.greater_equal(marker, 0, **pool)
    mantissa_end = pc.if_else(has_exponent, marker, pc.utf8_length(text, **pool), **pool)
    point = pc.find_substring(pc.replace_substring(text, ",", ".", **pool), ".", **pool)
    after_point = pc.subtract(pc.subtract(mantissa_end, point, **pool), 1, **pool)
    decimals = pc.if_else(pc.greater_equal(point, 0, **pool), after_point, 0, **pool)
    exponent = pc.if_else(has_exponent, pc.replace_substring_regex(text, r"^.*e", "", **pool), "0", **pool)
    powers = pc.subtract(pc.cast(exponent, pa.int32(), **pool), pc.cast(decimals, pa.int32(), **pool), **pool)
    return np.clip(powers.to_numpy(zero_copy_only=False), -400, 400).astype(np.int16)


def _stamp_resolution(t: np.ndarray, powers: np.ndarray) -> np.ndarray:
    """The power of ten each stamp of ``t`` is rounded to: the finest that any stamp of at least its magnitude shows.

    Writers round to fixed decimals (and may drop trailing zeros: 0.5 for 0.500000) or to significant digits
    (``%.9g``: stamps grow coarser as they grow). Either way the rounding step does not shrink as the magnitude
    grows, so a stamp showing fewer decimals than a larger one is exact to the larger one's.
    """
    if len(t) and t[0] >= 0:  # rising from zero or more: the magnitude grows along the record
        backwards = powers[::-1]
        np.minimum.accumulate(backwards, out=backwards)
        return powers
    order = np.argsort(-np.abs(t), kind="stable")
    out = np.empty_like(powers)
    out[order] = np.minimum.accumulate(powers[order])
    return out


#: A number as a table writes it (ASCII digits; NaN and infinities are numbers here, refused as not finite).
_NUMBER = re.compile(r"[+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|nan|inf|infinity)", re.IGNORECASE | re.ASCII)


def _numbers(path, cells, name: str, decimal: str, offset: int = 0) -> np.ndarray:
    """Column ``cells`` (a pyarrow string array, rows ``offset`` on) as finite floats, or a message naming the first
    cell that is not a number."""
    import pyarrow as pa
    import pyarrow.compute as pc

    pool = pa.system_memory_pool()  # freed memory goes back at once: the peak stays the floats
    text = pc.utf8_trim_whitespace(cells, memory_pool=pool)
    if decimal == ",":
        text = pc.replace_substring(text, ",", ".", memory_pool=pool)
    try:
        values = pc.cast(text, pa.float64(), memory_pool=pool).to_numpy(zero_copy_only=False)
    except pa.ArrowInvalid:
        values = None
    if values is not None and np.all(np.isfinite(values)):
        return values
    if values is None:  # cells the fast parser refuses: each read as Python reads it, or named as not a number
        strings = text.to_numpy(zero_copy_only=False)
        values = np.full(len(strings), np.nan)
        for k, cell in enumerate(strings):
            if not _NUMBER.fullmatch(cell):
                shown = "an empty cell" if cell == "" else f"{str(cells[k].as_py())[:40]!r}"
                row = offset + k + 1
                _error(path, f"column {name!r} holds {shown} at row {row} (line {row + 1}), not a number")
            values[k] = float(cell)
        if np.all(np.isfinite(values)):
            return values
    bad = ~np.isfinite(values)
    first = int(np.argmax(bad))
    row = offset + first + 1
    _error(
        path,
        f"{int(bad.sum())} value(s) in column {name!r} are NaN or infinite (the first, {float(values[first])!r}, "
        f"at row {row}, line {row + 1})",
    )


def _header(path: Path, head: str) -> tuple[list[str], str | None, str, int]:
    """The column names, delimiter and decimal mark of a text table whose first lines are ``head``, and the number
    of lines up to and including the header's."""
    import csv

    physical = re.split(r"\r\n|\n|\r", head)  # only these end a row
    lines = [line for line in physical if line.strip()]
    if not lines:
        _error(path, "no header line")
    skip = next(k for k, line in enumerate(physical) if line.strip()) + 1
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
    if len(lines) < 2:
        _error(path, "no data rows")
    return header, delimiter, decimal, skip


def _text_chunks(path: Path, encoding: str, header, skip: int, delimiter, usecols):
    """The columns ``usecols`` of a text table, chunk by chunk, as pyarrow string arrays (by pyarrow's CSV reader,
    which parses in C++ threads; by pandas for columns split by runs of spaces, which pyarrow does not read)."""
    import pandas as pd
    import pyarrow as pa

    if delimiter is None:
        chunks = pd.read_csv(
            path,
            sep=r"\s+",
            header=0,
            names=header,
            usecols=usecols,
            dtype=object,
            keep_default_na=False,
            skip_blank_lines=True,
            engine="c",
            encoding=encoding,
            encoding_errors="replace",
            chunksize=CHUNK_ROWS,
        )
        with chunks:
            for frame in chunks:
                yield {name: pa.array(frame[name].to_numpy(), type=pa.string()) for name in usecols}
        return
    import pyarrow.csv as pv

    reader = pv.open_csv(
        path,
        memory_pool=pa.system_memory_pool(),
        read_options=pv.ReadOptions(
            block_size=_CSV_BLOCK_BYTES,
            skip_rows=skip,
            column_names=header,
            encoding=encoding.replace("-sig", ""),
            use_threads=False,
        ),
        parse_options=pv.ParseOptions(delimiter=delimiter),
        convert_options=pv.ConvertOptions(
            include_columns=usecols, column_types={name: pa.string() for name in usecols}, strings_can_be_null=False
        ),
    )
    with reader:
        for batch in reader:
            yield {name: batch.column(name) for name in usecols}


def _read_csv(path: Path, rate, channel, time_unit, time_column) -> Recording:
    """A text table read in chunks: its memory is the samples' floats and one chunk's text, whatever the file's
    size."""
    import pyarrow as pa

    _check_text_size(path)
    encoding, head, lines = _encoding(path)
    header, delimiter, decimal, skip = _header(path, head)
    del head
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
    usecols = [c for c in (tcol, vcol) if c is not None]
    _check_samples(path, lines - 1 - skip, "the table")  # its lines, counted in the pass that found the encoding
    # filled in place: a list of chunks joined at the end would hold every sample twice
    capacity = min(lines, MAX_SIGNAL_SAMPLES + 1)
    values = np.empty(capacity)
    t = np.empty(capacity if tcol else 0)
    powers = np.empty(capacity if tcol else 0, dtype=np.int16)
    rows = 0
    try:
        for chunk in _text_chunks(path, encoding, header, skip, delimiter, usecols):
            count = len(chunk[vcol])
            _check_samples(path, rows + count)
            if rows + count > capacity:  # lines ended by a lone carriage return among newlines: grow
                capacity = max(2 * capacity, rows + count)
                values, t, powers = (np.resize(a, capacity if len(a) else 0) for a in (values, t, powers))
            values[rows : rows + count] = _numbers(path, chunk[vcol], vcol, decimal, rows)
            if tcol is not None:
                t[rows : rows + count] = _numbers(path, chunk[tcol], tcol, decimal, rows)
                powers[rows : rows + count] = _resolution(chunk[tcol])
            rows += count
            del chunk
    except SignalError:
        raise
    except (pa.ArrowInvalid, ValueError) as err:  # a row that does not split into the header's columns
        _error(path, f"not readable as CSV ({_parse_problem(err)})")
    if not rows:
        _error(path, "no data rows")
    values = values[:rows]
    if tcol is None:
        return Recording(values, rate, vcol)
    scale = TIME_UNITS[time_unit or time_unit_of(tcol) or "s"]
    t = t[:rows]
    t *= scale
    resolution = _stamp_resolution(t, powers[:rows])
    del powers
    resolution = resolution.astype(np.float32)  # 7 digits are plenty for a tolerance
    np.power(np.float32(10.0), resolution, out=resolution)
    resolution *= scale
    return Recording(values, _uniform_rate(path, t, tcol, resolution, rate), vcol)


def _parse_problem(err: Exception) -> str:
    """The reader's own words for a table it cannot split into rows, on one line (a quoted cell may hold a line
    end: pyarrow's message quotes the row)."""
    text = " ".join(str(err).split()) or err.__class__.__name__
    text = re.sub(r"^Row #(\d+): ", r"line \1: ", re.sub(r"^CSV parse error: ", "", text))  # pyarrow counts lines
    return text[:200]


def _read_parquet(path: Path, rate, channel, time_unit, time_column) -> Recording:
    import pyarrow as pa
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
        clock = table.column(tcol) if tcol else None
        stamped = clock is not None and (pa.types.is_timestamp(clock.type) or pa.types.is_duration(clock.type))
        t = clock.cast(pa.int64()).to_numpy() if stamped else clock.to_numpy() if tcol else None
    except Exception as err:
        _error(path, f"not a readable Parquet file ({err.__class__.__name__})")
    resolution = 0.0
    if stamped:  # a logger's clock (timestamp or duration): whole units, in s from the first sample
        if clock.null_count:
            _error(path, f"the time column {tcol!r} has {clock.null_count} missing stamp(s)")
        unit = TIME_UNITS[clock.type.unit]
        # a clock stored in ns may tick in us: its stamps are then whole multiples of 1000, rounded to that
        step = next((10**k for k in range(12, 0, -1) if len(t) and not np.any(t % 10**k)), 1)
        resolution = step * unit
        t = (t - t[0]).astype(float) * unit if len(t) else t.astype(float)
    for name, data in ((vcol, raw), (tcol, t)):
        if data is not None and not (np.issubdtype(data.dtype, np.floating) or np.issubdtype(data.dtype, np.integer)):
            kind = "text or other objects" if data.dtype == object else f"{data.dtype} values"
            _error(path, f"column {name!r} holds {kind}, not numbers")
    values = np.asarray(raw, dtype=float)
    if t is None:
        return Recording(values, rate, vcol)
    if not stamped:
        t = np.asarray(t, dtype=float) * TIME_UNITS[time_unit or time_unit_of(tcol) or "s"]
    bad = ~np.isfinite(t)
    if bad.any():
        _error(path, f"the time column {tcol!r} is not finite at row {int(np.argmax(bad)) + 1}")
    return Recording(values, _uniform_rate(path, t, tcol, resolution, rate), vcol)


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
