"""Figures of the stability analysis (Sec. 2.2-3.4): the unstable-root count, the sweeps of Figs 7-10, the onset
frequency of Fig. 14, the exact charts and the mode sheet's ranking.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from squeal_delay.io import read_columns, read_csv_columns
from squeal_delay.plotting.style import STYLE, _numbers

__all__ = ["plot_unstable_count", "plot_sweep", "plot_onset_frequency", "plot_chart", "plot_propensity"]


def plot_unstable_count(scan_csv, table_csv):
    """Number of roots in Re s > 0 over the delay (direct method, line; spectral count, dots) and the
    growth rate of the rightmost root (paper Sec. 3.1, Table 1)."""

    scan = read_csv_columns(scan_csv)
    table = read_csv_columns(table_csv)
    with plt.rc_context(STYLE):
        fig, (ax_count, ax_rate) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 5.0), height_ratios=(1.2, 1.0))
        tau_s = scan["delay_s"]
        steps_x = [0.0]
        first = table["unstable_before"][0] if len(table["tau_s"]) else scan["unstable_count_direct"][-1]
        steps_y = [first]
        for tau, before, after in zip(table["tau_s"], table["unstable_before"], table["unstable_after"]):
            steps_x += [tau, tau]
            steps_y += [before, after]
        steps_x.append(tau_s[-1])
        steps_y.append(steps_y[-1])
        ax_count.plot(steps_x, steps_y, color="C0", label="direct method (Sec. 2.2)")
        ax_count.plot(
            tau_s, scan["unstable_count_spectral"], "o", ms=2.5, color="C1", label="collocation + Newton (independent)"
        )
        ax_count.set_ylabel("roots with Re s > 0")
        ax_count.legend(loc="upper left")
        ax_rate.plot(tau_s, scan["rightmost_real_1_s"], color="C2")
        ax_rate.axhline(0.0, color="k", lw=0.8)
        ax_rate.set_ylabel("rightmost Re s (1/s)")
        ax_rate.set_xlabel("delay τ (s)")
        for ax in (ax_count, ax_rate):
            for tau, rt in zip(table["tau_s"], table["root_tendency"]):
                ax.axvline(tau, color="C3" if rt > 0 else "C0", lw=0.6, ls=":")
        fig.suptitle("Unstable roots over the delay (crossings dotted: red RT = +1, blue RT = -1)")
        fig.tight_layout()
    return fig


_SWEEP_LABELS = {
    "natural_frequency": ("natural frequency f_n (Hz)", "linear"),
    "damping_ratio": ("damping ratio ζ", "log"),
    "coupling": ("integrated coefficient k_n (1/s²)", "log"),
}


_BOUNDARY_STYLE = {
    "no_crossing": ("C2", "no crossing: stable for every delay"),
    "unstable_at_zero_delay": ("C3", "unstable already at τ = 0"),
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

    import numpy as np

    data = read_csv_columns(csv_path)
    summary = json.loads(Path(json_path).read_text())
    column = summary["column"]
    label, scale = _SWEEP_LABELS[summary["parameter"]]
    x = data[column]
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots()
        if kind == "min_delay":
            tau = np.where(data["min_delay_s"] < float("inf"), data["min_delay_s"], np.nan)
            ax.plot(x, tau, color="C0", lw=1.5, label="τ* (direct method, closed form)")
            ax.set_ylabel("minimum destabilizing delay τ* (s)")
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
        _shade_boundaries(ax, summary, float(x[0]), float(x[-1]))
        ax.set_xscale(scale)
        ax.set_xlim(float(x[0]), float(x[-1]))
        ax.set_xlabel(label)
        mode = summary["base_mode"]
        ax.set_title(
            f"{title}: f_n = {mode['natural_frequency_hz']:g} Hz, ζ = {mode['damping_ratio']:g}, "
            f"k_n = {mode['coupling_per_s2']:g} 1/s² (swept: {summary['parameter']})"
        )
        ax.legend(loc="best")
        fig.tight_layout()
    return fig


def plot_onset_frequency(csv_path, table_csv, sim_csv=None):
    """Fig. 14: frequency (Hz) and growth rate (1/s) of the rightmost root over the delay, with the crossing
    frequencies of Table 1 at the ends and, if given, the simulated frequencies and growth rates over it."""
    import numpy as np

    data = read_csv_columns(csv_path)
    table = read_csv_columns(table_csv)
    sim = read_csv_columns(sim_csv) if sim_csv is not None else None
    with plt.rc_context(STYLE):
        fig, (ax_f, ax_g) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 5.0))
        tau_s = data["delay_s"]
        ax_f.plot(tau_s, data["freq_hz"], color="C0", label="rightmost root (continuation)")
        for freq in sorted(set(np.round(table["freq_hz"], 6).tolist())):
            ax_f.axhline(freq, color="0.6", ls=":", lw=0.8)
            ax_f.annotate(f"{freq:.2f} Hz", (tau_s[-1], freq), fontsize=7, ha="right", va="bottom")
        if sim is not None:
            ax_f.plot(
                sim["delay_s"], sim["psd_freq_hz"], "o", ms=4, mfc="none", color="C1", label="simulated, PSD peak"
            )
            ax_f.plot(sim["delay_s"], sim["fitted_freq_hz"], "x", ms=4, color="C3", label="simulated, fit")
        ax_f.set_ylabel("frequency (Hz)")
        ax_f.legend(loc="upper right")
        ax_g.plot(tau_s, data["growth_rate_1_s"], color="C2")
        if sim is not None:
            ax_g.plot(sim["delay_s"], sim["fitted_growth_rate_1_s"], "x", ms=4, color="C3")
        ax_g.axhline(0.0, color="k", lw=0.8)
        ax_g.set_ylabel("growth rate Re s (1/s)")
        ax_g.set_xlabel("delay τ (s)")
        fig.suptitle("Fig. 14: the unstable root between the first two crossings")
        fig.tight_layout()
    return fig


def plot_chart(counts_npy, axes_json, curves_parquet):
    """An exact stability chart: unstable-root count over (delay, parameter), crossing curves drawn over it
    (red: RT = +1, blue: RT = -1), the base mode as a line with the marked delays."""
    import json

    import numpy as np
    from matplotlib.colors import BoundaryNorm, ListedColormap

    counts = np.load(counts_npy, allow_pickle=False)
    axes = json.loads(Path(axes_json).read_text())
    curves = read_columns(curves_parquet)
    d = axes["delay_s"]
    tau = np.linspace(d["start"], d["stop"], d["points"])
    v = axes["values"]
    spaced = np.geomspace if v["spacing"] == "log" else np.linspace
    values = spaced(v["start"], v["stop"], v["points"])
    label = _SWEEP_LABELS[axes["parameter"]][0]
    field = {"natural_frequency": "natural_frequency_hz", "damping_ratio": "damping_ratio"}.get(
        axes["parameter"], "coupling_per_s2"
    )
    mode = axes["base_mode"]
    marked = axes.get("marked_delays_s", [])
    top = int(counts.max())
    colors = ["#ffffff"] + [plt.get_cmap("viridis_r")(k / max(top, 1)) for k in range(1, top + 1)]
    cmap = ListedColormap(colors)
    norm = BoundaryNorm(np.arange(-0.5, top + 1.5), cmap.N)
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(7.0, 5.0))
        mesh = ax.pcolormesh(tau, values, counts, cmap=cmap, norm=norm, shading="nearest", rasterized=True)
        cbar = fig.colorbar(mesh, ax=ax, ticks=range(0, top + 1, max(1, top // 10)))
        cbar.set_label("roots with Re s > 0 (white: stable)")
        for k in np.unique(curves["curve"]):
            one = curves["curve"] == k
            rt = curves["root_tendency"][one][0]
            ax.plot(curves["delay_s"][one], curves["parameter_value"][one], color="C3" if rt > 0 else "C0", lw=0.7)
        base_value = mode[field]
        ax.axhline(base_value, color="k", lw=0.6, ls="--", label="the configured mode")
        ax.plot([], [], color="C3", lw=0.9, label="crossing, RT = +1 (destabilizing)")
        ax.plot([], [], color="C0", lw=0.9, label="crossing, RT = -1 (stabilizing)")
        if marked:
            ax.plot(
                np.asarray(marked),
                [base_value] * len(marked),
                "k^",
                ms=4,
                label=f"paper's mode, delays {', '.join(f'{t:g}' for t in marked)} s",
            )
        ax.legend(loc="lower right", fontsize=7, frameon=True, facecolor="white", framealpha=0.85)
        ax.set_yscale(v["spacing"] if v["spacing"] == "log" else "linear")
        ax.set_xlabel("delay τ (s)")
        ax.set_ylabel(label)
        ax.set_xlim(tau[0], tau[-1])
        ax.set_ylim(values[0], values[-1])
        ax.set_title("Exact stability chart: roots with Re s > 0 over delay and " + label.split(" (")[0])
        fig.tight_layout()
    return fig


def plot_propensity(csv_path, shown: int = 30):
    """The modes of a mode sheet ranked by their minimum destabilizing delay tau* (a), with the onset frequency
    of each (b): which mode squeals first as the delay grows, and at what pitch. At most ``shown`` modes are
    named in (a); (b) shows every mode that a delay can destabilize."""
    import numpy as np

    data = read_csv_columns(csv_path, text_columns=("mode", "label"))
    tau = _numbers(data["min_delay_s"])
    onset = _numbers(data["onset_freq_hz"])  # empty where undefined
    order = np.argsort(tau, kind="stable")
    first = order[:shown]
    with plt.rc_context(STYLE):
        fig, (ax_r, ax_f) = plt.subplots(
            1, 2, figsize=(9.0, max(3.2, 1.2 + 0.22 * len(first))), width_ratios=(1.4, 1.0)
        )
        finite = np.isfinite(tau[first])
        shown_tau = np.where(finite, tau[first], np.nan)
        y = np.arange(len(first))[::-1]
        ax_r.barh(y, np.nan_to_num(shown_tau), color=np.where(tau[first] == 0, "C3", "C0"))
        names = [f"{data['mode'][i]}  ({data['natural_frequency_hz'][i]:g} Hz)" for i in first]
        ax_r.set_yticks(y, names, fontsize=7)
        for yy, i, t in zip(y, first, shown_tau):
            if tau[i] == 0:
                text = "unstable at τ = 0"
            elif not np.isfinite(tau[i]):
                text = "no delay destabilizes it"
            else:
                text = f"{t:.4g} s, {onset[i]:.1f} Hz"
            ax_r.annotate(
                text,
                (0 if not np.isfinite(t) else t, yy),
                xytext=(3, 0),
                textcoords="offset points",
                va="center",
                fontsize=6.5,
            )
        ax_r.set_xlabel("minimum destabilizing delay τ* (s)")
        more = f" (first {len(first)} of {len(tau)})" if len(tau) > len(first) else ""
        ax_r.set_title(f"(a) modes by τ*, first to squeal on top{more}", fontsize=9)
        ok = np.isfinite(tau) & (tau > 0) & np.isfinite(onset)
        ax_f.plot(tau[ok], onset[ok], "o", ms=3, color="C0")
        ax_f.set_xlabel("τ* (s)")
        ax_f.set_ylabel("onset frequency (Hz)")
        ax_f.set_title(f"(b) pitch at onset ({int(ok.sum())} modes)", fontsize=9)
        fig.tight_layout()
    return fig
