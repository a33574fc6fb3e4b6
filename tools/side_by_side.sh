#!/bin/bash
# Time two versions of hom on the same sweeps, interleaved, on one machine (README "Performance").
#
#   git worktree add /tmp/hom-a <commit>; (cd /tmp/hom-a && python3 -m venv .venv && .venv/bin/pip install -e .)
#   tools/side_by_side.sh OUT_DIR ROUNDS WORKTREE_A CONFIG_DIR_A WORKTREE_B CONFIG_DIR_B ...
#
# Each CONFIG_DIR holds that version's configs: c_on.toml, c_off.toml (point C, 19 tau x 40
# realisations, t = 250, early stop on and off), paper_on.toml, paper_off.toml. Point C runs
# ROUNDS times, the paper preset PAPER_ROUNDS times (environment; default 1), the versions
# alternating; wall times go to OUT_DIR/times.tsv (version, sweep, seconds, exit status) and the
# datasets to OUT_DIR/out/. SWEEPS (environment) picks the paper sweeps (default "paper_on paper_off").
set -u
# paths as the caller gave them: each run happens inside its worktree, so resolve them first
out=$(realpath -m "$1"); rounds=$2; shift 2
mkdir -p "$out/out" "$out/logs"
log=$out/times.tsv
run() {  # worktree config tag
  local tree=$1 cfg=$2 tag=$3 name
  name=$(basename "$tree")_$tag
  rm -rf "$out/out/$name.nc" "$out/out/$name.nc.parts"
  local s e
  s=$(date +%s.%N)
  (cd "$tree" && .venv/bin/python -m hom.sweep "$cfg" --out "$out/out/$name.nc" --quiet > "$out/logs/$name.log" 2>&1)
  local rc=$?
  e=$(date +%s.%N)
  echo -e "$(basename "$tree")\t$tag\t$(echo "$e - $s" | bc)\t$rc" >> "$log"
}
pairs=("$@")
for ((k = 1; k < ${#pairs[@]}; k += 2)); do pairs[k]=$(realpath -m "${pairs[k]}"); done
for ((r = 1; r <= rounds; r++)); do
  for ((k = 0; k < ${#pairs[@]}; k += 2)); do
    run "${pairs[k]}" "${pairs[k+1]}/c_on.toml" "c_on_r$r"
    run "${pairs[k]}" "${pairs[k+1]}/c_off.toml" "c_off_r$r"
  done
done
for ((r = 1; r <= ${PAPER_ROUNDS:-1}; r++)); do
  for sweep in ${SWEEPS:-paper_on paper_off}; do
    for ((k = 0; k < ${#pairs[@]}; k += 2)); do
      run "${pairs[k]}" "${pairs[k+1]}/$sweep.toml" "${sweep}_r$r"
    done
  done
done
