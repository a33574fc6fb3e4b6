"""The performance page's numbers, measured and tabulated: `hom bench` (median of repeats), a timed
`hom sweep --preset paper` and the wall-time profile of a sweep (tools/profile_sweep.py), for this
checkout or another commit's (its interpreter), interleaved so a slow spell of the machine hits
both; and the markdown tables of docs/performance.md from what was measured.

    python tools/measure_performance.py run --label NAME [--python OTHER/.venv/bin/python] [--rounds 2]
    python tools/measure_performance.py table      # docs/_performance.md from data/performance/*.json
"""

import argparse
import json
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "data" / "performance"
PROFILE = ROOT / "tools" / "profile_sweep.py"


def _cpu() -> str:
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return platform.processor()


def measure(python: str, rounds: int) -> dict:
    checkout = Path(python).absolute().parents[2]  # the venv's checkout (not where its interpreter links to)
    out = {"python": python, "checkout": str(checkout), "cpu": _cpu(), "paper_wall_s": [], "bench": None}
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=checkout, capture_output=True, text=True)
    out["commit"] = commit.stdout.strip()
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([python, "-m", "hom.sweep", "--preset", "tiny", "--out", f"{tmp}/warm.nc", "--quiet"],
                       cwd=checkout, check=True, capture_output=True)
        for k in range(rounds):
            t0 = time.perf_counter()
            subprocess.run([python, "-m", "hom.sweep", "--preset", "paper", "--out", f"{tmp}/paper{k}.nc", "--quiet"],
                           cwd=checkout, check=True, capture_output=True)
            out["paper_wall_s"].append(time.perf_counter() - t0)
        bench = Path(tmp) / "bench.json"
        subprocess.run([python, "-m", "hom.bench", "--repeats", "5", "--no-reference", "--json", str(bench)],
                       cwd=checkout, check=True, capture_output=True)
        out["bench"] = json.loads(bench.read_text())
        prof = subprocess.run([python, str(PROFILE)], cwd=checkout, check=True, capture_output=True, text=True)
        out["profile"] = [line for line in prof.stdout.splitlines() if line.startswith(("preset", "|"))]
    return out


def table() -> str:
    runs = {p.stem: json.loads(p.read_text()) for p in sorted(OUT.glob("*.json"))}
    lines = ["| measured | commit | `hom sweep --preset paper` wall (s) | `hom bench` trajectories/s (t = 250): "
             + "default path | terms per step | ns per term |", "|---|---|---|---|---|---|"]
    for label, r in runs.items():
        rows = r["bench"]["rows"]
        path = "gauss" if "gauss" in rows else "tiered"
        walls = ", ".join(f"{w:.1f}" for w in r["paper_wall_s"])
        lines.append(f"| {label} | {r['commit']} | {walls} | {rows[path]['trajectories_per_s_t250']:.1f} ({path}) | "
                     f"{rows[path]['terms_per_traj_step']:.0f} | {rows[path]['ns_per_term']:.2f} |")
    lines.append("")
    for label, r in runs.items():
        lines += [f"Profile, {label} ({r['commit']}): " + r["profile"][0], "", *r["profile"][1:], ""]
    cpus = {r["cpu"] for r in runs.values()}
    lines.append(f"Measured on: {', '.join(sorted(cpus))}, 2 cores.")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    sub = ap.add_subparsers(dest="what", required=True)
    run = sub.add_parser("run", help="measure one checkout")
    run.add_argument("--label", required=True)
    run.add_argument("--python", default=sys.executable)
    run.add_argument("--rounds", type=int, default=2)
    sub.add_parser("table", help="write docs/_performance.md")
    args = ap.parse_args()
    if args.what == "run":
        OUT.mkdir(parents=True, exist_ok=True)
        (OUT / f"{args.label}.json").write_text(json.dumps(measure(args.python, args.rounds), indent=1))
        print(f"wrote {OUT / (args.label + '.json')}")
    else:
        (ROOT / "docs" / "_performance.md").write_text(table())
        print("wrote docs/_performance.md")


if __name__ == "__main__":
    main()
