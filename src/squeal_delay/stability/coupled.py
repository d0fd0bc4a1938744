"""Exact stability of a coupled model over the delay: every crossing of the imaginary axis, its root tendency and
multiplicity, the unstable-root count on every interval and the delay margin.

The model is ``M x'' + C x' + K x = D x(t - tau)`` (:class:`squeal_delay.model.coupled.CoupledModel`), with the
characteristic matrix ``T(s, tau) = A(s) - z D``, ``A(s) = s^2 M + s C + K`` and ``z = exp(-s tau)``. The method
generalizes the one-mode direct method (:mod:`squeal_delay.stability.direct`, the paper's Sec. 2.2):

1. **Crossing frequencies, algebraically.** A root s = i omega with |z| = 1 has ``A(s) v = z D v`` and, taking
   complex conjugates (the matrices are real, s-bar = -s, z-bar = 1/z), ``A(-s) w = z^-1 D w`` with w = v-bar.
   Their Kronecker product removes z: ``[A(s) (x) A(-s) - D (x) D] (v (x) w) = 0``, a polynomial eigenvalue
   problem of degree 4 in s and size n^2 (Chen, Gu and Nett, Syst. Control Lett. 26 (1995) 107-117, in the
   polynomial form of Jarlebring and Hochstenbach). Every crossing frequency is among its imaginary
   eigenvalues; they are found by the eigenvalues of its companion matrix (4 n^2 square), with s scaled by the
   model's own frequency.
2. **The delays.** At each candidate omega the eigenvalues z of the pencil (A(i omega), D) on the unit circle give
   ``tau_0 = -arg(z) / omega (mod 2 pi / omega)`` and the sequence ``tau_k = tau_0 + 2 pi k / omega``.
3. **Newton's method** refines each (omega, tau_0) on the bordered system ``T(i omega, tau) v = 0, c^H v = 1``
   to working precision.
4. **Root tendency** ``sgn Re(ds/dtau) = -sgn Re(u^H T_tau v / u^H T_s v)`` from the left and right null vectors;
   at a crossing of multiplicity m (the null space of T has dimension m: a disc's doublet modes) the m values
   ds/dtau are the eigenvalues of ``-(U^H T_s V)^-1 U^H T_tau V``. As for one mode, the tendency is the same at
   every tau_k of a sequence (Re (ds/dtau)^-1 differs between them by the imaginary tau / s).
5. **Counts**, in ascending delay, from the delay-free count of ``s^2 M + s C + (K - D)``; delay-free roots on the
   axis (undamped models) are placed by their tendency at tau = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from squeal_delay.errors import InputError
from squeal_delay.model.coupled import CoupledModel

__all__ = [
    "CROSSING_COLUMNS",
    "EXACT_ROUTE_DOF",
    "MAX_EXACT_DOF",
    "MAX_SWEEP_DOF",
    "MAX_CROSSINGS",
    "CoupledCrossing",
    "CoupledStability",
    "CrossingBranch",
    "analyse_coupled",
    "crossing_branches",
    "crossing_rows",
    "delay_free_roots",
    "mode_participation",
    "onset_mode",
    "shape_table",
    "stability_summary",
    "sweep_frequencies",
]

#: The most degrees of freedom the exact method takes: its companion matrix is 4 n^2 square, so its cost grows
#: like n^6 (measured on the project's 2-core VM: n = 10 in 0.06 s, n = 20 in 1.7 s; n = 24, a 2304-square
#: eigenproblem, in about 5 s).
MAX_EXACT_DOF = 24

#: The most crossings a table may hold (as for one mode).
MAX_CROSSINGS = 200_000

_AXIS = 1e-7  # |Re s| / |s| under which a Kronecker eigenvalue is a candidate for the imaginary axis
_UNIT = 1e-4  # | |z| - 1 | under which a pencil eigenvalue is a candidate for the unit circle
_NULL = 1e-8  # singular values of T under this fraction of its largest span its null space


@dataclass(frozen=True)
class CrossingBranch:
    """A root (or m roots) at s = i omega for the delays ``first_delay_s + 2 pi k / omega``, k = 0, 1, ...

    ``tendencies`` holds sgn Re(ds/dtau) of each of the ``multiplicity`` roots (+1 into the right half-plane).
    """

    omega_rad_s: float
    first_delay_s: float
    multiplicity: int
    tendencies: tuple[int, ...]

    @property
    def period_s(self) -> float:
        """2 pi / omega: the spacing of the branch's delays, s."""
        return 2.0 * math.pi / self.omega_rad_s


