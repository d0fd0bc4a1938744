"""A brake's reduced model of n degrees of freedom with friction that acts with a delay.

``M x'' + C x' + K x = D x(t - tau)``, x in R^n: the paper's Eq. (1) is the case n = 1 with M = 1, C = 2 n,
K = omega_n^2 and D = k_n (:meth:`CoupledModel.from_mode`). The characteristic matrix is

``T(s, tau) = s^2 M + s C + K - D exp(-s tau)``,

and the characteristic roots are the s with ``det T(s, tau) = 0``. M must be nonsingular (a retarded delay
equation); C, K and D are real and may be non-symmetric, as friction makes them.

The friction parametrization a brake engineer thinks in (:meth:`CoupledModel.from_friction`): a friction
coupling matrix K_f (for one contact the rank-1 product of the contact stiffness, the tangential and the normal
direction), a friction coefficient mu and a delayed fraction beta (1 for the paper's fully delayed friction):

``M x'' + C x' + (K_0 - (1 - beta) mu K_f) x = beta mu K_f x(t - tau)``.

With beta = 0 the friction acts at once, and the model is the classic complex eigenvalue analysis (CEA) of a
brake, whose mode-coupling flutter Hoffmann, Fischer, Allgaier and Gaul's minimal model shows (Mech. Res.
Commun. 29 (2002) 197-205).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from squeal_delay.errors import InputError
from squeal_delay.model.mode import ModeParameters

__all__ = ["MATRIX_KEYS", "CoupledModel", "FrictionModel"]

#: The model's matrices, by their names in a model file, with what each is.
MATRIX_KEYS = {
    "mass_kg": "the mass matrix M, kg",
    "damping_N_s_per_m": "the damping matrix C, N s/m",
    "stiffness_N_per_m": "the stiffness matrix K (friction that acts at once included), N/m",
    "delayed_stiffness_N_per_m": "the delayed stiffness D, acting on x(t - tau), N/m",
}

#: The largest condition number of M accepted: beyond it M is singular to working precision, and the model a
#: differential-algebraic (or neutral) one, which this analysis does not cover.
MAX_MASS_CONDITION = 1e12


def _matrix(name: str, value, size: int | None) -> np.ndarray:
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name}: must be a square matrix of numbers (a list of rows)", parameter=name) from None
    if a.ndim == 0 and size == 1:
        a = a.reshape(1, 1)
    if a.ndim != 2 or a.shape[0] != a.shape[1] or a.shape[0] == 0:
        raise InputError(f"{name}: must be a square matrix, got shape {a.shape}", parameter=name)
    if size is not None and a.shape[0] != size:
        raise InputError(
            f"{name}: is {a.shape[0]} x {a.shape[1]}, but the mass matrix is {size} x {size}: every matrix of a model "
            "has one row and column per degree of freedom",
            parameter=name,
        )
    bad = ~np.isfinite(a)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise InputError(f"{name}: entry ({i + 1}, {j + 1}) is {float(a[i, j])!r}, not a finite number", parameter=name)
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class CoupledModel:
    """``M x'' + C x' + K x = D x(t - tau)`` (module doc). Matrices in SI units, one row per degree of freedom.

    Parameters
    ----------
    mass_kg : array_like, (n, n)
        M, kg; nonsingular (condition number at most :data:`MAX_MASS_CONDITION`).
    damping_N_s_per_m : array_like, (n, n)
        C, N s/m.
    stiffness_N_per_m : array_like, (n, n)
        K, N/m, with the part of the friction that acts at once.
    delayed_stiffness_N_per_m : array_like, (n, n)
        D, N/m: the friction that acts on the displacement a delay ago.
    dof_names : tuple of str, optional
        A name per degree of freedom (default ``x1`` ... ``xn``).
    """

    mass_kg: np.ndarray
    damping_N_s_per_m: np.ndarray
    stiffness_N_per_m: np.ndarray
    delayed_stiffness_N_per_m: np.ndarray
    dof_names: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        m = _matrix("mass_kg", self.mass_kg, None)
        n = m.shape[0]
        object.__setattr__(self, "mass_kg", m)
        for name in ("damping_N_s_per_m", "stiffness_N_per_m", "delayed_stiffness_N_per_m"):
            object.__setattr__(self, name, _matrix(name, getattr(self, name), n))
        condition = np.linalg.cond(m)
        if not condition <= MAX_MASS_CONDITION:
            raise InputError(
                f"mass_kg: the mass matrix is singular (condition number {condition:.3g}): a model with massless "
                "degrees of freedom is differential-algebraic, or neutral with a delay, which this analysis does "
                "not cover; condense the massless degrees of freedom out (static condensation) first",
                parameter="mass_kg",
            )
        names = tuple(str(x) for x in self.dof_names) or tuple(f"x{k + 1}" for k in range(n))
        if len(names) != n:
            raise InputError(f"dof_names: {len(names)} names for {n} degrees of freedom", parameter="dof_names")
        if len(set(names)) != n:
            raise InputError("dof_names: each degree of freedom needs its own name", parameter="dof_names")
        object.__setattr__(self, "dof_names", names)

    @property
    def dof(self) -> int:
        """n, the number of degrees of freedom."""
        return self.mass_kg.shape[0]

    @classmethod
    def from_mode(cls, mode: ModeParameters) -> CoupledModel:
        """The paper's Eq. (1) as a model of one degree of freedom, per unit modal mass: M = 1, C = 2 n,
        K = omega_n^2, D = k_n."""
        wn = mode.natural_frequency_rad_s
        return cls([[1.0]], [[2.0 * mode.damping_rate_1_s]], [[wn * wn]], [[mode.coupling_per_s2]], ("x",))

    @classmethod
    def from_friction(
        cls,
        mass_kg,
        damping_N_s_per_m,
        stiffness_N_per_m,
        coupling_N_per_m,
        coefficient: float,
        delayed_fraction: float = 1.0,
        dof_names=(),
    ) -> CoupledModel:
        """``K = K_0 - (1 - beta) mu K_f`` and ``D = beta mu K_f`` (module doc).

        Parameters
        ----------
        mass_kg, damping_N_s_per_m, stiffness_N_per_m : array_like, (n, n)
            M, C and the structural stiffness K_0 (kg, N s/m, N/m).
        coupling_N_per_m : array_like, (n, n)
            K_f, N/m: the friction force per unit friction coefficient and displacement.
        coefficient : float
            mu, the friction coefficient (>= 0).
        delayed_fraction : float
            beta in [0, 1]: the part of the friction that acts a delay late.
        """
        mu, beta = float(coefficient), float(delayed_fraction)
        if not (math.isfinite(mu) and mu >= 0.0):
            raise InputError(f"coefficient: must be a finite number >= 0, got {mu!r}", parameter="coefficient")
        if not (0.0 <= beta <= 1.0):
            raise InputError(f"delayed_fraction: must lie in [0, 1], got {beta!r}", parameter="delayed_fraction")
        m = _matrix("mass_kg", mass_kg, None)
        kf = _matrix("coupling_N_per_m", coupling_N_per_m, m.shape[0])
        k0 = _matrix("stiffness_N_per_m", stiffness_N_per_m, m.shape[0])
        return cls(m, damping_N_s_per_m, k0 - (1.0 - beta) * mu * kf, beta * mu * kf, dof_names)

    def characteristic_matrix(self, s: complex, delay_s: float) -> np.ndarray:
        """T(s, tau) = s^2 M + s C + K - D exp(-s tau)."""
        s = complex(s)
        return (
            s * s * self.mass_kg
            + s * self.damping_N_s_per_m
            + self.stiffness_N_per_m
            - np.exp(-s * delay_s) * self.delayed_stiffness_N_per_m
        )

    def derivative_s(self, s: complex, delay_s: float) -> np.ndarray:
        """dT/ds = 2 s M + C + tau D exp(-s tau)."""
        s = complex(s)
        return (
            2.0 * s * self.mass_kg
            + self.damping_N_s_per_m
            + delay_s * np.exp(-s * delay_s) * self.delayed_stiffness_N_per_m
        )

    def derivative_tau(self, s: complex, delay_s: float) -> np.ndarray:
        """dT/dtau = s D exp(-s tau)."""
        s = complex(s)
        return s * np.exp(-s * delay_s) * self.delayed_stiffness_N_per_m

    @functools.cached_property
    def _per_mass(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """M^-1 C, M^-1 K and M^-1 D, once per model (the model is frozen)."""
        inv = np.linalg.inv(self.mass_kg)
        return inv @ self.damping_N_s_per_m, inv @ self.stiffness_N_per_m, inv @ self.delayed_stiffness_N_per_m

    def first_order(self) -> tuple[np.ndarray, np.ndarray]:
        """A0, A1 of ``y' = A0 y + A1 y(t - tau)`` with y = (x, x'): the 2n-state form."""
        n = self.dof
        c, k, d = self._per_mass
        a0 = np.zeros((2 * n, 2 * n))
        a0[:n, n:] = np.eye(n)
        a0[n:, :n] = -k
        a0[n:, n:] = -c
        a1 = np.zeros((2 * n, 2 * n))
        a1[n:, :n] = d
        return a0, a1

    def frequency_scale_rad_s(self) -> float:
        """A frequency of the model's own size, 1/s: sqrt(||M^-1 K|| + ||M^-1 D||), or ||M^-1 C|| if larger (the
        scale the exact method writes s in, so that a kHz model's s^4 does not overflow its balance)."""
        c, k, d = self._per_mass
        scale = max(math.sqrt(np.linalg.norm(k, 2) + np.linalg.norm(d, 2)), np.linalg.norm(c, 2))
        return float(scale) if scale > 0 else 1.0

    def root_radius_rad_s(self, delay_s: float = 0.0, sigma_1_s: float = 0.0) -> float:
        """R(sigma), 1/s: every characteristic root with Re s >= sigma at ``delay_s`` (s) has |s| <= R.

        A root with null vector v has ``s^2 v = -M^-1 (s C + K - exp(-s tau) D) v``, so
        ``|s|^2 <= a |s| + b + c exp(-tau sigma)`` with a, b, c the 2-norms of M^-1 C, M^-1 K and M^-1 D:
        ``R = (a + sqrt(a^2 + 4 (b + c exp(-tau sigma)))) / 2``. With sigma = 0 it bounds every crossing frequency.
        """
        a, b, c = (float(np.linalg.norm(x, 2)) for x in self._per_mass)
        c *= math.exp(-delay_s * sigma_1_s)
        return (a + math.sqrt(a * a + 4.0 * (b + c))) / 2.0

    def term_scale(self, s: complex, delay_s: float) -> float:
        """The size of T(s, tau)'s terms, |s|^2 ||M|| + |s| ||C|| + ||K|| + |exp(-s tau)| ||D|| (2-norms): what its
        smallest singular value is measured against (a root's residual)."""
        a = abs(s)
        return float(
            a * a * np.linalg.norm(self.mass_kg, 2)
            + a * np.linalg.norm(self.damping_N_s_per_m, 2)
            + np.linalg.norm(self.stiffness_N_per_m, 2)
            + abs(np.exp(-s * delay_s)) * np.linalg.norm(self.delayed_stiffness_N_per_m, 2)
        )


@dataclass(frozen=True)
class FrictionModel:
    """The pieces of :meth:`CoupledModel.from_friction` without its mu: M, C, K_0, K_f (SI units) and beta."""

    mass_kg: np.ndarray
    damping_N_s_per_m: np.ndarray
    stiffness_N_per_m: np.ndarray
    coupling_N_per_m: np.ndarray
    delayed_fraction: float = 1.0
    dof_names: tuple[str, ...] = ()

    def at(self, coefficient: float) -> CoupledModel:
        """The model at friction coefficient ``coefficient``."""
        return CoupledModel.from_friction(
            self.mass_kg,
            self.damping_N_s_per_m,
            self.stiffness_N_per_m,
            self.coupling_N_per_m,
            coefficient,
            self.delayed_fraction,
            self.dof_names,
        )
