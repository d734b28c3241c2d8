#!/usr/bin/env bash
# An exported deck of the ci run 1 geometry (validation/runs/ci/run01_luding.toml) on a tiny bed is accepted
# by LIGGGHTS, runs 2000 steps on one MPI process through its run.sh, and its output imports as a trace that
# `dosator export` reads; what LIGGGHTS cannot express and broken output are refused (exit 2).
# Usage: bash dose_deck.sh DOSATOR_PROGRAM SCRATCH_DIR (ctest label peer).
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=../faults/lib/tiny_inputs.bash
source "$here/../faults/lib/tiny_inputs.bash"
fault_script_start "$@"
root=$(cd "$here/../../.." && pwd)
run1=$root/validation/runs/ci/run01_luding.toml

for tool in liggghts mpirun; do
  command -v $tool > /dev/null || { echo "FAIL: $tool not found (apt-get install liggghts openmpi-bin)"; exit 1; }
done

# A 4 mm box holds the ci run 1 tube (outer diameter 2.5 mm); ~350 particles of 300/400 um, h = 1 mm.
write_tiny_bed bed.toml
"$program" bed bed.toml --out bed.h5 --threads 1 --quiet --set box.size_x=4e-3 --set box.size_y=4e-3 \
  || { echo "FAIL: the tiny bed"; exit 1; }

# z0 = 1.1 mm (0.1 mm above the bed): the tube is in the bed within the 2000 steps.
if ! "$program" export-liggghts-run "$run1" --bed bed.h5 --out deck --set process.start_height=1.1e-3 \
  > export.out 2> export.err; then
  cat export.out export.err
  echo "FAIL: export-liggghts-run"
  exit 1
fi
grep -q "tube meshes of 82 sides" export.out || fail "the polygon's sides are not printed: $(cat export.out)"
grep -q "note: Luding: limitForce off" export.err || fail "the differences are not said on stderr"
for f in in.dose bed.data inner_wall.stl outer_wall.stl rim.stl piston.stl run.sh run.toml run.info; do
  [[ -f deck/$f ]] || fail "deck/$f missing"
done

flags="--oversubscribe"
[[ $(id -u) -eq 0 ]] && flags="$flags --allow-run-as-root"
if ! DOSATOR_MPIRUN_FLAGS=$flags deck/run.sh -var steps 2000 -echo none > liggghts.out 2>&1; then
  tail -20 liggghts.out
  fail "LIGGGHTS refused or failed the deck"
fi
grep -q "ERROR" deck/log.liggghts && fail "LIGGGHTS logged an error: $(grep -m1 ERROR deck/log.liggghts)"

"$program" import-liggghts-trace deck --out trace.h5 > import.out 2>&1 || fail "import: $(cat import.out)"
grep -q "engine LIGGGHTS LIGGGHTS-PUBLIC 3.8.0 on 1 process" import.out || fail "engine attributes: $(cat import.out)"
"$program" export trace.h5 --csv --out trace.csv > /dev/null 2>&1 || fail "dosator export cannot read the trace"
# 1 + 2000 / 250 samples; the tube has reached the bed: particles in the chamber and a force on the rim.
rows=$(($(wc -l < trace.csv) - 1))
[[ $rows -eq 9 ]] || fail "$rows samples, expected 9"
awk -F, 'NR == 1 { for (k = 1; k <= NF; ++k) c[$k] = k } END {
  if (!($c["mass"] > 0 && $c["particles_in_chamber"] >= 1 && $c["rim_force_z"] != 0)) exit 1 }' trace.csv \
  || fail "the tube did not reach the bed: $(tail -1 trace.csv)"

# LIGGGHTS evaluates the deck's formulas as Eq. 26-27 (process/motion.hpp): the printed z and mesh velocity
# against the closed forms with run.info's constants (its output has 15 digits: 1e-12 of the scale).
awk -v info=deck/run.info 'BEGIN { while ((getline l < info) > 0) { split(l, w, " "); c[w[1]] = w[2] } }
  NR == 1 { for (k = 5; k <= NF; ++k) col[$k] = k - 4; next } /^#/ { next }
  { t = $col["t"]; a = c["omega"] * t + c["theta"]
    z = c["gap"] - c["v_hat"] / c["omega"] * (cos(a) - 1); v = c["v_hat"] * sin(a)
    if (t == 0) z = c["z0"]
    if ((z - $col["z"]) ^ 2 > (1e-12 * c["z0"]) ^ 2 || (v - $col["tube_velocity"]) ^ 2 > (1e-12 * c["v_hat"]) ^ 2) {
      print "t = " t ": z " $col["z"] " against " z ", v " $col["tube_velocity"] " against " v; bad = 1 } }
  END { exit bad }' deck/dose.txt || fail "LIGGGHTS' motion is not Eq. 26-27"

# A run that stopped early (no end line) is refused naming the file and line.
cp -r deck cut && sed -i '$d' cut/dose.txt
"$program" import-liggghts-trace cut --out cut.h5 > cut.out 2>&1
rc=$?
[[ $rc -eq 2 ]] || fail "truncated output: exit $rc, expected 2"
grep -q "cut/dose.txt:[0-9]*: truncated" cut.out || fail "truncated output message: $(cat cut.out)"
[[ -e cut.h5 ]] && fail "a trace was written from truncated output"

# Hertz with Bond-number cohesion has no LIGGGHTS counterpart: refused unless an approximation is picked.
hertz=$root/validation/runs/ci-hertz/run01_hertz.toml
"$program" export-liggghts-run "$hertz" --bed bed.h5 --out hertz > hertz.out 2>&1
rc=$?
[[ $rc -eq 2 ]] || fail "Hertz with cohesion: exit $rc, expected 2"
bond=$(sed -n 's/^bond_number = \([0-9.e+-]*\).*/\1/p' "$hertz" | head -1) # as the run file writes it
grep -qF "hertz.bond_number = $bond:" hertz.out || fail "the refusal does not name the key and value ($bond): $(cat hertz.out)"
"$program" export-liggghts-run "$hertz" --bed bed.h5 --out hertz --hertz-cohesion sjkr --quiet 2> /dev/null \
  || fail "--hertz-cohesion sjkr refused"
grep -q "cohesion sjkr" hertz/in.dose || fail "the sjkr deck has no SJKR model"
(cd hertz && liggghts -in in.dose -log log.liggghts -var steps 200 -echo none > run.out 2>&1) \
  || fail "LIGGGHTS refused the Hertz/SJKR deck: $(grep -m1 ERROR hertz/run.out)"

exit $((failures > 0))
