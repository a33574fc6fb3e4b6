"""Early stop of decided pairs: the bound of docs/model.md section 5.3.

A pair that has stayed far apart and receding for a sustained interval stops stepping once the
largest change its partner's wave can still force on the pair's relative velocity, now or later,
is below half the pair's recession speed, so that the separation keeps growing. Units: lengths
in 1/k_F, time in T_F M_e, speeds in 1/(k_F T_F M_e).

The bound, for droplet i with partner j. A pair is watched from the first check at which it is
at least STOP_MIN_DISTANCE apart and receding; it stays watched while every later check finds it
so; d_lo and w_lo are the smallest separation and recession speed seen at the checks since then.

1. Envelope (any partner heading). |J_1(x)|, |J_0(x)| <= B / sqrt(x) for x > 0. With
   u = alpha_hat rho^2 / (z + eps) the partner integrand's size is |J_1 + (2u/rho) J_0| e^-u
   <= g(rho, z) = (B / sqrt(rho)) (1 + 2u/rho) e^-u, at most B / sqrt(rho) and decreasing in
   rho for rho >= 1. The partner's past point at lag z is at least rho_min = d - V_j z away, so
   |F_partner| <= A(d) = beta int_0^W e^-z g(rho_min, z) dz; A decreases as d grows.
2. Impulse. Far away the partner force oscillates with period 2 pi in d under that envelope while
   d grows at no less than w; every partial integral of such an oscillation is at most
   2 A / w (integration by parts), for each component of the force, sideways and in-line.
3. Whole response. A free walker's velocity answers a push through its impulse responses h
   (:func:`hom.free_walker.impulse_responses`, sideways and in-line). For a force F with partial
   integrals I(s), v(t) = h(0) I(t) + int h'(t - s) I(s) ds, so |v(t)| <= R sup |I| with
   R = |h(0)| + TV(h): the total variation, which includes the sideways overshoot (h jumps to
   1/kappa before it settles at 1/M) and the in-line (speed) response. The response still to
   come, after now, to the forces since the pair was first watched is at most 2 R sup |I|
   (what it is now and what it will be, each at most R sup |I|).
4. Forces from before the watch. Their response still to come is at most
   F_max int_S^inf TV(h on [s, inf)) ds, with S the time watched and F_max the largest force a
   partner can exert (the responses have settled by S: :data:`STOP_SUSTAIN`).
5. No rebinding. With P_i the sum of 3 and 4 for droplet i, taken with 2 A(d_lo) / (w_lo / 2),
   the relative velocity changes by at most P_1 + P_2. When that is below w_lo / 2 the
   recession speed stays above w_lo / 2 forever (which is what step 2 assumed), so the
   separation keeps growing. The pair stops when P_1 + P_2 < w_lo / 2, it has been watched for
   STOP_SUSTAIN, and each droplet's heading and speed change by at most STOP_MAX_LINEAR_TURN
   (the linear order of 3).
6. No droplet stops while a beam-splitter crossing is ahead of it: with the splitter on, each
   droplet must have crossed already, or be outside the strip and moving away from it.

The argument needs a free walker whose response to a push settles (a walker stable to pushes)
and two droplets; where it does not hold, :func:`covers` says why and the early stop is off
there.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from hom.free_walker import RESPONSE_HORIZON, impulse_responses
from hom.params import ModelParams

#: Pairs are checked every STOP_CHECK_EVERY [T_F M_e] and watched only while at least
#: STOP_MIN_DISTANCE [1/k_F] apart (twice the classifier's unbound separation) and receding.
STOP_CHECK_EVERY = 5.0
STOP_MIN_DISTANCE = 60.0
#: A pair must have been watched this long [T_F M_e] (one history window) before it may stop.
STOP_SUSTAIN = 20.0
#: Largest heading change [rad] (and relative speed change) for which linear response is used.
STOP_MAX_LINEAR_TURN = math.pi / 8.0
#: sup over x > 0 of sqrt(x) |J_1(x)| and sqrt(x) |J_0(x)| is below this (tests/test_early_stop.py)
BESSEL_ENVELOPE = 0.83
#: sup over x of |J_1(x)| is below this (0.5819; tests/test_early_stop.py)
BESSEL_J1_MAX = 0.59
#: A response whose total variation over the horizon's second half exceeds this fraction of
#: its whole has not settled: the walker is unstable or barely stable to pushes.
SETTLED_FRACTION = 1e-3
#: Lag nodes of the envelope integral of step 1 (Simpson's rule on [0, W]).
_LAG_NODES = 401


@dataclass(frozen=True)
class WalkerResponse:
    """Step 3-4 numbers of one free walker. sideways, inline: R = |h(0)| + TV(h) [1/(k_F T_F M_e)
    per unit impulse]; sideways_tail, inline_tail: int_S^inf TV(h on [s, inf)) ds [per unit
    force]; settled: both responses settle within the horizon."""

    speed: float
    sideways: float
    inline: float
    sideways_tail: float
    inline_tail: float
    settled: bool


def _total_variation(h: np.ndarray) -> float:
    return float(abs(h[0]) + np.abs(np.diff(h)).sum())


def _tail_integral(t: np.ndarray, h: np.ndarray, start: float) -> float:
    jumps = np.abs(np.diff(h))
    remaining = np.cumsum(jumps[::-1])[::-1]  # TV of h on [t_k, horizon]
    dt = t[1] - t[0]
    return float(remaining[t[:-1] >= start].sum() * dt)


def _settled(h: np.ndarray) -> bool:
    half = np.abs(np.diff(h[h.size // 2:])).sum()
    return bool(np.isfinite(half) and half <= SETTLED_FRACTION * _total_variation(h))


@functools.lru_cache(maxsize=512)
def _response(kappa: float, beta: float, alpha_hat: float, memory: float) -> WalkerResponse:
    own = ModelParams(kappa=kappa, beta=beta, alpha_hat=alpha_hat, memory=memory)
    t, side, inline = impulse_responses(own)
    with np.errstate(over="ignore", invalid="ignore"):
        settled = _settled(side) and _settled(inline)
        return WalkerResponse(own.speed, _total_variation(side), _total_variation(inline),
                              _tail_integral(t, side, STOP_SUSTAIN), _tail_integral(t, inline, STOP_SUSTAIN),
                              settled)


def walker_response(own) -> WalkerResponse:
    """Steps 3-4 for one droplet alone (ModelParams of a walking droplet)."""
    return _response(own.kappa, own.beta, own.alpha_hat, own.memory)


def covers(params, n_droplets: int = 2) -> str | None:
    """None when the bound holds for these parameters (ModelParams or DropletParams); otherwise
    the reason it does not."""
    if n_droplets != 2:
        return f"{n_droplets} droplets (the bound is for pairs)"
    drops = params.per_droplet(n_droplets)
    for i in range(n_droplets):
        own = drops.own(i)
        if not own.walks:
            return "the droplet does not walk"
        if not walker_response(own).settled:
            return (f"the walker's response to a push has not settled by t = {RESPONSE_HORIZON:g} (a walker "
                    "unstable to pushes)")
    return None


def partner_envelope(d: np.ndarray, partner_speed: np.ndarray, beta: float, alpha_hat: float, memory: float,
                     history: float) -> np.ndarray:
    """Step 1: bound A [1/(k_F T_F M_e) per kappa] on the force of a partner whose wave pushes
    with ``beta`` at separation d [n] (partner_speed [n])."""
    z = np.linspace(0.0, history, _LAG_NODES)
    w = np.full(_LAG_NODES, 2.0)
    w[1::2] = 4.0
    w[0] = w[-1] = 1.0
    w *= (z[1] - z[0]) / 3.0
    rho = np.maximum(np.asarray(d)[:, None] - np.asarray(partner_speed)[:, None] * z[None, :], 2.0)
    u = alpha_hat * rho * rho / (z[None, :] + 1.0 / memory)
    damping = (1.0 + 2.0 * u / rho) * np.exp(-u)  # <= 1, and decreasing in rho for rho >= 1
    return beta * BESSEL_ENVELOPE * (w * np.exp(-z) * damping / np.sqrt(rho)).sum(axis=1)


#: The envelope's table (:func:`partner_envelope_bound`): separations from STOP_MIN_DISTANCE
#: every ENVELOPE_TABLE_STEP up to ENVELOPE_TABLE_FINE [1/k_F], then ENVELOPE_TABLE_COARSE nodes
#: spaced geometrically up to ENVELOPE_TABLE_MAX (beyond it: computed).
ENVELOPE_TABLE_STEP = 0.25
ENVELOPE_TABLE_FINE = 316.0
ENVELOPE_TABLE_COARSE = 200
ENVELOPE_TABLE_MAX = 2048.0


@functools.lru_cache(maxsize=256)
def _envelope_table(partner_speed: float, beta: float, alpha_hat: float, memory: float, history: float):
    d = np.concatenate([np.arange(STOP_MIN_DISTANCE, ENVELOPE_TABLE_FINE, ENVELOPE_TABLE_STEP),
                        np.geomspace(ENVELOPE_TABLE_FINE, ENVELOPE_TABLE_MAX, ENVELOPE_TABLE_COARSE)])
    return d, partner_envelope(d, np.full(d.size, partner_speed), beta, alpha_hat, memory, history)


def partner_envelope_bound(d: np.ndarray, partner_speed: float, beta: float, alpha_hat: float, memory: float,
                           history: float) -> np.ndarray:
    """An upper bound on :func:`partner_envelope` at separations d [n] >= STOP_MIN_DISTANCE, read
    from a table per parameters: the envelope decreases with d (rho = max(d - V z, 2) grows with
    it, and the damping and 1/sqrt(rho) fall), so its value at the table's node just below d
    bounds it. Beyond the table it is computed."""
    grid, table = _envelope_table(float(partner_speed), float(beta), float(alpha_hat), float(memory), float(history))
    d = np.asarray(d, dtype=float)
    k = np.searchsorted(grid, d, side="right") - 1
    inside = (k >= 0) & (d <= grid[-1])
    out = np.empty(d.shape)
    out[inside] = table[k[inside]]
    if not inside.all():
        out[~inside] = partner_envelope(d[~inside], np.full(int((~inside).sum()), partner_speed), beta, alpha_hat,
                                        memory, history)
    return out


def largest_partner_force(beta: float, alpha_hat: float, memory: float) -> float:
    """F_max of step 4: |J_1| <= 0.59 and 2 c rho |J_0| e^(-c rho^2) <= sqrt(2 c) e^(-1/2) with
    c = alpha_hat / (z + eps) <= alpha_hat M_e, under int e^-z dz = 1."""
    return beta * (BESSEL_J1_MAX + math.sqrt(2.0 * alpha_hat * memory) * math.exp(-0.5))


def pending_changes(d_lo: np.ndarray, w_lo: np.ndarray, params, history: float):
    """Steps 1-4 for watched pairs: (P [n, 2] bound on each droplet's velocity change still to
    come, turn [n, 2] its largest heading or relative speed change)."""
    drops = params.per_droplet(2)
    responses = [walker_response(drops.own(i)) for i in range(2)]
    speeds = np.array([r.speed for r in responses])
    floor = 0.5 * np.asarray(w_lo)
    with np.errstate(divide="ignore", invalid="ignore"):
        change, turn = [], []
        for i, r in enumerate(responses):
            j = 1 - i
            a = partner_envelope_bound(d_lo, speeds[j], drops.beta[i][j], drops.alpha_hat, drops.memory, history)
            impulse = np.where(floor > 0, 2.0 * a / floor, np.inf)
            f_max = largest_partner_force(drops.beta[i][j], drops.alpha_hat, drops.memory)
            change.append(2.0 * (r.sideways + r.inline) * impulse + f_max * (r.sideways_tail + r.inline_tail))
            turn.append(2.0 * max(r.sideways, r.inline) * impulse / r.speed)
    return np.stack(change, axis=1), np.stack(turn, axis=1)


def bound_holds(d_lo: np.ndarray, w_lo: np.ndarray, params, history: float = 20.0) -> np.ndarray:
    """Step 5 for pairs watched long enough: True where they can no longer rebind."""
    change, turn = pending_changes(d_lo, w_lo, params, history)
    return np.all(turn <= STOP_MAX_LINEAR_TURN, axis=1) & (change.sum(axis=1) < 0.5 * np.asarray(w_lo))


def separation_and_recession(pos: np.ndarray, vel: np.ndarray):
    """d [n] and w = d' [n] of pairs pos, vel [n, 2, 2]."""
    rel = pos[:, 1] - pos[:, 0]
    d = np.linalg.norm(rel, axis=-1)
    w = np.einsum("ni,ni->n", rel, vel[:, 1] - vel[:, 0]) / np.maximum(d, 1e-300)
    return d, w


