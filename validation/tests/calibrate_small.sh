#!/usr/bin/env bash
# `dosator calibrate` end to end on the small study validation/calibration/ci_luding_bed.toml (5 beds of a few
# hundred particles + the confirmation bed): exit 0; the effects in effects.csv are the differences of the
# means of design.csv's responses (recomputed here independently); a second run reuses every point and writes
# the same report; a bad factor key is refused by name before anything runs.
set -euo pipefail
program=$1
work=$2
here=$(cd "$(dirname "$0")/.." && pwd)
study=$here/calibration/ci_luding_bed.toml
rm -rf "$work"
mkdir -p "$work"

"$program" calibrate "$study" --work "$work/w" --jobs 2 --threads 1 >"$work/first.log"
grep -q "report in $work/w/report/README.md" "$work/first.log"

/usr/bin/python3 - "$work/w/report" <<'PY'
import csv, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(f"{d}/design.csv")))
factorial = [r for r in rows if all(r[k] != "0" for k in r if k.endswith("_coded"))]
coded = [k for k in rows[0] if k.endswith("_coded")]
assert len(rows) == 5 and len(factorial) == 4, rows
def effect(cols):
    hi = [float(r["bulk_density"]) for r in factorial if eval("*".join(r[c] for c in cols)) > 0]
    lo = [float(r["bulk_density"]) for r in factorial if eval("*".join(r[c] for c in cols)) < 0]
    return sum(hi) / len(hi) - sum(lo) / len(lo)
expected = {"A": effect([coded[0]]), "B": effect([coded[1]]), "AB": effect(coded)}
got = {r["term"]: float(r["effect"]) for r in csv.DictReader(open(f"{d}/effects.csv"))}
assert set(got) == set(expected), got
for t in expected:
    assert abs(got[t] - expected[t]) <= 1e-9 * max(1.0, abs(expected[t])), (t, got[t], expected[t])
readme = open(f"{d}/README.md").read()
assert "full factorial 2^2 + 1 centre" in readme and "confirmation run" in readme, readme
print("effects recomputed from design.csv:", expected)
PY

cp "$work/w/report/README.md" "$work/first_README.md"
"$program" calibrate "$study" --work "$work/w" --jobs 2 --threads 1 >"$work/second.log"
test "$(grep -c '^  reusing ' "$work/second.log")" -eq 6   # the design's 5 beds and the confirmation bed
grep -q "reusing $work/w/points/confirm/bed.h5" "$work/second.log"
cmp "$work/first_README.md" "$work/w/report/README.md"

sed 's/key = "luding.f0"/key = "luding.pull_off"/' "$study" >"$work/bad.toml"
sed -i "s|bed = \"../runs/ci/bed_luding_h5.toml\"|bed = \"$here/runs/ci/bed_luding_h5.toml\"|" "$work/bad.toml"
set +e
"$program" calibrate "$work/bad.toml" --work "$work/bad" >"$work/bad.log" 2>&1
rc=$?
set -e
test $rc -eq 2
grep -q "pull_off" "$work/bad.log"
grep -q "bad.toml" "$work/bad.log"
test ! -e "$work/bad/points"
echo "calibrate_small: ok"
