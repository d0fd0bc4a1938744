"""One figure style for every figure, and saving that gives the same bytes twice (no dates, no paths, text kept
as text in SVG).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from squeal_delay.io import atomic_path  # noqa: E402

__all__ = ["STYLE", "plain", "save_figure"]


#: rcParams applied to every figure of the project.
STYLE = {
    "figure.figsize": (7.0, 4.2),
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "font.size": 9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.frameon": False,
    "svg.hashsalt": "squeal-delay",
    "svg.fonttype": "none",
}


def plain(text: str) -> str:
    """A user's text as matplotlib should show it, literally: ``$`` would start mathtext (and a malformed
    formula stop the figure)."""
    return str(text).replace("$", r"\$")


def save_figure(fig, *paths) -> Path:
    """Save ``fig`` to each of ``paths`` (PNG or SVG by extension) atomically, with no date or software stamp;
    returns the first path.

    SVG keeps its text as text (``svg.fonttype = none``: sharp, searchable, drawn in the reader's sans-serif);
    its ids are salted with the file's name, so two figures inlined in one page never share an id.

    A save with a layout engine draws the figure twice, once to lay it out and once to render it: a layout that
    is already fixed (``tight_layout()`` leaves a placeholder engine) is not laid out again. The files are those
    of matplotlib's own savefig, byte for byte."""
    from matplotlib.layout_engine import PlaceHolderLayoutEngine

    if not paths:
        raise ValueError("save_figure needs at least one path")
    try:
        for path in paths:
            fmt = Path(path).suffix.lstrip(".").lower()
            metadata = {"Software": None} if fmt == "png" else {"Date": None, "Creator": None} if fmt == "svg" else {}
            style = STYLE | {"svg.hashsalt": f"squeal-delay:{Path(path).name}"}
            if isinstance(fig.get_layout_engine(), PlaceHolderLayoutEngine):
                fig.set_layout_engine(None)  # laid out already: the same positions, one draw less
            with atomic_path(path, suffix=f".{fmt}") as tmp, plt.rc_context(style):
                fig.savefig(tmp, format=fmt, metadata=metadata)
    finally:
        plt.close(fig)
    return Path(paths[0])


def _numbers(column):
    """A column as floats, NaN where a cell is not a number (pandas' ``to_numeric(errors="coerce")``)."""
    import numpy as np

    def number(v):
        try:
            return float(v)
        except (TypeError, ValueError):
            return np.nan

    return np.array([number(v) for v in column], dtype=float)


def _rows_where(columns: dict, mask, order_by: str | None = None) -> dict:
    """The rows of a table (column arrays) where ``mask`` holds, in ascending ``order_by`` if given (stable)."""
    import numpy as np

    idx = np.nonzero(np.asarray(mask, dtype=bool))[0]
    if order_by is not None:
        idx = idx[np.argsort(columns[order_by][idx], kind="stable")]
    return {k: v[idx] for k, v in columns.items()}


def _segments(mask):
    """Index ranges [a, b) of the runs of True in ``mask``."""
    import numpy as np

    m = np.concatenate([[False], np.asarray(mask, dtype=bool), [False]])
    edges = np.flatnonzero(m[1:] != m[:-1])
    return list(zip(edges[::2], edges[1::2]))
