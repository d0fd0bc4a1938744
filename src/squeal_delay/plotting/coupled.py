"""Figures of coupled models (beyond the paper), drawn from the files the rules and ``coupled-chart`` write: the
exact stability chart over the friction coefficient and the delay, with its crossing curves and the flutter
boundary; the CEA picture extended by the delay; the unstable modes' shapes."""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from squeal_delay.io import read_columns, read_csv_columns
from squeal_delay.plotting.style import STYLE, plain

__all__ = [
    "plot_cea",
    "plot_coupled_map",
    "plot_coupled_orbit_branch",
    "plot_coupled_runs",
    "plot_friction_chart",
    "plot_onset_mode",
]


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
        own = summary.get("friction_coefficient")
        if own is not None:
            ax.axvline(own, color="0.4", lw=0.8, ls=":", label=f"the model's mu = {own:.4g}")
        ax.set_xlabel("friction coefficient mu")
        ax.set_ylabel("delay tau (ms)")
        ax.set_title(plain(f"{summary.get('model', 'model')}: exact stability over (mu, tau)"))
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, fontsize=7, markerscale=6, frameon=False)
        fig.tight_layout()
    return fig


def plot_cea(table_parquet, summary_json):
    """The CEA picture extended by the delay: the real parts (top) and frequencies (bottom) of the rightmost roots
    against the friction coefficient, at tau = 0 (black) and at each delay of the summary (a colour each), with
    the flutter boundary mu* (dashed) and the model's own mu (dotted). The axes span the modes' window, up to 1.6
    times the highest delay-free frequency."""
    import numpy as np

    table = read_columns(table_parquet)
    summary = json.loads(Path(summary_json).read_text())
    with plt.rc_context(STYLE):
        fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.0, 6.0), sharex=True)
        for k, tau in enumerate(summary["delays_s"]):
            at = table["delay_s"] == tau
            mu, re, f = table["friction_coefficient"][at], table["real_1_s"][at], table["freq_hz"][at]
            color = "k" if tau == 0 else f"C{k - 1}"
            label = "tau = 0 (CEA)" if tau == 0 else f"tau = {tau * 1e3:.4g} ms"
            size = 1.5 if tau == 0 else 3.0
            top.plot(mu, re, ".", color=color, ms=size, label=label)
            bottom.plot(mu, f, ".", color=color, ms=size)
        top.axhline(0.0, color="0.5", lw=0.6)
        flutter, own = summary.get("flutter_coefficient"), summary.get("friction_coefficient")
        for ax in (top, bottom):
            if flutter is not None:
                ax.axvline(flutter, color="k", lw=0.8, ls="--", label=f"flutter without delay, mu* = {flutter:.5g}")
            if own is not None:
                ax.axvline(own, color="0.4", lw=0.8, ls=":", label=f"the model's mu = {own:.4g}")
        note = "" if flutter is not None else " (no flutter without delay in the range)"
        top.set_title(plain(f"{summary['model']}: rightmost roots against mu{note}"))
        top.set_ylabel("Re s (1/s)")
        bottom.set_ylabel("Im s / 2 pi (Hz)")
        bottom.set_xlabel("friction coefficient mu")
        # the window of the modes: up to 1.6 times the highest delay-free frequency (the delay's own chain of roots,
        # far left and up, lies outside it)
        zero = table["delay_s"] == 0
        f_top = 1.6 * float(np.nanmax(table["freq_hz"][zero]))
        inside = (table["freq_hz"] <= f_top) & np.isfinite(table["real_1_s"])
        re = table["real_1_s"][inside]
        pad = 0.08 * max(float(np.ptp(re)), 1e-9 * f_top)
        top.set_ylim(float(np.min(re)) - pad, max(float(np.max(re)), 0.0) + pad)
        bottom.set_ylim(0.0, f_top)
        top.legend(loc="best", fontsize=7, markerscale=4)
        fig.tight_layout()
    return fig


