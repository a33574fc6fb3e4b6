"""Warp device code for the stroboscopic walker model (docs/model.md section 1). Kernels only.

Conventions: float64 throughout; lengths in 1/k_F, time in T_F * M_e.
One thread owns one trajectory and steps all of its droplets, so a launch advances a whole batch
and trajectories never share memory (results do not depend on how a batch is split).

History layout: ``hist[b, j, s % cap]`` is droplet j's position at absolute step s. At the start
of step n the ring holds steps n-1 ... n-cap. The history integral over past lags l (z = l dt) is
an end-corrected (Gregory) trapezoid sum on tiers of growing spacing (hom.quadrature): the newest
lags at every step, older ones on grids of absolute steps divisible by the tier's stride, so the
nodes of a tier never move as time advances. One tier of stride 1 is the brute-force sum. The
nodes and weights repeat with the step modulo the largest stride and are tabulated on the host.
"""

import warp as wp

from hom.kernels import status
from hom.kernels.bessel import bessel_j0_j1x

#: No adjoints are ever taken; a fused multiply-add wherever one fits (as CUDA does by default).
MODULE_OPTIONS = {"enable_backward": False,
                  "cpu_compiler_flags": (wp.config.cpu_compiler_flags or "-march=native") + " -ffp-contract=fast"}
wp.set_module_options(MODULE_OPTIONS)

STATUS_OK = wp.constant(status.OK)
STATUS_DIVERGED = wp.constant(status.DIVERGED)
#: One row of the Bessel table: cubic coefficients of J0 and of J1(x)/x on one interval.
vec8d = wp.types.vector(length=8, dtype=wp.float64)
#: Lags per call of a history term: the lanes of a vec4d.
LANES = 4
#: Four lags of a two-component quantity: rows x and y (or J0 and J1/x), lanes the lags.
mat24d = wp.types.matrix(shape=(2, 4), dtype=wp.float64)
#: Beyond this argument exp_neg4 returns 0 (exp(-40) = 4e-18: below every tolerance of the sum).
EXP_CUT = 40.0
#: Nodes per unit of exp_neg4's table exp(-n / EXP_PER_UNIT).
EXP_PER_UNIT = 64
_EXP_CUT = wp.constant(wp.float64(EXP_CUT))
_EXP_PER_UNIT = wp.constant(wp.float64(EXP_PER_UNIT))
_EXP_SPACING = wp.constant(wp.float64(1.0 / EXP_PER_UNIT))


@wp.struct
class HistoryQuadrature:
    """How the history integral is summed (hom.quadrature.HistoryPlan) and the wave's damping.

    The tiers' nodes and weights depend on the step only through step % period, so they are
    laid out once per residue, four lags to a block (hom.quadrature.HistoryPlan.residue_terms):
    residue r has blocks[r] blocks, block g at index r * width + g holding, lane by lane,
    weight (Gregory weight x spacing x exp(-z) [T_F M_e]; 0 in the padding after the last
    lag), damp = alpha_hat / (z + 1/M_e) and lag [steps]; lag 0 comes first. Everything
    shared by all trajectories at a lag is computed once, on the host.
    exp_table[n] = exp(-n / EXP_PER_UNIT) (exp_neg4). bessel[k][0:4], bessel[k][4:8]: cubic
    coefficients in t of J0 and J1/x on x = (k + t) / inv_delta, t in [0, 1) (one 64-byte row
    per interval), used where all four lanes are below x_table (x_table = 0: the exact Bessel
    functions everywhere);
    coupling[i, j]: the weight of droplet j's wave in the force on droplet i relative to i's own,
    phase_i phase_j beta_ij / beta_ii (bounce signs, docs/model.md section 5.5; unequal droplets,
    section 1.1); source_weight[j]: the weight of droplet j's wave in the height, phase_j
    beta_0j / beta_00 (1 for droplet 1 in phase). dt [T_F M_e].
    """

    period: int
    width: int
    blocks: wp.array(dtype=int)
    weight: wp.array(dtype=wp.vec4d)
    damp: wp.array(dtype=wp.vec4d)
    lag: wp.array(dtype=wp.vec4i)
    dt: wp.float64
    exp_table: wp.array(dtype=wp.float64)
    bessel: wp.array(dtype=vec8d)
    inv_delta: wp.float64
    x_table: wp.float64
    coupling: wp.array2d(dtype=wp.float64)
    source_weight: wp.array(dtype=wp.float64)


