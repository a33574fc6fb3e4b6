"""The performance page's numbers, measured and tabulated: `hom bench` (median of repeats), a timed
`hom sweep --preset paper` and the wall-time profile of a sweep (tools/profile_sweep.py), for this
checkout or another commit's (its interpreter), interleaved so a slow spell of the machine hits
both; and the markdown tables of docs/performance.md from what was measured.

    python tools/measure_performance.py run --label NAME=PYTHON [--label NAME=PYTHON ...] [--rounds 3]
        [--config NAME=TOML] [--bench-row NAME=ROW]   (a label's paper sweep and bench row)
    python tools/measure_performance.py dip-map    # the whole dip map, alone, against data/dip_map.nc
    python tools/measure_performance.py table      # docs/_performance.md from data/performance/*.json
"""

import argparse
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "data" / "performance"
#: The whole-map measurement (``dip-map``), beside the checkouts' rounds.
DIP_MAP = OUT / "dip_map_whole.json"
PROFILE = ROOT / "tools" / "profile_sweep.py"
#: Trajectories per bench batch: hom bench's default, and about a sweep's chunk (30 realisations
#: x 19 tau x 2 droplets), where the per-launch overhead no longer dominates.
BENCH_BATCHES = (64, 1024)


def _cpu() -> str:
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return platform.processor()


def _checkout(python: str) -> Path:
    return Path(python).absolute().parents[2]  # the venv's checkout (not where its interpreter links to)


def _commit(checkout: Path) -> str:
    return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=checkout, capture_output=True,
                          text=True).stdout.strip()


def _run_settings(checkout: Path, config: str | None) -> list[str]:
    """KEY=VALUE of a config's [run] section, but for its realisations and t_end: what the
    profile of a label with that config runs with (tools/profile_sweep.py --run)."""
    if not config:
        return []
    import tomllib

    run = tomllib.loads((checkout / config).read_text()).get("run", {})
    return [f"{key}={value}" for key, value in run.items() if key not in ("realisations", "t_end")]


def _one_round(python: str, tmp: str, k: int, config: str | None = None) -> dict:
    """One timed paper sweep (the preset, or ``config``: a TOML path in the checkout), one bench
    and one profile (with the config's [run] settings) of a checkout."""
    checkout = _checkout(python)
    sweep = [config] if config else ["--preset", "paper"]
    t0 = time.perf_counter()
    subprocess.run([python, "-m", "hom.sweep", *sweep, "--out", f"{tmp}/paper{k}.nc", "--quiet"],
                   cwd=checkout, check=True, capture_output=True)
    wall = time.perf_counter() - t0
    benches = {}
    for n in BENCH_BATCHES:
        path = Path(tmp) / f"bench{k}-{n}.json"
        subprocess.run([python, "-m", "hom.bench", "--trajectories", str(n), "--repeats", "5", "--brute-steps", "40",
                        "--no-reference", "--json", str(path)], cwd=checkout, check=True, capture_output=True)
        benches[str(n)] = json.loads(path.read_text())
    extra = [a for item in _run_settings(checkout, config) for a in ("--run", item)]
    prof = subprocess.run([python, str(PROFILE), *extra], cwd=checkout, check=True, capture_output=True, text=True)
    return {"paper_wall_s": wall, "benches": benches,
            "profile": [line for line in prof.stdout.splitlines() if line.startswith(("preset", "|"))]}


