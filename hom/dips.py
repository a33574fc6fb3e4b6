"""HOM dips of a sweep and their uncertainties: where P(uncorrelated | tau) dips significantly,
how deep, how wide, how visible, which classes fill each dip, and an error on every number.

Detection (:func:`find_dips`) works on the counts k_t of uncorrelated runs among the n_t
classified ones at each tau (docs/user-guide/dataset.md, "How a dip is found"):

1. Each cell goes onto Anscombe's variance-stabilised scale y = arcsin sqrt((k + 3/8) / (n + 3/4)),
   whose standard deviation s = 1 / (2 sqrt(n + 1/2)) hardly depends on P.
2. Point j's score is how far it lies below the highest point in the errors of both,
   D_j = max_i (y_i - y_j) / sqrt(s_i^2 + s_j^2): the error at the candidate minimum counts, not
   only the one at the maximum.
3. The null is a dip-free curve: the same n_t, counts drawn Binomial(n_t, P0) independently at a
   flat level P0 (a parametric bootstrap of NULL_DRAWS curves, seeded). Its statistic is
   max_j D_j, the search over every tau, so the upward bias of a maximum over tau and the number
   of places a dip could be are both in it. P0 is not known: the p-value of a score is the
   largest over NULL_LEVELS levels spanning the Wilson interval of the pooled P at confidence
   1 - NULL_GAMMA, plus NULL_GAMMA (Berger & Boos 1994), so it holds whatever the true level.
4. A dip is a maximal run of tau whose points have p <= ALPHA and lie at least MIN_DEPTH below
   the curve's maximum. Its ``significance`` is the smallest p in the run. On a flat curve some
   point has p <= ALPHA with probability at most ALPHA: the false-dip rate is family-wise
   (tests/test_dips.py measures it, and the power).

Realisation k uses the same launch jitter at every tau, so cells of one curve are not
independent; the null treats them as independent, which overstates the noise of the range when
outcomes correlate across tau (the test is then conservative).

Geometry, on P = k / n: P_max = max P; the bottom is the points of the run within one Wilson error
of its lowest P, and the dip sits at the centre of its bottom; depth = P_max - P_min, visibility =
depth / P_max, width = full width at half depth (crossings interpolated linearly; ``open`` if a
side runs off the tau grid). A class fills a dip with its mean share of the missing probability
P_max - P over the dip's run; those above FILL_SHARE are named. With ``symmetric`` (P(tau) =
P(-tau), docs/model.md section 5.7) the curve is mirrored about tau = 0 first, so a dip that
touches tau = 0 sits at 0 with its full width and is not open.

Errors (:func:`bootstrap_dips`): whole realisations are resampled (the same k at every tau,
seeded), the dips found again with the original curve's null, and each resampled dip matched to
the nearest original dip whose half-depth span holds it; ``found`` is the share of resamples that
found it. The tau error is the bootstrap spread and the grid's resolution dtau / sqrt(12) added
in quadrature (a one-point bottom always resamples to the same grid point), the width's the
spread and its two crossings' dtau / sqrt(12) each. Depth and visibility errors are the larger
of the spread and the Wilson errors of the P_max and P_min cells propagated, so they are not zero
where a cell is 0/n or n/n.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import stats

#: Family-wise false-dip rate of the detector on a flat curve.
ALPHA = 0.05
#: A dip is at least this deep in P(uncorrelated), however significant.
MIN_DEPTH = 0.1
#: The flat-null parametric bootstrap: draws per level, levels across the pooled P's interval,
#: the confidence 1 - NULL_GAMMA of that interval (added to every p-value), and the seed.
NULL_DRAWS = 2000
NULL_LEVELS = 5
NULL_GAMMA = 0.001
NULL_SEED = 19981
#: Resamples of the realisation bootstrap, and its seed.
BOOTSTRAP_RESAMPLES = 200
BOOTSTRAP_SEED = 20180610
#: A class named as filling a dip holds at least this share of the missing probability.
FILL_SHARE = 0.2
#: The numbers of a dip that get an error.
MEASURES = ("tau", "depth", "width", "visibility")


def wilson_half_width(k, n, z: float = 1.0):
    """Half the width of the Wilson score interval for k successes in n trials (z sigma); not
    zero at k = 0 or k = n: 1 / (2 (n + 1)) there at z = 1."""
    with np.errstate(invalid="ignore", divide="ignore"):
        p = k / n
        return z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1.0 + z * z / n)


def class_fraction(codes: np.ndarray, code: int) -> np.ndarray:
    """P(code | tau) from one block's outcome codes [tau, realisation] (negative: unclassified)."""
    n = (codes >= 0).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return (codes == code).sum(axis=1) / n


