#!/usr/bin/env bash
# The plan of `dosator validate --dry-run` counts what is left of a resumed run (issue 17: "keep the dry run
# truthful about the remaining cost"), and validate resumes it to the reference bits. ci run 1 (~10 s) is
# killed right after its 3rd checkpoint (the test hook DOSATOR_TEST_KILL_AT, docs/bed-and-dose.md); the
# dry run must then say "resuming ... at step K" and plan estimated_particles x (estimated_steps - K)
# particle-steps (suite.toml: 532 x 69066; printed to 3 digits), its time at --rate R must be that over R,
# and the resumed run must pass the gate.
# Usage: plan_resumed.sh DOSATOR WORK
set -uo pipefail
dosator=$1
work=$2
rm -rf "$work"
fail() { echo "plan_resumed: $*" >&2; exit 1; }
args=(validate --suite ci --runs 1 --jobs 1 --threads 1 --work "$work" --reuse --set output.checkpoint_minutes=1e-3)
DOSATOR_TEST_KILL_AT=checkpoint-written:3 "$dosator" "${args[@]}" >"$work.killed.log" 2>&1
[[ -e $work/traces/run01_luding.h5.checkpoint.h5 ]] || fail "no checkpoint after the kill: $(tail -5 "$work.killed.log")"
plan=$("$dosator" "${args[@]}" --dry-run) || fail "the dry run failed"
echo "$plan"
grep -q "(0 run(s) done, 1 resumed)" <<<"$plan" || fail "the plan does not count the resumed run"
step=$(sed -n 's/.*resuming .*run01_luding.h5 at step \([0-9]*\)$/\1/p' <<<"$plan")
[[ -n $step && $step -gt 0 ]] || fail "no 'resuming ... at step K' line"
planned=$(sed -n 's/.*estimated \([0-9.e+]*\) particle-steps to compute.*/\1/p' <<<"$plan")
awk -v p="$planned" -v k="$step" 'BEGIN { want = 532 * (69066 - k); exit !(p > 0 && (p - want) / want < 5e-3 && (want - p) / want < 5e-3) }' ||
  fail "planned $planned particle-steps, expected 532 x (69066 - $step)"
# the run's command carries what is left of it as a shell comment (the one task: the plan's total)
grep " dose .*run01_luding.toml" <<<"$plan" | grep -qF -- "--resume   # $planned particle-steps, ~" ||
  fail "the resumed run's command does not say its $planned particle-steps"
# --rate sets the plan's time: planned / (rate x 1 thread x 1 job) / 60 min, printed to 0.1 min
minutes=$("$dosator" "${args[@]}" --dry-run --rate 1e5 | sed -n 's/.*, about \([0-9.]*\) min at 1e+05 particle-steps\/s per thread$/\1/p')
awk -v p="$planned" -v m="$minutes" 'BEGIN { want = p / 1e5 / 60; exit !(m != "" && m - want < 0.051 + 5e-3 * want && want - m < 0.051 + 5e-3 * want) }' ||
  fail "the plan at --rate 1e5 says '$minutes' min for $planned particle-steps"
"$dosator" "${args[@]}" --dry-run --rate 0 >/dev/null 2>&1 && fail "--rate 0 was accepted"
"$dosator" "${args[@]}" || fail "the resumed run did not pass the bitwise gate"
echo "plan_resumed: the plan counts the run from step $step, and the resumed run passes the gate"
