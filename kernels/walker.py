"""Warp device code for the stroboscopic walker model (docs/model.md section 1). Kernels only.

Conventions: float64 throughout; lengths in 1/k_F, time in T_F * M_e.
One thread owns one trajectory and steps all of its droplets, so a launch advances a whole batch
and trajectories never share memory (results do not depend on how a batch is split).

History layout: ``hist[b, j, s % cap]`` is droplet j's position at absolute step s, read through
the array's strides, so it may lie in memory either way (hom.engine.history_ring: one
trajectory's lags contiguous on the CPU, trajectory fastest on a GPU). A sum at
step n reads lags 1 ... cap - 1 (steps n-1 ... n-cap+1) and, as its lag 0, slot n % cap, which
is beyond every lag and takes the positions the sum evaluates at: advance_heun writes the
positions there before the predictor and the predicted ones into slot (n+1) % cap before the
corrector; stamp_now does it before a force or height evaluation. The history integral over
past lags z is a sum over a node table (hom.lagrule.NodeTable): by default fixed lags of
Gauss-Legendre panels, the same at every step, each node's position interpolated from four
stored steps; the reference rules (every step, or the Gregory tiers of hom.quadrature) read
one stored step per node, with nodes that repeat with the step modulo a period.

Heun's stages share work (``share``): the corrector of step n and the predictor of step n + 1
are both at time t_{n+1}, and the nodes whose stencils read only lags >= 1 (the far nodes) read
the same stored steps in both. The corrector sums them at the predicted position r* with their
Jacobian; the predictor takes them as far(r*) + J (r_{n+1} - r*) and sums only the near nodes
afresh. Where r_{n+1} lies more than ``guard`` from r* (or the splitter has just mirrored the
past) the predictor sums everything afresh. The far sums live in arrays of the ensemble, so a
run gives the same numbers however it is cut into launches.
"""

import re

import warp as wp

from hom.kernels import status
from hom.kernels.quadrature import HistoryQuadrature
from hom.kernels.sums import history_far_jacobian, history_force, history_height, history_near, history_near_pair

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


@wp.func
def noise_kicks(key: int, step: int, droplet: int, n_drop: int):
    """Four independent N(0, 1) numbers for (trajectory key, step since t = 0, droplet), as two
    pairs: the first is :func:`noise_kick`'s."""
    state = wp.rand_init(key, step * n_drop + droplet)
    gx = wp.randn(state)
    gy = wp.randn(state)
    hx = wp.randn(state)
    hy = wp.randn(state)
    return wp.vec2d(wp.float64(gx), wp.float64(gy)), wp.vec2d(wp.float64(hx), wp.float64(hy))


@wp.kernel
def noise_draws(keys: wp.array(dtype=int), n_steps: int, n_drop: int, out: wp.array4d(dtype=wp.float64)):
    """The N(0, 1) numbers of :func:`noise_kicks`, out [trajectory, step, droplet, 2 or 4] (for
    the numpy references): the first pair (:func:`noise_kick`'s), and the second where out has 4."""
    b, n, i = wp.tid()
    g, h = noise_kicks(keys[b], n, i, n_drop)
    out[b, n, i, 0] = g[0]
    out[b, n, i, 1] = g[1]
    if out.shape[3] == 4:
        out[b, n, i, 2] = h[0]
        out[b, n, i, 3] = h[1]


@wp.func
def note_encounter(b: int, n: int, pos: wp.array2d(dtype=wp.vec2d), noise_on: wp.array(dtype=int),
                   encounter2: wp.float64):
    """With encounter2 > 0, the noise's onset: the step after the droplets first come within
    sqrt(encounter2) of each other (noise_on[b] is set then)."""
    if encounter2 > wp.float64(0.0) and noise_on[b] > n + 1:
        gap = pos[b, 1] - pos[b, 0]
        if wp.dot(gap, gap) < encounter2:
            noise_on[b] = n + 1  # the encounter: noise from the next step on


