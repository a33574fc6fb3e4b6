"""Warp device code for the stroboscopic walker model (docs/model.md section 1). Kernels only.

Conventions: float64 throughout; lengths in 1/k_F, time in T_F * M_e.
One thread owns one trajectory and steps all of its droplets, so a launch advances a whole batch
and trajectories never share memory (results do not depend on how a batch is split).

History layout: ``hist[b, j, s % cap]`` is droplet j's position at absolute step s. At the start
of step n the ring holds steps n-1 ... n-cap. The history integral over past lags l (z = l dt) is
an end-corrected (Gregory) trapezoid sum on tiers of growing spacing (hom.quadrature): the newest
lags at every step, older ones on grids of absolute steps divisible by the tier's stride, so the
nodes of a tier never move as time advances. One tier of stride 1 is the brute-force sum.
"""

import warp as wp

from hom.kernels import status
from hom.kernels.bessel import bessel_j0_j1x

STATUS_OK = wp.constant(status.OK)
STATUS_DIVERGED = wp.constant(status.DIVERGED)


@wp.struct
class HistoryQuadrature:
    """How the history integral is summed (hom.quadrature.HistoryPlan) and the wave's damping.

    tier_start, tier_stride: first lag and spacing of each tier [steps]; n_last: intervals of the
    last tier; corr: end correction of the trapezoid weights; dt [T_F M_e];
    inv_zeps[l] = 1 / (l dt + 1/M_e); alpha_hat: spatial damping; table: (J0, J0', J1/x, (J1/x)')
    at x = k / inv_delta, used when inv_delta > 0 (else the exact Bessel functions);
    coupling[i, j]: the weight of droplet j's wave in the force on droplet i relative to i's own,
    phase_i phase_j beta_ij / beta_ii (bounce signs, docs/model.md section 5.5; unequal droplets,
    section 1.1); source_weight[j]: the weight of droplet j's wave in the height, phase_j
    beta_0j / beta_00 (1 for droplet 1 in phase).
    """

    tier_start: wp.array(dtype=int)
    tier_stride: wp.array(dtype=int)
    n_last: int
    corr: wp.array(dtype=wp.float64)
    dt: wp.float64
    inv_zeps: wp.array(dtype=wp.float64)
    alpha_hat: wp.float64
    table: wp.array(dtype=wp.vec4d)
    inv_delta: wp.float64
    coupling: wp.array2d(dtype=wp.float64)
    source_weight: wp.array(dtype=wp.float64)


@wp.func
def bessel_table(x: wp.float64, table: wp.array(dtype=wp.vec4d), inv_delta: wp.float64) -> wp.vec2d:
    """(J0(x), J1(x)/x) by cubic Hermite interpolation of ``table`` (values and x-derivatives at
    x = k / inv_delta); the exact functions beyond the table."""
    u = x * inv_delta
    k = int(u)
    if k >= table.shape[0] - 1:
        return bessel_j0_j1x(x)
    t = u - wp.float64(float(k))
    a = table[k]
    c = table[k + 1]
    s = wp.float64(1.0) - t
    h00 = (wp.float64(1.0) + wp.float64(2.0) * t) * s * s
    h01 = t * t * (wp.float64(3.0) - wp.float64(2.0) * t)
    delta = wp.float64(1.0) / inv_delta
    h10 = t * s * s * delta
    h11 = -t * t * s * delta
    return wp.vec2d(h00 * a[0] + h10 * a[1] + h01 * c[0] + h11 * c[1],
                    h00 * a[2] + h10 * a[3] + h01 * c[2] + h11 * c[3])


@wp.func
def _bessel(rho: wp.float64, q: HistoryQuadrature) -> wp.vec2d:
    """(J0(rho), J1(rho)/rho) from ``q.table`` when q.inv_delta > 0, else exact."""
    if q.inv_delta > wp.float64(0.0):
        return bessel_table(rho, q.table, q.inv_delta)
    return bessel_j0_j1x(rho)


@wp.func
def wave_push(d: wp.vec2d, a: wp.float64, q: HistoryQuadrature) -> wp.vec2d:
    """-grad_r of J0(|r - p|) exp(-a |r - p|^2) at r - p = d (a = alpha_hat / (z + eps)).

    = d * (J1(rho)/rho + 2 a J0(rho)) * exp(-a rho^2): regular at rho = 0, where it vanishes.
    """
    rho2 = wp.dot(d, d)
    b = _bessel(wp.sqrt(rho2), q)
    if not (q.alpha_hat > wp.float64(0.0)):
        return d * b[1]
    return d * ((b[1] + wp.float64(2.0) * a * b[0]) * wp.exp(-a * rho2))


@wp.func
def wave_height(d: wp.vec2d, a: wp.float64, q: HistoryQuadrature) -> wp.vec2d:
    """The wave J0(|r - p|) exp(-a |r - p|^2) at r - p = d, in the x component."""
    rho2 = wp.dot(d, d)
    g = _bessel(wp.sqrt(rho2), q)[0]
    if q.alpha_hat > wp.float64(0.0):
        g = g * wp.exp(-a * rho2)
    return wp.vec2d(g, wp.float64(0.0))


@wp.func
def gregory_weight(idx: int, n: int, far_end: int, corr: wp.array(dtype=wp.float64)) -> wp.float64:
    """Weight (in units of h) of point idx of an end-corrected trapezoid over n intervals."""
    w = wp.float64(1.0)
    m = corr.shape[0]
    if idx < m:
        w += corr[idx]
    if far_end != 0 and n - idx < m:
        w += corr[n - idx]
    return w


