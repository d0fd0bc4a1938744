"""The engine for n degrees of freedom (squeal_delay.simulation.coupled) against what it must equal:

- for n = 1, today's one-mode engine (``simulate``), linear and with contact separation;
- on hidden models (independent Eq. (1) modes behind random transforms, as the known-answer set of the coupled
  stability builds them), the one-mode method of steps with DOP853 per mode (tests/method_of_steps.py), which shares
  nothing with the engine: fourth order for RK4 with Hermite history, sixth for RK6 with quintic history;
- a linear run's growth rate and frequency, the rightmost characteristic root of ``coupled_rightmost_roots``;
- with contact separation, an independent method of steps that writes the contact's physical forces, and a cycle
  that settles and scales with the preload.
"""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from method_of_steps import coupled_method_of_steps, method_of_steps  # noqa: E402

from squeal_delay.errors import InputError  # noqa: E402
from squeal_delay.model.coupled import CoupledModel  # noqa: E402
from squeal_delay.model.mode import ModeParameters  # noqa: E402
from squeal_delay.signals.timefreq import fit_damped_sinusoid  # noqa: E402
from squeal_delay.simulation.coupled import Contact, ForcePulse, coupled_simulate  # noqa: E402
from squeal_delay.simulation.inputs import ContactSeparation, Excitation  # noqa: E402
from squeal_delay.simulation.simulate import simulate  # noqa: E402
from squeal_delay.stability.coupled_spectrum import coupled_rightmost_roots  # noqa: E402

PAPER = ModeParameters(1500.0, 0.005, 3.0e7)


def hidden(modes, seed):
    """Modes (natural_frequency_hz, damping_ratio, coupling_per_s2) behind random transforms: M = P Q, C = P C0 Q,
    K = P K0 Q, D = P D0 Q; then y = Q x obeys the modes' own Eq. (1) with the force P^-1 e_k p."""
    rng = np.random.default_rng(seed)
    k = len(modes)
    w = np.array([2 * math.pi * f for f, _, _ in modes])
    c0 = np.diag([2 * z * wi for (_, z, _), wi in zip(modes, w)])
    k0, d0 = np.diag(w**2), np.diag([kn for _, _, kn in modes])
    p = np.eye(k) + 0.4 * rng.standard_normal((k, k))
    q = np.eye(k) + 0.4 * rng.standard_normal((k, k))
    return p, q, CoupledModel(p @ q, p @ c0 @ q, p @ k0 @ q, p @ d0 @ q)


@pytest.mark.parametrize(
    "scheme, history, contact",
    [("rk4", "hermite", False), ("rk4", "linear", False), ("rk6", "quintic", False), ("rk4", "hermite", True),
     ("rk6", "quintic", True)],
)  # fmt: skip
def test_one_degree_of_freedom_is_todays_one_mode_run(scheme, history, contact):
    """The paper's mode per unit modal mass; its contact per unit mass too (kappa' = k_n / mu, N0' = N0 / m), the
    spring outside the modal model: the one-mode law max(k_n x(t - tau), -mu N0 / m)."""
    sep = ContactSeparation(50.0, 0.3, 0.1) if contact else None
    one = simulate(PAPER, 3e-4, 0.4, 1e-5, history, Excitation(100.0, 0.01, 1e-4), sep, scheme=scheme)
    contacts = []
    if contact:
        kappa = sep.contact_stiffness_N_m(PAPER) / sep.modal_mass_kg
        contacts = [Contact((1.0,), (1.0,), kappa, 50.0 / 0.1, 0.3, 1.0, spring_in_stiffness=False)]
    many = coupled_simulate(
        CoupledModel.from_mode(PAPER), 3e-4, 0.4, 1e-5, ForcePulse(0, 100.0, 0.01, 1e-4), scheme, history, contacts
    )
    scale = np.abs(one.x_m).max()
    # the same sums in another order: round-off, 4e4 steps of it (1e-10 measured), and more at each opening
    assert np.abs(many.x_m[:, 0] - one.x_m).max() <= 1e-9 * scale
    assert np.abs(many.v_m_s[:, 0] - one.v_m_s).max() <= 1e-9 * np.abs(one.v_m_s).max()
    if contact:
        assert one.normal_force_N.min() == 0.0  # the contact does open
        # N' = N0' + kappa' x per unit mass is the contact's N over m
        assert np.allclose(many.normal_force_N[:, 0] * 0.1, one.normal_force_N, rtol=0, atol=1e-9 * 50.0)


