"""The single-run engine for n degrees of freedom written out for one model size and scheme: every stage's state,
delayed read and acceleration as straight-line code over scalars, so that the compiler keeps them in registers
(the loop kernel, :mod:`squeal_delay.simulation.coupled_engine`, keeps them in small arrays in memory, which the
compiler does not promote to registers).

For a constant delay, up to :data:`MAX_UNROLLED_DOF` degrees of freedom and :data:`MAX_UNROLLED_CONTACTS` contacts;
a delay schedule, or a larger model, runs the loop kernel. The generated kernel takes the loop kernel's arguments and
does the same operations in the same order (the same stages, the same sums, the same branches for an open contact),
so its run equals the loop kernel's bit for bit; it is written to the user's cache folder and imported from there
(:func:`squeal_delay.simulation.generated.load_generated`).
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from squeal_delay.simulation.generated import load_generated

__all__ = ["MAX_UNROLLED_CONTACTS", "MAX_UNROLLED_DOF", "engine_source", "unrolled_kernel"]

#: The largest models with a generated kernel (its code grows as n^2 times the stages).
MAX_UNROLLED_DOF = 6
MAX_UNROLLED_CONTACTS = 4


def _accel_lines(n: int, nc: int, xs: str, vs: str, xd: str, p: str, dest: str) -> list[str]:
    """x'' at the state (xs, vs), the delayed xd and the pulse p into ``dest``{i}: the loop kernel's ``_accel``."""
    out = []
    for i in range(n):
        acc = f"bv{i} * {p}"
        for j in range(n):
            acc = f"({acc} + (dm{i}_{j} * {xd}{j} - km{i}_{j} * {xs}{j} - cm{i}_{j} * {vs}{j}))"
        out.append(f"{dest}{i} = {acc}")
    for c in range(nc):
        u = " + ".join(["0.0"] + [f"nr{c}_{j} * {xs}{j}" for j in range(n)])
        ud = " + ".join(["0.0"] + [f"nr{c}_{j} * {xd}{j}" for j in range(n)])
        out += [f"gap_d = uf{c} - ({ud})", f"gap = uf{c} - ({u})", "if gap_d > 0.0:"]
        out += [f"    {dest}{i} += dd{c}_{i} * gap_d" for i in range(n)]
        out.append("if gap > 0.0:")
        out += [f"    {dest}{i} += (in{c}_{i} - sp{c}_{i}) * gap" for i in range(n)]
    return out


def _read_lines(n: int, row: int, quintic: bool) -> list[str]:
    """The delayed displacement at the fixed offset of read row ``row`` into xd{i}: the loop kernel's fixed read."""
    out = [f"jj = step + o{row}", "if jj < 0:"]
    out += [f"    xd{i} = x0_{i}" for i in range(n)]
    out.append("else:")
    for i in range(n):
        term = (f"w{row}_0 * x[jj, {i}] + w{row}_1 * x[jj + 1, {i}] + (w{row}_2 * v[jj, {i}] + "
                f"w{row}_3 * v[jj + 1, {i}])")  # fmt: skip
        if quintic:
            term += f" + (w{row}_4 * a[jj, {i}] + w{row}_5 * a_end[jj, {i}])"
        out.append(f"    xd{i} = {term}")
    return out


def _stage_pulse(s: int) -> str:
    return f"p = p_mid if shape == 0 else _pulse(t + c{s} * dt, amp, start, width, 1)"


