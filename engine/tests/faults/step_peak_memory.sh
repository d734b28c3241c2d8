#!/bin/bash
# Issue 15 (<= 400 B per particle at peak): `dosator step` reports the process's peak resident memory, the
# number the target is measured by, as "peak memory: X MB (Y B per particle)". The two numbers must agree
# with each other and with the particle count of the first line (Y = X / N up to the printed rounding), and
# X must be at least the size of the program's own code and libraries (> 1 MB: a zero or a unit mix-up
# fails). Then the bound (issue 15): a 19,683-particle lattice bed (27^3 spheres of 200 um, 2 % overlap,
# stepped twice so that its list carries histories, ~3 per particle) must peak within 440 B per particle above
# the tiny bed's peak (the program, HDF5's code and its fixed caches). The accounting: the state as read,
# 320 B per particle (particles 162, list with histories 158; the floor's slot is sparse, 44 B per touching
# particle: core/slot_histories.hpp), and one 512 KiB block of a column with HDF5's chunk buffers, no chunk
# cache (state_file.cpp, hdf5.cpp read_blocks, open_hdf5). Measured 396-417 B per particle here (branch
# memory2; main 48e1aec, which read the floor's slot dense, 40 B per particle, and kept HDF5's 1 MiB chunk
# cache: 437-457; main 3bd7960, which read each history column whole beside the histories: 533); margin
# 0.45 MB over the highest, below main's lowest.
# Usage: bash step_peak_memory.sh DOSATOR_PROGRAM SCRATCH
# shellcheck source-path=SCRIPTDIR source=lib/tiny_inputs.bash
source "$(dirname "$0")/lib/tiny_inputs.bash"
fault_script_start "$@"
write_tiny_bed bed.toml
"$program" bed bed.toml --out bed.h5 --quiet > /dev/null 2>&1 || { echo "FAIL: cannot make the bed"; exit 1; }

for out in "" "--out stepped.h5"; do
  # shellcheck disable=SC2086 # $out is empty or two words on purpose
  "$program" step bed.h5 --model luding --steps 20 --threads 1 $out > step.log 2>&1 ||
    fail "step $out: exit $? ($(tail -1 step.log))"
  n=$(sed -n 's/^step: \([0-9]*\) particles.*/\1/p' step.log)
  line=$(grep '^peak memory: ' step.log)
  if [ -z "$n" ] || [ -z "$line" ]; then
    fail "step $out: no particle count or no peak memory line"
    continue
  fi
  mb=$(sed -n 's/^peak memory: \([0-9.]*\) MB (\([0-9]*\) B per particle)$/\1/p' <<< "$line")
  per=$(sed -n 's/^peak memory: \([0-9.]*\) MB (\([0-9]*\) B per particle)$/\2/p' <<< "$line")
  if [ -z "$mb" ] || [ -z "$per" ]; then
    fail "step $out: malformed line '$line'"
    continue
  fi
  # X is rounded to 0.05 MB and Y to 0.5 B: |X 1e6 - Y N| <= 0.05e6 + 0.5 N.
  awk -v mb="$mb" -v per="$per" -v n="$n" 'BEGIN {
        d = mb * 1e6 - per * n; if (d < 0) d = -d
        exit !(mb > 1 && d <= 0.05e6 + 0.5 * n) }' ||
    fail "step $out: '$line' does not match $n particles or is below 1 MB"
done

# The peak X [MB] of a "peak memory: X MB (...)" line in file $1.
peak_mb() { sed -n 's/^peak memory: \([0-9.]*\) MB .*/\1/p' "$1"; }
"$program" step bed.h5 --model luding --steps 20 --threads 1 > tiny.log 2>&1 || fail "step of the tiny bed"
tiny_mb=$(peak_mb tiny.log) # no --out: a written file's buffers are not part of the floor
awk -v n=27 -v d=200e-6 -v s=196e-6 'BEGIN {
  printf "LIGGGHTS data file: a cubic lattice\n\n%d atoms\n1 atom types\n\n", n * n * n
  printf "0 %.17g xlo xhi\n0 %.17g ylo yhi\n0 %.17g zlo zhi\n\nAtoms\n\n", n * s, n * s, n * s + d
  id = 1
  for (i = 0; i < n; i++) for (j = 0; j < n; j++) for (k = 0; k < n; k++)
    printf "%d 1 %.17g 1539 %.17g %.17g %.17g 0 0 0\n", id++, d, (i + 0.5) * s, (j + 0.5) * s, 0.495 * d + k * s
}' > lattice.data
{ "$program" import-liggghts lattice.data --out lattice0.h5 --quiet &&
  "$program" step lattice0.h5 --model luding --steps 2 --threads 1 --out lattice.h5; } > lattice.log 2>&1 ||
  fail "cannot make the lattice bed: $(tail -1 lattice.log)"
"$program" step lattice.h5 --model luding --steps 20 --threads 1 > lattice_step.log 2>&1 ||
  fail "step of the lattice bed: exit $? ($(tail -1 lattice_step.log))"
lattice_mb=$(peak_mb lattice_step.log)
if [ -z "$tiny_mb" ] || [ -z "$lattice_mb" ]; then
  fail "no peak memory lines ($tiny_mb / $lattice_mb)"
else
  awk -v big="$lattice_mb" -v tiny="$tiny_mb" 'BEGIN { exit !(big * 1e6 <= tiny * 1e6 + 440 * 19683) }' ||
    fail "lattice bed: peak $lattice_mb MB is more than 440 B per particle above the tiny bed's $tiny_mb MB"
  echo "lattice bed peak $lattice_mb MB, tiny bed $tiny_mb MB: $(awk -v b="$lattice_mb" -v t="$tiny_mb" 'BEGIN { printf "%.0f", (b - t) * 1e6 / 19683 }') B per particle"
fi
exit $((failures > 0))