HIDDEN = [
    ([(1500.0, 0.005, 3e7), (2400.0, 0.008, 6e7)], 11),
    ([(1500.0, 0.005, 3e7), (2400.0, 0.008, 6e7), (3100.0, 0.012, 1.5e8)], 3),
    ([(1800.0, 0.004, 4e7), (1800.0, 0.004, 4e7), (2700.0, 0.01, 9e7), (900.0, 0.02, 1e7)], 5),
    ([(1200.0, 0.01, 1e7), (2300.0, 0.006, 5e7), (3400.0, 0.01, 1.2e8), (1500.0, 0.005, 3e7), (700.0, 0.03, 4e6),
      (2500.0, 0.001, -1e7)], 7),
]  # fmt: skip


@pytest.mark.parametrize(
    "modes, seed",
    [pytest.param(m, seed, marks=[pytest.mark.slow] if len(m) > 2 else []) for m, seed in HIDDEN],
    ids=[f"{len(m)}dof" for m, _ in HIDDEN],
)
def test_hidden_models_converge_at_the_order_each_scheme_promises(modes, seed):
    p, q, model = hidden(modes, seed)
    tau, duration, dof, amp = 2.0e-4, 0.02, 1, 100.0
    times = np.arange(int(round(duration / 1e-5)) + 1) * 1e-5
    force = np.linalg.solve(p, np.eye(len(modes))[:, dof]) * amp  # P^-1 e_k, the modes' share of the pulse
    ys = [
        method_of_steps(ModeParameters(*mode), tau, times, Excitation(force[i], 0.002, 0.001, "smooth"))
        for i, mode in enumerate(modes)
    ]
    truth = np.linalg.solve(q, np.array(ys)).T
    scale = np.abs(truth).max()
    for scheme, low, high in (("rk4", 14.0, 18.5), ("rk6", 52.0, 76.0)):
        errors = []
        for dt in (1e-5, 5e-6, 2.5e-6):
            run = coupled_simulate(model, tau, duration, dt, ForcePulse(dof, amp, 0.002, 0.001, "smooth"), scheme)
            errors.append(np.abs(run.x_m[:: int(round(1e-5 / dt))] - truth).max() / scale)
        ratios = [errors[0] / errors[1], errors[1] / errors[2]]
        assert all(low <= r <= high for r in ratios), (scheme, errors, ratios)  # 2^4 = 16, 2^6 = 64
        assert errors[-1] < (1e-4 if scheme == "rk4" else 1e-8), (scheme, errors)


@pytest.mark.slow
def test_the_general_reference_agrees_with_the_modes_own():
    """The n-DOF method of steps (used below with contacts) against the per-mode truth on a hidden model."""
    p, q, model = hidden(HIDDEN[1][0], HIDDEN[1][1])
    times = np.arange(1501) * 1e-5
    force = np.linalg.solve(p, np.eye(3)[:, 0]) * 50.0
    ys = [
        method_of_steps(ModeParameters(*mode), 2e-4, times, Excitation(force[i], 0.002, 0.001, "smooth"))
        for i, mode in enumerate(HIDDEN[1][0])
    ]
    truth = np.linalg.solve(q, np.array(ys)).T
    m = model
    ref = coupled_method_of_steps(
        m.mass_kg, m.damping_N_s_per_m, m.stiffness_N_per_m, m.delayed_stiffness_N_per_m, 2e-4, times,
        (0, 50.0, 0.002, 0.001, "smooth"),
    )  # fmt: skip
    assert np.abs(ref - truth).max() <= 1e-10 * np.abs(truth).max()


@pytest.mark.parametrize("modes, tau, seed", [([(1500.0, 0.005, 3e7), (4200.0, 0.01, 2e8)], 3e-4, 1),
                                              ([(1800.0, 0.004, 4e7), (3100.0, 0.012, 1.5e8)], 1e-3, 2)])  # fmt: skip
def test_a_linear_run_grows_at_the_rightmost_root(modes, tau, seed):
    """Once the other roots have decayed, every degree of freedom oscillates at Im s / 2 pi and grows at Re s of
    the rightmost root, found by collocation and Newton's method on det T(s) = 0 (no integration)."""
    _, _, model = hidden(modes, seed)
    root = complex(coupled_rightmost_roots(model, tau, 2)[0].value)
    assert root.real > 0
    for scheme in ("rk4", "rk6"):
        run = coupled_simulate(model, tau, 0.4, 5e-6, ForcePulse(0, 100.0, 0.002, 1e-4), scheme)
        late = run.t_s > 0.3
        for k in range(model.dof):
            growth, freq = fit_damped_sinusoid(run.t_s[late], run.x_m[late, k])
            assert growth == pytest.approx(root.real, rel=1e-3), (scheme, k)
            assert freq == pytest.approx(root.imag / (2 * math.pi), rel=1e-5), (scheme, k)


