"""Early stop of decided pairs: the bound of docs/model.md section 5.3.

A pair that is far apart and receding stops stepping once the largest change its partner's wave
can still force on the pair's relative velocity is below the pair's recession speed, so that the
separation keeps growing. Units: lengths in 1/k_F, time in T_F M_e, speeds in 1/(k_F T_F M_e).

The bound, for droplet i with partner j at separation d and recession speed w = d' > 0:

1. Envelope (no partner heading needed). |J_1(x)|, |J_0(x)| <= B / sqrt(x) for x > 0. With
   u = alpha_hat rho^2 / (z + eps) the partner integrand's size is |J_1 + (2u/rho) J_0| e^-u
   <= g(rho, z) = (B / sqrt(rho)) (1 + 2u/rho) e^-u, which is at most B / sqrt(rho) (damping
   only lowers it) and decreases in rho for rho >= 1. The partner's past point at lag z is at
   least rho_min = d - V_j z away, so |F_partner| <= A = beta int_0^W e^-z g(rho_min, z) dz,
   whatever its heading; with alpha_hat = 0 that is beta B int_0^W e^-z rho_min^(-1/2) dz.
2. Future impulse. Far away the partner force oscillates with period 2 pi in d under that
   envelope while d grows at w; for an oscillation with a decreasing envelope every partial
   integral is at most 2 A / w (integration by parts), so the sideways impulse still to come is
   at most 2 A / w.
3. Turn. A sideways impulse I turns a walker's heading by I / (V M) at linear order, with M the
   sideways (zero-frequency) effective mass of the walker, kappa plus the wave's added mass
   (:func:`hom.free_walker.sideways_mass`; kappa + beta / (2 (1 + V^2)^{3/2}) at alpha_hat = 0). So
   droplet i turns by at most b_i = 2 A_i / (w V_i M).
4. Rebinding needs the separation to stop growing. Turning both headings by at most b_1, b_2
   changes the relative velocity by at most V_1 b_1 + V_2 b_2; the separation keeps growing
   while that stays below w (for straight walkers w only grows as they part). The pair stops
   when V_1 b_1 + V_2 b_2 < w and each b_i <= STOP_MAX_LINEAR_TURN (the linear order of 3).
   For two walkers parting at an opening angle theta, w = 2 V sin(theta / 2): each may turn by
   about half the opening angle, not by a fixed amount.
5. No droplet stops while a beam-splitter crossing is ahead of it: with the splitter on, each
   droplet must have crossed already, or be outside the strip and moving away from it.

The argument needs M > 0 (a walker stable to sideways pushes) and two droplets; where it does
not hold, :func:`covers` says why and the early stop is off there.
"""

from __future__ import annotations

import math

import numpy as np

from hom.free_walker import sideways_mass

#: Pairs are checked every STOP_CHECK_EVERY [T_F M_e] and only at least STOP_MIN_DISTANCE
#: [1/k_F] apart (twice the classifier's unbound separation).
STOP_CHECK_EVERY = 5.0
STOP_MIN_DISTANCE = 60.0
#: Largest heading change [rad] for which step 3's linear response is used.
STOP_MAX_LINEAR_TURN = math.pi / 8.0
#: sup over x > 0 of sqrt(x) |J_1(x)| and sqrt(x) |J_0(x)| is below this (tests/test_early_stop.py)
BESSEL_ENVELOPE = 0.83
#: Lag nodes of the envelope integral of step 1 (Simpson's rule on [0, W]).
_LAG_NODES = 401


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
        if sideways_mass(own) <= 0.0:
            return (f"sideways effective mass {sideways_mass(own):.3g} <= 0 (the walker is unstable to "
                    "sideways pushes)")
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


def turn_bounds(pos: np.ndarray, vel: np.ndarray, params, history: float):
    """Steps 1-3 for pairs pos, vel [trajectory, 2, 2]: (b [trajectory, 2] largest future heading
    change of each droplet [rad], speeds [trajectory, 2], w [trajectory] recession speed, d)."""
    drops = params.per_droplet(2)
    rel = pos[:, 1] - pos[:, 0]
    d = np.linalg.norm(rel, axis=-1)
    w = np.einsum("ni,ni->n", rel, vel[:, 1] - vel[:, 0]) / np.maximum(d, 1e-300)
    speeds = np.linalg.norm(vel, axis=-1)
    mass = np.array([sideways_mass(drops.own(i)) for i in range(2)])
    envelope = np.stack([partner_envelope(d, speeds[:, 1 - i], drops.beta[i][1 - i], drops.alpha_hat, drops.memory,
                                          history) for i in range(2)], axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        b = np.where((w > 0)[:, None], 2.0 * envelope / (w[:, None] * np.maximum(speeds, 1e-300) * mass), np.inf)
    return b, speeds, w, d


def splitter_ahead(pos: np.ndarray, vel: np.ndarray, split_done: np.ndarray, halfwidth: float) -> np.ndarray:
    """Step 5: pairs [trajectory] with a droplet that may still enter the strip |x| < halfwidth."""
    if halfwidth <= 0.0:
        return np.zeros(pos.shape[0], dtype=bool)
    x, vx = pos[..., 0], vel[..., 0]
    clear = (split_done != 0) | ((np.abs(x) >= halfwidth) & (x * vx >= 0.0))
    return ~np.all(clear, axis=1)


def decided(pos: np.ndarray, vel: np.ndarray, params, *, history: float = 20.0,
            split_done: np.ndarray | None = None, split_halfwidth: float = 0.0) -> np.ndarray:
    """Pairs [trajectory] that can no longer rebind by the bound above (False where it does not
    apply). pos, vel [trajectory, 2, 2]; params: ModelParams or DropletParams; split_done
    [trajectory, 2] (0/1) with the splitter on."""
    safe = np.zeros(pos.shape[0], dtype=bool)
    if pos.shape[1] != 2 or covers(params, pos.shape[1]) is not None:
        return safe
    rel = pos[:, 1] - pos[:, 0]
    d = np.linalg.norm(rel, axis=-1)
    # only pairs far apart and receding can pass: bound those alone (the same numbers, less work)
    far = (d >= STOP_MIN_DISTANCE) & (np.einsum("ni,ni->n", rel, vel[:, 1] - vel[:, 0]) > 0)
    if not far.any():
        return safe
    b, speeds, w, _ = turn_bounds(pos[far], vel[far], params, history)
    safe[far] = np.all(b <= STOP_MAX_LINEAR_TURN, axis=1) & ((speeds * b).sum(axis=1) < w)
    if split_halfwidth > 0.0:
        done = np.zeros(pos.shape[:2], dtype=int) if split_done is None else split_done
        safe &= ~splitter_ahead(pos, vel, done, split_halfwidth)
    return safe
