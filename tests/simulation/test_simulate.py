"""The simulation engine (Sec. 4.1, 4.2) against an independent integrator, the roots, and the paper's cases."""

import math

import numpy as np
import pytest
from method_of_steps import method_of_steps

from squeal_delay.model.mode import PAPER_MODE, ModeArrays, ModeParameters
from squeal_delay.signals.timefreq import fit_damped_sinusoid
from squeal_delay.simulation.inputs import ContactSeparation, DelaySchedule, Excitation, parse_delay_schedule
from squeal_delay.simulation.simulate import simulate, simulate_ensemble
from squeal_delay.stability.spectrum import rightmost_roots

SMOOTH = Excitation(100.0, 0.001, 0.002, "smooth")
PULSE = Excitation(100.0, 0.005, 1e-4, "rect")


def run(delay, duration_s, excitation=PULSE, contact=None):
    """The paper's mode at the paper's step (1e-5 s) with Hermite history."""
    return simulate(PAPER_MODE, delay, duration_s, 1e-5, "hermite", excitation, contact)


def envelope(x, t, t0, t1):
    m = (t >= t0) & (t < t1)
    return np.max(np.abs(x[m]))


# --- convergence against the method of steps ---------------------------------------------------------------


@pytest.fixture(scope="module")
def smooth_reference():
    t = np.arange(0, 0.03 + 1e-12, 4e-5)
    return t, method_of_steps(PAPER_MODE, 0.000293, t, SMOOTH)


@pytest.mark.parametrize(
    "scheme, history, order, steps",
    [
        ("rk4", "hermite", 4.0, [4e-5, 2e-5, 1e-5, 5e-6]),
        ("rk4", "linear", 2.0, [4e-5, 2e-5, 1e-5, 5e-6]),
        ("rk6", "quintic", 6.0, [4e-5, 2e-5, 1e-5]),
    ],
)
@pytest.mark.slow
def test_convergence_order(smooth_reference, scheme, history, order, steps):
    """Error against the independent reference falls as dt^4 (RK4, Hermite history), dt^2 (RK4, linear) or
    dt^6 (RK6, quintic history: the interpolant keeps the scheme's order); tau = 0.293 ms is a multiple of none
    of the steps. (RK6 at 5e-6 s is at 5e-10, near the reference's own accuracy.)"""
    t, ref = smooth_reference
    errors = []
    for dt in steps:
        x = simulate(PAPER_MODE, 0.000293, 0.03, dt, history, SMOOTH, scheme=scheme).x_m[:: int(round(4e-5 / dt))]
        errors.append(np.max(np.abs(x - ref)) / np.max(np.abs(ref)))
    slope = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert abs(slope - order) <= 0.3, (errors, slope)


def test_rk6_keeps_its_order_over_a_rectangular_pulse():
    """The rectangular pulse makes x'' jump at grid points; the history keeps both one-sided values of x'', so
    the sixth order holds: successive halvings of the step shrink the change 64-fold. The jumps' images at
    edge + k tau (where higher derivatives jump) are grid points too when tau is a multiple of dt, as here; at
    other delays they fall inside steps and limit any fixed-step scheme's order."""
    runs = [
        simulate(PAPER_MODE, 0.0003, 0.03, dt, "quintic", PULSE, scheme="rk6").x_m[:: int(round(2e-5 / dt))]
        for dt in (2e-5, 1e-5, 5e-6, 2.5e-6)
    ]
    changes = [np.max(np.abs(a - b)) / np.max(np.abs(b)) for a, b in zip(runs, runs[1:])]
    assert 45 < changes[0] / changes[1] < 85 and 45 < changes[1] / changes[2] < 85, changes


def test_rk6_converges_with_separation_and_a_changing_delay():
    """The kinks of the friction law (contact separation) and of a piecewise-linear delay take any fixed-step
    scheme's order down; the sixth-order scheme still converges, to the run RK4 converges to."""
    contact = ContactSeparation(50.0, 0.3, 0.1)
    sched = parse_delay_schedule("0:0.0003,0.02:0.0003,0.04:0.00031")
    fine = simulate(PAPER_MODE, sched, 0.06, 6.25e-7, "quintic", PULSE, contact, scheme="rk6").x_m[::16]
    rk4 = simulate(PAPER_MODE, sched, 0.06, 6.25e-7, "hermite", PULSE, contact).x_m[::16]
    scale = np.max(np.abs(fine))
    assert np.max(np.abs(rk4 - fine)) / scale < 2e-6
    errors = []
    for dt in (1e-5, 2.5e-6):
        x = simulate(PAPER_MODE, sched, 0.06, dt, "quintic", PULSE, contact, scheme="rk6").x_m[:: int(round(1e-5 / dt))]
        errors.append(np.max(np.abs(x - fine)) / scale)
    assert errors[1] < errors[0] / 10 and errors[1] < 5e-5, errors