def anscombe(k, n):
    """Anscombe's variance-stabilised proportion arcsin sqrt((k + 3/8) / (n + 3/4))."""
    return np.arcsin(np.sqrt((np.asarray(k, float) + 0.375) / (np.asarray(n, float) + 0.75)))


def depth_scores(k, n) -> np.ndarray:
    """D_j = max_i (y_i - y_j) / sqrt(s_i^2 + s_j^2) on Anscombe's scale, k [..., tau], n [tau]."""
    y = anscombe(k, n)
    s2 = 0.25 / (np.asarray(n, float) + 0.5)
    if np.all(s2 == s2[0]):  # equal n: the same formula, the highest point being every i's best
        return (y.max(axis=-1, keepdims=True) - y) / np.sqrt(2.0 * s2[0])
    gap = (y[..., :, None] - y[..., None, :]) / np.sqrt(s2[:, None] + s2[None, :])
    return gap.max(axis=-2)


@dataclass(frozen=True)
class FlatNull:
    """The null distribution of max_j D_j for a curve with n [tau] classified runs per tau, at
    each of ``levels`` (sorted draws [level, NULL_DRAWS])."""

    levels: np.ndarray
    draws: np.ndarray

    @classmethod
    def of(cls, k, n, *, draws: int = NULL_DRAWS, seed: int = NULL_SEED) -> "FlatNull":
        """The null of the curve k [tau] of n [tau]: flat levels across the Wilson interval (at
        confidence 1 - NULL_GAMMA) of the pooled P, the same random numbers at every level."""
        k_all, n_all = float(np.sum(k)), float(np.sum(n))
        z = float(stats.norm.isf(NULL_GAMMA / 2))
        lo = max(0.0, float(_wilson_centre(k_all, n_all, z) - wilson_half_width(k_all, n_all, z)))
        hi = min(1.0, float(_wilson_centre(k_all, n_all, z) + wilson_half_width(k_all, n_all, z)))
        levels = np.linspace(lo, hi, NULL_LEVELS)
        u = np.random.default_rng(seed).random((draws, len(n)))
        counts = np.stack([_binomial_quantiles(u, np.asarray(n), q) for q in levels])
        return cls(levels=levels, draws=np.sort(depth_scores(counts, n).max(axis=-1), axis=-1))

    def p_value(self, score) -> np.ndarray:
        """The largest over the levels of P(max_j D_j >= score | flat), plus NULL_GAMMA."""
        score = np.atleast_1d(np.asarray(score, float))
        b = self.draws.shape[1]
        above = b - np.stack([np.searchsorted(d, score - 1e-12, side="left") for d in self.draws])
        return np.minimum(1.0, (1.0 + above.max(axis=0)) / (b + 1.0) + NULL_GAMMA)


def _binomial_quantiles(u, n, q):
    """Binomial(n_t, q) counts from uniforms u [draw, t] by inversion (the same u at every q)."""
    out = np.empty(u.shape)
    for size in np.unique(n):
        cdf = stats.binom.cdf(np.arange(int(size) + 1), int(size), q)
        cols = n == size
        out[:, cols] = np.minimum(np.searchsorted(cdf, u[:, cols], side="left"), size)
    return out


def _wilson_centre(k, n, z):
    return (k / n + z * z / (2 * n)) / (1.0 + z * z / n)


def _crossing(t0, p0, t1, p1, level):
    """tau where the straight line from (t0, p0) to (t1, p1) meets ``level``."""
    if p1 == p0:
        return 0.5 * (t0 + t1)
    return t0 + (level - p0) * (t1 - t0) / (p1 - p0)


def _runs(mask):
    """[start, stop) of each maximal run of True in mask."""
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)))


def mirrored(tau, *columns):
    """tau [n] (tau[0] = 0) and each column [n, ...] extended to -tau[n-1] ... tau[n-1] by P(tau) =
    P(-tau): the mirror image of tau[1:] first."""
    tau = np.asarray(tau, float)
    out = [np.concatenate([-tau[:0:-1], tau])]
    for c in columns:
        c = np.asarray(c)
        out.append(np.concatenate([c[:0:-1], c]))
    return out


def can_mirror(tau) -> bool:
    """A tau grid that starts at 0 and increases: mirroring it doubles the curve without gaps."""
    tau = np.asarray(tau, float)
    return tau.size > 1 and abs(tau[0]) < 1e-12 and bool(np.all(np.diff(tau) > 0))


