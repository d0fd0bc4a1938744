"""Tabular forms of the results: the rows of Table 1 and of the refined roots, and their renderings.

The column names here are the project's published interface (CLI, pipeline outputs); they carry units.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from squeal_delay.stability.direct import StabilityAnalysis
    from squeal_delay.stability.spectrum import RefinedRoot

__all__ = [
    "STABILITY_COLUMNS",
    "ROOT_COLUMNS",
    "FREQUENCY_COLUMNS",
    "stability_rows",
    "frequency_rows",
    "root_rows",
    "stability_markdown",
    "stability_summary",
    "text_table",
    "rows_from_columns",
]

#: Columns of the crossing table (paper Table 1), in order.
STABILITY_COLUMNS = (
    "tau_s",
    "omega_rad_s",
    "freq_hz",
    "rekasius_T",
    "root_tendency",
    "unstable_before",
    "unstable_after",
)

#: Columns of the (omega, T) pairs of Eq. (3).
FREQUENCY_COLUMNS = ("omega_rad_s", "freq_hz", "rekasius_T", "root_tendency")

#: Columns of the refined-roots table.
ROOT_COLUMNS = ("real", "imag", "freq_hz", "residual")


#: Column -> attribute of :class:`squeal_delay.stability.direct.Crossing`, in :data:`STABILITY_COLUMNS` order.
_CROSSING_ATTRIBUTES = {
    "tau_s": "delay_s",
    "omega_rad_s": "omega_rad_s",
    "freq_hz": "freq_hz",
    "rekasius_T": "rekasius_T_s",
    "root_tendency": "root_tendency",
    "unstable_before": "unstable_before",
    "unstable_after": "unstable_after",
}


def _rows(items, columns: Sequence[str]) -> list[dict]:
    return [{c: getattr(item, _CROSSING_ATTRIBUTES[c]) for c in columns} for item in items]


def stability_rows(analysis: StabilityAnalysis) -> list[dict]:
    """One mapping per crossing (0 < tau <= tau_max), keyed by :data:`STABILITY_COLUMNS`."""
    return _rows(analysis.crossings, STABILITY_COLUMNS)


def frequency_rows(analysis: StabilityAnalysis) -> list[dict]:
    """One mapping per crossing frequency (the real pairs of Eq. (3)), keyed by :data:`FREQUENCY_COLUMNS`."""
    return _rows(analysis.frequencies, FREQUENCY_COLUMNS)


def root_rows(roots: Sequence[RefinedRoot]) -> list[dict]:
    """One mapping per refined root, keyed by :data:`ROOT_COLUMNS`."""
    return [{"real": r.real, "imag": r.imag, "freq_hz": r.freq_hz, "residual": r.residual} for r in roots]


def stability_summary(analysis: StabilityAnalysis) -> dict:
    """The analysis as one JSON-ready mapping (mode, regime, counts, pairs, crossings, intervals, notes)."""
    mode = analysis.mode
    return {
        "mode": {
            "natural_frequency_hz": mode.natural_frequency_hz,
            "damping_ratio": mode.damping_ratio,
            "coupling_per_s2": mode.coupling_per_s2,
            "natural_frequency_rad_s": mode.natural_frequency_rad_s,
            "damping_rate_1_s": mode.damping_rate_1_s,
        },
        "tau_max_s": analysis.tau_max_s,
        "regime": analysis.regime,
        "zero_root": analysis.zero_root,
        "unstable_at_zero_delay": analysis.unstable_at_zero_delay,
        "unstable_after_zero_delay": analysis.unstable_after_zero_delay,
        "frequencies": frequency_rows(analysis),
        "crossings": stability_rows(analysis),
        "stable_intervals_s": [list(iv) for iv in analysis.stable_intervals()],
        "notes": list(analysis.notes),
    }


def rows_from_columns(columns: dict) -> list[dict]:
    """Rows (one mapping per index) from equal-length column arrays; NaN becomes an empty cell."""
    names = list(columns)
    arrays = [np.asarray(columns[k]) for k in names]
    rows = []
    for values in zip(*arrays):
        row = {}
        for name, v in zip(names, values):
            v = v.item() if hasattr(v, "item") else v
            row[name] = None if isinstance(v, float) and v != v else v
        rows.append(row)
    return rows


def _fmt(value, digits: int = 6) -> str:
    if isinstance(value, int):
        return f"{value:+d}" if value else "0"
    return f"{value:.{digits}g}"


def stability_markdown(analysis: StabilityAnalysis) -> str:
    """Table 1 for readers: a Markdown table with the paper's columns, then the stable intervals."""
    mode = analysis.mode
    lines = [
        f"# Stability regions (paper Table 1) for f_n = {mode.natural_frequency_hz:g} Hz, "
        f"zeta = {mode.damping_ratio:g}, k_n = {mode.coupling_per_s2:g} 1/s^2",
        "",
        f"Unstable roots at tau = 0: {analysis.unstable_at_zero_delay}; "
        f"just after tau = 0: {analysis.unstable_after_zero_delay}.",
        "",
        "| tau (s) | RT | unstable roots before | unstable roots after | frequency (Hz) | omega (rad/s) | T (s) |",
        "|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for c in analysis.crossings:
        lines.append(
            f"| {c.delay_s:.6g} | {c.root_tendency:+d} | {c.unstable_before} | {c.unstable_after} | "
            f"{c.freq_hz:.6f} | {c.omega_rad_s:.5f} | {c.rekasius_T_s:.6g} |"
        )
    lines += ["", analysis.describe_intervals(), ""]
    for note in analysis.notes:
        lines.append(f"- {note}")
    return "\n".join(lines).rstrip("\n") + "\n"


def text_table(columns: Sequence[str], rows: Sequence[dict], formats: dict | None = None) -> str:
    """A plain aligned text table (for the CLI's ``table`` format)."""
    formats = formats or {}
    cells = [[formats.get(c, _fmt)(row[c]) if row[c] is not None else "" for c in columns] for row in rows]
    widths = [max([len(c)] + [len(r[i]) for r in cells]) for i, c in enumerate(columns)]
    out = ["  ".join(c.rjust(w) for c, w in zip(columns, widths))]
    out += ["  ".join(v.rjust(w) for v, w in zip(r, widths)) for r in cells]
    return "\n".join(out) + "\n"
