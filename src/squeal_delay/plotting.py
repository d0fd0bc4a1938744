"""One figure style for the project, and deterministic saving (no dates, versions or paths in the files)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from squeal_delay.io import atomic_path  # noqa: E402

__all__ = [
    "STYLE",
    "plain",
    "save_figure",
    "plot_unstable_count",
    "plot_sweep",
    "plot_onset_frequency",
    "plot_chart",
    "plot_runs",
    "plot_contact_run",
    "plot_amplitude_vs_preload",
    "plot_delay_schedules",
    "plot_disappearance",
    "plot_delay_rising",
    "plot_signal",
    "plot_timefreq",
    "plot_map",
    "plot_propensity",
    "plot_orbit_branch",
    "plot_map_orbits",
]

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
    its ids are salted with the file's name, so two figures inlined in one page never share an id."""
    if not paths:
        raise ValueError("save_figure needs at least one path")
    try:
        for path in paths:
            fmt = Path(path).suffix.lstrip(".").lower()
            metadata = {"Software": None} if fmt == "png" else {"Date": None, "Creator": None} if fmt == "svg" else {}
            style = STYLE | {"svg.hashsalt": f"squeal-delay:{Path(path).name}"}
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


def plot_unstable_count(scan_csv, table_csv):
    """Number of roots in Re s > 0 over the delay (direct method, line; spectral count, dots) and the
    growth rate of the rightmost root (paper Sec. 3.1, Table 1)."""
    from squeal_delay.io import read_csv_columns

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

    from squeal_delay.io import read_csv_columns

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

    from squeal_delay.io import read_csv_columns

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

    from squeal_delay.io import read_columns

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


def _run_delay_label(path) -> str:
    """The delay a stored run was made with, from its metadata (all its digits), for a panel's title."""
    from squeal_delay.io import read_metadata

    metadata = read_metadata(path)
    if metadata is None:
        raise ValueError(f"{path}: the run records no metadata (written by an older squeal-delay?): rebuild it")
    return repr(float(metadata["parameters"]["delay_s"]))


def plot_runs(parquet_paths, title: str):
    """Figs 12, 13: displacement (µm) over time of linear runs, one panel per run, titled by the delay each run
    records in its metadata."""
    from squeal_delay.io import read_columns

    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(
            len(parquet_paths), 1, sharex=True, squeeze=False, figsize=(7.0, 2.2 + 1.6 * len(parquet_paths))
        )
        for ax, path in zip(axes[:, 0], parquet_paths):
            data = read_columns(path)
            ax.plot(data["t_s"], data["x_m"] * 1e6, lw=0.5, color="C0")
            ax.set_ylabel("x (µm)")
            ax.set_title(f"τ = {_run_delay_label(path)} s", fontsize=9)
        axes[-1, 0].set_xlabel("time (s)")
        fig.suptitle(title)
        fig.tight_layout()
    return fig


def plot_contact_run(parquet_path, delay_s: float, contact):
    """Fig. 16: the response with contact separation (a) and the net normal force (b)."""
    from squeal_delay.io import read_columns

    data = read_columns(parquet_path)
    with plt.rc_context(STYLE):
        fig, (ax_x, ax_n) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 5.0))
        ax_x.plot(data["t_s"], data["x_m"] * 1e6, lw=0.5, color="C0")
        ax_x.set_ylabel("x (µm)")
        ax_x.set_title("(a) displacement", fontsize=9)
        ax_n.plot(data["t_s"], data["normal_force_N"], lw=0.5, color="C1")
        ax_n.axhline(0.0, color="k", lw=0.6)
        ax_n.set_ylabel("net normal force N (N)")
        ax_n.set_xlabel("time (s)")
        ax_n.set_title("(b) net normal force: friction vanishes while N = 0", fontsize=9)
        fig.suptitle(
            f"Fig. 16: contact separation, τ = {delay_s:g} s, N0 = "
            f"{contact.normal_force_N:g} N (mu = {contact.friction_coefficient:g}, "
            f"m = {contact.modal_mass_kg:g} kg assumed)"
        )
        fig.tight_layout()
    return fig


