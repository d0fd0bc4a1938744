"""Figures of the simulations (Sec. 4): the linear runs of Figs 12-13, contact separation (Figs 16-17), the delay
ramps of Figs 18-20, and the propensity maps.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from squeal_delay.errors import InputError
from squeal_delay.io import read_columns, read_csv_columns, read_metadata
from squeal_delay.plotting.style import STYLE

__all__ = [
    "plot_runs",
    "plot_contact_run",
    "plot_amplitude_vs_preload",
    "plot_delay_schedules",
    "plot_disappearance",
    "plot_delay_rising",
    "plot_map",
]


def _run_delay_label(path) -> str:
    """The delay a stored run was made with, from its metadata (all its digits), for a panel's title."""

    metadata = read_metadata(path)
    if metadata is None:
        raise InputError(
            f"{path}: the run records no metadata (written by an older squeal-delay?): rebuild it", parameter="path"
        )
    return repr(float(metadata["parameters"]["delay_s"]))


def plot_runs(parquet_paths, title: str):
    """Figs 12, 13: displacement (µm) over time of linear runs, one panel per run, titled by the delay each run
    records in its metadata."""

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


def plot_map(parquet_path, quantity: str, parameter: str, spacing: str, base_coupling_per_s2: float, curves=()):
    """A propensity map: ``quantity`` (amplitude_m or freq_hz) of the bounded cells over (delay, parameter);
    unbounded cells dark grey, not settled light grey, stable white; ``curves`` (factor, root tendency, l, delays
    over the parameter values) drawn over it: at k_n solid, at k_n / 2 dashed (the describing-function edge of
    the bounded band)."""
    import numpy as np
    from matplotlib.colors import LogNorm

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
