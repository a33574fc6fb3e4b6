import numpy as np
import pytest

from hom.classify import Outcome
from hom.classify import classify as _classify

LF = 2 * np.pi
T = np.linspace(190.0, 250.0, 241)
V = 1.0
DT = T[1] - T[0]


def classify(pos, vel, **kw):
    return _classify(pos, vel, sample_dt=DT, **kw)


def _pair(r1, r2):
    pos = np.stack([r1, r2])[None]  # [1, 2, time, 2]
    vel = np.gradient(pos, T, axis=2)
    return pos, vel


def _xy(x, y):
    return np.stack([np.broadcast_to(x, T.shape), np.broadcast_to(y, T.shape)], -1)


def uncorrelated():
    return _pair(_xy(-V * T * 0.7, V * T * 0.7), _xy(V * T * 0.7, V * T * 0.7))


def promenade_symmetric(d=1.2 * LF, a=0.8, w=0.9):
    s = a * np.sin(w * T)
    return _pair(_xy(V * T, d / 2 + s), _xy(V * T, -d / 2 - s))


def promenade_asymmetric(d=1.2 * LF, a=0.8, w=0.9):
    s = a * np.sin(w * T)
    return _pair(_xy(V * T, d / 2 + s), _xy(V * T, -d / 2 + 0.2 * s))


def orbit(d):
    om = 2 * V / d
    c = _xy(np.cos(om * T), np.sin(om * T))
    return _pair(0.5 * d * c + 3.0, -0.5 * d * c + 3.0)


def chase_straight(d=3 * LF):
    return _pair(_xy(V * T, 2.0), _xy(V * T - d, 2.0))


def chase_circular(d=2 * LF, radius=15.0):
    om = V / radius
    phi = 2 * np.arcsin(d / (2 * radius))
    return _pair(radius * _xy(np.cos(om * T), np.sin(om * T)), radius * _xy(np.cos(om * T - phi), np.sin(om * T - phi)))


def spiralling_in():
    d = 20 - 0.2 * (T - T[0])  # still approaching: not settled
    om = 2 * V / 8.0
    c = _xy(np.cos(om * T), np.sin(om * T))
    return _pair(0.5 * d[:, None] * c, -0.5 * d[:, None] * c)


CASES = [
    (uncorrelated, Outcome.UNCORRELATED),
    (promenade_symmetric, Outcome.PROMENADE_SYMMETRIC),
    (promenade_asymmetric, Outcome.PROMENADE_ASYMMETRIC),
    (lambda: orbit(0.8 * LF), Outcome.ORBIT_SMALL),
    (lambda: orbit(1.8 * LF), Outcome.ORBIT_LARGE),
    (chase_circular, Outcome.CHASE_CIRCULAR),
    (lambda: chase_straight(3 * LF), Outcome.CHASE_STRAIGHT),
    (lambda: chase_straight(4 * LF), Outcome.CHASE_STRAIGHT),
    (spiralling_in, Outcome.UNRESOLVED),
]


@pytest.mark.parametrize("make, expected", CASES, ids=[c[1].label + str(k) for k, c in enumerate(CASES)])
def test_synthetic_classes_and_label_symmetry(make, expected):
    pos, vel = make()
    got = classify(pos, vel)
    assert Outcome(got["outcome"][0]) is expected
    swapped = classify(pos[:, ::-1], vel[:, ::-1])
    assert swapped["outcome"][0] == got["outcome"][0]
    assert swapped["mean_separation"][0] == pytest.approx(got["mean_separation"][0])
    assert bool(got["settled"][0]) == (expected is not Outcome.UNRESOLVED)


def test_straight_chasers_report_their_distance():
    for n in (3, 4):
        pos, vel = chase_straight(n * LF)
        assert classify(pos, vel)["mean_separation"][0] / LF == pytest.approx(n, rel=1e-9)


def test_batch_and_diverged_status():
    pairs = [promenade_symmetric(), orbit(0.8 * LF), uncorrelated()]
    pos = np.concatenate([p[0] for p in pairs])
    vel = np.concatenate([p[1] for p in pairs])
    got = classify(pos, vel, status=np.array([0, 1, 0]))
    assert got["outcome"].tolist() == [Outcome.PROMENADE_SYMMETRIC, Outcome.UNRESOLVED, Outcome.UNCORRELATED]
    assert not got["settled"][1]


def test_nan_samples_are_unresolved():
    pos, vel = orbit(5.0)
    pos = pos.copy()
    pos[0, 0, 10, 0] = np.nan
    assert classify(pos, vel)["outcome"][0] == Outcome.UNRESOLVED


def test_bad_shape():
    with pytest.raises(ValueError, match="classify needs"):
        classify(np.zeros((1, 3, 20, 2)), np.zeros((1, 3, 20, 2)))


