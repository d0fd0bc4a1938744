"""The compiled (numba) residual and Jacobian of a coupled model's collocation system (problem (Q) of
:mod:`squeal_delay.orbits.coupled_collocation`), assembled point by point from each interval's basis values, as
:func:`squeal_delay.orbits.collocation_kernels.assemble` does for one mode.

``tests/orbits/coupled_reference.py`` keeps the same equations written with dense evaluation matrices and
Kronecker products, the reference this is tested against. Imported only when a coupled orbit is solved.
"""

from __future__ import annotations

import numba
import numpy as np

from squeal_delay.orbits.collocation_kernels import _basis, _gesv, _interval


@numba.njit(cache=True)
def _sizes(breaks, m, y, normals, scalars):
    """Mesh intervals, nodes N, degrees of freedom n, contacts, T, eps, tau and tau / T of a state."""
    intervals = len(breaks) - 1
    T, eps, tau = scalars[0], scalars[1], scalars[2]
    return intervals, intervals * m, y.shape[1], normals.shape[0], T, eps, tau, tau / T


@numba.njit(cache=True)
def coupled_assemble(breaks, m, basis, y, v, scalars, mats, slopes, jacobian, J, r):
    """The residual of (Q) into ``r`` and, if ``jacobian``, its Jacobian into ``J`` (zeroed first; columns for
    y (N n), v (N n) and the four scalars period, eps, delay, friction).

    ``mats`` = (k, d, a, b, c, normals, ratios) at the state's friction coefficient, ``slopes`` = (k1, d1, a1, b1)
    their derivatives in it (coupled_collocation.CoupledProblem). Rows: the collocation equations
    y_u - v = 0 and v_u + T C v + T^2 K y - T^2 Q = 0 at every Gauss point (point-major, component-minor), then
    v(0) . n_1 = 0 and y(0) . n_1 = 1."""
    nodes, wts, dmat, gauss, e_loc, d_loc = basis
    k, d, a, b, c, normals, ratios = mats
    k1, d1, a1, b1 = slopes
    intervals, N, n, nc, T, eps, tau, shift = _sizes(breaks, m, y, normals, scalars)
    values = np.empty(m + 1)
    derivs = np.empty(m + 1)
    Ey, Ev, Dy, Dv, Py, Pdy = np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    hd, h, gd, g = np.empty(nc), np.empty(nc), np.empty(nc), np.empty(nc)
    G = np.empty((n, n))
    Kp = np.empty((n, n))
    top = N * n  # the first row of the second equations, and the first column of v
    col0 = 2 * N * n  # the scalars' first column
    if jacobian:
        J.fill(0.0)
    for jj in range(intervals):
        width = breaks[jj + 1] - breaks[jj]
        for q in range(m):
            i = jj * m + q
            for x in (Ey, Ev, Dy, Dv, Py, Pdy):
                x.fill(0.0)
            for l in range(m + 1):
                node = (jj * m + l) % N
                e, dd = e_loc[q, l], d_loc[q, l] / width
                for beta in range(n):
                    Ey[beta] += e * y[node, beta]
                    Ev[beta] += e * v[node, beta]
                    Dy[beta] += dd * y[node, beta]
                    Dv[beta] += dd * v[node, beta]
            u = (breaks[jj] + width * gauss[q] - shift) % 1.0  # the delayed point
            jd = _interval(breaks, u)
            hw = breaks[jd + 1] - breaks[jd]
            _basis(nodes, wts, dmat, (u - breaks[jd]) / hw, values, derivs)
            for l in range(m + 1):
                node = (jd * m + l) % N
                for beta in range(n):
                    Py[beta] += values[l] * y[node, beta]
                    Pdy[beta] += (derivs[l] / hw) * y[node, beta]
            for cc in range(nc):  # > 0 where the contact is open (a delay ago: hd; now: h)
                floor = -eps * ratios[cc]
                gap_d = floor
                gap = floor
                for beta in range(n):
                    gap_d -= Py[beta] * normals[cc, beta]
                    gap -= Ey[beta] * normals[cc, beta]
                hd[cc] = 1.0 if gap_d > 0 else 0.0
                h[cc] = 1.0 if gap > 0 else 0.0
                gd[cc] = hd[cc] * gap_d
                g[cc] = h[cc] * gap
            for alpha in range(n):
                qa = 0.0
                ce = 0.0
                ke = 0.0
                for beta in range(n):
                    qa += Py[beta] * d[alpha, beta]
                    ce += Ev[beta] * c[alpha, beta]
                    ke += Ey[beta] * k[alpha, beta]
                for cc in range(nc):
                    qa += gd[cc] * a[cc, alpha] + g[cc] * b[cc, alpha]
                r[i * n + alpha] = Dy[alpha] - Ev[alpha]
                r[top + i * n + alpha] = Dv[alpha] + T * ce + T * T * ke - T * T * qa
                if not jacobian:
                    continue
                for beta in range(n):
                    ga = d[alpha, beta]
                    ka = k[alpha, beta]
                    for cc in range(nc):
                        ga -= hd[cc] * a[cc, alpha] * normals[cc, beta]
                        ka += h[cc] * b[cc, alpha] * normals[cc, beta]
                    G[alpha, beta] = ga
                    Kp[alpha, beta] = ka
                gy = 0.0
                for beta in range(n):
                    gy += G[alpha, beta] * Pdy[beta]
                row = top + i * n + alpha
                J[row, col0] = ce + 2 * T * ke - 2 * T * qa - tau * gy
                opened = 0.0
                slope = 0.0
                for beta in range(n):
                    slope += Ey[beta] * k1[alpha, beta] - Py[beta] * d1[alpha, beta]
                for cc in range(nc):
                    opened += hd[cc] * ratios[cc] * a[cc, alpha] + h[cc] * ratios[cc] * b[cc, alpha]
                    slope -= gd[cc] * a1[cc, alpha] + g[cc] * b1[cc, alpha]
                J[row, col0 + 1] = T * T * opened
                J[row, col0 + 2] = T * gy
                J[row, col0 + 3] = T * T * slope
            if not jacobian:
                continue
            for l in range(m + 1):
                node = (jj * m + l) % N
                e, dd = e_loc[q, l], d_loc[q, l] / width
                for alpha in range(n):
                    J[i * n + alpha, node * n + alpha] += dd
                    J[i * n + alpha, top + node * n + alpha] -= e
                    J[top + i * n + alpha, top + node * n + alpha] += dd
                    for beta in range(n):
                        J[top + i * n + alpha, top + node * n + beta] += T * e * c[alpha, beta]
                        J[top + i * n + alpha, node * n + beta] += T * T * e * Kp[alpha, beta]
            for l in range(m + 1):
                node = (jd * m + l) % N
                for alpha in range(n):
                    for beta in range(n):
                        J[top + i * n + alpha, node * n + beta] -= T * T * values[l] * G[alpha, beta]
    vn = 0.0
    yn = 0.0
    for beta in range(n):
        vn += v[0, beta] * normals[0, beta]
        yn += y[0, beta] * normals[0, beta]
    r[2 * N * n] = vn
    r[2 * N * n + 1] = yn - 1.0
    if jacobian:
        for beta in range(n):
            J[2 * N * n, top + beta] = normals[0, beta]
            J[2 * N * n + 1, beta] = normals[0, beta]


