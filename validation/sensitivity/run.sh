#!/bin/bash
# Sensitivity studies of the full-scale validation (issue 5; validation/sensitivity/README.md):
#   box   run 1 in a 3.5 x 3.5 and a 4.5 x 4.5 mm box (1 mm between the outer tube wall and the periodic boundary, the
#         margin run 8 has in the 6 x 6 mm box) against run 1 in the 6 x 6 mm box of the full suite
#   dt    run 1 (4.5 mm box) at dt = 2e-7 s against 1e-7 s
#   mu_d  run 1 (4.5 mm box, dt 2e-7 s) with mu_d = 0.24 (NOTES item 4: mu_d / mu_s = 0.3) against 0.3
#   seed  run 1 (4.5 mm box, dt 2e-7 s) in a second bed (seed 9): the bed-to-bed scatter the others are
#         measured against
#   v_set bulk density of the h = 5 mm bed against the settling velocity, 2 x 2 mm box, both models
#         (Luding 0.4-1.0, Hertz 0.3-1.0 m/s)
#         (and Hertz with Bo = 0 and Bo = 3200 = 400 x 8, the cohesion on the particle's own weight
#         instead of the reduced sphere's: NOTES item 2)
# Usage: validation/sensitivity/run.sh [WORK]   (WORK default /work/runs/sens; env DOSATOR, JOBS=2)
# Every job is skipped when its output is complete and resumed from its checkpoint when interrupted;
# `validation/sensitivity/summarize.py WORK` tabulates the results. Cost on 2 cores: ~2 h (1 thread per job, 2 jobs; measured 2026-12-14).
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
FULL=$HERE/../runs/full
WORK=${1:-/work/runs/sens}
DOSATOR=${DOSATOR:-$HERE/../../build/engine/dosator}
JOBS=${JOBS:-2}
mkdir -p "$WORK"
export OMP_WAIT_POLICY=passive DOSATOR FULL WORK

bed_job() { # name config v_set box_mm [extra --set ...]
  local name=$1 cfg=$2 v=$3 box=$4; shift 4
  [ -f "$WORK/$name.h5" ] && return 0
  "$DOSATOR" bed "$FULL/$cfg" --out "$WORK/$name.h5" --threads 1 --quiet \
    --set box.size_x=${box}e-3 --set box.size_y=${box}e-3 --set bed.settling_velocity=$v "$@" \
    > "$WORK/$name.log" 2>&1
}
dose_job() { # name bed [--set ...]
  local name=$1 bed=$2; shift 2
  [ -f "$WORK/$name.done" ] && return 0
  local resume=""
  [ -f "$WORK/$name.h5.checkpoint.h5" ] && resume=--resume
  "$DOSATOR" dose "$FULL/run01_luding.toml" --bed "$WORK/$bed.h5" --out "$WORK/$name.h5" --threads 1 \
    --quiet $resume "$@" >> "$WORK/$name.log" 2>&1
  touch "$WORK/$name.done"
}
export -f bed_job dose_job

# Stage 1: beds.
printf '%s\n' \
  "bed_luding_h5_box45 bed_luding_h5.toml 0.8 4.5" \
  "bed_luding_box2_v0.8 bed_luding_h5.toml 0.8 2" \
  "bed_hertz_box2_v0.6 bed_hertz_h5.toml 0.6 2" \
  "bed_luding_box2_v0.6 bed_luding_h5.toml 0.6 2" \
  "bed_luding_box2_v1.0 bed_luding_h5.toml 1.0 2" \
  "bed_hertz0_box2_v0.6 bed_hertz_h5.toml 0.6 2 --set hertz.bond_number=0" \
  "bed_hertz3200_box2_v0.6 bed_hertz_h5.toml 0.6 2 --set hertz.bond_number=3200" \
  "bed_luding_h5_box45_seed9 bed_luding_h5.toml 0.8 4.5 --set seed=9" \
  "bed_luding_box2_v0.4 bed_luding_h5.toml 0.4 2" \
  "bed_hertz_box2_v1.0 bed_hertz_h5.toml 1.0 2" \
  "bed_hertz_box2_v0.3 bed_hertz_h5.toml 0.3 2" \
  "bed_luding_h5_box35 bed_luding_h5.toml 0.8 3.5" |
  xargs -P "$JOBS" -I{} bash -c 'bed_job {}'
# Stage 2: dosing runs (run 1, Table 4) in the 4.5 mm bed.
printf '%s\n' \
  "run01_box45_dt1e-7 bed_luding_h5_box45 --set dt=1e-7" \
  "run01_box45_dt2e-7 bed_luding_h5_box45 --set dt=2e-7" \
  "run01_box45_dt2e-7_mud0.24 bed_luding_h5_box45 --set dt=2e-7 --set luding.mu_d=0.24" \
  "run01_box45_seed9_dt2e-7 bed_luding_h5_box45_seed9 --set dt=2e-7" \
  "run01_box35_dt2e-7 bed_luding_h5_box35 --set dt=2e-7" |
  xargs -P "$JOBS" -I{} bash -c 'dose_job {}'
echo "done: $HERE/summarize.py $WORK"
