"""Warp device code for the stroboscopic walker model (docs/model.md section 1). Kernels only.

Conventions: float64 throughout; lengths in 1/k_F, time in T_F * M_e.
One thread owns one trajectory and steps all of its droplets, so a launch advances a whole batch
and trajectories never share memory (results do not depend on how a batch is split).

History layout: ``hist[b, j, s % cap]`` is droplet j's position at absolute step s. A sum at
step n reads lags 1 ... cap - 1 (steps n-1 ... n-cap+1) and, as its lag 0, slot n % cap, which
is beyond every lag and takes the positions the sum evaluates at: advance_heun writes the
positions there before the predictor and the predicted ones into slot (n+1) % cap before the
corrector; stamp_now does it before a force or height evaluation. The history integral over
past lags l (z = l dt) is an end-corrected (Gregory) trapezoid sum on tiers of growing spacing
(hom.quadrature): the newest lags at every step, older ones on grids of absolute steps
divisible by the tier's stride, so the nodes of a tier never move as time advances. One tier of
stride 1 is the brute-force sum. The nodes and weights repeat with the step modulo the largest
stride and are tabulated on the host.
"""

import re

import warp as wp

from hom.kernels import status
from hom.kernels.lanes import bessel_pair4, exp_neg4, mat24d, sqrt4, vec8d

#: Depth to which LLVM's SLP vectorizer follows a chain of operations when packing lanes into
#: SIMD registers. Warp's default CPU flags cap it at 4, which leaves most of a history term's
#: lane arithmetic scalar; 24 packs more of it (8-12 % faster per term, the same numbers bit for
#: bit; README "Performance").
SLP_DEPTH = 24


def cpu_flags(flags: str | None, slp_depth: int = SLP_DEPTH) -> str:
    """Warp's CPU compiler flags with the SLP vectorizer's depth set to ``slp_depth`` and fused
    multiply-adds wherever one fits (as CUDA does by default)."""
    flags = re.sub(r"\s*-mllvm=-slp-recursion-max-depth=\d+", "", flags or "-march=native")
    return f"{flags} -mllvm=-slp-recursion-max-depth={slp_depth} -ffp-contract=fast"


#: No adjoints are ever taken.
MODULE_OPTIONS = {"enable_backward": False, "cpu_compiler_flags": cpu_flags(wp.config.cpu_compiler_flags)}
wp.set_module_options(MODULE_OPTIONS)

STATUS_OK = wp.constant(status.OK)
STATUS_DIVERGED = wp.constant(status.DIVERGED)