def chase_wide_circle(radius, d=2.16 * LF, t=T):
    """A circular chaser on a wide circle: its COM turns ~0.94 rad over the 60-unit window, so
    each half turns 0.47 rad (the earlier net-turn rule called the halves straight)."""
    om = V / radius
    phi = 2 * np.arcsin(d / (2 * radius))
    r1 = radius * np.stack([np.cos(om * t), np.sin(om * t)], -1)
    r2 = radius * np.stack([np.cos(om * t - phi), np.sin(om * t - phi)], -1)
    pos = np.stack([r1, r2])[None]
    return pos, np.gradient(pos, t, axis=2)


def test_circular_chaser_on_a_wide_circle_is_settled_whatever_the_window():
    radius = 60.0 * V / 0.94
    for t in (T, np.linspace(220.0, 250.0, 121), np.linspace(130.0, 250.0, 481)):
        pos, vel = chase_wide_circle(radius, t=t)
        got = _classify(pos, vel, sample_dt=t[1] - t[0])
        assert Outcome(got["outcome"][0]) is Outcome.CHASE_CIRCULAR
        assert got["settled"][0]


def test_straight_chaser_with_a_wobbling_heading_stays_straight():
    wobble = 0.3 * np.sin(0.7 * T)  # heading oscillates by 0.3 rad, no net turn
    pos, vel = _pair(_xy(V * T, 2.0 + wobble), _xy(V * T - 3 * LF, 2.0 + np.roll(wobble, 8)))
    assert Outcome(classify(pos, vel)["outcome"][0]) is Outcome.CHASE_STRAIGHT


def test_breathing_promenader_is_settled():
    """Side by side, COM straight, separation breathing between 0.17 and 0.9 lambda_F with a
    period that does not divide the half window: the halves' means differ by >5 %, their
    mid-ranges do not."""
    w = 2 * np.pi / 11.0
    half_d = 0.5 * LF * (0.535 + 0.365 * np.sin(w * T))
    pos, vel = _pair(_xy(V * T, half_d), _xy(V * T, -half_d))
    d = 2 * half_d
    halves = np.array_split(d, 2)
    assert abs(halves[1].mean() - halves[0].mean()) / d.mean() > 0.05  # the earlier test's drift
    got = classify(pos, vel)
    assert Outcome(got["outcome"][0]) is Outcome.PROMENADE_SYMMETRIC
    assert got["settled"][0]


def test_alternately_leading_promenader_is_asymmetric():
    """COM on a straight line, but the droplets take turns to lead along the track: not
    mirror-symmetric, so asymmetric (the paper's 'asymmetric oscillations')."""
    s = 0.25 * LF * np.sin(0.9 * T)
    pos, vel = _pair(_xy(V * T + s, 0.3 * LF), _xy(V * T - s, -0.3 * LF))
    got = classify(pos, vel)
    assert Outcome(got["outcome"][0]) is Outcome.PROMENADE_ASYMMETRIC


def test_classify_needs_a_positive_sample_step():
    pos, vel = orbit(5.0)
    with pytest.raises(ValueError, match="sample_dt"):
        _classify(pos, vel, sample_dt=0.0)


def test_explain_reports_the_features_behind_a_label():
    from hom.classify import SETTLE_DRIFT, explain

    pos, vel = chase_wide_circle(60.0 * V / 0.94)
    why = explain(pos, vel, sample_dt=DT)[0]
    assert why["window"]["label"] == why["first_half"]["label"] == "chase_circular"
    assert why["window"]["turn_rate"] == pytest.approx(0.94 / 60.0, rel=0.02)
    assert why["drift"] < SETTLE_DRIFT
    pos, vel = spiralling_in()
    assert explain(pos, vel, sample_dt=DT)[0]["drift"] > SETTLE_DRIFT


# --- unequal droplets (docs/model.md section 6): the same classes, centre and lead from the model


def unequal_orbit(d, ratio):
    """Two droplets circling one centre with one angular velocity, their radii (and speeds) in the
    ratio ``ratio``: the centre is not their midpoint."""
    r1 = d / (1.0 + ratio)
    om = V / r1
    c = _xy(np.cos(om * T), np.sin(om * T))
    return _pair(r1 * c + 3.0, -ratio * r1 * c + 3.0)


def tilted_promenade(d=1.2 * LF, a=0.8, w=0.9, lead=0.3 * 1.2 * LF):
    """Side by side with a steady lead of one droplet (the straight COM of a symmetric mode whose
    mirror symmetry the sizes break) and mirror-image sideways strokes."""
    s = a * np.sin(w * T)
    return _pair(_xy(V * T + lead / 2, d / 2 + s), _xy(V * T - lead / 2, -d / 2 - s))


@pytest.mark.parametrize("ratio", [1.3, 2.0])
def test_unequal_orbit_about_the_speed_weighted_centre(ratio):
    pos, vel = unequal_orbit(1.8 * LF, ratio)
    assert classify(pos, vel, unequal=True)["outcome"][0] == Outcome.ORBIT_LARGE
    from hom.classify import window_features

    f = window_features(pos, vel, DT, unequal=True)
    assert f["com_speed_fraction"][0] < 1e-2  # the model's centre is at rest
    midpoint = window_features(pos, vel, DT)["com_speed_fraction"][0]
    assert midpoint == pytest.approx((ratio - 1) / (ratio + 1), rel=0.02)  # the midpoint circles


