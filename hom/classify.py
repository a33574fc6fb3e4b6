"""Outcome classes from the late-time motion of a droplet pair (docs/model.md section 6).

Works on a window of samples at the end of a run: positions and velocities
[trajectory, droplet = 2, time, 2] in 1/k_F and 1/(k_F T_F M_e). Every feature is symmetric
under swapping the droplets, so the label never depends on which one is called 1.

Decision rules (thresholds are the named constants below, in model units, lambda_F = 2 pi):

1. Separation d(t) = |r1 - r2| above UNBOUND_SEPARATION (30) at the end and growing: uncorrelated.
2. A pair whose separation stays below UNBOUND_SEPARATION is bound; its centre of mass (COM)
   decides the family:
   * COM nearly at rest (mean COM speed < ORBIT_COM_FRACTION of the droplets' speed): orbit,
     small if mean d < ORBIT_SPLIT (1.3 lambda_F), else large.
   * COM translating: the angle between the pair axis r2 - r1 and the COM velocity sorts
     side-by-side pairs (|cos| < SIDE_BY_SIDE_COS: promenading) from one-behind-the-other pairs
     (|cos| > IN_LINE_COS: chasing).
   * Promenaders are symmetric when the pair stays mirror-symmetric about its line of travel:
     the COM path is a straight line (RMS distance from its fitted line below
     STRAIGHT_COM_FRACTION of the mean separation) and neither droplet leads (RMS of the axis
     component along the net COM displacement below LEVEL_FRACTION of the mean separation).
     Otherwise (the COM oscillates, or the droplets alternately lead) they are asymmetric.
   * Chasers whose COM heading turns at a mean rate (least-squares slope of the heading
     against time) above CIRCULAR_TURN_RATE are circular, otherwise straight. A rate, not a net
     turn, so the verdict does not depend on the window's length.
3. Anything else is unresolved: no label is forced. So is a bound pair whose window halves get
   different labels, or whose separation still drifts: the mid-range (max + min) / 2 of d moves
   between the halves by more than SETTLE_DRIFT of the mean separation. The mid-range of a
   steady oscillation is the same in both halves (each half spans at least one period), where
   its mean is not.
4. With noise (``noisy``), mirror symmetry is broken a little at every step, and a promenading
   pair can fall on either side of the symmetric / asymmetric thresholds in the two halves. A
   pair promenading in both halves and the whole window (and not drifting) is then settled with
   the whole window's label instead of unresolved. Without noise rule 3 stands.
"""

from __future__ import annotations

import enum

import numpy as np

from hom.cf import LAMBDA_F

UNBOUND_SEPARATION = 30.0
ORBIT_COM_FRACTION = 0.25
ORBIT_SPLIT = 1.3 * LAMBDA_F
SIDE_BY_SIDE_COS = 0.5
IN_LINE_COS = 0.8
#: Promenaders are symmetric when the COM's RMS distance from its straight-line fit is below
#: this fraction of the mean separation ...
STRAIGHT_COM_FRACTION = 0.02
#: ... and the RMS lead of one droplet over the other along the line of travel is below this
#: fraction of it (mirror symmetry makes both exactly zero; 0.1 is an axis within ~6 degrees of
#: square to the motion).
LEVEL_FRACTION = 0.1
#: [rad / (T_F M_e)] mean turning rate of the COM heading above which chasers are circular:
#: the earlier rule's 0.5 rad over the default 60-unit window, now as a rate.
CIRCULAR_TURN_RATE = 0.5 / 60.0
#: The late-time window the classifier reads [T_F M_e] and its sampling (the config's defaults).
WINDOW = 60.0
SAMPLE_EVERY = 0.25
#: Fewest samples of a window the rules need.
MIN_SAMPLES = 8
SETTLE_DRIFT = 0.05  # relative change of the separation's mid-range between the window's halves


class Outcome(enum.IntEnum):
    """Outcome classes, stored as these integer codes (CF flag_values)."""

    UNCORRELATED = 0
    PROMENADE_SYMMETRIC = 1
    PROMENADE_ASYMMETRIC = 2
    ORBIT_SMALL = 3
    ORBIT_LARGE = 4
    CHASE_CIRCULAR = 5
    CHASE_STRAIGHT = 6
    UNRESOLVED = 7
    #: Unequal droplets only: side by side, circling together about a point outside the pair
    #: (the larger, faster droplet outside). Last, so the codes of equal-droplet datasets keep.
    PROMENADE_CIRCULAR = 8

    @property
    def label(self) -> str:
        return self.name.lower()


