"""hom.dips: the detector's false-dip rate on flat curves and its power on known dips (seeded
property tests on synthetic curves), errors the data support (the grid's resolution, the Wilson
floor at saturated cells, whole realisations resampled), and the dips table a user loads
without hom."""

import numpy as np
import pytest
import xarray as xr

from hom.analysis import CLASSES
from hom.classify import Outcome
from hom.dips import ALPHA, FLAT_CURVES, bootstrap_dips, dip_power, flat_false_dip_rates, tau_step
from hom.diptable import dips_dataset, write_dips

CODES_OF = {o.label: o.value for o in Outcome}
def test_false_dip_rate_on_flat_curves_is_at_most_alpha():
    """At most 5 % of flat curves get a dip, family-wise over every tau, for P from 0.5 to 0.99, at
    30 and 90 realisations, for 11 and 19 tau (the rule before it: 98-100 % at P = 0.9-0.95)."""
    rates = flat_false_dip_rates()
    print("\nfalse-dip rate on flat curves (P, n, tau count): rate of", FLAT_CURVES)
    for key, rate in rates.items():
        print(f"  {key}: {rate:.3f}")
    worst = max(rates.values())
    pooled = np.mean(list(rates.values()))
    assert worst <= ALPHA + 2.5 * np.sqrt(ALPHA * (1 - ALPHA) / FLAT_CURVES), rates  # no cell above alpha beyond noise
    assert pooled <= ALPHA, rates  # 3000 curves together: at most alpha


def test_power_on_a_dip_of_depth_half_over_two_tau():
    """A dip of depth 0.5 spanning 2 tau at 30 realisations is found in at least 90 % of draws."""
    power = dip_power()
    print("\npower (P_max, tau count):", power)
    assert min(power.values()) >= 0.9, power