def test_scheme_and_history_must_match():
    for scheme, history in (("rk6", "hermite"), ("rk4", "quintic"), ("rk5", "hermite")):
        with pytest.raises(ValueError, match="scheme|history"):
            simulate(PAPER_MODE, 0.0003, 0.01, 1e-5, history, PULSE, scheme=scheme)
    with pytest.raises(ValueError, match="cannot resolve the mode"):  # RK6's limit is |s| dt <= 0.5
        simulate(PAPER_MODE, 0.0003, 0.01, 8e-5, "quintic", PULSE, scheme="rk6")


@pytest.mark.slow
@pytest.mark.parametrize("delay, tol", [(0.0003, 2e-3), (0.00082, 1e-4)])
def test_rectangular_pulse_and_separation_agree_with_the_reference(delay, tol):
    """At 0.82 ms the run stays linear (fourth order); at 0.3 ms the contact opens and the kink of the
    friction law at N = 0 brings the order down (about 2.8 measured): the error still shrinks with dt."""
    contact = ContactSeparation(50.0, 0.3, 0.1)
    r = simulate(PAPER_MODE, delay, 0.06, 1e-5, "hermite", PULSE, contact)
    ref = method_of_steps(PAPER_MODE, delay, r.t_s[::20], PULSE, contact)
    error = np.max(np.abs(r.x_m[::20] - ref)) / np.max(np.abs(ref))
    assert error <= tol
    finer = simulate(PAPER_MODE, delay, 0.06, 5e-6, "hermite", PULSE, contact).x_m[::40]
    assert np.max(np.abs(finer - ref)) / np.max(np.abs(ref)) < error / 4


# --- against the characteristic roots (Sec. 4.1) ---------------------------------------------------------------


@pytest.mark.parametrize("delay, duration", [(0.0005, 0.06), (0.0003, 0.25)])
def test_fitted_growth_and_frequency_equal_the_rightmost_root(delay, duration):
    r = run(delay, duration)
    late = r.t_s > duration - 0.03
    sigma, freq = fit_damped_sinusoid(r.t_s[late], r.x_m[late])
    root = rightmost_roots(PAPER_MODE, delay, 1)[0]
    assert sigma == pytest.approx(root.real, rel=0.01)
    assert freq == pytest.approx(root.freq_hz, rel=5e-4)


@pytest.mark.parametrize("delay, grows", [(0.000290, False), (0.000292, True), (0.00082, False)])
def test_paper_figs_12_13_stability(delay, grows):
    r = run(delay, 0.6)
    early = envelope(r.x_m, r.t_s, 0.05, 0.15)
    late = envelope(r.x_m, r.t_s, 0.5, 0.6)
    assert (late > 2 * early) if grows else (late < 0.5 * early)


# --- contact separation (Sec. 4.2.1, Figs 15-17) -----------------------------------------------------------------


@pytest.fixture(scope="module")
def bounded():
    return run(0.0003, 0.4, contact=ContactSeparation(50.0, 0.3, 0.1))


def test_separation_bounds_the_vibration(bounded):
    r = bounded
    a = envelope(r.x_m, r.t_s, 0.3, 0.35)
    b = envelope(r.x_m, r.t_s, 0.35, 0.4)
    assert b == pytest.approx(a, rel=1e-3)
    assert a > 2 * envelope(r.x_m, r.t_s, 0.006, 0.01)  # it grew from the impulse response first
    assert r.normal_force_N.min() == 0.0 and r.normal_force_N.max() > 50.0


def test_bounded_vibration_is_asymmetric(bounded):
    """Sec. 5.1: positive and negative peaks differ."""
    late = bounded.t_s > 0.3
    top, bottom = bounded.x_m[late].max(), -bounded.x_m[late].min()
    assert abs(top - bottom) > 0.05 * max(top, bottom)


