"""Warp device code: the history sum's node table (HistoryQuadrature) and one block of its
terms, four nodes at a time in the lanes of a vec4d: each node's source position (a stored
step, or interpolated from four), the wave push and its slope, and the height. Functions only;
the sums over the blocks are in hom.kernels.sums, the kernels in hom.kernels.walker.
"""

import warp as wp

from hom.kernels.lanes import EXP_CUT, all_below, bessel_pair4, exp_neg4, mat24d, sqrt4, vec8d

@wp.struct
class HistoryQuadrature:
    """How the history integral is summed (hom.lagrule.NodeTable) and the wave's damping.

    The nodes depend on the step only through step % period (period 1 for the default rule:
    the same nodes at every step), laid out once per residue, four nodes to a block: residue r
    has blocks[r] blocks, the first near[r] of them its near nodes (stencils that read lag 0),
    block g at index r * width + g holding, lane by lane, weight (quadrature weight x exp(-z)
    [T_F M_e]; 0 in the padding), damp = alpha_hat / (z + 1/M_e) and base (the first lag of
    the node's stencil [steps]). A node's source position is sum_s coef[stencil g + s] lane x
    position at lag base + s, s < stencil (stencil 1: the stored step itself). Everything shared
    by all trajectories at a lag is computed once, on the host.
    exp_table[n] = exp(-n / EXP_PER_UNIT) (exp_neg4). bessel[k][2m], bessel[k][2m + 1]: the
    coefficients of t^m of the cubics of J0 and J1/x on x = (k + t) / inv_delta, t in [0, 1)
    (one 64-byte row per interval; hom.numerics.bessel_cubics), used where all four lanes are
    below x_table (x_table = 0: the exact Bessel functions everywhere);
    coupling[i, j]: the weight of droplet j's wave in the force on droplet i relative to i's own,
    phase_i phase_j beta_ij / beta_ii (bounce signs, docs/model.md section 5.5; unequal droplets,
    section 1.1); source_weight[j]: the weight of droplet j's wave in the height, phase_j
    beta_0j / beta_00 (1 for droplet 1 in phase). dt [T_F M_e].
    """

    period: int
    width: int
    stencil: int
    blocks: wp.array(dtype=int)
    near: wp.array(dtype=int)
    weight: wp.array(dtype=wp.vec4d)
    damp: wp.array(dtype=wp.vec4d)
    base: wp.array(dtype=wp.vec4i)
    coef: wp.array(dtype=wp.vec4d)
    dt: wp.float64
    exp_table: wp.array(dtype=wp.float64)
    bessel: wp.array(dtype=vec8d)
    inv_delta: wp.float64
    x_table: wp.float64
    coupling: wp.array2d(dtype=wp.float64)
    source_weight: wp.array(dtype=wp.float64)


#: Which blocks of a residue a history sum covers.
ALL, NEAR, FAR = 0, 1, 2
_EXP_CUT = wp.constant(wp.float64(EXP_CUT))


@wp.func
def push_radial(rho: wp.vec4d, a: wp.vec4d, q: HistoryQuadrature) -> wp.vec4d:
    """J1(rho)/rho + 2 a J0(rho), four lags at once: push_factor before its damping exponential."""
    b = bessel_pair4(rho, q.bessel, q.inv_delta, q.x_table)
    return b[1] + wp.cw_mul(a + a, b[0])


@wp.func
def push_factor(rho: wp.vec4d, rho2: wp.vec4d, a: wp.vec4d, q: HistoryQuadrature) -> wp.vec4d:
    """Four lags at once (lanes), at separations d = r - p of length rho (rho2 = rho^2; a =
    alpha_hat / (z + eps)): the factor f with -grad_r of J0(|r - p|) exp(-a |r - p|^2) = f d,

    f = (J1(rho)/rho + 2 a J0(rho)) * exp(-a rho^2): regular at rho = 0, where d = 0 (so a
    droplet's own term at lag 0 is exactly 0). With alpha_hat = 0, a = 0 and f = J1(rho)/rho
    exactly (exp_neg4(0) = 1).
    """
    return wp.cw_mul(push_radial(rho, a, q), exp_neg4(wp.cw_mul(a, rho2), q.exp_table))


@wp.func
def height_factor(rho: wp.vec4d, rho2: wp.vec4d, a: wp.vec4d, q: HistoryQuadrature) -> wp.vec4d:
    """The wave J0(rho) exp(-a rho^2) itself, four lags at once."""
    j0 = bessel_pair4(rho, q.bessel, q.inv_delta, q.x_table)[0]
    return wp.cw_mul(j0, exp_neg4(wp.cw_mul(a, rho2), q.exp_table))


