#!/usr/bin/env bash
# Interleaved A/B of a whole `dosator dose` between two builds on the same run and bed: A, B, A, B, ... so
# that drifts of the machine's load hit both alike. Where ab_step.sh times the pair loop on a bed with its
# floor, this one times what a dose adds: the tube moving into the bed and out, the trace and its
# measurements. Prints each run's wall time (the trace's wall_seconds) and particle-steps/s, the medians,
# and checks that both builds wrote the same trace bits (every dataset of the first round compared).
#
#   bench/ab_dose.sh A_DOSATOR B_DOSATOR RUN.toml BED.h5 [--threads T] [--rounds R] [--set KEY=VALUE ...]
#
# A full thesis-scale dose takes 20-80 min; for an A/B shorten it with a faster machine speed, e.g.
#   bench/ab_dose.sh A B validation/runs/full/run01_luding.toml bed.h5 --set process.machine_speed=25000
# (47,280 steps of 2e-7 s instead of 472,798: the same dip, ten times as fast). Run it on a quiet machine
# (check `uptime`); results go to bench/RESULTS.md with command, machine and date.
set -euo pipefail
# shellcheck source=bench/ab_common.sh
source "$(dirname "${BASH_SOURCE[0]}")/ab_common.sh"
if [[ $# -lt 4 ]]; then
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"
  exit 2
fi
a=$1 b=$2 run=$3 bed=$4
shift 4
threads=2 rounds=3 sets=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --threads) threads=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    *) echo "ab_dose: unknown option '$1'" >&2; exit 2 ;;
  esac
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "# $(date -u) | $(lscpu | grep 'Model name' | sed 's/  */ /g') | $(nproc) cores | load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# run $run, bed $bed, ${sets[*]:-no overrides}, $threads threads, $rounds rounds"
# wall_seconds and particle-steps/s of a trace (particles x steps / wall)
timing() {
  /usr/bin/python3 - "$1" <<'PY'
import sys, h5py
f = h5py.File(sys.argv[1], "r")
wall = float(f.attrs["wall_seconds"])
steps = int(f.attrs["steps"]) if "steps" in f.attrs else None
n = int(f.attrs["particles"]) if "particles" in f.attrs else None
rate = n * steps / wall if steps and n else float("nan")
print(f"{wall:.2f} {rate:.4g}")
PY
}
for ((r = 1; r <= rounds; r++)); do
  for side in a b; do
    exe=$a
    [[ $side == b ]] && exe=$b
    out="$work/$side$r.h5"
    "$exe" dose "$run" --bed "$bed" --out "$out" --threads "$threads" --quiet "${sets[@]}" >/dev/null
    read -r wall rate < <(timing "$out")
    echo "$wall" >>"$work/$side.txt"
    printf 'round %d: %s %8.2f s  %s particle-steps/s\n' "$r" "${side^^}" "$wall" "$rate"
  done
done
ma=$(median "$work/a.txt") mb=$(median "$work/b.txt")
awk -v a="$ma" -v b="$mb" 'BEGIN { printf "median wall: A %.2f s  B %.2f s  speed B/A %.3f\n", a, b, a / b }'
same_datasets "$work/a1.h5" "$work/b1.h5"