def test_limit_cycle_amplitude_is_proportional_to_the_preload():
    """The model is piecewise linear and homogeneous: scaling N0 and the impulse scales x exactly; with
    the impulse fixed, the limit cycle (an attractor) still scales with N0 (Fig. 17's rise is linear)."""
    base = run(0.0003, 0.3, contact=ContactSeparation(50.0, 0.3, 0.1))
    scaled = run(0.0003, 0.3, excitation=Excitation(200.0, 0.005, 1e-4), contact=ContactSeparation(100.0, 0.3, 0.1))
    np.testing.assert_allclose(scaled.x_m, 2 * base.x_m, rtol=1e-9, atol=1e-22)
    amplitudes = []
    for n0 in (20.0, 50.0, 150.0):
        r = run(0.0003, 0.5, contact=ContactSeparation(n0, 0.3, 0.1))
        amplitudes.append(envelope(r.x_m, r.t_s, 0.45, 0.5))
    np.testing.assert_allclose(np.array(amplitudes) / np.array([20.0, 50.0, 150.0]), amplitudes[1] / 50.0, rtol=1e-3)


def test_unbounded_growth_is_not_clipped():
    """Far above the threshold separation cannot bound the vibration; the run shows it growing."""
    r = run(0.0005, 0.1, contact=ContactSeparation(50.0, 0.3, 0.1))
    assert envelope(r.x_m, r.t_s, 0.09, 0.1) > 100 * envelope(r.x_m, r.t_s, 0.04, 0.05)


# --- delays, ensembles, inputs ----------------------------------------------------------------------------------


def test_constant_schedule_equals_constant_delay():
    a = run(0.0003, 0.05)
    b = run(DelaySchedule((0.0, 1.0), (0.0003, 0.0003)), 0.05)
    np.testing.assert_array_equal(a.x_m, b.x_m)


def test_changing_delay_matches_until_it_changes_and_converges_after():
    sched = parse_delay_schedule("0:0.0003,0.03:0.0003,0.06:0.00028")
    const = run(0.0003, 0.08)
    runs = [
        simulate(PAPER_MODE, sched, 0.08, dt, "hermite", excitation=Excitation(100.0, 0.005, 1e-4, "smooth")).x_m
        for dt in (1e-5, 5e-6, 2.5e-6)
    ]
    early = run(sched, 0.08)
    k = int(0.03 / 1e-5)
    # equal to rounding: a changing delay is located from t at every step (an error of n ulp in the position),
    # a constant one at fixed offsets computed once
    scale = np.max(np.abs(const.x_m[: k + 1]))
    np.testing.assert_allclose(early.x_m[: k + 1], const.x_m[: k + 1], rtol=0, atol=1e-11 * scale)
    e1 = np.max(np.abs(runs[0] - runs[1][::2]))
    e2 = np.max(np.abs(runs[1][::2] - runs[2][::4]))
    assert 10 < e1 / e2 < 24  # fourth order: 16


def test_schedule_interpolates_between_knots():
    sched = parse_delay_schedule("0.2:0.0003, 0.4:0.00028")
    np.testing.assert_allclose(sched.at([0.0, 0.2, 0.3, 0.4, 1.0]), [0.0003, 0.0003, 0.00029, 0.00028, 0.00028])


def test_ensemble_equals_single_runs():
    modes = [PAPER_MODE, ModeParameters(1600.0, 0.01, 2e7), ModeParameters(1500.0, 0.005, 5e7)]
    delays = [0.0003, 0.0004, 0.00029]
    floors = [ContactSeparation(n0, 0.3, 0.1).friction_floor_m_s2 for n0 in (50.0, 20.0, 80.0)]
    many = simulate_ensemble(ModeArrays.of(*modes), delays, 0.05, 1e-5, "hermite", PULSE, floors)
    for row, mode, tau, n0 in zip(many, modes, delays, [50.0, 20.0, 80.0]):
        np.testing.assert_array_equal(
            row,
            simulate(
                mode, tau, 0.05, dt_s=1e-5, history="hermite", excitation=PULSE, contact=ContactSeparation(n0, 0.3, 0.1)
            ).x_m,
        )