def plot_onset_mode(stability_json, cea_json):
    """The unstable modes' shapes: each degree of freedom's participation (bars) and phase (diamonds, right axis)
    in the mode that crosses at the delay margin and in the delay-free flutter pair at mu*, where each exists."""
    import numpy as np

    stability = json.loads(Path(stability_json).read_text())
    cea = json.loads(Path(cea_json).read_text())
    modes = []
    if stability.get("onset_mode"):
        margin, f = stability["delay_margin_s"], stability["onset_freq_hz"]
        modes.append((f"onset at tau = {margin * 1e3:.5g} ms, {f:.6g} Hz", stability["onset_mode"]))
    if cea.get("flutter_mode"):
        mu, f = cea["flutter_coefficient"], abs(cea["flutter_root"]["freq_hz"])
        modes.append((f"flutter at mu* = {mu:.5g}, tau = 0, {f:.6g} Hz", cea["flutter_mode"]))
    names = list(cea["dof_names"])
    x = np.arange(len(names))
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(7.0, 4.0))
        phase_ax = ax.twinx()
        width = 0.8 / max(len(modes), 1)
        for k, (label, mode) in enumerate(modes):
            at = x - 0.4 + width * (k + 0.5)
            share = [mode[n]["participation"] for n in names]
            phase = [np.degrees(np.angle(complex(mode[n]["real"], mode[n]["imag"]))) for n in names]
            ax.bar(at, share, width, color=f"C{k}", label=label)
            phase_ax.plot(at, phase, "D", color=f"C{k}", mec="k", ms=4)
        if not modes:
            ax.text(
                0.5,
                0.5,
                "no unstable mode: no delay margin > 0, no flutter in the range",
                ha="center",
                transform=ax.transAxes,
            )
        ax.set_xticks(x, [plain(n) for n in names])
        ax.set_ylabel("participation (share of kinetic energy)")
        ax.set_ylim(0, 1.05)
        phase_ax.set_ylabel("phase (deg, diamonds)")
        phase_ax.set_ylim(-180, 180)
        phase_ax.set_yticks([-180, -90, 0, 90, 180])
        ax.set_title(plain(f"{cea['model']}: the unstable modes' shapes"))
        if modes:
            ax.legend(loc="upper right", fontsize=7)
        fig.tight_layout()
    return fig


def plot_coupled_runs(runs: dict, summary_json):
    """A coupled model's time runs (``runs``: the stored columns by kind, ``linear`` and ``contact``): (a) the linear
    run's |x| per degree of freedom on a log scale beside the growth exp(Re s t) of the rightmost root; (b) the run
    with contact separation, x per degree of freedom; (c) its last 10 ms with each contact's normal force."""
    import numpy as np

    summary = json.loads(Path(summary_json).read_text(encoding="utf-8"))
    names = summary["dof_names"]
    contact = runs.get("contact")
    rows = 3 if contact is not None else 1
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(rows, 1, figsize=(7.0, 2.6 * rows + 0.4), squeeze=False)
        ax = axes[0, 0]
        lin = runs["linear"]
        t = np.asarray(lin["t_s"])
        peak = 0.0
        for k, name in enumerate(names):
            x = np.abs(np.asarray(lin[f"x_{name}_m"]))
            ax.semilogy(t, np.where(x > 0, x, np.nan), lw=0.5, color=f"C{k}", label=plain(name))
            peak = max(peak, float(np.nanmax(x)))
        root = summary["linear"]["rightmost_root"]
        ax.semilogy(t, peak * np.exp(root["real_1_s"] * (t - t[-1])), "k--", lw=0.8,
                    label=f"exp(Re s t), Re s = {root['real_1_s']:.4g} 1/s ({root['freq_hz']:.5g} Hz)")  # fmt: skip
        first = t[np.argmax(t > 0.0)]  # the dashed line's value where the run starts to respond, a decade below
        ax.set_ylim(max(peak * np.exp(root["real_1_s"] * (first - t[-1])) / 10.0, peak * 1e-30), peak * 10)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("|x| (m)")
        errors = summary["linear"]
        ax.set_title(
            plain(f"(a) linear, tau = {summary['delay_s'] * 1e3:.4g} ms: fitted growth within "
                  f"{errors['growth_rel_error']:.1e}, pitch within {errors['freq_rel_error']:.1e} of the root"),
            fontsize=9,
        )  # fmt: skip
        ax.legend(loc="upper left", fontsize=7, framealpha=0.9)
        if contact is not None:
            t = np.asarray(contact["t_s"])
            ax = axes[1, 0]
            for k, name in enumerate(names):
                ax.plot(t, np.asarray(contact[f"x_{name}_m"]) * 1e6, lw=0.4, color=f"C{k}", label=plain(name))
            ax.set_xlabel("t (s)")
            ax.set_ylabel("x (um)")
            c = summary["contact"]
            pitch = "" if c["pitch_hz"] is None else f", {c['pitch_hz']:.5g} Hz"
            ax.set_title(plain(f"(b) with contact separation: settled {c['settled']}{pitch}"), fontsize=9)
            ax.legend(loc="upper right", fontsize=7)
            ax = axes[2, 0]
            last = t > t[-1] - 0.01
            for k, name in enumerate(names):
                ax.plot(t[last] * 1e3, np.asarray(contact[f"x_{name}_m"])[last] * 1e6, lw=0.8, color=f"C{k}")
            ax.set_xlabel("t (ms)")
            ax.set_ylabel("x (um)")
            force = ax.twinx()
            for i, key in enumerate(k for k in contact if k.startswith("normal_force_")):
                force.plot(t[last] * 1e3, np.asarray(contact[key])[last], lw=0.8, ls=":", color=f"C{i + len(names)}",
                           label=plain(key.replace("normal_force_", "N ").replace("_N", " (N)")))  # fmt: skip
            force.set_ylabel("normal force (N)")
            force.legend(loc="upper right", fontsize=7)
            shares = ", ".join(f"{n} open {100 * v:.0f}%" for n, v in c["open_share"].items())
            ax.set_title(plain(f"(c) the last 10 ms: {shares}"), fontsize=9)
        fig.tight_layout()
    return fig