def splitter_ahead(pos: np.ndarray, vel: np.ndarray, split_done: np.ndarray, halfwidth: float) -> np.ndarray:
    """Step 6: pairs [trajectory] with a droplet that may still enter the strip |x| < halfwidth."""
    if halfwidth <= 0.0:
        return np.zeros(pos.shape[0], dtype=bool)
    x, vx = pos[..., 0], vel[..., 0]
    clear = (split_done != 0) | ((np.abs(x) >= halfwidth) & (x * vx >= 0.0))
    return ~np.all(clear, axis=1)


class StopWatch:
    """Watches n pairs across checks and says which can no longer rebind (steps 1-6).

    ``check(t, pos, vel)`` is called every STOP_CHECK_EVERY with pos, vel [n, 2, 2]; it returns
    the pairs [n] (bool) that pass now. Where :func:`covers` fails nothing ever passes.
    """

    def __init__(self, params, n: int, *, history: float = 20.0, split_halfwidth: float = 0.0):
        self.params = params
        self.history = history
        self.split_halfwidth = split_halfwidth
        self.active = covers(params, 2) is None
        self.since = np.full(n, np.nan)  # time the pair was first watched (NaN: not watched)
        self.d_lo = np.full(n, np.inf)
        self.w_lo = np.full(n, np.inf)

    def check(self, t: float, pos: np.ndarray, vel: np.ndarray, split_done: np.ndarray | None = None) -> np.ndarray:
        n = pos.shape[0]
        if not self.active or pos.shape[1] != 2:
            return np.zeros(n, dtype=bool)
        d, w = separation_and_recession(pos, vel)
        far = (d >= STOP_MIN_DISTANCE) & (w > 0)
        start = far & np.isnan(self.since)
        self.since[start] = t
        self.since[~far] = np.nan
        self.d_lo = np.where(far, np.minimum(self.d_lo, d), np.inf)
        self.w_lo = np.where(far, np.minimum(self.w_lo, w), np.inf)
        ready = far & (t - self.since >= STOP_SUSTAIN - 1e-9)
        if self.split_halfwidth > 0.0:
            done = np.zeros(pos.shape[:2], dtype=int) if split_done is None else split_done
            ready &= ~splitter_ahead(pos, vel, done, self.split_halfwidth)
        safe = np.zeros(n, dtype=bool)
        if ready.any():
            safe[ready] = bound_holds(self.d_lo[ready], self.w_lo[ready], self.params, self.history)
        return safe