def measure(pythons: dict, rounds: int, configs: dict | None = None, bench_rows: dict | None = None) -> dict:
    """Every checkout measured round after round, interleaved, so a slow spell hits all alike;
    ``configs`` and ``bench_rows`` by label: the paper sweep's config and the bench row that is
    the label's path (default: the preset, and gauss or tiered)."""
    configs, bench_rows, out = configs or {}, bench_rows or {}, {}
    for label, python in pythons.items():
        checkout = _checkout(python)
        out[label] = {"python": python, "checkout": str(checkout), "cpu": _cpu(), "commit": _commit(checkout),
                      "paper_config": configs.get(label), "bench_row": bench_rows.get(label), "rounds": []}
    with tempfile.TemporaryDirectory() as tmp:
        for label, python in pythons.items():  # compile each checkout's kernels outside the clock
            subprocess.run([python, "-m", "hom.sweep", "--preset", "tiny", "--out", f"{tmp}/warm-{len(label)}.nc",
                            "--quiet"], cwd=_checkout(python), check=True, capture_output=True)
        for k in range(rounds):
            for label, python in pythons.items():
                out[label]["rounds"].append(_one_round(python, tmp, k, configs.get(label)))
    return out


def _median_range(values) -> str:
    return f"{statistics.median(values):.1f} ({min(values):.1f}–{max(values):.1f})"


def _bench_path(rows: dict, row: str | None = None) -> str:
    return row or ("gauss" if "gauss" in rows else "tiered")


def measure_dip_map(python: str) -> dict:
    """The whole dip map swept alone by a checkout (its wall, CPU time and peak memory), and
    whether every data variable is the same bit for bit as the shipped data/dip_map.nc's."""
    import numpy as np
    import xarray as xr

    checkout = _checkout(python)
    commit = _commit(checkout)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "dip_map.nc"
        t0 = time.perf_counter()
        subprocess.run([python, "-m", "hom.sweep", "--preset", "dip_map", "--out", str(out), "--quiet"],
                       cwd=checkout, check=True)
        wall = time.perf_counter() - t0
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
        with xr.open_dataset(ROOT / "data" / "dip_map.nc") as shipped, xr.open_dataset(out) as new:
            differ = [v for v in shipped.data_vars if not np.array_equal(shipped[v].values, new[v].values,
                                                                         equal_nan=shipped[v].dtype.kind == "f")]
            n = int(np.prod([shipped.sizes[d] for d in ("point", "tau", "realisation")]))
            made_by = shipped.attrs.get("git_commit", "")[:7]
            n_vars = len(shipped.data_vars)
    return {"commit": commit, "cpu": _cpu(), "cores": os.cpu_count(),
            "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "trajectories": n, "wall_s": round(wall, 2),
            "user_s": round(usage.ru_utime, 2), "max_rss_kB": usage.ru_maxrss, "trajectories_per_s": round(n / wall, 1),
            "shipped_made_by": made_by, "data_variables": n_vars, "differing_variables": differ}


def dip_map_line() -> list[str]:
    if not DIP_MAP.exists():
        return []
    d = json.loads(DIP_MAP.read_text())
    same = ("every one of its " + str(d["data_variables"]) + " data variables the same bit for bit as"
            if not d["differing_variables"] else "differing in " + ", ".join(d["differing_variables"]) + " from")
    return [f"The whole dip map (`dip-map`, {d['commit']}, {d['date'][:10]}, alone): {d['trajectories']:,} trajectories "
            f"in {d['wall_s']:.0f} s ({d['wall_s'] / 60:.1f} min, {d['trajectories_per_s']:.1f} trajectories/s, "
            f"{d['user_s']:.0f} s CPU, {d['max_rss_kB'] / 1024:.0f} MB), {same} the shipped data/dip_map.nc "
            f"(made by {d['shipped_made_by']}).", ""]


