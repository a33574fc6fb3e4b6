"""Where the step kernel's own time goes, function by function: what `hom bench` times on its
default path (the Gauss rule with the shared predictor, the pinned droplet, its trajectories and
steps from a fresh launch, repeated; one thread) under Linux `perf record`,
each sample inside the compiled walker module attributed to the function that holds it (the
module's object file, read with `nm`), and the functions grouped by the part of a step they do.

    python tools/kernel_profile.py [--repeats 10] [--out docs/_kernel_profile.md]
    python tools/kernel_profile.py --instructions   # the far pass's samples by kind of instruction

With --instructions it prints instead how the samples inside the far pass's compiled function
(the one holding the most) fall on moves, shuffles, arithmetic and the rest (binutils'
`objdump`). A sample lands at or just after the instruction that stalled, so the split is a
rough one.

Needs `perf` (with user-space sampling allowed: kernel.perf_event_paranoid <= 2) and binutils'
`nm` (and `objdump`) on the PATH; CPU only. Warp's JIT hides the compiled functions from perf,
so the tool maps the samples itself: the address of the step kernel's entry point (Warp's
symbol lookup) less its offset in the object file gives where the file's code lies.
"""

import argparse
import bisect
import collections
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

#: What the far pass's compiled functions' names contain.
FAR_PASS = "far_jacobian"
#: (part of a step, what the compiled function's name contains), first match counts.
GROUPS = (("far nodes: push and Jacobian (far_jacobian)", FAR_PASS),
          ("near nodes, both stages (pair_push)", "pair_push"),
          ("full sums, guard fall-backs (history_sum)", "history_sum"),
          ("the step around them (advance_heun)", "advance_heun"))


def child(repeats: int, info: Path) -> None:
    """The profiled run: the bench's ensemble built and stepped ``repeats`` times; then where the code is."""
    import ctypes

    from hom.bench import _launch
    from hom.device import init_warp
    from hom.engine import Ensemble
    from hom.kernels import walker
    from hom.numerics import Numerics

    bench = bench_defaults()
    init_warp("cpu")
    p, pos, vel = _launch(bench.trajectories)
    numerics = Numerics(tiers="gauss", bessel="table", integrator="heun")  # advance_heun is what it hooks
    for _ in range(repeats):
        Ensemble(p, pos, vel, numerics=numerics, device="cpu").advance(bench.steps)
    module_exec = next(iter(walker.advance_heun.module.execs.values()))
    name = module_exec.kernel_names[walker.advance_heun] + "_cpu_forward"
    hooks = module_exec.get_kernel_hooks(walker.advance_heun)
    info.write_text(json.dumps({"binary": module_exec.binary_path, "entry": name,
                                "address": ctypes.cast(hooks.forward, ctypes.c_void_p).value}))


def bench_defaults() -> argparse.Namespace:
    """`hom bench`'s default options (its trajectories per batch and steps per repeat)."""
    from hom.bench import add_arguments

    ap = argparse.ArgumentParser()
    add_arguments(ap)
    return ap.parse_args([])


def symbols(binary: str) -> list[tuple[int, int, str]]:
    """(offset, size, name) of the object file's functions, sorted by offset."""
    out = subprocess.run(["nm", "--defined-only", "-S", binary], check=True, capture_output=True, text=True).stdout
    rows = []
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[2] in "tT":
            rows.append((int(parts[0], 16), int(parts[1], 16), parts[3]))
    return sorted(rows)


def group_of(name: str) -> str:
    return next((label for label, mark in GROUPS if mark in name), "other compiled code")


def samples_by_function(ips: list[int], syms: list[tuple[int, int, str]], base: int) -> dict:
    """{(offset, size, name): Counter of the samples' offsets} for the functions the sample
    addresses fall inside."""
    starts = [s for s, _, _ in syms]
    found = collections.defaultdict(collections.Counter)
    for ip in ips:
        k = bisect.bisect_right(starts, ip - base) - 1
        if k >= 0 and ip - base < syms[k][0] + syms[k][1]:
            found[syms[k]][ip - base] += 1
    return found


def attribute(found: dict) -> dict[str, int]:
    """Samples per group (samples_by_function's mapping)."""
    counts = {}
    for (_, _, name), samples in found.items():
        group = group_of(name)
        counts[group] = counts.get(group, 0) + sum(samples.values())
    return counts