@wp.func
def stencil_point(ring: wp.array(dtype=wp.vec2d), slot: int, c0: wp.float64, c1: wp.float64, c2: wp.float64,
                  c3: wp.float64) -> wp.vec2d:
    """c0 p(slot) + c1 p(slot - 1) + c2 p(slot - 2) + c3 p(slot - 3): a node's position from the
    four stored steps of its stencil in one droplet's ring, slot being the slot of its first lag
    (a negative slot counts from the end of the ring: Warp's array indexing)."""
    return (c0 * ring[slot] + c1 * ring[slot - 1]) + (c2 * ring[slot - 2] + c3 * ring[slot - 3])


def node_positions(stencil: int):
    """A @wp.func: droplet j's positions at the four nodes of block g (rows x and y), for node
    tables of ``stencil`` 1 (each node a stored step) or 4 (interpolated). Slot now - base is
    the slot of the node's first lag (step - base)."""

    @wp.func
    def positions(hist: wp.array3d(dtype=wp.vec2d), b: int, j: int, now: int, g: int, q: HistoryQuadrature) -> mat24d:
        slots = wp.vec4i(now) - q.base[g]
        # droplet j's ring as a view: each read then indexes (and folds) one axis, not three
        ring = hist[b, j]
        if wp.static(stencil == 1):
            p0 = ring[slots[0]]
            p1 = ring[slots[1]]
            p2 = ring[slots[2]]
            p3 = ring[slots[3]]
        else:
            k = g * 4
            c0 = q.coef[k]
            c1 = q.coef[k + 1]
            c2 = q.coef[k + 2]
            c3 = q.coef[k + 3]
            p0 = stencil_point(ring, slots[0], c0[0], c1[0], c2[0], c3[0])
            p1 = stencil_point(ring, slots[1], c0[1], c1[1], c2[1], c3[1])
            p2 = stencil_point(ring, slots[2], c0[2], c1[2], c2[2], c3[2])
            p3 = stencil_point(ring, slots[3], c0[3], c1[3], c2[3], c3[3])
        return mat24d(p0[0], p1[0], p2[0], p3[0], p0[1], p1[1], p2[1], p3[1])

    return positions


@wp.func
def offsets4(r: wp.vec2d, p: mat24d) -> mat24d:
    """r - p lane by lane (rows x and y)."""
    return mat24d(r[0] - p[0, 0], r[0] - p[0, 1], r[0] - p[0, 2], r[0] - p[0, 3],
                  r[1] - p[1, 0], r[1] - p[1, 1], r[1] - p[1, 2], r[1] - p[1, 3])


def separations(stencil: int):
    """A @wp.func: r - (droplet j's positions at the four nodes of block g), rows x and y
    (node_positions)."""
    positions = node_positions(stencil)

    @wp.func
    def separated(r: wp.vec2d, hist: wp.array3d(dtype=wp.vec2d), b: int, j: int, now: int, g: int,
                  q: HistoryQuadrature) -> mat24d:
        return offsets4(r, positions(hist, b, j, now, g, q))

    return separated


separations1 = separations(1)
separations4 = separations(4)


@wp.func
def squares4(d: mat24d) -> wp.vec4d:
    """|d|^2 lane by lane (rows x and y)."""
    return wp.cw_mul(d[0], d[0]) + wp.cw_mul(d[1], d[1])


@wp.func
def all_damped(a: wp.vec4d, rho2: wp.vec4d) -> bool:
    """Every lane's damping exponent a rho^2 at or beyond EXP_CUT, where exp_neg4 gives exactly
    0: the block adds exactly nothing."""
    return not all_below(wp.cw_mul(a, rho2), _EXP_CUT)


@wp.func
def lane_sum(sx: wp.vec4d, sy: wp.vec4d) -> wp.vec2d:
    """(sum of sx's lanes, sum of sy's lanes), pairwise."""
    return wp.vec2d((sx[0] + sx[1]) + (sx[2] + sx[3]), (sy[0] + sy[1]) + (sy[2] + sy[3]))


@wp.func
def lanes_total(v: wp.vec4d) -> wp.float64:
    return (v[0] + v[1]) + (v[2] + v[3])


@wp.func
def source_sign(q: HistoryQuadrature, i: int, j: int) -> wp.float64:
    """Weight with which droplet j's wave acts on droplet i (on a point that is no droplet: i < 0)."""
    if i >= 0:
        return q.coupling[i, j]
    return q.source_weight[j]


@wp.func
def block_range(q: HistoryQuadrature, step: int, part: int) -> wp.vec2i:
    """[first, last) blocks of the residue of ``step`` that a sum over ``part`` reads."""
    res = step % q.period
    row = res * q.width
    if part == NEAR:
        return wp.vec2i(row, row + q.near[res])
    if part == FAR:
        return wp.vec2i(row + q.near[res], row + q.blocks[res])
    return wp.vec2i(row, row + q.blocks[res])