# Four lags ride in the four lanes of a vec4d; written lane by lane, LLVM packs them into
# SIMD registers (vsqrtpd, vfmadd...pd) where the data allow.

@wp.func
def lesser(a: wp.float64, b: wp.float64) -> wp.float64:
    """min(a, b) for numbers that are not NaN (one instruction; wp.min also orders NaNs)."""
    return wp.where(a < b, a, b)


@wp.func
def greater(a: wp.float64, b: wp.float64) -> wp.float64:
    """max(a, b) for numbers that are not NaN."""
    return wp.where(a > b, a, b)


@wp.func
def sqrt4(x: wp.vec4d) -> wp.vec4d:
    return wp.vec4d(wp.sqrt(x[0]), wp.sqrt(x[1]), wp.sqrt(x[2]), wp.sqrt(x[3]))


@wp.func
def floor4(u: wp.vec4d) -> wp.vec4d:
    return wp.vec4d(wp.floor(u[0]), wp.floor(u[1]), wp.floor(u[2]), wp.floor(u[3]))


@wp.func
def horner4(t: wp.vec4d, c0: vec8d, c1: vec8d, c2: vec8d, c3: vec8d, o: int) -> wp.vec4d:
    """Lane by lane, the cubic with coefficients c_lane[o .. o + 3] (t^0 first) at t."""
    r = wp.vec4d(c0[o + 3], c1[o + 3], c2[o + 3], c3[o + 3])
    r = wp.vec4d(c0[o + 2], c1[o + 2], c2[o + 2], c3[o + 2]) + wp.cw_mul(t, r)
    r = wp.vec4d(c0[o + 1], c1[o + 1], c2[o + 1], c3[o + 1]) + wp.cw_mul(t, r)
    return wp.vec4d(c0[o], c1[o], c2[o], c3[o]) + wp.cw_mul(t, r)


@wp.func
def exp_neg4(x: wp.vec4d, q: HistoryQuadrature) -> wp.vec4d:
    """Lane by lane exp(-x), x >= 0, without a library call or a branch: exp(-n / EXP_PER_UNIT)
    from ``q.exp_table`` times the degree-5 Taylor polynomial of exp(-r), r = x - n / EXP_PER_UNIT
    in [0, 1/64) (relative error < 3e-14); 0 for x >= EXP_CUT, where exp(-x) < 5e-18."""
    u = wp.vec4d(lesser(x[0], _EXP_CUT), lesser(x[1], _EXP_CUT), lesser(x[2], _EXP_CUT),
                 lesser(x[3], _EXP_CUT)) * _EXP_PER_UNIT
    n = floor4(u)
    r = (u - n) * _EXP_SPACING
    p = wp.vec4d(wp.float64(1.0 / 120.0))
    p = wp.vec4d(wp.float64(1.0 / 24.0)) - wp.cw_mul(r, p)
    p = wp.vec4d(wp.float64(1.0 / 6.0)) - wp.cw_mul(r, p)
    p = wp.vec4d(wp.float64(0.5)) - wp.cw_mul(r, p)
    p = wp.vec4d(wp.float64(1.0)) - wp.cw_mul(r, p)
    p = wp.vec4d(wp.float64(1.0)) - wp.cw_mul(r, p)
    t = q.exp_table
    zero = wp.float64(0.0)
    return wp.vec4d(wp.where(x[0] < _EXP_CUT, t[int(n[0])] * p[0], zero),
                    wp.where(x[1] < _EXP_CUT, t[int(n[1])] * p[1], zero),
                    wp.where(x[2] < _EXP_CUT, t[int(n[2])] * p[2], zero),
                    wp.where(x[3] < _EXP_CUT, t[int(n[3])] * p[3], zero))


