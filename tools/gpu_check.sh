#!/usr/bin/env bash
# The GPU check (README "Performance", GPU): `hom bench` and the paper preset on cuda:0, and the
# paper preset's outcomes against data/paper.nc (made on the CPU), on a machine lent by this
# workplace's device tool.
#
# That machine reaches no package index and has no Warp, and one call carries at most 64 MiB
# (the working tree, about 29 MB, included), while Warp's wheel is 150 MB. So Warp travels
# packed (without its CPU compiler, its tests and examples: xz, about 80 MB) in parts, one part
# per call, and waits in .gpu/stash there between calls (the device tool keeps ignored files of
# the checkout while the machine is warm, 30 s after a call):
#
#   here:   bash tools/gpu_check.sh pack            # .gpu/part-1 ... .gpu/part-K (git-ignored)
#   there:  for k < K: carry [".gpu/part-k"], command "bash tools/gpu_check.sh stash k"
#           last:      carry [".gpu/part-K"], command "bash tools/gpu_check.sh run K"
#
# `run` installs Warp, netCDF4, cftime and hom into /tmp/site, prints what it found, then runs
# each check under its own time limit (a limit hit is reported, the rest still run); the bench
# JSONs and the comparison land in $OUT. `selftest` does pack (keeping the CPU compiler), stash
# and install here, in a scratch folder, and runs `run`'s checks on the CPU on the tiny preset,
# against a tiny sweep of the installed hom.
set -euo pipefail

PART_MIB=${PART_MIB:-33}
PACKED=${PACKED:-.gpu}  # where pack puts the parts and stash finds them
STASH=${STASH:-$PWD/.gpu/stash}  # ignored files in the checkout stay there between calls
SITE=${SITE:-/tmp/site}
OUT=${OUT:-out/gpu_check}
DEVICE=${DEVICE:-cuda:0}
PY=${PY:-python3}
[[ $PY == */* ]] && PY="$(cd "$(dirname "$PY")" && pwd)/$(basename "$PY")"  # used after cd
DEVICE_PY=3.12
PLATFORMS=(--platform manylinux_2_28_x86_64 --platform manylinux_2_17_x86_64
           --platform manylinux2014_x86_64 --platform manylinux1_x86_64)

pack() {
    local version work
    version=$($PY -c "import warp; print(warp.__version__)")
    work=$(mktemp -d)
    rm -rf "$PACKED" && mkdir -p "$PACKED"
    $PY -m pip download -q --no-deps --only-binary=:all: --python-version "$DEVICE_PY" \
        --implementation cp "${PLATFORMS[@]}" -d "$work" "warp-lang==$version" netCDF4 cftime
    (cd "$work" && $PY -m zipfile -e warp_lang-*.whl warp_site && rm -rf warp_site/warp/tests \
        warp_site/warp/examples && { [ -n "${KEEP_CPU_COMPILER:-}" ] || rm -f warp_site/warp/bin/warp-clang.so; } \
        && tar -C warp_site -cf - . | xz -T0 -6 > warp.tar.xz && split -b "${PART_MIB}M" -d warp.tar.xz warp.tar.xz.)
    local parts=("$work"/warp.tar.xz.*) k=0
    for p in "${parts[@]}"; do
        k=$((k + 1)); mkdir -p "$PACKED/part-$k"; mv "$p" "$PACKED/part-$k/"
    done
    mv "$work"/netcdf4-*.whl "$work"/cftime-*.whl "$PACKED/part-$k/"  # the last part is the smallest
    (cd "$PACKED" && sha256sum part-*/* | sed 's#part-[0-9]*/##' > SHA256SUMS)
    for d in "$PACKED"/part-*; do cp "$PACKED/SHA256SUMS" "$d/"; done
    rm -rf "$work"
    du -sh "$PACKED"/part-*
    echo "$k parts: carry each in its own call; the last one with 'run $k'"
}