def table() -> str:
    runs = {p.stem: json.loads(p.read_text()) for p in sorted(OUT.glob("*.json")) if p != DIP_MAP}
    head = ["measured", "commit", "rounds", "`hom sweep --preset paper` wall (s)"]
    head += [f"`hom bench` trajectories/s, {n} per batch" for n in BENCH_BATCHES]
    head += ["terms per step", "ns per term (1024 per batch)"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for label, r in runs.items():
        cells = [label, r["commit"], str(len(r["rounds"])), _median_range([x["paper_wall_s"] for x in r["rounds"]])]
        for n in BENCH_BATCHES:
            rows = [x["benches"][str(n)]["rows"] for x in r["rounds"]]
            path = _bench_path(rows[0], r.get("bench_row"))
            cells.append(_median_range([x[path]["trajectories_per_s_t250"] for x in rows]) + f" ({path})")
        rows = [x["benches"][str(BENCH_BATCHES[-1])]["rows"] for x in r["rounds"]]
        path = _bench_path(rows[0], r.get("bench_row"))
        cells += [f"{rows[0][path]['terms_per_traj_step']:.0f}", f"{statistics.median([x[path]['ns_per_term'] for x in rows]):.2f}"]
        lines.append("| " + " | ".join(cells) + " |")
    base = next((label for label in runs if "19ccc22" in label), None)
    for a, ra in runs.items():  # each checkout against the baseline (the tiers of 19ccc22)
        if base is None or a == base:
            continue
        rb = runs[base]
        ratio = [a + " / " + base, "", "", f"{statistics.median([x['paper_wall_s'] for x in rb['rounds']]) / statistics.median([x['paper_wall_s'] for x in ra['rounds']]):.2f}x faster"]
        for n in BENCH_BATCHES:
            speed = [statistics.median([x["benches"][str(n)]["rows"][_bench_path(x["benches"][str(n)]["rows"], rr.get("bench_row"))]["trajectories_per_s_t250"]
                              for x in rr["rounds"]]) for rr in (ra, rb)]
            ratio.append(f"{speed[0] / speed[1]:.2f}x")
        lines.append("| " + " | ".join(ratio + ["", ""]) + " |")
    lines.append("")
    for label, r in runs.items():
        prof = r["rounds"][len(r["rounds"]) // 2]["profile"]
        lines += [f"Profile, {label} ({r['commit']}, the middle round): " + prof[0], "", *prof[1:], ""]
    lines += dip_map_line()
    cpus = {r["cpu"] for r in runs.values()}
    lines.append(f"Measured on: {', '.join(sorted(cpus))}, 2 cores, the checkouts interleaved round by round.")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    sub = ap.add_subparsers(dest="what", required=True)
    run = sub.add_parser("run", help="measure checkouts, interleaved")
    run.add_argument("--label", action="append", required=True, metavar="NAME=PYTHON",
                     help="a checkout's name and its venv's python (NAME alone: this one's)")
    run.add_argument("--rounds", type=int, default=3)
    run.add_argument("--config", action="append", default=[], metavar="NAME=TOML",
                     help="that label's paper sweep: this config (a path in its checkout) instead of the preset")
    run.add_argument("--bench-row", action="append", default=[], metavar="NAME=ROW",
                     help="that label's row of hom bench (default: gauss, or tiered where there is none)")
    dip = sub.add_parser("dip-map", help="time the whole dip map alone and compare it with data/dip_map.nc")
    dip.add_argument("--python", default=sys.executable, help="the checkout's venv python (default: this one)")
    sub.add_parser("table", help="write docs/_performance.md")
    args = ap.parse_args()
    if args.what == "run":
        OUT.mkdir(parents=True, exist_ok=True)
        pythons = dict(item.split("=", 1) if "=" in item else (item, sys.executable) for item in args.label)
        configs = dict(item.split("=", 1) for item in args.config)
        bench_rows = dict(item.split("=", 1) for item in args.bench_row)
        for label, result in measure(pythons, args.rounds, configs, bench_rows).items():
            (OUT / f"{label}.json").write_text(json.dumps(result, indent=1))
            print(f"wrote {OUT / (label + '.json')}")
    elif args.what == "dip-map":
        OUT.mkdir(parents=True, exist_ok=True)
        DIP_MAP.write_text(json.dumps(measure_dip_map(args.python), indent=1))
        print(f"wrote {DIP_MAP}")
    else:
        (ROOT / "docs" / "_performance.md").write_text(table())
        print("wrote docs/_performance.md")


if __name__ == "__main__":
    main()
