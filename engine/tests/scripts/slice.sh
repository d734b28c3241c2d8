#!/bin/bash
# `dosator slice` (thesis Fig. 21) end to end: a tiny dose with output.snapshot_at_bottom writes one snapshot
# at the end of dipping and names it in the trace; `slice TRACE` draws it and writes the area fractions;
# bad inputs are refused with their file named and leave no output; then the script's numbers
# (test_plot_slice.py) against analytic values, on the tube mesh of this dose.
# Usage: bash slice.sh DOSATOR_PROGRAM SCRATCH_DIR SCRIPT_DIR
# shellcheck source-path=SCRIPTDIR source=../faults/lib/tiny_inputs.bash
here=$3
source "$(dirname "$0")/../faults/lib/tiny_inputs.bash"
fault_script_start "$1" "$2"

write_tiny_bed bed.toml
write_tiny_run run.toml
"$program" bed bed.toml --out bed.h5 --quiet --threads 1 || { echo "FAIL: cannot make the bed"; exit 1; }
"$program" dose run.toml --bed bed.h5 --out trace.h5 --quiet --threads 1 --set output.snapshot_at_bottom=true ||
  { echo "FAIL: cannot dose"; exit 1; }
mapfile -t snaps < <(ls trace.h5.snapshots/particles_*.vtu 2>/dev/null)
[ "${#snaps[@]}" -eq 1 ] || fail "expected one particles snapshot, found ${#snaps[@]}"
tube=${snaps[0]/particles_/tube_}
[ -s "$tube" ] || fail "no tube mesh beside ${snaps[0]}"

"$program" slice trace.h5 --out slice.png --csv slice.csv > slice.log 2>&1 || fail "slice: $(tail -1 slice.log)"
[ -s slice.png ] || fail "slice.png not written"
grep -q '^all,0\.[0-9]' slice.csv || fail "slice.csv has no overall fraction: $(tail -1 slice.csv)"
grep -q "area fraction of the chamber's section" slice.log || fail "no summary line: $(cat slice.log)"
# --pixel reaches the script as given: at 2e-7 m (a 2,500 x 2,500 raster of the 0.5 mm chamber; a fixed
# six-decimal formatting would pass 0 and the default pixel) the fraction differs from the default pixel's
# only by the raster error, and the run is not the default's bit for bit.
"$program" slice trace.h5 --out fine.png --csv fine.csv --pixel 2e-7 > fine.log 2>&1 || fail "slice --pixel: $(tail -1 fine.log)"
default=$(sed -n 's/^all,//p' slice.csv) fine=$(sed -n 's/^all,//p' fine.csv)
[ "$default" != "$fine" ] || fail "--pixel 2e-7 gave the default pixel's fraction ($fine)"
awk -v a="$default" -v b="$fine" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d < 0.02) }' ||
  fail "--pixel 2e-7 fraction $fine far from the default's $default"

# expect_refused CODE WHAT COMMAND...: exit CODE, the message names WHAT, no --out left behind.
expect_refused() {
  local code=$1 what=$2 rc
  shift 2
  rm -f bad.png
  "$@" > bad.log 2>&1
  rc=$?
  [ "$rc" -eq "$code" ] || fail "exit $rc (expected $code): $* ($(tail -1 bad.log))"
  grep -qF -- "$what" bad.log || fail "message does not name $what: $(tail -1 bad.log)"
  [ ! -e bad.png ] || fail "output left behind by: $*"
  compgen -G 'bad.png.tmp*' > /dev/null && fail "temporary output left behind by: $*"
}
"$program" dose run.toml --bed bed.h5 --out plain.h5 --quiet --threads 1 || fail "cannot dose without snapshot"
expect_refused 2 plain.h5 "$program" slice plain.h5 --out bad.png
cp "${snaps[0]}" particles_000000007.vtu
expect_refused 2 tube_000000007.vtu "$program" slice particles_000000007.vtu --out bad.png
printf '<VTKFile><oops' > particles_000000009.vtu
cp "$tube" tube_000000009.vtu
expect_refused 1 particles_000000009.vtu "$program" slice particles_000000009.vtu --out bad.png
expect_refused 2 bed.h5 "$program" slice bed.h5 --out bad.png

# The tiny run: d = 1 mm, cl = 0.5 mm, gap 0.2 mm at 2500 cph, dt = 1e-6 s.
/usr/bin/python3 "$here/test_plot_slice.py" "$tube" 1.0e-3 0.5e-3 0.2e-3 2500 1e-6 > unittest.log 2>&1 ||
  fail "test_plot_slice.py: $(tail -5 unittest.log)"
[ "$failures" -eq 0 ] || exit 1
echo "slice: all checks passed"
