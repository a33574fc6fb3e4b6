"""hom.dips: the bootstrap errors against the binomial closed form, reproducibility, and the dips
table a user loads without hom."""

import numpy as np
import pytest
import xarray as xr

from hom.analysis import CLASSES
from hom.classify import Outcome
from hom.dips import bootstrap_dips, dips_dataset, write_dips

CODES_OF = {o.label: o.value for o in Outcome}


def _one_dip(k_unc: int, n: int = 60, n_tau: int = 9):
    """Every run uncorrelated except at the middle tau, where n - k_unc runs orbit (small)."""
    codes = np.full((n_tau, n), Outcome.UNCORRELATED.value, dtype=np.int8)
    codes[n_tau // 2, k_unc:] = Outcome.ORBIT_SMALL.value
    return codes, np.linspace(0.0, 2.0, n_tau)


def test_bootstrap_depth_error_is_the_binomial_error():
    """One tau with k of n uncorrelated, P_max = 1 elsewhere: depth 1 - k/n, and its bootstrap
    error is close to sqrt(p (1 - p) / n) (p = k / n)."""
    codes, tau = _one_dip(24)
    (dip,) = bootstrap_dips(codes, tau, CLASSES, codes_of=CODES_OF, resamples=400)
    p = 24 / 60
    assert dip["depth"] == pytest.approx(1 - p)
    assert dip["depth_error"] == pytest.approx(np.sqrt(p * (1 - p) / 60), rel=0.15)
    assert dip["tau"] == pytest.approx(1.0) and dip["tau_error"] == 0.0
    assert dip["classes"] == ["orbit_small"] and dip["found"] == 1.0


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
    csv = (tmp_path / "dips.csv")
    write_dips(rows, csv)
    header = csv.read_text().splitlines()[0].split(",")
    assert {"tau", "tau_error", "depth_error", "share_orbit_small"} <= set(header)
    assert dips_dataset(rows).depth.values[0] == pytest.approx(0.6)
