#!/usr/bin/env bash
# Regenerate every shipped dataset with this checkout's engine, in order, each resumable (rerun
# the script after an interruption: finished sweeps are skipped, a sweep in progress resumes).
# The calibration comes first and the presets are rewritten from it; if that changes any preset,
# the script stops (the constants moved: the rest must wait for a decision). Times and peak
# memory go to data/regenerate.log.
#
#     bash tools/regenerate_data.sh [NAME ...]     (names: only those sweeps, e.g. paper point_b)
#
# Then the dip map's dips table (data/dip_map_dips.nc) and the approach-noise jitter
# (data/noise_jitter.nc). The step-rule checks of tools/dip_map_convergence.py
# (data/convergence/dip_map_*) are not rerun here.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
LOG=data/regenerate.log
only=("$@")

sweep() {  # sweep NAME CONFIG_ARGS... : data/NAME.nc
  local name=$1; shift
  if [ ${#only[@]} -gt 0 ] && [[ ! " ${only[*]} " =~ " $name " ]]; then return; fi
  local out=data/$name.nc
  if [ -f "$out" ] && [ ! -d "$out.parts" ] && [ -f "$out.done" ]; then echo "skip $name (done)"; return; fi
  local resume=()
  [ -d "$out.parts" ] && resume=(--resume)
  /usr/bin/time -f "$name: wall %e s, user %U s, max RSS %M kB" -a -o "$LOG" \
    "$PY" -m hom.sweep "$@" --out "$out" --quiet "${resume[@]}"
  touch "$out.done"
}

echo "# $(date -u +%FT%TZ) regenerating at $(git rev-parse --short HEAD)" >> "$LOG"
sweep calibration --preset calibration
sweep calibration_final --preset calibration_final
"$PY" tools/make_presets.py data/calibration.nc data/calibration_final.nc >> "$LOG"
if git diff -U0 -- data/presets | grep -E '^[+-][^+-]' | grep -vqE '^[+-]\s*#'; then
  echo "the calibration moved the presets' constants: see git diff data/presets; stopping" | tee -a "$LOG"
  exit 3
fi
# only the comments (the scores) moved: log them and keep the committed presets, which the
# datasets' provenance (git_commit) is clean against
git diff -U0 -- data/presets | grep -E '^[+-]\s*#' >> "$LOG" || true
git checkout -- data/presets
for name in paper splitter out_of_phase angles parallel parameter_space distinguishability \
            distinguishability_wide noise_fine noise noise_bound; do
  sweep "$name" --preset "$name"
done
for cfg in data/convergence/*.toml; do
  sweep "convergence/$(basename "$cfg" .toml)" "$cfg"
done
if [ ${#only[@]} -eq 0 ] || [[ " ${only[*]} " =~ " point_b " ]]; then
  if [ ! -f data/point_b/.done ]; then
    # the tool keeps any finished file, so the last regeneration's are removed first (once:
    # .started marks a run in progress, whose finished files a rerun keeps)
    [ -f data/point_b/.started ] || { rm -f data/point_b/*.nc data/point_b/windows.json; touch data/point_b/.started; }
    /usr/bin/time -f "point_b: wall %e s" -a -o "$LOG" "$PY" tools/point_b_experiments.py
    touch data/point_b/.done && rm -f data/point_b/.started
  fi
fi
sweep dip_map --preset dip_map
if [ ${#only[@]} -eq 0 ] || [[ " ${only[*]} " =~ " dip_map_dips " ]]; then
  [ -f data/dip_map_dips.nc.done ] || { "$PY" -m hom summary data/dip_map.nc --dips data/dip_map_dips.nc > /dev/null \
    && touch data/dip_map_dips.nc.done; }
fi
if [ ${#only[@]} -eq 0 ] || [[ " ${only[*]} " =~ " noise_jitter " ]]; then
  [ -f data/noise_jitter.nc.done ] || { /usr/bin/time -f "noise_jitter: wall %e s" -a -o "$LOG" \
    "$PY" tools/make_noise_jitter.py && touch data/noise_jitter.nc.done; }
fi
echo "# $(date -u +%FT%TZ) done" >> "$LOG"