@wp.func
def bessel_pair4(x: wp.vec4d, q: HistoryQuadrature) -> mat24d:
    """Lane by lane (J0(x), J1(x)/x), rows 0 and 1, x >= 0: from the cubic of the interval
    holding x when all four lanes lie inside the table, else exact (hom.kernels.bessel)."""
    if greater(greater(x[0], x[1]), greater(x[2], x[3])) < q.x_table:
        u = x * q.inv_delta
        k = floor4(u)
        t = u - k
        c0 = q.bessel[int(k[0])]
        c1 = q.bessel[int(k[1])]
        c2 = q.bessel[int(k[2])]
        c3 = q.bessel[int(k[3])]
        j0 = horner4(t, c0, c1, c2, c3, 0)
        j1x = horner4(t, c0, c1, c2, c3, 4)
        return mat24d(j0[0], j0[1], j0[2], j0[3], j1x[0], j1x[1], j1x[2], j1x[3])
    b0 = bessel_j0_j1x(x[0])
    b1 = bessel_j0_j1x(x[1])
    b2 = bessel_j0_j1x(x[2])
    b3 = bessel_j0_j1x(x[3])
    return mat24d(b0[0], b1[0], b2[0], b3[0], b0[1], b1[1], b2[1], b3[1])


@wp.func
def wave_push(dx: wp.vec4d, dy: wp.vec4d, a: wp.vec4d, q: HistoryQuadrature) -> mat24d:
    """-grad_r of J0(|r - p|) exp(-a |r - p|^2) at r - p = (dx, dy), four lags at once (lanes;
    a = alpha_hat / (z + eps)); rows: x and y components.

    = d * (J1(rho)/rho + 2 a J0(rho)) * exp(-a rho^2): regular at rho = 0, where it vanishes
    (so a droplet's own term at lag 0 is exactly 0). With alpha_hat = 0, a = 0 and this is
    d * J1(rho)/rho exactly (exp_neg4(0) = 1).
    """
    rho2 = wp.cw_mul(dx, dx) + wp.cw_mul(dy, dy)
    b = bessel_pair4(sqrt4(rho2), q)
    f = wp.cw_mul(b[1] + wp.cw_mul(a + a, b[0]), exp_neg4(wp.cw_mul(a, rho2), q))
    fx = wp.cw_mul(f, dx)
    fy = wp.cw_mul(f, dy)
    return mat24d(fx[0], fx[1], fx[2], fx[3], fy[0], fy[1], fy[2], fy[3])


@wp.func
def wave_height(dx: wp.vec4d, dy: wp.vec4d, a: wp.vec4d, q: HistoryQuadrature) -> mat24d:
    """The wave J0(|r - p|) exp(-a |r - p|^2) at r - p = (dx, dy), four lags at once, in row 0."""
    rho2 = wp.cw_mul(dx, dx) + wp.cw_mul(dy, dy)
    g = wp.cw_mul(bessel_pair4(sqrt4(rho2), q)[0], exp_neg4(wp.cw_mul(a, rho2), q))
    zero = wp.float64(0.0)
    return mat24d(g[0], g[1], g[2], g[3], zero, zero, zero, zero)


@wp.func
def source_sign(q: HistoryQuadrature, i: int, j: int) -> wp.float64:
    """Weight with which droplet j's wave acts on droplet i (on a point that is no droplet: i < 0)."""
    if i >= 0:
        return q.coupling[i, j]
    return q.source_weight[j]


