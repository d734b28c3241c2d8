#!/bin/bash
# Sensitivity studies of the full-scale validation (issue 5; validation/sensitivity/README.md):
#   box   run 1 in 3.5, 4.5, 6 and 8 mm boxes (the 8 mm one is the full suite's run 1, WORK_FULL) and run 8 in
#         6, 8 and 9.5 mm boxes (9.5 mm: the full suite's run 8): the box per tube of the full suite
#         (and run 1 on the 6 mm bed again at dt = 2e-7 s: is its low mass the bed or the run?)
#   dt    run 1 (4.5 mm box) at dt = 2e-7 s against 1e-7 s
#   mu_d  run 1 (4.5 mm box, dt 2e-7 s) with mu_d = 0.24 (NOTES item 4: mu_d / mu_s = 0.3) against 0.3
#   seed  run 1 (4.5 mm box, dt 2e-7 s) in beds of seeds 9, 10, 11 against seed 8: the bed-to-bed scatter
#         the others are measured against
#   v_set bulk density of the h = 5 mm bed against the settling velocity, 2 x 2 mm box, both models
#         (Luding 0.4-1.0, Hertz 0.3-1.0 m/s)
#         (and Hertz with Bo = 0 and Bo = 3200 = 400 x 8, the cohesion on the particle's own weight
#         instead of the reduced sphere's: NOTES item 2; and both models inserted as a dilute cloud,
#         solid fraction 0.1 instead of 0.33)
# Usage: validation/sensitivity/run.sh [WORK [WORK_FULL]]
#   WORK default /work/runs/sens; WORK_FULL (the full suite's work folder, default /work/runs/full2): its
#   8 mm bed is linked instead of being made twice (same keys and values, so the same bed). Env DOSATOR,
#   JOBS=2 (jobs at once), THREADS=1 (threads per job; results do not depend on it).
# Every job is skipped when its output is complete and resumed from its checkpoint when interrupted;
# `validation/sensitivity/summarize.py WORK` tabulates the results. Cost on 2 cores (1 thread per job, 2 jobs;
# measured 2026-12-14/15): ~2 h for the 2-4.5 mm jobs, ~3 h more for the 6 mm runs, ~2 h for run 8 at 8 mm.
# The dosing jobs set dt explicitly (the full suite doses at 2e-7 s since the dt run; the 6 mm runs were the
# full suite before the box per tube, at 1e-7 s).
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
FULL=$HERE/../runs/full
WORK=${1:-/work/runs/sens}
WORK_FULL=${2:-/work/runs/full2}
DOSATOR=${DOSATOR:-$HERE/../../build/engine/dosator}
JOBS=${JOBS:-2}
THREADS=${THREADS:-1}
mkdir -p "$WORK"
export OMP_WAIT_POLICY=passive DOSATOR FULL WORK THREADS

bed_job() { # name config v_set box_mm [extra --set ...]
  local name=$1 cfg=$2 v=$3 box=$4; shift 4
  [ -f "$WORK/$name.h5" ] && return 0
  "$DOSATOR" bed "$FULL/$cfg" --out "$WORK/$name.h5" --threads "$THREADS" --quiet \
    --set box.size_x=${box}e-3 --set box.size_y=${box}e-3 --set bed.settling_velocity=$v "$@" \
    > "$WORK/$name.log" 2>&1
}
dose_job() { # name run-config bed [--set ...]
  local name=$1 cfg=$2 bed=$3; shift 3
  [ -f "$WORK/$name.done" ] && return 0
  local resume=""
  [ -f "$WORK/$name.h5.checkpoint.h5" ] && resume=--resume
  "$DOSATOR" dose "$FULL/$cfg" --bed "$WORK/$bed.h5" --out "$WORK/$name.h5" --threads "$THREADS" \
    --quiet $resume "$@" >> "$WORK/$name.log" 2>&1
  touch "$WORK/$name.done"
}
export -f bed_job dose_job