BOUND = (
    Outcome.PROMENADE_SYMMETRIC,
    Outcome.PROMENADE_ASYMMETRIC,
    Outcome.PROMENADE_CIRCULAR,
    Outcome.ORBIT_SMALL,
    Outcome.ORBIT_LARGE,
    Outcome.CHASE_CIRCULAR,
    Outcome.CHASE_STRAIGHT,
)


def flag_attrs() -> dict:
    return {
        "flag_values": np.array([o.value for o in Outcome], dtype=np.int8),
        "flag_meanings": " ".join(o.label for o in Outcome),
    }


def _rows(x) -> np.ndarray:
    """x [n, ..., time] as a C-contiguous array: every reduction below runs along its last axis,
    one row at a time, so a trajectory's numbers never depend on the batch it came in."""
    return np.ascontiguousarray(x, dtype=float)


def _mean(x: np.ndarray) -> np.ndarray:
    """Mean over the last (time) axis, row by row."""
    x = _rows(x)
    return x.sum(axis=-1) / x.shape[-1]


def _line_deviation(px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """RMS distance of points (px, py) [n, time] from their least-squares straight line: the
    square root of the smaller eigenvalue of their covariance (closed form for 2 x 2)."""
    cx = px - _mean(px)[:, None]
    cy = py - _mean(py)[:, None]
    sxx, syy, sxy = _mean(cx * cx), _mean(cy * cy), _mean(cx * cy)
    largest = 0.5 * (sxx + syy) + np.sqrt(np.maximum(0.25 * (sxx - syy) ** 2 + sxy * sxy, 0.0))
    # the smaller eigenvalue as det / largest: no cancellation for a nearly straight line
    smallest = (sxx * syy - sxy * sxy) / np.maximum(largest, 1e-300)
    return np.sqrt(np.maximum(smallest, 0.0))


def _turn_rate(vx: np.ndarray, vy: np.ndarray) -> np.ndarray:
    """Mean turning rate [rad per sample] of the direction of velocities (vx, vy) [n, time]: the
    least-squares slope of the unwrapped heading, which an oscillation about a steady turn does
    not bias the way a net turn between two instants is."""
    angle = np.unwrap(np.arctan2(vy, vx), axis=1)
    k = np.arange(angle.shape[1]) - 0.5 * (angle.shape[1] - 1)
    return np.abs(_rows((angle - _mean(angle)[:, None]) * k).sum(axis=-1) / np.dot(k, k))


def _lead(rx, ry, cx, cy, *, about_mean: bool = False) -> np.ndarray:
    """RMS component of the pair axis (rx, ry) [n, time] along the net COM displacement of
    (cx, cy): how far one droplet leads the other along the line of travel (its sign flips with
    the labels, its RMS does not). ``about_mean``: the RMS about its mean (unequal droplets: a
    steady lead is the mode itself, only its oscillation breaks the symmetry)."""
    tx, ty = cx[:, -1] - cx[:, 0], cy[:, -1] - cy[:, 0]
    norm = np.maximum(np.hypot(tx, ty), 1e-300)
    along = rx * (tx / norm)[:, None] + ry * (ty / norm)[:, None]
    if about_mean:
        along = along - _mean(along)[:, None]
    return np.sqrt(_mean(along * along))


def _centre(pos: np.ndarray, vel: np.ndarray, unequal: bool):
    """The pair's centre and its velocity (x, y, vx, vy) [n, time] from pos, vel [n, 2, time,
    2]. Equal droplets: the midpoint. Unequal droplets: the point both circle with one angular
    velocity in an orbit, at distances in the ratio of their speeds, c = (s2 r1 + s1 r2) /
    (s1 + s2) with s_i droplet i's mean speed over the window (docs/model.md section 6); for a
    pair translating together any weights agree."""
    if not unequal:
        return tuple(0.5 * (a[:, 0, :, c] + a[:, 1, :, c]) for a in (pos, vel) for c in (0, 1))
    s0, s1 = (_mean(np.hypot(vel[:, k, :, 0], vel[:, k, :, 1])) for k in (0, 1))
    w1 = (s1 / np.maximum(s0 + s1, 1e-300))[:, None]
    return tuple(w1 * a[:, 0, :, c] + (1.0 - w1) * a[:, 1, :, c] for a in (pos, vel) for c in (0, 1))


def window_features(pos: np.ndarray, vel: np.ndarray, sample_dt: float, *, unequal: bool = False) -> dict[str, np.ndarray]:
    """The features the rules read, per trajectory, for one window; pos, vel [n, 2, time, 2]
    sampled every sample_dt [T_F M_e]. Lengths in 1/k_F; ``turn_rate`` in rad / (T_F M_e).
    ``unequal``: droplets of different sizes (the centre and the lead of :func:`_centre`, :func:`_lead`).
    Every reduction runs over time, row by row (:func:`_rows`), so the features of a trajectory
    are the same in any batch."""
    rx, ry = _rows(pos[:, 1, :, 0] - pos[:, 0, :, 0]), _rows(pos[:, 1, :, 1] - pos[:, 0, :, 1])
    d = _rows(np.hypot(rx, ry))
    cx, cy, cvx, cvy = (_rows(a) for a in _centre(pos, vel, unequal))
    com_speed = np.hypot(cvx, cvy)
    safe_speed = np.maximum(com_speed, 1e-300)
    safe_d = np.maximum(d, 1e-300)
    cos = np.abs((cvx / safe_speed) * (rx / safe_d) + (cvy / safe_speed) * (ry / safe_d))
    drop_speed = _mean(0.5 * (np.hypot(vel[:, 0, :, 0], vel[:, 0, :, 1]) + np.hypot(vel[:, 1, :, 0], vel[:, 1, :, 1])))
    d_max, d_min = d.max(axis=1), d.min(axis=1)
    return {
        "d_first": d[:, 0], "d_last": d[:, -1], "d_max": d_max, "d_min": d_min,
        "d_mean": _mean(d), "d_midrange": 0.5 * (d_max + d_min),
        "com_speed_fraction": _mean(com_speed) / np.maximum(drop_speed, 1e-300),
        "cos": _mean(cos),
        "com_line_deviation": _line_deviation(cx, cy),
        "lead": _lead(rx, ry, cx, cy, about_mean=unequal),
        "turn_rate": _turn_rate(cvx, cvy) / sample_dt,
    }


def _codes(f: dict[str, np.ndarray], unequal: bool = False) -> np.ndarray:
    """Outcome codes from :func:`window_features` (the rules of the module docstring). With
    ``unequal`` a side-by-side pair whose heading turns faster than CIRCULAR_TURN_RATE circles
    about a point outside it: PROMENADE_CIRCULAR (two equal droplets cannot do this steadily:
    the outer one would have to be faster)."""
    codes = np.full(len(f["d_mean"]), Outcome.UNRESOLVED, dtype=np.int8)
    growing = f["d_last"] > f["d_first"]
    codes[(f["d_last"] > UNBOUND_SEPARATION) & growing] = Outcome.UNCORRELATED
    bound = f["d_max"] < UNBOUND_SEPARATION
    orbit = bound & (f["com_speed_fraction"] < ORBIT_COM_FRACTION)
    codes[orbit & (f["d_mean"] < ORBIT_SPLIT)] = Outcome.ORBIT_SMALL
    codes[orbit & (f["d_mean"] >= ORBIT_SPLIT)] = Outcome.ORBIT_LARGE
    moving = bound & ~orbit
    side = moving & (f["cos"] < SIDE_BY_SIDE_COS)
    symmetric = (f["com_line_deviation"] < STRAIGHT_COM_FRACTION * f["d_mean"]) & (
        f["lead"] < LEVEL_FRACTION * f["d_mean"])
    codes[side & symmetric] = Outcome.PROMENADE_SYMMETRIC
    codes[side & ~symmetric] = Outcome.PROMENADE_ASYMMETRIC
    if unequal:
        codes[side & (f["turn_rate"] > CIRCULAR_TURN_RATE)] = Outcome.PROMENADE_CIRCULAR
    in_line = moving & (f["cos"] > IN_LINE_COS)
    turning = f["turn_rate"] > CIRCULAR_TURN_RATE
    codes[in_line & turning] = Outcome.CHASE_CIRCULAR
    codes[in_line & ~turning] = Outcome.CHASE_STRAIGHT
    return codes


def _window_and_halves(pos: np.ndarray, vel: np.ndarray, sample_dt: float, unequal: bool = False) -> dict[str, dict]:
    """:func:`window_features` of the whole window and of its two halves, and the settle
    test's drift: how far the separation's mid-range moves between the halves, as a fraction of
    the mean separation. The one place the settle test is computed."""
    half = pos.shape[2] // 2
    parts = {"window": window_features(pos, vel, sample_dt, unequal=unequal),
             "first_half": window_features(pos[:, :, :half], vel[:, :, :half], sample_dt, unequal=unequal),
             "second_half": window_features(pos[:, :, half:], vel[:, :, half:], sample_dt, unequal=unequal)}
    parts["drift"] = (np.abs(parts["second_half"]["d_midrange"] - parts["first_half"]["d_midrange"])
                      / np.maximum(parts["window"]["d_mean"], 1e-300))
    return parts


def explain(pos, vel, *, sample_dt: float, unequal: bool = False) -> list[dict]:
    """Why each pair got its label: the features and labels of the whole window and of its two
    halves, and the drift of the separation's mid-range (the settle test). One dict per pair."""
    parts = _window_and_halves(np.asarray(pos, dtype=float), np.asarray(vel, dtype=float), sample_dt, unequal)
    out = [{"drift": float(drift)} for drift in parts.pop("drift")]
    for name, f in parts.items():
        codes = _codes(f, unequal)
        for k in range(len(out)):
            out[k][name] = {"label": Outcome(codes[k]).label, **{key: float(val[k]) for key, val in f.items()}}
    return out


def classify(pos, vel, *, sample_dt: float, status=None, unequal: bool = False,
             noisy: bool = False) -> dict[str, np.ndarray]:
    """Classify pairs from late-time samples; see :func:`classify_batch` for the arrays (the
    whole batch at once: every feature is computed row by row, so a result never depends on the
    batch it came in)."""
    return classify_batch(pos, vel, sample_dt=sample_dt, status=status, unequal=unequal, noisy=noisy)


def classify_batch(pos, vel, *, sample_dt: float, status=None, unequal: bool = False,
                   noisy: bool = False) -> dict[str, np.ndarray]:
    """Classify pairs from late-time samples.

    pos, vel: [trajectory, droplet = 2, time, 2], samples every sample_dt [T_F M_e] covering the
    window.
    status: optional [trajectory] integration status; non-zero (diverged) gives unresolved.
    unequal: the two droplets differ in size (the centre and lead of :func:`window_features`).
    noisy: the runs had noise (rule 4 of this module's docstring).
    Returns outcome (int8 codes of :class:`Outcome`), mean_separation, min_separation,
    max_separation [1/k_F] over the window, and settled (bool).
    """
    pos = np.asarray(pos, dtype=float)
    vel = np.asarray(vel, dtype=float)
    if pos.ndim != 4 or pos.shape[1] != 2 or pos.shape[-1] != 2 or pos.shape[2] < 8:
        raise ValueError(f"classify needs [trajectory, 2, time>=8, 2] samples, got {pos.shape}")
    if not (np.isfinite(sample_dt) and sample_dt > 0):
        raise ValueError(f"sample_dt = {sample_dt!r} must be a positive time step")
    parts = _window_and_halves(pos, vel, sample_dt, unequal)
    codes, first, second = (_codes(parts[name], unequal) for name in ("window", "first_half", "second_half"))
    bound = np.isin(codes, [o.value for o in BOUND])
    steady = parts["drift"] < SETTLE_DRIFT
    settled = np.where(bound, (first == second) & (first == codes) & steady, codes == Outcome.UNCORRELATED)
    if noisy:
        prom = [Outcome.PROMENADE_SYMMETRIC.value, Outcome.PROMENADE_ASYMMETRIC.value]
        settled |= np.isin(codes, prom) & np.isin(first, prom) & np.isin(second, prom) & steady
    codes = np.where(bound & ~settled, Outcome.UNRESOLVED, codes).astype(np.int8)
    finite = np.all(np.isfinite(pos), axis=(1, 2, 3)) & np.all(np.isfinite(vel), axis=(1, 2, 3))
    bad = ~finite if status is None else (~finite | (np.asarray(status) != 0))
    codes[bad] = Outcome.UNRESOLVED
    settled = settled & ~bad
    w = parts["window"]
    return {
        "outcome": codes,
        "mean_separation": np.where(bad, np.nan, w["d_mean"]),
        "min_separation": np.where(bad, np.nan, w["d_min"]),
        "max_separation": np.where(bad, np.nan, w["d_max"]),
        "settled": settled,
    }
