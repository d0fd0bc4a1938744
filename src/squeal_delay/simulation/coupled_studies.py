"""The pipeline's time runs of a coupled model (beyond the paper): for each model of the models sheet with a run
delay, a linear run, whose growth rate and frequency are checked against the rightmost characteristic root, and
where its model file names contacts, a run with contact separation, whose bounded cycle is measured.

Both start from rest and are driven by a rectangular force pulse on one degree of freedom
(:func:`squeal_delay.simulation.coupled.coupled_simulate`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from squeal_delay.errors import InputError
from squeal_delay.signals.timefreq import fit_damped_sinusoid
from squeal_delay.simulation.coupled import CoupledSimulationResult, ForcePulse, coupled_simulate

__all__ = ["RUN_KINDS", "CoupledRunSpec", "model_run", "result_from_columns", "run_summary"]

#: The runs of a model: linear, and with contact separation at its contacts.
RUN_KINDS = ("linear", "contact")


@dataclass(frozen=True)
class CoupledRunSpec:
    """The time runs' settings: the step (s) and scheme, the length of each run (s), the force pulse (N, s) and the
    last window (s) over which a linear run's growth is fitted and a bounded run's cycle is read."""

    dt_s: float = 5e-6
    scheme: str = "rk4"
    linear_duration_s: float = 0.3
    contact_duration_s: float = 1.5
    pulse_N: float = 100.0
    pulse_start_s: float = 0.01
    pulse_width_s: float = 1e-4
    window_s: float = 0.1

    def __post_init__(self) -> None:
        for name in ("linear_duration_s", "contact_duration_s"):
            if not getattr(self, name) > 2 * self.window_s:
                raise InputError(
                    f"{name} must exceed twice window_s ({self.window_s:g} s), got {getattr(self, name)!r}",
                    parameter=name,
                )
        if not self.pulse_start_s + self.pulse_width_s < min(self.linear_duration_s, self.contact_duration_s):
            raise InputError("the pulse must end within both runs", parameter="pulse_start_s")


def model_run(sheet_model, spec: CoupledRunSpec, kind: str):
    """The ``kind`` run (:data:`RUN_KINDS`) of a models sheet's model
    (:class:`squeal_delay.model.sheet.SheetModel`) at its run delay."""
    if kind not in RUN_KINDS:
        raise InputError(f"kind must be one of {', '.join(RUN_KINDS)}, got {kind!r}", parameter="kind")
    file = sheet_model.file
    if kind == "contact" and not file.contacts:
        raise InputError(f"{file.path} names no contacts: it has no run with contact separation", parameter="kind")
    pulse = ForcePulse(sheet_model.run_pulse_dof, spec.pulse_N, spec.pulse_start_s, spec.pulse_width_s)
    duration = spec.linear_duration_s if kind == "linear" else spec.contact_duration_s
    contacts = file.contacts if kind == "contact" else ()
    return coupled_simulate(file.model, sheet_model.run_delay_s, duration, spec.dt_s, pulse, spec.scheme,
                            contacts=contacts)  # fmt: skip


def _pitch_hz(t: np.ndarray, x: np.ndarray) -> float | None:
    """The frequency of upward zero crossings of x (linear interpolation), Hz; None for fewer than two."""
    up = np.flatnonzero((x[:-1] < 0.0) & (x[1:] >= 0.0))
    if len(up) < 2:
        return None
    tc = t[up] + (t[up + 1] - t[up]) * (-x[up]) / (x[up + 1] - x[up])
    return float((len(tc) - 1) / (tc[-1] - tc[0]))


def run_summary(sheet_model, spec: CoupledRunSpec, linear=None, contact=None) -> dict:
    """What the runs show, as numbers: of the linear run, the growth rate (1/s) and frequency (Hz) fitted over the
    last window on each degree of freedom, beside the rightmost characteristic root (collocation and Newton, no
    integration); of the contact run, each degree of freedom's peak over the last window and the one before (the
    cycle has settled when they agree), the pitch of the largest, and how much of the last window each contact is
    open."""
    from squeal_delay.stability.coupled_spectrum import coupled_rightmost_roots

    model = sheet_model.file.model
    names = model.dof_names
    out = {"model": sheet_model.name, "delay_s": sheet_model.run_delay_s, "dof_names": list(names)}
    if linear is not None:
        root = complex(coupled_rightmost_roots(model, sheet_model.run_delay_s, 1)[0].value)
        late = linear.t_s > linear.t_s[-1] - spec.window_s
        fits = {}
        for k, name in enumerate(names):
            growth, freq = fit_damped_sinusoid(linear.t_s[late], linear.x_m[late, k])
            fits[name] = {"growth_rate_1_s": growth, "freq_hz": freq}
        f_root = root.imag / (2 * math.pi)
        out["linear"] = {
            "rightmost_root": {"real_1_s": root.real, "imag_rad_s": root.imag, "freq_hz": f_root},
            "fits": fits,
            "growth_rel_error": max(abs(f["growth_rate_1_s"] - root.real) / abs(root.real) for f in fits.values()),
            "freq_rel_error": max(abs(f["freq_hz"] - f_root) / f_root for f in fits.values()),
            "peak_abs_x_m": {name: float(np.abs(linear.x_m[:, k]).max()) for k, name in enumerate(names)},
        }
    if contact is not None:
        t = contact.t_s
        last = t > t[-1] - spec.window_s
        before = (t > t[-1] - 2 * spec.window_s) & ~last
        peaks = {name: float(np.abs(contact.x_m[last, k]).max()) for k, name in enumerate(names)}
        earlier = {name: float(np.abs(contact.x_m[before, k]).max()) for k, name in enumerate(names)}
        largest = max(range(len(names)), key=lambda k: peaks[names[k]])
        change = max(abs(peaks[n] - earlier[n]) / peaks[n] if peaks[n] > 0 else 0.0 for n in names)
        out["contact"] = {
            "amplitude_m": peaks,
            "amplitude_before_m": earlier,
            "settled": change <= 1e-3,
            "amplitude_change_rel": change,
            "pitch_hz": _pitch_hz(t[last], contact.x_m[last, largest]),
            "open_share": {
                c.name: float(np.mean(contact.normal_force_N[last, i] == 0.0))
                for i, c in enumerate(sheet_model.file.contacts)
            },
            "grew_past_1_m": bool(np.abs(contact.x_m).max() > 1.0),
        }
    return out


def result_from_columns(columns, dof_names, contact_names=()):
    """A run read back from its stored columns (:meth:`CoupledSimulationResult.columns`)."""
    x = np.stack([np.asarray(columns[f"x_{n}_m"]) for n in dof_names], axis=1)
    v = np.stack([np.asarray(columns[f"v_{n}_m_s"]) for n in dof_names], axis=1)
    normal = None
    if contact_names:
        normal = np.stack([np.asarray(columns[f"normal_force_{c}_N"]) for c in contact_names], axis=1)
    return CoupledSimulationResult(np.asarray(columns["t_s"]), x, v, np.full_like(x, np.nan), normal, tuple(dof_names))
