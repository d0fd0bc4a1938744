"""The pipeline's time runs of a coupled model (squeal_delay.simulation.coupled_studies): on a hidden two-mode model
the summary's root is the one-mode spectrum's rightmost root of the unstable mode, and the run's fitted growth and
pitch agree with it; the settings refuse what cannot work."""

import math

import numpy as np
import pytest

from squeal_delay.errors import InputError
from squeal_delay.model.files import ModelFile
from squeal_delay.model.mode import ModeParameters
from squeal_delay.model.sheet import SheetModel
from squeal_delay.simulation.coupled_studies import CoupledRunSpec, model_run, result_from_columns, run_summary
from squeal_delay.stability.spectrum import rightmost_roots


def hidden_sheet_model(delay_s: float) -> SheetModel:
    from squeal_delay.model.coupled import CoupledModel

    modes = [(1500.0, 0.005, 3e7), (4200.0, 0.01, 2e8)]
    p = np.array([[1.0, 0.4], [-0.3, 0.8]])
    q = np.array([[0.9, 0.2], [0.6, 1.2]])
    w = np.array([2 * math.pi * f for f, _, _ in modes])
    c0 = np.diag([2 * z * wi for (_, z, _), wi in zip(modes, w)])
    model = CoupledModel(p @ q, p @ c0 @ q, p @ np.diag(w**2) @ q, p @ np.diag([3e7, 2e8]) @ q, ("a", "b"))
    return SheetModel("hidden", ModelFile("hidden.yaml", model, None, None), 0.001, 0.0, 1.0, (2e-4,), "", delay_s)


def test_the_linear_run_grows_at_the_unstable_modes_own_root():
    sheet_model = hidden_sheet_model(3e-4)
    spec = CoupledRunSpec(dt_s=5e-6, linear_duration_s=0.4, window_s=0.1)
    run = model_run(sheet_model, spec, "linear")
    summary = run_summary(sheet_model, spec, linear=run)
    truth = max(
        (complex(r.value) for m in [(1500.0, 0.005, 3e7), (4200.0, 0.01, 2e8)]
         for r in rightmost_roots(ModeParameters(*m), 3e-4, 2)),
        key=lambda s: s.real,
    )  # fmt: skip
    root = summary["linear"]["rightmost_root"]
    assert root["real_1_s"] == pytest.approx(truth.real, rel=1e-9)
    assert root["imag_rad_s"] == pytest.approx(abs(truth.imag), rel=1e-9)
    for fit in summary["linear"]["fits"].values():
        assert fit["growth_rate_1_s"] == pytest.approx(truth.real, rel=1e-3)
        assert fit["freq_hz"] == pytest.approx(abs(truth.imag) / (2 * math.pi), rel=1e-5)
    back = result_from_columns(run.columns(), ("a", "b"))
    assert np.array_equal(back.x_m, run.x_m) and np.array_equal(back.v_m_s, run.v_m_s)


def test_a_model_without_contacts_has_no_contact_run_and_bad_settings_are_refused():
    with pytest.raises(InputError, match="names no contacts"):
        model_run(hidden_sheet_model(3e-4), CoupledRunSpec(), "contact")
    with pytest.raises(InputError) as err:
        CoupledRunSpec(linear_duration_s=0.15, window_s=0.1)
    assert err.value.parameter == "linear_duration_s"
    with pytest.raises(InputError) as err:
        CoupledRunSpec(pulse_start_s=0.5, linear_duration_s=0.3)
    assert err.value.parameter == "pulse_start_s"
