#!/usr/bin/env bash
# The test command (README.md): installs what is missing, builds, runs the CI test labels
# (unit, verification, validation, faults, peer: LIGGGHTS runs our decks, scripts: the plot scripts' numbers), builds and runs an outside project against an install (ci/consumer),
# then the unit tests again under AddressSanitizer and UndefinedBehaviorSanitizer, then the static checks.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# ccache (when installed, ci/ccache-args.sh): paths relative to the checkout, so a clone elsewhere hits too.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$root} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
cd "$root"
start=$(date +%s)
"$root/ci/install-deps.sh"
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
# ctest runs two test processes at once on 2 cores; spinning OpenMP waits would then starve each other
# (10-40x slower). Passive waits cost nothing measurable here and keep the gate fast.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}

echo "== Release build"
"$root/ci/build.sh" "$root/build"
echo "== Tests: unit, verification, validation, faults, peer, scripts"
ctest --test-dir "$root/build" -L 'unit|verification|validation|faults|peer|scripts' --output-on-failure -j"$(nproc)"

echo "== Installed package: an outside project (ci/consumer) builds and runs against cmake --install"
rm -rf "$root/build/install-test" "$root/build/consumer"
cmake --install "$root/build" --prefix "$root/build/install-test" >"$root/build/install-test.log"
cmake -S "$root/ci/consumer" -B "$root/build/consumer" -DCMAKE_PREFIX_PATH="$root/build/install-test" \
  >"$root/build/consumer-configure.log" 2>&1 || { cat "$root/build/consumer-configure.log"; exit 1; }
cmake --build "$root/build/consumer" -j"$(nproc)" >/dev/null
"$root/build/consumer/dosator_consumer"
"$root/build/install-test/bin/dosator" --version
# the installed program finds its own plot script (share/dosator/scripts), here on a trace of validation.ci
"$root/build/install-test/bin/dosator" plot "$root/build/validation/ci/traces/run01_luding.h5" \
  --out "$root/build/install-test/run01.png"

echo "== Unit tests under ASan + UBSan"
# Only the executables that carry the unit label are built here.
mkdir -p "$root/build-sanitize"
cmake -S "$root" -B "$root/build-sanitize" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDOSATOR_SANITIZE=ON \
  -DDOSATOR_BUILD_BENCH=OFF $("$root/ci/ccache-args.sh") >"$root/build-sanitize/configure.log" 2>&1 || { cat "$root/build-sanitize/configure.log"; exit 1; }
cmake --build "$root/build-sanitize" -j"$(nproc)" --target engine_tests analytic_tests validation_unit_tests
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$root/build-sanitize" -L unit --output-on-failure -j"$(nproc)"

echo "== Static checks"
"$root/ci/lint.sh" "$root/build"

echo "ci/test.sh: all green in $(( $(date +%s) - start )) s"
