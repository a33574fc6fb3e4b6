#!/usr/bin/env bash
# The GPU check: hom's kernels on a CUDA machine that reaches no package index. `hom bench` at
# dt 1/16 (in the GPU's ring layout and in the CPU's) and 1/64 and the paper preset on cuda:0,
# and the paper preset's outcomes against data/paper.nc (made on the CPU).
#
#   where pip works:     bash tools/gpu_check.sh pack [BUNDLE]     # wheels for the GPU machine's Python
#   on the GPU machine:  bash tools/gpu_check.sh run [BUNDLE]      # from a checkout of the same commit
#   anywhere:            bash tools/gpu_check.sh selftest          # pack, install and the checks, on the CPU, small
#
# BUNDLE (default gpu_bundle/) holds Warp's wheel (without its tests and examples), netCDF4's and
# cftime's, and their checksums; copy it beside the checkout. `run` installs them and hom into
# $SITE, prints what it found, then runs each check under its own time limit (a limit hit is
# reported and the rest still run); the bench JSONs and the comparison land in $OUT.
# TARGET_PY (default 3.12) is the GPU machine's Python version.
set -euo pipefail

BUNDLE=${2:-${BUNDLE:-gpu_bundle}}
SITE=${SITE:-/tmp/hom-site}
OUT=${OUT:-out/gpu_check}
DEVICE=${DEVICE:-cuda:0}
PY=${PY:-python3}
TARGET_PY=${TARGET_PY:-3.12}
PLATFORMS=(--platform manylinux_2_28_x86_64 --platform manylinux_2_17_x86_64
           --platform manylinux2014_x86_64 --platform manylinux1_x86_64)

pack() {
    local version
    version=$($PY -c "import warp; print(warp.__version__)")
    rm -rf "$BUNDLE" && mkdir -p "$BUNDLE"
    $PY -m pip download -q --no-deps --only-binary=:all: --python-version "$TARGET_PY" --implementation cp \
        "${PLATFORMS[@]}" -d "$BUNDLE" "warp-lang==$version" netCDF4 cftime
    (cd "$BUNDLE" && sha256sum ./*.whl > SHA256SUMS)
    du -sh "$BUNDLE"
}

install() {
    (cd "$BUNDLE" && sha256sum -c --quiet SHA256SUMS) || { echo "gpu_check: $BUNDLE is incomplete or damaged"; exit 3; }
    rm -rf "$SITE" && mkdir -p "$SITE"
    $PY -m pip install -q --no-index --no-deps --no-compile --target "$SITE" "$BUNDLE"/*.whl
    # hom as pyproject.toml installs it (kernels/ as hom.kernels, data/presets/ as hom.presets),
    # copied: no build step, which would need setuptools on that machine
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
    local py=("$PY" -P)  # -P: the checkout's hom/ (no kernels/ inside) must not shadow $SITE's
    "${py[@]}" -c "import sys, warp as wp, hom; wp.init(); print('warp', wp.__file__, 'hom', hom.__file__, wp.get_devices())
sys.exit(0 if hom.__file__.startswith(sys.argv[1]) else 'gpu_check: hom is not the one installed in ' + sys.argv[1])" "$SITE"
    command -v nvidia-smi > /dev/null && nvidia-smi --query-gpu=name,clocks.sm,clocks.max.sm --format=csv || true
    limited "${BENCH_S:-120}" "bench dt 1/16" "${py[@]}" -m hom bench --device "$DEVICE" --trajectories "$bench_n" \
        --no-reference --repeats 3 --json "$OUT/bench_dt16.json" ${BENCH_ARGS:-}
    limited "${BENCH_S:-120}" "bench dt 1/16, CPU ring layout" "${py[@]}" -m hom bench --device "$DEVICE" \
        --trajectories "$bench_n" --no-reference --repeats 3 --ring-layout trajectory \
        --json "$OUT/bench_dt16_trajectory_layout.json" ${BENCH_ARGS:-}
    limited "${BENCH_S:-120}" "bench dt 1/64" "${py[@]}" -m hom bench --device "$DEVICE" --trajectories "$bench_n" \
        --no-reference --repeats 3 --dt 0.015625 --json "$OUT/bench_dt64.json" ${BENCH_ARGS:-}
    limited "${SWEEP_S:-240}" "sweep $preset" "${py[@]}" -m hom sweep --preset "$preset" --device "$DEVICE" \
        --out "$OUT/$preset.nc" --resume --quiet
    [ -f "$OUT/$preset.nc" ] && limited 60 "compare with $ref" "${py[@]}" -m hom compare "$ref" "$OUT/$preset.nc" \
        | tee "$OUT/compare.txt"
    return 0
}

selftest() {  # pack and install here for this Python, then the checks on the CPU, small
    local scratch
    scratch=$(mktemp -d)
    $PY -m hom sweep --preset tiny --out "$scratch/reference.nc" --quiet
    BUNDLE="$scratch/bundle" TARGET_PY=$($PY -c 'import sys; print(f"{sys.version_info[0]}.{sys.version_info[1]}")') pack
    BUNDLE="$scratch/bundle" SITE="$scratch/site" install
    BUNDLE="$scratch/bundle" SITE="$scratch/site" OUT="$scratch/out" DEVICE=cpu PRESET=tiny \
        REFERENCE="$scratch/reference.nc" BENCH_TRAJECTORIES=8 BENCH_ARGS="--steps 64 --brute-steps 16" checks
    rm -rf "$scratch"
}

case "${1:-}" in
    pack) pack ;;
    run) install; checks ;;
    selftest) selftest ;;
    *) echo "usage: bash tools/gpu_check.sh pack [BUNDLE] | run [BUNDLE] | selftest"; exit 2 ;;
esac
