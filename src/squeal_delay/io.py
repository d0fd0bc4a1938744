"""Deterministic, atomic writing of tables and text.

Floats are written as Python's shortest round-trip representation (``repr``): full double
precision, identical on every platform with IEEE doubles. Files are written to a temporary name
beside the target and renamed into place, so a failed run never leaves a half-written output.
"""

from __future__ import annotations

import contextlib
import errno
import json
import math
import os
import sys
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

import numpy as np

from squeal_delay.errors import InputError

__all__ = [
    "TABLE_FORMATS",
    "write_columns",
    "read_columns",
    "atomic_path",
    "format_value",
    "csv_text",
    "write_text",
    "write_csv",
    "json_text",
    "write_json",
    "redirect_output",
    "input_file_problem",
    "output_file_problem",
    "decode_utf8",
]


def format_value(value) -> str:
    """One CSV cell: floats by ``repr`` (``inf``, ``-inf``, ``nan`` spelled so), None as empty."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(float(value))  # float() also turns a numpy float64 (a float subclass) into a plain float
    if hasattr(value, "item"):  # numpy scalar
        return format_value(value.item())
    text = str(value)
    if any(ch in text for ch in ',"\n\r'):
        text = '"' + text.replace('"', '""') + '"'
    return text


def csv_text(columns: Sequence[str], rows: Iterable[Mapping[str, object]]) -> str:
    """CSV text with a header line and ``\\n`` line ends."""
    lines = [",".join(columns)]
    for row in rows:
        lines.append(",".join(format_value(row.get(c)) for c in columns))
    return "\n".join(lines) + "\n"


def write_text(path, text: str) -> Path:
    """Write ``text`` to ``path`` atomically (parent directories are created)."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8", newline="")
    return Path(path)


def _default_mode() -> int:
    """The permission bits a plain open() would give a new file (0o666 less the umask)."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def _remove_stale_temporaries(path: Path, suffix: str) -> None:
    """Remove temporaries of ``path`` left by a process that no longer runs (one killed hard, by SIGKILL)."""
    for stale in path.parent.glob(f".{_glob_escape(path.name)}.*.partial{suffix}"):
        try:
            pid = int(stale.name[len(path.name) + 2 :].split(".", 1)[0])
        except ValueError:
            continue
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            with contextlib.suppress(FileNotFoundError):
                stale.unlink()
        except PermissionError:  # another user's live process
            pass


def _glob_escape(name: str) -> str:
    import glob

    return glob.escape(name)


@contextlib.contextmanager
def atomic_path(path, suffix: str = ".tmp"):
    """Yield a temporary path beside ``path``; on success it is renamed to ``path``, on failure removed.

    The temporary is named ``.<name>.<pid>.<random>.partial<suffix>``; temporaries of ``path`` whose process
    is gone (killed too hard to clean up) are removed first.
    """
    path = Path(path)
    created = [d for d in (path.parent, *path.parent.parents) if not d.exists()]  # removed again on failure
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        _remove_stale_temporaries(path, suffix)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.{os.getpid()}.", suffix=f".partial{suffix}", dir=path.parent)
    except BaseException:
        _remove_empty(created)
        raise
    os.close(fd)
    os.chmod(tmp, _default_mode())
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except OSError as err:  # the file it was for, and the cause, in one line (numpy's short write names neither)
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        _remove_empty(created)
        if err.filename not in (None, tmp, str(tmp)):
            raise
        cause = err.strerror or f"{err} (is the disk full?)"
        raise OSError(err.errno, cause, str(path)) from err
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        _remove_empty(created)
        raise


def _remove_empty(folders) -> None:
    """Remove the folders (innermost first) that a failed write created, where nothing else has been put in them."""
    for folder in folders:
        try:
            folder.rmdir()
        except OSError:
            return


def write_csv(path, columns: Sequence[str], rows: Iterable[Mapping[str, object]]) -> Path:
    """Write rows (mappings keyed by column) as CSV, atomically."""
    return write_text(path, csv_text(columns, rows))


def _jsonable(value):
    if isinstance(value, float) and not math.isfinite(value):
        return format_value(value)
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if hasattr(value, "item"):
        return _jsonable(value.item())
    return value


def json_text(data) -> str:
    """JSON with sorted keys, two-space indent and non-finite floats as the strings "inf", "-inf", "nan"."""
    return json.dumps(_jsonable(data), indent=2, sort_keys=True, allow_nan=False) + "\n"


def write_json(path, data) -> Path:
    """Write ``data`` as JSON (see :func:`json_text`), atomically."""
    return write_text(path, json_text(data))


@contextlib.contextmanager
def redirect_output(log_path):
    """Send stdout and stderr (and Python warnings) to ``log_path`` for the duration of the block."""
    log_path = Path(log_path)
    log_path.parent.mkdir(parents=True, exist_ok=True)
    with open(log_path, "w", encoding="utf-8") as log:
        old_out, old_err = sys.stdout, sys.stderr
        sys.stdout = sys.stderr = log
        try:
            yield log
        except BaseException:
            import traceback

            traceback.print_exc(file=log)
            raise
        finally:
            sys.stdout, sys.stderr = old_out, old_err


#: File endings :func:`write_columns` knows.
TABLE_FORMATS = (".csv", ".parquet")


#: The key of a Parquet file's metadata under which :func:`write_columns` stores how the file was made (JSON).
METADATA_KEY = "squeal_delay"


def companion_json(path) -> Path:
    """Where :func:`write_columns` puts a CSV file's metadata: beside it, ``run.csv`` -> ``run.csv.json``."""
    path = Path(path)
    return path.with_name(path.name + ".json")