def history_sum(term):
    """A @wp.func summing ``term(dx, dy, a, q)`` (wave_push or wave_height, four lags per call)
    over every droplet's past: one compiled function per term, so no runtime switch sits in
    the inner loop."""

    @wp.func
    def summed(b: int, i: int, r: wp.vec2d, hist: wp.array3d(dtype=wp.vec2d), step: int,
               q: HistoryQuadrature) -> wp.vec2d:
        """Sum over all droplets' pasts of the term at r for droplet i (i = -1: a point that is
        no droplet), at absolute step ``step``.

        Lag 0 is slot step % cap, where the caller has put the droplets' evaluation positions
        (that slot held step - cap, beyond every lag); lag l >= 1 is slot (step - l) % cap
        (``step`` >= cap). The nodes and weights are those of residue step % q.period, four
        lags per block (see HistoryQuadrature); each lane keeps its own partial sum. Each source
        droplet's sum enters with the weight q.coupling[i, j] (q.source_weight[j] for a point
        that is no droplet). Returns the summed term (for wave_push: the force / beta; for
        wave_height: h in x).
        """
        cap = hist.shape[2]
        n_drop = hist.shape[1]
        res = step % q.period
        first = res * q.width
        last = first + q.blocks[res]
        now = step % cap
        rx = wp.vec4d(r[0])
        ry = wp.vec4d(r[1])
        total = wp.vec2d(wp.float64(0.0), wp.float64(0.0))
        for j in range(n_drop):
            sx = wp.vec4d(wp.float64(0.0))
            sy = wp.vec4d(wp.float64(0.0))
            for g in range(first, last):
                # now - lag runs from now down to now - cap + 1: a negative index counts from
                # the end of the ring (Warp's array indexing), which is the slot of step - lag
                lag = q.lag[g]
                p0 = hist[b, j, now - lag[0]]
                p1 = hist[b, j, now - lag[1]]
                p2 = hist[b, j, now - lag[2]]
                p3 = hist[b, j, now - lag[3]]
                t = term(rx - wp.vec4d(p0[0], p1[0], p2[0], p3[0]), ry - wp.vec4d(p0[1], p1[1], p2[1], p3[1]),
                         q.damp[g], q)
                w = q.weight[g]
                sx += wp.cw_mul(w, t[0])
                sy += wp.cw_mul(w, t[1])
            acc = wp.vec2d((sx[0] + sx[1]) + (sx[2] + sx[3]), (sy[0] + sy[1]) + (sy[2] + sy[3]))
            total += source_sign(q, i, j) * acc
        return total

    return summed


#: Sum of the wave push (force / beta) on a droplet, and the wave height at a point.
history_force = history_sum(wave_push)
history_height = history_sum(wave_height)


@wp.kernel
def stamp_now(pos: wp.array2d(dtype=wp.vec2d), hist: wp.array3d(dtype=wp.vec2d), step: int):
    """Put the droplets' positions now into the ring's lag-0 slot (step % cap, a free slot)."""
    b, j = wp.tid()
    hist[b, j, step % hist.shape[2]] = pos[b, j]


@wp.kernel
def fill_straight_history(
    pos: wp.array2d(dtype=wp.vec2d),
    vel: wp.array2d(dtype=wp.vec2d),
    dt: wp.float64,
    hist: wp.array3d(dtype=wp.vec2d),
):
    """The droplets have walked in a straight line at their initial velocity before t = 0."""
    b, j, k = wp.tid()
    cap = hist.shape[2]
    lag = cap - k  # t = 0 is absolute step cap, so slot k holds step k, lag cap - k
    hist[b, j, k] = pos[b, j] - vel[b, j] * (wp.float64(float(lag)) * dt)


