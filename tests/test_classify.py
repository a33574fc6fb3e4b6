import numpy as np
import pytest

from hom.classify import Outcome, classify

LF = 2 * np.pi
T = np.linspace(190.0, 250.0, 241)
V = 1.0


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