@wp.func
def split_once(b: int, pos: wp.array2d(dtype=wp.vec2d), vel: wp.array2d(dtype=wp.vec2d),
               hist: wp.array3d(dtype=wp.vec2d), split_flip: wp.array2d(dtype=int),
               split_done: wp.array2d(dtype=int), split_halfwidth: wp.float64) -> int:
    """The ad hoc beam splitter, once per droplet on entering |x| < split_halfwidth: a droplet
    whose split_flip is set has its velocity's x and its stored past mirrored about the vertical
    line through it. Returns 1 where a past was mirrored (the callers' kept sums are then stale)."""
    mirrored = int(0)
    if split_halfwidth > wp.float64(0.0):
        for i in range(pos.shape[1]):
            x = pos[b, i][0]
            if split_done[b, i] == 0 and wp.abs(x) < split_halfwidth:
                split_done[b, i] = 1
                if split_flip[b, i] != 0:
                    v = vel[b, i]
                    vel[b, i] = wp.vec2d(-v[0], v[1])
                    mirrored = 1
                    for k in range(hist.shape[2]):
                        p = hist[b, i, k]
                        hist[b, i, k] = wp.vec2d(x + x - p[0], p[1])
    return mirrored


@wp.func
def predictor_push(b: int, i: int, r: wp.vec2d, hist: wp.array3d(dtype=wp.vec2d), n: int, q: HistoryQuadrature,
                   shared: int, far_sum: wp.array2d(dtype=wp.vec2d), far_jac: wp.array2d(dtype=wp.mat22d),
                   far_at: wp.array2d(dtype=wp.vec2d), guard: wp.float64) -> wp.vec2d:
    """The history push on droplet i at r at step n: from the corrector's far sum and its
    Jacobian where they are valid (shared != 0) and r lies within guard of where they were
    taken, plus the near nodes summed afresh; else summed afresh in full."""
    if shared != 0:
        delta = r - far_at[b, i]
        if wp.length(delta) <= guard:
            return history_near(b, i, r, hist, n, q) + far_sum[b, i] + far_jac[b, i] * delta
    return history_force(b, i, r, hist, n, q)


