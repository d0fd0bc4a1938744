"""The compiled (numba) core of :mod:`squeal_delay.orbits.collocation`: the residual and Jacobian of the collocation
system, Newton's method on a fixed mesh, the switching times, and the solve that moves the mesh to them, each one
call over arrays.

The Python functions of that module are the reference they are tested against (``tests/orbits/test_kernels.py``):
the same equations, assembled from compact per-interval basis values instead of dense evaluation matrices, so
that a solve costs its LU factorizations and little else. Imported only when an orbit is solved, so that jobs
that do not solve one never load numba.

Status codes of :func:`newton` and :func:`solve` (raised as :class:`~squeal_delay.errors.OrbitSolveError` by the
caller, with the messages of :data:`MESSAGES`).
"""

from __future__ import annotations

import llvmlite.binding
import numba
import numpy as np
from numba import types
from numba.extending import get_cython_function_address

OK, NOT_FINITE, INADMISSIBLE, NOT_CONVERGED, NOT_SETTLED, SINGULAR = 0, 1, 2, 3, 4, 5

#: What each status means, as the Python solver words it.
MESSAGES = {
    NOT_FINITE: "the Newton iterate left the finite numbers",
    INADMISSIBLE: "the Newton iterate left the admissible range (period > 0, eps >= 0)",
    NOT_CONVERGED: "Newton's method did not converge in {max_iter} iterations",
    NOT_SETTLED: "the switching times did not settle",
    SINGULAR: "singular Jacobian",
}

# LAPACK's dgesv, scipy's own (as scipy.linalg.solve calls it), bound by name so that the compiled code caches:
# numba's np.linalg.solve costs 4-5 s to compile in every kernel that calls it
llvmlite.binding.add_symbol("squeal_delay_dgesv", get_cython_function_address("scipy.linalg.cython_lapack", "dgesv"))
_int_p, _double_p = types.CPointer(types.int32), types.CPointer(types.float64)
_dgesv = types.ExternalFunction(
    "squeal_delay_dgesv", types.void(_int_p, _int_p, _double_p, _int_p, _int_p, _double_p, _int_p, _int_p)
)


@numba.njit(cache=True)
def _gesv(a, b):
    """Solve a x = b in place, a (n x n) and b (n x nrhs) in Fortran order (a is overwritten by its LU factors):
    whether a was found nonsingular."""
    n = np.array([a.shape[0]], dtype=np.int32)
    nrhs = np.array([b.shape[1]], dtype=np.int32)
    ipiv = np.empty(a.shape[0], dtype=np.int32)
    info = np.zeros(1, dtype=np.int32)
    _dgesv(n.ctypes, nrhs.ctypes, a.ctypes, n.ctypes, ipiv.ctypes, b.ctypes, n.ctypes, info.ctypes)
    return info[0] == 0


@numba.njit(cache=True)
def _interval(breaks, u):
    """The mesh interval of the point u of [0, 1) (the last one for u at or past its start)."""
    j = np.searchsorted(breaks, u, side="right") - 1
    return min(max(j, 0), len(breaks) - 2)


@numba.njit(cache=True)
def _basis(nodes, wts, dmat, theta, values, derivs):
    """Lagrange basis on ``nodes`` at the local point theta: its values and theta-derivatives into the given arrays
    (barycentric formulas; on a node, the unit vector and the differentiation matrix's row)."""
    p = len(nodes)
    for k in range(p):
        if abs(theta - nodes[k]) < 1e-14:
            for i in range(p):
                values[i] = 0.0
                derivs[i] = dmat[k, i]
            values[k] = 1.0
            return
    total = 0.0
    s = 0.0
    for i in range(p):
        d = theta - nodes[i]
        values[i] = wts[i] / d
        total += values[i]
        s += 1.0 / d
    for i in range(p):
        values[i] /= total
        derivs[i] = values[i] * (s - 1.0 / (theta - nodes[i]))


