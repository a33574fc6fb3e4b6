"""Analysis of sweep datasets: class probabilities, HOM dips, widths and visibilities.

Everything takes the Dataset written by ``python -m hom.sweep`` (open it with :func:`open_sweep`).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import xarray as xr

from hom.classify import Outcome
from hom.errors import DatasetError

CLASSES = [o.label for o in Outcome]


def open_sweep(path) -> xr.Dataset:
    """Open a hom sweep netCDF; a missing, corrupt or foreign file is a one-line DatasetError."""
    path = Path(path)
    if not path.exists():
        raise DatasetError(f"{str(path)!r}: no such file")
    try:
        ds = xr.open_dataset(path, engine="netcdf4")
        ds.load()
        ds.close()
    except Exception as exc:  # netCDF4 raises OSError, ValueError, RuntimeError ... on bad files
        raise DatasetError(f"{str(path)!r} is not a readable netCDF file ({exc.__class__.__name__})") from None
    missing = [k for k in ("hom_version", "config_json") if k not in ds.attrs]
    if missing or "outcome" not in ds or "flag_meanings" not in ds["outcome"].attrs:
        raise DatasetError(f"{str(path)!r} is not a hom sweep (no {', '.join(missing) or 'outcome flags'})")
    meanings = ds["outcome"].attrs["flag_meanings"].split()
    if meanings != CLASSES:
        raise DatasetError(f"{str(path)!r}: outcome classes {meanings} differ from this hom's {CLASSES}")
    return ds


def config_of(ds: xr.Dataset) -> dict:
    return json.loads(ds.attrs["config_json"])


def wilson_interval(k, n, z: float = 1.0):
    """Wilson score interval for k successes in n trials (z = 1: a one-sigma band)."""
    if not isinstance(k, xr.DataArray):
        k = np.asarray(k, dtype=float)
    if not isinstance(n, xr.DataArray):
        n = np.asarray(n, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        p = k / n
        denom = 1.0 + z * z / n
        centre = (p + z * z / (2 * n)) / denom
        half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return centre - half, centre + half


def probabilities(ds: xr.Dataset, *, z: float = 1.0) -> xr.Dataset:
    """P(class | point, tau) over realisations, with binomial (sqrt(p(1-p)/n)) errors and
    Wilson intervals at z sigma. Dims (point, tau, outcome_class)."""
    codes = ds["outcome"]
    n = (codes >= 0).sum("realisation")
    counts = xr.concat([(codes == o.value).sum("realisation") for o in Outcome], dim="outcome_class")
    counts = counts.assign_coords(outcome_class=CLASSES).transpose(..., "outcome_class")
    p = counts / n
    lo, hi = wilson_interval(counts, n, z)
    out = xr.Dataset(
        {
            "count": counts.assign_attrs(long_name="realisations in class", units="1"),
            "n": n.assign_attrs(long_name="classified realisations", units="1"),
            "probability": p.assign_attrs(long_name="probability of class", units="1"),
            "error": np.sqrt(p * (1 - p) / n).assign_attrs(long_name="binomial standard error", units="1"),
            "wilson_low": lo.assign_attrs(long_name=f"Wilson interval low ({z:g} sigma)", units="1"),
            "wilson_high": hi.assign_attrs(long_name=f"Wilson interval high ({z:g} sigma)", units="1"),
        }
    )
    return out