def test_acceleration_output_is_the_equation_of_motion():
    """a = -2 n v - omega_n^2 x + k_n x(t - tau) + p(t) at every step; tau = 30 dt, so x(t - tau) is a sample."""
    r = run(0.0003, 0.05)
    n, wn2 = PAPER_MODE.damping_rate_1_s, PAPER_MODE.natural_frequency_rad_s**2
    delayed = np.concatenate([np.zeros(30), r.x_m[:-30]])
    pulse = np.where((r.t_s + 5e-6 >= 0.005) & (r.t_s + 5e-6 < 0.0051), 100.0, 0.0)
    expected = -2 * n * r.v_m_s - wn2 * r.x_m + 3e7 * delayed + pulse
    np.testing.assert_allclose(r.a_m_s2, expected, rtol=1e-9, atol=1e-9 * np.max(np.abs(expected)))


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(delay=5e-6), "at least the time step"),
        (dict(delay=DelaySchedule((0.0, 0.1), (0.0003, 1e-6))), "at least the time step"),
        (dict(duration_s=0.0), "duration_s"),
        (dict(dt_s=-1.0), "dt_s"),
        (dict(history="cubic"), "history"),
    ],
)
def test_bad_simulation_input(kwargs, match):
    args = (
        dict(
            mode=PAPER_MODE,
            delay=0.0003,
            duration_s=0.01,
            dt_s=1e-5,
            history="hermite",
            excitation=PULSE,
        )
        | kwargs
    )
    with pytest.raises(ValueError, match=match):
        simulate(**args)


@pytest.mark.parametrize("text", ["0:0.0003,0.1", "a:b", "0.1:0.0003,0.0:0.0003", "0:-1"])
def test_bad_schedule_text(text):
    with pytest.raises(ValueError):
        parse_delay_schedule(text)


def test_contact_constants():
    c = ContactSeparation(50.0, 0.3, 0.1)
    assert c.friction_floor_m_s2 == pytest.approx(-150.0)
    assert c.contact_stiffness_N_m(PAPER_MODE) == pytest.approx(1e7)  # inside the paper's 1e6-1e8 N/m
    assert math.isclose(c.friction_coefficient * c.contact_stiffness_N_m(PAPER_MODE) / c.modal_mass_kg, 3e7)


def test_a_step_that_cannot_resolve_the_mode_is_refused():
    """At f_n = 1e5 Hz and dt = 1e-5 s, omega_n dt = 6.3 > 2.8: RK4 itself would blow up (the mode is stable)."""
    fast = ModeParameters(1e5, 0.005, 3e7)
    with pytest.raises(ValueError, match=r"cannot resolve the mode .* needs dt_s <= 2.36e-06 s"):
        simulate(fast, 0.0003, 0.01, 1e-5, "hermite", PULSE)
    assert np.isfinite(simulate(fast, 0.0003, 0.01, 2e-6, "hermite", PULSE).x_m).all()
    # the paper's coarsest step (Sec. 4.1: 1e-4 s) still resolves the paper's mode
    assert np.isfinite(simulate(PAPER_MODE, 0.0003, 0.05, 1e-4, "hermite", PULSE).x_m).all()


def test_an_overflowing_run_is_cut_or_refused_never_written_as_nan():
    r = simulate(ModeParameters(1500.0, 0.005, 8e7), 0.0003, 1.0, 1e-5, "hermite", PULSE)
    k = r.overflow_index
    assert k is not None and np.isfinite(r.x_m[:k]).all()
    assert not np.isfinite([r.x_m[k], r.v_m_s[k], r.a_m_s2[k]]).all()
    cut = r.before_overflow()
    assert len(cut.t_s) == k and np.isfinite(cut.a_m_s2).all()
    with pytest.raises(ValueError, match=r"past the floating-point range at t = 0\.\d+ s"):
        r.require_finite()
    assert run(0.0003, 0.05).require_finite().overflow_index is None


def test_a_watched_run_reports_its_steps_and_gives_the_same_bits():
    """simulate(progress=...) runs the compiled engine in a thread and counts its steps; the result is bit for
    bit the unwatched run's, for both schemes."""
    import numpy as np

    from squeal_delay.model.mode import PAPER_MODE
    from squeal_delay.simulation.inputs import ContactSeparation, Excitation
    from squeal_delay.simulation.simulate import simulate

    for scheme, history in (("rk4", "hermite"), ("rk6", "quintic")):
        args = (PAPER_MODE, 0.0003, 2.0, 1e-6, history, Excitation(10.0, 0.0, 1e-4), ContactSeparation(50.0, 0.3, 1.0))
        steps = []
        watched = simulate(*args, scheme, progress=steps.append)
        plain = simulate(*args, scheme)
        assert np.array_equal(watched.x_m, plain.x_m) and np.array_equal(watched.a_m_s2, plain.a_m_s2)
        done = [s.done for s in steps]
        assert done == sorted(done) and done[-1] == steps[-1].total == 2_000_000
        assert str(steps[-1]) == "2000000 of 2000000 steps"