#: Kinds of x86 instruction, by mnemonic (first match counts; the rest is "other").
KINDS = (("moves", r"v?mov(upd|apd|ups|aps|q|sd|d|slq|abs|zbl|l)?$"),
         ("shuffles, broadcasts and extracts",
          r"v(shuf|unpck|extract|blend|movddup|perm|broadcast|insert|pextr|pinsr|pmov)"),
         ("arithmetic", r"v(f?n?m(add|sub)|mul|add|sub|div|sqrt)"))


def kind_of(mnemonic: str) -> str:
    return next((label for label, pattern in KINDS if re.match(pattern, mnemonic)), "other")


def instruction_kinds(found: dict, binary: str) -> tuple[str, int, dict[str, int], int]:
    """(function, samples in it, samples per kind of instruction, of them on moves to or from the
    stack) for the far pass's compiled function holding the most samples (samples_by_function's
    mapping)."""
    (start, size, name), samples = max(((sym, c) for sym, c in found.items() if FAR_PASS in sym[2]),
                                       key=lambda item: sum(item[1].values()))
    dis = subprocess.run(["objdump", "-d", "--no-show-raw-insn", f"--start-address={start}",
                          f"--stop-address={start + size}", binary], check=True, capture_output=True, text=True).stdout
    kinds, stack = collections.Counter(), 0
    for line in dis.splitlines():
        m = re.match(r"\s*([0-9a-f]+):\s+(\S+)\s*(.*)", line)
        if not m:
            continue
        n = samples.get(int(m.group(1), 16), 0)
        kind = kind_of(m.group(2))
        kinds[kind] += n
        if kind == "moves" and re.search(r"\(%r[sb]p\)", m.group(3)):
            stack += n
    return name, sum(samples.values()), dict(kinds), stack


def kinds_text(name: str, total: int, kinds: dict[str, int], stack: int) -> str:
    lines = [f"{total:,} samples in {name[:60]}... (each at or just after the instruction that stalled):"]
    for label in [k for k, _ in KINDS] + ["other"]:
        lines.append(f"  {label}: {kinds.get(label, 0):,} ({100 * kinds.get(label, 0) / max(total, 1):.0f} %)")
    lines.append(f"  of the moves, to or from the stack: {stack:,} ({100 * stack / max(total, 1):.0f} %)")
    return "\n".join(lines) + "\n"


def table(counts: dict[str, int], total: int, args) -> str:
    inside = sum(counts.values())
    lines = ["| part of a step | samples | share of the kernel's |", "|---|---|---|"]
    for label in [g for g, _ in GROUPS] + ["other compiled code"]:
        if counts.get(label):
            lines.append(f"| {label} | {counts[label]:,} | {100 * counts[label] / inside:.1f} % |")
    lines.append("")
    bench = bench_defaults()
    lines.append(f"Made by `python tools/kernel_profile.py --repeats {args.repeats}` ({args.repeats} x "
                 f"{bench.trajectories} trajectories x {bench.steps} steps, one thread): "
                 f"{inside:,} of the run's {total:,} samples fell in the walker module's compiled code "
                 "(the rest is outside it: start-up, imports, loading the module and building the ensemble).")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=10, help="fresh launches of the bench's batch to step")
    ap.add_argument("--out", type=Path, help="write the markdown table here (default: print it)")
    ap.add_argument("--instructions", action="store_true",
                    help="the far pass's samples by kind of instruction instead of the table")
    ap.add_argument("--child", type=Path, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        child(args.repeats, args.child)
        return 0
    missing = [tool for tool in ("perf", "nm") + (("objdump",) if args.instructions else ())
               if shutil.which(tool) is None]
    if missing:
        print(f"kernel_profile: {' and '.join(missing)} not found on the PATH (Linux perf and binutils are needed)",
              file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        info, data = Path(tmp) / "info.json", Path(tmp) / "perf.data"
        subprocess.run(["perf", "record", "-q", "-o", str(data), "--", sys.executable, __file__, "--repeats",
                        str(args.repeats), "--child", str(info)], check=True)
        where = json.loads(info.read_text())
        script = subprocess.run(["perf", "script", "-i", str(data), "-F", "ip"], check=True, capture_output=True,
                                text=True).stdout
    ips = [int(x, 16) for x in script.split()]
    syms = symbols(where["binary"])
    entry = next(off for off, _, name in syms if name == where["entry"])
    found = samples_by_function(ips, syms, where["address"] - entry)
    if args.instructions:
        print(kinds_text(*instruction_kinds(found, where["binary"])), end="")
        return 0
    text = table(attribute(found), len(ips), args)
    if args.out:
        args.out.write_text(text)
    print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
