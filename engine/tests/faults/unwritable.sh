#!/usr/bin/env bash
# An output folder that cannot be written (issue 14, item 10): `dose` exits 2 at once, naming the folder and
# the reason, without running (before: the whole run, then a failure when writing). Root ignores permission
# bits, so as root the program runs as `nobody` (setpriv) on a 555 folder, and in a read-only tmpfs of a private
# mount namespace (unshare) where that is allowed. A missing folder is refused the same way.
# Usage: bash unwritable.sh DOSATOR SCRATCH_DIR
set -u
DOSATOR=$1
rm -rf "$2" && mkdir -p "$2" && cd "$2" || exit 1
# shellcheck source=lib/small_dose.bash
source "$(dirname "${BASH_SOURCE[0]}")/lib/small_dose.bash"

make_small_bed || fail "cannot make the bed"
chmod -R a+rX . # readable for `nobody`

# expect_refusal NAME FOLDER REASON COMMAND...: exit 2 within 5 s, the folder and the reason named, no output.
expect_refusal() {
  local name=$1 folder=$2 reason=$3
  shift 3
  local start rc elapsed_ms
  start=$(date +%s%N)
  "$@" >"$name.out" 2>&1
  rc=$?
  elapsed_ms=$((($(date +%s%N) - start) / 1000000))
  [ "$rc" -eq 2 ] || fail "$name: exit $rc, not 2: $(cat "$name.out")"
  grep -qF "$folder" "$name.out" || fail "$name: the message does not name the folder $folder: $(cat "$name.out")"
  grep -qF "$reason" "$name.out" || fail "$name: the message does not say '$reason': $(cat "$name.out")"
  [ "$elapsed_ms" -lt 5000 ] || fail "$name: took $elapsed_ms ms: it ran before refusing"
  echo "$name: $(cat "$name.out")"
}

DOSE=(dose "$PWD/run.toml" --bed "$PWD/bed.h5" --quiet)
expect_refusal missing "$PWD/no_such_folder" "No such file or directory" \
  "$DOSATOR" "${DOSE[@]}" --out "$PWD/no_such_folder/trace.h5"

mkdir locked && chmod 555 locked
if [ "$(id -u)" -eq 0 ]; then
  command -v setpriv >/dev/null || fail "root without setpriv: cannot run the program unprivileged"
  expect_refusal permission "$PWD/locked" "Permission denied" \
    setpriv --reuid=65534 --regid=65534 --clear-groups "$DOSATOR" "${DOSE[@]}" --out "$PWD/locked/trace.h5"
  mkdir readonly
  if unshare -m true 2>/dev/null; then
    # shellcheck disable=SC2016 # "$1" and "$@" are the inner sh's
    expect_refusal read-only "$PWD/readonly" "Read-only file system" \
      unshare -m sh -c 'mount -t tmpfs -o ro tmpfs "$1" && shift && exec "$@"' sh "$PWD/readonly" \
      "$DOSATOR" "${DOSE[@]}" --out "$PWD/readonly/trace.h5"
  else
    echo "read-only: skipped (no mount namespaces here); the permission case covers the refusal"
  fi
else
  expect_refusal permission "$PWD/locked" "Permission denied" "$DOSATOR" "${DOSE[@]}" --out "$PWD/locked/trace.h5"
fi
[ -z "$(ls -A locked)" ] || fail "files were written into the unwritable folder: $(ls -A locked)"
exit 0
