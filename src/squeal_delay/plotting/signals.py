"""Figures of the signals (Sec. 5): a signal over time, the time-frequency views of Figs 21-23, and the campaign's
events against the predicted modes.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from squeal_delay.plotting.style import STYLE, plain

__all__ = ["plot_signal", "plot_timefreq"]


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
        # ridge point near 1910 Hz (the ridge itself has none there: tests/plotting/test_plotting.py)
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