@dataclass(frozen=True)
class CoupledCrossing:
    """One delay at which ``multiplicity`` root pairs +-i omega cross the imaginary axis."""

    delay_s: float
    omega_rad_s: float
    root_tendency: int
    multiplicity: int
    unstable_before: int
    unstable_after: int

    @property
    def freq_hz(self) -> float:
        """omega / (2 pi), Hz."""
        return self.omega_rad_s / (2.0 * math.pi)


@dataclass(frozen=True)
class CoupledStability:
    """The exact stability of a coupled model for ``0 < tau <= tau_max_s`` (module doc).

    Attributes
    ----------
    delay_free_unstable : int
        Roots in Re s > 0 of the delay-free model (D applied at once).
    unstable_at_zero_delay : int
        Roots in Re s > 0 for small tau > 0: the delay-free count plus the axis roots that the delay moves right.
    zero_root : bool
        det(K - D) = 0: s = 0 is a root at every delay, and no delay makes the model asymptotically stable.
    axis_roots_stay : bool
        A delay-free root on the imaginary axis (s != 0) that the delay does not move off it to first order (with
        D = 0 an undamped model keeps its roots there at every delay): no interval is claimed stable.
    branches : tuple of CrossingBranch
        Every crossing frequency with its first delay, in ascending frequency.
    crossings : tuple of CoupledCrossing
        Every crossing for 0 <= tau <= tau_max_s in ascending delay; tau = 0 rows only for delay-free roots on the
        imaginary axis.
    """

    model: CoupledModel
    tau_max_s: float
    delay_free_unstable: int
    unstable_at_zero_delay: int
    zero_root: bool
    axis_roots_stay: bool
    branches: tuple[CrossingBranch, ...]
    crossings: tuple[CoupledCrossing, ...]

    def unstable_count(self, delay_s: float) -> int:
        """Roots in Re s > 0 at ``delay_s`` (0 < delay_s <= tau_max_s, not at a crossing)."""
        count = self.unstable_at_zero_delay
        for c in self.crossings:
            if 0.0 < c.delay_s < delay_s:
                count = c.unstable_after
        return count

    def stable_intervals(self) -> list[tuple[float, float]]:
        """The delay intervals (s) within (0, tau_max_s] where no root lies in Re s >= 0."""
        if self.zero_root or self.axis_roots_stay:
            return []
        edges = [0.0] + [c.delay_s for c in self.crossings if c.delay_s > 0.0] + [self.tau_max_s]
        counts = [self.unstable_at_zero_delay] + [c.unstable_after for c in self.crossings if c.delay_s > 0.0]
        out: list[tuple[float, float]] = []
        for a, b, count in zip(edges[:-1], edges[1:], counts):
            if count == 0 and b > a:
                if out and out[-1][1] == a:
                    out[-1] = (out[-1][0], b)
                else:
                    out.append((a, b))
        return out

    @property
    def destabilizing(self) -> tuple[CrossingBranch, ...]:
        """The branches with a root that crosses into the right half-plane."""
        return tuple(b for b in self.branches if any(t > 0 for t in b.tendencies))

    @property
    def delay_independent(self) -> bool:
        """Stable at every delay: stable for small tau and no crossing ever moves a root right."""
        marginal = self.zero_root or self.axis_roots_stay
        return not marginal and self.unstable_at_zero_delay == 0 and not self.destabilizing

    @property
    def delay_margin_s(self) -> float | None:
        """0 if unstable at small delays, the smallest destabilizing delay (even beyond tau_max_s), or None if no
        delay destabilizes the model."""
        if self.zero_root or self.unstable_at_zero_delay > 0:
            return 0.0
        if self.axis_roots_stay or not self.destabilizing:
            return None
        return min(b.first_delay_s for b in self.destabilizing)

    @property
    def onset_freq_hz(self) -> float | None:
        """The frequency of the pair that crosses at the delay margin, Hz (None with no margin or a margin of 0)."""
        margin = self.delay_margin_s
        if not margin:
            return None
        first = min(self.destabilizing, key=lambda b: b.first_delay_s)
        return first.omega_rad_s / (2.0 * math.pi)


