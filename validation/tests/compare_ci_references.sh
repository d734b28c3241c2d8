#!/usr/bin/env bash
# `dosator compare` on two committed ci references (a few seconds): run 1 against itself differs nowhere
# (every largest and final difference in summary.csv exactly 0), and run 1 against run 2 (the same bed and
# geometry at 2500 and 500 cph) reports a final-mass difference equal to the difference of the two traces'
# stored final masses (read with h5py) to 1e-12 kg; both write README.md with the verdict and compare.png.
# Bad input exits 2 without a report: a file that is not a trace, a --scatter of 0, a partial trace (unless
# --allow-partial).
# Usage: compare_ci_references.sh DOSATOR WORK
set -uo pipefail
dosator=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
ref=$here/../reference/ci
rm -rf "$work"
mkdir -p "$work"
fail=0
problem() {
  echo "compare_ci_references: $1" >&2
  fail=1
}
run() { # expected exit code, log name, arguments...
  local expected=$1 log=$work/$2.log
  shift 2
  "$dosator" compare "$@" > "$log" 2>&1
  local rc=$?
  [[ $rc -eq $expected ]] || { cat "$log"; problem "dosator compare $*: exit $rc, expected $expected"; }
}

run 0 self "$ref/run01_luding.h5" "$ref/run01_luding.h5" --report "$work/self"
grep -q "no scatter given" "$work/self.log" || problem "self: no 'no scatter given' line"
# Columns 4 (max_abs_difference) and 12 (final_difference) of every quantity: exactly 0.
awk -F, 'NR > 1 && ($4 != 0 || $12 != 0) { print "self: " $1 " differs: " $4 ", " $12; bad = 1 }
         END { exit bad }' "$work/self/summary.csv" || problem "self: a difference is not 0"
[[ $(wc -l < "$work/self/summary.csv") -eq 15 ]] || problem "self: summary.csv has not 14 quantities"

run 0 runs12 "$ref/run01_luding.h5" "$ref/run02_luding.h5" --report "$work/runs12" --scatter 0.1
/usr/bin/python3 - "$ref/run01_luding.h5" "$ref/run02_luding.h5" "$work/runs12/summary.csv" <<'PY' ||
import csv, sys
import h5py
a, b = (h5py.File(p, "r")["trace/mass"][-1] for p in sys.argv[1:3])
row = next(r for r in csv.DictReader(open(sys.argv[3])) if r["quantity"] == "mass")
got = float(row["final_difference"])
if abs(got - (a - b)) > 1e-12:
    sys.exit(f"runs12: final mass difference {got!r}, stored masses give {a - b!r}")
PY
  problem "runs12: final mass difference is not the stored one"
for f in self/README.md self/compare.png runs12/README.md runs12/compare.png; do
  [[ -s $work/$f ]] || problem "$f was not written"
done
grep -q '^\*\*Verdict:\*\* final mass: A - B = .*sigma.* the scatter' "$work/runs12/README.md" ||
  problem "runs12: README.md has no verdict against the scatter"
grep -q "note: other run attributes differ: .*machine_speed" "$work/runs12.log" ||
  problem "runs12: machine_speed not named as differing"

echo "not a trace" > "$work/text.h5"
run 2 not_trace "$work/text.h5" "$ref/run01_luding.h5" --report "$work/bad"
run 2 zero_scatter "$ref/run01_luding.h5" "$ref/run02_luding.h5" --scatter 0 --report "$work/bad"
# A partial trace (run 1 with partial = 1, written by h5py and sealed): refused, compared with --allow-partial.
/usr/bin/python3 - "$ref/run01_luding.h5" "$work/partial.h5" <<'PY' && "$dosator" seal "$work/partial.h5" > /dev/null ||
import sys
import h5py
with h5py.File(sys.argv[1], "r") as src, h5py.File(sys.argv[2], "w") as dst:
    for k, v in src.attrs.items():
        dst.attrs[k] = v
    dst.attrs["partial"] = 1.0
    src.copy("trace", dst)
PY
  problem "could not write a partial trace"
run 2 partial "$work/partial.h5" "$ref/run01_luding.h5" --report "$work/bad"
grep -q "partial.h5: a partial trace" "$work/partial.log" || problem "partial: the refusal does not name the file"
run 0 partial_allowed "$work/partial.h5" "$ref/run01_luding.h5" --allow-partial
[[ ! -e $work/bad ]] || problem "bad input wrote $work/bad"
[[ $fail -eq 0 ]] && echo "compare_ci_references: as expected"
exit $fail
