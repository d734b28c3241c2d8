#!/usr/bin/env bash
# The trace store of a study (validation/studies/README.md, "The trace store"; issue 18: a study fills up point
# by point across machines that keep nothing between sessions). A tiny study in a temporary folder: the ci
# Luding bed at h = 1.5 mm (~300 particles, a few seconds) and two doses of ci run 1 at 10000 cph (~1 s each),
# gap 0.6 and 1.0 mm (coupled with the machine speed, so that one point's override can change alone),
# `store = "store"`:
#  a. the study computes both points and copies their traces, byte for byte, into the store, with a summary
#     of each point's bed;
#  b. on a new work folder (a new machine) the dry run counts both points as stored and plans no bed and no
#     dose; the study then makes no bed and writes summary.csv equal to the first one;
#  c. a changed run file makes both stored traces stale (planned again); a changed override of one point
#     (its machine speed) makes only that point stale;
#  d. a changed bed file makes them stale too (the stored trace's bed_config, not its config, differs);
#  e. a store that cannot be written (a regular file where its folder should be) does not fail the finished
#     study: a warning names the point, the store and the reason (exit 0);
#  f. a study interrupted (SIGINT) after its first point stores that point, not the interrupted one (exit 130).
# Usage: study_store.sh DOSATOR VALIDATION_DIR WORK
set -uo pipefail
dosator=$1
vdir=$(cd "$2" && pwd)
top=$3
rm -rf "$top"
mkdir -p "$top"
fail() { echo "study_store: $*" >&2; exit 1; }
# shellcheck source=validation/tests/interrupt_after.sh
source "$(dirname "${BASH_SOURCE[0]}")/interrupt_after.sh"
cp "$vdir/runs/ci/bed_luding_h5.toml" "$vdir/runs/ci/run01_luding.toml" "$top/"
study() { # store, the second point's machine speed
  cat >"$top/study.toml" <<TOML
name = "store-test"
description = "ci run 1 at 10000 cph on a 1.5 mm bed, gap 0.6 and 1.0 mm"
bed = "bed_luding_h5.toml"
run = "run01_luding.toml"
bed_set = ["bed.height=1.5e-3"]
store = "$1"

[sweep]
keys = ["process.gap", "process.machine_speed"]
values = [[0.6e-3, 10000.0], [1.0e-3, $2]]
TOML
}
study store 10000.0
args=(study "$top/study.toml" --jobs 1 --threads 1)
points=(x_6e-04 x_0.001)

# a. computed and stored
"$dosator" "${args[@]}" --work "$top/work1" >"$top/first.log" 2>&1 || { cat "$top/first.log"; fail "the first study failed"; }
for p in "${points[@]}"; do
  grep -q "^stored $top/store/$p.h5$" "$top/first.log" || fail "no 'stored' line for $p: $(tail -5 "$top/first.log")"
  cmp -s "$top/work1/traces/$p.h5" "$top/store/$p.h5" || fail "the stored trace of $p differs from the computed one"
  grep -Eq "^bed = ['\"]${p}['\"]$" "$top/store/beds/$p.toml" || fail "no summary of the bed of $p in the store"
done

# b. a new work folder: nothing to compute, no bed, the same summary
plan=$("$dosator" "${args[@]}" --work "$top/work2" --dry-run) || fail "the dry run failed"
grep -q "2 point(s) of process.gap process.machine_speed (0 to compute, 0 reused, 2 in the trace store), 0 bed(s);" <<<"$plan" ||
  fail "the plan does not count the stored points: $plan"
grep -Eq " (bed|dose) " <<<"$(grep -v '^dosator study' <<<"$plan")" && fail "the plan still has commands: $plan"
"$dosator" "${args[@]}" --work "$top/work2" >"$top/second.log" 2>&1 || { cat "$top/second.log"; fail "the second study failed"; }
[[ -e $top/work2/beds ]] && fail "a bed was made although both points are stored: $(ls "$top/work2/beds")"
cmp "$top/work1/report/summary.csv" "$top/work2/report/summary.csv" || fail "summary.csv from the store differs"