def two_dof_contact(preload_N=50.0):
    """A pad on a disc in two degrees of freedom (tangential, normal), its contact's spring in K and all its
    friction delayed; the closed contact's linearization in K and D, built from the contact's terms."""
    w1, w2 = 2 * math.pi * 1500.0, 2 * math.pi * 2300.0
    kappa, mu, beta = 2.0e7, 0.3, 1.0
    m = np.diag([0.1, 0.2])
    tangent, normal = np.array([1.0, 0.0]), np.array([0.3, 1.0])
    structure = np.array([[0.1 * w1**2, -3e5], [-3e5, 0.2 * w2**2 - kappa]])
    k = structure + kappa * np.outer(normal, normal) - (1 - beta) * mu * kappa * np.outer(tangent, normal)
    d = beta * mu * kappa * np.outer(tangent, normal)
    c = np.diag([2 * 0.005 * w1 * 0.1, 2 * 0.01 * w2 * 0.2])
    contact = Contact(tuple(normal), tuple(tangent), kappa, preload_N, mu, beta, True)
    return CoupledModel(m, c, k, d, ("tangential", "normal")), contact


@pytest.mark.slow
def test_contact_separation_agrees_with_an_independent_method_of_steps():
    model, contact = two_dof_contact()
    assert complex(coupled_rightmost_roots(model, 3e-4, 1)[0].value).real > 0  # the closed contact squeals
    run = coupled_simulate(model, 3e-4, 0.04, 1e-6, ForcePulse(0, 20.0, 0.002, 1e-4), "rk6", contacts=[contact])
    assert 0.2 < float(np.mean(run.normal_force_N[:, 0] == 0.0)) < 0.6  # open a good part of each cycle
    m = model
    ref = coupled_method_of_steps(
        m.mass_kg, m.damping_N_s_per_m, m.stiffness_N_per_m, m.delayed_stiffness_N_per_m, 3e-4, run.t_s[::100],
        (0, 20.0, 0.002, 1e-4, "rect"),
        [(contact.normal, contact.tangential, contact.stiffness_N_per_m, contact.preload_N,
          contact.friction_coefficient, contact.delayed_fraction, True)],
        rtol=1e-11, atol=1e-16,
    )  # fmt: skip
    # each opening is a kink a fixed step crosses at first order: agreement to a few 1e-5 over 25 cycles
    assert np.abs(run.x_m[::100] - ref).max() <= 2e-4 * np.abs(ref).max()


def test_the_contact_bounds_a_cycle_that_settles_and_scales_with_the_preload():
    model, contact = two_dof_contact(50.0)
    _, doubled = two_dof_contact(100.0)
    one = coupled_simulate(model, 3e-4, 0.3, 1e-6, ForcePulse(0, 20.0, 0.002, 1e-4), "rk6", contacts=[contact])
    two = coupled_simulate(model, 3e-4, 0.3, 1e-6, ForcePulse(0, 40.0, 0.002, 1e-4), "rk6", contacts=[doubled])
    window = 5000  # 5 ms, about 7 cycles
    for k in range(2):
        peaks = [
            np.abs(one.x_m[len(one.t_s) - (i + 1) * window : len(one.t_s) - i * window, k]).max() for i in range(4)
        ]
        assert max(peaks) - min(peaks) <= 1e-5 * max(peaks), peaks  # settled
    # the law is positively homogeneous: preload and pulse doubled, the whole run doubles
    assert np.abs(two.x_m - 2.0 * one.x_m).max() <= 1e-12 * np.abs(two.x_m).max()
    linear = coupled_simulate(model, 3e-4, 0.3, 1e-6, ForcePulse(0, 20.0, 0.002, 1e-4), "rk6")
    assert np.abs(linear.x_m).max() > 1e3 * np.abs(one.x_m).max()  # without separation it grows on


def test_an_initial_displacement_is_a_constant_history():
    model, _ = two_dof_contact()
    x0 = (1e-6, -2e-6)
    run = coupled_simulate(model, 2e-4, 0.01, 1e-6, None, "rk6", initial_displacement_m=x0)
    assert np.all(run.x_m[0] == x0) and np.all(run.v_m_s[0] == 0.0)
    m = model
    ref = coupled_method_of_steps(
        m.mass_kg, m.damping_N_s_per_m, m.stiffness_N_per_m, m.delayed_stiffness_N_per_m, 2e-4, run.t_s[::50],
        x0=x0, rtol=1e-12, atol=1e-18,
    )  # fmt: skip
    assert np.abs(run.x_m[::50] - ref).max() <= 1e-8 * np.abs(ref).max()


