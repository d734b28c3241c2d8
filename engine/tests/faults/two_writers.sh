#!/usr/bin/env bash
# One writer per output (issue 14, item 4): a second `dose` on the --out of a running one exits 2 at once,
# naming the first (its pid), and leaves the first's result intact (bitwise the trace of an undisturbed run);
# the lock file goes at a clean end, and one left by a killed run does not block the next.
# Usage: bash two_writers.sh DOSATOR SCRATCH_DIR
set -u
DOSATOR=$1
rm -rf "$2" && mkdir -p "$2" && cd "$2" || exit 1
# shellcheck source=lib/small_dose.bash
source "$(dirname "${BASH_SOURCE[0]}")/lib/small_dose.bash"

make_small_bed || fail "cannot make the bed"
"$DOSATOR" dose run.toml --bed bed.h5 --out alone.h5 --quiet || fail "the undisturbed run failed"
trace_csv alone.h5 alone.csv

SET=(--set output.checkpoint_minutes=1e-3) # frequent checkpoints and partial traces: more for a second writer to spoil
"$DOSATOR" dose run.toml --bed bed.h5 --out run.h5 --quiet "${SET[@]}" 2>first.log &
first=$!
wait_for_file run.h5.checkpoint.h5 # the first run is well under way
start=$(date +%s%N)
"$DOSATOR" dose run.toml --bed bed.h5 --out run.h5 --quiet "${SET[@]}" 2>second.log
rc=$?
elapsed_ms=$((($(date +%s%N) - start) / 1000000))
wait "$first" || fail "the first run failed: $(cat first.log)"
[ "$rc" -eq 2 ] || fail "the second writer exited $rc, not 2: $(cat second.log)"
grep -q "pid $first" second.log || fail "the second writer's message does not name the first (pid $first): $(cat second.log)"
[ "$elapsed_ms" -lt 5000 ] || fail "the second writer took $elapsed_ms ms to give up (it must stop before any work)"
trace_csv run.h5 run.csv
cmp -s alone.csv run.csv || fail "the first run's trace is not the undisturbed one"
[ ! -e run.h5.checkpoint.h5 ] || fail "a checkpoint is left after the first run ended"
[ ! -e run.h5.lock ] || fail "the lock file is left after a clean end"
echo "second writer: $(cat second.log)"

# A killed run leaves its lock file, but no lock: the next run takes it over.
# (killed by the test hook at its 2nd checkpoint: a fixed point, however fast the machine runs the dose)
DOSATOR_TEST_KILL_AT=checkpoint-written:2 "$DOSATOR" dose run.toml --bed bed.h5 --out killed.h5 --quiet "${SET[@]}" 2>/dev/null
[ $? -eq 137 ] || fail "the run to kill was not killed at its 2nd checkpoint"
[ -e killed.h5.lock ] || fail "no lock file left by the killed run (the test expects one)"
"$DOSATOR" dose run.toml --bed bed.h5 --out killed.h5 --quiet || fail "a stale lock file blocked the next run"
[ ! -e killed.h5.lock ] || fail "the lock file is left after a clean end"
echo "a stale lock file of a killed run does not block"
exit 0