def write_columns(
    path, columns: Mapping[str, object], progress=None, metadata: Mapping | None = None, chunk_rows: int = 200_000
) -> Path:
    """Write equal-length columns (arrays) as CSV or Parquet, chosen by the file ending, atomically.

    CSV floats use the shortest round-trip form (as :func:`format_value`); Parquet is written by pyarrow
    with zstd compression and no timestamps. ``progress``, if given, wraps the CSV's chunk loop
    (e.g. ``tqdm``) for large outputs. ``metadata`` (how the file was made: the command's parameters, what the
    run did) goes into the Parquet file's key-value metadata under :data:`METADATA_KEY`, or for a CSV file into
    its companion JSON (:func:`companion_json`), as sorted JSON. A CSV is formatted ``chunk_rows`` rows at a
    time, so its memory is the columns and one chunk's text.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in TABLE_FORMATS:
        raise InputError(f"{path}: the file ending must be one of {', '.join(TABLE_FORMATS)}", parameter="path")
    arrays = {k: np.asarray(v) for k, v in columns.items()}
    lengths = {len(a) for a in arrays.values()}
    if len(lengths) > 1:
        raise ValueError(f"{path}: the columns differ in length ({sorted(lengths)})")
    if suffix == ".parquet":  # pyarrow alone: no pandas import for the jobs that only pass tables on
        import pyarrow as pa
        import pyarrow.parquet as pq

        table = pa.table({k: numpy_to_arrow(a) for k, a in arrays.items()})
        if metadata is not None:
            table = table.replace_schema_metadata({METADATA_KEY: json_text(metadata)})
        with atomic_path(path, suffix=suffix) as tmp:
            pq.write_table(table, tmp, compression="zstd")
        return path
    import pandas as pd

    rows = lengths.pop() if lengths else 0
    with atomic_path(path, suffix=suffix) as tmp:
        chunk = chunk_rows
        starts = range(0, max(rows, 1), chunk)
        with open(tmp, "w", encoding="utf-8", newline="") as handle:
            for k, i in enumerate(progress(starts) if progress else starts):
                # a frame per chunk: one of the whole run would copy every column at once
                frame = pd.DataFrame({name: a[i : i + chunk] for name, a in arrays.items()})
                frame.to_csv(handle, index=False, header=(k == 0), lineterminator="\n")
    if metadata is not None:
        write_json(companion_json(path), metadata)
    return path


def numpy_to_arrow(values: np.ndarray):
    """A numpy column as the pyarrow array ``pa.array`` makes of it (of its list, for an object column), built
    on the Arrow buffers for integers, floats, booleans and strings: ``pa.array`` imports pandas (0.4 s a job)."""
    import pyarrow as pa

    a = np.asarray(values)
    n = len(a)
    if a.dtype.kind in "iuf" and a.dtype.isnative and a.ndim == 1:
        typ = pa.from_numpy_dtype(a.dtype)
        return pa.Array.from_buffers(typ, n, [None, pa.py_buffer(np.ascontiguousarray(a))])
    if a.dtype.kind == "b" and a.ndim == 1:
        bits = np.packbits(a, bitorder="little")
        return pa.Array.from_buffers(pa.bool_(), n, [None, pa.py_buffer(bits)])
    if a.ndim == 1 and (a.dtype.kind == "U" or (a.dtype == object and all(type(v) is str for v in a.tolist()))):
        encoded = [str(v).encode("utf-8") for v in a.tolist()]
        ends = np.zeros(n + 1, dtype=np.int64)
        np.cumsum([len(e) for e in encoded], out=ends[1:])
        if ends[-1] < 2**31:
            offsets = pa.py_buffer(ends.astype(np.int32))
            return pa.Array.from_buffers(pa.string(), n, [None, offsets, pa.py_buffer(b"".join(encoded))])
    return pa.array(a if a.dtype != object else a.tolist())


def arrow_to_numpy(column) -> np.ndarray:
    """A pyarrow array or chunked array as numpy, equal to its ``to_numpy(zero_copy_only=False)``: read from
    the Arrow buffers for the types the project writes (integers and floats without nulls, booleans, UTF-8
    strings), because pyarrow's own conversion imports pandas (0.4 s in a job that only draws a figure);
    any other type goes through pyarrow's conversion."""
    import pyarrow as pa

    chunk = column.combine_chunks() if isinstance(column, pa.ChunkedArray) else column
    typ, n, offset = chunk.type, len(chunk), chunk.offset
    if chunk.null_count == 0 and (pa.types.is_integer(typ) or pa.types.is_floating(typ)):
        dtype = np.dtype(
            f"{'f' if pa.types.is_floating(typ) else 'i' if pa.types.is_signed_integer(typ) else 'u'}"
            f"{typ.bit_width // 8}"
        )
        data = chunk.buffers()[1]
        return np.frombuffer(data, dtype=dtype, count=offset + n)[offset:].copy() if n else np.empty(0, dtype)
    if chunk.null_count == 0 and pa.types.is_boolean(typ):
        data = chunk.buffers()[1]
        bits = np.unpackbits(np.frombuffer(data, dtype=np.uint8), bitorder="little") if n else np.empty(0, np.uint8)
        return bits[offset : offset + n].astype(bool)
    if chunk.null_count == 0 and pa.types.is_string(typ):
        ends = np.frombuffer(chunk.buffers()[1], dtype=np.int32, count=offset + n + 1)[offset:] if n else [0]
        raw = chunk.buffers()[2]
        data = raw.to_pybytes() if raw is not None else b""
        out = np.empty(n, dtype=object)
        out[:] = [data[a:b].decode("utf-8") for a, b in zip(ends[:-1], ends[1:])]
        return out
    return column.to_numpy(zero_copy_only=False)


