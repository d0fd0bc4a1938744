"""The paper's simulation studies (Sec. 4.1 Figs 12-14, Sec. 4.2.1 Figs 16-17), built on the engine.

Each function returns plain arrays or rows; the pipeline's rule scripts write them out.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from squeal_delay.model.mode import ModeArrays, ModeParameters
from squeal_delay.signals.timefreq import fit_damped_sinusoid, psd_peak_frequency
from squeal_delay.simulation.inputs import ContactSeparation, Excitation
from squeal_delay.simulation.simulate import simulate, simulate_ensemble
from squeal_delay.stability.spectrum import rightmost_roots

__all__ = [
    "SIM_VS_ROOTS_COLUMNS",
    "AMPLITUDE_COLUMNS",
    "sim_vs_roots",
    "amplitude_vs_preload",
    "peak_amplitudes",
    "envelope_ratio",
    "run_metadata",
    "linear_run_summary",
    "contact_run_summary",
    "proportionality",
    "PREDICTION_COLUMNS",
    "cycle_envelope",
    "frozen_delay_prediction",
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
    history: str,
    excitation: Excitation,
    contact: ContactSeparation,
) -> list[dict]:
    """Fig. 17: the limit-cycle amplitude against the preload N0, all preloads in one ensemble call (the friction
    coefficient and modal mass from ``contact``, its preload replaced by each of ``normal_forces_N``).

    ``max_amplitude_m`` is the largest |x| after ``settle_s``; ``bounded`` says whether the envelope of the last
    two tenths of the run agree within 1% (a settled limit cycle) rather than grow.
    """
    forces = np.asarray(normal_forces_N, dtype=float)
    floors = [replace(contact, normal_force_N=float(f)).friction_floor_m_s2 for f in forces]
    runs = simulate_ensemble(
        ModeArrays.of(*[mode] * len(forces)),
        np.full(len(forces), delay_s),
        duration_s,
        dt_s,
        history,
        excitation,
        floors,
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


def run_metadata(
    name: str,
    mode: ModeParameters,
    delay_s: float,
    duration_s: float,
    excitation: Excitation,
    contact: ContactSeparation | None,
    result,
) -> dict:
    """What a stored run of Figs 12, 13 or 16 records of how it was made (its file's metadata): the run name, every
    parameter with all its digits (the mode, the delay, the step, the history, the pulse, the contact), the rows and
    the largest displacement."""
    from dataclasses import asdict

    settings = result.settings
    return {
        "run": name,
        "parameters": {
            "mode": asdict(mode),
            "delay_s": delay_s,
            "duration_s": duration_s,
            "dt_s": settings["dt_s"],
            "scheme": settings["scheme"],
            "history": settings["history"],
            "excitation": asdict(excitation),
            "contact": None if contact is None else asdict(contact),
        },
        "rows": len(result.t_s),
        "max_abs_x_m": float(np.max(np.abs(result.x_m))),
    }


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


# --- Sec. 4.2.2: squeal disappearance under a changing delay ----------------------------------------------


def cycle_envelope(t_s, x, period_s: float) -> np.ndarray:
    """Peak |x| over a sliding window of one period (centred): the envelope of a vibration at that period."""
    from scipy.ndimage import maximum_filter1d

    dt = float(t_s[1] - t_s[0])
    return maximum_filter1d(np.abs(np.asarray(x)), size=max(int(round(period_s / dt)), 1), mode="nearest")


PREDICTION_COLUMNS = (
    "threshold_rel",
    "threshold_m",
    "t_simulated_s",
    "t_predicted_s",
    "difference_s",
    "delay_at_simulated_s",
)


def frozen_delay_prediction(
    mode: ModeParameters,
    schedule,
    t_s,
    x,
    normal_force_N,
    thresholds_rel,
    bounded_window_s: tuple[float, float],
    tau_samples: int = 120,
) -> dict:
    """Predict the fading envelope from the growth rate of the rightmost root at the current delay.

    Once the contact no longer opens (after the last instant with N = 0, and not before the envelope's peak) the
    model is linear, and with a slowly
    changing delay its envelope follows A(t) = A(t_lin) exp(int_{t_lin}^t sigma(tau(s)) ds), sigma(tau) the
    rightmost root's real part (the frozen-delay approximation). For each threshold r (relative to the bounded
    level, the median envelope over ``bounded_window_s``) the first time the simulated and the predicted
    envelopes fall below r A_bounded are compared.
    """
    t = np.asarray(t_s)
    x = np.asarray(x)
    root0 = rightmost_roots(mode, float(schedule.at(t[0])), 1)[0]
    period = 1.0 / root0.freq_hz
    env = cycle_envelope(t, x, period)
    win = (t >= bounded_window_s[0]) & (t < bounded_window_s[1])
    a_bounded = float(np.median(env[win]))
    opened = np.nonzero(np.asarray(normal_force_N) == 0.0)[0]
    # start where the model has become linear for good, and not before the envelope's peak (the excitation)
    # (the last sample if the contact still opens at the end: then nothing fades within the run)
    i_lin = min(max(int(opened[-1]) + 1 if len(opened) else 0, int(np.argmax(env))), len(t) - 1)
    taus = np.linspace(min(schedule.delays_s), max(schedule.delays_s), tau_samples)
    sigma_of_tau = np.array([rightmost_roots(mode, float(tau), 1)[0].real for tau in taus])
    tt = t[i_lin:]
    sigma = np.interp(schedule.at(tt), taus, sigma_of_tau)
    with np.errstate(divide="ignore"):  # an envelope of 0 (no vibration at all) has log -inf
        log_pred = np.log(env[i_lin]) + np.concatenate([[0.0], np.cumsum(0.5 * (sigma[1:] + sigma[:-1]) * np.diff(tt))])
    rows = []
    for r in thresholds_rel:
        level = r * a_bounded
        below_sim = np.nonzero(env[i_lin:] < level)[0] if level > 0 else []
        below_pred = np.nonzero(log_pred < math.log(level))[0] if level > 0 else []
        t_sim = float(tt[below_sim[0]]) if len(below_sim) else None
        t_pred = float(tt[below_pred[0]]) if len(below_pred) else None
        rows.append(
            {
                "threshold_rel": float(r),
                "threshold_m": level,
                "t_simulated_s": t_sim,
                "t_predicted_s": t_pred,
                "difference_s": (t_pred - t_sim) if (t_sim is not None and t_pred is not None) else None,
                "delay_at_simulated_s": float(schedule.at(t_sim)) if t_sim is not None else None,
            }
        )
    return {
        "rows": rows,
        "bounded_level_m": a_bounded,
        "linear_from_s": float(t[i_lin]),
        "predicted_envelope": (tt, np.exp(log_pred)),
        "simulated_envelope": (t, env),
    }
