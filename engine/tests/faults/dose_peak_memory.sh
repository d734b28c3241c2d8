#!/usr/bin/env bash
# Issue 15 (<= 400 B per particle at peak): `dosator dose` ends with the same "peak memory: X MB (Y B per
# particle)" line as `dosator step` (the process's peak resident memory; Y = X / N for the N particles of
# its "dose:" line, up to the printed rounding), and a dose with checkpoints stays within what the
# accounting allows above a `dosator step` of the same bed (same program floor, same state read):
#   the tube's histories (sparse: a few entries); one checkpoint being written straight to its file
#   (io/hdf5.cpp: no file image in memory): one wall slot at a time, sparse as the simulation holds it
#   (core/slot_histories.hpp; main 48e1aec made it dense, 40 B per particle), one 512 KiB block of a column,
#   and HDF5's write caches and chunk buffers; with the trace and the allocator's slack 3.3 MB.
# Measured 2.8-2.9 MB above the step (main 48e1aec 3.0, on this 240-particle bed the dense slot is 10 kB;
# single runs 2.6-3.4 MB, hence the minimum of three below: 3.0 MB on 2026-12-24);
# main 3bd7960, which built each checkpoint in memory and copied its image (a 4 MiB block at least, and the
# image twice), 6.5 MB. Margin 0.4 MB.
# A checkpoint that copied the state first would add the state once more (< S here, so only the line is
# tested against that on this small bed; bench/RESULTS.md has the numbers of a 75k-particle bed).
# Usage: bash dose_peak_memory.sh DOSATOR SCRATCH_DIR
set -u
DOSATOR=$1
rm -rf "$2" && mkdir -p "$2" && cd "$2" || exit 1
# shellcheck source=lib/small_dose.bash
source "$(dirname "${BASH_SOURCE[0]}")/lib/small_dose.bash"

make_small_bed || fail "cannot make the bed"
SET=(--set output.checkpoint_minutes=1e-3) # a checkpoint at (nearly) every 64th step: their peak is in the run
# One checkpoint file, to size the image: the run killed right after writing it (test hook, docs/bed-and-dose.md).
{ DOSATOR_TEST_KILL_AT=checkpoint-written:1 "$DOSATOR" dose run.toml --bed bed.h5 --out killed.h5 --quiet "${SET[@]}"; } 2>/dev/null
[ -e killed.h5.checkpoint.h5 ] || fail "no checkpoint from the killed run"
checkpoint_bytes=$(stat -c %s killed.h5.checkpoint.h5)

# Each peak varies from run to run by up to 0.3 MB (threads' stacks, the checkpoints' timing: measured 17.7-18.2
# MB for the step, 20.5-21.2 MB for the dose, the same for the build before and after a change): the noise only
# adds, so each side is the smallest of three runs.
pattern='s/^peak memory: \([0-9.]*\) MB (\([0-9]*\) B per particle)$/'
mb="" per="" step_mb=""
for k in 1 2 3; do
  "$DOSATOR" dose run.toml --bed bed.h5 --out run$k.h5 "${SET[@]}" >dose$k.log 2>&1 || fail "the dose failed: $(tail -1 dose$k.log)"
  "$DOSATOR" step bed.h5 --model luding --steps 20 --dt 2.5e-7 --threads 1 >step$k.log 2>&1 || fail "the step failed"
  n=$(sed -n 's/^dose: \([0-9]*\) particles.*/\1/p' dose$k.log)
  line=$(grep '^peak memory: ' dose$k.log)
  if [ -z "$n" ] || [ -z "$line" ]; then fail "no particle count or no peak memory line in: $(cat dose$k.log)"; fi
  [ "$(grep -c '^peak memory: ' dose$k.log)" -eq 1 ] || fail "more than one peak memory line"
  m=$(sed -n "${pattern}\1/p" <<<"$line")
  p=$(sed -n "${pattern}\2/p" <<<"$line")
  s=$(sed -n "${pattern}\1/p" step$k.log)
  if [ -z "$m" ] || [ -z "$p" ] || [ -z "$s" ]; then fail "malformed lines '$line' / $(grep peak step$k.log)"; fi
  if [ -z "$mb" ] || awk -v a="$m" -v b="$mb" 'BEGIN { exit !(a < b) }'; then mb=$m per=$p; fi
  if [ -z "$step_mb" ] || awk -v a="$s" -v b="$step_mb" 'BEGIN { exit !(a < b) }'; then step_mb=$s; fi
done
# X is rounded to 0.05 MB and Y to 0.5 B: |X 1e6 - Y N| <= 0.05e6 + 0.5 N; X above the program's code (1 MB).
awk -v mb="$mb" -v per="$per" -v n="$n" 'BEGIN {
      d = mb * 1e6 - per * n; if (d < 0) d = -d
      exit !(mb > 1 && d <= 0.05e6 + 0.5 * n) }' ||
  fail "'$line' does not match $n particles or is below 1 MB"
awk -v mb="$mb" -v step="$step_mb" 'BEGIN { exit !(mb * 1e6 <= step * 1e6 + 3.3e6) }' ||
  fail "dose peak $mb MB above the step's $step_mb MB + 3.3 MB"
echo "dose peak $mb MB, step peak $step_mb MB, checkpoint $checkpoint_bytes B"
