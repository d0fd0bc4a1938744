"""The contacts of a model of n degrees of freedom (beyond the paper): where friction acts, and where the contact
may open (:mod:`squeal_delay.simulation.coupled` integrates its one-sided law).

A contact has a normal direction n and a tangential direction t over the model's degrees of freedom, a contact
stiffness kappa (N/m) and a preload N0 (N): its normal force is ``N = N0 + kappa n . x``, cut at 0 when the contact
opens, and its friction ``mu N`` acts along t, the part beta of it a delay late. The model's matrices are the
closed contacts' linearization: a model file's ``friction.coupling_N_per_m`` K_f is the sum of the contacts'
``kappa t n^T`` (:func:`contacts_coupling`), checked when the file is read.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from squeal_delay.errors import InputError

__all__ = ["Contact", "contacts_coupling"]


@dataclass(frozen=True)
class Contact:
    """One contact of a model (module doc): its normal and tangential directions over the degrees of freedom,
    its contact stiffness (N/m), its preload N0 (N), the friction coefficient mu and the part beta of the friction
    that acts a delay late, and whether the model's K holds the contact's normal spring kappa n n^T."""

    normal: tuple[float, ...]
    tangential: tuple[float, ...]
    stiffness_N_per_m: float
    preload_N: float
    friction_coefficient: float
    delayed_fraction: float = 1.0
    spring_in_stiffness: bool = True
    name: str = ""

    def __post_init__(self) -> None:
        for name in ("normal", "tangential"):
            vec = np.asarray(getattr(self, name), dtype=float)
            if vec.ndim != 1 or not np.all(np.isfinite(vec)) or not np.any(vec):
                raise InputError(f"{name}: must be a vector of finite numbers, not all zero", parameter=name)
            object.__setattr__(self, name, tuple(float(v) for v in vec))
        for name in ("stiffness_N_per_m", "preload_N"):
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) > 0):
                raise InputError(f"{name}: must be a finite number > 0, got {getattr(self, name)!r}", parameter=name)
        if not (math.isfinite(self.friction_coefficient) and self.friction_coefficient >= 0):
            raise InputError(
                f"friction_coefficient: must be a finite number >= 0, got {self.friction_coefficient!r}",
                parameter="friction_coefficient",
            )
        if not 0.0 <= self.delayed_fraction <= 1.0:
            raise InputError(
                f"delayed_fraction: must lie in [0, 1], got {self.delayed_fraction!r}", parameter="delayed_fraction"
            )

    def normal_force_N(self, x: np.ndarray) -> np.ndarray:
        """N = max(N0 + kappa n . x, 0) of the displacements ``x`` (steps, n)."""
        return np.maximum(self.preload_N + self.stiffness_N_per_m * (np.asarray(x) @ np.asarray(self.normal)), 0.0)


def contacts_coupling(contacts, dof: int) -> np.ndarray:
    """K_f of ``contacts``: the sum of each contact's ``kappa t n^T`` (N/m), (dof, dof)."""
    out = np.zeros((dof, dof))
    for c in contacts:
        out += c.stiffness_N_per_m * np.outer(c.tangential, c.normal)
    return out
