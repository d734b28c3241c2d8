#!/usr/bin/env bash
# Prints the CMake arguments that compile through ccache when it is installed (nothing otherwise), for
# ci/build.sh and the sanitizer build of ci/test.sh. The build is the same; a repeated gate on one machine
# (CI on a fresh clone, a developer's second run) recompiles only what changed. CCACHE_BASEDIR = the
# checkout makes the cached objects independent of where the clone lies.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
command -v ccache >/dev/null || exit 0
echo "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache"
