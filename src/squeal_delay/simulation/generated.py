"""Compiled kernels written out as source for one model size (:mod:`squeal_delay.simulation.coupled_lanes`,
:mod:`squeal_delay.simulation.coupled_unrolled`): where each module goes, and how it is imported.

A generated module is written to the user's cache folder (``$SQUEAL_DELAY_CACHE``, else
``$XDG_CACHE_HOME/squeal-delay`` or ``~/.cache/squeal-delay``) under ``kernels/``, named by a hash of its text, and
imported from there, so that numba caches its compiled code beside it as it does for the package's own modules
(where that folder cannot be written, the temporary folder's ``squeal-delay-<uid>/kernels``).
A file is written only when missing or different (atomically: jobs that generate it at once write the same text),
so that its time stamp, which numba's cache checks, stays put.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
from pathlib import Path

__all__ = ["cache_folder", "load_generated"]

_MODULES: dict = {}


def cache_folder() -> Path:
    """Where generated kernels are written."""
    root = os.environ.get("SQUEAL_DELAY_CACHE")
    if root:
        return Path(root)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base, "squeal-delay")


def _written(folder: Path, name: str, text: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.py"
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        tmp = folder / f".{name}.{os.getpid()}.tmp"
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    return path


def load_generated(prefix: str, text: str):
    """The module of source ``text``, written (if need be) as ``<prefix>_<hash>.py`` and imported once."""
    name = f"{prefix}_{hashlib.sha256(text.encode()).hexdigest()[:16]}"
    if name in _MODULES:
        return _MODULES[name]
    try:
        path = _written(cache_folder() / "kernels", name, text)
    except OSError:  # a cache folder that cannot be written (a read-only home on a cluster): the temporary folder
        import tempfile

        path = _written(Path(tempfile.gettempdir(), f"squeal-delay-{os.getuid()}", "kernels"), name, text)
    spec = importlib.util.spec_from_file_location(f"_squeal_delay_generated.{name}", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    _MODULES[name] = module
    return module