def find_dips(tau, k_unc, n, *, class_counts=None, symmetric: bool = False, min_depth: float = MIN_DEPTH,
              alpha: float = ALPHA, null: FlatNull | None = None):
    """The significant dips of an uncorrelated-probability curve (the rules of this module's
    docstring).

    Args:
        tau: path differences [lambda_F], shape [t].
        k_unc: uncorrelated runs at each tau [t]; n: classified runs there [t] (0: no data).
        class_counts: {class: runs in the class [t]}, to name the classes that fill each dip.
        symmetric: P(tau) = P(-tau) holds (tau must start at 0; ignored otherwise).
        min_depth, alpha: a dip is at least min_depth deep and its points have p <= alpha.
        null: the flat null to test against (default: this curve's, :meth:`FlatNull.of`).
    Returns:
        A list of dicts, one per dip (tau >= 0 on a mirrored curve): tau, p_min, p_max, depth,
        visibility, width, tau_left, tau_right [lambda_F], open, mirrored, significance (p-value), the
        Wilson errors of its P_max and P_min cells (err_max, err_min), classes (named, largest
        share first) and shares {class: share}.
    """
    tau, k, n = np.asarray(tau, float), np.asarray(k_unc, float), np.asarray(n, float)
    have = n > 0
    if have.sum() < 2:
        return []
    null = null or FlatNull.of(k[have], n[have])
    p_point = np.ones(len(tau))
    p_point[have] = null.p_value(depth_scores(k[have], n[have]))
    with np.errstate(invalid="ignore", divide="ignore"):
        p = np.where(have, k / n, np.nan)
    err = wilson_half_width(k, n)
    counts = {c: np.asarray(v, float) for c, v in (class_counts or {}).items()}
    mirror = bool(symmetric and can_mirror(tau))
    if mirror:
        tau, p, err, p_point, n, *cols = mirrored(tau, p, err, p_point, n, *counts.values())
        counts = dict(zip(counts, cols))
    k_max = int(np.nanargmax(p))
    p_max = float(p[k_max])
    deep = np.where(np.isfinite(p), p_max - p >= min_depth - 1e-12, False)
    dips = []
    for start, stop in _runs((p_point <= alpha) & deep):
        run = np.arange(start, stop)
        dip = _geometry(tau, p, err, run, p_max)
        dip.update(significance=float(p_point[run].min()), err_max=float(err[k_max]), mirrored=mirror)
        if mirror and dip["tau"] < -1e-12:
            continue  # the mirror image of a dip at positive tau
        if counts:
            missing = np.maximum(p_max - p[run], 1e-12)
            shares = {c: float(np.mean(v[run] / n[run] / missing)) for c, v in counts.items()}
            dip["shares"] = shares
            dip["classes"] = [c for c, s in sorted(shares.items(), key=lambda kv: -kv[1]) if s > FILL_SHARE]
        dips.append(dip)
    return dips


def _geometry(tau, p, err, run, p_max) -> dict:
    """Position, depth, width and visibility of the dip on ``run`` (indices into tau)."""
    k_min = int(run[np.argmin(p[run])])
    p_min = float(p[k_min])
    bottom = run[p[run] <= p_min + float(err[k_min]) + 1e-12]
    half = p_max - 0.5 * (p_max - p_min)
    left = right = k_min
    while left > 0 and p[left - 1] < half:
        left -= 1
    while right < len(p) - 1 and p[right + 1] < half:
        right += 1
    open_left = left == 0 and p[0] < half
    open_right = right == len(p) - 1 and p[-1] < half
    t_left = tau[0] if open_left else _crossing(tau[left - 1], p[left - 1], tau[left], p[left], half)
    t_right = tau[-1] if open_right else _crossing(tau[right], p[right], tau[right + 1], p[right + 1], half)
    centre = 0.5 * float(tau[bottom[0]] + tau[bottom[-1]])
    return {"tau": 0.0 if abs(centre) < 1e-12 else centre, "p_min": p_min, "p_max": p_max,
            "depth": p_max - p_min, "visibility": (p_max - p_min) / p_max if p_max > 0 else np.nan,
            "width": float(t_right - t_left), "tau_left": float(t_left), "tau_right": float(t_right),
            "open": bool(open_left or open_right), "err_min": float(err[k_min]), "classes": [], "shares": {}}


def curve_dips(codes: np.ndarray, tau, classes: list[str], *, codes_of: dict[str, int], **kwargs):
    """:func:`find_dips` of one block's outcome codes [tau, realisation] (negative: unclassified)."""
    n = (codes >= 0).sum(axis=1)
    counts = {c: (codes == codes_of[c]).sum(axis=1) for c in classes if c not in ("uncorrelated", "unresolved")}
    return find_dips(tau, (codes == codes_of["uncorrelated"]).sum(axis=1), n, class_counts=counts, **kwargs)


def _matching(dip, resampled):
    inside = [d for d in resampled if dip["tau_left"] - 1e-9 <= d["tau"] <= dip["tau_right"] + 1e-9]
    return min(inside, key=lambda d: abs(d["tau"] - dip["tau"])) if inside else None