def plot_amplitude_vs_preload(csv_path, delay_s: float):
    """Fig. 17: the largest displacement of the limit cycle against the preload, with the line through 0."""
    import numpy as np

    from squeal_delay.io import read_csv_columns

    data = read_csv_columns(csv_path)
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots()
        n0 = data["normal_force_N"]
        ax.plot(n0, data["max_amplitude_m"] * 1e6, "o", ms=4, color="C0", label="simulated (largest |x|)")
        slope = float(np.median(data["amplitude_per_force_m_N"]))
        ax.plot(
            [0, n0.max()],
            [0, slope * n0.max() * 1e6],
            color="0.4",
            lw=0.8,
            ls="--",
            label=f"proportional: {slope * 1e6:.4g} µm per N",
        )
        ax.set_xlabel("preload N0 (N)")
        ax.set_ylabel("maximum amplitude (µm)")
        ax.set_xlim(left=0)
        ax.set_ylim(bottom=0)
        ax.legend(loc="upper left")
        ax.set_title(f"Fig. 17: amplitude against preload, τ = {delay_s:g} s")
        fig.tight_layout()
    return fig


def plot_delay_schedules(falling, rising, threshold_s: float):
    """Fig. 19: tau(t) falling through the threshold (the paper's case) and rising through it (the reverse);
    ``falling`` and ``rising`` are (times, delays) in s."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots()
        for (t, tau), style, label in (
            (falling, "-", "falling (Fig. 19; squeal disappears)"),
            (rising, "--", "rising (reverse case; squeal starts)"),
        ):
            ax.plot(t, tau, style, label=label)
        ax.axhline(threshold_s, color="C3", lw=0.8, ls=":", label=f"threshold τ* = {threshold_s:.6g} s")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("delay τ (s)")
        # below the axes: the threshold line spans the plot's width, and a legend inside would cover it
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, fontsize=8)
        ax.set_title("Fig. 19: the delay changing with time")
        fig.tight_layout()
    return fig


def plot_disappearance(run_parquet, envelopes_parquet, summary_json):
    """Fig. 20: acceleration of the disappearance run (a); envelope against the frozen-delay prediction (b)."""
    import json

    from squeal_delay.io import read_columns

    run = read_columns(run_parquet)
    env = read_columns(envelopes_parquet)
    summary = json.loads(Path(summary_json).read_text())
    with plt.rc_context(STYLE):
        fig, (ax_a, ax_e) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 5.2))
        ax_a.plot(run["t_s"], run["a_m_s2"], lw=0.4, color="C0")
        ax_a.set_ylabel("acceleration (m/s²)")
        ax_a.set_title("(a) acceleration", fontsize=9)
        ax_e.semilogy(env["t_s"], env["simulated_envelope_m"] * 1e6, color="C0", lw=1.0, label="simulated envelope")
        ax_e.semilogy(
            env["t_s"], env["predicted_envelope_m"] * 1e6, color="C3", lw=1.0, ls="--", label="frozen-delay prediction"
        )
        for ax in (ax_a, ax_e):
            ax.axvline(summary["threshold_crossed_at_s"], color="0.5", lw=0.8, ls=":")
        ax_e.set_ylim(bottom=max(1e-6 * summary["bounded_level_m"] * 1e6, 1e-12))
        ax_e.set_ylabel("displacement envelope (µm)")
        ax_e.set_xlabel("time (s)")
        ax_e.legend(loc="lower left")
        ax_e.set_title(f"(b) envelope; dotted: τ crosses {summary['threshold_delay_s']:.6g} s", fontsize=9)
        fig.suptitle("Fig. 20: squeal disappearing as the delay falls (contact separation)")
        fig.tight_layout()
    return fig


def plot_delay_rising(run_parquet):
    """The reverse case of Sec. 4.2.2: displacement and delay as tau rises through the threshold."""
    from squeal_delay.io import read_columns

    run = read_columns(run_parquet)
    with plt.rc_context(STYLE):
        fig, (ax_x, ax_t) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 4.6), height_ratios=(2, 1))
        ax_x.plot(run["t_s"], run["a_m_s2"], lw=0.4, color="C0")
        ax_x.set_ylabel("acceleration (m/s²)")
        ax_t.plot(run["t_s"], run["delay_s"], color="C1")
        ax_t.set_ylabel("delay τ (s)")
        ax_t.set_xlabel("time (s)")
        fig.suptitle("Reverse case: the delay rises through the threshold and squeal starts")
        fig.tight_layout()
    return fig


def plot_signal(sig, label: str):
    """Fig. 21: a measured signal over time (by default the bundled stand-in, labelled as such)."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots()
        ax.plot(sig.t_s, sig.values, lw=0.3, color="C0")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("signal")
        ax.set_title(f"Fig. 21: {plain(label)}", fontsize=9)
        fig.tight_layout()
    return fig