def test_strongly_unequal_orbit_needs_the_model_centre():
    pos, vel = unequal_orbit(1.8 * LF, 2.0)
    assert classify(pos, vel)["outcome"][0] != Outcome.ORBIT_LARGE  # the midpoint rule fails here
    assert classify(pos, vel, unequal=True)["outcome"][0] == Outcome.ORBIT_LARGE


def test_unequal_promenade_with_a_steady_lead_is_the_symmetric_mode():
    pos, vel = tilted_promenade()
    assert classify(pos, vel, unequal=True)["outcome"][0] == Outcome.PROMENADE_SYMMETRIC
    assert classify(pos, vel)["outcome"][0] == Outcome.PROMENADE_ASYMMETRIC  # equal pairs: a lead breaks it
    pos, vel = promenade_asymmetric()
    assert classify(pos, vel, unequal=True)["outcome"][0] == Outcome.PROMENADE_ASYMMETRIC


@pytest.mark.parametrize("make", [uncorrelated, promenade_symmetric, chase_straight, chase_circular])
def test_equal_shapes_keep_their_class_when_called_unequal(make):
    pos, vel = make()
    assert classify(pos, vel, unequal=True)["outcome"][0] == classify(pos, vel)["outcome"][0]
    swapped = classify(pos[:, ::-1], vel[:, ::-1], unequal=True)["outcome"][0]
    assert swapped == classify(pos, vel, unequal=True)["outcome"][0]


def circling_pair(r_in=13.5, r_out=20.8, lag=0.2):
    """Side by side, both circling one point outside the pair with one angular velocity (the
    outer droplet faster): what unequal droplets do at d2/d1 = 1.2."""
    om = 1.15 / r_in
    inner = r_in * _xy(np.cos(om * T), np.sin(om * T))
    outer = r_out * _xy(np.cos(om * T - lag), np.sin(om * T - lag))
    return _pair(inner, outer)


def test_circling_side_by_side_pair_of_unequal_droplets_has_its_own_class():
    pos, vel = circling_pair()
    assert classify(pos, vel, unequal=True)["outcome"][0] == Outcome.PROMENADE_CIRCULAR
    assert classify(pos[:, ::-1], vel[:, ::-1], unequal=True)["outcome"][0] == Outcome.PROMENADE_CIRCULAR
    # equal droplets cannot circle side by side steadily: for them the rule is not applied
    assert classify(pos, vel)["outcome"][0] != Outcome.PROMENADE_CIRCULAR
    # straight unequal promenaders keep their classes
    pos, vel = tilted_promenade()
    assert classify(pos, vel, unequal=True)["outcome"][0] == Outcome.PROMENADE_SYMMETRIC


def test_the_new_class_keeps_the_earlier_codes():
    from hom.classify import flag_attrs

    attrs = flag_attrs()
    assert attrs["flag_values"].tolist() == list(range(9))
    assert attrs["flag_meanings"].split()[:8] == ["uncorrelated", "promenade_symmetric", "promenade_asymmetric",
                                                  "orbit_small", "orbit_large", "chase_circular", "chase_straight",
                                                  "unresolved"]


def test_features_of_a_trajectory_do_not_depend_on_its_batch():
    """The batch is classified at once; every feature is reduced row by row, so each trajectory's
    numbers are bit for bit those it gets alone (and in any other batch)."""
    from hom.classify import classify, window_features

    rng = np.random.default_rng(5)
    t = np.arange(240) * 0.25
    n = 37
    phase = rng.uniform(0, 2 * np.pi, n)[:, None]
    radius = rng.uniform(3, 40, n)[:, None]
    pos = np.empty((n, 2, t.size, 2))
    pos[:, 0, :, 0] = radius * np.cos(0.05 * t + phase) + 0.3 * t
    pos[:, 0, :, 1] = radius * np.sin(0.05 * t + phase)
    pos[:, 1] = -pos[:, 0] + rng.normal(0, 0.1, (n, t.size, 2))
    vel = np.gradient(pos, 0.25, axis=2)
    for unequal in (False, True):
        whole = window_features(pos, vel, 0.25, unequal=unequal)
        codes = classify(pos, vel, sample_dt=0.25, unequal=unequal)["outcome"]
        for k in (0, 17, 36):
            alone = window_features(pos[k:k + 1], vel[k:k + 1], 0.25, unequal=unequal)
            assert all(alone[key][0] == whole[key][k] for key in whole), k
            assert classify(pos[k:k + 1], vel[k:k + 1], sample_dt=0.25, unequal=unequal)["outcome"][0] == codes[k]
        part = window_features(pos[5:20], vel[5:20], 0.25, unequal=unequal)
        assert all(np.array_equal(part[key], whole[key][5:20]) for key in whole)
