#!/bin/bash
# Issue 14 item 9: an output that exists and is not a regular file (FIFO, character device, directory) is
# refused with exit 2 and left as it was; a symlink output is written through (the link stays, its target
# gets the content a plain output gets), also a dangling one (its target is created).
# Usage: bash special_outputs.sh DOSATOR_PROGRAM SCRATCH_DIR
set -u
program=$1 scratch=$2
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
printf 'model = "hertz"\n' > case.toml
"$program" contact case.toml --out plain.csv --quiet || { echo "FAIL: contact"; exit 1; }

mkfifo pipe.csv
mkdir folder.csv
# A character device of our own (the null device's numbers; needs root, as CI has): never /dev/null itself,
# which a program that replaces outputs would destroy.
devices=()
if mknod null.csv c 1 3 2> /dev/null; then devices=(null.csv); else echo "note: no mknod (not root): no device check"; fi

for out in pipe.csv folder.csv "${devices[@]}"; do
  timeout 20 "$program" contact case.toml --out "$out" --quiet > out.log 2>&1 < /dev/null
  rc=$?
  [ "$rc" -eq 2 ] || fail "exit $rc (expected 2) for --out $out ($(tail -1 out.log))"
  grep -q "not a regular file" out.log || fail "no reason for --out $out ($(tail -1 out.log))"
done
[ -p pipe.csv ] || fail "pipe.csv is no longer a FIFO"
[ -d folder.csv ] || fail "folder.csv is no longer a folder"
[ "${#devices[@]}" -eq 0 ] || [ -c null.csv ] || fail "null.csv is no longer a character device"

# Symlinks: written through, relative and absolute, through a chain, and dangling.
mkdir -p real
printf 'old\n' > real/target.csv
ln -s real/target.csv rel_link.csv
ln -s "$PWD/rel_link.csv" chain_link.csv
ln -s real/new.csv dangling.csv
for link in rel_link.csv chain_link.csv dangling.csv; do
  "$program" contact case.toml --out "$link" --quiet > out.log 2>&1 || fail "--out $link: $(tail -1 out.log)"
  [ -L "$link" ] || fail "$link is no longer a symlink"
  cmp -s "$link" plain.csv || fail "$link does not read as the plain output"
done
cmp -s real/target.csv plain.csv || fail "the link's target does not have the new content"
cmp -s real/new.csv plain.csv || fail "the dangling link's target was not created"
if ls real | grep -q '\.tmp\.'; then fail "a temporary was left in real/"; fi
[ "$failures" -eq 0 ] && echo "special_outputs: FIFO, folder and device refused; symlinks written through"
exit $((failures > 0))
