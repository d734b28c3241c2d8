#!/usr/bin/env bash
# The trace store (validation/README.md, "The trace store"; issue 17: the report fills up across machines that
# keep nothing between sessions). A suite of ci run 1 (~10 s) with `store = "store"`:
#  1. validate computes the run and copies its trace, byte for byte, into the store, with its bed's summary;
#  2. with the work folder gone (a new machine), the dry run counts the run as stored and plans no bed and no
#     dose; validate --write-report then writes the run's row from the stored trace: 2.39 mg, -60.22 % (the
#     final mass of validation/reference/ci/run01_luding.h5, which validation.ci holds bitwise), and the bed
#     table's row from the summary (5 x 5 mm box, bulk density as the bed had it);
#  3. a stored trace of another configuration (a changed run file) does not stand for the run: planned again;
#  4. with the run file restored it stands for the run again, and no longer with a changed bed file (the
#     stored trace's bed_config differs): bed and dose planned again;
#  5. a manifest with both a reference and a store is refused (exit 2, naming both keys);
#  6. a store that cannot be written does not fail the finished run: a warning names it (exit 0);
#  7. a validate interrupted (SIGINT) after its first run stores that run, not the interrupted one (exit 130).
# Usage: trace_store.sh DOSATOR VALIDATION_DIR WORK
set -uo pipefail
dosator=$1
vdir=$(cd "$2" && pwd)
top=$3
rm -rf "$top"
mkdir -p "$top"
fail() { echo "trace_store: $*" >&2; exit 1; }
# shellcheck source=validation/tests/interrupt_after.sh
source "$(dirname "${BASH_SOURCE[0]}")/interrupt_after.sh"
cp "$vdir/runs/ci/bed_luding_h5.toml" "$vdir/runs/ci/run01_luding.toml" "$top/"
manifest() { # extra lines
  cat >"$top/suite.toml" <<TOML
suite = "store-test"
description = "ci run 1 with a trace store"
table4 = "$vdir/table4-validation.csv"
reuse = true
$1
[[bed]]
name = "bed_luding_h5"
config = "bed_luding_h5.toml"
[[run]]
name = "run01_luding"
table4_run = 1
model = "luding"
bed = "bed_luding_h5"
config = "run01_luding.toml"
estimated_particles = 532
estimated_steps = 69066
TOML
}
manifest 'store = "store"'
args=(validate --manifest "$top/suite.toml" --jobs 1 --threads 1 --write-report --report "$top/report")

# 1. computed and stored
"$dosator" "${args[@]}" --work "$top/work1" >"$top/first.log" 2>&1 || { cat "$top/first.log"; fail "the first validate failed"; }
grep -q "^stored $top/store/run01_luding.h5" "$top/first.log" || fail "no 'stored' line: $(tail -5 "$top/first.log")"
cmp -s "$top/work1/traces/run01_luding.h5" "$top/store/run01_luding.h5" || fail "the stored trace differs from the computed one"
[[ -f $top/store/beds/bed_luding_h5.toml ]] || fail "no bed summary in the store"

# 2. a new work folder: nothing to compute, the report from the store
rm -rf "$top/work1" "$top/report"
plan=$("$dosator" "${args[@]}" --work "$top/work2" --dry-run) || fail "the dry run failed"
grep -q "estimated 0 particle-steps to compute of 3.67e+07 in all (0 run(s) done, 0 resumed), 1 in the trace store" <<<"$plan" ||
  fail "the plan does not count the stored run: $plan"
grep -Eq "(bed|dose) " <<<"$(grep -v '^dosator validate' <<<"$plan")" && fail "the plan still has commands: $plan"
"$dosator" "${args[@]}" --work "$top/work2" >"$top/second.log" 2>&1 || { cat "$top/second.log"; fail "the second validate failed"; }
[[ -e $top/work2/beds/bed_luding_h5.h5 ]] && fail "the bed was created although the run is stored"
readme=$top/report/README.md
grep -Eq '^\| 1 \| 2500 \| 1\.9 \| 2\.5 \| 5 \| 6\.0 \|.*\| 2\.39 \| -60\.22 \|$' "$readme" || fail "no run 1 row from the store in $readme"
grep -Eq '^\| bed_luding_h5 \| 5 x 5 \| 2\.5 \| 0\.8 \| [0-9]+ \| [0-9]+\.[0-9] \|' "$readme" || fail "no bed row from the summary in $readme"
grep -q "and its trace store \`$top/store\`" "$readme" || fail "the README does not name the store"

