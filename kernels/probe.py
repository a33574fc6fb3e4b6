"""Warp device code for the per-term cost breakdown of the history sum (``hom bench --breakdown``).

Each variant strips one more piece of the wave push (:func:`hom.kernels.quadrature.push_factor`
summed by :func:`hom.kernels.sums.history_sum`), in this order: the damping exponential, the
Bessel pair, the square root, the term itself (leaving the ring read and the weighted sum of
the separations), the ring read (leaving the loop over the lag blocks and their weights). The
differences between consecutive variants are what each piece costs inside the real summation
loop. Kernels only.
"""

import warp as wp

from hom.kernels import sums, walker
from hom.kernels.quadrature import HistoryQuadrature, push_radial

wp.set_module_options(walker.MODULE_OPTIONS)


@wp.func
def push_no_exp(rho: wp.vec4d, rho2: wp.vec4d, a: wp.vec4d, q: HistoryQuadrature) -> wp.vec4d:
    """push_factor without its damping exponential."""
    return push_radial(rho, a, q)


@wp.func
def push_no_bessel(rho: wp.vec4d, rho2: wp.vec4d, a: wp.vec4d, q: HistoryQuadrature) -> wp.vec4d:
    """... and without the Bessel pair (the square root kept)."""
    return rho + a + a


@wp.func
def unrooted(rho2: wp.vec4d) -> wp.vec4d:
    """rho^2 itself in place of rho: the sum without its square roots."""
    return rho2


@wp.func
def push_unit(rho: wp.vec4d, rho2: wp.vec4d, a: wp.vec4d, q: HistoryQuadrature) -> wp.vec4d:
    """1: the weighted sum of the separations themselves (the ring is still read)."""
    return wp.vec4d(wp.float64(1.0))


@wp.func
def push_damping(rho: wp.vec4d, rho2: wp.vec4d, a: wp.vec4d, q: HistoryQuadrature) -> wp.vec4d:
    """The damping lanes, summed without separations: the ring is not read (loop, weights and
    lag blocks remain)."""
    return a


def _probe(name, summed):
    """Kernel ``probe_<name>`` calling ``summed`` for every (trajectory, droplet) at steps step,
    step - 1, ..., step - repeats + 1 (each step's lag-0 slot holds that step's positions)."""
    def body(pos: wp.array2d(dtype=wp.vec2d), hist: wp.array3d(dtype=wp.vec2d), step: int,
             q: HistoryQuadrature, repeats: int, out: wp.array2d(dtype=wp.vec2d)):
        b, i = wp.tid()
        acc = wp.vec2d(wp.float64(0.0), wp.float64(0.0))
        for k in range(repeats):
            # each call sums as at an earlier step (the ring holds those pasts), so the calls
            # differ (nothing can be hoisted) and walk through the residues as a run does
            acc += summed(b, i, pos[b, i], hist, step - k, q)
        out[b, i] = acc

    return wp.Kernel(body, key=f"probe_{name}")


#: The variants in stripping order, each a kernel (pos, hist, step, q, repeats, out).
VARIANTS = {name: _probe(name, summed) for name, summed in {
    "full": sums.history_force,
    "no_exp": sums.history_sum(push_no_exp),
    "no_bessel": sums.history_sum(push_no_bessel),
    "no_sqrt": sums.history_sum(push_no_bessel, root=unrooted),
    "read_only": sums.history_sum(push_unit, root=unrooted),
    "loop_only": sums.history_sum(push_damping, gradient=False, root=unrooted),
}.items()}