def tau_step(tau) -> float:
    """The grid's resolution [lambda_F]: its median spacing (0 for a single tau)."""
    tau = np.asarray(tau, float)
    return float(np.median(np.diff(tau))) if tau.size > 1 else 0.0


def wilson_floor(dip: dict) -> dict:
    """The Wilson errors of a dip's P_max and P_min cells propagated to its depth and visibility."""
    e_max, e_min, p_max, p_min = dip["err_max"], dip["err_min"], dip["p_max"], dip["p_min"]
    vis = np.hypot(e_min / p_max, p_min * e_max / p_max**2) if p_max > 0 else np.nan
    return {"depth": float(np.hypot(e_max, e_min)), "visibility": float(vis)}


def bootstrap_dips(codes: np.ndarray, tau, classes: list[str], *, codes_of: dict[str, int],
                   resamples: int = BOOTSTRAP_RESAMPLES, seed: int = BOOTSTRAP_SEED, **kwargs) -> list[dict]:
    """The dips of one block (codes [tau, realisation]) with an error on each number (this
    module's docstring): ``<measure>_error`` for tau, depth, width, visibility, ``share_errors``
    {class: error}, ``found`` (share of resamples that found the dip) and ``tau_step``."""
    codes = np.asarray(codes)
    n = (codes >= 0).sum(axis=1)
    have = n > 0
    if have.sum() < 2:
        return []
    k = (codes == codes_of["uncorrelated"]).sum(axis=1)
    null = FlatNull.of(k[have], n[have])
    dips = curve_dips(codes, tau, classes, codes_of=codes_of, null=null, **kwargs)
    if not dips:
        return dips
    rng = np.random.default_rng(seed)
    n_real = codes.shape[1]
    draws = {id(d): [] for d in dips}
    for _ in range(resamples):
        again = curve_dips(codes[:, rng.integers(0, n_real, size=n_real)], tau, classes, codes_of=codes_of,
                           null=null, **kwargs)
        for d in dips:
            m = _matching(d, again)
            if m is not None:
                draws[id(d)].append(m)
    grid = tau_step(tau) / np.sqrt(12.0)
    for d in dips:
        found = draws[id(d)]
        d["found"] = len(found) / resamples if resamples else np.nan
        d["tau_step"] = tau_step(tau)
        spread = {key: float(np.std([m[key] for m in found], ddof=1)) if len(found) > 1 else 0.0 for key in MEASURES}
        floor = wilson_floor(d)
        d["tau_error"] = float(np.hypot(spread["tau"], grid))
        d["width_error"] = float(np.hypot(spread["width"], np.sqrt(2.0) * grid))
        d["depth_error"] = max(spread["depth"], floor["depth"])
        d["visibility_error"] = max(spread["visibility"], floor["visibility"])
        d["share_errors"] = {c: float(np.std([m["shares"][c] for m in found], ddof=1)) if len(found) > 1 else np.nan
                             for c in d["shares"]}
    return dips


#: Flat curves per (level, realisations, tau count) of :func:`flat_false_dip_rates`.
FLAT_CURVES = 150


def flat_false_dip_rates(levels=(0.5, 0.7, 0.9, 0.95, 0.99), sizes=(30, 90), counts=(11, 19),
                         curves: int = FLAT_CURVES, seed: int = 7) -> dict:
    """The detector on dip-free data: {(P, n, tau count): share of flat curves (k ~ Binomial(n, P)
    at every tau, seeded) in which :func:`find_dips` finds a dip}."""
    rng = np.random.default_rng(seed)
    rates = {}
    for t in counts:
        tau = np.linspace(0.0, 2.86, t)
        for n in sizes:
            for p in levels:
                hits = sum(bool(find_dips(tau, rng.binomial(n, p, size=t), np.full(t, n))) for _ in range(curves))
                rates[(p, n, t)] = hits / curves
    return rates


def dip_power(levels=(0.6, 0.8, 0.95, 1.0), counts=(11, 19), n: int = 30, depth: float = 0.5, curves: int = 100,
              seed: int = 11) -> dict:
    """The detector on known dips: {(P, tau count): share of curves with a dip of ``depth`` over
    two adjacent tau at a random place (n runs per tau, seeded) in which a dip is found there}."""
    rng = np.random.default_rng(seed)
    power = {}
    for t in counts:
        tau = np.linspace(0.0, 2.86, t)
        for p in levels:
            found = 0
            for _ in range(curves):
                truth = np.full(t, p)
                j = int(rng.integers(0, t - 1))
                truth[j:j + 2] -= depth
                dips = find_dips(tau, rng.binomial(n, truth), np.full(t, n))
                found += any(d["tau_left"] <= tau[j + 1] and d["tau_right"] >= tau[j] for d in dips)
            power[(p, t)] = found / curves
    return power
