# The per-term breakdown of the kernel before the per-term work (a225cdf), as quoted in README
# "Performance". To reproduce: git worktree add /tmp/old a225cdf; copy this file to
# /tmp/old/kernels/probe.py; there, build hom.engine.Ensemble at hom.bench._launch(64), advance 160
# steps, and launch each probe_* kernel (dim (64, 2); inputs pos, hist, step, ens._quadrature, 20,
# out), interleaved, 5 times; ns/term = median wall / (64 x 4 x plan.terms_per_source x 20).

"""Warp device code for the per-term cost breakdown of the history sum (``hom bench --breakdown``).

Each variant strips one more piece of :func:`hom.kernels.walker.wave_push`, in this order:
the damping exponential, the Bessel pair, the square root, the term itself (leaving the ring
read), the ring read (leaving the loop and its weights). The differences between consecutive
variants are what each piece costs inside the real summation loop. Kernels only.
"""

import warp as wp

from hom.kernels import walker

wp.set_module_options({"enable_backward": False,
                       "cpu_compiler_flags": (wp.config.cpu_compiler_flags or "-march=native") + " -ffp-contract=fast"})


@wp.func
def push_no_exp(d: wp.vec2d, a: wp.float64, q: walker.HistoryQuadrature) -> wp.vec2d:
    """wave_push without its damping exponential."""
    rho2 = wp.dot(d, d)
    b = walker._bessel(wp.sqrt(rho2), q)
    return d * (b[1] + wp.float64(2.0) * a * b[0])


@wp.func
def push_no_bessel(d: wp.vec2d, a: wp.float64, q: walker.HistoryQuadrature) -> wp.vec2d:
    """... and without the Bessel pair (the square root kept)."""
    rho2 = wp.dot(d, d)
    rho = wp.sqrt(rho2)
    return d * (rho + wp.float64(2.0) * a)


@wp.func
def push_no_sqrt(d: wp.vec2d, a: wp.float64, q: walker.HistoryQuadrature) -> wp.vec2d:
    """... and without the square root."""
    rho2 = wp.dot(d, d)
    return d * (rho2 + wp.float64(2.0) * a)


@wp.func
def push_read_only(d: wp.vec2d, a: wp.float64, q: walker.HistoryQuadrature) -> wp.vec2d:
    """... and without the term: the separation itself (the ring is still read)."""
    return d


@wp.func
def push_loop_only(d: wp.vec2d, a: wp.float64, q: walker.HistoryQuadrature) -> wp.vec2d:
    """... and without using the ring: a constant (the loop, weights and index work remain)."""
    return wp.vec2d(a, a)


sum_full = walker.history_sum(walker.wave_push)
sum_no_exp = walker.history_sum(push_no_exp)
sum_no_bessel = walker.history_sum(push_no_bessel)
sum_no_sqrt = walker.history_sum(push_no_sqrt)
sum_read_only = walker.history_sum(push_read_only)
sum_loop_only = walker.history_sum(push_loop_only)


def _probe(summed):
    def body(pos: wp.array2d(dtype=wp.vec2d), hist: wp.array3d(dtype=wp.vec2d), step: int,
             q: walker.HistoryQuadrature, repeats: int, out: wp.array2d(dtype=wp.vec2d)):
        b, i = wp.tid()
        acc = wp.vec2d(wp.float64(0.0), wp.float64(0.0))
        for k in range(repeats):
            # a shift of 1e-12 per repeat keeps the calls distinct (nothing can be hoisted)
            r = pos[b, i] + wp.vec2d(wp.float64(1e-12) * wp.float64(float(k)), wp.float64(0.0))
            acc += summed(b, i, r, pos, hist, step, q)
        out[b, i] = acc

    return wp.Kernel(body, key=f"probe_{summed.key}")


probe_full = _probe(sum_full)
probe_no_exp = _probe(sum_no_exp)
probe_no_bessel = _probe(sum_no_bessel)
probe_no_sqrt = _probe(sum_no_sqrt)
probe_read_only = _probe(sum_read_only)
probe_loop_only = _probe(sum_loop_only)