# The full suite's 4.5 and 6 mm beds (h = 5 mm, Luding; since 2026-12-23) are this study's 4.5 and 6 mm
# beds (the same configuration: only the box differs between the suite's h = 5 mm files, and it is set here).
for b in "bed_luding_h5_box45 bed_luding_h5_box4p5" "bed_luding_h5_box6 bed_luding_h5_box6"; do
  set -- $b
  if [ ! -e "$WORK/$1.h5" ] && [ -f "$WORK_FULL/beds/$2.h5" ]; then
    ln -s "$WORK_FULL/beds/$2.h5" "$WORK/$1.h5"
  fi
done

# Stage 1: beds (all from the suite's h = 5 mm bed configurations, box and v_set set here).
L=bed_luding_h5_box4p5.toml H=bed_hertz_h5_box4p5.toml
printf '%s\n' \
  "bed_luding_h5_box45 $L 0.8 4.5" \
  "bed_luding_box2_v0.8 $L 0.8 2" \
  "bed_hertz_box2_v0.6 $H 0.6 2" \
  "bed_luding_box2_v0.6 $L 0.6 2" \
  "bed_luding_box2_v1.0 $L 1.0 2" \
  "bed_hertz0_box2_v0.6 $H 0.6 2 --set hertz.bond_number=0" \
  "bed_hertz3200_box2_v0.6 $H 0.6 2 --set hertz.bond_number=3200" \
  "bed_luding_h5_box45_seed9 $L 0.8 4.5 --set seed=9" \
  "bed_luding_box2_v0.4 $L 0.4 2" \
  "bed_hertz_box2_v1.0 $H 1.0 2" \
  "bed_hertz_box2_v0.3 $H 0.3 2" \
  "bed_luding_h5_box35 $L 0.8 3.5" \
  "bed_hertz_box2_v0.6_ins0.1 $H 0.6 2 --set bed.insertion_solid_fraction=0.1" \
  "bed_luding_box2_v0.8_ins0.1 $L 0.8 2 --set bed.insertion_solid_fraction=0.1" \
  "bed_hertz_box2_v0.6_ins0.2 $H 0.6 2 --set bed.insertion_solid_fraction=0.2" \
  "bed_luding_h5_box6 $L 0.8 6" \
  "bed_hertz_h5_box6 $H 0.6 6" \
  "bed_luding_h5_box8 $L 0.8 8" \
  "bed_luding_h5_box45_seed10 $L 0.8 4.5 --set seed=10" \
  "bed_luding_h5_box45_seed11 $L 0.8 4.5 --set seed=11" |
  xargs -P "$JOBS" -I{} bash -c 'bed_job {}'
# Stage 2: dosing runs (Table 4 runs 1 and 8).
printf '%s\n' \
  "run01_box45_dt1e-7 run01_luding.toml bed_luding_h5_box45 --set dt=1e-7" \
  "run01_box45_dt2e-7 run01_luding.toml bed_luding_h5_box45 --set dt=2e-7" \
  "run01_box45_dt2e-7_mud0.24 run01_luding.toml bed_luding_h5_box45 --set dt=2e-7 --set luding.mu_d=0.24" \
  "run01_box45_seed9_dt2e-7 run01_luding.toml bed_luding_h5_box45_seed9 --set dt=2e-7" \
  "run01_box35_dt2e-7 run01_luding.toml bed_luding_h5_box35 --set dt=2e-7" \
  "run01_box6_dt1e-7 run01_luding.toml bed_luding_h5_box6 --set dt=1e-7" \
  "run08_box6_dt1e-7 run08_luding.toml bed_luding_h5_box6 --set dt=1e-7" \
  "run01_box45_seed10_dt2e-7 run01_luding.toml bed_luding_h5_box45_seed10 --set dt=2e-7" \
  "run01_box45_seed11_dt2e-7 run01_luding.toml bed_luding_h5_box45_seed11 --set dt=2e-7" \
  "run08_box8_dt2e-7 run08_luding.toml bed_luding_h5_box8 --set dt=2e-7" \
  "run01_box6_dt2e-7 run01_luding.toml bed_luding_h5_box6 --set dt=2e-7" |
  xargs -P "$JOBS" -I{} bash -c 'dose_job {}'
echo "done: $HERE/summarize.py $WORK --full $WORK_FULL"