# e. an unwritable store: the study still succeeds (its points reused from work1) and says what was not stored
printf 'not a folder\n' >"$top/storefile"
study storefile 10000.0
"$dosator" "${args[@]}" --work "$top/work1" >"$top/unwritable.log" 2>&1
rc=$?
[[ $rc -eq 0 ]] || fail "unwritable store: exit $rc, expected 0: $(tail -5 "$top/unwritable.log")"
grep -q "^warning: x_6e-04 not stored in $top/storefile: .*storefile" "$top/unwritable.log" ||
  fail "unwritable store: no warning: $(tail -5 "$top/unwritable.log")"

# c. a changed run file: both points planned again; a changed override of one point: that point alone
study store 10000.0
sed -i 's/^every = 250$/every = 500/' "$top/run01_luding.toml"
grep -q "^every = 500$" "$top/run01_luding.toml" || fail "test set-up: run01_luding.toml has no 'every = 250' line"
plan=$("$dosator" "${args[@]}" --work "$top/work3" --dry-run) || fail "the dry run on a changed run failed"
grep -q "(2 to compute, 0 reused, 0 in the trace store), 1 bed(s);" <<<"$plan" || fail "a stale stored trace was taken: $plan"
[[ $(grep -c " dose .*run01_luding.toml" <<<"$plan") -eq 2 ]] || fail "the changed run is not planned: $plan"
cp "$vdir/runs/ci/run01_luding.toml" "$top/"
study store 9000.0
plan=$("$dosator" "${args[@]}" --work "$top/work3" --dry-run) || fail "the dry run on a changed override failed"
grep -q "(1 to compute, 0 reused, 1 in the trace store), 1 bed(s);" <<<"$plan" || fail "the changed point is not alone planned: $plan"
grep -q " dose .*--out $top/work3/traces/x_0.001.h5 .*process.machine_speed=9000" <<<"$plan" ||
  fail "the point with the changed override is not planned: $plan"

# d. a changed bed file: planned again, with its bed
study store 10000.0
sed -i 's/^settling_velocity = 0.8$/settling_velocity = 0.7/' "$top/bed_luding_h5.toml"
grep -q "^settling_velocity = 0.7$" "$top/bed_luding_h5.toml" || fail "test set-up: bed_luding_h5.toml has no 'settling_velocity = 0.8' line"
plan=$("$dosator" "${args[@]}" --work "$top/work4" --dry-run) || fail "the dry run on a changed bed failed"
grep -q "(2 to compute, 0 reused, 0 in the trace store), 1 bed(s);" <<<"$plan" || fail "a trace on a stale bed was taken: $plan"
grep -q " bed .*bed_luding_h5.toml" <<<"$plan" || fail "the changed bed is not planned: $plan"
# f. an interrupted study stores the points that finished: the second point at 500 cph runs ~20 x as long as
#    the first; SIGINT once the first is done
rm -rf "$top/store"
cp "$vdir/runs/ci/bed_luding_h5.toml" "$top/"
study store 500.0
interrupt_after "done  x_6e-04" "$top/interrupted.log" "$dosator" "${args[@]}" --work "$top/work5"
rc=$?
[[ $rc -eq 99 ]] && fail "interrupt: the first point did not finish: $(tail -5 "$top/interrupted.log")"
[[ $rc -eq 130 ]] || fail "interrupt: exit $rc, expected 130 (the second point may have finished first): $(tail -5 "$top/interrupted.log")"
grep -q "^stored $top/store/x_6e-04.h5$" "$top/interrupted.log" || fail "interrupt: the finished point was not stored: $(tail -5 "$top/interrupted.log")"
cmp -s "$top/work5/traces/x_6e-04.h5" "$top/store/x_6e-04.h5" || fail "interrupt: the stored trace differs from the computed one"
[[ -e $top/store/x_0.001.h5 ]] && fail "interrupt: the interrupted point was stored"
echo "study_store: stored byte for byte, a new work folder computes nothing and reports the same, stale run, override and bed replanned, an unwritable store warned about, an interrupted study stores what finished"
