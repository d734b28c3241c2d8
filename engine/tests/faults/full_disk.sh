#!/usr/bin/env bash
# Full disk (issue 14, item 6): every HDF5 writer of the program (bed, import-liggghts, step --out, dose and
# its checkpoint) writing into a file system with no room must end with exit 1 and a message naming the
# file and the reason, leave no temporary file behind, and never crash (HDF5 1.10 segfaulted at exit after
# a failed close: exit 139). As root the folder is a small tmpfs that is filled up; otherwise a file size
# limit (ulimit -f, with SIGXFSZ ignored so that write(2) fails with EFBIG) gives the same write failure
# (FULL_DISK_USE_ULIMIT=1 selects it as root too).
# Usage: bash full_disk.sh DOSATOR_PROGRAM SCRATCH_DIR
set -u
dosator=$(realpath "$1")
scratch=$2
rm -rf "$scratch"
mkdir -p "$scratch/in" "$scratch/full"
cd "$scratch" || exit 1
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

mounted=0
cleanup() { if [ "$mounted" = 1 ]; then umount "$scratch/full"; fi; }
trap cleanup EXIT
if [ "$(id -u)" = 0 ] && [ -z "${FULL_DISK_USE_ULIMIT:-}" ] && mount -t tmpfs -o size=2m tmpfs "$scratch/full" 2>/dev/null; then
  mounted=1
  # Leave 16 KiB: less than any output below (a bed is ~80 KiB), more than nothing.
  dd if=/dev/zero of="$scratch/full/filler" bs=1k count=$((2048 - 16)) status=none 2>/dev/null
  limit=()
  echo "full_disk: a 2 MiB tmpfs with 16 KiB free"
else
  limit=(ulimit -f 16)
  echo "full_disk: not root (or no tmpfs): a 16 KiB file size limit instead"
fi

# Inputs, written where there is room: a small bed and a dosing run, a LIGGGHTS data file.
cat > in/bed.toml <<'EOF'
model = "luding"
seed = 1
dt = 2.5e-7
[box]
size_x = 1.5e-3
size_y = 1.5e-3
[particles]
density = 1539.0
diameters = [200e-6, 260e-6, 320e-6, 380e-6, 440e-6]
number_fractions = [0.1, 0.2, 0.4, 0.2, 0.1]
[bed]
height = 1.0e-3
settling_velocity = 0.8
EOF
cat > in/run.toml <<'EOF'
model = "luding"
dt = 2.5e-7
[process]
machine_speed = 5000
gap = 0.3e-3
[tube]
inner_diameter = 0.9e-3
chamber_length = 0.5e-3
wall_thickness = 0.2e-3
[output]
every = 200
EOF
"$dosator" bed in/bed.toml --out in/bed.h5 --threads 1 > in/bed.log 2>&1 || { echo "cannot make the input bed" >&2; exit 1; }
"$dosator" export-liggghts in/bed.h5 --out in/bed.data > /dev/null 2>&1 || { echo "cannot export the bed" >&2; exit 1; }

# Runs "$@" writing OUT into the full folder; expects exit 1, OUT and the reason named, no temporary.
expect_write_failure() {
  local name=$1 out=$2
  shift 2
  (
    trap '' XFSZ
    "${limit[@]:-true}"
    exec "$@"
  ) > "$name.stdout" 2> "$name.stderr"
  local rc=$?
  if [ "$rc" != 1 ]; then
    fail "$name: exit $rc, expected 1 (stderr: $(tail -c 300 "$name.stderr"))"
  elif ! grep -q "$out" "$name.stderr" || ! grep -Eq "No space left on device|File too large" "$name.stderr"; then
    fail "$name: the message does not name $out and the reason: $(tail -c 300 "$name.stderr")"
  fi
  if ls full/ | grep -q '\.tmp\.'; then
    fail "$name: a temporary file was left behind: $(ls full/)"
    rm -f full/*.tmp.*
  fi
  if [ -e "$out" ]; then
    fail "$name: $out exists after a failed write"
    rm -f "$out"
  fi
}

# With the file size limit the inputs above were written without it: only the commands below are limited.
expect_write_failure bed full/bed.h5 "$dosator" bed in/bed.toml --out full/bed.h5 --threads 1
expect_write_failure import full/imported.h5 "$dosator" import-liggghts in/bed.data --out full/imported.h5
expect_write_failure step full/stepped.h5 "$dosator" step in/bed.h5 --model luding --steps 10 --out full/stepped.h5
expect_write_failure dose full/trace.h5 "$dosator" dose in/run.toml --bed in/bed.h5 --out full/trace.h5 --threads 1

if [ "$failures" != 0 ]; then
  echo "full_disk: $failures failure(s)" >&2
  exit 1
fi
echo "full_disk: every writer failed cleanly (exit 1, file and reason named, nothing left behind)"
