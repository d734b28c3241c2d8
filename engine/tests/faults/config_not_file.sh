#!/bin/bash
# Issue 14 item 8: a configuration (or a LIGGGHTS data file, or a bed) that is not a regular file is refused
# with exit 2 and a message naming it: a directory (read as an empty table, all defaults, before), a FIFO
# (must not block: checked with stat(2) before any open; run under `timeout`, a hang fails) and a character
# device. /dev/null is refused too: an empty configuration is never what was meant (the defaults of
# `dosator contact` or `bed` are a configuration of their own, given by an empty regular file).
# Usage: bash config_not_file.sh DOSATOR_PROGRAM SCRATCH_DIR
set -u
program=$1 scratch=$2
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
mkdir folder.toml
mkfifo fifo.toml
printf 'model = "hertz"\n' > case.toml

# expect_refused NAME COMMAND...: exit 2 within 20 s, the message names NAME.
expect_refused() {
  local name=$1 rc
  shift
  timeout 20 "$@" > out.log 2>&1 < /dev/null
  rc=$?
  if [ "$rc" -eq 124 ]; then fail "hangs: $*"; return; fi
  [ "$rc" -eq 2 ] || fail "exit $rc (expected 2): $* ($(tail -1 out.log))"
  grep -qF "$name" out.log || fail "the message does not name $name: $* ($(tail -1 out.log))"
  grep -q "not a regular file" out.log || fail "the message does not say why: $* ($(tail -1 out.log))"
}

for config in folder.toml fifo.toml /dev/null; do
  expect_refused "$config" "$program" contact "$config" --out c.csv
  expect_refused "$config" "$program" bed "$config" --out b.h5
  expect_refused "$config" "$program" dose "$config" --bed b.h5 --out t.h5
  expect_refused "$config" "$program" import-liggghts "$config" --out b.h5
  expect_refused "$config" "$program" step "$config" --model luding --steps 1
  expect_refused "$config" "$program" export "$config" --out t.csv
  expect_refused "$config" "$program" validate --manifest "$config" --work w
done
[ -e c.csv ] || [ -e b.h5 ] || [ -e t.h5 ] && fail "an output was written"
# A regular file still works.
"$program" contact case.toml --out c.csv --quiet > out.log 2>&1 || fail "a regular case file: $(tail -1 out.log)"
[ "$failures" -eq 0 ] && echo "config_not_file: directory, FIFO and device refused, nothing blocked"
exit $((failures > 0))