@pytest.mark.parametrize(
    "kwargs, parameter",
    [
        ({"dt_s": 1.9e-4}, "dt_s"),
        ({"delay": 1e-7}, "delay_s"),
        ({"scheme": "euler"}, "scheme"),
        ({"history": "quintic"}, "history"),
        ({"initial_displacement_m": [1.0]}, "initial_displacement_m"),
        ({"excitation": ForcePulse(5, 1.0, 0.001, 1e-4)}, "dof"),
        ({"excitation": ForcePulse(0, 1.0, 0.02, 1e-4)}, "width_s"),
        ({"contacts": [Contact((1.0,), (1.0,), 1e7, 50.0, 0.3)]}, "contacts"),
    ],
)
def test_a_run_that_cannot_be_made_names_its_parameter(kwargs, parameter):
    model, _ = two_dof_contact()
    args = {"delay": 2e-4, "duration_s": 0.01, "dt_s": 1e-6} | kwargs
    with pytest.raises(InputError) as err:
        coupled_simulate(model, args.pop("delay"), args.pop("duration_s"), args.pop("dt_s"), **args)
    assert err.value.parameter == parameter, str(err.value)


@pytest.mark.parametrize("scheme, history", [("rk4", "hermite"), ("rk4", "linear"), ("rk6", "quintic")])
def test_a_delay_of_one_step_reads_the_steps_own_start(scheme, history):
    """tau = dt: the last stage's delayed time is the step's start, never the step being computed (a run watched
    by a progress bar starts from NaN-filled arrays, which any such read would spread)."""
    one = simulate(PAPER, 1e-5, 0.05, 1e-5, history, Excitation(100.0, 0.01, 1e-4), scheme=scheme)
    steps = []
    many = coupled_simulate(CoupledModel.from_mode(PAPER), 1e-5, 0.05, 1e-5, ForcePulse(0, 100.0, 0.01, 1e-4), scheme,
                            history, progress=steps.append)  # fmt: skip
    assert np.all(np.isfinite(many.x_m)) and all(s.done <= s.total for s in steps)  # a fast run may report none
    assert np.abs(many.x_m[:, 0] - one.x_m).max() <= 1e-12 * np.abs(one.x_m).max()


@pytest.mark.parametrize(
    "dof, contact, scheme, history, shape",
    [(2, True, "rk4", "hermite", "rect"), (2, True, "rk6", "quintic", "smooth"),
     (2, False, "rk4", "linear", "rect"), (3, False, "rk6", "quintic", "rect"),
     (6, False, "rk4", "hermite", "smooth"), (1, False, "rk4", "hermite", "rect")],
)  # fmt: skip
def test_the_generated_kernel_is_the_loop_kernel_bit_for_bit(dof, contact, scheme, history, shape):
    """The kernel written out per size (coupled_unrolled) does the loop kernel's operations in its order."""
    if contact:
        model, c = two_dof_contact()
        contacts = [c]
    else:
        modes = [(1500.0 + 700.0 * k, 0.005, 3e7 * (1 + k)) for k in range(dof)]
        _, _, model = hidden(modes, dof)
        contacts = []
    kw = dict(contacts=contacts, scheme=scheme, history=history,
              excitation=ForcePulse(0, 20.0, 0.002, 2e-4, shape))  # fmt: skip
    a = coupled_simulate(model, 3e-4, 0.03, 2e-6, **kw)
    b = coupled_simulate(model, 3e-4, 0.03, 2e-6, kernel="loops", **kw)
    assert np.abs(a.x_m).max() > 0
    if contact:
        assert np.any(a.normal_force_N == 0.0)  # the contact opened: its branches ran
    for name in ("x_m", "v_m_s", "a_m_s2"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


def test_a_delay_schedule_runs_the_loop_kernel():
    from squeal_delay.simulation.inputs import DelaySchedule

    _, _, model = hidden([(1500.0, 0.005, 3e7), (2600.0, 0.01, 5e7)], 3)
    schedule = DelaySchedule((0.0, 0.02), (3e-4, 1e-4))
    a = coupled_simulate(model, schedule, 0.03, 2e-6, ForcePulse(0, 20.0, 0.002, 2e-4))
    b = coupled_simulate(model, schedule, 0.03, 2e-6, ForcePulse(0, 20.0, 0.002, 2e-4), kernel="loops")
    assert np.array_equal(a.x_m, b.x_m)
    with pytest.raises(InputError) as err:
        coupled_simulate(model, 3e-4, 0.03, 2e-6, kernel="fast")
    assert err.value.parameter == "kernel"