def plot_coupled_map(table_parquet, curves_csv, summary_json):
    """A coupled map (``coupled_map_gather``'s table and summary, ``coupled_map_plan``'s crossings): (a) the peak
    |x| of the largest degree of freedom over the last window of each bounded run (grey: unbounded; crossed: not
    settled in its longest run; white: stable, the sampled stable cells ringed), (b) its pitch; over both the exact
    crossings (red: destabilizing, blue: stabilizing) and, over mu, the delay-free flutter boundary mu* (dashed)."""
    import numpy as np
    from matplotlib.colors import LogNorm

    table = read_columns(table_parquet)
    curves = read_csv_columns(curves_csv)
    summary = json.loads(Path(summary_json).read_text())
    friction = summary["kind"] == "friction"
    values = np.unique(table["parameter_value"])
    tau = np.unique(table["delay_s"])
    shape = (len(values), len(tau))
    status = np.asarray(table["status"]).reshape(shape)
    amp_cols = [k for k in table if k.startswith("amplitude_") and k.endswith("_m")]
    amp = np.max(np.stack([np.asarray(table[k], dtype=float) for k in amp_cols]), axis=0).reshape(shape)
    freq = np.asarray(table["freq_hz"], dtype=float).reshape(shape)
    role = np.asarray(table["role"]).reshape(shape)
    settled = (status == "bounded") | ((status == "not settled") & (role == "unstable"))
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, 2, figsize=(10.0, 4.6), sharey=True)
        for ax, data, label, kw in (
            (axes[0], np.where(settled, amp * 1e6, np.nan), "peak |x| of the last window (um), largest DOF",
             {"norm": LogNorm(), "cmap": "magma_r"}),
            (axes[1], np.where(settled, freq, np.nan), "pitch of the last window (Hz)", {"cmap": "viridis"}),
        ):  # fmt: skip
            grey = np.where(status == "unbounded", 1.0, np.nan)
            ax.pcolormesh(tau * 1e3, values, grey, cmap="Greys", vmin=0, vmax=2.5, shading="nearest", rasterized=True)
            if np.isfinite(data).any():
                mesh = ax.pcolormesh(tau * 1e3, values, data, shading="nearest", rasterized=True, **kw)
                fig.colorbar(mesh, ax=ax).set_label(label)
            rows, cols = np.nonzero((status == "not settled") & (role == "unstable"))
            ax.plot(tau[cols] * 1e3, values[rows], "x", color="0.3", ms=3, label="not settled in the longest run")
            rows, cols = np.nonzero(role == "stable_check")
            ax.plot(tau[cols] * 1e3, values[rows], "o", mfc="none", color="C2", ms=5, label="stable cell run: decays")
            rt = np.asarray(curves["root_tendency"], dtype=float)
            x = np.asarray(curves["delay_s"], dtype=float) * 1e3
            y = np.asarray(curves["parameter_value"], dtype=float)
            ax.plot(x[rt > 0], y[rt > 0], ".", color="C3", ms=2, label="exact crossing, destabilizing")
            ax.plot(x[rt < 0], y[rt < 0], ".", color="C0", ms=2, label="exact crossing, stabilizing")
            if friction and summary.get("flutter_coefficient") is not None:
                mu = summary["flutter_coefficient"]
                ax.axhline(mu, color="k", lw=0.8, ls="--", label=f"flutter without delay, mu* = {mu:.4g}")
            ax.set_xlabel("delay tau (ms)")
            ax.set_xlim(0, tau[-1] * 1e3 * 1.02)
        if not friction:
            axes[0].set_yscale("log")
        axes[0].set_ylabel("friction coefficient mu" if friction else "preload N0 (N)")
        counts = ", ".join(f"{v} {k}" for k, v in summary["status_of_unstable"].items())
        title = f"(a) {summary['unstable_cells']} unstable cells: {counts}" if counts else "(a) no unstable cell"
        axes[0].set_title(plain(title), fontsize=9)
        decays = "all decay" if summary["stable_checks_all_decay"] else "NOT all decay"
        axes[1].set_title(plain(f"(b) pitch; {len(summary['stable_checks'])} stable cells run: {decays}"), fontsize=9)
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=7, markerscale=2, frameon=False)
        fig.suptitle(plain(f"{summary['model']}: runs with contact separation over "
                           f"({'mu' if friction else 'N0'}, tau)"), fontsize=10)  # fmt: skip
        fig.tight_layout(rect=(0, 0.1, 1, 1))
    return fig