@numba.njit(cache=True)
def _local(breaks, m, nodes, wts, dmat, coef, u, values, derivs):
    """The piecewise polynomial ``coef`` and its u-derivative at the point u of [0, 1)."""
    n = (len(breaks) - 1) * m
    j = _interval(breaks, u)
    h = breaks[j + 1] - breaks[j]
    _basis(nodes, wts, dmat, (u - breaks[j]) / h, values, derivs)
    val = 0.0
    der = 0.0
    for l in range(m + 1):
        c = coef[(j * m + l) % n]
        val += values[l] * c
        der += derivs[l] * c
    return val, der / h


@numba.njit(cache=True)
def assemble(breaks, m, nodes, wts, dmat, gauss, e_loc, d_loc, w, v, scalars, zeta, free, jacobian, A, r):
    """The residual (into r) and, if ``jacobian``, the Jacobian's columns for w, v and the scalars ``free``
    (indices into period, eps, delay, coupling) into A (zeroed first), of the collocation equations

    w_u - v = 0,  v_u + 2 zeta T v + T^2 w - T^2 k max(w(u - tau / T), -eps) = 0  at the Gauss points,

    v(0) = 0 and w(0) = 1 (collocation._residual, which builds the same with dense matrices). ``gauss`` are
    the m Gauss points of [0, 1], ``e_loc`` and ``d_loc`` the m x (m + 1) basis values and theta-derivatives there."""
    intervals = len(breaks) - 1
    n = intervals * m
    T, eps, tau, k = scalars[0], scalars[1], scalars[2], scalars[3]
    shift = tau / T
    values = np.empty(m + 1)
    derivs = np.empty(m + 1)
    if jacobian:
        A.fill(0.0)
    for jj in range(intervals):
        h = breaks[jj + 1] - breaks[jj]
        for q in range(m):
            i = jj * m + q
            ew = 0.0
            ev = 0.0
            dw = 0.0
            dv = 0.0
            for l in range(m + 1):
                col = (jj * m + l) % n
                ew += e_loc[q, l] * w[col]
                ev += e_loc[q, l] * v[col]
                dw += (d_loc[q, l] / h) * w[col]
                dv += (d_loc[q, l] / h) * v[col]
            u = (breaks[jj] + h * gauss[q] - shift) % 1.0  # the delayed point, and w there (its basis in values)
            wd, wdu = _local(breaks, m, nodes, wts, dmat, w, u, values, derivs)
            jd = _interval(breaks, u)
            closed = wd > -eps
            g = wd if closed else -eps
            r[i] = dw - ev
            r[n + i] = dv + 2.0 * zeta * T * ev + T * T * ew - T * T * k * g
            if not jacobian:
                continue
            for l in range(m + 1):
                col = (jj * m + l) % n
                A[i, col] += d_loc[q, l] / h
                A[i, n + col] -= e_loc[q, l]
                A[n + i, col] += T * T * e_loc[q, l]
                A[n + i, n + col] += d_loc[q, l] / h + 2.0 * zeta * T * e_loc[q, l]
                if closed:
                    A[n + i, (jd * m + l) % n] -= T * T * k * values[l]
            hh = 1.0 if closed else 0.0
            for f in range(len(free)):
                which = free[f]
                if which == 0:
                    d = 2.0 * zeta * ev + 2.0 * T * ew - 2.0 * T * k * g - k * tau * hh * wdu
                elif which == 1:
                    d = T * T * k * (1.0 - hh)
                elif which == 2:
                    d = T * k * hh * wdu
                else:
                    d = -T * T * g
                A[n + i, 2 * n + f] = d
    r[2 * n] = v[0]
    r[2 * n + 1] = w[0] - 1.0
    if jacobian:
        A[2 * n, n] = 1.0
        A[2 * n + 1, 0] = 1.0


@numba.njit(cache=True)
def _max_abs(a):
    """max |a_i|, or inf if any is not finite (so that no test against it passes, as with numpy's NaN)."""
    big = 0.0
    for x in a:
        if not np.isfinite(x):
            return np.inf
        big = max(big, abs(x))
    return big


@numba.njit(cache=True)
def _all_finite(a):
    for x in a.flat:
        if not np.isfinite(x):
            return False
    return True


