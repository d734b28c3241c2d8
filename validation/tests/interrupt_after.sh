# shellcheck shell=bash
# Sourced by the store tests (study_store.sh, trace_store.sh): runs a command in the background with its
# output in LOG, waits (up to 60 s) until LOG has a line matching DONE (a task finished), sends the command
# SIGINT and returns its exit status; 99 if DONE never came (the command is killed).
#   interrupt_after DONE LOG COMMAND ARGS...
interrupt_after() {
  local done=$1 log=$2
  shift 2
  "$@" >"$log" 2>&1 &
  local pid=$!
  for _ in $(seq 600); do
    grep -q "$done" "$log" && break
    kill -0 $pid 2>/dev/null || break
    sleep 0.1
  done
  if ! grep -q "$done" "$log"; then
    kill $pid 2>/dev/null
    wait $pid
    return 99
  fi
  kill -INT $pid
  wait $pid
}