@wp.func
def source_sign(q: HistoryQuadrature, i: int, j: int) -> wp.float64:
    """Weight with which droplet j's wave acts on droplet i (on a point that is no droplet: i < 0)."""
    if i >= 0:
        return q.coupling[i, j]
    return q.source_weight[j]


def history_sum(term):
    """A @wp.func summing ``term(d, a, q)`` (wave_push or wave_height) over every droplet's past:
    one compiled function per term, so no runtime switch sits in the inner loop."""

    @wp.func
    def summed(
        b: int,
        i: int,
        r: wp.vec2d,
        eval_pos: wp.array2d(dtype=wp.vec2d),
        hist: wp.array3d(dtype=wp.vec2d),
        step: int,
        q: HistoryQuadrature,
    ) -> wp.vec2d:
        """Sum over all droplets' pasts of the term at r for droplet i (i = -1: a point that is
        no droplet), at absolute step ``step``.

        Lag 0 is the droplets' evaluation positions ``eval_pos[b, j]``; lag l >= 1 is read from the
        ring (``step`` >= cap, so ``step - l`` is never negative). Tier k spans lags from its aligned
        start to the next tier's aligned start, every tier_stride[k] steps, with an end-corrected
        trapezoid rule; the last tier has n_last intervals and a plain cut. Each source droplet's
        sum enters with the weight q.coupling[i, j] (q.source_weight[j] for a point that is no droplet).
        Returns the summed term (for wave_push: the force / beta; for wave_height: h in x).
        """
        cap = hist.shape[2]
        n_drop = eval_pos.shape[1]
        n_tiers = q.tier_stride.shape[0]
        dt = q.dt
        total = wp.vec2d(wp.float64(0.0), wp.float64(0.0))
        zero = wp.vec2d(wp.float64(0.0), wp.float64(0.0))
        # sources two at a time: one pass over the lags serves both (weights, decay and ring slot
        # are the same); each keeps its own sum, added in source order as one at a time would be
        for j0 in range(0, n_drop, 2):
            j1 = j0 + 1
            pair = j1 < n_drop
            acc0 = zero
            acc1 = zero
            l_start = int(0)
            for k in range(n_tiers):
                m = q.tier_stride[k]
                far_end = int(1)
                n = q.n_last
                if k + 1 < n_tiers:
                    nxt = q.tier_start[k + 1]
                    m_next = q.tier_stride[k + 1]
                    l_end = nxt + (step - nxt) % m_next  # first lag >= nxt on the next tier's grid
                    n = (l_end - l_start) / m
                else:
                    far_end = 0
                h = dt * wp.float64(float(m))
                decay = wp.exp(-dt * wp.float64(float(l_start)))
                step_decay = wp.exp(-h)
                slot = (step - l_start) % cap
                for idx in range(n + 1):
                    lag = l_start + idx * m
                    w = h * gregory_weight(idx, n, far_end, q.corr) * decay
                    a = q.alpha_hat * q.inv_zeps[lag]
                    if lag == 0:  # the newest points; a droplet's own vanishes
                        if j0 != i:
                            acc0 += w * term(r - eval_pos[b, j0], a, q)
                        if pair and j1 != i:
                            acc1 += w * term(r - eval_pos[b, j1], a, q)
                    else:
                        acc0 += w * term(r - hist[b, j0, slot], a, q)
                        if pair:
                            acc1 += w * term(r - hist[b, j1, slot], a, q)
                    decay *= step_decay
                    slot -= m
                    if slot < 0:
                        slot += cap
                l_start = l_start + n * m
            total += source_sign(q, i, j0) * acc0
            if pair:
                total += source_sign(q, i, j1) * acc1
        return total

    return summed


#: Sum of the wave push (force / beta) on a droplet, and the wave height at a point.
history_force = history_sum(wave_push)
history_height = history_sum(wave_height)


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
            f = beta[i] * history_force(b, i, pos[b, i], pos, hist, n, q)
            acc = (f - vel[b, i]) * (wp.float64(1.0) / kappa[i])
            force0[b, i] = acc
            pos_pred[b, i] = pos[b, i] + dt * vel[b, i]
            vel_pred[b, i] = vel[b, i] + dt * acc
        for i in range(n_drop):
            hist[b, i, n % cap] = pos[b, i]
        bad = int(0)
        for i in range(n_drop):
            f = beta[i] * history_force(b, i, pos_pred[b, i], pos_pred, hist, n + 1, q)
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
    """Wave force F_i = -beta_i grad h on every droplet at its position now (absolute step ``step``)."""
    b, i = wp.tid()
    force[b, i] = beta[i] * history_force(b, i, pos[b, i], pos, hist, step, q)


@wp.kernel
def evaluate_height(
    points: wp.array(dtype=wp.vec2d),
    b: int,
    pos: wp.array2d(dtype=wp.vec2d),
    hist: wp.array3d(dtype=wp.vec2d),
    step: int,
    q: HistoryQuadrature,
    out: wp.array(dtype=wp.float64),
):
    """Wave height h(r) of trajectory b at each of ``points`` now (docs/model.md section 1)."""
    k = wp.tid()
    out[k] = history_height(b, -1, points[k], pos, hist, step, q)[0]