def plot_timefreq(view, metrics: dict, label: str):
    """Figs 22, 23: (a) spectrogram with its ridge; (b) instantaneous frequency (Hilbert, zero crossings) around
    the bounding time, with the metrics drawn in. ``view`` is a
    :class:`squeal_delay.signals.timefreq.TimeFrequencyView`."""
    with plt.rc_context(STYLE):
        fig, (ax_s, ax_d) = plt.subplots(2, 1, figsize=(7.0, 6.0))
        top = view.power_db.max()
        mesh = ax_s.pcolormesh(
            view.spectrogram_t_s,
            view.spectrogram_f_hz,
            view.power_db - top,
            vmin=-60,
            vmax=0,
            shading="nearest",
            cmap="magma",
            rasterized=True,
        )
        fig.colorbar(mesh, ax=ax_s, label="power (dB re the loudest)", pad=0.02)
        ax_s.plot(view.ridge_t_s, view.ridge_f_hz, ".", ms=1.5, color="C2", label="ridge")
        ax_s.set_ylabel("frequency (Hz)")
        ax_s.set_xlabel("time (s)")
        ax_s.set_title(f"(a) spectrogram, {view.window_s:g} s Hann window (60 dB shown)", fontsize=9)
        # framed: unframed, its black label vanished on the dark spectrogram and its marker alone read as a stray
        # ridge point near 1910 Hz (the ridge itself has none there: tests/test_plotting.py)
        ax_s.legend(loc="upper right", fontsize=7, frameon=True, facecolor="white", framealpha=0.85, markerscale=4)
        ax_d.plot(view.hilbert_t_s, view.hilbert_f_hz, lw=0.6, color="C0", label="Hilbert")
        ax_d.plot(view.crossings_t_s, view.crossings_f_hz, ".", ms=2, color="C1", label="zero crossings")
        for key, color in (("f_grow_hz", "C2"), ("f_bounded_hz", "C3")):
            if metrics.get(key) is not None:
                ax_d.axhline(metrics[key], color=color, lw=0.8, ls="--", label=f"{key} = {metrics[key]:.1f}")
        if metrics.get("t_bounded_s") is not None:
            ax_d.axvline(metrics["t_bounded_s"], color="k", lw=0.8, ls=":", label="t_bounded")
        ax_d.set_xlabel("time (s)")
        ax_d.set_ylabel("instantaneous frequency (Hz)")
        ax_d.set_title("(b) detail around the bounding time", fontsize=9)
        ax_d.legend(loc="best", fontsize=7)
        fig.suptitle(plain(label), fontsize=10)
        fig.tight_layout()
    return fig


