"""The coupled map kernel's worker written out for one model size (n degrees of freedom, nc contacts): the step of
each lane as straight-line code over scalars, so that the compiler keeps a lane's state in registers and turns the
loop over the lanes into SIMD instructions (a loop over the lanes whose body loops over arrays in memory is not
vectorized: :mod:`squeal_delay.simulation.coupled_batched`, whose loop worker remains for larger models).

The source is generated from the layout of the lane state (:func:`_layout`, which the loop worker shares)
and the same order of operations as the single-run engine (:mod:`squeal_delay.simulation.coupled_engine`), so a
lane's run equals ``coupled_simulate``'s bit for bit, as the loop worker's does. It is written once per size to
the user's cache folder and imported from there (:func:`squeal_delay.simulation.generated.load_generated`).

A step of all lanes is three loops, none of which both reads and writes one array at rows the compiler cannot
tell apart: the delayed displacements from the ring (gathered, or contiguous while every lane has one delay), the
step itself on the lane state, and the new state into the ring.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numba

from squeal_delay.simulation.generated import load_generated

__all__ = ["worker_source", "lane_worker"]

#: Stages of the scheme (classical RK4).
_STAGES = 4


@numba.njit(cache=True, inline="always")
def _layout(n, nc):
    """The rows of the lane state for n degrees of freedom and nc contacts (module doc): matrices, state, stages,
    statistics, the history weights, per-lane scalars, then the contacts' rows."""
    cm = 0
    km = cm + n * n
    dm = km + n * n
    b = dm + n * n
    x = b + n
    v = x + n
    ae = v + n
    xs = ae + n
    vs = xs + n
    xd = vs + n  # the delayed displacement of stages 1 .. 4 (n each), read before the step
    acc = xd + _STAGES * n
    xp = acc + n
    kx = xp + n
    kv = kx + _STAGES * n
    wmax = kv + _STAGES * n
    wmin = wmax + n
    peakd = wmin + n
    ncr = peakd + n
    cf = ncr + n
    cl = cf + n
    level = cl + n
    lmax = level + n
    lnc = lmax + n
    lcf = lnc + n
    lcl = lcf + n
    w = lcl + n  # (stage row 0..4) x 4 Hermite weights
    p = w + 4 * (_STAGES + 1)
    pl = p + 1
    amp = pl + 1
    bound = amp + 1
    peak = bound + 1
    u = peak + 1
    ud = u + 1
    g0 = ud + 1  # the global step at which the lane's run started
    nb = g0 + 1  # the step that passed the bound (-1: none yet)
    nr = nb + 1
    dd = nr + nc * n
    isd = dd + nc * n  # the instant friction's direction less the spring's
    uf = isd + nc * n
    opn = uf + nc
    lopen = opn + nc
    rows = lopen + nc
    return (cm, km, dm, b, x, v, ae, xs, vs, xd, acc, xp, kx, kv, wmax, wmin, peakd, ncr, cf, cl, level, lmax, lnc,
            lcf, lcl, w, p, pl, amp, bound, peak, u, ud, nr, dd, isd, uf, opn, lopen, rows, g0, nb)  # fmt: skip


def _rows(n: int, nc: int) -> dict[str, int]:
    names = ("cm km dm b x v ae xs vs xd acc xp kx kv wmax wmin peakd ncr cf cl level lmax lnc lcf lcl w p pl amp "
             "bound peak u ud nr dd isd uf opn lopen rows g0 nb").split()  # fmt: skip
    return dict(zip(names, _layout.py_func(n, nc)))


