"""The paper's simulation studies: disappearance under a falling delay (Sec. 4.2.2) and its reverse."""

import numpy as np
import pytest

from squeal_delay.model.mode import PAPER_MODE
from squeal_delay.simulation.inputs import ContactSeparation, DelaySchedule, Excitation
from squeal_delay.simulation.simulate import simulate
from squeal_delay.simulation.studies import cycle_envelope, frozen_delay_prediction
from squeal_delay.stability.direct import minimum_destabilizing_delay

EXCITE = Excitation(100.0, 0.05, 1e-4)
CONTACT = ContactSeparation(50.0, 0.3, 0.1)


@pytest.fixture(scope="module")
def falling():
    schedule = DelaySchedule.ramp(0.0003, 0.2, -1e-4, 0.00028)
    return schedule, simulate(
        PAPER_MODE, schedule, 0.8, dt_s=1e-5, history="hermite", excitation=EXCITE, contact=CONTACT
    )


def test_squeal_vanishes_once_the_delay_falls_below_the_threshold(falling):
    schedule, r = falling
    env = cycle_envelope(r.t_s, r.x_m, 1 / 1727.0)
    threshold = minimum_destabilizing_delay(PAPER_MODE)
    t_cross = 0.2 + (threshold - 0.0003) / -1e-4
    bounded = np.median(env[(r.t_s > 0.15) & (r.t_s < 0.2)])
    assert np.max(env[(r.t_s > 0.15) & (r.t_s < t_cross)]) == pytest.approx(bounded, rel=0.02)  # still squealing
    assert env[-1] < 1e-6 * bounded  # gone by the end
    assert np.all(np.diff(np.log(env[(r.t_s > t_cross + 0.02) & (r.t_s < 0.78)])[::100]) < 0)  # fading


def test_frozen_delay_prediction_times_the_fade(falling):
    schedule, r = falling
    p = frozen_delay_prediction(PAPER_MODE, schedule, r.t_s, r.x_m, r.normal_force_N, [0.1, 0.01, 0.001], (0.15, 0.2))
    for row in p["rows"]:
        assert row["t_simulated_s"] is not None and abs(row["difference_s"]) < 2e-3


def test_the_prediction_holds_for_a_constant_stable_delay():
    """With a constant delay below the threshold the envelope decays at the rightmost root's rate (the
    other roots' share of the impulse response dies out within the first milliseconds)."""
    schedule = DelaySchedule.ramp(0.00028, 10.0, 1e-6, 0.000281)  # effectively constant over the run
    r = simulate(
        PAPER_MODE,
        schedule,
        0.3,
        dt_s=1e-5,
        history="hermite",
        excitation=Excitation(100.0, 0.01, 1e-4),
        contact=CONTACT,
    )
    p = frozen_delay_prediction(PAPER_MODE, schedule, r.t_s, r.x_m, r.normal_force_N, [0.1, 0.01], (0.011, 0.02))
    for row in p["rows"]:
        assert abs(row["difference_s"]) < 2e-3


def test_squeal_starts_when_the_delay_rises_through_the_threshold():
    schedule = DelaySchedule.ramp(0.00028, 0.2, 1e-4, 0.0003)
    r = simulate(PAPER_MODE, schedule, 1.0, dt_s=1e-5, history="hermite", excitation=EXCITE, contact=CONTACT)
    env = cycle_envelope(r.t_s, r.x_m, 1 / 1727.0)
    threshold = minimum_destabilizing_delay(PAPER_MODE)
    t_cross = 0.2 + (threshold - 0.00028) / 1e-4
    at_cross = env[np.searchsorted(r.t_s, t_cross)]
    assert at_cross < 1e-6 * env[-1]  # the impulse response had died away...
    assert env[-1] == pytest.approx(env[np.searchsorted(r.t_s, 0.9)], rel=0.01)  # ...and a limit cycle formed
    assert r.normal_force_N[r.t_s > 0.9].min() == 0.0


@pytest.mark.parametrize("rate, final", [(0.0, 0.00028), (1e-4, 0.00028), (-1e-4, 0.0004)])
def test_bad_ramp(rate, final):
    with pytest.raises(ValueError, match="ramp rate"):
        DelaySchedule.ramp(0.0003, 0.2, rate, final)
