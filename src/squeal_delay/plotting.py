"""One figure style for the project, and deterministic saving (no dates, versions or paths in the files)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from squeal_delay.io import atomic_path  # noqa: E402

__all__ = ["STYLE", "save_figure", "plot_unstable_count"]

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
}


def save_figure(fig, path) -> Path:
    """Save ``fig`` to ``path`` (PNG or SVG by extension) atomically, with no date or software stamp."""
    fmt = Path(path).suffix.lstrip(".").lower()
    metadata = {"Software": None} if fmt == "png" else {"Date": None, "Creator": None} if fmt == "svg" else {}
    try:
        with atomic_path(path, suffix=f".{fmt}") as tmp, plt.rc_context(STYLE):
            fig.savefig(tmp, format=fmt, metadata=metadata)
    finally:
        plt.close(fig)
    return Path(path)


def plot_unstable_count(scan_csv, table_csv):
    """Number of roots in Re s > 0 over the delay (direct method, line; spectral count, dots) and the
    growth rate of the rightmost root (paper Sec. 3.1, Table 1)."""
    scan = pd.read_csv(scan_csv)
    table = pd.read_csv(table_csv)
    with plt.rc_context(STYLE):
        fig, (ax_count, ax_rate) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 5.0), height_ratios=(1.2, 1.0))
        tau_ms = scan["delay_s"] * 1e3
        steps_x = [0.0]
        first = table["unstable_before"].iloc[0] if len(table) else scan["unstable_count_direct"].iloc[-1]
        steps_y = [first]
        for tau, before, after in zip(table["tau_s"], table["unstable_before"], table["unstable_after"]):
            steps_x += [tau * 1e3, tau * 1e3]
            steps_y += [before, after]
        steps_x.append(tau_ms.iloc[-1])
        steps_y.append(steps_y[-1])
        ax_count.plot(steps_x, steps_y, color="C0", label="direct method (Sec. 2.2)")
        ax_count.plot(
            tau_ms, scan["unstable_count_spectral"], "o", ms=2.5, color="C1", label="collocation + Newton (independent)"
        )
        ax_count.set_ylabel("roots with Re s > 0")
        ax_count.legend(loc="upper left")
        ax_rate.plot(tau_ms, scan["rightmost_real_1_s"], color="C2")
        ax_rate.axhline(0.0, color="k", lw=0.8)
        ax_rate.set_ylabel("rightmost Re s (1/s)")
        ax_rate.set_xlabel("delay tau (ms)")
        for ax in (ax_count, ax_rate):
            for tau, rt in zip(table["tau_s"], table["root_tendency"]):
                ax.axvline(tau * 1e3, color="C3" if rt > 0 else "C0", lw=0.6, ls=":")
        fig.suptitle("Unstable roots over the delay (crossings dotted: red RT = +1, blue RT = -1)")
        fig.tight_layout()
    return fig
