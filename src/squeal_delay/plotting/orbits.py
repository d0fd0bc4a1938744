"""Figures of the limit cycles: orbit branches over delay or coupling, and the map's cells as orbits."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from squeal_delay.io import read_columns, read_csv_columns
from squeal_delay.plotting.style import STYLE, _rows_where, _segments

__all__ = ["plot_orbit_branch", "plot_map_orbits"]


def plot_orbit_branch(rows_csv, meta_json, checks_csv, parameter: str):
    """The branches of periodic orbits over the delay (s) or k_n: peak |x| (log scale) and frequency; stable
    orbits solid, unstable dashed, the describing function's amplitude dashed grey, long simulations as dots,
    each band's end (amplitude -> infinity or a bifurcation) dotted."""
    import json

    import numpy as np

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