@wp.kernel
def advance_heun(
    pos: wp.array2d(dtype=wp.vec2d),
    vel: wp.array2d(dtype=wp.vec2d),
    hist: wp.array3d(dtype=wp.vec2d),
    force0: wp.array2d(dtype=wp.vec2d),
    pos_pred: wp.array2d(dtype=wp.vec2d),
    vel_pred: wp.array2d(dtype=wp.vec2d),
    far_sum: wp.array2d(dtype=wp.vec2d),
    far_jac: wp.array2d(dtype=wp.mat22d),
    far_at: wp.array2d(dtype=wp.vec2d),
    far_valid: wp.array(dtype=int),
    status: wp.array(dtype=int),
    split_flip: wp.array2d(dtype=int),
    split_done: wp.array2d(dtype=int),
    step0: int,
    n_steps: int,
    kappa: wp.array(dtype=wp.float64),
    beta: wp.array(dtype=wp.float64),
    q: HistoryQuadrature,
    share: int,
    guard: wp.float64,
    speed_limit: wp.float64,
    split_halfwidth: wp.float64,
    noise_key: wp.array(dtype=int),
    noise_sigma: wp.array(dtype=wp.float64),
    noise_on: wp.array(dtype=int),
    encounter2: wp.float64,
):
    """Advance trajectory b by n_steps modified-Euler (Heun) steps from absolute step step0.

    kappa_i r_i'' + r_i' = F_i(r, t) for droplet i, F_i = beta[i] times its history sum
    (kappa [droplet], beta[i] = beta_ii; the coupling of the others is in q): predictor with F
    at (r_n, t_n), corrector with F at the predicted (r*, t_n + dt), both with the full
    history; with ``share`` the predictor takes the far nodes from the previous corrector
    (this module's docstring; far_sum, far_jac, far_at [trajectory, droplet], far_valid
    [trajectory]). A trajectory whose speed exceeds speed_limit or turns NaN is marked
    STATUS_DIVERGED and frozen; the others are unaffected. If split_halfwidth > 0 the ad hoc
    beam splitter acts once per droplet on entering |x| < it. With noise_sigma[b] =
    sqrt(2 eps dt) > 0 each step adds the same velocity kick noise_sigma N(0, 1) / kappa_i per
    component to the predictor and the corrector (the stochastic Heun scheme for additive
    noise), drawn by :func:`noise_kick` from (noise_key[b], step, droplet), at the steps n >=
    noise_on[b] (absolute; the noise's onset). With encounter2 > 0 the onset is the step after
    the droplets first come within sqrt(encounter2) of each other (noise_on[b] is set then).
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
        shared = far_valid[b]
        near0 = wp.vec2d(wp.float64(0.0), wp.float64(0.0))
        near1 = near0
        if shared != 0:
            np0, np1 = history_near_pair(b, pos[b, 0], pos[b, 1], hist, n, q)
            near0 = np0
            near1 = np1
        for i in range(n_drop):
            r = pos[b, i]
            delta = r - far_at[b, i]
            if shared != 0 and wp.length(delta) <= guard:
                push = far_sum[b, i] + far_jac[b, i] * delta
                if i == 0:
                    push = push + near0
                else:
                    push = push + near1
            else:
                push = history_force(b, i, r, hist, n, q)
            acc = (beta[i] * push - vel[b, i]) * (wp.float64(1.0) / kappa[i])
            force0[b, i] = acc
            pos_pred[b, i] = pos[b, i] + dt * vel[b, i]
            v_pred = vel[b, i] + dt * acc
            if noise_sigma[b] > wp.float64(0.0) and n >= noise_on[b]:
                v_pred = v_pred + noise_kick(noise_key[b], n - cap, i, n_drop) * (noise_sigma[b] / kappa[i])
            vel_pred[b, i] = v_pred
        for i in range(n_drop):
            hist[b, i, (n + 1) % cap] = pos_pred[b, i]  # lag 0 of the corrector (overwritten next step)
        bad = int(0)
        if share != 0:
            r0 = pos_pred[b, 0]
            r1 = pos_pred[b, 1]
            fs0, fs1, fj0, fj1 = history_far_jacobian(b, r0, r1, hist, n + 1, q)
            nc0, nc1 = history_near_pair(b, r0, r1, hist, n + 1, q)
            far_sum[b, 0] = fs0
            far_sum[b, 1] = fs1
            far_jac[b, 0] = fj0
            far_jac[b, 1] = fj1
            far_at[b, 0] = r0
            far_at[b, 1] = r1
            force0[b, 0] = force0[b, 0] + (beta[0] * (nc0 + fs0) - vel_pred[b, 0]) * (wp.float64(1.0) / kappa[0])
            force0[b, 1] = force0[b, 1] + (beta[1] * (nc1 + fs1) - vel_pred[b, 1]) * (wp.float64(1.0) / kappa[1])
        for i in range(n_drop):
            r = pos_pred[b, i]
            if share != 0:
                acc_sum = force0[b, i]
            else:
                acc_sum = force0[b, i] + (beta[i] * history_force(b, i, r, hist, n + 1, q) - vel_pred[b, i]) * (
                    wp.float64(1.0) / kappa[i])
            v_new = vel[b, i] + half_dt * acc_sum
            if noise_sigma[b] > wp.float64(0.0) and n >= noise_on[b]:
                v_new = v_new + noise_kick(noise_key[b], n - cap, i, n_drop) * (noise_sigma[b] / kappa[i])
            pos[b, i] = pos[b, i] + half_dt * (vel[b, i] + vel_pred[b, i])
            vel[b, i] = v_new
            speed = wp.length(v_new)
            if speed > speed_limit or wp.isnan(speed):
                bad = 1
        far_valid[b] = share
        note_encounter(b, n, pos, noise_on, encounter2)
        if bad != 0:
            status[b] = STATUS_DIVERGED
            return
        if split_once(b, pos, vel, hist, split_flip, split_done, split_halfwidth) != 0:
            far_valid[b] = 0  # the far nodes' past has moved


@wp.kernel
def evaluate_predictor_push(
    pos: wp.array2d(dtype=wp.vec2d),
    hist: wp.array3d(dtype=wp.vec2d),
    step: int,
    q: HistoryQuadrature,
    far_sum: wp.array2d(dtype=wp.vec2d),
    far_jac: wp.array2d(dtype=wp.mat22d),
    far_at: wp.array2d(dtype=wp.vec2d),
    far_valid: wp.array(dtype=int),
    guard: wp.float64,
    push: wp.array2d(dtype=wp.vec2d),
):
    """The history push on each droplet now as the next predictor would take it (the positions
    must be in the ring's lag-0 slot: stamp_now)."""
    b, i = wp.tid()
    push[b, i] = predictor_push(b, i, pos[b, i], hist, step, q, far_valid[b], far_sum, far_jac, far_at, guard)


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
