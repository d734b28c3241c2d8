#!/usr/bin/env bash
# `dosator validate --write-report` writes the Table 4 report (the full suite's output) for the ci suite's run 1
# (~10 s): the row of run 1 must carry the engine's mass, 2.39 mg, which is the final chamber mass of the
# committed reference validation/reference/ci/run01_luding.h5 (2.386906 mg; the gate validation.ci holds the
# engine to it bitwise), its deviation from the 6.0 mg experiment at ci scale (-60.22 %), and the bed table
# the box of the ci bed (5 x 5 mm).
# Usage: report_from_ci.sh DOSATOR WORK
set -uo pipefail
dosator=$1
work=$2
rm -rf "$work"
if ! "$dosator" validate --suite ci --runs 1 --jobs 1 --threads 1 --work "$work" --write-report \
    --report "$work/report" > "$work.log" 2>&1; then
  cat "$work.log"
  echo "report_from_ci: dosator validate failed" >&2
  exit 1
fi
readme=$work/report/README.md
[[ -f $readme ]] || { echo "report_from_ci: $readme was not written" >&2; exit 1; }
fail=0
expect() { # description, extended regex
  if ! grep -Eq "$2" "$readme"; then
    echo "report_from_ci: $1: no line matches '$2' in $readme" >&2
    fail=1
  fi
}
expect "run 1 row with the reference mass" '^\| 1 \| 2500 \| 1\.9 \| 2\.5 \| 5 \| 6\.0 \|.*\| 2\.39 \| -60\.22 \|$'
expect "mean |dev| over the one run" '^\| \*\*mean \\\|dev\\\|\*\* \|.*\| 60\.22 \|$'
expect "bed table with the box" '^\| bed_luding_h5 \| 5 x 5 \| 2\.5 \| 0\.8 \|'
expect "trace table with the box" '^\| run01_luding \| 5 x 5 \|'
[[ $fail -eq 0 ]] && echo "report_from_ci: report rows as expected"
exit $fail