def _step_lines(n: int, nc: int, stages: int) -> list[str]:
    """The body of the compute loop over the lanes (indented by the caller)."""
    R = _rows(n, nc)

    def at(row: int) -> str:
        return f"S[{row} * L + lane]"

    out = ["step = gs - " + at(R["g0"]), "tm = step * dt + half",
           f"p = {at(R['amp'])} if (tm >= start) & (tm < start + width) else 0.0",
           f"dp = p - {at(R['pl'])}"]  # fmt: skip
    for i in range(n):
        out += [f"x{i} = {at(R['x'] + i)}", f"v{i} = {at(R['v'] + i)}", f"b{i} = {at(R['b'] + i)}"]
        for j in range(n):
            out += [f"cm{i}_{j} = {at(R['cm'] + i * n + j)}", f"km{i}_{j} = {at(R['km'] + i * n + j)}",
                    f"dm{i}_{j} = {at(R['dm'] + i * n + j)}"]  # fmt: skip
    for c in range(nc):
        out.append(f"uf{c} = {at(R['uf'] + c)}")
        for j in range(n):
            out += [f"nr{c}_{j} = {at(R['nr'] + c * n + j)}", f"dd{c}_{j} = {at(R['dd'] + c * n + j)}",
                    f"is{c}_{j} = {at(R['isd'] + c * n + j)}"]  # fmt: skip
    # the first stage: the previous step's end, with this step's pulse
    for i in range(n):
        out += [f"kv0_{i} = {at(R['ae'] + i)} + b{i} * dp", f"kx0_{i} = v{i}"]
    for s in range(1, stages + 1):
        end = s == stages
        for i in range(n):
            sx, sv = f"x{i}", f"v{i}"
            for r in range(stages if end else s):
                w = f"B{r}" if end else f"A{s}_{r}"
                sx = f"({sx} + {w} * kx{r}_{i})"
                sv = f"({sv} + {w} * kv{r}_{i})"
            out += [f"xs{i} = {sx}", f"vs{i} = {sv}"]
        for i in range(n):
            out.append(f"xd{i} = {at(R['xd'] + (s - 1) * n + i)}")
        for i in range(n):
            acc = f"b{i} * p"
            for j in range(n):
                acc = f"({acc} + (dm{i}_{j} * xd{j} - km{i}_{j} * xs{j} - cm{i}_{j} * vs{j}))"
            out.append(f"f{i} = {acc}")
        for c in range(nc):
            u = " + ".join(["0.0"] + [f"nr{c}_{j} * xs{j}" for j in range(n)])
            ud = " + ".join(["0.0"] + [f"nr{c}_{j} * xd{j}" for j in range(n)])
            out += [f"u = {u}", f"ud = {ud}", f"gap_d = uf{c} - ud", f"gap = uf{c} - u",
                    "gd = gap_d if gap_d > 0.0 else 0.0", "gi = gap if gap > 0.0 else 0.0"]  # fmt: skip
            for i in range(n):
                out.append(f"f{i} = f{i} + dd{c}_{i} * gd")
            for i in range(n):
                out.append(f"f{i} = f{i} + is{c}_{i} * gi")
            if end:
                out.append(f"{at(R['opn'] + c)} += 1.0 if gap > 0.0 else 0.0")
        for i in range(n):
            if end:
                out.append(f"{at(R['ae'] + i)} = f{i}")
            else:
                out += [f"kx{s}_{i} = vs{i}", f"kv{s}_{i} = f{i}"]
    out.append(f"{at(R['pl'])} = p")
    # the new state, and the statistics of the step
    out += [f"nb = {at(R['nb'])}", "live = nb < 0.0", "passed = False", f"bnd = {at(R['bound'])}",
            f"pk = {at(R['peak'])}"]  # fmt: skip
    for i in range(n):
        out += [
            f"{at(R['x'] + i)} = xs{i}",
            f"{at(R['v'] + i)} = vs{i}",
            f"xi = xs{i}",
            f"xp = x{i}",
            f"wmax = {at(R['wmax'] + i)}",
            f"{at(R['wmax'] + i)} = xi if xi > wmax else wmax",
            f"wmin = {at(R['wmin'] + i)}",
            f"{at(R['wmin'] + i)} = xi if xi < wmin else wmin",
            "ax = abs(xi)",
            f"pd = {at(R['peakd'] + i)}",
            f"{at(R['peakd'] + i)} = ax if live & (ax > pd) else pd",
            "pk = ax if live & (ax > pk) else pk",
            "passed = passed | (ax > bnd)",
            f"lv = {at(R['level'] + i)}",
            "up = (xp < lv) & (xi >= lv)",
            "tc = step * dt + dt * (lv - xp) / (xi - xp)",
            f"count = {at(R['ncr'] + i)}",
            f"{at(R['cf'] + i)} = tc if up & (count == 0.0) else {at(R['cf'] + i)}",
            f"{at(R['cl'] + i)} = tc if up else {at(R['cl'] + i)}",
            f"{at(R['ncr'] + i)} = count + 1.0 if up else count",
        ]
    out += [f"{at(R['peak'])} = pk", f"{at(R['nb'])} = step + 1.0 if live & passed else nb"]
    return out


