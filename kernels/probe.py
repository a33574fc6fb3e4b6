"""Warp device code for the per-term cost breakdown of the history sum (``hom bench --breakdown``).

Each variant strips one more piece of :func:`hom.kernels.walker.wave_push`, in this order:
the damping exponential, the Bessel pair, the square root, the term itself (leaving the ring
read), the ring read (leaving the loop over the lag blocks and their weights). The differences
between consecutive variants are what each piece costs inside the real summation loop.
Kernels only.
"""

import warp as wp

from hom.kernels import lanes, walker
from hom.kernels.lanes import mat24d
from hom.kernels.walker import HistoryQuadrature

wp.set_module_options(walker.MODULE_OPTIONS)


@wp.func
def _rows(fx: wp.vec4d, fy: wp.vec4d) -> mat24d:
    return mat24d(fx[0], fx[1], fx[2], fx[3], fy[0], fy[1], fy[2], fy[3])


@wp.func
def push_no_exp(dx: wp.vec4d, dy: wp.vec4d, a: wp.vec4d, q: HistoryQuadrature) -> mat24d:
    """wave_push without its damping exponential."""
    rho2 = wp.cw_mul(dx, dx) + wp.cw_mul(dy, dy)
    b = lanes.bessel_pair4(lanes.sqrt4(rho2), q.bessel, q.inv_delta, q.x_table)
    f = b[1] + wp.cw_mul(a + a, b[0])
    return _rows(wp.cw_mul(f, dx), wp.cw_mul(f, dy))


@wp.func
def push_no_bessel(dx: wp.vec4d, dy: wp.vec4d, a: wp.vec4d, q: HistoryQuadrature) -> mat24d:
    """... and without the Bessel pair (the square root kept)."""
    rho2 = wp.cw_mul(dx, dx) + wp.cw_mul(dy, dy)
    f = lanes.sqrt4(rho2) + a + a
    return _rows(wp.cw_mul(f, dx), wp.cw_mul(f, dy))


@wp.func
def push_no_sqrt(dx: wp.vec4d, dy: wp.vec4d, a: wp.vec4d, q: HistoryQuadrature) -> mat24d:
    """... and without the square root."""
    f = wp.cw_mul(dx, dx) + wp.cw_mul(dy, dy) + a + a
    return _rows(wp.cw_mul(f, dx), wp.cw_mul(f, dy))


@wp.func
def push_read_only(dx: wp.vec4d, dy: wp.vec4d, a: wp.vec4d, q: HistoryQuadrature) -> mat24d:
    """... and without the term: the separations themselves (the ring is still read)."""
    return _rows(dx, dy)


@wp.func
def push_loop_only(dx: wp.vec4d, dy: wp.vec4d, a: wp.vec4d, q: HistoryQuadrature) -> mat24d:
    """... and without using the ring: the damping lanes (loop, weights and lag blocks remain)."""
    return _rows(a, a)


def _probe(summed):
    """A kernel calling ``summed`` for every (trajectory, droplet) at steps step, step - 1, ...,
    step - repeats + 1 (each step's lag-0 slot holds that step's positions)."""
    def body(pos: wp.array2d(dtype=wp.vec2d), hist: wp.array3d(dtype=wp.vec2d), step: int,
             q: HistoryQuadrature, repeats: int, out: wp.array2d(dtype=wp.vec2d)):
        b, i = wp.tid()
        acc = wp.vec2d(wp.float64(0.0), wp.float64(0.0))
        for k in range(repeats):
            # each call sums as at an earlier step (the ring holds those pasts), so the calls
            # differ (nothing can be hoisted) and walk through the residues as a run does
            acc += summed(b, i, pos[b, i], hist, step - k, q)
        out[b, i] = acc

    return wp.Kernel(body, key=f"probe_{summed.key}")


#: The variants in stripping order, each a kernel (pos, hist, step, q, repeats, out).
VARIANTS = {
    "full": _probe(walker.history_force),
    "no_exp": _probe(walker.history_sum(push_no_exp)),
    "no_bessel": _probe(walker.history_sum(push_no_bessel)),
    "no_sqrt": _probe(walker.history_sum(push_no_sqrt)),
    "read_only": _probe(walker.history_sum(push_read_only)),
    "loop_only": _probe(walker.history_sum(push_loop_only)),
}
