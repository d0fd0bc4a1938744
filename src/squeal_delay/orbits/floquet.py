"""Floquet multipliers of an orbit: the monodromy operator of the variational equation
``z'' + 2 n z' + omega_n^2 z = k_n H(t) z(t - tau)`` discretized by the orbit's own collocation (as DDE-BIFTOOL
does), and its eigenvalues.
"""

from __future__ import annotations

import math

import numpy as np

from squeal_delay.orbits.collocation import _State, scipy


def _monodromy(s: _State, zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """The discretized monodromy operator of the variational equation about the orbit ``s`` (module
    docstring), and the vector of the time-shift eigenfunction w_u in its coordinates.

    Coordinates: z at the nodes of the mesh intervals, repeated periodically to the left, that meet
    [-tau / T, 0], then z_u(0). One period of collocation maps them to the same nodes shifted by one period."""
    mesh = s.mesh
    n, m = mesh.size, mesh.degree
    shift = s.delay / s.period
    K = int(math.ceil(shift - 1e-14))  # periods of history the delay reaches back
    T, k = s.period, s.coupling
    # extended nodes: index e = (p + K) n + i at u = p + node_i, p = -K..0, and e = (K + 1) n at u = 1
    first_interval = int(np.searchsorted(mesh.breaks, (-shift) % 1.0, side="right") - 1) if K else 0
    e0 = first_interval * m  # first history node, extended index (period -K)
    hist = np.arange(e0, K * n + 1)  # z at these extended nodes (the last is u = 0)
    nh = len(hist) + 1  # plus z_u(0)
    c, j, E, D = mesh.collocation  # periodic columns: node n is node 0
    # the same on [0, 1] with the last interval's end as node n (not wrapped to node 0)
    Ecol = _nonperiodic(E, j, m, n)
    Dcol = _nonperiodic(D, j, m, n)
    # delayed points c - shift, in extended coordinates
    dpts = c - shift
    period_of = np.floor(dpts).astype(int)  # -K..0
    P, _ = mesh.evaluation(dpts - period_of)
    jd = np.clip(np.searchsorted(mesh.breaks, dpts - period_of, side="right") - 1, 0, mesh.intervals - 1)
    Pcol = _nonperiodic(P, jd, m, n)  # columns 0..n within a period
    closed = (P @ s.w > -s.eps).astype(float)
    total = (K + 1) * n + 1
    Pext = np.zeros((n, total))
    for p in np.unique(period_of):
        rows = period_of == p
        base = (p + K) * n
        Pext[rows, base : base + n + 1] += Pcol[rows]
    # unknowns: z at extended nodes K n + 1 .. (K + 1) n (n values), z_u at nodes 1..n of [0, 1] (n values)
    # equations: Dcol z - Ecol zu = 0;  Dcol zu + 2 zeta T Ecol zu + T^2 Ecol z - T^2 k H Pext z = 0
    Zmat = np.zeros((n, total))
    Zmat[:, K * n : K * n + n + 1] = Dcol
    Zval = np.zeros((n, total))
    Zval[:, K * n : K * n + n + 1] = Ecol
    top_z = Zmat  # rows of eq. 1 acting on z
    bot_z = T * T * Zval - (T * T * k) * closed[:, None] * Pext
    top_zu = -Ecol  # acting on z_u at nodes 0..n of [0, 1]
    bot_zu = Dcol + 2 * zeta * T * Ecol
    new_z = np.arange(K * n + 1, total)
    A = np.block([[top_z[:, new_z], top_zu[:, 1:]], [bot_z[:, new_z], bot_zu[:, 1:]]])
    B = np.zeros((2 * n, nh))
    B[:n, : nh - 1] = top_z[:, hist]
    B[n:, : nh - 1] = bot_z[:, hist]
    B[:n, nh - 1] = top_zu[:, 0]
    B[n:, nh - 1] = bot_zu[:, 0]
    sol = -scipy.linalg.solve(A, B, check_finite=False)  # (2n, nh): new z and z_u from the history
    U = np.zeros((nh, nh))
    for r, e in enumerate(hist):
        later = e + n
        if later <= K * n:
            U[r, np.searchsorted(hist, later)] = 1.0
        else:
            U[r] = sol[later - K * n - 1]
    U[nh - 1] = sol[2 * n - 1]
    # the time-shift eigenfunction: z = w_u at the history nodes, z_u(0) = w_uu(0)
    z = s.v[hist % n]
    _, dv = mesh.evaluation(np.array([0.0]), np.array([0]))
    trivial = np.append(z, dv[0] @ s.v)
    return U, trivial


def _nonperiodic(M: np.ndarray, j: np.ndarray, m: int, n: int) -> np.ndarray:
    """Columns 0..n (n + 1) of a periodic evaluation matrix, a row of interval j taking its last node as n
    when the interval is the last one (where the periodic matrix wrapped it to column 0)."""
    out = np.zeros((M.shape[0], n + 1))
    out[:, :n] = M
    last = j == (n // m - 1)
    out[last, n] = M[last, 0]
    out[last, 0] = 0.0
    return out


#: Above this many history coordinates the multipliers come from ARPACK (the largest few), not a dense solve.
DENSE_EIG_MAX = 160


def _multipliers(s: _State, zeta: float) -> tuple[np.ndarray, int]:
    """Floquet multipliers, largest modulus first, and the index of the trivial one: the multiplier nearest the
    Rayleigh quotient of the time-shift eigenfunction (both are 1 in exact arithmetic)."""
    U, trivial = _monodromy(s, zeta)
    if len(U) <= DENSE_EIG_MAX:
        mu = scipy.linalg.eigvals(U, check_finite=False)
    else:
        try:
            mu = scipy.sparse.linalg.eigs(
                U, k=10, which="LM", tol=1e-14, return_eigenvectors=False, v0=np.ones(len(U)), maxiter=5000
            )
        except scipy.sparse.linalg.ArpackNoConvergence:  # clustered multipliers: the dense solve always works
            mu = scipy.linalg.eigvals(U, check_finite=False)
    mu = mu[np.argsort(-np.abs(mu), kind="stable")]
    rq = (trivial @ (U @ trivial)) / (trivial @ trivial)
    return mu, int(np.argmin(np.abs(mu - rq)))
