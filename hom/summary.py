"""What ``hom summary`` prints: per point the class table, the paper's 20 % classes and every
dip with its errors and significance (``python -m hom.summary FILE.nc`` prints the same)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from hom.analysis import CLASSES, MARKER_THRESHOLD, _blocks, classes_seen, dip_table, probabilities
from hom.dips import ALPHA, MIN_DEPTH
from hom.errors import DatasetError
from hom.store import open_sweep

__all__ = ["summary_text", "dip_line", "seen_line"]


def _point_header(ds: xr.Dataset, k: int) -> str:
    bits = []
    for name, label, fmt in (("d_hat", "d_hat", ".3g"), ("gamma_ratio", "Gamma", ".3g"), ("drag", "C", ".3g"),
                             ("a_A", "a_A", ".4g"), ("kappa", "kappa", ".3f"), ("beta", "beta", ".3f"),
                             ("speed", "V", ".3f")):
        if name in ds.coords and np.isfinite(float(ds[name].values[k])):
            bits.append(f"{label} {float(ds[name].values[k]):{fmt}}")
    if "diameter_ratio" in ds.coords and abs(float(ds.diameter_ratio.values[k]) - 1.0) > 1e-12:
        d = ds.droplet_d_hat.values[k]
        v = ds.droplet_speed.values[k]
        bits = [b for b in bits if not b.startswith(("d_hat", "kappa", "beta", "V "))]
        bits.insert(0, f"unequal droplets d2/d1 {float(ds.diameter_ratio.values[k]):.3g} (d_hat {d[0]:.3g}, {d[1]:.3g}; "
                       f"V {v[0]:.3f}, {v[1]:.3f})")
    n = ds.sizes["realisation"]
    return f"point {ds.point_name.values[k]}  ({', '.join(bits)}; {n} realisations per tau)"


def _pm(d: dict, key: str, fmt: str = ".2f") -> str:
    err = d.get(f"{key}_error")
    return f"{d[key]:{fmt}}" + (f" ± {err:{fmt}}" if err is not None and np.isfinite(err) else "")


def _p_value(p: float) -> str:
    return f"p {p:.2g}" if p >= 1e-3 else "p < 0.001"


def dip_line(d: dict) -> str:
    """One dip as printed by ``hom summary``: each number with its 1-sigma error, the tau grid's
    step beside the position, and the dip's family-wise significance."""
    width = "open" if d["open"] else _pm(d, "width")
    errors = d.get("share_errors", {})
    shares = d.get("shares", {})
    filled = ", ".join(f"{c} {shares[c]:.2f}" + (f" ± {errors[c]:.2f}" if np.isfinite(errors.get(c, np.nan)) else "")
                       for c in d["classes"]) or "-"
    step = f" (step {d['tau_step']:.2f}{', symmetric about 0' if d.get('mirrored') and d['tau'] == 0 else ''})" \
        if "tau_step" in d else ""
    found = f", found in {100 * d['found']:.0f} % of resamples" if np.isfinite(d.get("found", np.nan)) else ""
    significance = f" [{_p_value(d['significance'])}{found}]" if "significance" in d else ""
    return (f"dip at tau {_pm(d, 'tau')}{step}: depth {_pm(d, 'depth')}, width {width}, visibility "
            f"{_pm(d, 'visibility')}, filled by {filled}{significance}")


#: What the summary says its dip lines mean.
DIP_LEGEND = (f"dips: runs of tau where P(uncorrelated) lies below its maximum at family-wise p <= {ALPHA:g} "
              f"against a flat curve and at least {MIN_DEPTH:g} deep; ± 1 sigma; 'filled by': each class's share of "
              "the missing probability P_max - P(tau), averaged over the dip (named above 0.2)")


def seen_line(seen: dict) -> str:
    """The paper's statistic for one point: the classes above 20 % at some tau (classes_seen)."""
    names = ", ".join(seen["classes"]) or "none (uncorrelated only)"
    return f"  above {100 * MARKER_THRESHOLD:.0f} % at some tau (the paper's markers): {names}"


def summary_text(ds: xr.Dataset) -> str:
    """Per point: a row per tau [lambda_F] with the percentage of each class that occurs there,
    the classes above 20 % at some tau, then the dips (tau, depth, width, visibility, classes,
    significance). What a sweep prints at its end. On a noise axis that starts at eps = 0, the
    noise-free block of each point, then one compact table per point: each noise-free dip's
    visibility against eps with its interval (hom.noise.noise_table)."""
    compact = "noise" in ds.dims and ds.sizes["noise"] > 1 and float(ds.noise.values[0]) == 0.0
    if compact:
        from hom.noise import followed_dips, noise_table

        quiet = ds.isel(noise=[0])
        tables = noise_table(followed_dips(ds)) or ["noise: no noise-free dip to follow across eps"]
        return summary_text(quiet).replace(", noise 0", ", noise 0 (the noise-free block)") + "\n\n" + "\n".join(tables)
    prob = probabilities(ds)
    dips = dip_table(ds)
    seen_at = _classes_seen_per_block(ds)
    lines = [str(ds.attrs.get("title", "hom sweep")), DIP_LEGEND]
    for sel, labels in _blocks(ds):
        k = sel["point"]
        pk = prob.probability.isel(sel)
        present = [c for c in CLASSES if float(pk.sel(outcome_class=c).max()) > 0]
        widths = [max(6, len(c)) for c in present]
        header = (_point_header(ds, k) + (f", angle {labels['angle']:g} degrees" if "angle" in labels else "")
                  + (f", noise {labels['noise']:g}" if "noise" in labels else ""))
        lines += ["", header,
                  "  tau/lambda_F " + " ".join(f"{c:>{w}}" for c, w in zip(present, widths)) + "   (% of runs)"]
        for t in range(ds.sizes["tau"]):
            row = [100.0 * float(pk.isel(tau=t).sel(outcome_class=c)) for c in present]
            lines.append(f"  {float(ds.tau.values[t]):12.2f} " + " ".join(f"{v:{w}.1f}" for v, w in zip(row, widths)))
        lines.append(seen_line(seen_at(sel)))
        found = [d for d in dips if all(d.get(key) == v for key, v in labels.items()) and d["depth"] > 0]
        if not found:
            lines.append("  dips: none")
        for d in found:
            lines.append("  " + dip_line(d))
    return "\n".join(lines)


def _classes_seen_per_block(ds: xr.Dataset):
    """selection -> classes_seen of that block alone (a point at one angle, one noise)."""
    def seen(sel):
        block = ds.isel({d: [i] if d == "point" else i for d, i in sel.items()})
        return next(iter(classes_seen(block).values()))
    return seen


def main(argv=None) -> int:
    """``python -m hom.summary FILE.nc`` (the same as ``hom summary FILE.nc``): print a dataset's
    class table and dips."""
    import argparse
    import sys

    ap = argparse.ArgumentParser(prog="python -m hom.summary",
                                 description="Print the class probabilities and dips of a hom sweep dataset.")
    ap.add_argument("dataset", help="a netCDF file written by hom sweep")
    args = ap.parse_args(argv)
    try:
        ds = open_sweep(args.dataset)
    except DatasetError as exc:
        sys.stderr.write(f"hom.summary: error: {exc}\n")
        return 2
    try:
        print(summary_text(ds))
    except BrokenPipeError:  # e.g. piped into head
        sys.stderr.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