# 3. another configuration: the stored trace no longer stands for the run
echo "# changed" >>"$top/run01_luding.toml"
sed -i 's/^machine_speed = 2500.0$/machine_speed = 2400.0/' "$top/run01_luding.toml"
grep -q "^machine_speed = 2400.0$" "$top/run01_luding.toml" || fail "test set-up: run01_luding.toml has no 'machine_speed = 2500.0' line"
plan=$("$dosator" "${args[@]}" --work "$top/work3" --dry-run) || fail "the third dry run failed"
grep -q "(0 run(s) done, 0 resumed), about" <<<"$plan" || fail "a stale stored trace was taken: $plan"
grep -q " dose .*run01_luding.toml" <<<"$plan" || fail "the changed run is not planned: $plan"

# 4. the run file as it was: stored again; then another bed (a changed bed file): bed and dose planned again
cp "$vdir/runs/ci/run01_luding.toml" "$top/"
plan=$("$dosator" "${args[@]}" --work "$top/work4" --dry-run) || fail "the dry run with the run restored failed"
grep -q ", 1 in the trace store" <<<"$plan" || fail "the restored run is not stored: $plan"
sed -i 's/^settling_velocity = 0.8$/settling_velocity = 0.7/' "$top/bed_luding_h5.toml"
grep -q "^settling_velocity = 0.7$" "$top/bed_luding_h5.toml" || fail "test set-up: bed_luding_h5.toml has no 'settling_velocity = 0.8' line"
plan=$("$dosator" "${args[@]}" --work "$top/work4" --dry-run) || fail "the dry run on a changed bed failed"
grep -q "(0 run(s) done, 0 resumed), about" <<<"$plan" || fail "a trace on a stale bed was taken: $plan"
grep -q " bed .*bed_luding_h5.toml" <<<"$plan" || fail "the changed bed is not planned: $plan"
grep -q " dose .*run01_luding.toml" <<<"$plan" || fail "the run on the changed bed is not planned: $plan"
cp "$vdir/runs/ci/bed_luding_h5.toml" "$top/"

# 5. reference and store together
manifest $'store = "store"\nreference = "ref"'
"$dosator" "${args[@]}" --work "$top/work5" --dry-run >"$top/both.log" 2>&1
rc=$?
[[ $rc -eq 2 ]] || fail "reference + store: exit $rc, expected 2"
grep -q '"reference" and "store" exclude each other' "$top/both.log" || fail "reference + store: $(cat "$top/both.log")"
# 6. a store that cannot be written (here a regular file where its folder should be): the run still
#    succeeds, and validate says what was not stored
printf 'not a folder\n' >"$top/storefile"
manifest 'store = "storefile"'
"$dosator" "${args[@]}" --work "$top/work6" >"$top/unwritable.log" 2>&1
rc=$?
[[ $rc -eq 0 ]] || fail "unwritable store: exit $rc, expected 0: $(tail -5 "$top/unwritable.log")"
grep -q "^warning: run01_luding not stored in $top/storefile: " "$top/unwritable.log" ||
  fail "unwritable store: no warning: $(tail -5 "$top/unwritable.log")"
# 7. an interrupted validate stores the runs that finished: ci run 2 (500 cph, five times run 1's steps)
#    after run 1 (its estimate in the manifest made small: the larger estimate runs first); SIGINT once run 1
#    is done
cp "$vdir/runs/ci/run02_luding.toml" "$top/"
manifest $'store = "store7"\n[[run]]\nname = "run02_luding"\ntable4_run = 2\nmodel = "luding"\nbed = "bed_luding_h5"\nconfig = "run02_luding.toml"\nestimated_particles = 532\nestimated_steps = 1000'
interrupt_after "done  run01_luding" "$top/interrupted.log" "$dosator" "${args[@]}" --work "$top/work7"
rc=$?
[[ $rc -eq 99 ]] && fail "interrupt: run 1 did not finish: $(tail -5 "$top/interrupted.log")"
[[ $rc -eq 130 ]] || fail "interrupt: exit $rc, expected 130 (run 2 may have finished first): $(tail -5 "$top/interrupted.log")"
grep -q "^stored $top/store7/run01_luding.h5" "$top/interrupted.log" || fail "interrupt: the finished run was not stored: $(tail -5 "$top/interrupted.log")"
cmp -s "$top/work7/traces/run01_luding.h5" "$top/store7/run01_luding.h5" || fail "interrupt: the stored trace differs from the computed one"
[[ -e $top/store7/run02_luding.h5 ]] && fail "interrupt: the interrupted run was stored"
echo "trace_store: stored, reported from the store on a new work folder, stale traces (run and bed) replanned, reference + store refused, an unwritable store warned about, an interrupted validate stores what finished"
