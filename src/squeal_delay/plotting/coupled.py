"""Figures of coupled models (beyond the paper): the exact stability chart over the friction coefficient and the
delay, with its crossing curves and the flutter boundary, drawn from the files ``coupled-chart`` writes."""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from squeal_delay.io import read_columns, read_csv_columns
from squeal_delay.plotting.style import STYLE, plain

__all__ = ["plot_friction_chart"]


def plot_friction_chart(counts_parquet, curves_csv, chart_json):
    """The unstable-root count over (mu, tau), the crossing curves tau_l(mu) (red: destabilizing, blue:
    stabilizing) and the flutter boundary mu* of the delay-free model (dashed)."""
    import numpy as np
    from matplotlib.colors import BoundaryNorm, ListedColormap

    counts = read_columns(counts_parquet)
    curves = read_csv_columns(curves_csv)
    summary = json.loads(Path(chart_json).read_text())
    mu = np.unique(counts["friction_coefficient"])
    tau = np.unique(counts["delay_s"])
    grid = counts["unstable_roots"].reshape(len(mu), len(tau))
    top = int(grid.max())
    colors = ["#ffffff"] + [plt.get_cmap("viridis_r")(k / max(top, 1)) for k in range(1, top + 1)]
    cmap = ListedColormap(colors)
    norm = BoundaryNorm(np.arange(-0.5, top + 1.5), cmap.N)
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(7.0, 5.0))
        mesh = ax.pcolormesh(mu, tau * 1e3, grid.T, cmap=cmap, norm=norm, shading="nearest", rasterized=True)
        cbar = fig.colorbar(mesh, ax=ax, ticks=range(0, top + 1, max(1, top // 10)))
        cbar.set_label("roots with Re s > 0 (white: stable)")
        rt = np.asarray(curves["root_tendency"], dtype=float)
        x = np.asarray(curves["friction_coefficient"], dtype=float)
        y = np.asarray(curves["delay_s"], dtype=float) * 1e3
        ax.plot(x[rt > 0], y[rt > 0], ".", color="C3", ms=1.5, label="crossing, RT = +1 (destabilizing)")
        ax.plot(x[rt < 0], y[rt < 0], ".", color="C0", ms=1.5, label="crossing, RT = -1 (stabilizing)")
        flutter = summary.get("flutter_coefficient")
        if flutter is not None:
            ax.axvline(flutter, color="k", lw=0.8, ls="--", label=f"flutter without delay, mu* = {flutter:.4g}")
        ax.set_xlabel("friction coefficient mu")
        ax.set_ylabel("delay tau (ms)")
        ax.set_title(plain(f"{summary.get('model', 'model')}: exact stability over (mu, tau)"))
        ax.legend(loc="upper right", fontsize=7, markerscale=6)
        fig.tight_layout()
    return fig