def plot_map(parquet_path, quantity: str, parameter: str, spacing: str, base_coupling_per_s2: float, curves=()):
    """A propensity map: ``quantity`` (amplitude_m or freq_hz) of the bounded cells over (delay, parameter);
    unbounded cells dark grey, not settled light grey, stable white; ``curves`` (factor, root tendency, l, delays
    over the parameter values) drawn over it: at k_n solid, at k_n / 2 dashed (the describing-function edge of
    the bounded band)."""
    import numpy as np
    from matplotlib.colors import LogNorm

    from squeal_delay.io import read_columns

    data = read_columns(parquet_path)
    delays = np.unique(data["delay_s"])
    values = np.unique(data["parameter_value"])
    shape = (len(values), len(delays))
    status = np.asarray(data["status"]).reshape(shape)
    q = np.asarray(data[quantity], dtype=float).reshape(shape)
    q = np.where(status == "bounded", q, np.nan)
    cat = np.select([status == "unbounded", status == "not settled"], [2.0, 1.0], np.nan)
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(7.0, 5.6))
        ax.pcolormesh(delays, values, cat, cmap="Greys", vmin=0, vmax=3, shading="nearest", rasterized=True)
        if quantity == "amplitude_m":
            mesh = ax.pcolormesh(
                delays, values, q * 1e6, norm=LogNorm(), cmap="viridis", shading="nearest", rasterized=True
            )
            label = "limit-cycle peak amplitude (µm)"
        else:
            mesh = ax.pcolormesh(delays, values, q, cmap="plasma", shading="nearest", rasterized=True)
            label = "frequency while bounded (Hz)"
        fig.colorbar(mesh, ax=ax).set_label(label)
        for factor, rt, _, d in curves:
            ax.plot(d, values, color="C3" if rt > 0 else "C0", lw=0.7, ls="-" if factor == 1.0 else "--")
        from matplotlib.lines import Line2D
        from matplotlib.patches import Patch

        handles = [
            Line2D([], [], color="C3", lw=0.9, label="crossing, roots move right (destabilizing)"),
            Line2D([], [], color="C0", lw=0.9, label="crossing, roots move left (stabilizing)"),
            Line2D([], [], color="0.3", lw=0.9, label="crossing curve at k_n"),
            Line2D([], [], color="0.3", lw=0.9, ls="--", label="at k_n/2 (describing-function band edge)"),
            Patch(facecolor=plt.get_cmap("Greys")(2 / 3), label="unbounded"),
            Patch(facecolor=plt.get_cmap("Greys")(1 / 3), label="not settled"),
            Patch(facecolor="white", edgecolor="0.6", label="stable"),
        ]
        if parameter == "coupling":
            ax.set_ylabel("integrated coefficient k_n (1/s²)")
            ax.axhline(base_coupling_per_s2, color="k", lw=0.6, ls=":")
            handles.insert(4, Line2D([], [], color="k", lw=0.6, ls=":", label="the configured mode's k_n"))
        else:
            ax.set_ylabel("preload N0 (N)")
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3, fontsize=6.5, frameon=False)
        ax.set_yscale("log" if spacing == "log" else "linear")
        ax.set_xlabel("delay τ (s)")
        ax.set_title("Propensity map over delay and " + ("k_n" if parameter == "coupling" else "preload"), fontsize=9)
        fig.tight_layout()
    return fig


def plot_propensity(csv_path, shown: int = 30):
    """The modes of a mode sheet ranked by their minimum destabilizing delay tau* (a), with the onset frequency
    of each (b): which mode squeals first as the delay grows, and at what pitch. At most ``shown`` modes are
    named in (a); (b) shows every mode that a delay can destabilize."""
    import numpy as np

    from squeal_delay.io import read_csv_columns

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


