"""Warp device code: the history sums over a residue's blocks of nodes (hom.kernels.quadrature)
for one droplet (history_sum: the push or the height, over all, the near or the far nodes) and
for both droplets of a pair at once (pair_push, far_jacobian: each source's node positions
interpolated once for both receivers, the far sum with its Jacobian). Functions only.
"""

import warp as wp

from hom.kernels.lanes import bessel_pair4, exp_neg4, mat24d, sqrt4
from hom.kernels.quadrature import (ALL, FAR, NEAR, HistoryQuadrature, all_damped, block_range, height_factor,
                                    lane_sum, lanes_total, node_positions, offsets4, push_factor, separations1,
                                    separations4, source_sign, squares4)

def history_sum(factor, *, gradient: bool = True, root=sqrt4, part: int = ALL):
    """A @wp.func summing, over every droplet's past, ``factor(rho, rho2, a, q)`` (push_factor or
    height_factor, four nodes per call) times the separation d = r - p (``gradient``: the wave
    push) or alone (the height), rho = root(rho2) = |d|, over the residue's blocks of ``part``
    (ALL, NEAR or FAR): one compiled function per term and stencil, so no runtime switch sits
    in the inner loop (``root`` is there for hom.kernels.probe)."""

    def over(separated):
        @wp.func
        def block(r: wp.vec2d, hist: wp.array3d(dtype=wp.vec2d), b: int, j: int, now: int, g: int,
                  q: HistoryQuadrature):
            """One block of droplet j's past at r: the separations d (rows x and y), |d|^2 and
            root(|d|^2), four nodes at once."""
            d = separated(r, hist, b, j, now, g, q)
            rho2 = squares4(d)
            return d, rho2, root(rho2)

        @wp.func
        def summed(b: int, i: int, r: wp.vec2d, hist: wp.array3d(dtype=wp.vec2d), step: int,
                   q: HistoryQuadrature) -> wp.vec2d:
            cap = hist.shape[2]
            n_drop = hist.shape[1]
            blocks = block_range(q, step, part)
            first = blocks[0]
            last = blocks[1]
            now = step % cap
            total = wp.vec2d(wp.float64(0.0), wp.float64(0.0))
            if last <= first:
                return total
            zero4 = wp.vec4d(wp.float64(0.0))
            # sources two at a time: one pass over the nodes serves both (weights, damping and
            # stencils are the same, and eight independent lanes keep the core busy); each keeps
            # its own sums, added in source order. An odd last source pairs with itself, its
            # twin dropped.
            for j0 in range(0, n_drop, 2):
                j1 = wp.min(j0 + 1, n_drop - 1)
                sx0 = zero4
                sy0 = zero4
                sx1 = zero4
                sy1 = zero4
                d0, s0, rho0 = block(r, hist, b, j0, now, first, q)
                d1, s1, rho1 = block(r, hist, b, j1, now, first, q)
                for g in range(first, last):
                    # the next block's separations and square roots, a block ahead of their use:
                    # the square root's latency then overlaps this block's work instead of
                    # stalling it (the last block is read twice, the second time for nothing)
                    g_next = wp.min(g + 1, last - 1)
                    n0, ns0, nr0 = block(r, hist, b, j0, now, g_next, q)
                    n1, ns1, nr1 = block(r, hist, b, j1, now, g_next, q)
                    a = q.damp[g]
                    w = q.weight[g]
                    f0 = factor(rho0, s0, a, q)
                    f1 = factor(rho1, s1, a, q)
                    if wp.static(gradient):
                        sx0 += wp.cw_mul(w, wp.cw_mul(f0, d0[0]))
                        sy0 += wp.cw_mul(w, wp.cw_mul(f0, d0[1]))
                        sx1 += wp.cw_mul(w, wp.cw_mul(f1, d1[0]))
                        sy1 += wp.cw_mul(w, wp.cw_mul(f1, d1[1]))
                    else:
                        sx0 += wp.cw_mul(w, f0)
                        sx1 += wp.cw_mul(w, f1)
                    d0 = n0
                    d1 = n1
                    s0 = ns0
                    s1 = ns1
                    rho0 = nr0
                    rho1 = nr1
                total += source_sign(q, i, j0) * lane_sum(sx0, sy0)
                if j1 != j0:
                    total += source_sign(q, i, j1) * lane_sum(sx1, sy1)
            return total

        return summed

    stepped = over(separations1)
    interpolated = over(separations4)

    @wp.func
    def summed(b: int, i: int, r: wp.vec2d, hist: wp.array3d(dtype=wp.vec2d), step: int,
               q: HistoryQuadrature) -> wp.vec2d:
        """Sum over all droplets' pasts of the term at r for droplet i (i = -1: a point that is
        no droplet), at absolute step ``step``.

        Lag 0 is slot step % cap, where the caller has put the droplets' evaluation positions
        (that slot held step - cap, beyond every lag); lag l >= 1 is slot (step - l) % cap
        (``step`` >= cap). The nodes are those of residue step % q.period, four per block (see
        HistoryQuadrature); each lane keeps its own partial sum. Each source droplet's sum enters
        with the weight q.coupling[i, j] (q.source_weight[j] for a point that is no droplet).
        Returns the summed term (gradient: the force / beta; else: h in x).
        """
        if q.stencil == 1:
            return stepped(b, i, r, hist, step, q)
        return interpolated(b, i, r, hist, step, q)

    return summed


