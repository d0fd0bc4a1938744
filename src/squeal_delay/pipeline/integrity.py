"""Cheap checks that a pipeline output is whole, so that a damaged one is rebuilt rather than trusted.

Every output of the pipeline is written to a temporary name and renamed into place, and Snakemake marks the
outputs of a job that did not finish as incomplete. What neither catches is a file damaged afterwards: a copy
cut short, a full disk during a sync, a truncation by hand. :func:`damage` recognises those from the file's
structure, reading only a few bytes of the large formats:

- Parquet: the ``PAR1`` magic at both ends and a footer length that fits in the file;
- NPY: a readable header whose shape and data type account for exactly the bytes that follow it;
- PNG: the signature and a closing ``IEND`` chunk;
- JSON and notebooks: text that parses;
- CSV: text that ends with a line end (every table the pipeline writes does).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

__all__ = ["CHECKED_SUFFIXES", "OUTPUT_SUFFIXES", "FOLDER_PROBLEM", "damage", "damaged_files", "unwritable_folders"]

#: File endings :func:`damage` knows how to check.
CHECKED_SUFFIXES = (".parquet", ".npy", ".png", ".svg", ".json", ".ipynb", ".csv")

#: The endings of the files the pipeline writes: a folder named so stands where a file belongs.
OUTPUT_SUFFIXES = (*CHECKED_SUFFIXES, ".md", ".html", ".tsv", ".wav", ".flac", ".tdms", ".mf4", ".uff")

#: What :func:`damaged_files` says of such a folder.
FOLDER_PROBLEM = "a folder where the pipeline writes a file"

_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_PNG_END = b"IEND\xaeB`\x82"


def _parquet(head: bytes, tail: bytes, size: int) -> str | None:
    if size < 12 or head[:4] != b"PAR1" or tail[-4:] != b"PAR1":
        return "not a whole Parquet file (the PAR1 marks at its start and end are missing)"
    footer = int.from_bytes(tail[-8:-4], "little")
    if footer > size - 12:
        return f"not a whole Parquet file (its footer claims {footer} bytes of a {size}-byte file)"
    return None


def _npy(path: Path, size: int) -> str | None:
    with open(path, "rb") as handle:
        try:
            version = np.lib.format.read_magic(handle)
            reader = np.lib.format.read_array_header_1_0 if version == (1, 0) else np.lib.format.read_array_header_2_0
            shape, _, dtype = reader(handle)
        except (ValueError, OSError) as err:
            return f"not a readable NPY file ({err})"
        offset = handle.tell()
    if dtype.hasobject:
        return "an NPY file of objects (the pipeline writes numbers only)"
    needed = int(np.prod(shape, dtype=np.int64)) * dtype.itemsize
    if size - offset != needed:
        return f"its header declares {needed} bytes of data, the file holds {size - offset}"
    return None


def damage(path) -> str | None:
    """What is wrong with the pipeline output ``path``, or None if it looks whole (or is of a kind not checked)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in CHECKED_SUFFIXES:
        return None
    size = path.stat().st_size
    if size == 0:
        return "the file is empty"
    if suffix == ".npy":
        return _npy(path, size)
    with open(path, "rb") as handle:
        head = handle.read(16)
        handle.seek(max(0, size - 16))
        tail = handle.read(16)
    if suffix == ".parquet":
        return _parquet(head, tail, size)
    if suffix == ".png":
        if head[:8] != _PNG_SIGNATURE or tail[-8:] != _PNG_END:
            return "not a whole PNG image (its signature or closing IEND chunk is missing)"
        return None
    if suffix == ".svg":
        if not (head.lstrip().startswith((b"<?xml", b"<svg")) and tail.rstrip().endswith(b"</svg>")):
            return "not a whole SVG image (its opening or its closing </svg> is missing)"
        return None
    if suffix == ".csv":
        return None if tail.endswith(b"\n") else "the table does not end with a line end (cut short)"
    try:  # .json, .ipynb: small enough to parse
        json.loads(path.read_bytes().decode("utf-8"))
    except (UnicodeDecodeError, ValueError) as err:
        return f"not readable JSON ({err.__class__.__name__}: {str(err)[:80]})"
    return None


def damaged_files(root, skip=("logs", "benchmarks")) -> list[tuple[Path, str]]:
    """Every file under ``root`` that :func:`damage` finds damaged, with the problem, in path order; and every
    folder named with the ending of a file the pipeline writes (:data:`OUTPUT_SUFFIXES`), which Snakemake would
    otherwise take for its output, up to date.

    Folders named in ``skip`` directly under ``root`` and hidden files (temporaries being written) are left out.
    """
    root = Path(root)
    found = []
    if not root.is_dir():
        return found
    for folder, dirs, files in os.walk(root):
        if Path(folder) == root:
            dirs[:] = [d for d in dirs if d not in skip]
        dirs.sort()
        for name in dirs:  # a folder named as a file the pipeline writes (mkdir where a table was): not an output
            if Path(name).suffix.lower() in OUTPUT_SUFFIXES:
                found.append((Path(folder) / name, FOLDER_PROBLEM))
        dirs[:] = [d for d in dirs if Path(d).suffix.lower() not in OUTPUT_SUFFIXES]
        for name in sorted(files):
            if name.startswith("."):
                continue
            path = Path(folder) / name
            try:
                problem = damage(path)
            except OSError as err:
                problem = f"cannot be read ({err.strerror})"
            if problem is not None:
                found.append((path, problem))
    return found


def unwritable_folders(root) -> list[tuple[Path, str]]:
    """The folders under ``root`` (and ``root``) that a file cannot be created in, each with the system's reason.

    Each is tried by creating and removing a temporary file: permissions do not tell (root may write anywhere but
    into an immutable folder, ``chattr +i``; a read-only mount refuses everyone). A job writing there failed with
    a traceback, and Snakemake's own clean-up after it with another.
    """
    import tempfile

    found = []
    root = Path(root)
    if not root.is_dir():
        return found
    for folder, dirs, _ in os.walk(root):
        dirs.sort()
        try:
            with tempfile.TemporaryFile(dir=folder, prefix=".write-probe."):
                pass
        except OSError as err:
            found.append((Path(folder), err.strerror or str(err)))
            dirs.clear()  # what is under it is not the pipeline's to write either
    return found
