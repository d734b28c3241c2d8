#!/bin/sh
# Mutation proof: build the engine with a one-line sed-patched copy of the source tree and check that the
# verification gate catches it (tests that pass on the unpatched tree must fail). Scratch dirs under
# ${SCRATCH:-/tmp/dosator-mutation}. Usage: [JOBS=2] nice -n 10 verification/mutation_check.sh
set -u
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SCRATCH=${SCRATCH:-/tmp/dosator-mutation}
mkdir -p "$SCRATCH"
run_gate() { # $1 = source tree, $2 = build dir; prints the list of failing tests
  cmake -S "$1" -B "$2" -DCMAKE_BUILD_TYPE=Release -DDOSATOR_BUILD_BENCH=OFF >"$2.configure.log" 2>&1 || { echo "CONFIGURE-FAILED"; return; }
  cmake --build "$2" -j"${JOBS:-1}" --target verification_tests >"$2.build.log" 2>&1 || { echo "BUILD-FAILED"; return; }
  "$2/verification/verification_tests" 2>/dev/null | sed -n 's/^\[  FAILED  \] \(Cases[^ ,]*\|SlidingStudy[^ ,]*\).*/\1/p' | sort -u
}
mutate() { # $1 = name, $2 = file, $3 = sed expression
  src="$SCRATCH/$1-src"; rm -rf "$src"; mkdir -p "$src"
  (cd "$ROOT" && tar cf - --exclude=./build --exclude=./out --exclude=./.git .) | (cd "$src" && tar xf -)
  before=$(md5sum < "$src/$2"); sed -i "$3" "$src/$2"; after=$(md5sum < "$src/$2")
  [ "$before" = "$after" ] && { echo "$1: sed did not change $2"; return 1; }
  (cd "$src" && diff -u "$ROOT/$2" "$2" | grep '^[-+][^-+]' | head -4)
  run_gate "$src" "$SCRATCH/$1-build" > "$SCRATCH/$1.failed"
  new=$(comm -13 "$SCRATCH/baseline.failed" "$SCRATCH/$1.failed" | wc -l)
  echo "$1: $(wc -l < "$SCRATCH/$1.failed") failing tests, $new newly failing -> $( [ "$new" -gt 0 ] && echo CAUGHT || echo MISSED)"
  comm -13 "$SCRATCH/baseline.failed" "$SCRATCH/$1.failed" | head -8 | sed 's/^/    /'
  [ "$new" -gt 0 ]
}
run_gate "$ROOT" "$SCRATCH/baseline-build" > "$SCRATCH/baseline.failed"
echo "baseline: $(wc -l < "$SCRATCH/baseline.failed") failing tests"
rc=0
mutate damping_sign engine/include/dosator/contact/hertz.hpp \
  's/const T repulsive = spring - gamma_n \* normal_velocity;/const T repulsive = spring + gamma_n * normal_velocity;/' || rc=1
# (the Luding damping sign: second mutant of the same class)
mutate damping_sign_luding engine/include/dosator/contact/luding.hpp \
  's/const T fn = f - gamma_n \* normal_velocity + p.f0;/const T fn = f + gamma_n * normal_velocity + p.f0;/' || rc=1
# F_0 switched on one step late (history flag): an O(dt) error of the size of the crossing-phase noise, which
# delta_max, F_max, t_c, the f_n trace and the raw e all pass; the phase-corrected restitution catches it.
mutate cohesion_one_step_late engine/include/dosator/contact/hertz.hpp \
  's|ContactHistoryOf<T>\& /\*history\*/|ContactHistoryOf<T>\& history|;s|T f0 = -p.cohesion_coefficient \* r3;|T f0 = select(history.delta_max > 0.0, -p.cohesion_coefficient * r3, T(0.0)); history.delta_max = k.overlap;|' || rc=1
mutate no_tangential_torque engine/src/core/simulation.cpp \
  's/p.torque\[i\] -= p.radius\[i\] \* cross(wc.normal, c.tangential);/(void)0;/' || rc=1
mutate wall_r_eff_half engine/src/core/simulation.cpp \
  's/k.effective_radius = p.radius\[i\]; \/\/ R_wall/k.effective_radius = 0.5 * p.radius[i]; \/\/ R_wall/' || rc=1
# The cohesion range (hertz.cohesion_range): a wall asked for the bare radius misses the pull apart; the
# compaction's reach cut back to contact drops the pairs apart (the hertz_cohesion_range_* cases).
mutate range_wall_bare_radius engine/src/core/simulation.cpp \
  's/if (!wall.contact(static_cast<int>(s), p.position\[i\], reach, wc)) {/if (!wall.contact(static_cast<int>(s), p.position[i], p.radius[i], wc)) {/' || rc=1
mutate range_compaction_contact_only engine/src/core/simulation.cpp \
  's/const double reach = sum_r + range;$/const double reach = sum_r;/' || rc=1
exit $rc
