"""The batched (SIMD, dynamically scheduled) kernels against the single-run engine and the scalar kernel.

The batched kernels share the engine's arithmetic, so their runs must equal it bit for bit; what they add
(lanes in lockstep, runs refilled at window boundaries from a shared queue, frozen lanes, spare lanes) is
checked by feeding them more runs than lanes, of lengths that end inside and at window boundaries, delays of
one step and of many, and bounds passed on the first steps.
"""

import numba
import numpy as np
import pytest

from squeal_delay.model.mode import ModeArrays, ModeParameters
from squeal_delay.simulation.inputs import ContactSeparation, Excitation
from squeal_delay.simulation.kernels import LANES, constant_delay_offsets, ring_length
from squeal_delay.simulation.simulate import simulate, simulate_ensemble, simulate_summaries

PULSE = Excitation(100.0, 0.005, 1e-4)
DT = 1e-5


def random_cells(count, seed):
    rng = np.random.default_rng(seed)
    kn = rng.uniform(5e6, 8e7, count)
    modes = ModeArrays.from_parameters(rng.uniform(1300.0, 1700.0, count), rng.uniform(0.002, 0.02, count), kn)
    delays = rng.choice([DT, DT * (1 + 1e-13), 3.7 * DT, 30 * DT, 0.0003, 0.00071, 0.0011], count)
    forces = rng.uniform(10.0, 90.0, count)
    floors = -0.3 * forces / 0.1
    durations = rng.choice([0.0, 0.00733, 0.05, 0.1, 0.2, 0.4], count)  # 0: not simulated; 733 steps: mid-window
    bounds = 100 * forces / (kn * 0.1 / 0.3) * rng.choice([1e-4, 1.0, 1.0, 1.0], count)  # some pass at once
    return modes, floors, delays, durations, bounds


@pytest.mark.parametrize("threads", [1, 2])
def test_batched_summaries_equal_the_scalar_kernel_bit_for_bit(threads):
    cells = random_cells(5 * LANES + 3, seed=3)
    previous = numba.get_num_threads()
    numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    try:
        batched = simulate_summaries(*cells[:4], DT, PULSE, x_bound_m=cells[4], kernel="batched")
    finally:
        numba.set_num_threads(previous)
    scalar = simulate_summaries(*cells[:4], DT, PULSE, x_bound_m=cells[4], kernel="scalar")
    for name, values in scalar.items():
        np.testing.assert_array_equal(batched[name], values, err_msg=name)
    statuses = set(scalar["status"].tolist())
    assert {0, 1, 2, 4} <= statuses, statuses  # not simulated, bounded, unbounded and cut off all occurred


def test_batched_summary_statistics_equal_those_of_a_full_run():
    """The statistics recomputed here from simulate()'s trajectory (windows of 500 steps, zero crossings by
    linear interpolation, as simulate_summaries documents them)."""
    mode, contact, tau = ModeParameters(1500.0, 0.005, 3e7), ContactSeparation(50.0, 0.3, 0.1), 0.0003
    duration, window = 0.6, 500
    r = simulate_summaries(
        ModeArrays.of(mode), contact.friction_floor_m_s2, tau, duration, DT, PULSE, 1.0, window_s=window * DT, tol=0.0
    )
    full = simulate(mode, tau, duration, DT, "hermite", PULSE, contact)
    assert r["status"][0] == 4  # tol 0: never settled, so it runs to the end
    x = full.x_m
    last = x[len(x) - window : len(x)]
    assert r["amplitude_m"][0] == max(last.max(), -last.min())
    assert r["asymmetry"][0] == last.max() / -last.min()
    x0, x1 = x[len(x) - window - 1 : -1], x[len(x) - window :]
    up = np.nonzero((x0 < 0) & (x1 >= 0))[0]
    t0 = (len(x) - window - 1 + up) * DT
    tc = t0 + DT * (-x0[up]) / (x1[up] - x0[up])
    assert r["freq_hz"][0] == pytest.approx((len(tc) - 1) / (tc[-1] - tc[0]), rel=1e-14)


def test_batched_ensemble_equals_single_runs_bit_for_bit():
    rng = np.random.default_rng(7)
    count = LANES + 5  # two blocks, the second with spare lanes
    f = rng.uniform(1300.0, 1700.0, count)
    kn = rng.uniform(5e6, 5e7, count)
    delays = rng.choice([DT, 3.7 * DT, 0.0003, 0.0009], count)
    forces = rng.uniform(20.0, 80.0, count)
    for excitation in (PULSE, Excitation(100.0, 0.001, 0.002, "smooth")):
        many = simulate_ensemble(
            ModeArrays.from_parameters(f, 0.005, kn), delays, 0.03, DT, "hermite", excitation, -0.3 * forces / 0.1
        )
        for k in (0, 1, LANES - 1, LANES, count - 1):
            one = simulate(
                ModeParameters(float(f[k]), 0.005, float(kn[k])),
                float(delays[k]),
                0.03,
                DT,
                "hermite",
                excitation,
                ContactSeparation(float(forces[k]), 0.3, 0.1),
            )
            np.testing.assert_array_equal(many[k], one.x_m)
    linear = simulate_ensemble(ModeArrays.from_parameters(f[:3], 0.005, kn[:3]), delays[:3], 0.02, DT, "linear", PULSE)
    np.testing.assert_array_equal(
        linear[2],
        simulate(ModeParameters(float(f[2]), 0.005, float(kn[2])), float(delays[2]), 0.02, DT, "linear", PULSE).x_m,
    )


def test_constant_delay_offsets_are_the_delayed_positions():
    for tau_steps in (1.0, 1.5, 2.0, 3.7, 30.0, 30.25, 119.9):
        jm, je, je_b, wm, we = constant_delay_offsets(tau_steps * DT, DT)
        theta_m = 0.5 - tau_steps - jm
        theta_e = 1.0 - tau_steps - je
        assert 0 <= theta_m < 1 and jm + theta_m == pytest.approx(0.5 - tau_steps)
        assert 0 <= theta_e < 1 and je + theta_e == pytest.approx(1.0 - tau_steps)
        assert je <= 0 and je_b <= 1
        assert ring_length(tau_steps) >= tau_steps + 4 and ring_length(tau_steps) & (ring_length(tau_steps) - 1) == 0
        # the Hermite weights reproduce a cubic exactly: x = t^3 sampled with its derivative
        t0 = jm * DT
        x = np.array([t0**3, (t0 + DT) ** 3])
        v = np.array([3 * t0**2, 3 * (t0 + DT) ** 2])
        value = wm[0] * x[0] + wm[1] * v[0] + wm[2] * x[1] - wm[3] * v[1]
        assert value == pytest.approx((t0 + theta_m * DT) ** 3, rel=1e-9)
    jm, je, je_b, wm, we = constant_delay_offsets(DT, DT)  # tau = dt: the end value is x_n itself
    assert (je, je_b) == (0, 0) and we[0] == 1.0 and we[1:] == (0.0, 0.0, 0.0)
