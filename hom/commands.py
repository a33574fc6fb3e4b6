"""The ``hom`` subcommands that answer questions about what is shipped and what a file holds:
``hom presets`` (every preset, what it is, how much work) and ``hom plot`` (the figure that fits a
dataset), and ``hom compare``'s table. hom.cli wires them to the command line."""

from __future__ import annotations

import re
from pathlib import Path

from hom.errors import ConfigError, DatasetError


def preset_description(name: str) -> str:
    """The first sentence of a preset's leading comment, else its title."""
    from hom.config import PRESET_DIR, load_preset

    lines = []
    for line in (PRESET_DIR / f"{name}.toml").read_text().splitlines():
        if not line.startswith("#"):
            break
        lines.append(line.lstrip("# ").strip())
    text = " ".join(lines)
    if not text:
        return str(load_preset(name).data["title"])
    text = re.sub(r"^Write \S+\.toml: ", "", text)  # a preset a tool writes says so first
    first = text.split(". ")[0].rstrip(".")
    return first if len(first) <= 110 else first[:107].rstrip() + "..."


def presets_table() -> str:
    """Name, what it is, and its work (trajectories and run length) for every shipped preset."""
    from hom.config import load_preset, preset_names
    from hom.plan import plan_chunks

    rows = []
    for name in preset_names():
        cfg = load_preset(name)
        n = sum(c.size for c in plan_chunks(cfg))
        rows.append((name, f"{n:,} runs to t = {cfg.section('run')['t_end']:g}", preset_description(name)))
    width = max(len(r[0]) for r in rows)
    work = max(len(r[1]) for r in rows)
    return "\n".join(f"{a:<{width}}  {b:>{work}}  {c}" for a, b, c in rows)


def check_figure_path(out: Path) -> Path:
    """A figure's output path, checked before any work: a known image type in an existing folder."""
    out = Path(out)
    if out.suffix.lower() not in (".png", ".pdf", ".svg"):
        raise ConfigError(f"--out {str(out)!r}: allowed endings .png, .pdf, .svg")
    if not out.parent.exists():
        raise ConfigError(f"--out {str(out)!r}: folder {str(out.parent)!r} does not exist")
    return out


def figure_for(ds):
    """(figure, what it shows) for a sweep dataset: visibility against eps on a noise axis, the
    angle figure on an angle axis, the dip map's panels for a dip map, else P(class | tau) per point."""
    from hom import dipmap, plots

    if "noise" in ds.dims:
        from hom import noise, noiseplots

        if float(ds.noise.values[0]) != 0.0:
            raise DatasetError("a noise axis without eps = 0 has no noise-free dips to follow")
        return noiseplots.noise_figure(noise.followed_dips(ds)), "visibility of each noise-free dip against eps"
    if "angle" in ds.dims:
        return plots.angle_figure(ds), "the dips against the crossing angle"
    names = [str(n) for n in ds.point_name.values]
    if sum(n.startswith("C=") for n in names) >= 10:
        return dipmap.dip_map_figure(dipmap.map_table(ds)), "the dip map over (diameter, Gamma/Gamma_F)"
    return plots.dip_figure(ds), "P(class | tau) at each point"


def compare_table(result: dict, a_name: str, b_name: str) -> str:
    """hom compare's readable table: per point, outcomes that differ and the largest probability
    change over its error, then the totals."""
    lines = [f"{a_name} against {b_name}: {result['outcomes_differ']} of {result['runs']} outcomes differ",
             f"{'point':<28s} {'differ':>7s} {'max |dP|':>9s} {'max |dP|/sigma':>15s}"]
    for name, p in result["per_point"].items():
        lines.append(f"{name:<28s} {p['outcomes_differ']:7d} {p['max_abs_dp']:9.3f} {p['max_dp_over_sigma']:15.2f}")
    lines.append(f"{'all':<28s} {result['outcomes_differ']:7d} {result['max_abs_dp']:9.3f} "
                 f"{result['max_dp_over_sigma']:15.2f}")
    return "\n".join(lines)


def compare_warnings(a, b) -> list[str]:
    """What makes two datasets not a paired comparison: a different seed or config (its digest)."""
    import hashlib
    import json

    from hom.store import config_of

    ca, cb = config_of(a), config_of(b)
    out = []
    if ca.get("seed") != cb.get("seed"):
        out.append(f"the seeds differ ({ca.get('seed')} and {cb.get('seed')}): the launches are independent, not "
                   "paired, so differing outcomes are expected")
    digest = [hashlib.sha256(json.dumps(c.get("raw", c), sort_keys=True).encode()).hexdigest()[:12] for c in (ca, cb)]
    if digest[0] != digest[1]:
        out.append(f"the configs differ (digests {digest[0]} and {digest[1]})")
    return out