@wp.func
def curve1(j0: wp.float64, j1x: wp.float64, x2: wp.float64) -> wp.float64:
    """(J0 - 2 J1x) / x^2 for one lane: its series below x^2 = 1/100 (curvature4)."""
    small = x2 < wp.float64(0.01)
    series = wp.float64(-0.125) + x2 * (wp.float64(1.0 / 96.0) - x2 * wp.float64(1.0 / 3072.0))
    return wp.where(small, series, (j0 - wp.float64(2.0) * j1x) / wp.where(small, wp.float64(1.0), x2))


@wp.func
def curvature4(j0: wp.vec4d, j1x: wp.vec4d, rho2: wp.vec4d) -> wp.vec4d:
    """(J0 - 2 J1x) / rho^2 lane by lane; below rho^2 = 1/100 its series -1/8 + rho^2/96 -
    rho^4/3072, where the difference would cancel."""
    return wp.vec4d(curve1(j0[0], j1x[0], rho2[0]), curve1(j0[1], j1x[1], rho2[1]),
                    curve1(j0[2], j1x[2], rho2[2]), curve1(j0[3], j1x[3], rho2[3]))


@wp.func
def slope_term(d: mat24d, a: wp.vec4d, w: wp.vec4d, q: HistoryQuadrature):
    """Four nodes' weighted push w f d and its Jacobian's lanes w (f I + g d d^T) (push_slope):
    (sx, sy, jxx, jxy, jyy), or zeros where the damping makes every lane exactly 0."""
    rho2 = squares4(d)
    zero4 = wp.vec4d(wp.float64(0.0))
    if all_damped(a, rho2):
        return zero4, zero4, zero4, zero4, zero4
    bp = bessel_pair4(sqrt4(rho2), q.bessel, q.inv_delta, q.x_table)
    e = exp_neg4(wp.cw_mul(a, rho2), q.exp_table)
    we = wp.cw_mul(w, e)
    wf = wp.cw_mul(we, bp[1] + wp.cw_mul(a + a, bp[0]))
    four_a = a * wp.float64(4.0)
    wg = wp.cw_mul(we, curvature4(bp[0], bp[1], rho2) - wp.cw_mul(four_a, bp[1] + wp.cw_mul(a, bp[0])))
    gx = wp.cw_mul(wg, d[0])
    gy = wp.cw_mul(wg, d[1])
    return (wp.cw_mul(wf, d[0]), wp.cw_mul(wf, d[1]), wf + wp.cw_mul(gx, d[0]), wp.cw_mul(gx, d[1]),
            wf + wp.cw_mul(gy, d[1]))


@wp.func
def add_slope(x: wp.vec4d, y: wp.vec4d, xx: wp.vec4d, xy: wp.vec4d, yy: wp.vec4d, d: mat24d, a: wp.vec4d,
              w: wp.vec4d, q: HistoryQuadrature):
    """A receiver's five lane sums with one source block's slope_term added."""
    u, v, uu, uv, vv = slope_term(d, a, w, q)
    return x + u, y + v, xx + uu, xy + uv, yy + vv


