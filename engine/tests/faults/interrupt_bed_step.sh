#!/bin/bash
# Issue 14 item 10: `dosator bed` and `dosator step` stop cleanly on SIGINT and SIGTERM: exit 130, a message
# that says so, and no output (a bed that has not settled, or a bed advanced by some of the steps asked
# for, is not the file asked for), no temporary left. Usage: bash interrupt_bed_step.sh DOSATOR_PROGRAM SCRATCH
# shellcheck source-path=SCRIPTDIR source=lib/tiny_inputs.bash
source "$(dirname "$0")/lib/tiny_inputs.bash"
fault_script_start "$@"
cat > bed.toml <<'TOML'
model = "luding"
seed = 3
dt = 1e-06
[box]
size_x = 2.5e-3
size_y = 2.5e-3
[particles]
diameters = [300e-6, 400e-6]
number_fractions = [0.5, 0.5]
[bed]
height = 1.0e-3
TOML

# interrupt SIGNAL OUTPUT COMMAND...: started in the background, signalled after 2 s; must end within 20 s.
interrupt() {
  local signal=$1 out=$2 pid rc
  shift 2
  "$@" > out.log 2>&1 &
  pid=$!
  sleep 2
  kill "-$signal" "$pid" 2> /dev/null || fail "$* ended before the signal ($(tail -1 out.log))"
  for _ in $(seq 200); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
  if kill -0 "$pid" 2> /dev/null; then
    fail "$* still runs 20 s after SIG$signal"
    kill -KILL "$pid"
  fi
  wait "$pid"
  rc=$?
  [ "$rc" -eq 130 ] || fail "exit $rc (expected 130) after SIG$signal: $* ($(tail -1 out.log))"
  grep -q "interrupted" out.log || fail "no message after SIG$signal: $* ($(tail -1 out.log))"
  [ ! -e "$out" ] || fail "$out was written after SIG$signal"
  if ls | grep -q '\.tmp\.'; then fail "a temporary was left after SIG$signal: $*"; fi
}

# A bed that never settles (an rms speed no bed reaches) and a step count no test waits for.
never_settles=(--set bed.settle_rms_speed=1e-30 --set bed.max_settle_time=1000)
interrupt INT bed.h5 "$program" bed bed.toml --out bed.h5 --threads 1 "${never_settles[@]}"
interrupt TERM bed.h5 "$program" bed bed.toml --out bed.h5 --threads 1 "${never_settles[@]}"
"$program" bed bed.toml --out small.h5 --threads 1 --quiet --set bed.height=0.5e-3 \
  || { echo "FAIL: cannot make a bed"; exit 1; }
interrupt INT stepped.h5 "$program" step small.h5 --model luding --steps 1000000000 --out stepped.h5 --threads 1
interrupt TERM stepped.h5 "$program" step small.h5 --model luding --steps 1000000000 --out stepped.h5 --threads 1
[ "$failures" -eq 0 ] && echo "interrupt_bed_step: bed and step stopped with 130 and wrote nothing"
exit $((failures > 0))