@numba.njit(cache=True)
def newton(breaks, m, basis, w, v, scalars, zeta, free, extra, target, max_iter, tol, residual_tol):
    """Newton's method on the collocation system with the scalars ``free`` as unknowns beside w and v, updating
    w, v and ``scalars`` in place (collocation._newton): a status code (module docstring).

    ``extra`` (one weight per free scalar, or empty) adds the linear equation ``extra . p = target`` over the
    free scalars p (a continuation step's arclength condition); then ``free`` holds one scalar more. Before a
    step, a residual below ``residual_tol`` (that equation's included) is converged: a mesh moved by little
    leaves the last solution converged, with no solve."""
    nodes, wts, dmat, gauss, e_loc, d_loc = basis
    n = (len(breaks) - 1) * m
    rows = 2 * n + 2 + (1 if len(extra) else 0)
    A = np.empty((2 * n + len(free), rows)).T  # Fortran order, for LAPACK
    r = np.empty(rows)
    dx = np.empty((1, rows)).T
    for _ in range(max_iter):
        assemble(breaks, m, nodes, wts, dmat, gauss, e_loc, d_loc, w, v, scalars, zeta, free, True, A, r)
        if len(extra):
            for j in range(2 * n):
                A[rows - 1, j] = 0.0
            value = 0.0
            for f in range(len(free)):
                A[rows - 1, 2 * n + f] = extra[f]
                value += extra[f] * scalars[free[f]]
            r[rows - 1] = value - target
        if _max_abs(r) < residual_tol:  # converged: no solve needed
            return OK
        if not (_all_finite(A) and _all_finite(r)):
            return NOT_FINITE
        for i in range(rows):
            dx[i, 0] = -r[i]
        if not _gesv(A, dx):
            return SINGULAR
        for i in range(n):
            w[i] += dx[i, 0]
            v[i] += dx[n + i, 0]
        for f in range(len(free)):
            scalars[free[f]] += dx[2 * n + f, 0]
        if scalars[0] <= 0 or scalars[1] < -1e-9:
            return INADMISSIBLE
        if _max_abs(dx[:, 0]) < tol * max(1.0, _max_abs(v)):
            return OK
    return NOT_CONVERGED


@numba.njit(cache=True)
def _sorted(a):
    """``a`` sorted in place, ascending (insertion sort: the arrays are a few dozen switching times at most, and
    np.sort costs 2 s to compile)."""
    for i in range(1, len(a)):
        x = a[i]
        j = i - 1
        while j >= 0 and a[j] > x:
            a[j + 1] = a[j]
            j -= 1
        a[j + 1] = x
    return a


@numba.njit(cache=True)
def _samples(breaks, m, sample, coef):
    """The points of ``sample`` (basis values, points x (m + 1), at evenly spaced points of every interval, the
    interval's end excluded) and the piecewise polynomial ``coef`` there."""
    intervals = len(breaks) - 1
    n = intervals * m
    per = sample.shape[0]
    pts = np.empty(intervals * per)
    values = np.empty(intervals * per)
    for jj in range(intervals):
        h = breaks[jj + 1] - breaks[jj]
        for q in range(per):
            val = 0.0
            for l in range(m + 1):
                val += coef[(jj * m + l) % n] * sample[q, l]
            pts[jj * per + q] = breaks[jj] + h * (q / per)
            values[jj * per + q] = val
    return pts, values


@numba.njit(cache=True)
def crossings(breaks, m, basis, sample, coef, level):
    """Times u in [0, 1) at which the piecewise polynomial ``coef`` crosses ``level``, sorted: the sign changes of
    its values at the points of ``sample`` (basis values, points x (m + 1), at evenly spaced points of every
    interval), each refined by Newton inside its sample interval (collocation._crossings)."""
    nodes, wts, dmat = basis[0], basis[1], basis[2]
    pts, f = _samples(breaks, m, sample, coef)
    total = len(pts)
    for i in range(total):
        f[i] -= level
    out = np.empty(total)
    found = 0
    values = np.empty(m + 1)
    derivs = np.empty(m + 1)
    for i in range(total):
        fa = f[i]
        fb = f[(i + 1) % total]
        if (fa > 0) == (fb > 0):
            continue
        a = pts[i]
        b = pts[i + 1] if i + 1 < total else 1.0
        u = a if fa == fb else a + (b - a) * fa / (fa - fb)
        for _ in range(20):
            val, der = _local(breaks, m, nodes, wts, dmat, coef, u % 1.0, values, derivs)
            val -= level
            step = val / der if der != 0 else 0.0
            new = min(max(u - step, a), b)
            if abs(new - u) < 1e-15:
                break
            u = new
        out[found] = u % 1.0
        found += 1
    return _sorted(out[:found])