def plot_coupled_orbit_branch(table_csv, summary_json):
    """A coupled model's branches of limit cycles over the delay (``coupled_orbit_branch_data``'s table and
    summary): (a) each degree of freedom's amplitude, half the peak-to-peak over the period (solid where the orbit
    is stable, dotted where not), the edges where the amplitude grows without bound (dashed where stable orbits
    reach it: the bounded band's edge) and the orbit at the run delay
    (star); (b) the frequency, with the births at the exact crossings (circles)."""
    import numpy as np

    table = read_csv_columns(table_csv)
    summary = json.loads(Path(summary_json).read_text())
    names = summary["dof_names"]
    branch = np.asarray(table["branch"], dtype=int) if len(table.get("branch", [])) else np.zeros(0, dtype=int)
    tau = np.asarray(table.get("delay_s", []), dtype=float) * 1e3
    freq = np.asarray(table.get("freq_hz", []), dtype=float)
    stable = np.asarray([str(v).lower() == "true" for v in table.get("stable", [])], dtype=bool)
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, 2, figsize=(10.0, 4.4), sharex=True)
        for b in np.unique(branch):
            mine = branch == b
            for k, name in enumerate(names):
                amp = np.asarray(table[f"amplitude_{name}_m"], dtype=float)[mine] * 1e6
                _segments(axes[0], tau[mine], amp, stable[mine], f"C{k}")
            _segments(axes[1], tau[mine], freq[mine], stable[mine], "k")
        bounded = summary.get("bounded_band_edges_s", [])
        for edge in summary["band_edges_s"]:
            for ax in axes:
                ax.axvline(
                    edge * 1e3, color="k" if edge in bounded else "0.6", lw=0.8, ls="--" if edge in bounded else ":"
                )
        births = [(b["born_at_delay_s"], b["birth_freq_hz"]) for b in summary["branches"] if b["born_at_delay_s"]]
        if births:
            axes[1].plot([t * 1e3 for t, _ in births], [f for _, f in births], "o", mfc="none", color="C3",
                         label="birth at an exact crossing")  # fmt: skip
        orbit = summary.get("orbit")
        if orbit and orbit["status"] == "orbit":
            for k, name in enumerate(names):
                axes[0].plot(orbit["delay_s"] * 1e3, orbit["amplitude_m"][name] * 1e6, "*", color=f"C{k}", ms=9)
            axes[1].plot(orbit["delay_s"] * 1e3, orbit["freq_hz"], "*", color="k", ms=9,
                         label="the orbit at the run delay")  # fmt: skip
        if np.isfinite(tau).any():
            axes[0].set_yscale("log")
        axes[0].set_ylabel("amplitude (um), half the peak-to-peak")
        axes[1].set_ylabel("frequency (Hz)")
        for ax in axes:
            ax.set_xlabel("delay tau (ms)")
        for k, name in enumerate(names):
            axes[0].plot([], [], "-", color=f"C{k}", lw=3, label=name)
        axes[0].plot([], [], "-", color="0.3", label="stable orbit")
        axes[0].plot([], [], ":", color="0.3", label="unstable orbit")
        axes[0].plot([], [], "--", color="k", lw=0.8, label="edge of the bounded band: amplitude -> infinity")
        axes[0].plot([], [], ":", color="0.6", lw=0.8, label="an unstable branch's amplitude -> infinity")
        axes[0].legend(fontsize=7, loc="upper left", bbox_to_anchor=(0.22, 1.0))
        if axes[1].get_legend_handles_labels()[0]:
            axes[1].legend(fontsize=7, loc="best")
        span = summary["stable_delays_s"]
        where = f"stable orbits for tau in [{span[0] * 1e3:.4g}, {span[1] * 1e3:.4g}] ms" if span else "no stable orbit"
        axes[0].set_title(plain(f"(a) {len(summary['branches'])} branches; {where}"), fontsize=9)
        axes[1].set_title("(b) frequency", fontsize=9)
        fig.suptitle(plain(f"{summary['model']}: limit cycles with contact separation at mu = "
                           f"{summary['friction_coefficient']:g}"), fontsize=10)  # fmt: skip
        fig.tight_layout()
    return fig


def _segments(ax, x, y, stable, color):
    """Draw y(x) solid where ``stable`` and dotted where not, split where stability changes."""
    import numpy as np

    change = np.flatnonzero(stable[1:] != stable[:-1]) + 1
    for part in np.split(np.arange(len(x)), change):
        if len(part) == 0:
            continue
        idx = np.append(part, part[-1] + 1) if part[-1] + 1 < len(x) else part  # join to the next segment
        ax.plot(x[idx], y[idx], "-" if stable[part[0]] else ":", color=color, lw=1.2)
