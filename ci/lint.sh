#!/usr/bin/env bash
# cppcheck and clang-tidy on the project's sources (the compile database comes from the Release build).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
sources=$(ls "$root"/engine/src/*/*.cpp "$root"/engine/app/*.cpp "$root"/analytic/src/*.cpp "$root"/verification/src/*.cpp \
             "$root"/validation/src/*.cpp 2>/dev/null || true)
includes="-I $root/engine/include -I $root/analytic/include -I $root/verification/include -I $root/validation/include"
# shellcheck disable=SC2086
cppcheck --quiet --error-exitcode=1 --std=c++20 --language=c++ --enable=warning,performance,portability \
  --inline-suppr --suppress=missingIncludeSystem $includes $sources
if command -v clang-tidy >/dev/null; then
  # One clang-tidy per few files, as many at once as there are cores (one process over all files used one
  # core for ~12 min of the CI gate); xargs exits non-zero if any of them found something.
  # shellcheck disable=SC2086
  if ! printf '%s\n' $sources | xargs -P "$(nproc)" -n 4 clang-tidy --quiet -p "$build" --warnings-as-errors='*' \
       > "$build/clang-tidy.log" 2>&1; then
    grep -E "warning:|error:" "$build/clang-tidy.log" | sort -u
    echo "lint: clang-tidy found problems (full log: $build/clang-tidy.log)"
    exit 1
  fi
fi
echo "lint: clean"
