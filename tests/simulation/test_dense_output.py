"""The run read off its own history interpolant between the steps (``simulate(..., output_dt_s=...)``): exact for
the polynomials each interpolant holds, of the scheme's order against the independent method of steps, and equal
to the steps themselves where the output falls on them."""

import numpy as np
import pytest
from method_of_steps import method_of_steps

from squeal_delay.model.mode import PAPER_MODE
from squeal_delay.simulation.engine import _dense_output
from squeal_delay.simulation.inputs import Excitation
from squeal_delay.simulation.simulate import simulate

SMOOTH = Excitation(100.0, 0.001, 0.002, "smooth")
DELAY_S = 0.000293  # a multiple of none of the steps


def polynomial_run(coefficients, dt, steps):
    """x, v, a and the left-hand a at each step's end of the polynomial x(t) with these coefficients (highest
    first), sampled at the steps t = 0, dt, ...: what the engine stores."""
    p = np.poly1d(coefficients)
    t = np.arange(steps + 1) * dt
    a = p.deriv(2)(t)
    return p, (p(t), p.deriv()(t), a, np.append(a[1:], 0.0))


@pytest.mark.parametrize("kind, degree", [(2, 5), (0, 3), (1, 1)])
def test_each_interpolant_holds_the_polynomials_of_its_degree(kind, degree):
    """Quintic Hermite (RK6) is exact up to degree 5, cubic Hermite (RK4) up to 3, linear up to 1: x, and v
    with it (and x'' for the quintic), at output times between the steps."""
    rng = np.random.default_rng(7)
    dt, steps, out_dt = 0.3, 10, 0.07  # 0.07 s: every fraction of a step
    p, (x, v, a, a_end) = polynomial_run(rng.normal(size=degree + 1), dt, steps)
    n_out = int(steps * dt / out_dt) + 1
    out = [np.empty(n_out) for _ in range(3)]
    _dense_output(x, v, a, a_end, dt, out_dt, kind, *out)
    t = np.arange(n_out) * out_dt
    scale = np.max(np.abs(p(t)))
    np.testing.assert_allclose(out[0], p(t), rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(out[1], p.deriv()(t), rtol=0, atol=1e-11 * scale)
    if kind == 2:
        np.testing.assert_allclose(out[2], p.deriv(2)(t), rtol=0, atol=1e-10 * scale)


@pytest.mark.parametrize("kind, degree", [(2, 6), (0, 4)])
def test_each_interpolant_misses_the_next_degree(kind, degree):
    """The degree one higher is not held (the test above could not pass by accident)."""
    dt, steps, out_dt = 0.3, 10, 0.07
    p, (x, v, a, a_end) = polynomial_run([1.0] + [0.0] * degree, dt, steps)
    out = [np.empty(int(steps * dt / out_dt) + 1) for _ in range(3)]
    _dense_output(x, v, a, a_end, dt, out_dt, kind, *out)
    t = np.arange(len(out[0])) * out_dt
    assert np.max(np.abs(out[0] - p(t))) > 1e-9 * np.max(np.abs(p(t)))  # 1e-12 where held


@pytest.fixture(scope="module")
def reference():
    t = np.arange(0, 0.02 + 1e-12, 1e-5)
    return t, method_of_steps(PAPER_MODE, DELAY_S, t, SMOOTH)


@pytest.mark.parametrize(
    "scheme, history, order, steps",
    [("rk6", "quintic", 6.0, [4e-5, 3e-5, 2e-5]), ("rk4", "hermite", 4.0, [4e-5, 3e-5, 2e-5])],
)
def test_output_between_coarse_steps_keeps_the_order(reference, scheme, history, order, steps):
    """Output every 1e-5 s from steps up to four times coarser: the error against DOP853's method of steps,
    over every output value (most of them between steps), falls as dt^6 for RK6 and dt^4 for RK4."""
    t, ref = reference
    errors = []
    for dt in steps:
        r = simulate(PAPER_MODE, DELAY_S, 0.02, dt, history, SMOOTH, scheme=scheme, output_dt_s=1e-5)
        n = min(len(r.x_m), len(t))  # 3e-5 s steps end at 0.02001 s
        np.testing.assert_allclose(r.t_s[:n], t[:n], rtol=0, atol=1e-15)
        errors.append(np.max(np.abs(r.x_m[:n] - ref[:n])) / np.max(np.abs(ref)))
    slope = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert abs(slope - order) <= 0.4, (errors, slope)
    assert errors[0] < (2e-4 if scheme == "rk6" else 1e-2)


@pytest.mark.parametrize("scheme, history", [("rk6", "quintic"), ("rk4", "hermite"), ("rk4", "linear")])
def test_output_on_the_steps_is_the_steps(scheme, history):
    """An output spacing of two steps returns every second step's x, v and x'' bit for bit."""
    plain = simulate(PAPER_MODE, DELAY_S, 0.01, 1e-5, history, SMOOTH, scheme=scheme)
    dense = simulate(PAPER_MODE, DELAY_S, 0.01, 1e-5, history, SMOOTH, scheme=scheme, output_dt_s=2e-5)
    assert len(dense.x_m) == len(plain.x_m[::2])
    for name in ("x_m", "v_m_s", "a_m_s2"):
        assert np.array_equal(getattr(dense, name), getattr(plain, name)[::2]), name
    assert dense.settings["output_dt_s"] == 2e-5
    # 2.5 steps apart: every second output falls on a step, read off the interpolant at fraction 0
    between = simulate(PAPER_MODE, DELAY_S, 0.01, 1e-5, history, SMOOTH, scheme=scheme, output_dt_s=2.5e-5)
    for name in ("x_m", "v_m_s", "a_m_s2"):
        assert np.array_equal(getattr(between, name)[::2], getattr(plain, name)[::5]), name


def test_velocity_between_steps_is_the_derivative_of_the_output():
    """v out of the quintic is the derivative of x out of it: its central difference agrees to O(h^2)."""
    r = simulate(PAPER_MODE, DELAY_S, 0.01, 4e-5, "quintic", SMOOTH, scheme="rk6", output_dt_s=1e-6)
    central = (r.x_m[2:] - r.x_m[:-2]) / 2e-6
    assert np.max(np.abs(central - r.v_m_s[1:-1])) < 1e-4 * np.max(np.abs(r.v_m_s))


@pytest.mark.parametrize("value", [0.0, -1e-5, float("nan"), float("inf"), 1e-14, 1.0])
def test_bad_output_spacing_is_refused_by_name(value):
    with pytest.raises(ValueError, match="output_dt_s"):
        simulate(PAPER_MODE, DELAY_S, 0.01, 1e-5, "hermite", SMOOTH, output_dt_s=value)