@numba.njit(cache=True)
def required_points(breaks, m, basis, sample, w, eps, shift, levels):
    """0 and the switching times' images s_i + l tau / T (mod 1), l = 1..levels, sorted, with points closer than
    1e-10 to the previous one or to 1 dropped (collocation._required_points)."""
    switches = crossings(breaks, m, basis, sample, w, -eps)
    pts = np.empty(1 + len(switches) * levels)
    pts[0] = 0.0
    for i in range(len(switches)):
        for l in range(1, levels + 1):
            pts[1 + i * levels + l - 1] = (switches[i] + l * shift) % 1.0
    for i in range(len(pts)):
        pts[i] = pts[i] % 1.0
    pts = _sorted(pts)
    keep = 1
    for i in range(1, len(pts)):
        if pts[i] - pts[keep - 1] > 1e-10 and 1.0 - pts[i] > 1e-10:
            pts[keep] = pts[i]
            keep += 1
    return pts[:keep].copy()


@numba.njit(cache=True)
def mesh_through(points, intervals, counts):
    """Breakpoints with ``points`` among them and the gaps between them split evenly, about ``intervals``
    intervals in all, and the intervals per gap: ``counts`` kept when it has one per gap, else
    max(1, round(gap * intervals)) (collocation._mesh_through)."""
    g = len(points)
    ends = np.empty(g + 1)
    for i in range(g):
        ends[i] = points[i]
    ends[g] = 1.0
    split = counts.copy()
    if len(counts) != g:
        split = np.empty(g, dtype=np.int64)
        for i in range(g):
            split[i] = max(1, _round_half_even((ends[i + 1] - ends[i]) * intervals))
    total = 0
    for i in range(g):
        total += split[i]
    breaks = np.empty(total + 1)
    at = 0
    for i in range(g):
        a, b, c = ends[i], ends[i + 1], split[i]
        for s in range(c):
            breaks[at] = a + (b - a) * s / c
            at += 1
    breaks[at] = 1.0
    return breaks, split


@numba.njit(cache=True)
def _round_half_even(x):
    """The integer nearest x, ties to even (as numpy's round)."""
    return int(np.rint(x))


@numba.njit(cache=True)
def remesh(breaks, m, basis, coef, new_breaks):
    """The piecewise polynomial ``coef`` at the nodes of the mesh ``new_breaks`` (collocation._remesh)."""
    nodes, wts, dmat = basis[0], basis[1], basis[2]
    intervals = len(new_breaks) - 1
    out = np.empty(intervals * m)
    values = np.empty(m + 1)
    derivs = np.empty(m + 1)
    for jj in range(intervals):
        h = new_breaks[jj + 1] - new_breaks[jj]
        for q in range(m):
            u = (new_breaks[jj] + h * nodes[q]) % 1.0
            out[jj * m + q] = _local(breaks, m, nodes, wts, dmat, coef, u, values, derivs)[0]
    return out