_TEMPLATE = '''"""Generated by squeal_delay.simulation.coupled_lanes: {n} DOF, {nc} contacts. Do not edit."""

# the helpers it calls, by the digest of their modules' sources (numba's cache of this file does not see them
# change; a new digest makes a new file): {helpers}

import numba
import numpy as np

from squeal_delay.simulation.coupled_batched import _OFF, _assign, _clear, _one_delay, _window_end
from squeal_delay.simulation.kernels import LANES, _fetch_add


@numba.njit(cache=True, nogil=True, error_model="numpy")
def worker(order, counter, max_steps, dt, rk_a, rk_b, rk_c, cm, km, dm, bvec, normals, delayed_dir, instant_dir,
           spring_dir, u_floor, delay, amp, start, width, window, bound, tol, ring_rows, max_windows, out, out_amp,
           out_open, stats):
    L = LANES
    n = {n}
    nc = {nc}
    S = np.zeros({rows} * L)
    I = np.zeros(8 * L, dtype=np.int64)
    two_n = 2 * n
    ring = np.zeros(ring_rows * two_n * L)
    amps = np.zeros((L, max_windows))
    mask = ring_rows - 1
{weights}
    used = np.zeros(L, dtype=np.bool_)
    total = order.shape[0]
    g = np.int64(0)
    for lane in range(L):
        q = _fetch_add(counter, 1)
        if q < total:
            _assign(lane, order[q], g, dt, rk_c, cm, km, dm, bvec, normals, delayed_dir, instant_dir, spring_dir,
                    u_floor, delay, amp, bound, max_steps, S, I, ring)
            used[lane] = True
    half = 0.5 * dt
    while used.any():
        shared = _one_delay(used, I)
        for sw in range(window):
            gs = g + sw
            for s in range(1, {stages} + 1):  # the delayed displacements of the stages, from the ring
                wr = {w} + 4 * s
                xd = {xd} + (s - 1) * n
                if shared:
                    jj = gs + I[(_OFF + s) * L]
                    a0 = (jj & mask) * two_n
                    a1 = ((jj + 1) & mask) * two_n
                    for i in range(n):
                        for lane in range(L):
                            S[(xd + i) * L + lane] = S[wr * L + lane] * ring[(a0 + i) * L + lane] + S[
                                (wr + 1) * L + lane] * ring[(a1 + i) * L + lane] + (S[(wr + 2) * L + lane] * ring[
                                (a0 + n + i) * L + lane] + S[(wr + 3) * L + lane] * ring[(a1 + n + i) * L + lane])
                else:
                    for lane in range(L):
                        jj = gs + I[(_OFF + s) * L + lane]
                        a0 = (jj & mask) * two_n
                        a1 = ((jj + 1) & mask) * two_n
                        for i in range(n):
                            S[(xd + i) * L + lane] = S[wr * L + lane] * ring[(a0 + i) * L + lane] + S[
                                (wr + 1) * L + lane] * ring[(a1 + i) * L + lane] + (S[(wr + 2) * L + lane] * ring[
                                (a0 + n + i) * L + lane] + S[(wr + 3) * L + lane] * ring[(a1 + n + i) * L + lane])
            for lane in range(L):  # the step of every lane
{body}
            r1 = (gs + 1) & mask
            for i in range(n):  # the new state into the ring
                for lane in range(L):
                    ring[(r1 * two_n + i) * L + lane] = S[({x} + i) * L + lane]
                    ring[(r1 * two_n + n + i) * L + lane] = S[({v} + i) * L + lane]
        stats[0] += 1
        stats[1] += 1 if shared else 0
        stats[2] += used.sum() * window
        g += window
        for lane in range(L):
            if used[lane] and _window_end(lane, g, n, nc, dt, start, width, window, tol, delay, amps, S, I, out,
                                          out_amp, out_open):
                used[lane] = False
                q = _fetch_add(counter, 1)
                if q < total:
                    _assign(lane, order[q], g, dt, rk_c, cm, km, dm, bvec, normals, delayed_dir, instant_dir,
                            spring_dir, u_floor, delay, amp, bound, max_steps, S, I, ring)
                    used[lane] = True
                else:
                    _clear(lane, n, nc, S, I)
'''


def worker_source(n: int, nc: int, stages: int = 4) -> str:
    """The generated module's text for ``n`` degrees of freedom and ``nc`` contacts (the scheme's ``stages``)."""
    R = _rows(n, nc)
    weights = []
    for s in range(1, stages):
        weights += [f"    A{s}_{r} = dt * rk_a[{s}, {r}]" for r in range(s)]
    weights += [f"    B{r} = dt * rk_b[{r}]" for r in range(stages)]
    body = "\n".join(" " * 16 + line for line in _step_lines(n, nc, stages))
    return _TEMPLATE.format(n=n, nc=nc, helpers=_helpers_digest(), rows=R["rows"], stages=stages, w=R["w"],
                            xd=R["xd"], x=R["x"], v=R["v"],
                            weights="\n".join(weights), body=body)  # fmt: skip


def _helpers_digest() -> str:
    """A digest of the sources of the modules whose compiled functions the generated worker calls (this one's
    neighbours: the batched kernel's helpers, the engine's history reads, the shared primitives)."""
    h = hashlib.sha256()
    for name in ("coupled_batched.py", "coupled_engine.py", "kernels.py", "coupled_lanes.py"):
        h.update(Path(__file__).with_name(name).read_bytes())
    return h.hexdigest()[:16]


_LOADED: dict = {}


def lane_worker(n: int, nc: int):
    """The generated worker for ``n`` degrees of freedom and ``nc`` contacts, written and imported once."""
    key = (n, nc)
    if key in _LOADED:
        return _LOADED[key]
    module = load_generated(f"coupled_lanes_n{n}_c{nc}", worker_source(n, nc))
    _LOADED[key] = module.worker
    return module.worker