def read_columns(path) -> dict[str, np.ndarray]:
    """Read a table written by :func:`write_columns` (CSV or Parquet) into column arrays."""
    path = Path(path)
    if path.suffix.lower() == ".parquet":
        import pyarrow.parquet as pq

        table = pq.ParquetFile(path).read()  # not read_table: its dataset layer imports pandas (0.5 s a job)
        return {name: arrow_to_numpy(table.column(name)) for name in table.column_names}
    import pandas as pd

    frame = pd.read_csv(path)
    return {c: frame[c].to_numpy() for c in frame.columns}


_MISSING = {"", "nan", "NaN", "NA", "N/A", "null", "NULL", "None", "-nan", "n/a", "<NA>", "#N/A", "-NaN"}
_BOOLS = {"True": True, "true": True, "TRUE": True, "False": False, "false": False, "FALSE": False}


def read_metadata(path) -> dict | None:
    """How a table written by :func:`write_columns` was made: the ``metadata`` it was written with (from the
    Parquet file's key-value metadata, or a CSV file's companion JSON), or None if it has none."""
    path = Path(path)
    if path.suffix.lower() == ".parquet":
        import pyarrow.parquet as pq

        stored = (pq.ParquetFile(path).schema_arrow.metadata or {}).get(METADATA_KEY.encode())
        return None if stored is None else json.loads(stored)
    companion = companion_json(path)
    return json.loads(companion.read_text(encoding="utf-8")) if companion.is_file() else None


