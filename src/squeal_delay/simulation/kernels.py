"""The history primitives every compiled kernel shares, written once: the ring buffer's length, the Hermite weights
of a delayed read, the fixed offsets of a constant delay, and the read itself.
"""

from __future__ import annotations

import math

import numba
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

__all__ = ["LANES", "ring_length", "constant_delay_offsets", "hermite_read"]


#: Runs stepped together by one thread: four AVX-512 (eight AVX2) vectors of doubles.
LANES = 16


@intrinsic
def _fetch_add(typingctx, array, value):
    """Atomically add ``value`` to ``array[0]`` (an int64 array) and return the old value."""
    if not (isinstance(array, types.Array) and array.dtype == types.int64 and isinstance(value, types.Integer)):
        return None
    sig = types.int64(array, value)

    def codegen(context, builder, signature, args):
        arr, val = args
        aryty = signature.args[0]
        ary = context.make_array(aryty)(context, builder, arr)
        ptr = cgutils.get_item_pointer(context, builder, aryty, ary, [ir.Constant(ir.IntType(64), 0)])
        val = context.cast(builder, val, signature.args[1], types.int64)
        return builder.atomic_rmw("add", ptr, val, "seq_cst")

    return sig, codegen


def ring_length(delay_steps: float) -> int:
    """The ring buffer's length for a delay of ``delay_steps`` steps: the least power of two >= delay + 4."""
    ring = 1
    while ring < int(math.ceil(delay_steps)) + 4:
        ring *= 2
    return ring


@numba.njit(cache=True, inline="always")
def _hermite_weights(theta, dt):
    """Cubic Hermite weights of (x0, v0, x1, v1) at fraction theta of a step, in the engine's association."""
    om = 1.0 - theta
    return (
        (1.0 + 2.0 * theta) * om * om,
        theta * om * om * dt,
        theta * theta * (3.0 - 2.0 * theta),
        theta * theta * om * dt,
    )


@numba.njit(cache=True)
def constant_delay_offsets(delay, dt):
    """Where a constant delay ``delay`` (s) reads the history, for a step ``dt`` (s).

    The step from t_n = n dt needs x at t_n + dt/2 - tau and t_n + dt - tau: positions n + jm + theta_m and
    n + je + theta_e in steps, with the same offsets and fractions at every step. Returns
    ``(jm, je, je_b, wm, we)``: the middle reads steps n + jm and n + jm + 1 with weights wm, the end steps
    n + je and n + je_b with weights we (the four Hermite weights of x0, v0, x1, v1). When tau is dt (within
    rounding) the end value is x_n itself, and je = je_b = 0.
    """
    r = delay / dt
    jm = math.floor(0.5 - r)
    je = math.floor(1.0 - r)
    tm = (0.5 - r) - jm
    te = (1.0 - r) - je
    je_b = je + 1
    if je >= 0:
        je = 0
        je_b = 0
        te = 0.0
    return jm, je, je_b, _hermite_weights(tm, dt), _hermite_weights(te, dt)


@numba.njit(cache=True, inline="always")
def hermite_read(x, v, a, b, w):
    """w0 x[a] + w1 v[a] + w2 x[b] - w3 v[b], in the single-run engine's order of operations."""
    return w[0] * x[a] + w[1] * v[a] + w[2] * x[b] - w[3] * v[b]