@wp.struct
class HistoryQuadrature:
    """How the history integral is summed (hom.quadrature.HistoryPlan) and the wave's damping.

    The tiers' nodes and weights depend on the step only through step % period, so they are
    laid out once per residue, four lags to a block (hom.quadrature.HistoryPlan.residue_terms):
    residue r has blocks[r] blocks, block g at index r * width + g holding, lane by lane,
    weight (Gregory weight x spacing x exp(-z) [T_F M_e]; 0 in the padding after the last
    lag), damp = alpha_hat / (z + 1/M_e) and lag [steps]; lag 0 comes first. Everything
    shared by all trajectories at a lag is computed once, on the host.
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
def separations4(r: wp.vec2d, hist: wp.array3d(dtype=wp.vec2d), b: int, j: int, slots: wp.vec4i) -> mat24d:
    """r - (droplet j's positions in ring slots ``slots``), four lags at once: rows x and y."""
    p0 = hist[b, j, slots[0]]
    p1 = hist[b, j, slots[1]]
    p2 = hist[b, j, slots[2]]
    p3 = hist[b, j, slots[3]]
    return mat24d(r[0] - p0[0], r[0] - p1[0], r[0] - p2[0], r[0] - p3[0],
                  r[1] - p0[1], r[1] - p1[1], r[1] - p2[1], r[1] - p3[1])


@wp.func
def squares4(d: mat24d) -> wp.vec4d:
    """|d|^2 lane by lane (rows x and y)."""
    return wp.cw_mul(d[0], d[0]) + wp.cw_mul(d[1], d[1])


@wp.func
def lane_sum(sx: wp.vec4d, sy: wp.vec4d) -> wp.vec2d:
    """(sum of sx's lanes, sum of sy's lanes), pairwise."""
    return wp.vec2d((sx[0] + sx[1]) + (sx[2] + sx[3]), (sy[0] + sy[1]) + (sy[2] + sy[3]))


@wp.func
def source_sign(q: HistoryQuadrature, i: int, j: int) -> wp.float64:
    """Weight with which droplet j's wave acts on droplet i (on a point that is no droplet: i < 0)."""
    if i >= 0:
        return q.coupling[i, j]
    return q.source_weight[j]


def history_sum(factor, *, gradient: bool = True, root=sqrt4):
    """A @wp.func summing, over every droplet's past, ``factor(rho, rho2, a, q)`` (push_factor or
    height_factor, four lags per call) times the separation d = r - p (``gradient``: the wave
    push) or alone (the height), rho = root(rho2) = |d|: one compiled function per term, so no
    runtime switch sits in the inner loop (``root`` is there for hom.kernels.probe)."""

    @wp.func
    def block(r: wp.vec2d, hist: wp.array3d(dtype=wp.vec2d), b: int, j: int, now: int, lag: wp.vec4i):
        """One block of droplet j's past at r: the separations d (rows x and y), |d|^2 and
        root(|d|^2), four lags at once. now - lag runs from now down to now - cap + 1: a
        negative index counts from the end of the ring (Warp's array indexing), which is the
        slot of step - lag."""
        d = separations4(r, hist, b, j, wp.vec4i(now) - lag)
        rho2 = squares4(d)
        return d, rho2, root(rho2)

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
        that is no droplet). Returns the summed term (gradient: the force / beta; else: h in x).
        """
        cap = hist.shape[2]
        n_drop = hist.shape[1]
        res = step % q.period
        first = res * q.width
        last = first + q.blocks[res]
        now = step % cap
        total = wp.vec2d(wp.float64(0.0), wp.float64(0.0))
        zero4 = wp.vec4d(wp.float64(0.0))
        # sources two at a time: one pass over the lags serves both (weights, damping and ring
        # slots are the same, and eight independent lanes keep the core busy); each keeps its
        # own sums, added in source order. An odd last source pairs with itself, its twin dropped.
        for j0 in range(0, n_drop, 2):
            j1 = wp.min(j0 + 1, n_drop - 1)
            sx0 = zero4
            sy0 = zero4
            sx1 = zero4
            sy1 = zero4
            d0, s0, rho0 = block(r, hist, b, j0, now, q.lag[first])
            d1, s1, rho1 = block(r, hist, b, j1, now, q.lag[first])
            for g in range(first, last):
                # the next block's separations and square roots, a block ahead of their use: the
                # square root's latency then overlaps this block's work instead of stalling it
                # (the last block is read twice, the second time for nothing)
                lag_next = q.lag[wp.min(g + 1, last - 1)]
                n0, ns0, nr0 = block(r, hist, b, j0, now, lag_next)
                n1, ns1, nr1 = block(r, hist, b, j1, now, lag_next)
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


#: Sum of the wave push (force / beta) on a droplet, and the wave height at a point.
history_force = history_sum(push_factor)
history_height = history_sum(height_factor, gradient=False)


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


@wp.func
def noise_kick(key: int, step: int, droplet: int, n_drop: int) -> wp.vec2d:
    """Two independent N(0, 1) numbers for (trajectory key, step since t = 0, droplet): Warp's
    counter-based generator, so a draw depends on nothing but its key and counter."""
    state = wp.rand_init(key, step * n_drop + droplet)
    gx = wp.randn(state)
    gy = wp.randn(state)
    return wp.vec2d(wp.float64(gx), wp.float64(gy))


@wp.kernel
def noise_draws(keys: wp.array(dtype=int), n_steps: int, n_drop: int, out: wp.array4d(dtype=wp.float64)):
    """The N(0, 1) numbers of :func:`noise_kick`, out [trajectory, step, droplet, 2] (for the
    numpy reference)."""
    b, n, i = wp.tid()
    g = noise_kick(keys[b], n, i, n_drop)
    out[b, n, i, 0] = g[0]
    out[b, n, i, 1] = g[1]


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
    noise_key: wp.array(dtype=int),
    noise_sigma: wp.array(dtype=wp.float64),
):
    """Advance trajectory b by n_steps modified-Euler (Heun) steps from absolute step step0.

    kappa_i r_i'' + r_i' = F_i(r, t) for droplet i, F_i = beta[i] times its history sum
    (kappa [droplet], beta[i] = beta_ii; the coupling of the others is in q): predictor with F
    at (r_n, t_n), corrector with F at the predicted (r*, t_n + dt), both with the full
    history. A trajectory whose speed exceeds speed_limit or turns NaN is marked
    STATUS_DIVERGED and frozen; the others are unaffected. If split_halfwidth > 0 the ad hoc
    beam splitter acts once per droplet on entering |x| < it. With noise_sigma[b] =
    sqrt(2 eps dt) > 0 each step adds the same velocity kick noise_sigma N(0, 1) / kappa_i per
    component to the predictor and the corrector (the stochastic Heun scheme for additive
    noise), drawn by :func:`noise_kick` from (noise_key[b], step, droplet).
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
            v_pred = vel[b, i] + dt * acc
            if noise_sigma[b] > wp.float64(0.0):
                v_pred = v_pred + noise_kick(noise_key[b], n - cap, i, n_drop) * (noise_sigma[b] / kappa[i])
            vel_pred[b, i] = v_pred
        for i in range(n_drop):
            hist[b, i, (n + 1) % cap] = pos_pred[b, i]  # lag 0 of the corrector (overwritten next step)
        bad = int(0)
        for i in range(n_drop):
            f = beta[i] * history_force(b, i, pos_pred[b, i], hist, n + 1, q)
            acc = (f - vel_pred[b, i]) * (wp.float64(1.0) / kappa[i])
            v_new = vel[b, i] + half_dt * (force0[b, i] + acc)
            if noise_sigma[b] > wp.float64(0.0):
                v_new = v_new + noise_kick(noise_key[b], n - cap, i, n_drop) * (noise_sigma[b] / kappa[i])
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
