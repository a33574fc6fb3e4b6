import numpy as np
import pytest
import xarray as xr

from hom.analysis import classes_seen, find_dips, probabilities, wilson_interval
from hom.classify import Outcome, flag_attrs


def test_wilson_interval_known_values():
    # k = 0, n = 90, z = 1: upper bound z^2 / (n + z^2) exactly
    lo, hi = wilson_interval(0, 90, 1.0)
    assert lo == pytest.approx(0.0, abs=1e-15) and hi == pytest.approx(1 / 91)
    # the Wilson bounds are the roots p of (k/n - p)^2 = z^2 p (1 - p) / n
    for k, n, z in ((45, 90, 1.96), (7, 90, 1.0), (88, 90, 2.0)):
        for b in wilson_interval(k, n, z):
            assert (k / n - b) ** 2 == pytest.approx(z * z * b * (1 - b) / n, abs=1e-14)


def test_find_dips_on_a_known_curve():
    tau = np.linspace(0, 3, 31)
    # P = 1 - 0.6 exp(-((tau-1)/0.3)^2): depth 0.6, FWHM = 2 * 0.3 * sqrt(ln 2)
    p = 1 - 0.6 * np.exp(-(((tau - 1.0) / 0.3) ** 2)) - 0.3 * np.exp(-(((tau - 2.4) / 0.2) ** 2))
    orbit = 1 - p
    dips = find_dips(tau, p, class_probs={"orbit_small": orbit, "chase_straight": 0 * p})
    assert len(dips) == 2
    d = dips[0]
    assert d["tau"] == pytest.approx(1.0)
    assert d["depth"] == pytest.approx(0.6, abs=1e-3)
    assert d["visibility"] == pytest.approx(0.6, abs=2e-3)
    assert d["width"] == pytest.approx(2 * 0.3 * np.sqrt(np.log(2)), rel=0.03)
    assert d["classes"] == ["orbit_small"]
    assert dips[1]["tau"] == pytest.approx(2.4) and not dips[1]["open"]


def test_dip_at_the_edge_is_open_and_noise_is_no_dip():
    tau = np.linspace(0, 2, 21)
    p = np.where(tau < 0.5, 0.4, 0.95)
    d = find_dips(tau, p)
    assert len(d) == 1 and d[0]["open"] and d[0]["tau"] == 0.0
    flat = 0.9 + 0.02 * np.sin(7 * tau)
    assert find_dips(tau, flat) == []


def _synthetic_sweep(codes):
    codes = np.asarray(codes, dtype=np.int8)
    n_p, n_t, n_r = codes.shape
    return xr.Dataset(
        {"outcome": (("point", "tau", "realisation"), codes, flag_attrs())},
        coords={"tau": np.linspace(0, 18 / (2 * np.pi), n_t), "point_name": ("point", [f"P{k}" for k in range(n_p)])},
    )


def test_probabilities_and_marker_rule():
    rng = np.random.default_rng(0)
    codes = np.zeros((2, 5, 10), dtype=np.int8)
    codes[0, 2, :3] = Outcome.ORBIT_SMALL  # 30 % at one tau: seen
    codes[0, 3, :2] = Outcome.PROMENADE_SYMMETRIC  # 20 %: not above 20 %
    codes[0, 3, 2:3] = Outcome.PROMENADE_ASYMMETRIC  # family promenading: 30 %: seen as family
    codes[1] = rng.integers(0, 1, size=(5, 10))
    ds = _synthetic_sweep(codes)
    p = probabilities(ds)
    assert float(p.probability.sel(outcome_class="orbit_small")[0, 2]) == pytest.approx(0.3)
    assert float(p.error.sel(outcome_class="orbit_small")[0, 2]) == pytest.approx(np.sqrt(0.3 * 0.7 / 10))
    seen = classes_seen(ds)
    assert seen["P0"]["classes"] == ["orbit_small"]
    assert seen["P0"]["families"] == ["promenading", "orbiting"]
    assert seen["P1"] == {"classes": [], "families": []}


def test_agreement_score():
    from hom.analysis import agreement_score

    assert agreement_score(["orbit_small", "orbit_large"], "C") == {"class_score": 1.0, "family_score": 1.0}
    s = agreement_score(["orbit_large", "chase_circular"], "C")
    assert s["class_score"] == pytest.approx(1 / 3) and s["family_score"] == pytest.approx(0.5)
    assert agreement_score([], "A") == {"class_score": 0.0, "family_score": 0.0}


