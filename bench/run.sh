#!/usr/bin/env bash
# Builds dosator_bench (Release) and runs the suite, writing Google Benchmark JSON.
#   bench/run.sh OUT.json [extra --benchmark_* flags]
# Environment: BUILD_DIR (default <repo>/build), JOBS (default 2), REPETITIONS (default 3).
# Each benchmark is run REPETITIONS times; the JSON keeps every run plus mean/median/stddev/cv
# aggregates (compare.py uses the medians). Run it on a quiet machine (check `uptime`).
set -euo pipefail
if [[ $# -lt 1 ]]; then
  echo "usage: $0 OUT.json [--benchmark_filter=REGEX ...]" >&2
  exit 2
fi
out=$1
shift
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DDOSATOR_BUILD_BENCH=ON > /dev/null
cmake --build "$build" --target dosator_bench -j "${JOBS:-2}"
echo "# $(date -u) | $(lscpu | grep 'Model name' | sed 's/  */ /g') | $(nproc) cores | git $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo '?') | load: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
"$build/bench/dosator_bench" \
  --benchmark_repetitions="${REPETITIONS:-3}" \
  --benchmark_out="$out" --benchmark_out_format=json \
  "$@"
