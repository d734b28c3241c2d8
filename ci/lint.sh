#!/usr/bin/env bash
# cppcheck and clang-tidy on the engine sources (the compile database comes from the Release build).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
sources=$(ls "$root"/engine/src/*.cpp "$root"/engine/app/*.cpp)
cppcheck --quiet --error-exitcode=1 --std=c++20 --language=c++ --enable=warning,performance,portability \
  --inline-suppr --suppress=missingIncludeSystem -I "$root/engine/include" -I "$build/engine/generated" $sources
if command -v clang-tidy >/dev/null; then
  # shellcheck disable=SC2086
  clang-tidy --quiet -p "$build" --warnings-as-errors='*' $sources 2>&1 | grep -v "warnings generated" || true
  clang-tidy --quiet -p "$build" --warnings-as-errors='*' $sources >/dev/null 2>&1
fi
echo "lint: clean"