def far_jacobian(stencil: int):
    """A @wp.func: the far nodes' push on droplets 0 and 1 of a pair at r0, r1 and its Jacobians
    with respect to their positions, at absolute step ``step``: (push0, push1, jac0, jac1). One
    pass over the nodes: each source's node positions are interpolated once and serve both
    receivers; each receiver keeps five lane sums (x, y and the Jacobian's xx, xy, yy), its
    sources' terms entering with their coupling, so the sums stay in registers."""
    positions = node_positions(stencil)

    @wp.func
    def pair(b: int, r0: wp.vec2d, r1: wp.vec2d, hist: wp.array3d(dtype=wp.vec2d), step: int, q: HistoryQuadrature):
        cap = hist.shape[2]
        blocks = block_range(q, step, FAR)
        now = step % cap
        zero4 = wp.vec4d(wp.float64(0.0))
        k00 = q.coupling[0, 0]
        k01 = q.coupling[0, 1]
        k10 = q.coupling[1, 0]
        k11 = q.coupling[1, 1]
        x0 = zero4
        y0 = zero4
        a0 = zero4
        b0 = zero4
        c0 = zero4
        x1 = zero4
        y1 = zero4
        a1 = zero4
        b1 = zero4
        c1 = zero4
        for g in range(blocks[0], blocks[1]):
            p0 = positions(hist, b, 0, now, g, q)
            p1 = positions(hist, b, 1, now, g, q)
            a = q.damp[g]
            w = q.weight[g]
            x0, y0, a0, b0, c0 = add_slope(x0, y0, a0, b0, c0, offsets4(r0, p0), a, w * k00, q)
            x0, y0, a0, b0, c0 = add_slope(x0, y0, a0, b0, c0, offsets4(r0, p1), a, w * k01, q)
            x1, y1, a1, b1, c1 = add_slope(x1, y1, a1, b1, c1, offsets4(r1, p0), a, w * k10, q)
            x1, y1, a1, b1, c1 = add_slope(x1, y1, a1, b1, c1, offsets4(r1, p1), a, w * k11, q)
        xy0 = lanes_total(b0)
        xy1 = lanes_total(b1)
        jac0 = wp.mat22d(lanes_total(a0), xy0, xy0, lanes_total(c0))
        jac1 = wp.mat22d(lanes_total(a1), xy1, xy1, lanes_total(c1))
        return lane_sum(x0, y0), lane_sum(x1, y1), jac0, jac1

    return pair


def pair_push(part: int):
    """A function of the stencil making a @wp.func: the push of the nodes of ``part`` (NEAR or
    ALL) on droplets 0 and 1 of a pair at r0, r1 at absolute step ``step``: (push0, push1), each
    source's node positions interpolated once for both, its terms entering each receiver's lane
    sums with their coupling."""

    def variant(stencil: int):
        positions = node_positions(stencil)

        @wp.func
        def term(r: wp.vec2d, p: mat24d, a: wp.vec4d, w: wp.vec4d, q: HistoryQuadrature) -> mat24d:
            d = offsets4(r, p)
            rho2 = squares4(d)
            f = wp.cw_mul(w, push_factor(sqrt4(rho2), rho2, a, q))
            return mat24d(f[0] * d[0, 0], f[1] * d[0, 1], f[2] * d[0, 2], f[3] * d[0, 3],
                          f[0] * d[1, 0], f[1] * d[1, 1], f[2] * d[1, 2], f[3] * d[1, 3])

        @wp.func
        def pair(b: int, r0: wp.vec2d, r1: wp.vec2d, hist: wp.array3d(dtype=wp.vec2d), step: int,
                 q: HistoryQuadrature):
            cap = hist.shape[2]
            blocks = block_range(q, step, part)
            now = step % cap
            s0 = mat24d()
            s1 = mat24d()
            for g in range(blocks[0], blocks[1]):
                p0 = positions(hist, b, 0, now, g, q)
                p1 = positions(hist, b, 1, now, g, q)
                a = q.damp[g]
                w = q.weight[g]
                s0 += term(r0, p0, a, w * q.coupling[0, 0], q) + term(r0, p1, a, w * q.coupling[0, 1], q)
                s1 += term(r1, p0, a, w * q.coupling[1, 0], q) + term(r1, p1, a, w * q.coupling[1, 1], q)
            return lane_sum(s0[0], s0[1]), lane_sum(s1[0], s1[1])

        return pair

    return variant


def by_stencil(variant):
    """A @wp.func on (b, r0, r1, hist, step, q) calling ``variant(1)`` or ``variant(4)`` by the
    quadrature's stencil (pair_push, far_jacobian): each compiled once, no switch inside their loops."""
    stepped = variant(1)
    interpolated = variant(4)

    @wp.func
    def dispatched(b: int, r0: wp.vec2d, r1: wp.vec2d, hist: wp.array3d(dtype=wp.vec2d), step: int,
                   q: HistoryQuadrature):
        if q.stencil == 1:
            return stepped(b, r0, r1, hist, step, q)
        return interpolated(b, r0, r1, hist, step, q)

    return dispatched


#: The near nodes' push on the two droplets of a pair, and every node's (pair_push).
history_near_pair = by_stencil(pair_push(NEAR))
history_push_pair = by_stencil(pair_push(ALL))
#: The far nodes' push on the two droplets of a pair and its Jacobians (far_jacobian).
history_far_jacobian = by_stencil(far_jacobian)


#: Sum of the wave push (force / beta) on a droplet, its near and far parts, and the wave height at a point.
history_force = history_sum(push_factor)
history_near = history_sum(push_factor, part=NEAR)
history_height = history_sum(height_factor, gradient=False)