def test_comoving_offsets_separate_the_promenading_modes():
    from hom.plots import comoving_offsets

    t = np.linspace(0, 60, 241)
    lf = 2 * np.pi
    s = 0.2 * lf * np.sin(0.9 * t)
    sym_x = np.stack([t, t])
    sym_y = np.stack([0.3 * lf + s, -0.3 * lf - s])
    along, across = comoving_offsets(sym_x, sym_y, last=1.0)
    assert np.max(np.abs(along)) < 1e-9
    assert np.ptp(across[0]) == pytest.approx(2 * 0.2 * lf, rel=0.05)
    lead_x = np.stack([t + s, t - s])
    lead_y = np.stack([np.full_like(t, 0.3 * lf), np.full_like(t, -0.3 * lf)])
    along, across = comoving_offsets(lead_x, lead_y, last=1.0)
    assert np.ptp(along[0]) == pytest.approx(2 * 0.2 * lf, rel=0.05)
    assert np.ptp(across[0]) < 1e-9


def test_dip_score_matches_stated_positions():
    from hom.analysis import agreement_score, dip_score

    assert dip_score([1.0, 2.2], "C") == 1.0
    assert dip_score([0.95, 2.55], "C") == pytest.approx(2 * 1 / 4)  # 2.55 is 0.35 from 2.2
    assert dip_score([], "C") == 0.0
    assert dip_score([0.0, 0.9, 2.0], "A") == pytest.approx(2 * 1 / 4)  # one of three within 0 < tau <~ 1
    assert dip_score([0.3, 2.1], "E") == 1.0  # positions unstated: two dips match two
    assert dip_score([0.3], "F") == pytest.approx(2 / 3)
    s = agreement_score(["orbit_small", "orbit_large"], "C", [1.1, 2.2])
    assert s["total"] == pytest.approx(2.0) and s["dip_score"] == 1.0


def test_decision_rule_one_a_A_for_all_points_and_C_per_point():
    from hom.analysis import choose_constants, fine_grid

    def row(letter, a_A, drag, total, cls=0.5):
        return {"paper_point": letter, "a_A": a_A, "drag": drag, "total": total, "class_score": cls,
                "family_score": cls, "dip_score": total - cls, "classes_seen": [], "dip_taus": [], "beta": 4.0}

    rows = [row("A", 1.0, 0.17, 2.0), row("A", 1.7, 0.33, 1.5), row("A", 1.7, 0.17, 0.2),
            row("B", 1.0, 0.17, 0.0), row("B", 1.7, 0.17, 1.8), row("B", 1.7, 0.33, 1.9)]
    c = choose_constants(rows)
    assert c["a_A"] == 1.7  # 1.5 + 1.9 beats 2.0 + 0.0
    assert c["points"]["A"]["drag"] == 0.33 and c["points"]["B"]["drag"] == 0.33
    assert c["points"]["A"]["own_best_a_A"] == 1.0  # A alone would prefer another a_A
    assert fine_grid([1.0, 1.55, 1.7, 1.85, 3.0], 1.7) == [1.55, 1.7, 1.85]
    assert fine_grid([1.0, 1.55, 1.7], 1.0) == [1.0, 1.55]


def test_held_out_cases_are_looked_up_at_the_nearest_tau():
    from hom.analysis import held_out_table

    codes = np.zeros((1, 19, 10), dtype=np.int8)
    tau = np.linspace(0, 18 / (2 * np.pi), 19)
    k = int(np.argmin(np.abs(tau - 0.95)))
    codes[0, k, :4] = Outcome.ORBIT_SMALL
    ds = _synthetic_sweep(codes).assign_coords(point_name=("point", ["C"]))
    rows = {(r["paper_tau"], r["paper_class"]): r for r in held_out_table(ds)}
    small = rows[(0.95, "orbit_small")]
    assert small["count"] == 4 and small["appears"] and small["most_frequent"] == "uncorrelated"
    assert small["grid_tau"] == pytest.approx(tau[k])
    assert not rows[(1.99, "orbit_large")]["appears"]