@numba.njit(cache=True)
def solve(breaks, m, basis, sample, w, v, scalars, zeta, free, extra, target, levels, intervals, max_iter, tols):
    """Newton on a fixed mesh, then the mesh moved through the new switching times' images, until they stop
    moving (collocation._solve): (status, breaks, w, v), the scalars updated in place.

    ``tols`` = (NEWTON_TOL, RESIDUAL_TOL, MESH_TOL, LOOSE_TOL, LOOSE_MESH) of collocation."""
    newton_tol, residual_tol, mesh_tol, loose_tol, loose_mesh = tols
    counts = np.empty(0, dtype=np.int64)
    tol = loose_tol
    for _ in range(25):
        status = newton(
            breaks, m, basis, w, v, scalars, zeta, free, extra, target, max_iter, tol, residual_tol * tol / newton_tol
        )
        if status != OK:
            return status, breaks, w, v
        pts = required_points(breaks, m, basis, sample, w, scalars[1], scalars[2] / scalars[0], levels)
        new, counts = mesh_through(pts, intervals, counts)
        moved = np.inf
        if len(new) == len(breaks):
            moved = 0.0
            for i in range(len(new)):
                moved = max(moved, abs(new[i] - breaks[i]))
        if moved < mesh_tol and tol == newton_tol:
            return OK, breaks, w, v
        if moved < loose_mesh:  # the mesh has nearly settled: the next rounds solve to full accuracy
            tol = newton_tol
        if moved >= mesh_tol:
            w = remesh(breaks, m, basis, w, new)
            v = remesh(breaks, m, basis, v, new)
            breaks = new
    return NOT_SETTLED, breaks, w, v


@numba.njit(cache=True)
def _z_col(A, B, now, e0, row, X, a):
    """Add ``a`` to equation ``row``'s coefficient of z at extended node X: an unknown (a node after ``now``, the
    extended index of u = 0) or the history's (from node e0)."""
    if X >= now + 1:
        A[row, X - now - 1] += a
    elif X >= e0:
        B[row, X - e0] += a


@numba.njit(cache=True)
def monodromy(breaks, m, basis, w, v, scalars, zeta):
    """The discretized monodromy operator of the variational equation about an orbit, and the time-shift
    eigenfunction's vector in its coordinates (floquet._monodromy, whose docstring gives the coordinates): one
    period of collocation, solved for the new nodes from the history's."""
    nodes, wts, dmat, gauss, e_loc, d_loc = basis
    intervals = len(breaks) - 1
    n = intervals * m
    T, eps, tau, k = scalars[0], scalars[1], scalars[2], scalars[3]
    shift = tau / T
    K = int(np.ceil(shift - 1e-14))  # periods of history the delay reaches back
    e0 = 0
    if K:
        e0 = (np.searchsorted(breaks, (-shift) % 1.0, side="right") - 1) * m  # the first history node
    nh = K * n + 1 - e0 + 1  # z at extended nodes e0..K n, then z_u(0)
    A = np.zeros((2 * n, 2 * n)).T  # Fortran order, for LAPACK
    B = np.zeros((nh, 2 * n)).T
    values = np.empty(m + 1)
    derivs = np.empty(m + 1)

    for jj in range(intervals):
        h = breaks[jj + 1] - breaks[jj]
        for q in range(m):
            i = jj * m + q
            for l in range(m + 1):
                c = jj * m + l  # 0..n: the end of the last interval is node n, not node 0
                d, e = d_loc[q, l] / h, e_loc[q, l]
                _z_col(A, B, K * n, e0, i, K * n + c, d)
                _z_col(A, B, K * n, e0, n + i, K * n + c, T * T * e)
                if c >= 1:
                    A[i, n + c - 1] -= e
                    A[n + i, n + c - 1] += d + 2.0 * zeta * T * e
                else:
                    B[i, nh - 1] -= e
                    B[n + i, nh - 1] += d + 2.0 * zeta * T * e
            u = breaks[jj] + h * gauss[q] - shift  # the delayed point, in its period p
            p = np.floor(u)
            local = (u - p) % 1.0
            jd = np.searchsorted(breaks, local, side="right") - 1
            jd = min(max(jd, 0), intervals - 1)
            hd = breaks[jd + 1] - breaks[jd]
            _basis(nodes, wts, dmat, (local - breaks[jd]) / hd, values, derivs)
            wd = 0.0
            for l in range(m + 1):
                wd += values[l] * w[(jd * m + l) % n]
            if wd > -eps:
                for l in range(m + 1):
                    _z_col(A, B, K * n, e0, n + i, (int(p) + K) * n + jd * m + l, -T * T * k * values[l])
    if not _gesv(A, B):
        raise np.linalg.LinAlgError("the monodromy operator's collocation matrix is singular")
    # -B (2n x nh) is now the new z and z_u from the history
    U = np.zeros((nh, nh))
    for r in range(nh - 1):
        later = e0 + r + n
        if later <= K * n:
            U[r, later - e0] = 1.0
        else:
            for c in range(nh):
                U[r, c] = -B[later - K * n - 1, c]
    for c in range(nh):
        U[nh - 1, c] = -B[2 * n - 1, c]
    trivial = np.empty(nh)
    for r in range(nh - 1):
        trivial[r] = v[(e0 + r) % n]
    dv = 0.0
    for l in range(m + 1):
        dv += (dmat[0, l] / (breaks[1] - breaks[0])) * v[l % n]
    trivial[nh - 1] = dv
    return U, trivial


