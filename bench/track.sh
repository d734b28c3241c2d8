#!/usr/bin/env bash
# Performance over commits (issue 15, "Tracking"): runs the step, pair-loop and rebuild benchmarks of the
# current tree, appends one row per benchmark to bench/history.csv (median of REPETITIONS, with the git
# revision, its date, the machine, the compiler, the load and the time of the measurement) and redraws
# bench/history.png. Run it on a quiet machine (it prints the load; stop background jobs first, SIGINT
# checkpoints them).
#   bench/track.sh [--filter REGEX] [--note TEXT]
# Environment: BUILD_DIR (default <repo>/build), REPETITIONS (default 5).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
filter='BM_Step/(hertz|luding)/N:100000/threads:[12]/|BM_PairLoop/(hertz|luding)/N:100000/|BM_Rebuild/N:100000/threads:[12]/carry:1/'
note=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --filter) filter=$2; shift 2 ;;
    --note) note=$2; shift 2 ;;
    *) echo "usage: $0 [--filter REGEX] [--note TEXT]" >&2; exit 2 ;;
  esac
done
build=${BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DDOSATOR_BUILD_BENCH=ON >/dev/null
cmake --build "$build" --target dosator_bench -j2 >/dev/null
json=$(mktemp /tmp/dosator-track.XXXXXX.json)
trap 'rm -f "$json"' EXIT
echo "bench/track.sh: load before: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
"$build/bench/dosator_bench" --benchmark_filter="$filter" --benchmark_repetitions="${REPETITIONS:-5}" \
  --benchmark_report_aggregates_only=true --benchmark_out="$json" --benchmark_out_format=json >/dev/null
/usr/bin/python3 "$root/bench/track.py" "$json" "$root/bench/history.csv" "$root/bench/history.png" \
  --revision "$(git -C "$root" rev-parse --short HEAD)$(git -C "$root" diff --quiet HEAD -- engine bench || echo '+')" \
  --revision-date "$(git -C "$root" log -1 --format=%cI HEAD)" \
  --machine "$(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores" \
  --compiler "$(c++ --version | head -1)" --load "$(cut -d' ' -f1 /proc/loadavg)" --note "$note"
