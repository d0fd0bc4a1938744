"""The paper's simulation studies (Sec. 4.1 Figs 12-14, Sec. 4.2.1 Figs 16-17), built on the engine.

Each function returns plain arrays or rows; the pipeline's rule scripts write them out.
"""

from __future__ import annotations

import numpy as np

from squeal_delay.model import ModeParameters
from squeal_delay.simulate import Excitation, simulate, simulate_ensemble
from squeal_delay.spectrum import rightmost_roots
from squeal_delay.timefreq import fit_damped_sinusoid, psd_peak_frequency

__all__ = [
    "SIM_VS_ROOTS_COLUMNS",
    "AMPLITUDE_COLUMNS",
    "sim_vs_roots",
    "amplitude_vs_preload",
    "peak_amplitudes",
    "envelope_ratio",
    "linear_run_summary",
    "contact_run_summary",
    "proportionality",
]

SIM_VS_ROOTS_COLUMNS = (
    "delay_s",
    "root_freq_hz",
    "root_growth_rate_1_s",
    "psd_freq_hz",
    "fitted_freq_hz",
    "fitted_growth_rate_1_s",
    "psd_freq_linear_history_hz",
    "fitted_freq_linear_history_hz",
    "fitted_growth_rate_linear_history_1_s",
)

AMPLITUDE_COLUMNS = (
    "normal_force_N",
    "max_amplitude_m",
    "amplitude_per_force_m_N",
    "positive_peak_m",
    "negative_peak_m",
    "bounded",
)


def sim_vs_roots(
    mode: ModeParameters, delays_s, duration_s: float, window_s: float, dt_s: float, excitation: Excitation
) -> list[dict]:
    """Frequency of linear runs (PSD peak and damped-sinusoid fit over the last ``window_s`` seconds) beside
    the rightmost root, at each delay; with both history interpolations (Hermite, and Simulink's linear)."""
    rows = []
    for tau in np.asarray(delays_s, dtype=float):
        root = rightmost_roots(mode, float(tau), 1)[0]
        row = {"delay_s": float(tau), "root_freq_hz": root.freq_hz, "root_growth_rate_1_s": root.real}
        for history, suffix in (("hermite", ""), ("linear", "_linear_history")):
            r = simulate(mode, float(tau), duration_s, dt_s, history, excitation)
            late = r.t_s >= duration_s - window_s
            sigma, freq = fit_damped_sinusoid(r.t_s[late], r.x_m[late])
            psd = psd_peak_frequency(r.t_s[late], r.x_m[late])
            if history == "hermite":
                row.update(psd_freq_hz=psd, fitted_freq_hz=freq, fitted_growth_rate_1_s=sigma)
            else:
                row.update(
                    {
                        f"psd_freq{suffix}_hz": psd,
                        f"fitted_freq{suffix}_hz": freq,
                        f"fitted_growth_rate{suffix}_1_s": sigma,
                    }
                )
        rows.append(row)
    return rows


def peak_amplitudes(x, t_s, start_s: float) -> tuple[float, float]:
    """Largest positive and largest negative displacement (m, both >= 0) from ``start_s`` on."""
    late = np.asarray(t_s) >= start_s
    return float(np.max(x[late])), float(-np.min(x[late]))


def amplitude_vs_preload(
    mode: ModeParameters,
    delay_s: float,
    normal_forces_N,
    duration_s: float,
    settle_s: float,
    dt_s: float,
    excitation: Excitation,
    friction_coefficient: float,
    modal_mass_kg: float,
) -> list[dict]:
    """Fig. 17: the limit-cycle amplitude against the preload N0, all preloads in one ensemble call.

    ``max_amplitude_m`` is the largest |x| after ``settle_s``; ``bounded`` says whether the envelope of the last
    two tenths of the run agree within 1% (a settled limit cycle) rather than grow.
    """
    forces = np.asarray(normal_forces_N, dtype=float)
    runs = simulate_ensemble(
        [mode] * len(forces),
        np.full(len(forces), delay_s),
        duration_s,
        dt_s,
        "hermite",
        excitation,
        forces,
        friction_coefficient,
        modal_mass_kg,
    )
    t = np.arange(runs.shape[1]) * dt_s
    rows = []
    for force, x in zip(forces, runs):
        top, bottom = peak_amplitudes(x, t, settle_s)
        tail = t >= duration_s - 0.2 * duration_s
        mid = (t >= duration_s - 0.4 * duration_s) & ~tail
        a_tail, a_mid = np.max(np.abs(x[tail])), np.max(np.abs(x[mid]))
        amp = max(top, bottom)
        rows.append(
            {
                "normal_force_N": float(force),
                "max_amplitude_m": amp,
                "amplitude_per_force_m_N": amp / force,
                "positive_peak_m": top,
                "negative_peak_m": bottom,
                "bounded": bool(abs(a_tail - a_mid) <= 0.01 * a_mid),
            }
        )
    return rows


def envelope_ratio(t_s, x, early: tuple[float, float], late: tuple[float, float]) -> float:
    """max |x| over the ``late`` window divided by max |x| over the ``early`` one (>1: growing)."""
    t = np.asarray(t_s)
    a = np.max(np.abs(x[(t >= early[0]) & (t < early[1])]))
    b = np.max(np.abs(x[(t >= late[0]) & (t < late[1])]))
    return float(b / a)


def linear_run_summary(t_s, x, delay_s: float, mode: ModeParameters, fit_window_s: float) -> dict:
    """Stability verdict of one linear run, and its fitted growth and frequency beside the rightmost root."""
    t = np.asarray(t_s)
    end = float(t[-1])
    ratio = envelope_ratio(t, x, (end - 2 * fit_window_s, end - fit_window_s), (end - fit_window_s, end))
    late = t >= end - fit_window_s
    sigma, freq = fit_damped_sinusoid(t[late], x[late])
    root = rightmost_roots(mode, delay_s, 1)[0]
    return {
        "delay_s": delay_s,
        "envelope_ratio_last_two_windows": ratio,
        "verdict": "unstable (grows)" if ratio > 1 else "stable (decays)",
        "fitted_growth_rate_1_s": sigma,
        "fitted_freq_hz": freq,
        "root_growth_rate_1_s": root.real,
        "root_freq_hz": root.freq_hz,
    }


def contact_run_summary(t_s, x, normal_force_N, settle_s: float) -> dict:
    """Bounding, separation and the asymmetry of one contact-separation run (Sec. 4.2.1, 5.1)."""
    t = np.asarray(t_s)
    end = float(t[-1])
    tenth = 0.1 * end
    ratio = envelope_ratio(t, x, (end - 2 * tenth, end - tenth), (end - tenth, end))
    top, bottom = peak_amplitudes(x, t, settle_s)
    return {
        "envelope_ratio_last_two_tenths": ratio,
        "bounded": bool(abs(ratio - 1.0) <= 0.01),
        "contact_opens": bool(np.min(normal_force_N) == 0.0),
        "positive_peak_m": top,
        "negative_peak_m": bottom,
        "peak_ratio_positive_over_negative": top / bottom,
        "max_normal_force_N": float(np.max(normal_force_N)),
    }


def proportionality(forces_N, amplitudes_m) -> dict:
    """How exactly amplitude is proportional to preload: slope through 0 and the largest relative departure."""
    f = np.asarray(forces_N, dtype=float)
    a = np.asarray(amplitudes_m, dtype=float)
    slope = float(np.sum(f * a) / np.sum(f * f))
    return {"slope_m_per_N": slope, "max_relative_departure": float(np.max(np.abs(a / (slope * f) - 1.0)))}
