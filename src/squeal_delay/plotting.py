"""One figure style for the project, and deterministic saving (no dates, versions or paths in the files)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from squeal_delay.io import atomic_path  # noqa: E402

__all__ = [
    "STYLE",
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


def plot_onset_frequency(csv_path, table_csv, sim_csv=None):
    """Fig. 14: frequency (Hz) and growth rate (1/s) of the rightmost root over the delay, with the crossing
    frequencies of Table 1 at the ends and, if given, the simulated frequencies and growth rates over it."""
    data = pd.read_csv(csv_path)
    table = pd.read_csv(table_csv)
    sim = pd.read_csv(sim_csv) if sim_csv is not None else None
    with plt.rc_context(STYLE):
        fig, (ax_f, ax_g) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 5.0))
        tau_ms = data["delay_s"] * 1e3
        ax_f.plot(tau_ms, data["freq_hz"], color="C0", label="rightmost root (continuation)")
        for freq in sorted(set(table["freq_hz"].round(6))):
            ax_f.axhline(freq, color="0.6", ls=":", lw=0.8)
            ax_f.annotate(f"{freq:.2f} Hz", (tau_ms.iloc[-1], freq), fontsize=7, ha="right", va="bottom")
        if sim is not None:
            ax_f.plot(
                sim["delay_s"] * 1e3, sim["psd_freq_hz"], "o", ms=4, mfc="none", color="C1", label="simulated, PSD peak"
            )
            ax_f.plot(sim["delay_s"] * 1e3, sim["fitted_freq_hz"], "x", ms=4, color="C3", label="simulated, fit")
        ax_f.set_ylabel("frequency (Hz)")
        ax_f.legend(loc="upper right")
        ax_g.plot(tau_ms, data["growth_rate_1_s"], color="C2")
        if sim is not None:
            ax_g.plot(sim["delay_s"] * 1e3, sim["fitted_growth_rate_1_s"], "x", ms=4, color="C3")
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


def _tau_label(path) -> str:
    stem = Path(path).stem
    return stem.split("_tau", 1)[1].split("_", 1)[0] if "_tau" in stem else stem


def plot_runs(parquet_paths, title: str):
    """Figs 12, 13: displacement (um) over time of linear runs, one panel per run."""
    from squeal_delay.io import read_columns

    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(
            len(parquet_paths), 1, sharex=True, squeeze=False, figsize=(7.0, 2.2 + 1.6 * len(parquet_paths))
        )
        for ax, path in zip(axes[:, 0], parquet_paths):
            data = read_columns(path)
            ax.plot(data["t_s"], data["x_m"] * 1e6, lw=0.5, color="C0")
            ax.set_ylabel("x (um)")
            ax.set_title(f"tau = {_tau_label(path)} s", fontsize=9)
        axes[-1, 0].set_xlabel("time (s)")
        fig.suptitle(title)
        fig.tight_layout()
    return fig


def plot_contact_run(parquet_path, contact: dict):
    """Fig. 16: the response with contact separation (a) and the net normal force (b)."""
    from squeal_delay.io import read_columns

    data = read_columns(parquet_path)
    with plt.rc_context(STYLE):
        fig, (ax_x, ax_n) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 5.0))
        ax_x.plot(data["t_s"], data["x_m"] * 1e6, lw=0.5, color="C0")
        ax_x.set_ylabel("x (um)")
        ax_x.set_title("(a) displacement", fontsize=9)
        ax_n.plot(data["t_s"], data["normal_force_N"], lw=0.5, color="C1")
        ax_n.axhline(0.0, color="k", lw=0.6)
        ax_n.set_ylabel("net normal force N (N)")
        ax_n.set_xlabel("time (s)")
        ax_n.set_title("(b) net normal force: friction vanishes while N = 0", fontsize=9)
        fig.suptitle(
            f"Fig. 16: contact separation, tau = {_tau_label(parquet_path)} s, N0 = "
            f"{contact['normal_force_N']:g} N (mu = {contact['friction_coefficient']:g}, "
            f"m = {contact['modal_mass_kg']:g} kg assumed)"
        )
        fig.tight_layout()
    return fig


def plot_amplitude_vs_preload(csv_path, contact: dict):
    """Fig. 17: the largest displacement of the limit cycle against the preload, with the line through 0."""
    import numpy as np

    data = pd.read_csv(csv_path)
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
            label=f"proportional: {slope * 1e6:.4g} um per N",
        )
        ax.set_xlabel("preload N0 (N)")
        ax.set_ylabel("maximum amplitude (um)")
        ax.set_xlim(left=0)
        ax.set_ylim(bottom=0)
        ax.legend(loc="upper left")
        ax.set_title(f"Fig. 17: amplitude against preload, tau = {contact['delay_s']:g} s")
        fig.tight_layout()
    return fig


def plot_delay_schedules(falling: dict, rising: dict, threshold_s: float):
    """Fig. 19: tau(t) falling through the threshold (the paper's case) and rising through it (the reverse)."""
    import numpy as np

    from squeal_delay.simulations import ramp_schedule

    with plt.rc_context(STYLE):
        fig, ax = plt.subplots()
        for sc, style, label in (
            (falling, "-", "falling (Fig. 19; squeal disappears)"),
            (rising, "--", "rising (reverse case; squeal starts)"),
        ):
            sched = ramp_schedule(sc["tau_initial_s"], sc["ramp_start_s"], sc["ramp_rate_s_per_s"], sc["tau_final_s"])
            t = np.linspace(0.0, sc["duration_s"], 801)
            ax.plot(t, sched.at(t) * 1e3, style, label=label)
        ax.axhline(threshold_s * 1e3, color="C3", lw=0.8, ls=":", label=f"threshold tau* = {threshold_s * 1e3:.5f} ms")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("delay tau (ms)")
        ax.legend(loc="best")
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
        ax_a.set_ylabel("acceleration (m/s^2)")
        ax_a.set_title("(a) acceleration", fontsize=9)
        ax_e.semilogy(env["t_s"], env["simulated_envelope_m"] * 1e6, color="C0", lw=1.0, label="simulated envelope")
        ax_e.semilogy(
            env["t_s"], env["predicted_envelope_m"] * 1e6, color="C3", lw=1.0, ls="--", label="frozen-delay prediction"
        )
        for ax in (ax_a, ax_e):
            ax.axvline(summary["threshold_crossed_at_s"], color="0.5", lw=0.8, ls=":")
        ax_e.set_ylim(bottom=max(1e-6 * summary["bounded_level_m"] * 1e6, 1e-12))
        ax_e.set_ylabel("displacement envelope (um)")
        ax_e.set_xlabel("time (s)")
        ax_e.legend(loc="lower left")
        ax_e.set_title(f"(b) envelope; dotted: tau crosses {summary['threshold_delay_s'] * 1e3:.5f} ms", fontsize=9)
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
        ax_x.set_ylabel("acceleration (m/s^2)")
        ax_t.plot(run["t_s"], run["delay_s"] * 1e3, color="C1")
        ax_t.set_ylabel("tau (ms)")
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
        ax.set_title(f"Fig. 21: {label}", fontsize=9)
        fig.tight_layout()
    return fig


def plot_timefreq(
    values, sampling_rate_hz: float, metrics: dict, window_s: float, hop_s: float, detail_halfwidth_s: float, label: str
):
    """Figs 22, 23: (a) spectrogram with its ridge; (b) instantaneous frequency (Hilbert, zero crossings) around
    the bounding time, with the metrics drawn in."""
    import numpy as np

    from squeal_delay.timefreq import bandpass, hilbert_frequency, ridge, spectrogram, zero_crossing_frequency

    fs = sampling_rate_hz
    f_c = metrics["details"]["center_freq_hz"]
    spec = spectrogram(values, fs, window_s, hop_s)
    f_lo, f_hi = 0.85 * f_c, 1.15 * f_c
    f_ridge, p_ridge = ridge(spec, f_lo, f_hi)
    band = bandpass(values, fs, 0.75 * f_c, 1.25 * f_c)
    env, f_inst = hilbert_frequency(band, fs)
    tz, fz = zero_crossing_frequency(band, fs)
    t = np.arange(len(values)) / fs
    t_b = metrics.get("t_bounded_s") or float(t[np.argmax(env)])
    with plt.rc_context(STYLE):
        fig, (ax_s, ax_d) = plt.subplots(2, 1, figsize=(7.0, 6.0))
        sel = (spec.f_hz >= f_lo) & (spec.f_hz <= f_hi)
        power_db = 10 * np.log10(spec.power[sel] + 1e-30)
        top = power_db.max()
        ax_s.pcolormesh(
            spec.t_s,
            spec.f_hz[sel],
            power_db,
            vmin=top - 60,
            vmax=top,
            shading="nearest",
            cmap="magma",
            rasterized=True,
        )
        loud = p_ridge >= 1e-4 * p_ridge.max()
        ax_s.plot(spec.t_s[loud], f_ridge[loud], ".", ms=1.5, color="C2", label="ridge")
        ax_s.set_ylabel("frequency (Hz)")
        ax_s.set_xlabel("time (s)")
        ax_s.set_title(f"(a) spectrogram, {window_s * 1e3:g} ms Hann window (60 dB shown)", fontsize=9)
        ax_s.legend(loc="upper right", fontsize=7)
        near = (t >= t_b - detail_halfwidth_s) & (t <= t_b + detail_halfwidth_s) & (env > 0.05 * env.max())
        ax_d.plot(t[near], f_inst[near], lw=0.6, color="C0", label="Hilbert")
        keepz = (tz >= t_b - detail_halfwidth_s) & (tz <= t_b + detail_halfwidth_s)
        keepz &= np.interp(tz, t, env) > 0.05 * env.max()
        ax_d.plot(tz[keepz], fz[keepz], ".", ms=2, color="C1", label="zero crossings")
        for key, color in (("f_grow_hz", "C2"), ("f_bounded_hz", "C3")):
            if metrics.get(key) is not None:
                ax_d.axhline(metrics[key], color=color, lw=0.8, ls="--", label=f"{key} = {metrics[key]:.1f}")
        if metrics.get("t_bounded_s") is not None:
            ax_d.axvline(metrics["t_bounded_s"], color="k", lw=0.8, ls=":", label="t_bounded")
        ax_d.set_xlabel("time (s)")
        ax_d.set_ylabel("instantaneous frequency (Hz)")
        ax_d.set_title("(b) detail around the bounding time", fontsize=9)
        ax_d.legend(loc="best", fontsize=7)
        fig.suptitle(label, fontsize=10)
        fig.tight_layout()
    return fig


def plot_map(parquet_path, quantity: str, mode: dict, maps: dict):
    """A propensity map: ``quantity`` (amplitude_m or freq_hz) of the bounded cells over (delay, parameter);
    unbounded cells dark grey, not settled light grey, stable white; the exact crossing curves at k_n (solid)
    and at k_n / 2 (dashed: the describing-function edge of the bounded band) drawn over it."""
    import numpy as np
    from matplotlib.colors import LogNorm

    from squeal_delay.io import read_columns
    from squeal_delay.maps import map_axes, map_spec_from_config
    from squeal_delay.stability import crossing_delay_curves

    data = read_columns(parquet_path)
    spec = map_spec_from_config(maps, 1e-5)
    values, delays = map_axes(spec)
    shape = (spec.points, spec.tau_points)
    status = np.asarray(data["status"]).reshape(shape)
    q = np.asarray(data[quantity], dtype=float).reshape(shape)
    q = np.where(status == "bounded", q, np.nan)
    cat = np.select([status == "unbounded", status == "not settled"], [2.0, 1.0], np.nan)
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(7.0, 5.0))
        ax.pcolormesh(delays * 1e3, values, cat, cmap="Greys", vmin=0, vmax=3, shading="nearest", rasterized=True)
        if quantity == "amplitude_m":
            mesh = ax.pcolormesh(
                delays * 1e3, values, q * 1e6, norm=LogNorm(), cmap="viridis", shading="nearest", rasterized=True
            )
            label = "limit-cycle peak amplitude (um)"
        else:
            mesh = ax.pcolormesh(delays * 1e3, values, q, cmap="plasma", shading="nearest", rasterized=True)
            label = "frequency while bounded (Hz)"
        fig.colorbar(mesh, ax=ax).set_label(label)
        if maps["parameter"] == "coupling":
            for factor, ls in ((1.0, "-"), (0.5, "--")):
                for rt, _, d in crossing_delay_curves(
                    mode["natural_frequency_hz"], mode["damping_ratio"], values * factor, spec.tau_max_s
                ):
                    ax.plot(d * 1e3, values, color="C3" if rt > 0 else "C0", lw=0.7, ls=ls)
            ax.set_ylabel("integrated coefficient k_n (1/s^2)")
            ax.axhline(mode["coupling_per_s2"], color="k", lw=0.6, ls=":")
        else:
            ax.set_ylabel("preload N0 (N)")
        ax.set_yscale("log" if spec.spacing == "log" else "linear")
        ax.set_xlabel("delay tau (ms)")
        ax.set_title(
            "Propensity map: white stable, light grey not settled, dark grey unbounded\n"
            "crossing curves at k_n (solid) and k_n/2 (dashed)",
            fontsize=9,
        )
        fig.tight_layout()
    return fig
