#!/bin/bash
# Issue 15 (<= 400 B per particle at peak): `dosator step` reports the process's peak resident memory, the
# number the target is measured by, as "peak memory: X MB (Y B per particle)". The two numbers must agree
# with each other and with the particle count of the first line (Y = X / N up to the printed rounding), and
# X must be at least the size of the program's own code and libraries (> 1 MB: a zero or a unit mix-up
# fails). Usage: bash step_peak_memory.sh DOSATOR_PROGRAM SCRATCH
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
exit $((failures > 0))
