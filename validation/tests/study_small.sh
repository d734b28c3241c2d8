#!/usr/bin/env bash
# `dosator study` end to end on validation/studies/ci_gap (3 doses of ci run 1 on one shared bed): exit 0;
# summary.csv ascending in x; the point at the suite's own gap (0.6 mm) is the ci gate's reference run 1
# bitwise (the same bed and run: an independent value; the study's snapshot at the end of dipping changes no
# bit); each point's plug slice is drawn; a second run reuses everything; a key the run configuration does
# not know is refused by name before anything runs.
set -euo pipefail
program=$1
work=$2
here=$(cd "$(dirname "$0")/.." && pwd)
study=$here/studies/ci_gap/study.toml
rm -rf "$work"
mkdir -p "$work"

"$program" study "$study" --work "$work/w" --jobs 2 --threads 1 >"$work/first.log"
/usr/bin/python3 - "$work/w" "$here/reference/ci/run01_luding.h5" <<'PY'
import csv, sys
import h5py, numpy as np
w, ref = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(f"{w}/report/summary.csv")))
xs = [float(r["x"]) for r in rows]
assert xs == sorted(xs) and len(xs) == 3, xs
with h5py.File(f"{w}/traces/x_6e-04.h5", "r") as a, h5py.File(ref, "r") as b:
    for name in ("mass", "z", "pressure", "rho_rel"):
        assert np.array_equal(a["trace"][name][()], b["trace"][name][()]), name
mass = [float(r["final_mass_mg"]) for r in rows]
with h5py.File(ref, "r") as b:
    assert abs(mass[1] - b["trace"]["mass"][-1] * 1e6) < 1e-6, (mass[1], b["trace"]["mass"][-1])
print("study_small: the 0.6 mm point is the reference run 1 bitwise; final masses", mass)
PY
test -s "$work/w/report/study.png"
for x in 4e-04 6e-04 0.001; do
  test -s "$work/w/report/slice_x_$x.png"
  grep -q '^all,0\.[0-9]' "$work/w/report/slice_x_$x.csv"
done
grep -q "This engine:" "$work/w/report/README.md"
# The README names the configuration files from the repository's root where the report lies in the
# checkout that holds them (a committed report must not name this machine's folders).
root=$(cd "$here/.." && pwd)
names='run01_luding.toml` on `' # a build outside the checkout: the full paths
case "$(cd "$work" && pwd)/" in
"$root"/*) [ -e "$root/.git" ] && names='Base run `validation/runs/ci/run01_luding.toml` on `validation/runs/ci/bed_luding_h5.toml`' ;;
esac
grep -qF "$names" "$work/w/report/README.md" || {
  echo "study_small: the README does not name the base run as: $names" >&2
  grep "Base run" "$work/w/report/README.md" >&2
  exit 1
}

"$program" study "$study" --work "$work/w" --jobs 2 --threads 1 >"$work/second.log"
test "$(grep -c '^  reusing ' "$work/second.log")" -eq 4   # the bed and the three traces

sed -e 's/keys = \["process.gap"\]/keys = ["process.gap_width"]/' \
    -e "s|\"../../runs/ci/|\"$here/runs/ci/|g" "$study" >"$work/bad.toml"
set +e
"$program" study "$work/bad.toml" --work "$work/bad" >"$work/bad.log" 2>&1
rc=$?
set -e
test $rc -eq 2
grep -q "process.gap_width" "$work/bad.log"
test ! -e "$work/bad/traces"
echo "study_small: ok"