def plot_campaign_frequency(events, propensity: dict):
    """Each squeal event's centre frequency against its recording (one row of dots per recording, marker size
    by peak level), with the mode sheet's onset frequencies drawn across: which mode each event is."""
    import numpy as np

    names = list(dict.fromkeys(events["recording"])) if len(events) else []
    onset = np.asarray(propensity["onset_freq_hz"], dtype=float)
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(7.5, max(2.8, 1.4 + 0.3 * len(names))))
        for f, mode in zip(onset, propensity["mode"]):
            if np.isfinite(f):
                ax.axvline(f, color="0.6", lw=0.8, ls="--")
                ax.annotate(
                    plain(mode),
                    (f, 1.0),
                    xycoords=("data", "axes fraction"),
                    fontsize=6.5,
                    rotation=90,
                    va="top",
                    ha="right",
                    color="0.4",
                )
        if len(events):
            y = np.array([names.index(r) for r in events["recording"]])
            level = np.asarray(events["peak_level"], dtype=float)
            size = 15 + 60 * level / max(float(np.max(level)), 1e-300)
            ax.scatter(events["center_freq_hz"], y, s=size, color="C0", zorder=3)
        ax.set_yticks(range(len(names)), [plain(n) for n in names], fontsize=7)
        ax.set_ylim(-0.7, max(len(names), 1) - 0.3)
        ax.invert_yaxis()
        ax.set_xlabel("event centre frequency (Hz); dashed: onset frequency of each mode of the mode sheet")
        ax.set_title(f"{len(events)} squeal events in {len(names)} recordings with squeal", fontsize=9)
        fig.tight_layout()
    return fig


def plot_campaign_drops(events):
    """The distribution of the relative frequency drop from growth to the bounded squeal (Sec. 5's drop), over
    the events that show both."""
    import numpy as np

    drops = np.asarray(events["drop_rel"], dtype=float) * 100 if len(events) else np.zeros(0)
    drops = drops[np.isfinite(drops)]
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(5.5, 3.0))
        if len(drops):
            ax.hist(drops, bins=max(5, min(40, len(drops))), color="C0")
        ax.set_xlabel("frequency drop, growth to bounded (%)")
        ax.set_ylabel("events")
        ax.set_title(f"{len(drops)} events show growth and a plateau", fontsize=9)
        fig.tight_layout()
    return fig


def _segments(mask):
    """Index ranges [a, b) of the runs of True in ``mask``."""
    import numpy as np

    m = np.concatenate([[False], np.asarray(mask, dtype=bool), [False]])
    edges = np.flatnonzero(m[1:] != m[:-1])
    return list(zip(edges[::2], edges[1::2]))


def plot_orbit_branch(rows_csv, meta_json, checks_csv, parameter: str):
    """The branches of periodic orbits over the delay (s) or k_n: peak |x| (log scale) and frequency; stable
    orbits solid, unstable dashed, the describing function's amplitude dashed grey, long simulations as dots,
    each band's end (amplitude -> infinity or a bifurcation) dotted."""
    import json

    import numpy as np

    from squeal_delay.io import read_csv_columns

    rows = read_csv_columns(rows_csv)
    meta = json.loads(Path(meta_json).read_text())
    checks = read_csv_columns(checks_csv)
    key, scale, label = (
        ("delay_s", 1.0, "delay τ (s)") if parameter == "delay" else ("coupling_per_s2", 1.0, "k_n (1/s²)")
    )
    with plt.rc_context(STYLE):
        fig, (ax_a, ax_f) = plt.subplots(2, 1, figsize=(7.0, 6.0), sharex=True)
        for i, b in enumerate(meta):
            part = _rows_where(rows, rows["branch"] == b["branch"], order_by=key)
            if not len(part[key]):
                continue
            x = part[key] * scale
            amp = np.maximum(part["x_max_m"], -part["x_min_m"]) * 1e6
            stable = part["stable"].astype(bool)
            color = f"C{i % 10}"
            name = f"born at {b['birth'] * scale:.6g} ({b['birth_freq_hz']:.0f} Hz)"
            for flag, style in ((True, "-"), (False, "--")):
                for a, e in _segments(stable == flag):
                    lo, hi = max(a - 1, 0) if flag is False else a, e
                    ax_a.plot(x[lo:hi], amp[lo:hi], color=color, ls=style, lw=1.2, label=name if flag else None)
                    ax_f.plot(x[lo:hi], part["freq_hz"][lo:hi], color=color, ls=style, lw=1.2)
                    name = None
            df = part["df_x_max_m"].astype(float) * 1e6
            ax_a.plot(x, df, color="0.55", ls="--", lw=0.9, label="describing function" if i == 0 else None)
            if b["band_end_value"] is not None:
                for ax in (ax_a, ax_f):
                    ax.axvline(b["band_end_value"] * scale, color=color, ls=":", lw=0.8)
            dots = _rows_where(checks, checks["branch"] == b["branch"])
            if len(dots["branch"]):
                ax_a.plot(
                    dots["parameter_value"] * scale,
                    dots["amplitude_m"] * 1e6,
                    "o",
                    ms=3.5,
                    color="k",
                    label="long simulation" if i == 0 else None,
                )
                ax_f.plot(dots["parameter_value"] * scale, dots["freq_hz"], "o", ms=3.5, color="k")
        ax_a.set_yscale("log")
        ax_a.set_ylabel("peak |x| of the orbit (µm)")
        ax_f.set_ylabel("frequency (Hz)")
        ax_f.set_xlabel(label)
        if parameter == "coupling":
            ax_f.set_xscale("log")
        ax_a.legend(loc="best", fontsize=7)
        ax_a.set_title(
            "Limit cycles as periodic orbits: stable solid, unstable dashed; dotted: end of the bounded band",
            fontsize=9,
        )
        fig.tight_layout()
    return fig