def _csv_column(cells: list[str], text: bool) -> np.ndarray:
    """One CSV column as pandas' ``read_csv`` types it: int64, float64 (missing cells NaN), bool, else strings
    (missing cells NaN unless ``text``, where every cell stays the string it is)."""
    if text:
        return np.array(cells, dtype=object)
    present = [c for c in cells if c not in _MISSING]
    if present and all(c in _BOOLS for c in present):
        if len(present) == len(cells):
            return np.array([_BOOLS[c] for c in cells], dtype=bool)
        return np.array([_BOOLS[c] if c in _BOOLS else np.nan for c in cells], dtype=object)
    try:
        if len(present) == len(cells) and present:
            values = [int(c) for c in cells]
            if all(-(2**63) <= v < 2**63 for v in values):
                return np.array(values, dtype=np.int64)
    except ValueError:
        pass
    try:
        return np.array([float(c) if c not in _MISSING else np.nan for c in cells], dtype=np.float64)
    except ValueError:
        return np.array([c if c not in _MISSING else np.nan for c in cells], dtype=object)


def read_csv_columns(path, text_columns: Sequence[str] = ()) -> dict[str, np.ndarray]:
    """A CSV table with a header line, as column arrays typed as pandas types them, without pandas (0.4 s of
    import in a job that only draws): for the tables the pipeline writes (:func:`csv_text`, :func:`write_columns`).
    ``text_columns`` are kept as written (pandas' ``dtype=str, keep_default_na=False``)."""
    import csv

    with open(path, newline="", encoding="utf-8") as handle:
        reader = csv.reader(handle)
        header = next(reader)
        rows = [r for r in reader if r]
    for k, r in enumerate(rows):
        if len(r) != len(header):
            raise InputError(f"{path}: line {k + 2} has {len(r)} fields, the header {len(header)}", parameter="path")
    cells = list(zip(*rows)) if rows else [()] * len(header)
    out = {}
    for name, column in zip(header, cells):
        out[name] = _csv_column(list(column), name in text_columns) if rows else np.array([], dtype=object)
    return out


def read_csv_rows(paths, text=(), optional_text=(), flags=(), integers=()) -> list[dict]:
    """The rows of the CSV tables ``paths`` (as :func:`csv_text` writes them), in order, typed by column: ``text``
    kept as written, ``optional_text`` as written or None where empty, ``flags`` as booleans (None where empty),
    ``integers`` as integers, every other column as a float (None where empty)."""
    import csv

    rows = []
    for path in paths:
        with open(path, newline="", encoding="utf-8") as handle:
            for raw in csv.DictReader(handle):
                row = {}
                for k, v in raw.items():
                    if k in text:
                        row[k] = v
                    elif v == "":
                        row[k] = None
                    elif k in optional_text:
                        row[k] = v
                    elif k in flags:
                        row[k] = v == "true"
                    elif k in integers:
                        row[k] = int(v)
                    else:
                        row[k] = float(v)
                rows.append(row)
    return rows


def _is_symlink_loop(path: Path) -> bool:
    try:
        os.stat(path)
    except OSError as err:
        return err.errno == errno.ELOOP
    return False


def input_file_problem(path) -> str | None:
    """What is wrong with ``path`` as an input file (a folder, a device, missing, empty, a symlink loop), or None if
    nothing."""
    path = Path(path)
    if _is_symlink_loop(path):
        return "a symlink loop (its links lead back to themselves)"
    if path.is_dir():
        return "is a folder, not a file"
    if not path.exists():
        return "file not found"
    if not path.is_file():
        return "not a regular file (a device, pipe or socket)"
    if path.stat().st_size == 0:
        return "the file is empty"
    return None


def output_file_problem(path) -> str | None:
    """What stops ``path`` from being written as a file (a folder, a symlink loop, a folder of it that is a file,
    missing or not writable), or None if nothing."""
    path = Path(path)
    if _is_symlink_loop(path):
        return "a symlink loop (its links lead back to themselves)"
    if path.is_dir():
        return "is a folder; give a file name"
    parent = Path(os.path.abspath(path)).parent
    ancestor = parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if ancestor.exists() and not ancestor.is_dir():
        return f"{ancestor} is a file, not a folder"
    if not parent.is_dir():
        return f"its folder {parent} does not exist"
    if not os.access(parent, os.W_OK) or parent.parts[1:2] in (("proc",), ("sys",), ("dev",)):
        return f"cannot write into its folder {parent}"
    return None


def decode_utf8(data: bytes) -> tuple[str | None, str | None]:
    """``data`` as text (a UTF-8 byte-order mark dropped), or None and the problem: where it is not UTF-8."""
    try:
        return data.decode("utf-8-sig"), None
    except UnicodeDecodeError as err:
        line = data.count(b"\n", 0, err.start) + 1
        byte = data[err.start : err.start + 1]
        return None, f"not UTF-8 text (line {line}, byte {err.start} is {byte!r}): save the file as UTF-8"
