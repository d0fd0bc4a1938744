"""One figure style for the project, and deterministic saving (no dates, versions or paths in the files)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from squeal_delay.io import atomic_path  # noqa: E402

__all__ = ["STYLE", "save_figure", "plot_unstable_count", "plot_sweep", "plot_onset_frequency", "plot_chart"]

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


_SWEEP_LABELS = {
    "natural_frequency": ("natural frequency f_n (Hz)", "linear"),
    "damping_ratio": ("damping ratio zeta", "log"),
    "coupling": ("integrated coefficient k_n (1/s^2)", "log"),
}
_BOUNDARY_STYLE = {
    "no_crossing": ("C2", "no crossing: stable for every delay"),
    "unstable_at_zero_delay": ("C3", "unstable already at tau = 0"),
}


def _shade_boundaries(ax, summary: dict, x_lo: float, x_hi: float) -> None:
    for b in summary["boundaries"]:
        if not b["in_range"]:
            continue
        color, label = _BOUNDARY_STYLE[b["kind"]]
        ax.axvline(b["value"], color=color, ls="--", lw=1.0)
        lo, hi = (x_lo, b["value"]) if b["side"] == "below" else (b["value"], x_hi)
        ax.axvspan(lo, hi, color=color, alpha=0.08, lw=0, label=f"{label} ({b['value']:.4g})")


def plot_sweep(csv_path, json_path, kind: str):
    """Figs 7, 9, 10 (``kind='min_delay'``: tau* over the swept parameter) and Fig. 8
    (``kind='onset_frequency'``: the frequency at onset, with f = f_n for reference), boundaries shaded."""
    import json

    data = pd.read_csv(csv_path)
    summary = json.loads(Path(json_path).read_text())
    column = summary["column"]
    label, scale = _SWEEP_LABELS[summary["parameter"]]
    x = data[column]
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots()
        if kind == "min_delay":
            tau = data["min_delay_s"].where(data["min_delay_s"] < float("inf"))
            ax.plot(x, tau * 1e3, color="C0", lw=1.5, label="tau* (direct method, closed form)")
            ax.set_ylabel("minimum destabilizing delay tau* (ms)")
            title = {"natural_frequency": "Fig. 7", "damping_ratio": "Fig. 9", "coupling": "Fig. 10"}[
                summary["parameter"]
            ]
        elif kind == "onset_frequency":
            ax.plot(x, data["onset_freq_hz"], color="C0", lw=1.5, label="frequency at onset")
            ax.plot(x, x, color="0.5", ls=":", lw=1.0, label="f = f_n")
            ax.set_ylabel("frequency of the unstable root at onset (Hz)")
            title = "Fig. 8"
        else:
            raise ValueError(f"kind must be 'min_delay' or 'onset_frequency', got {kind!r}")
        _shade_boundaries(ax, summary, float(x.iloc[0]), float(x.iloc[-1]))
        ax.set_xscale(scale)
        ax.set_xlim(float(x.iloc[0]), float(x.iloc[-1]))
        ax.set_xlabel(label)
        mode = summary["base_mode"]
        ax.set_title(
            f"{title}: f_n = {mode['natural_frequency_hz']:g} Hz, zeta = {mode['damping_ratio']:g}, "
            f"k_n = {mode['coupling_per_s2']:g} 1/s^2 (swept: {summary['parameter']})"
        )
        ax.legend(loc="best")
        fig.tight_layout()
    return fig


def plot_onset_frequency(csv_path, table_csv):
    """Fig. 14: frequency (Hz) and growth rate (1/s) of the rightmost root over the delay, with the crossing
    frequencies of Table 1 at the ends."""
    data = pd.read_csv(csv_path)
    table = pd.read_csv(table_csv)
    with plt.rc_context(STYLE):
        fig, (ax_f, ax_g) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 5.0))
        tau_ms = data["delay_s"] * 1e3
        ax_f.plot(tau_ms, data["freq_hz"], color="C0", label="rightmost root (continuation)")
        for freq in sorted(set(table["freq_hz"].round(6))):
            ax_f.axhline(freq, color="0.6", ls=":", lw=0.8)
            ax_f.annotate(f"{freq:.2f} Hz", (tau_ms.iloc[-1], freq), fontsize=7, ha="right", va="bottom")
        ax_f.set_ylabel("frequency (Hz)")
        ax_f.legend(loc="upper right")
        ax_g.plot(tau_ms, data["growth_rate_1_s"], color="C2")
        ax_g.axhline(0.0, color="k", lw=0.8)
        ax_g.set_ylabel("growth rate Re s (1/s)")
        ax_g.set_xlabel("delay tau (ms)")
        fig.suptitle("Fig. 14: the unstable root between the first two crossings")
        fig.tight_layout()
    return fig


def plot_chart(counts_npy, axes_json, marked_delays_s=()):
    """An exact stability chart: unstable-root count over (delay, parameter), crossing curves drawn over it
    (red: RT = +1, blue: RT = -1), the paper's mode as a line with the marked delays."""
    import json

    import numpy as np
    from matplotlib.colors import BoundaryNorm, ListedColormap

    from squeal_delay.sensitivity import SWEEP_PARAMETERS, SweepSpec, sweep_values
    from squeal_delay.stability import crossing_delay_curves

    counts = np.load(counts_npy, allow_pickle=False)
    axes = json.loads(Path(axes_json).read_text())
    d = axes["delay_s"]
    tau = np.linspace(d["start"], d["stop"], d["points"])
    v = axes["values"]
    values = sweep_values(SweepSpec(axes["parameter"], v["start"], v["stop"], v["points"], v["spacing"]))
    label, scale = _SWEEP_LABELS[axes["parameter"]]
    field = SWEEP_PARAMETERS[axes["parameter"]][0]
    mode = dict(axes["base_mode"])
    top = int(counts.max())
    colors = ["#ffffff"] + [plt.get_cmap("viridis_r")(k / max(top, 1)) for k in range(1, top + 1)]
    cmap = ListedColormap(colors)
    norm = BoundaryNorm(np.arange(-0.5, top + 1.5), cmap.N)
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(7.0, 5.0))
        mesh = ax.pcolormesh(tau * 1e3, values, counts, cmap=cmap, norm=norm, shading="nearest", rasterized=True)
        cbar = fig.colorbar(mesh, ax=ax, ticks=range(0, top + 1, max(1, top // 10)))
        cbar.set_label("roots with Re s > 0 (white: stable)")
        args = dict(mode)
        args[field] = values
        for rt, _, delays in crossing_delay_curves(
            args["natural_frequency_hz"], args["damping_ratio"], args["coupling_per_s2"], d["stop"]
        ):
            ax.plot(delays * 1e3, values, color="C3" if rt > 0 else "C0", lw=0.7)
        paper_value = mode[field]
        ax.axhline(paper_value, color="k", lw=0.6, ls="--")
        ax.plot(
            np.asarray(marked_delays_s) * 1e3,
            [paper_value] * len(marked_delays_s),
            "k^",
            ms=4,
            label=f"paper's mode, delays {', '.join(f'{t * 1e3:g}' for t in marked_delays_s)} ms",
        )
        ax.set_yscale(scale)
        ax.set_xlabel("delay tau (ms)")
        ax.set_ylabel(label)
        ax.set_xlim(tau[0] * 1e3, tau[-1] * 1e3)
        ax.set_ylim(values[0], values[-1])
        ax.legend(loc="lower right", fontsize=7, frameon=True)
        ax.set_title("Exact stability chart: crossing curves red (RT = +1) and blue (RT = -1)")
        fig.tight_layout()
    return fig
