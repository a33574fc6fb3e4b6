"""The dips of a sweep as a table a user loads without hom: an xarray Dataset on a ``dip`` axis
(CF attributes) written as netCDF or CSV (``hom summary FILE.nc --dips DIPS.nc|.csv``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hom.dips import ALPHA, BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED, MEASURES, MIN_DEPTH, NULL_DRAWS, NULL_GAMMA

#: The bound classes a dip can be filled by, in the order of their codes in ``main_class``.
FILL_CLASSES = ("promenade_symmetric", "promenade_asymmetric", "promenade_circular", "orbit_small", "orbit_large",
                "chase_circular", "chase_straight")
_FLOAT_COLUMNS = {
    "tau": ("lambda_F", "path difference at the centre of the dip's bottom"),
    "depth": ("1", "P_max - P_min of P(uncorrelated)"),
    "width": ("lambda_F", "full width at half depth"),
    "visibility": ("1", "depth / P_max"),
    "p_max": ("1", "reference level: the largest P(uncorrelated) over tau"),
    "p_min": ("1", "lowest P(uncorrelated) in the dip"),
    "tau_left": ("lambda_F", "left half-depth crossing"),
    "tau_right": ("lambda_F", "right half-depth crossing"),
    "significance": ("1", "family-wise p-value of the dip against a flat, dip-free curve"),
    "found": ("1", "share of bootstrap resamples that found the dip"),
    "tau_step": ("lambda_F", "spacing of the tau grid"),
}
_ERROR_WORDS = {"tau": "1-sigma error of tau (bootstrap spread and the grid's dtau/sqrt(12) in quadrature)",
                "width": "1-sigma error of width (bootstrap spread and both crossings' dtau/sqrt(12))",
                "depth": "1-sigma error of depth (the larger of the bootstrap spread and the cells' Wilson errors)",
                "visibility": "1-sigma error of visibility (the larger of the bootstrap spread and the cells' "
                              "Wilson errors)"}


def dips_dataset(rows: list[dict], *, attrs: dict | None = None):
    """The dips of :func:`hom.analysis.dip_table` as an xarray Dataset on a ``dip`` axis (CF
    attributes; blocks without a dip left out), loadable without hom."""
    import xarray as xr

    rows = [r for r in rows if r.get("depth", 0) > 0]
    n = len(rows)
    data = {"point_name": ("dip", np.array([str(r["point"]) for r in rows], dtype=object),
                           {"long_name": "point the dip belongs to"})}
    if any("angle" in r for r in rows):
        data["angle"] = ("dip", np.array([r.get("angle", np.nan) for r in rows]),
                         {"units": "degree", "long_name": "crossing angle"})
    if any("noise" in r for r in rows):
        data["noise"] = ("dip", np.array([r.get("noise", np.nan) for r in rows]),
                         {"units": "1", "long_name": "noise strength eps [(1/k_F)^2/(T_F M_e)]"})
    for key, (units, long_name) in _FLOAT_COLUMNS.items():
        data[key] = ("dip", np.array([float(r.get(key, np.nan)) for r in rows]), {"units": units, "long_name": long_name})
        if key in MEASURES:
            data[f"{key}_error"] = ("dip", np.array([float(r.get(f"{key}_error", np.nan)) for r in rows]),
                                    {"units": units, "long_name": _ERROR_WORDS[key]})
    data["open"] = ("dip", np.array([int(r["open"]) for r in rows], dtype=np.int8),
                    {"long_name": "a half-depth side runs off the tau grid", "flag_values": np.array([0, 1], np.int8),
                     "flag_meanings": "closed open"})
    data["mirrored"] = ("dip", np.array([int(r.get("mirrored", False)) for r in rows], dtype=np.int8),
                        {"long_name": "found on the curve mirrored by P(tau) = P(-tau)",
                         "flag_values": np.array([0, 1], np.int8), "flag_meanings": "as_swept mirrored"})
    share = np.array([[r.get("shares", {}).get(c, np.nan) for c in FILL_CLASSES] for r in rows]).reshape(n, len(FILL_CLASSES))
    share_err = np.array([[r.get("share_errors", {}).get(c, np.nan) for c in FILL_CLASSES] for r in rows]).reshape(n, len(FILL_CLASSES))
    data["share"] = (("dip", "fill_class"), share, {"units": "1", "long_name": "mean share of the missing probability"})
    data["share_error"] = (("dip", "fill_class"), share_err, {"units": "1", "long_name": "1-sigma bootstrap error of share"})
    main = np.array([int(np.nanargmax(s)) if np.isfinite(s).any() else -1 for s in share], dtype=np.int8)
    data["main_class"] = ("dip", main, {"long_name": "class with the largest share (-1: none)",
                                        "flag_values": np.arange(-1, len(FILL_CLASSES), dtype=np.int8),
                                        "flag_meanings": "none " + " ".join(FILL_CLASSES)})
    ds = xr.Dataset(data, coords={"dip": np.arange(n), "fill_class": list(FILL_CLASSES)})
    ds["dip"].attrs = {"long_name": "dip index"}
    ds["fill_class"].attrs = {"long_name": "bound outcome class"}
    ds.attrs = {"Conventions": "CF-1.8", "title": "HOM dips with their errors (hom.dips)",
                "detector": f"flat-null parametric bootstrap, family-wise alpha {ALPHA:g}, min depth {MIN_DEPTH:g}, "
                            f"{NULL_DRAWS} null curves per level, Berger-Boos gamma {NULL_GAMMA:g}",
                "bootstrap_resamples": BOOTSTRAP_RESAMPLES, "bootstrap_seed": BOOTSTRAP_SEED, **(attrs or {})}
    return ds


def write_dips(rows: list[dict], path, *, attrs: dict | None = None):
    """Write the dips to ``path``: netCDF (``.nc``) or CSV (``.csv``, one row per dip)."""
    path = Path(path)
    ds = dips_dataset(rows, attrs=attrs)
    if path.suffix == ".csv":
        table = ds.drop_dims("fill_class").to_dataframe()
        for c in FILL_CLASSES:
            table[f"share_{c}"] = ds.share.sel(fill_class=c).values
            table[f"share_{c}_error"] = ds.share_error.sel(fill_class=c).values
        table.to_csv(path)
    else:
        ds.to_netcdf(path, engine="netcdf4")
    return path