def _one_dip(k_unc: int, n: int = 60, n_tau: int = 9):
    """Every run uncorrelated except at the middle tau, where n - k_unc runs orbit (small)."""
    codes = np.full((n_tau, n), Outcome.UNCORRELATED.value, dtype=np.int8)
    codes[n_tau // 2, k_unc:] = Outcome.ORBIT_SMALL.value
    return codes, np.linspace(0.0, 2.0, n_tau)


def test_depth_error_is_the_binomial_error_and_tau_error_the_grid():
    """One tau with k of n uncorrelated, P_max = 1 elsewhere: depth 1 - k/n, its error close to
    sqrt(p (1 - p) / n) (p = k / n); a one-point bottom's position error is the grid's
    dtau / sqrt(12), not 0."""
    codes, tau = _one_dip(24)
    (dip,) = bootstrap_dips(codes, tau, CLASSES, codes_of=CODES_OF, resamples=400)
    p = 24 / 60
    assert dip["depth"] == pytest.approx(1 - p)
    assert dip["depth_error"] == pytest.approx(np.sqrt(p * (1 - p) / 60), rel=0.15)
    assert dip["tau"] == pytest.approx(1.0)
    assert dip["tau_error"] == pytest.approx(tau_step(tau) / np.sqrt(12)) and dip["tau_step"] == pytest.approx(0.25)
    assert dip["classes"] == ["orbit_small"] and dip["found"] == 1.0


def test_saturated_cells_keep_a_wilson_error():
    """Every run bound at the dip and free elsewhere (0/n and n/n): depth and visibility 1, with
    errors from the cells' Wilson intervals (sqrt(2) / (2 (n + 1)) for the depth), not 0."""
    codes, tau = _one_dip(0)
    (dip,) = bootstrap_dips(codes, tau, CLASSES, codes_of=CODES_OF, resamples=50)
    assert dip["depth"] == 1.0 and dip["visibility"] == 1.0
    assert dip["depth_error"] == pytest.approx(np.sqrt(2) / (2 * 61))
    assert dip["visibility_error"] == pytest.approx(1 / (2 * 61))


def test_bootstrap_resamples_whole_realisations():
    """Realisation k orbits at all three tau of a dip or at none: resampling realisations moves
    the three cells together, so the bottom and its centre never move (the spread is 0 and the
    tau error the grid's alone); resampling cells would move it."""
    codes = np.full((9, 40), Outcome.UNCORRELATED.value, dtype=np.int8)
    codes[3:6, :20] = Outcome.ORBIT_SMALL.value
    tau = np.linspace(0.0, 2.0, 9)
    (dip,) = bootstrap_dips(codes, tau, CLASSES, codes_of=CODES_OF, resamples=200)
    assert dip["tau"] == pytest.approx(tau[4])
    assert dip["tau_error"] == pytest.approx(tau_step(tau) / np.sqrt(12), rel=1e-9)


def test_bootstrap_is_reproducible_and_follows_its_seed():
    codes, tau = _one_dip(30)
    a = bootstrap_dips(codes, tau, CLASSES, codes_of=CODES_OF, resamples=50, seed=1)
    b = bootstrap_dips(codes, tau, CLASSES, codes_of=CODES_OF, resamples=50, seed=1)
    c = bootstrap_dips(codes, tau, CLASSES, codes_of=CODES_OF, resamples=50, seed=2)
    assert a[0]["depth_error"] == b[0]["depth_error"] != c[0]["depth_error"]


def test_dips_table_loads_without_hom(tmp_path):
    codes, tau = _one_dip(24)
    rows = [{"point": "P", **d} for d in bootstrap_dips(codes, tau, CLASSES, codes_of=CODES_OF, resamples=30)]
    rows.append({"point": "Q", "tau": np.nan, "depth": 0.0, "visibility": 0.0, "width": np.nan, "classes": [],
                 "open": False})
    path = write_dips(rows, tmp_path / "dips.nc")
    ds = xr.open_dataset(path)
    assert ds.sizes["dip"] == 1 and str(ds.point_name.values[0]) == "P"
    for name, var in ds.variables.items():
        assert "long_name" in var.attrs, name
        if var.dtype.kind == "f":
            assert "units" in var.attrs and "flag_values" not in var.attrs, name
    assert ds.main_class.attrs["flag_meanings"].split()[int(ds.main_class.values[0]) + 1] == "orbit_small"
    assert 0 < float(ds.significance.values[0]) <= ALPHA
    csv = (tmp_path / "dips.csv")
    write_dips(rows, csv)
    header = csv.read_text().splitlines()[0].split(",")
    assert {"tau", "tau_error", "depth_error", "share_orbit_small", "significance"} <= set(header)
    assert dips_dataset(rows).depth.values[0] == pytest.approx(0.6)


#: The paper's dips (its dip figure, panels a-f): point -> positions [lambda_F] of its dips.
PAPER_DIPS = {"A": (0.0,), "B": (0.0, 1.2), "C": (1.0, 2.2), "D": (1.3,), "E": (0.0, 2.1), "F": (0.0, 2.5)}


def test_the_paper_dips_are_found_in_the_shipped_paper_dataset():
    """Every dip of the paper's figure is found in data/paper.nc within 0.3 lambda_F of where the
    paper draws it; those at tau = 0 (A, B, E, F: identical droplets in phase) sit at 0 with
    their full width, closed."""
    from hom.analysis import dip_table, open_sweep
    from pathlib import Path

    ds = open_sweep(Path(__file__).resolve().parents[1] / "data" / "paper.nc")
    rows = [r for r in dip_table(ds, resamples=0) if r["depth"] > 0]
    for point, places in PAPER_DIPS.items():
        mine = [r for r in rows if r["point"] == point]
        for place in places:
            near = [r for r in mine if abs(r["tau"] - place) <= 0.3]
            assert near, (point, place, [r["tau"] for r in mine])
            if place == 0.0:
                (d,) = near
                assert d["tau"] == 0.0 and not d["open"] and d["tau_left"] == pytest.approx(-d["tau_right"])