stash() {
    mkdir -p "$STASH"
    cp "$PACKED/part-$1"/* "$STASH/"
    ls -la "$STASH"
}

install() {
    (cd "$STASH" && sha256sum -c --quiet SHA256SUMS) || { echo "gpu_check: a part is missing or damaged in $STASH"; exit 3; }
    rm -rf "$SITE" && mkdir -p "$SITE"
    # Python's own xz and tar: the image's xz is not known to be there
    cat "$STASH"/warp.tar.xz.* | $PY -c "import sys, tarfile
tarfile.open(fileobj=sys.stdin.buffer, mode='r|xz').extractall(sys.argv[1], filter='data')" "$SITE"
    $PY -m pip install -q --no-index --no-deps --no-compile --target "$SITE" "$STASH"/*.whl
    # hom as pyproject.toml installs it (kernels/ as hom.kernels, data/presets/ as hom.presets),
    # copied: no build step, which would need setuptools' wheel support there
    cp -r hom "$SITE/hom" && cp -r kernels "$SITE/hom/kernels" && cp -r data/presets "$SITE/hom/presets"
}

limited() {  # limited SECONDS NAME COMMAND...: run, record its exit status, never stop the script
    local s=$1 name=$2; shift 2
    echo "== $name (limit ${s} s)"
    local t0=$SECONDS rc=0
    timeout "$s" "$@" || rc=$?
    echo "== $name: exit $rc after $((SECONDS - t0)) s$([ $rc = 124 ] && echo ' (time limit)')"
}

checks() {
    mkdir -p "$OUT"
    export PYTHONPATH="$SITE" PYTHONUNBUFFERED=1
    local preset=${PRESET:-paper} ref=${REFERENCE:-data/paper.nc} bench_n=${BENCH_TRAJECTORIES:-8192}
    local py=("$PY" -P)  # -P: the working directory's hom/ (no kernels/ inside) must not shadow $SITE's
    "${py[@]}" -c "import sys, warp as wp, hom; wp.init(); print('warp', wp.__file__, 'hom', hom.__file__, wp.get_devices())
sys.exit(0 if hom.__file__.startswith(sys.argv[1]) else 'gpu_check: hom is not the one installed in ' + sys.argv[1])" "$SITE"
    command -v nvidia-smi > /dev/null && nvidia-smi --query-gpu=name,clocks.sm,clocks.max.sm --format=csv || true
    limited "${BENCH_S:-120}" "bench dt 1/16" "${py[@]}" -m hom bench --device "$DEVICE" --trajectories "$bench_n" \
        --no-reference --repeats 3 --json "$OUT/bench_dt16.json" ${BENCH_ARGS:-}
    limited "${BENCH_S:-120}" "bench dt 1/64" "${py[@]}" -m hom bench --device "$DEVICE" --trajectories "$bench_n" \
        --no-reference --repeats 3 --dt 0.015625 --json "$OUT/bench_dt64.json" ${BENCH_ARGS:-}
    limited "${SWEEP_S:-240}" "sweep $preset" "${py[@]}" -m hom sweep --preset "$preset" --device "$DEVICE" \
        --out "$STASH/$preset.nc" --resume --quiet
    [ -f "$STASH/$preset.nc" ] && limited 60 "compare with $ref" "${py[@]}" -m hom compare "$ref" "$STASH/$preset.nc" \
        | tee "$OUT/compare.txt"
    return 0
}

selftest() {  # pack, stash and install here, then the checks on the CPU, small
    local scratch
    scratch=$(mktemp -d)
    $PY -m hom sweep --preset tiny --out "$scratch/reference.nc" --quiet
    PACKED="$scratch/packed" KEEP_CPU_COMPILER=1 pack  # elsewhere: .gpu keeps the device's parts
    local k
    for d in "$scratch"/packed/part-*; do
        k=${d##*-}; PACKED="$scratch/packed" STASH="$scratch/stash" stash "$k" > /dev/null
    done
    STASH="$scratch/stash" SITE="$scratch/site" install
    STASH="$scratch/stash" SITE="$scratch/site" DEVICE=cpu PRESET=tiny REFERENCE="$scratch/reference.nc" \
        BENCH_TRAJECTORIES=8 BENCH_ARGS="--steps 64 --brute-steps 16" checks
    rm -rf "$scratch"
}

case "${1:-}" in
    pack) pack ;;
    stash) stash "$2" ;;
    run) stash "$2"; install; checks ;;
    selftest) selftest ;;
    *) echo "usage: bash tools/gpu_check.sh pack | stash K | run K | selftest"; exit 2 ;;
esac
