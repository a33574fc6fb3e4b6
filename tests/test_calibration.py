"""hom.calibration's score and decision rule on hand-made probabilities (values worked by hand)."""

import math

import numpy as np
import pytest
import xarray as xr

from hom import calibration
from hom.analysis import CLASSES

TAU = np.linspace(0.0, 18.0 / (2 * np.pi), 19)


def _prob(counts_by_class: dict, n: int = 90):
    counts = np.zeros((TAU.size, len(CLASSES)))
    for c, v in counts_by_class.items():
        counts[:, CLASSES.index(c)] = v
    counts[:, CLASSES.index("uncorrelated")] = n - counts.sum(axis=1)
    return xr.Dataset({"count": (("tau", "outcome_class"), counts), "n": ("tau", np.full(TAU.size, float(n)))},
                      coords={"tau": TAU, "outcome_class": CLASSES})


def test_a_class_earns_its_dip_only_inside_the_window():
    inside = np.where((TAU >= 1.0) & (TAU <= 1.6), 45.0, 0.0)  # D window [1.0, 1.6]: tau 1.11 ... 1.59
    outside = np.where(TAU >= 2.0, 45.0, 0.0)
    s_in = calibration.point_score(_prob({"chase_straight": inside}), "D")
    s_out = calibration.point_score(_prob({"chase_straight": outside}), "D")
    assert s_in["score"] == pytest.approx(0.5) and s_out["score"] == 0.0
    # D's chasers count together: half straight, half circular fills the dip as well
    mixed = calibration.point_score(_prob({"chase_straight": inside / 2, "chase_circular": inside / 2}), "D")
    assert mixed["score"] == pytest.approx(0.5)
    # error: four tau of q~ = 45.5 / 91 = 0.5, sqrt(4 * 0.25 / 90) / 4
    assert s_in["error"] == pytest.approx(math.sqrt(4 * 0.25 / 90) / 4)


def test_an_unstated_position_takes_the_best_window():
    bump = np.zeros(TAU.size)
    bump[10:14] = 30.0
    s = calibration.point_score(_prob({"promenade_symmetric": bump, "chase_circular": bump / 3}), "F")
    assert s["features"] == pytest.approx([1 / 3, 1 / 9])
    assert s["windows"][0] == (pytest.approx(TAU[10]), pytest.approx(TAU[13]))


def _rows(spec):
    return [{"paper_point": p, "name": f"{p} C={c} aA={a}", "drag": c, "a_A": a, "beta": b, "score": s, "error": e}
            for p, c, a, b, s, e in spec]


def test_rule_needs_beta_3_and_reports_margins():
    rows = _rows([
        ("A", 0.17, 1.5, 5.0, 0.30, 0.02), ("A", 0.33, 1.5, 2.9, 0.90, 0.02),  # beta < 3: not a candidate
        ("B", 0.17, 1.5, 4.0, 0.20, 0.03), ("B", 0.33, 1.5, 3.1, 0.25, 0.03),
        ("A", 0.17, 2.0, 6.0, 0.35, 0.02), ("A", 0.33, 2.0, 3.5, 0.30, 0.02),
        ("B", 0.17, 2.0, 5.0, 0.10, 0.03),
    ])
    table = calibration.totals(rows)
    assert table[1.5]["total"] == pytest.approx(0.30 + 0.25) and table[2.0]["total"] == pytest.approx(0.35 + 0.10)
    choice = calibration.choose(rows, coarse_choice=2.0)
    assert choice["a_A"] == 1.5 and choice["points"]["A"]["drag"] == 0.17
    assert choice["points"]["A"]["drag_margin_sigma"] == math.inf  # the other C is below beta = 3
    assert choice["points"]["B"]["drag"] == 0.33
    assert choice["points"]["B"]["drag_margin_sigma"] == pytest.approx(0.05 / math.sqrt(2 * 0.03**2))
    e15, e20 = math.sqrt(0.02**2 + 0.03**2), math.sqrt(0.02**2 + 0.03**2)
    assert choice["a_A_margin_sigma"] == pytest.approx(0.10 / math.hypot(e15, e20))
    assert any(n.startswith("B:") for n in calibration.undecided(choice))


def test_finalists_are_the_choice_and_its_neighbours():
    rows = _rows([(p, 0.17, a, 4.0, s, 0.01) for a, s in zip(calibration.COARSE_A_GRID, range(9)) for p in "AB"])
    chosen, values = calibration.finalists(rows)
    assert chosen == calibration.COARSE_A_GRID[-1] and values == list(calibration.COARSE_A_GRID[-2:])
