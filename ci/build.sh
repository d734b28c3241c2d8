#!/usr/bin/env bash
# Configures and builds one build tree. Usage: ci/build.sh [BUILD_DIR] [extra cmake args...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# ccache (when installed, ci/ccache-args.sh): paths relative to the checkout, so a clone elsewhere hits too.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$root} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
build=${1:-$root/build}
shift || true
# The configure log goes into the build tree: a build writes nothing into the source tree, so a clean
# clone stays clean (and its program_version has no "-dirty").
mkdir -p "$build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release $("$root/ci/ccache-args.sh") "$@" >"$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j"$(nproc)"