#: The categories of :func:`plot_map_orbits`, in drawing order: (label, simulation statuses, orbit statuses).
ORBIT_MAP_CATEGORIES = (
    ("stable orbit, simulation bounded", ("bounded",), ("stable orbit",)),
    ("stable orbit, simulation not settled (slow)", ("not settled",), ("stable orbit",)),
    ("stable orbit above the simulations' bound", ("unbounded",), ("stable orbit",)),
    ("no stable orbit, simulation unbounded", ("unbounded",), ("no orbit", "unstable orbit")),
    ("no stable orbit, simulation not settled", ("not settled",), ("no orbit", "unstable orbit")),
    ("no stable orbit, simulation bounded", ("bounded",), ("no orbit", "unstable orbit")),
    ("not computed (|k_n| ≥ ω_n²)", ("bounded", "not settled", "unbounded"), ("not computed",)),
)


def plot_map_orbits(map_parquet, orbit_parquet, parameter: str, spacing: str):
    """The propensity map's cells by what the orbit computation and the simulation say, side by side."""
    import numpy as np
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    from squeal_delay.io import read_columns

    data = read_columns(map_parquet)
    orbits = read_columns(orbit_parquet)
    delays = np.unique(data["delay_s"])
    values = np.unique(data["parameter_value"])
    shape = (len(values), len(delays))
    sim = np.asarray(data["status"])
    orb = np.asarray(orbits["orbit_status"])
    cat = np.full(len(sim), np.nan)
    for k, (_, s_ok, o_ok) in enumerate(ORBIT_MAP_CATEGORIES):
        cat[np.isin(sim, s_ok) & np.isin(orb, o_ok)] = k
    colors = ["#2a9d8f", "#e9c46a", "#f4a261", "#555555", "#9b5de5", "#e63946", "#a8c5da"]
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(7.0, 5.4))
        ax.pcolormesh(
            delays,
            values,
            cat.reshape(shape),
            cmap=ListedColormap(colors),
            vmin=-0.5,
            vmax=len(colors) - 0.5,
            shading="nearest",
            rasterized=True,
        )
        counts = [int(np.sum(cat == k)) for k in range(len(colors))]
        handles = [
            Patch(color=c, label=f"{name} ({n})")
            for c, (name, _, _), n in zip(colors, ORBIT_MAP_CATEGORIES, counts)
            if n
        ]
        handles.append(Patch(facecolor="white", edgecolor="0.6", label="equilibrium stable"))
        ax.legend(handles=handles, loc="lower left", fontsize=7, frameon=True)
        ax.set_ylabel("integrated coefficient k_n (1/s²)" if parameter == "coupling" else "preload N0 (N)")
        ax.set_yscale("log" if spacing == "log" else "linear")
        ax.set_xlabel("delay τ (s)")
        ax.set_title("Each cell's periodic orbit beside its simulation", fontsize=9)
        fig.tight_layout()
    return fig