def engine_source(n: int, nc: int, stages: int, quintic: bool) -> str:
    """The generated module's text: ``n`` degrees of freedom, ``nc`` contacts, a scheme of ``stages`` stages, the
    quintic (``quintic``) or the cubic and linear history reads."""
    pre = []
    for i in range(n):
        pre += [f"bv{i} = bvec[{i}]", f"x0_{i} = x0[{i}]"]
        for j in range(n):
            pre += [f"cm{i}_{j} = cm[{i}, {j}]", f"km{i}_{j} = km[{i}, {j}]", f"dm{i}_{j} = dm[{i}, {j}]"]
    for c in range(nc):
        pre.append(f"uf{c} = u_floor[{c}]")
        for j in range(n):
            pre += [f"nr{c}_{j} = normals[{c}, {j}]", f"dd{c}_{j} = delayed_dir[{c}, {j}]",
                    f"in{c}_{j} = instant_dir[{c}, {j}]", f"sp{c}_{j} = spring_dir[{c}, {j}]"]  # fmt: skip
    for s in range(stages):
        pre.append(f"c{s} = rk_c[{s}]")
    for row in range(stages + 1):
        pre.append(f"o{row} = offsets[{row}]")
        pre += [f"w{row}_{k} = weights[{row}, {k}]" for k in range(6)]
    body = ["t = step * dt", "p_mid = _pulse(t + 0.5 * dt, amp, start, width, 0) if shape == 0 else 0.0"]
    body += [f"xn{i} = x[step, {i}]" for i in range(n)] + [f"vn{i} = v[step, {i}]" for i in range(n)]
    # the first stage: the previous step's end with this step's pulse, or at step 0 its own acceleration
    body += ["if step > 0:", "    p0 = p_mid if shape == 0 else _pulse(t, amp, start, width, 1)"]
    for i in range(n):
        body += [f"    kv0_{i} = a_end[step - 1, {i}] + bv{i} * (p0 - p_last)"]
    body.append("else:")
    inner = [*_read_lines(n, 0, quintic), _stage_pulse(0), *_accel_lines(n, nc, "xn", "vn", "xd", "p", "kv0_")]
    body += ["    " + line for line in inner]
    body += [f"kx0_{i} = vn{i}" for i in range(n)] + [f"a[step, {i}] = kv0_{i}" for i in range(n)]
    for s in range(1, stages):
        for i in range(n):
            sx, sv = f"xn{i}", f"vn{i}"
            for r in range(s):
                sx = f"({sx} + A{s}_{r} * kx{r}_{i})"
                sv = f"({sv} + A{s}_{r} * kv{r}_{i})"
            body += [f"xs{i} = {sx}", f"vs{i} = {sv}", f"kx{s}_{i} = vs{i}"]
        body += _read_lines(n, s, quintic) + [_stage_pulse(s)]
        body += _accel_lines(n, nc, "xs", "vs", "xd", "p", f"kv{s}_")
    for i in range(n):
        sx, sv = f"xn{i}", f"vn{i}"
        for r in range(stages):
            sx = f"({sx} + B{r} * kx{r}_{i})"
            sv = f"({sv} + B{r} * kv{r}_{i})"
        body += [f"xs{i} = {sx}", f"vs{i} = {sv}", f"x[step + 1, {i}] = xs{i}", f"v[step + 1, {i}] = vs{i}"]
    body.append("p_last = p_mid if shape == 0 else _pulse(t + dt, amp, start, width, 1)")
    body += _read_lines(n, stages, quintic) + _accel_lines(n, nc, "xs", "vs", "xd", "p_last", "ae")
    body += [f"a_end[step, {i}] = ae{i}" for i in range(n)]
    weights = [f"A{s}_{r} = dt * rk_a[{s}, {r}]" for s in range(1, stages) for r in range(s)]
    weights += [f"B{r} = dt * rk_b[{r}]" for r in range(stages)]
    indent = " " * 4
    lines = [
        f'"""Generated by squeal_delay.simulation.coupled_unrolled: {n} DOF, {nc} contacts, {stages} stages. Do not '
        'edit."""',
        "",
        f"# the helpers it calls, by the digest of their modules' sources: {_helpers_digest()}",
        "",
        "import numba",
        "",
        "from squeal_delay.simulation.coupled_engine import fixed_reads",
        "from squeal_delay.simulation.engine import _pulse",
        "",
        "",
        "@numba.njit(cache=True, nogil=True)",
        "def integrate_coupled(n_steps, dt, rk_a, rk_b, rk_c, kind, cm, km, dm, knot_t, knot_d, amp, start, width, "
        "shape, bvec, normals, delayed_dir, instant_dir, spring_dir, u_floor, x0, x, v, a, a_end):",
        *[indent + line for line in pre + weights],
        *[indent + f"x[0, {i}] = x0_{i}" for i in range(n)],
        *[indent + f"v[0, {i}] = 0.0" for i in range(n)],
        indent + "p_last = 0.0",
        indent + "for step in range(n_steps):",
        *[indent * 2 + line for line in body],
        indent + "t_end = n_steps * dt",
        indent + "p_end = _pulse(t_end + 0.5 * dt, amp, start, width, 0) if shape == 0 else "
        "_pulse(t_end, amp, start, width, 1)",
        *[indent + f"a[n_steps, {i}] = a_end[n_steps - 1, {i}] + bv{i} * (p_end - p_last)" for i in range(n)],
        "",
    ]
    # the fixed reads come from the kernel's own arguments, as the loop kernel computes them
    lines.insert(lines.index(indent + pre[0]), indent + "offsets, weights = fixed_reads(knot_d[0], dt, rk_c, kind)")
    return "\n".join(lines)


def _helpers_digest() -> str:
    h = hashlib.sha256()
    for name in ("coupled_engine.py", "engine.py", "coupled_unrolled.py"):
        h.update(Path(__file__).with_name(name).read_bytes())
    return h.hexdigest()[:16]


_LOADED: dict = {}


def unrolled_kernel(n: int, nc: int, stages: int, quintic: bool):
    """The generated kernel for the size and scheme, written and imported once."""
    key = (n, nc, stages, quintic)
    if key not in _LOADED:
        text = engine_source(n, nc, stages, quintic)
        module = load_generated(f"coupled_unrolled_n{n}_c{nc}_s{stages}{'_q' if quintic else ''}", text)
        _LOADED[key] = module.integrate_coupled
    return _LOADED[key]
