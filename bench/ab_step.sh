#!/usr/bin/env bash
# Interleaved A/B of `dosator step` between two builds on the same bed: A, B, A, B, ... so that drifts of the
# machine's load hit both alike. Prints each run's particle-steps/s and the medians, and checks that both
# builds advanced the bed to the same bits (step --out of the first round, every dataset compared).
#
#   bench/ab_step.sh A_DOSATOR B_DOSATOR BED.h5 [--model luding|hertz] [--steps N] [--threads T] [--rounds R]
#
# Run it on a quiet machine (check `uptime`); results go to bench/RESULTS.md with command, machine and date.
set -euo pipefail
# shellcheck source=bench/ab_common.sh
source "$(dirname "${BASH_SOURCE[0]}")/ab_common.sh"
if [[ $# -lt 3 ]]; then
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"
  exit 2
fi
a=$1 b=$2 bed=$3
shift 3
model=luding steps=1000 threads=2 rounds=5
while [[ $# -gt 0 ]]; do
  case $1 in
    --model) model=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    *) echo "ab_step: unknown option '$1'" >&2; exit 2 ;;
  esac
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "# $(date -u) | $(lscpu | grep 'Model name' | sed 's/  */ /g') | $(nproc) cores | load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# bed $bed, model $model, $steps steps, $threads threads, $rounds rounds"
rate() { awk '/^particle-steps\/s:/ { print $2 }'; }
for ((r = 1; r <= rounds; r++)); do
  extra_a=() extra_b=()
  if [[ $r -eq 1 ]]; then extra_a=(--out "$work/a.h5"); extra_b=(--out "$work/b.h5"); fi
  ra=$("$a" step "$bed" --model "$model" --steps "$steps" --threads "$threads" "${extra_a[@]}" | rate)
  rb=$("$b" step "$bed" --model "$model" --steps "$steps" --threads "$threads" "${extra_b[@]}" | rate)
  echo "round $r: A $ra  B $rb"
  echo "$ra" >>"$work/a.txt"
  echo "$rb" >>"$work/b.txt"
done
ma=$(median "$work/a.txt") mb=$(median "$work/b.txt")
awk -v a="$ma" -v b="$mb" 'BEGIN { printf "median particle-steps/s: A %.4g  B %.4g  B/A %.3f\n", a, b, b / a }'
same_datasets "$work/a.h5" "$work/b.h5"
