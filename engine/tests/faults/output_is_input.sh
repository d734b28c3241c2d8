#!/bin/bash
# Issue 14 item 2: an output that is also an input (the same path, another spelling, a hard link, a symlink,
# export's default TRACE.csv) is refused with exit 2 before any work, and the input is byte-identical
# afterwards. Usage: bash output_is_input.sh DOSATOR_PROGRAM SCRATCH_DIR
# shellcheck source-path=SCRIPTDIR source=lib/tiny_inputs.bash
source "$(dirname "$0")/lib/tiny_inputs.bash"
fault_script_start "$@"

# Small inputs: a contact case, a bed of ~130 particles and a short dose (seconds each).
printf 'model = "hertz"\n' > case.toml
write_tiny_bed bed.toml
write_tiny_run run.toml
"$program" bed bed.toml --out bed.h5 --quiet --threads 1 || { echo "FAIL: cannot make the bed"; exit 1; }
"$program" dose run.toml --bed bed.h5 --out trace.h5 --quiet --threads 1 || { echo "FAIL: cannot dose"; exit 1; }
"$program" export-liggghts bed.h5 --out bed.data --quiet || { echo "FAIL: cannot export"; exit 1; }
cp trace.h5 trace.csv # a trace whose name ends in .csv: export's default output is the trace itself
ln -f bed.h5 bed_hard.h5
ln -sf bed.h5 bed_link.h5
mkdir -p sub

# expect_refused INPUT COMMAND...: exit 2 and INPUT byte-identical afterwards.
expect_refused() {
  local input=$1
  shift
  local before after rc
  before=$(sha256sum < "$input")
  "$@" > out.log 2>&1
  rc=$?
  after=$(sha256sum < "$input")
  [ "$rc" -eq 2 ] || fail "exit $rc (expected 2): $* ($(tail -1 out.log))"
  [ "$before" = "$after" ] || fail "the input $input changed: $*"
  grep -q "same file" out.log || fail "no 'same file' in the message of: $* ($(tail -1 out.log))"
}

expect_refused case.toml "$program" contact case.toml --out case.toml
expect_refused case.toml "$program" contact case.toml --out sub/../case.toml
expect_refused bed.toml "$program" bed bed.toml --out bed.toml
expect_refused bed.h5 "$program" dose run.toml --bed bed.h5 --out bed.h5
expect_refused run.toml "$program" dose run.toml --bed bed.h5 --out run.toml
expect_refused bed.h5 "$program" dose run.toml --bed bed.h5 --out bed_hard.h5
cp bed.h5 t2.h5.checkpoint.h5 # a bed at the path of the checkpoint that --out t2.h5 writes
expect_refused t2.h5.checkpoint.h5 "$program" dose run.toml --bed t2.h5.checkpoint.h5 --out t2.h5
expect_refused trace.h5 "$program" export trace.h5 --out trace.h5
expect_refused trace.csv "$program" export trace.csv
expect_refused bed.h5 "$program" export-liggghts bed.h5 --out bed.h5
expect_refused bed.h5 "$program" export-liggghts bed.h5 --out bed_link.h5
expect_refused bed.data "$program" import-liggghts bed.data --out bed.data
expect_refused trace.h5 "$program" plot trace.h5 --out trace.h5
expect_refused bed.h5 "$program" step bed.h5 --model luding --steps 1 --out bed.h5
expect_refused bed.h5 "$program" step bed_link.h5 --model luding --steps 1 --out bed_hard.h5
expect_refused bed.h5 "$program" tile-bed bed.h5 --copies 2 2 --out bed.h5
expect_refused bed.h5 "$program" tile-bed bed_link.h5 --copies 2 1 --out bed_hard.h5

# Different files still work (the check is not too eager).
"$program" export trace.h5 --out copy.csv > out.log 2>&1 || fail "export to another file: $(tail -1 out.log)"
"$program" tile-bed bed.h5 --copies 2 1 --out tiled.h5 > out.log 2>&1 || fail "tile-bed to another file: $(tail -1 out.log)"
"$program" step tiled.h5 --model luding --steps 2 > out.log 2>&1 || fail "step on the tiled bed: $(tail -1 out.log)"
[ -L bed_link.h5 ] || fail "bed_link.h5 is no longer a symlink"
[ "$failures" -eq 0 ] && echo "output_is_input: all refused, inputs unchanged"
exit $((failures > 0))