@numba.njit(cache=True)
def extremes(breaks, m, basis, sample, coef):
    """Largest and smallest value of the piecewise polynomial ``coef`` over the period: the extremes of its values
    at the points of ``sample`` (as in :func:`crossings`), each refined by regula falsi (Illinois) on the
    derivative inside the sample spacing around it (points._extremes)."""
    nodes, wts, dmat = basis[0], basis[1], basis[2]
    pts, ws = _samples(breaks, m, sample, coef)
    total = len(pts)
    widest = 0.0
    for jj in range(len(breaks) - 1):
        widest = max(widest, breaks[jj + 1] - breaks[jj])
    step = widest / sample.shape[0]
    top, bottom = 0, 0  # the first largest and the first smallest sample
    for i in range(total):
        if ws[i] > ws[top]:
            top = i
        if ws[i] < ws[bottom]:
            bottom = i
    values = np.empty(m + 1)
    derivs = np.empty(m + 1)
    out = np.empty(2)
    for which in range(2):
        i = top if which == 0 else bottom
        a, b = pts[i] - step, pts[i] + step
        da = _local(breaks, m, nodes, wts, dmat, coef, a % 1.0, values, derivs)[1]
        db = _local(breaks, m, nodes, wts, dmat, coef, b % 1.0, values, derivs)[1]
        best = ws[i]
        if da * db < 0:
            for _ in range(40):
                c = b - db * (b - a) / (db - da)
                wc, dc = _local(breaks, m, nodes, wts, dmat, coef, c % 1.0, values, derivs)
                best = wc
                if abs(dc) < 1e-13 or b - a < 1e-15:
                    break
                if dc * db < 0:
                    a, da = b, db
                else:
                    da *= 0.5
                b, db = c, dc
        out[which] = best
    return max(out[0], ws[top]), min(out[1], ws[bottom])


@numba.njit(cache=True)
def residual_size(breaks, m, basis, w, v, scalars, zeta):
    """max |r| of the collocation residual (:func:`assemble`, without the Jacobian)."""
    nodes, wts, dmat, gauss, e_loc, d_loc = basis
    n = (len(breaks) - 1) * m
    r = np.empty(2 * n + 2)
    none = np.empty((0, 0)).T  # the Jacobian's storage, untouched
    free = np.zeros(0, np.int64)
    assemble(breaks, m, nodes, wts, dmat, gauss, e_loc, d_loc, w, v, scalars, zeta, free, False, none, r)
    return _max_abs(r)


@numba.njit(cache=True)
def open_fraction(breaks, m, basis, sample, w, eps):
    """The share of the period where w < -eps (the contact open): the spans between successive crossings of -eps
    whose midpoint lies below it (points._open_fraction)."""
    nodes, wts, dmat = basis[0], basis[1], basis[2]
    switches = crossings(breaks, m, basis, sample, w, -eps)
    values = np.empty(m + 1)
    derivs = np.empty(m + 1)
    total = 0.0
    for i in range(len(switches)):
        a = switches[i]
        b = switches[i + 1] if i + 1 < len(switches) else switches[0] + 1.0
        if _local(breaks, m, nodes, wts, dmat, w, (0.5 * (a + b)) % 1.0, values, derivs)[0] < -eps:
            total += b - a
    return total