@wp.kernel
def advance_heun(
    pos: wp.array2d(dtype=wp.vec2d),
    vel: wp.array2d(dtype=wp.vec2d),
    hist: wp.array3d(dtype=wp.vec2d),
    force0: wp.array2d(dtype=wp.vec2d),
    pos_pred: wp.array2d(dtype=wp.vec2d),
    vel_pred: wp.array2d(dtype=wp.vec2d),
    status: wp.array(dtype=int),
    split_flip: wp.array2d(dtype=int),
    split_done: wp.array2d(dtype=int),
    step0: int,
    n_steps: int,
    kappa: wp.array(dtype=wp.float64),
    beta: wp.array(dtype=wp.float64),
    q: HistoryQuadrature,
    speed_limit: wp.float64,
    split_halfwidth: wp.float64,
):
    """Advance trajectory b by n_steps modified-Euler (Heun) steps from absolute step step0.

    kappa_i r_i'' + r_i' = F_i(r, t) for droplet i, F_i = beta[i] times its history sum
    (kappa [droplet], beta[i] = beta_ii; the coupling of the others is in q): predictor with F at (r_n, t_n), corrector with F at the predicted
    (r*, t_n + dt), both with the full history. A trajectory whose speed exceeds speed_limit or
    turns NaN is marked STATUS_DIVERGED and frozen; the others are unaffected.
    If split_halfwidth > 0 the ad hoc beam splitter acts once per droplet on entering |x| < it.
    """
    b = wp.tid()
    if status[b] != STATUS_OK:
        return
    n_drop = pos.shape[1]
    cap = hist.shape[2]
    dt = q.dt
    half_dt = wp.float64(0.5) * dt
    for n in range(step0, step0 + n_steps):
        for i in range(n_drop):
            hist[b, i, n % cap] = pos[b, i]  # lag 0 of the predictor, and the ring's newest step
        for i in range(n_drop):
            f = beta[i] * history_force(b, i, pos[b, i], hist, n, q)
            acc = (f - vel[b, i]) * (wp.float64(1.0) / kappa[i])
            force0[b, i] = acc
            pos_pred[b, i] = pos[b, i] + dt * vel[b, i]
            vel_pred[b, i] = vel[b, i] + dt * acc
        for i in range(n_drop):
            hist[b, i, (n + 1) % cap] = pos_pred[b, i]  # lag 0 of the corrector (overwritten next step)
        bad = int(0)
        for i in range(n_drop):
            f = beta[i] * history_force(b, i, pos_pred[b, i], hist, n + 1, q)
            acc = (f - vel_pred[b, i]) * (wp.float64(1.0) / kappa[i])
            v_new = vel[b, i] + half_dt * (force0[b, i] + acc)
            pos[b, i] = pos[b, i] + half_dt * (vel[b, i] + vel_pred[b, i])
            vel[b, i] = v_new
            speed = wp.length(v_new)
            if speed > speed_limit or wp.isnan(speed):
                bad = 1
        if bad != 0:
            status[b] = STATUS_DIVERGED
            return
        if split_halfwidth > wp.float64(0.0):
            for i in range(n_drop):
                x = pos[b, i][0]
                if split_done[b, i] == 0 and wp.abs(x) < split_halfwidth:
                    split_done[b, i] = 1
                    if split_flip[b, i] != 0:
                        v = vel[b, i]
                        vel[b, i] = wp.vec2d(-v[0], v[1])
                        # mirror the stored past about the vertical line through the droplet
                        for k in range(cap):
                            p = hist[b, i, k]
                            hist[b, i, k] = wp.vec2d(x + x - p[0], p[1])


@wp.kernel
def evaluate_force(
    pos: wp.array2d(dtype=wp.vec2d),
    hist: wp.array3d(dtype=wp.vec2d),
    step: int,
    beta: wp.array(dtype=wp.float64),
    q: HistoryQuadrature,
    force: wp.array2d(dtype=wp.vec2d),
):
    """Wave force F_i = -beta_i grad h on every droplet at its position now (absolute step
    ``step``; the positions must be in the ring's lag-0 slot: stamp_now)."""
    b, i = wp.tid()
    force[b, i] = beta[i] * history_force(b, i, pos[b, i], hist, step, q)


@wp.kernel
def evaluate_height(
    points: wp.array(dtype=wp.vec2d),
    b: int,
    hist: wp.array3d(dtype=wp.vec2d),
    step: int,
    q: HistoryQuadrature,
    out: wp.array(dtype=wp.float64),
):
    """Wave height h(r) of trajectory b at each of ``points`` now (docs/model.md section 1; the
    positions must be in the ring's lag-0 slot: stamp_now)."""
    k = wp.tid()
    out[k] = history_height(b, -1, points[k], hist, step, q)[0]
