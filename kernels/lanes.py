"""Warp device code: four lags at a time in the four lanes of a vec4d (the history term's
arithmetic, kernels/walker.py). Written lane by lane, LLVM packs the lanes into SIMD registers
(vsqrtpd, vfmadd...pd) where the data allow. Functions of arrays and scalars only.
"""

import warp as wp

from hom.kernels.bessel import bessel_j0_j1x

#: Lags per call of a history term: the lanes of a vec4d.
LANES = 4
#: One row of the Bessel table: cubic coefficients of J0 and of J1(x)/x on one interval, the two
#: functions' coefficients of each power side by side (J0's t^0, J1/x's t^0, J0's t^1, ...).
vec8d = wp.types.vector(length=8, dtype=wp.float64)
#: Four lags of a two-component quantity: rows x and y (or J0 and J1/x), lanes the lags.
mat24d = wp.types.matrix(shape=(2, 4), dtype=wp.float64)
#: Beyond this argument exp_neg4 returns 0 (exp(-40) = 4e-18: below every tolerance of the sum).
EXP_CUT = 40.0
#: Nodes per unit of exp_neg4's table exp(-n / EXP_PER_UNIT).
EXP_PER_UNIT = 64
_EXP_CUT = wp.constant(wp.float64(EXP_CUT))
_EXP_PER_UNIT = wp.constant(wp.float64(EXP_PER_UNIT))
_EXP_SPACING = wp.constant(wp.float64(1.0 / EXP_PER_UNIT))
# 1/k! as float64 constants (an expression such as 1.0 / 6.0 inside a kernel is float32)
_F3 = wp.constant(wp.float64(1.0 / 6.0))
_F4 = wp.constant(wp.float64(1.0 / 24.0))
_F5 = wp.constant(wp.float64(1.0 / 120.0))
_F6 = wp.constant(wp.float64(1.0 / 720.0))
_F7 = wp.constant(wp.float64(1.0 / 5040.0))
_F8 = wp.constant(wp.float64(1.0 / 40320.0))


@wp.func
def lesser(a: wp.float64, b: wp.float64) -> wp.float64:
    """min(a, b) for numbers that are not NaN (one instruction; wp.min also orders NaNs)."""
    return wp.where(a < b, a, b)


@wp.func
def all_below(x: wp.vec4d, c: wp.float64) -> bool:
    """Every lane of x below c (a NaN lane is not). LLVM packs the four compares into one vector
    compare and a mask test; the maximum over the lanes it replaced took three shuffles, on the
    one port that does them, which the term's gathers keep busy (README "Performance")."""
    return x[0] < c and x[1] < c and x[2] < c and x[3] < c


@wp.func
def sqrt4(x: wp.vec4d) -> wp.vec4d:
    return wp.vec4d(wp.sqrt(x[0]), wp.sqrt(x[1]), wp.sqrt(x[2]), wp.sqrt(x[3]))


@wp.func
def floor4(u: wp.vec4d) -> wp.vec4d:
    return wp.vec4d(wp.floor(u[0]), wp.floor(u[1]), wp.floor(u[2]), wp.floor(u[3]))


@wp.func
def horner_pair(t: wp.float64, c: vec8d) -> wp.vec2d:
    """(J0, J1/x) from one row of the Bessel table at fraction t: both cubics at once, the pairs
    of coefficients of each power read side by side (one 16-byte load each, no shuffles)."""
    r = wp.vec2d(c[6], c[7])
    r = wp.vec2d(c[4], c[5]) + t * r
    r = wp.vec2d(c[2], c[3]) + t * r
    return wp.vec2d(c[0], c[1]) + t * r


@wp.func
def exp_neg4(x: wp.vec4d, table: wp.array(dtype=wp.float64)) -> wp.vec4d:
    """Lane by lane exp(-x), x >= 0, without a library call. Where all four x < 1/8 (most of a
    droplet's own lags: x = alpha_hat rho^2 / (z + eps) ~ alpha_hat V^2 z), the degree-8 Taylor
    polynomial (relative error < 4e-14); else exp(-n / EXP_PER_UNIT) from ``q.exp_table`` times
    the degree-5 Taylor polynomial of exp(-r), r = x - n / EXP_PER_UNIT in [0, 1/64) (< 3e-14),
    and 0 for x >= EXP_CUT, where exp(-x) < 5e-18."""
    one = wp.vec4d(wp.float64(1.0))
    if all_below(x, wp.float64(0.125)):
        p = wp.vec4d(_F8)
        p = wp.vec4d(_F7) - wp.cw_mul(x, p)
        p = wp.vec4d(_F6) - wp.cw_mul(x, p)
        p = wp.vec4d(_F5) - wp.cw_mul(x, p)
        p = wp.vec4d(_F4) - wp.cw_mul(x, p)
        p = wp.vec4d(_F3) - wp.cw_mul(x, p)
        p = wp.vec4d(wp.float64(0.5)) - wp.cw_mul(x, p)
        p = one - wp.cw_mul(x, p)
        return one - wp.cw_mul(x, p)
    u = wp.vec4d(lesser(x[0], _EXP_CUT), lesser(x[1], _EXP_CUT), lesser(x[2], _EXP_CUT),
                 lesser(x[3], _EXP_CUT)) * _EXP_PER_UNIT
    n = floor4(u)
    r = (u - n) * _EXP_SPACING
    p = wp.vec4d(_F5)
    p = wp.vec4d(_F4) - wp.cw_mul(r, p)
    p = wp.vec4d(_F3) - wp.cw_mul(r, p)
    p = wp.vec4d(wp.float64(0.5)) - wp.cw_mul(r, p)
    p = one - wp.cw_mul(r, p)
    p = one - wp.cw_mul(r, p)
    t = table
    zero = wp.float64(0.0)
    return wp.vec4d(wp.where(x[0] < _EXP_CUT, t[int(n[0])] * p[0], zero),
                    wp.where(x[1] < _EXP_CUT, t[int(n[1])] * p[1], zero),
                    wp.where(x[2] < _EXP_CUT, t[int(n[2])] * p[2], zero),
                    wp.where(x[3] < _EXP_CUT, t[int(n[3])] * p[3], zero))


@wp.func
def bessel_pair4(x: wp.vec4d, table: wp.array(dtype=vec8d), inv_delta: wp.float64, x_table: wp.float64) -> mat24d:
    """Lane by lane (J0(x), J1(x)/x), rows 0 and 1, x >= 0: from the cubic of the interval
    holding x when all four lanes lie below x_table (table[k]: the cubics on x = (k + t) /
    inv_delta, t in [0, 1), t^0 first, J0's and J1/x's coefficient of each power side by side),
    else exact (hom.kernels.bessel)."""
    if all_below(x, x_table):
        u = x * inv_delta
        k = floor4(u)
        t = u - k
        b0 = horner_pair(t[0], table[int(k[0])])
        b1 = horner_pair(t[1], table[int(k[1])])
        b2 = horner_pair(t[2], table[int(k[2])])
        b3 = horner_pair(t[3], table[int(k[3])])
        return mat24d(b0[0], b1[0], b2[0], b3[0], b0[1], b1[1], b2[1], b3[1])
    b0 = bessel_j0_j1x(x[0])
    b1 = bessel_j0_j1x(x[1])
    b2 = bessel_j0_j1x(x[2])
    b3 = bessel_j0_j1x(x[3])
    return mat24d(b0[0], b1[0], b2[0], b3[0], b0[1], b1[1], b2[1], b3[1])