@numba.njit(cache=True)
def coupled_monodromy(breaks, m, basis, y, v, scalars, mats):
    """The discretized monodromy operator of (Q)'s variational equation about an orbit, and the time-shift
    eigenfunction's vector in its coordinates (coupled_floquet.monodromy, whose docstring gives the coordinates:
    z, n values a node, at the extended nodes that meet [-tau / T, 0], then z_u(0)), as
    :func:`squeal_delay.orbits.collocation_kernels.monodromy` for one mode."""
    nodes, wts, dmat, gauss, e_loc, d_loc = basis
    k, d, a, b, c, normals, ratios = mats
    intervals, N, n, nc, T, eps, tau, shift = _sizes(breaks, m, y, normals, scalars)
    K = int(np.ceil(shift - 1e-14))  # periods of history the delay reaches back
    e0 = 0
    if K:
        e0 = (np.searchsorted(breaks, (-shift) % 1.0, side="right") - 1) * m  # the first history node
    nh = K * N + 1 - e0 + 1  # nodes of the history, then z_u(0)
    now = K * N  # the extended index of u = 0
    A = np.zeros((2 * N * n, 2 * N * n)).T  # Fortran order, for LAPACK
    B = np.zeros((nh * n, 2 * N * n)).T
    values = np.empty(m + 1)
    derivs = np.empty(m + 1)
    Ey, Py = np.empty(n), np.empty(n)
    G = np.empty((n, n))
    Kp = np.empty((n, n))
    for jj in range(intervals):
        width = breaks[jj + 1] - breaks[jj]
        for q in range(m):
            i = jj * m + q
            Ey.fill(0.0)
            for l in range(m + 1):
                for beta in range(n):
                    Ey[beta] += e_loc[q, l] * y[(jj * m + l) % N, beta]
            u = breaks[jj] + width * gauss[q] - shift  # the delayed point, in its period p
            p = np.floor(u)
            local = (u - p) % 1.0
            jd = _interval(breaks, local)
            hw = breaks[jd + 1] - breaks[jd]
            _basis(nodes, wts, dmat, (local - breaks[jd]) / hw, values, derivs)
            Py.fill(0.0)
            for l in range(m + 1):
                for beta in range(n):
                    Py[beta] += values[l] * y[(jd * m + l) % N, beta]
            for alpha in range(n):
                for beta in range(n):
                    G[alpha, beta] = d[alpha, beta]
                    Kp[alpha, beta] = k[alpha, beta]
            for cc in range(nc):
                gap_d = -eps * ratios[cc]
                gap = -eps * ratios[cc]
                for beta in range(n):
                    gap_d -= Py[beta] * normals[cc, beta]
                    gap -= Ey[beta] * normals[cc, beta]
                for alpha in range(n):
                    for beta in range(n):
                        if gap_d > 0:
                            G[alpha, beta] -= a[cc, alpha] * normals[cc, beta]
                        if gap > 0:
                            Kp[alpha, beta] += b[cc, alpha] * normals[cc, beta]
            for l in range(m + 1):
                node = jj * m + l  # 0..N: the end of the last interval is node N, not node 0
                e, dd = e_loc[q, l], d_loc[q, l] / width
                for alpha in range(n):
                    top, bottom = i * n + alpha, N * n + i * n + alpha
                    _z_block(A, B, now, e0, n, top, now + node, alpha, dd)
                    for beta in range(n):
                        _z_block(A, B, now, e0, n, bottom, now + node, beta, T * T * e * Kp[alpha, beta])
                    _zu_block(A, B, N, nh, n, top, node, alpha, -e)
                    _zu_block(A, B, N, nh, n, bottom, node, alpha, dd)
                    for beta in range(n):
                        _zu_block(A, B, N, nh, n, bottom, node, beta, T * e * c[alpha, beta])
            for l in range(m + 1):
                X = (int(p) + K) * N + jd * m + l
                for alpha in range(n):
                    for beta in range(n):
                        coef = -T * T * values[l] * G[alpha, beta]
                        _z_block(A, B, now, e0, n, N * n + i * n + alpha, X, beta, coef)
    if not _gesv(A, B):
        raise np.linalg.LinAlgError("the monodromy operator's collocation matrix is singular")
    # -B (2 N n x nh n) is now the new z and z_u (nodes 1..N) from the history
    U = np.zeros((nh * n, nh * n))
    for r in range(nh - 1):
        later = e0 + r + N
        for alpha in range(n):
            if later <= now:
                U[r * n + alpha, (later - e0) * n + alpha] = 1.0
            else:
                for col in range(nh * n):
                    U[r * n + alpha, col] = -B[(later - now - 1) * n + alpha, col]
    for alpha in range(n):
        for col in range(nh * n):
            U[(nh - 1) * n + alpha, col] = -B[(2 * N - 1) * n + alpha, col]
    trivial = np.empty(nh * n)
    for r in range(nh - 1):
        for alpha in range(n):
            trivial[r * n + alpha] = v[(e0 + r) % N, alpha]
    for alpha in range(n):
        dv = 0.0
        for l in range(m + 1):
            dv += (dmat[0, l] / (breaks[1] - breaks[0])) * v[l % N, alpha]
        trivial[(nh - 1) * n + alpha] = dv
    return U, trivial


@numba.njit(cache=True)
def _z_block(A, B, now, e0, n, row, X, beta, value):
    """Add ``value`` to equation ``row``'s coefficient of component beta of z at extended node X: an unknown (a
    node after ``now``) or the history's (from node e0)."""
    if X >= now + 1:
        A[row, (X - now - 1) * n + beta] += value
    elif X >= e0:
        B[row, (X - e0) * n + beta] += value


@numba.njit(cache=True)
def _zu_block(A, B, N, nh, n, row, node, beta, value):
    """Add ``value`` to equation ``row``'s coefficient of component beta of z_u at node 0..N of [0, 1]: an unknown
    (nodes 1..N) or the history's z_u(0)."""
    if node >= 1:
        A[row, N * n + (node - 1) * n + beta] += value
    else:
        B[row, (nh - 1) * n + beta] += value