def onset_mode(result: CoupledStability) -> tuple[np.ndarray, np.ndarray] | None:
    """The unstable mode at the delay margin: its shape (the right null vector of T(i omega, tau), scaled to unit
    length with its largest entry real and positive) and each degree of freedom's participation, the share of
    the mode's kinetic energy (v_i conj((M v)_i), real parts, summing to 1). None without a margin > 0.

    A multiple crossing (a doublet) has a plane of such shapes; the one returned is the first singular vector.
    """
    margin = result.delay_margin_s
    if not margin:
        return None
    first = min(result.destabilizing, key=lambda b: b.first_delay_s)
    _, right, _ = _null_space(result.model, 1j * first.omega_rad_s, first.first_delay_s)
    return mode_participation(result.model.mass_kg, right[:, 0])


def mode_participation(mass_kg: np.ndarray, vector: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A mode's shape, ``vector`` scaled to unit length with its largest entry real and positive, and each degree
    of freedom's participation: the share of the mode's kinetic energy, v_i conj((M v)_i), real parts summing to 1
    (|v_i|^2 where M gives no positive energy)."""
    v = vector / np.linalg.norm(vector)
    big = int(np.argmax(np.abs(v)))
    v = v * (abs(v[big]) / v[big])
    energy = (v * np.conj(mass_kg @ v)).real
    total = float(np.sum(energy))
    return v, (energy / total if total > 0 else np.abs(v) ** 2)


def shape_table(names, shape, share) -> dict:
    """A mode's shape and participation per degree of freedom, by name, as JSON: ``{real, imag, participation}``."""
    return {
        name: {"real": float(v.real), "imag": float(v.imag), "participation": float(p)}
        for name, v, p in zip(names, shape, share)
    }


def _scaled(model: CoupledModel):
    w = model.frequency_scale_rad_s()
    return (
        w,
        model.mass_kg,
        model.damping_N_s_per_m / w,
        model.stiffness_N_per_m / w**2,
        model.delayed_stiffness_N_per_m / w**2,
    )


def kronecker_frequencies(model: CoupledModel) -> np.ndarray:
    """Candidate crossing frequencies omega > 0 (rad/s): the imaginary eigenvalues of the Kronecker problem
    ``A(s) (x) A(-s) - D (x) D`` (module doc, step 1), unrefined, in ascending order."""
    n = model.dof
    if n > MAX_EXACT_DOF:
        raise InputError(
            f"a model of {n} degrees of freedom is past the exact method's {MAX_EXACT_DOF} (its eigenproblem is "
            f"{4 * n * n} square, and its cost grows like n^6): use the sweep route, which takes up to "
            f"{MAX_SWEEP_DOF}",
            parameter="model",
        )
    w, m, c, k, d = _scaled(model)
    kron = np.kron
    p3 = kron(c, m) - kron(m, c)
    p2 = kron(k, m) - kron(c, c) + kron(m, k)
    p1 = kron(c, k) - kron(k, c)
    p0 = kron(k, k) - kron(d, d)
    inv = np.linalg.inv(m)
    lead = kron(inv, inv)  # (M (x) M)^-1
    size = n * n
    companion = np.zeros((4 * size, 4 * size))
    companion[: 3 * size, size:] = np.eye(3 * size)
    for j, p in enumerate((p0, p1, p2, p3)):
        companion[3 * size :, j * size : (j + 1) * size] = -lead @ p
    eig = scipy.linalg.eigvals(companion, overwrite_a=True, check_finite=False)
    eig = eig[np.isfinite(eig)]
    near = (np.abs(eig.real) <= _AXIS * np.maximum(np.abs(eig), 1e-6) + 1e-3 * _AXIS) & (eig.imag > 1e-9)
    return np.sort(w * eig.imag[near])


def _newton(model: CoupledModel, omega: float, tau: float, v: np.ndarray, iterations: int = 40):
    """(omega, tau, v) refined on T(i omega, tau) v = 0, c^H v = 1 (module doc, step 3), or None if it fails."""
    n = model.dof
    c = v / np.vdot(v, v)

    def real(L):  # a complex-linear map as a real one on (Re, Im)
        return np.block([[L.real, -L.imag], [L.imag, L.real]])

    for _ in range(iterations):
        s = 1j * omega
        t = model.characteristic_matrix(s, tau)
        r = np.concatenate([t @ v, [np.vdot(c, v) - 1.0]])
        jac = np.zeros((2 * n + 2, 2 * n + 2))
        jac[: 2 * n + 2, : 2 * n] = real(np.vstack([t, c.conj()[None, :]]))
        d_omega = np.concatenate([1j * (model.derivative_s(s, tau) @ v), [0.0]])
        d_tau = np.concatenate([model.derivative_tau(s, tau) @ v, [0.0]])
        jac[:, 2 * n] = np.concatenate([d_omega.real, d_omega.imag])
        jac[:, 2 * n + 1] = np.concatenate([d_tau.real, d_tau.imag])
        rr = np.concatenate([r.real, r.imag])
        step = np.linalg.lstsq(jac, -rr, rcond=None)[0]
        v = v + step[:n] + 1j * step[n : 2 * n]
        omega += step[2 * n]
        tau += step[2 * n + 1]
        if abs(step[2 * n]) <= 4e-16 * abs(omega) and abs(step[2 * n + 1]) <= 4e-16 * max(abs(tau), 1e-300):
            break
    if not (math.isfinite(omega) and math.isfinite(tau) and omega > 0):
        return None
    return omega, tau


def _null_space(model: CoupledModel, s: complex, tau: float):
    """The left and right null vectors of T(s, tau) (columns), and its smallest singular value relative to the size
    of its terms (:meth:`CoupledModel.term_scale`)."""
    u, sv, vh = np.linalg.svd(model.characteristic_matrix(s, tau))
    scale = model.term_scale(s, tau)
    m = max(int(np.sum(sv <= _NULL * scale)), 1)
    return u[:, -m:], vh[-m:].conj().T, float(sv[-1] / scale)


def _tendencies(model: CoupledModel, s: complex, tau: float, left, right) -> tuple[int, ...]:
    """sgn Re(ds/dtau) of the roots at s whose null vectors are ``left`` and ``right`` (module doc, step 4)."""
    ts = left.conj().T @ model.derivative_s(s, tau) @ right
    tt = left.conj().T @ model.derivative_tau(s, tau) @ right
    try:
        rates = np.linalg.eigvals(-np.linalg.solve(ts, tt))
    except np.linalg.LinAlgError:
        return (0,) * right.shape[1]  # a defective (non-semisimple) crossing: the first-order rate is undefined
    scale = np.linalg.norm(tt, 2) / max(np.linalg.norm(ts, 2), 1e-300)
    return tuple(
        int(np.sign(r.real)) if abs(r.real) > 1e-10 * scale else 0 for r in sorted(rates, key=lambda r: -r.real)
    )


def sweep_frequencies(model: CoupledModel, points: int = 4000) -> np.ndarray:
    """Candidate crossing frequencies omega > 0 (rad/s) by the second route, for models past the exact method's
    size: the eigenvalues z of the pencil (A(i omega), D) over a grid of omega, bracketing each omega at which the
    number of them inside the unit circle changes, bisected to 1e-12 relative.

    The grid runs to the bound R on any crossing frequency (|A(i omega) v| = |D v| at a crossing: the root radius of
    :mod:`squeal_delay.stability.coupled_spectrum` at sigma = 0), with ``points`` evenly spaced values and 40 more
    within +-10 half-power bandwidths of each mode of (M, C, K) (a lightly damped mode's z moves fast across its
    resonance). Two crossings closer than the grid spacing that cancel (a pair touching the circle) are missed;
    every crossing the exact method finds in the tests is found.
    """
    n = model.dof
    if n > MAX_SWEEP_DOF:
        raise InputError(
            f"a model of {n} degrees of freedom is past the {MAX_SWEEP_DOF} this analysis takes: reduce it to the "
            "modes that matter (a modal or Craig-Bampton reduction)",
            parameter="model",
        )
    radius = model.root_radius_rad_s()  # bounds every crossing frequency
    modes = scipy.linalg.eigvals(model.first_order()[0])  # the modes without D
    grid = [np.linspace(radius / points, radius, points)]
    for lam in modes[modes.imag > 0]:
        width = max(abs(lam.real), 1e-6 * abs(lam))
        grid.append(lam.imag + width * np.linspace(-10.0, 10.0, 40))
    omegas = np.unique(np.concatenate(grid))
    omegas = omegas[(omegas > 0) & (omegas <= radius)]
    d = model.delayed_stiffness_N_per_m

    def moduli(omega: float) -> np.ndarray:
        z = scipy.linalg.eigvals(model.characteristic_matrix(1j * omega, 0.0) + d, d)
        return np.where(np.isfinite(z), z, 1e300)

    def matched(z0: np.ndarray, z1: np.ndarray) -> np.ndarray:
        """z1 reordered to follow z0 (each eigenvalue to its nearest successor)."""
        from scipy.optimize import linear_sum_assignment

        cost = np.abs(np.minimum(np.abs(z0[:, None]), 1e6) - np.minimum(np.abs(z1[None, :]), 1e6))
        cost += np.abs(np.angle(z0[:, None]) - np.angle(z1[None, :]))
        _, order = linear_sum_assignment(cost)
        return z1[order]

    def crossings_in(lo: float, hi: float, z_lo: np.ndarray, z_hi: np.ndarray, depth: int) -> list[float]:
        """The omegas in (lo, hi) at which a tracked eigenvalue's |z| passes 1; an interval where one may dip
        across and back is halved (up to ``depth`` times)."""
        z_hi = matched(z_lo, z_hi)
        f_lo, f_hi = np.abs(z_lo) - 1.0, np.abs(z_hi) - 1.0
        near = np.minimum(np.abs(f_lo), np.abs(f_hi)) < 2.0 * np.abs(f_hi - f_lo)
        if depth > 0 and np.any(near & (np.sign(f_lo) == np.sign(f_hi))):
            mid = 0.5 * (lo + hi)
            z_mid = matched(z_lo, moduli(mid))
            return crossings_in(lo, mid, z_lo, z_mid, depth - 1) + crossings_in(mid, hi, z_mid, z_hi, depth - 1)
        out = []
        for k in np.flatnonzero(np.sign(f_lo) != np.sign(f_hi)):
            a, b, fa = lo, hi, f_lo[k]
            za = z_lo
            while b - a > 1e-12 * b:
                mid = 0.5 * (a + b)
                zm = matched(za, moduli(mid))
                if np.sign(abs(zm[k]) - 1.0) == np.sign(fa):
                    a, za = mid, zm
                else:
                    b = mid
            out.append(0.5 * (a + b))
        return out

    found: list[float] = []
    z_prev = moduli(float(omegas[0]))
    for lo, hi in zip(omegas[:-1], omegas[1:]):
        z_next = moduli(float(hi))
        found += crossings_in(float(lo), float(hi), z_prev, z_next, 6)
        z_prev = matched(z_prev, z_next)
    return np.array(sorted(found))


#: Up to this many degrees of freedom ``crossing_branches`` takes the exact (Kronecker) route, above it the sweep:
#: where the exact route's n^6 stops paying (benchmarks/bench_coupled.py: at n = 16 the exact table takes 1.0 s and
#: the sweep 1.1 s; at n = 20, 1.65 s against 1.44 s; at n = 24, 4.8 s against 1.9 s).
EXACT_ROUTE_DOF = 16

#: The most degrees of freedom the sweep takes (n = 50 in 6.9 s; its cost grows like n^4: n^3 an eigenproblem,
#: n modes to resolve).
MAX_SWEEP_DOF = 100


def crossing_branches(model: CoupledModel, route: str = "auto") -> list[CrossingBranch]:
    """Every crossing frequency of ``model`` with its first delay (>= 0), multiplicity and tendencies.

    ``route`` is ``"exact"`` (the Kronecker problem, step 1 of the module doc), ``"sweep"``
    (:func:`sweep_frequencies`) or ``"auto"``: exact up to :data:`EXACT_ROUTE_DOF` degrees of freedom, else sweep.
    """
    if route not in ("auto", "exact", "sweep"):
        raise InputError(f"route must be auto, exact or sweep, got {route!r}", parameter="route")
    if route == "exact" or (route == "auto" and model.dof <= EXACT_ROUTE_DOF):
        candidates = kronecker_frequencies(model)
    else:
        candidates = sweep_frequencies(model)
    branches: list[CrossingBranch] = []
    for omega0 in candidates:
        s = 1j * omega0
        a = model.characteristic_matrix(s, 0.0) + model.delayed_stiffness_N_per_m  # A(i omega)
        z, vecs = scipy.linalg.eig(a, model.delayed_stiffness_N_per_m)
        for zk, vk in zip(z, vecs.T):
            if not (np.isfinite(zk) and abs(abs(zk) - 1.0) < _UNIT):
                continue
            tau0 = (-np.angle(zk)) % (2.0 * math.pi) / omega0
            refined = _newton(model, omega0, tau0, vk.astype(complex))
            if refined is None:
                continue
            omega, tau = refined
            period = 2.0 * math.pi / omega
            tau = tau % period
            if tau > period * (1.0 - 1e-12):
                tau = 0.0
            left, right, residual = _null_space(model, 1j * omega, tau)
            if residual > 1e-9:
                continue
            same = [
                b
                for b in branches
                if abs(b.omega_rad_s - omega) <= 1e-9 * omega
                and min(abs(b.first_delay_s - tau), period - abs(b.first_delay_s - tau)) <= 1e-9 * period
            ]
            if same:
                continue
            tendencies = _tendencies(model, 1j * omega, tau, left, right)
            branches.append(CrossingBranch(float(omega), float(tau), right.shape[1], tendencies))
    return sorted(branches, key=lambda b: (b.omega_rad_s, b.first_delay_s))


def delay_free_roots(model: CoupledModel) -> np.ndarray:
    """The 2n roots of the delay-free model ``det(s^2 M + s C + K - D) = 0`` (1/s)."""
    a0, a1 = model.first_order()
    return scipy.linalg.eigvals(a0 + a1)


def analyse_coupled(model: CoupledModel, tau_max_s: float, route: str = "auto") -> CoupledStability:
    """The exact stability of ``model`` for 0 < tau <= ``tau_max_s`` (s): crossings, counts and margin; ``route``
    as :func:`crossing_branches`."""
    tau_max_s = float(tau_max_s)
    if not (math.isfinite(tau_max_s) and tau_max_s > 0.0):
        raise InputError(f"tau_max_s must be a finite number > 0, got {tau_max_s!r}", parameter="tau_max_s")
    roots = delay_free_roots(model)
    scale = model.frequency_scale_rad_s()
    on_axis = np.abs(roots.real) <= 1e-9 * np.maximum(np.abs(roots), scale)
    zero_root = bool(np.any(on_axis & (np.abs(roots) <= 1e-9 * scale)))
    before = int(np.sum((roots.real > 0) & ~on_axis))
    branches = crossing_branches(model, route)
    rows: list[tuple[float, CrossingBranch]] = []
    for b in branches:
        if b.first_delay_s == 0.0:  # a delay-free root on the axis: where the delay moves it, at tau = 0
            rows.append((0.0, b))
            k0 = 1
        else:
            k0 = 0
        count = (
            int(math.floor((tau_max_s - b.first_delay_s) / b.period_s)) + 1 - k0 if tau_max_s >= b.first_delay_s else 0
        )
        if len(rows) + max(count, 0) > MAX_CROSSINGS:
            raise InputError(
                f"tau_max_s = {tau_max_s:g} s holds more than {MAX_CROSSINGS} crossings: give a smaller tau_max_s",
                parameter="tau_max_s",
            )
        rows += [(b.first_delay_s + (k0 + k) * b.period_s, b) for k in range(max(count, 0))]
    rows.sort(key=lambda r: (r[0], r[1].omega_rad_s))
    crossings = []
    count = before
    for delay, b in rows:
        after = (
            count
            + 2 * sum(1 for t in b.tendencies if t > 0)
            - (2 * sum(1 for t in b.tendencies if t < 0) if delay > 0 else 0)
        )
        tendency = b.tendencies[0] if len(set(b.tendencies)) == 1 else 0
        crossings.append(CoupledCrossing(delay, b.omega_rad_s, tendency, b.multiplicity, count, after))
        count = after
    at_zero = before + sum(2 * sum(1 for t in b.tendencies if t > 0) for d, b in rows if d == 0.0)
    moved = [b for b in branches if b.first_delay_s == 0.0 and all(t != 0 for t in b.tendencies)]
    stay = False
    for r in roots[on_axis & (roots.imag > 1e-9 * scale)]:
        near = sum(b.multiplicity for b in moved if abs(b.omega_rad_s - r.imag) <= 1e-7 * r.imag)
        same = int(np.sum(on_axis & (np.abs(roots - r) <= 1e-7 * abs(r))))
        stay = stay or near < same
    return CoupledStability(model, tau_max_s, before, at_zero, zero_root, stay, tuple(branches), tuple(crossings))


#: The columns of a crossing table (``coupled-stability --format csv``, ``results/coupled/<model>/crossings.csv``).
CROSSING_COLUMNS = (
    "delay_s",
    "omega_rad_s",
    "freq_hz",
    "root_tendency",
    "multiplicity",
    "unstable_before",
    "unstable_after",
)


def crossing_rows(result: CoupledStability) -> list[dict]:
    """The crossings of ``result`` as rows of :data:`CROSSING_COLUMNS`, in ascending delay."""
    return [{name: getattr(c, name) for name in CROSSING_COLUMNS} for c in result.crossings]


def stability_summary(result: CoupledStability) -> dict:
    """What ``coupled-stability --format json`` prints: the stability's facts (``dof``, ``unstable_at_zero_delay``,
    ``delay_independent``, ``delay_margin_s``, ``onset_freq_hz``, ``stable_intervals_s``, ...), the crossings in
    ascending delay, and the onset mode (:func:`onset_mode`) as real and imaginary parts and participation per
    degree of freedom (None without a margin > 0)."""
    onset = onset_mode(result)
    return {
        "onset_mode": None if onset is None else shape_table(result.model.dof_names, *onset),
        "dof": result.model.dof,
        "unstable_at_zero_delay": result.unstable_at_zero_delay,
        "delay_independent": result.delay_independent,
        "delay_margin_s": result.delay_margin_s,
        "onset_freq_hz": result.onset_freq_hz,
        "zero_root": result.zero_root,
        "axis_roots_stay": result.axis_roots_stay,
        "tau_max_s": result.tau_max_s,
        "stable_intervals_s": [list(i) for i in result.stable_intervals()],
        "crossings": crossing_rows(result),
    }
