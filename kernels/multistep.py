"""Warp device code for the order-5 exponential Adams-Bashforth steps (hom.multistep, docs/model.md
section 5.2; ``run.integrator = "etd5"``). Kernels only.

Conventions, the history ring and the noise's random numbers as in hom.kernels.walker; one
thread owns one trajectory, and the last forces of its droplets live in arrays of the ensemble,
so a run gives the same numbers however it is cut into launches.
"""

import warp as wp

from hom.kernels.quadrature import HistoryQuadrature
from hom.kernels.sums import history_force, history_push_pair
from hom.kernels.walker import MODULE_OPTIONS, STATUS_DIVERGED, STATUS_OK, noise_kicks, note_encounter, split_once

wp.set_module_options(MODULE_OPTIONS)


@wp.kernel
def advance_etd(
    pos: wp.array2d(dtype=wp.vec2d),
    vel: wp.array2d(dtype=wp.vec2d),
    hist: wp.array3d(dtype=wp.vec2d),
    accel: wp.array3d(dtype=wp.vec2d),
    known: wp.array(dtype=int),
    status: wp.array(dtype=int),
    split_flip: wp.array2d(dtype=int),
    split_done: wp.array2d(dtype=int),
    step0: int,
    n_steps: int,
    kappa: wp.array(dtype=wp.float64),
    beta: wp.array(dtype=wp.float64),
    decay: wp.array(dtype=wp.float64),
    drift: wp.array(dtype=wp.float64),
    wv: wp.array3d(dtype=wp.float64),
    wr: wp.array3d(dtype=wp.float64),
    ou: wp.array2d(dtype=wp.float64),
    q: HistoryQuadrature,
    speed_limit: wp.float64,
    split_halfwidth: wp.float64,
    noise_key: wp.array(dtype=int),
    noise_sigma: wp.array(dtype=wp.float64),
    noise_on: wp.array(dtype=int),
    encounter2: wp.float64,
):
    """Advance trajectory b by n_steps exponential Adams-Bashforth steps from absolute step step0
    (hom.multistep): kappa_i r_i'' + r_i' = F_i with the drag exact over a step and F_i / kappa_i
    the polynomial through its values at the last p steps, one force per step at the step's
    own positions:

        v_(n+1) = decay_i v_n + sum_m wv[i, p-1, m] a_(n-m),   r_(n+1) = r_n + drift_i v_n + sum_m wr[i, p-1, m] a_(n-m)

    a = F / kappa. accel [trajectory, droplet, S] keeps a_(n-1) ... a_(n-S) (slot s % S holds
    a_s), known [trajectory] how many of them are valid; p = known + 1, at most S + 1 (the
    first steps, and those after the splitter has mirrored the past, ramp up through the lower
    orders). With noise_sigma[b] = sqrt(2 eps dt) > 0 each step adds the exact Ornstein-Uhlenbeck
    increments of the noise over the step, v by noise_sigma ou[i, 0] N and r by noise_sigma
    (ou[i, 1] N + ou[i, 2] N') per component (hom.multistep.ou_increments; N, N' from
    :func:`noise_kicks`). Divergence, the splitter and the noise's onset as in advance_heun.
    """
    b = wp.tid()
    if status[b] != STATUS_OK:
        return
    n_drop = pos.shape[1]
    cap = hist.shape[2]
    depth = accel.shape[2]
    for n in range(step0, step0 + n_steps):
        for i in range(n_drop):
            hist[b, i, n % cap] = pos[b, i]  # lag 0 of the sum, and the ring's newest step
        push0 = wp.vec2d(wp.float64(0.0), wp.float64(0.0))
        push1 = push0
        if n_drop == 2:
            pp0, pp1 = history_push_pair(b, pos[b, 0], pos[b, 1], hist, n, q)
            push0 = pp0
            push1 = pp1
        order = known[b] + 1
        bad = int(0)
        for i in range(n_drop):
            push = push0
            if n_drop != 2:
                push = history_force(b, i, pos[b, i], hist, n, q)
            elif i == 1:
                push = push1
            a = beta[i] * push * (wp.float64(1.0) / kappa[i])
            v = vel[b, i]
            dv = wv[i, order - 1, 0] * a
            dr = wr[i, order - 1, 0] * a
            for m in range(1, order):
                old = accel[b, i, (n - m) % depth]
                dv = dv + wv[i, order - 1, m] * old
                dr = dr + wr[i, order - 1, m] * old
            accel[b, i, n % depth] = a
            if noise_sigma[b] > wp.float64(0.0) and n >= noise_on[b]:
                g, h = noise_kicks(noise_key[b], n - cap, i, n_drop)
                dv = dv + g * (noise_sigma[b] * ou[i, 0])
                dr = dr + (g * ou[i, 1] + h * ou[i, 2]) * noise_sigma[b]
            pos[b, i] = pos[b, i] + drift[i] * v + dr
            v_new = decay[i] * v + dv
            vel[b, i] = v_new
            speed = wp.length(v_new)
            if speed > speed_limit or wp.isnan(speed):
                bad = 1
        known[b] = wp.min(order, depth)
        note_encounter(b, n, pos, noise_on, encounter2)
        if bad != 0:
            status[b] = STATUS_DIVERGED
            return
        if split_once(b, pos, vel, hist, split_flip, split_done, split_halfwidth) != 0:
            known[b] = 0  # the force's past no longer continues into its future
