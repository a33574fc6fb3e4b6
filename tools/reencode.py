"""Rewrite shipped datasets with the current netCDF writer (CF-1.8 text as char arrays), leaving
every value as it is; optionally correct the recorded code commit. Notes both in ``history``.

    python tools/reencode.py [--commit SHA] FILE.nc ...
"""

import argparse
import datetime as dt
import pathlib

import xarray as xr

from hom.sweep import REFERENCE, write_netcdf


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="+", type=pathlib.Path)
    ap.add_argument("--commit", help="the commit whose code computed the files (if the attribute is wrong)")
    args = ap.parse_args(argv)
    now = dt.datetime.now(dt.timezone.utc).replace(microsecond=0).isoformat()
    for path in args.files:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            ds = ds.load()
        notes = []
        if ds.attrs.get("Conventions") != "CF-1.8":
            notes.append(f"Conventions {ds.attrs.get('Conventions')} -> CF-1.8, text as char arrays")
            ds.attrs["Conventions"] = "CF-1.8"
        if args.commit and ds.attrs.get("git_commit") != args.commit:
            notes.append(f"git_commit {ds.attrs.get('git_commit')} -> {args.commit} (the code the sweep ran)")
            ds.attrs["git_commit"] = args.commit
        if ds.attrs.get("references") != REFERENCE:
            notes.append("references: the arXiv reference only (the journal one could not be checked)")
            ds.attrs["references"] = REFERENCE
        for var in ds.variables.values():
            var.encoding = {}
        if notes:
            ds.attrs["history"] = ds.attrs["history"] + f"\n{now} tools/reencode.py: " + "; ".join(notes)
        write_netcdf(ds, path)
        print(path, "; ".join(notes) or "unchanged values, rewritten")


if __name__ == "__main__":
    main()
