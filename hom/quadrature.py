"""Quadrature of the history integral over past lags z = l * dt (docs/model.md section 5).

The integrand of the history force is smooth in z and decays like exp(-z), so an end-corrected
(Gregory) trapezoid rule is accurate to O(h^6) on a uniform grid: the corrections remove the
Euler-Maclaurin terms at each tier's ends; at the far end of the window the integrand is below
the truncation tolerance and the sum is simply cut. The error of a tier of spacing h starting at
lag z scales like exp(-z) (h w)^6, w ~ sqrt(1 + V^2) the integrand's frequency, so older lags
can sit on coarser grids (:func:`auto_tiers`). A single tier of stride 1 is the brute-force sum
over every stored step, kept as the reference (``tiers="brute"``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# Gregory's coefficients for the forward-difference end correction, orders 1..5
_GREGORY = (1 / 12, -1 / 24, 19 / 720, -3 / 160, 863 / 60480)
#: Fewest intervals a tier may have (its two corrected ends must fit).
MIN_INTERVALS = 8
#: Constant of the tier error model err = C exp(-z) (h w)^6, bounding the rule on exp(-z) cos(w z)
#: (tests/test_quadrature.py); the margin on real trajectories is in tests/test_accuracy_guard.py.
ERROR_CONSTANT = 0.02
#: Coarsest spacing allowed, as h * w: well inside the Nyquist limit pi of the integrand.
MAX_H_OMEGA = 2.0
#: Margin on the integrand frequency sqrt(1 + V^2): droplets briefly outrun V in encounters.
OMEGA_MARGIN = 1.2


def _difference_weights(k: int) -> np.ndarray:
    """Coefficients of f_0..f_k in the k-th forward difference Delta^k f_0."""
    return np.array([(-1) ** (k - j) * math.comb(k, j) for j in range(k + 1)], dtype=float)


def end_correction() -> np.ndarray:
    """What to add (in units of h) to the unit weights at points 0..5 from an end: the
    trapezoid's half weight and Gregory's corrections up to fifth differences."""
    corr = np.zeros(len(_GREGORY) + 1)
    corr[0] = -0.5
    for k, g in enumerate(_GREGORY, start=1):
        corr[: k + 1] += g * _difference_weights(k)
    return corr


def gregory_weights(n_intervals: int, *, far_end: bool) -> np.ndarray:
    """Weights (in units of h) for n_intervals + 1 equally spaced points (start corrected)."""
    corr = end_correction()
    if n_intervals < len(corr) - 1:
        raise ValueError(f"need at least {len(corr) - 1} intervals, got {n_intervals}")
    w = np.ones(n_intervals + 1)
    w[: len(corr)] += corr
    if far_end:
        w[-len(corr):] += corr[::-1]
    return w


@dataclass(frozen=True)
class HistoryPlan:
    """Tiers, weights and ring size of the history quadrature.

    dt [T_F M_e]; tier_start: nominal first lag of each tier [steps]; tier_stride: spacing of
    each tier [steps], each dividing the next; n_last: intervals of the last tier;
    inv_zeps[l] = 1 / (l dt + 1/M_e); capacity: ring length [steps].
    """

    dt: float
    window: float
    tier_start: np.ndarray
    tier_stride: np.ndarray
    n_last: int
    inv_zeps: np.ndarray
    capacity: int

    @property
    def terms_per_source(self) -> float:
        """Mean number of history points summed per (droplet, source droplet) pair and stage
        (over the residues of the step; a node two tiers share counts once)."""
        return float(np.mean(self.residue_terms()[0]))

    @property
    def period(self) -> int:
        """Steps after which the tiers' nodes repeat: the largest stride (each divides the next)."""
        return int(self.tier_stride[-1])

    def residue_terms(self, lanes: int = 1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(count [period], lag [period, K] [steps], weight [period, K] [T_F M_e]) of the sum at
        every step s with s % period = r: count[r] terms, lag 0 first, each tier on the grid of
        absolute steps divisible by its stride (aligned to the next tier's grid at its far end),
        weight = Gregory weight x spacing x exp(-z); a node two tiers share appears once with the
        sum of their weights. count and K are padded to multiples of ``lanes`` with entries of
        lag 0 and weight 0."""
        starts, strides = [int(s) for s in self.tier_start], [int(m) for m in self.tier_stride]
        base = self.period * (self.capacity // self.period + 1)  # any step >= capacity will do
        rows = []
        for res in range(self.period):
            step = base + res
            lags, weights, l_start = [], [], 0
            for k, m in enumerate(strides):
                if k + 1 < len(strides):
                    nxt, m_next = starts[k + 1], strides[k + 1]
                    n = (nxt + (step - nxt) % m_next - l_start) // m
                    w = gregory_weights(n, far_end=True)
                else:
                    n = self.n_last
                    w = gregory_weights(n, far_end=False)
                lag = l_start + m * np.arange(n + 1)
                lags.append(lag)
                weights.append(self.dt * m * w * np.exp(-self.dt * lag))
                l_start += n * m
            lag, w = np.concatenate(lags), np.concatenate(weights)
            # a tier's far end is the next tier's first node: one node, both weights
            shared = np.flatnonzero(np.diff(lag) == 0)
            w[shared + 1] += w[shared]
            keep = np.ones(len(lag), dtype=bool)
            keep[shared] = False
            rows.append((lag[keep], w[keep]))
        count = np.array([-(-len(lag) // lanes) * lanes for lag, _ in rows], dtype=np.int32)
        lag = np.zeros((self.period, count.max()), dtype=np.int32)
        weight = np.zeros((self.period, count.max()))
        for r, (l, w) in enumerate(rows):
            lag[r, : len(l)], weight[r, : len(w)] = l, w
        return count, lag, weight

    def describe(self) -> str:
        parts = [f"z>={s * self.dt:.3g}: every {m} step(s)" for s, m in zip(self.tier_start, self.tier_stride)]
        return "; ".join(parts)

    def table(self, lanes: int = 1):
        """The tiers as the kernels read them: a :class:`hom.lagrule.NodeTable` of one-step
        stencils (each node reads its own stored step), one residue per step modulo period."""
        from hom.lagrule import NodeTable

        count, lag, weight = self.residue_terms()
        rows = [(lag[r, : count[r]].astype(int), np.ones((count[r], 1)), weight[r, : count[r]],
                 self.dt * lag[r, : count[r]]) for r in range(self.period)]
        return NodeTable.pack(self.dt, rows, stencil=1, lanes=lanes)


def auto_tiers(*, dt: float, window: float, speed: float, tol: float = 1e-8) -> list[tuple[float, int]]:
    """Tiers [(start z, stride)] whose modelled error stays below tol (relative to the force).

    Stride doubles from tier to tier; a tier of spacing h starts once
    C exp(-z) (h w)^6 <= tol, w = OMEGA_MARGIN sqrt(1 + V^2).
    """
    omega = OMEGA_MARGIN * math.sqrt(1.0 + speed * speed)
    tiers = [(0, 1)]  # (start lag [steps], stride)
    window_steps = window / dt
    while True:
        start, stride = tiers[-1]
        nxt = 2 * stride
        h = nxt * dt
        model = ERROR_CONSTANT * (h * omega) ** 6
        z = math.log(model / tol) if model > tol else 0.0
        lag = max(int(math.ceil(z / dt)), start + (MIN_INTERVALS + 1) * stride + nxt)
        if lag + MIN_INTERVALS * nxt > window_steps or h * omega > MAX_H_OMEGA:
            return [(s * dt, m) for s, m in tiers]
        tiers.append((lag, nxt))


def history_plan(*, dt: float, window: float, memory: float, tiers) -> HistoryPlan:
    """Build the quadrature. tiers: list of (start z [T_F M_e], stride [steps]) or "brute"."""
    if isinstance(tiers, str) and tiers == "brute":
        tiers = [(0.0, 1)]
    starts, strides = [], []
    for z, m in tiers:
        starts.append(int(round(z / dt)))
        strides.append(int(m))
    if starts[0] != 0:
        raise ValueError("the first tier must start at z = 0")
    for k in range(1, len(strides)):
        if strides[k] % strides[k - 1] or strides[k] <= strides[k - 1]:
            raise ValueError("each tier's stride must be a larger multiple of the previous one")
        if starts[k] - starts[k - 1] < (MIN_INTERVALS + 1) * strides[k - 1] + strides[k]:
            raise ValueError(f"tier {k} starts too soon after tier {k - 1}")
    window_steps = int(math.ceil(window / dt))
    last_start, last_stride = starts[-1], strides[-1]
    n_last = max(MIN_INTERVALS, int(math.ceil((window_steps - last_start) / last_stride)))
    max_lag = last_start + last_stride - 1 + n_last * last_stride
    capacity = max_lag + 1
    lags = np.arange(capacity + 1) * dt
    return HistoryPlan(
        dt=dt,
        window=window,
        tier_start=np.array(starts, dtype=np.int32),
        tier_stride=np.array(strides, dtype=np.int32),
        n_last=n_last,
        inv_zeps=1.0 / (lags + 1.0 / memory),
        capacity=capacity,
    )
