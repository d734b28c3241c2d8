#!/usr/bin/env bash
# Side by side with LIGGGHTS (the code the thesis ran) on the same bed: particle-steps per second of
# `dosator step` (1 and 2 OpenMP threads) and of LIGGGHTS 3.8.0 (1 and 2 MPI processes), runs interleaved.
#
#   bench/compare_liggghts.sh [--reps R] [--steps N] [--models "luding hertz"] [--work DIR]
#                             [--luding-bed BED.h5] [--hertz-bed BED.h5]
#
# Needs build/engine/dosator (ci/build.sh) and the Debian packages liggghts and openmpi-bin; installs nothing.
# Beds: --luding-bed / --hertz-bed (or LUDING_BED / HERTZ_BED), else WORK/bed_<model>.h5, built when missing
# from validation/runs/full/bed_<model>_h5_box4p5.toml in a 6 x 6 mm box (the thesis-scale h = 5 mm bed of
# 42,124 Luding particles, = the full suite's bed_luding_h5_box6 of runs 7 and 8 that every comparison in bench/RESULTS.md used: about 20 minutes each on 2 cores).
#
# Both codes start from the same state: the bed is exported as a LIGGGHTS data file and imported back, so
# dosator steps exactly the positions, radii and velocities LIGGGHTS reads, without contact history (a data
# file has none). Parameters: the [luding] / [hertz] table of that TOML, given to both codes (LIGGGHTS takes
# k2max, kc as ratios to k1 and mu_d as a ratio to mu_s: NOTES.md items 3-4). LIGGGHTS-PUBLIC has no
# constant Bond-number cohesion (Eq. 15), so the Hertz comparison runs both codes with bond_number = 0.
# Run it on a quiet machine (check `uptime`). Results: a table of medians on stdout, every run in
# WORK/results.csv, the LIGGGHTS inputs and all logs in WORK/<model>/.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
reps=5
steps=2000
models="luding hertz"
work=$root/out/bench-liggghts
luding_bed=${LUDING_BED:-}
hertz_bed=${HERTZ_BED:-}
dosator=${DOSATOR:-$root/build/engine/dosator}

usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"; }
while [[ $# -gt 0 ]]; do
  case $1 in
    --reps) reps=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --models) models=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --luding-bed) luding_bed=$2; shift 2 ;;
    --hertz-bed) hertz_bed=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) echo "compare_liggghts: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ $reps =~ ^[1-9][0-9]*$ ]] || { echo "compare_liggghts: --reps must be a positive integer" >&2; exit 2; }
[[ $steps =~ ^[1-9][0-9]*$ ]] || { echo "compare_liggghts: --steps must be a positive integer" >&2; exit 2; }
for m in $models; do
  [[ $m == luding || $m == hertz ]] || { echo "compare_liggghts: unknown model '$m' (luding, hertz)" >&2; exit 2; }
done

missing=""
command -v liggghts > /dev/null || missing="$missing liggghts"
command -v mpirun > /dev/null || missing="$missing mpirun"
if [[ -n $missing ]]; then
  echo "compare_liggghts: not found:$missing. Install them with: apt-get install liggghts openmpi-bin" >&2
  exit 1
fi
[[ -x $dosator ]] || { echo "compare_liggghts: $dosator not found: run ci/build.sh first" >&2; exit 1; }
mpi_flags=(--oversubscribe)
[[ $(id -u) -eq 0 ]] && mpi_flags+=(--allow-run-as-root)
# dosator picks its own OpenMP waiting (a short spin, engine/app/main.cpp); LIGGGHTS runs MPI only.

mkdir -p "$work"
work=$(cd "$work" && pwd)
csv=$work/results.csv
echo "model,code,parallel,rep,particles,steps,seconds,particle_steps_per_s,pp_before,pw_before,pp_after,pw_after" > "$csv"
echo "# $(date -u) | $(lscpu | grep 'Model name' | sed 's/  */ /g') | $(nproc) cores | git $(git -C "$root" rev-parse --short HEAD 2> /dev/null || echo '?') | load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# $( (liggghts -log none < /dev/null 2>&1 || true) | grep -m1 -o 'LIGGGHTS-PUBLIC [0-9.]*' || echo LIGGGHTS) | $("$dosator" --version) | $reps reps x $steps steps"

# `key = number` lines of table [name] in a TOML file (the flat tables of validation/runs/*.toml).
toml_table() {
  awk -v t="[$2]" '/^\[/ { on = ($1 == t); next } on && /^[a-z_0-9]+ *= *[-+0-9.eE]+ *(#.*)?$/ { sub(/#.*/, ""); gsub(/ /, ""); print }' "$1"
}
value() { awk -F= -v k="$2" '$1 == k { print $2 }' <<< "$1"; }
calc() { awk "BEGIN { printf \"%.15g\", $1 }"; }
median() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) print "nan"; else if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

# The LIGGGHTS input: reads ${data}, skin ${skin}, runs ${steps} timed steps between two contact counts.
write_input() { # model table file
  local model=$1 table=$2 file=$3
  g() { value "$table" "$1"; }
  {
    cat << 'EOF'
# Written by bench/compare_liggghts.sh. liggghts -var data BED.data -var skin SKIN -var steps N -in THIS
units           si
atom_style      granular
atom_modify     map array
boundary        p p f
newton          off
communicate     single vel yes
processors      * * 1
read_data       ${data}
neighbor        ${skin} bin
neigh_modify    delay 0
EOF
    if [[ $model == luding ]]; then
      cat << EOF
# Luding (thesis Table 3; NOTES.md "The peer on this machine", errata 3-4): k2max, kc as ratios to k1,
# mu_d as a ratio to mu_s (FluidViscosity), f_gamma (FrictionViscosity), f_k (coeffFrictionStiffness).
fix m1 all property/global LoadingStiffness peratomtypepair 1 $(g k1)
fix m2 all property/global UnloadingStiffness peratomtypepair 1 $(calc "$(g k2max) / $(g k1)")
fix m3 all property/global coefficientAdhesionStiffness peratomtypepair 1 $(calc "$(g kc) / $(g k1)")
fix m4 all property/global coefficientPlasticityDepth peratomtypepair 1 $(g phi_f)
fix m5 all property/global pullOffForce peratomtypepair 1 $(g f0)
fix m6 all property/global coefficientRestitution peratomtypepair 1 $(g restitution)
fix m7 all property/global coefficientFriction peratomtypepair 1 $(g mu_s)
fix m8 all property/global FluidViscosity peratomtypepair 1 $(calc "$(g mu_d) / $(g mu_s)")
fix m9 all property/global FrictionViscosity peratomtypepair 1 $(g f_gamma)
fix m10 all property/global coeffFrictionStiffness peratomtypepair 1 $(g f_k)
pair_style      gran model luding tangential tan_luding
pair_coeff      * *
fix floor all wall/gran model luding tangential tan_luding primitive type 1 zplane 0.0
EOF
    else
      cat << EOF
# Hertz (thesis Table 2) without cohesion: LIGGGHTS-PUBLIC has no constant Bond-number cohesion (Eq. 15).
fix m1 all property/global youngsModulus peratomtype $(g youngs_modulus)
fix m2 all property/global poissonsRatio peratomtype $(g poisson_ratio)
fix m3 all property/global coefficientRestitution peratomtypepair 1 $(g restitution)
fix m4 all property/global coefficientFriction peratomtypepair 1 $(g friction)
pair_style      gran model hertz tangential history
pair_coeff      * *
fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0
EOF
    fi
    cat << 'EOF'
fix grav all gravity 9.81 vector 0.0 0.0 -1.0
fix integr all nve/sphere
timestep 1e-7
# Contacts: pairs (contact/atom counts each pair at both atoms) and particles touching the floor (z < r).
compute cpa all contact/atom
compute npp all reduce sum c_cpa
compute rad all property/atom radius
variable onfloor atom "z < c_rad"
compute nwall all reduce sum v_onfloor
variable pp equal c_npp/2
variable pw equal c_nwall
thermo_style custom step atoms c_npp c_nwall
run 0
print "compare: contacts before: ${pp} particle-particle, ${pw} particle-wall"
thermo_style custom step atoms
thermo ${steps}
run ${steps}
thermo_style custom step atoms c_npp c_nwall
run 0
print "compare: contacts after: ${pp} particle-particle, ${pw} particle-wall"
EOF
  } > "$file"
}

# One run; prints "particles seconds rate pp_before pw_before pp_after pw_after".
run_liggghts() { # dir np steps log
  local dir=$1 np=$2 n=$3 log=$4 skin
  skin=$(cat "$dir/skin")
  local cmd=(liggghts -echo none -log none -var data bed.data -var skin "$skin" -var steps "$n" -in in.liggghts)
  [[ $np -gt 1 ]] && cmd=(mpirun -np "$np" "${mpi_flags[@]}" "${cmd[@]}")
  if ! (cd "$dir" && "${cmd[@]}") > "$log" 2>&1; then
    echo "compare_liggghts: LIGGGHTS failed (np = $np); the end of $log:" >&2
    tail -20 "$log" >&2
    exit 1
  fi
  awk -v n="$n" '
    /^Loop time of / && $9 == n { secs = $4; atoms = $12 }
    /^compare: contacts before:/ { ppb = $4; pwb = $6 }
    /^compare: contacts after:/ { ppa = $4; pwa = $6 }
    END { if (secs == "") exit 1; printf "%s %s %.6g %s %s %s %s\n", atoms, secs, (secs > 0 ? atoms * n / secs : 0), ppb, pwb, ppa, pwa }' "$log" \
    || { echo "compare_liggghts: no 'Loop time ... for $n steps' line in $log" >&2; exit 1; }
}

run_dosator() { # dir model threads steps log sets...
  local dir=$1 model=$2 threads=$3 n=$4 log=$5
  shift 5
  if ! "$dosator" step "$dir/start.h5" --model "$model" --steps "$n" --threads "$threads" "$@" > "$log" 2>&1; then
    echo "compare_liggghts: dosator step failed; the end of $log:" >&2
    tail -20 "$log" >&2
    exit 1
  fi
  awk '
    /^step: / { atoms = $2 }
    /^contacts before:/ { ppb = $3; pwb = $5 }
    /^contacts after:/ { ppa = $3; pwa = $5 }
    /^stepping time:/ { secs = $3 }
    /^particle-steps\/s:/ { rate = $2 }
    END { if (rate == "") exit 1; printf "%s %s %s %s %s %s %s\n", atoms, secs, rate, ppb, pwb, ppa, pwa }' "$log" \
    || { echo "compare_liggghts: no 'particle-steps/s:' line in $log" >&2; exit 1; }
}

# Relative difference of two counts above 1 %?
differs() { awk -v a="$1" -v b="$2" 'BEGIN { m = (a > b ? a : b); exit !(m > 0 && (a - b < 0 ? b - a : a - b) > 0.01 * m) }'; }

declare -A table
for m in $models; do
  dir=$work/$m
  mkdir -p "$dir"
  bed=$luding_bed
  [[ $m == hertz ]] && bed=$hertz_bed
  toml=$root/validation/runs/full/bed_${m}_h5_box4p5.toml
  if [[ -z $bed ]]; then
    bed=$work/bed_$m.h5
    if [[ ! -f $bed ]]; then
      echo "== $m: building the bed $bed from $toml (about 20 minutes on 2 cores)"
      "$dosator" bed "$toml" --out "$bed" --quiet --set box.size_x=6e-3 --set box.size_y=6e-3
    fi
  fi
  [[ -f $bed ]] || { echo "compare_liggghts: bed '$bed' not found" >&2; exit 1; }
  params=$(toml_table "$toml" "$m")
  [[ -n $params ]] || { echo "compare_liggghts: no [$m] table in $toml" >&2; exit 1; }
  sets=()
  while IFS= read -r kv; do
    [[ $m == hertz && $kv == bond_number=* ]] || sets+=(--set "$m.$kv")
  done <<< "$params"
  [[ $m == hertz ]] && sets+=(--set hertz.bond_number=0)

  echo "== $m: bed $bed"
  "$dosator" export-liggghts "$bed" --out "$dir/bed.data" > "$dir/export.log"
  "$dosator" import-liggghts "$dir/bed.data" --out "$dir/start.h5" --quiet
  write_input "$m" "$params" "$dir/in.liggghts"

  # The same contacts in both codes at step 0? (LIGGGHTS gets the neighbour skin dosator uses.)
  r=$(run_dosator "$dir" "$m" 1 0 "$dir/check-dosator.log" "${sets[@]}")
  read -r n_d _ _ pp_d pw_d _ _ <<< "$r"
  sed -n 's/^step: .*neighbour skin \([^ ]*\) m$/\1/p' "$dir/check-dosator.log" > "$dir/skin"
  [[ -s $dir/skin ]] || { echo "compare_liggghts: no neighbour skin in $dir/check-dosator.log" >&2; exit 1; }
  echo "   LIGGGHTS input: $dir/in.liggghts (data $dir/bed.data, skin $(cat "$dir/skin") m)"
  echo "   dosator: $dosator step $dir/start.h5 --model $m --steps $steps --threads T ${sets[*]}"
  r=$(run_liggghts "$dir" 1 0 "$dir/check-liggghts.log")
  read -r n_l _ _ pp_l pw_l _ _ <<< "$r"
  echo "   contacts at step 0: LIGGGHTS $pp_l particle-particle + $pw_l particle-wall ($n_l atoms);" \
       "dosator $pp_d + $pw_d ($n_d particles)"
  if grep -q "not located in any whitelist" "$dir/check-liggghts.log"; then
    echo "   note: this LIGGGHTS build runs the $m contact model unoptimised (not in its contact-model whitelist;" \
         "its warning says up to 20 % slower)"
  fi
  if differs "$pp_l" "$pp_d" || differs "$pw_l" "$pw_d" || [[ $n_l != "$n_d" ]]; then
    echo "   !!!!!!!! WARNING: the codes see different beds (more than 1 % apart): the comparison is not like for like !!!!!!!!"
  fi

  for rep in $(seq 1 "$reps"); do
    for variant in liggghts:1 liggghts:2 dosator:1 dosator:2; do
      code=${variant%:*}
      par=${variant#*:}
      log=$dir/$code-$par-rep$rep.log
      if [[ $code == liggghts ]]; then
        r=$(run_liggghts "$dir" "$par" "$steps" "$log")
      else
        r=$(run_dosator "$dir" "$m" "$par" "$steps" "$log" "${sets[@]}")
      fi
      read -r n secs rate ppb pwb ppa pwa <<< "$r"
      echo "$m,$code,$par,$rep,$n,$steps,$secs,$rate,$ppb,$pwb,$ppa,$pwa" >> "$csv"
      printf "   rep %d %-8s %s: %.4g particle-steps/s (contacts after %s + %s)\n" "$rep" "$code" \
        "$([[ $code == liggghts ]] && echo "np=$par" || echo "$par thr")" "$rate" "$ppa" "$pwa"
      table[$m,$code,$par]="${table[$m,$code,$par]:-} $rate"
    done
  done
done

echo
echo "Median particle-steps/s ($reps reps x $steps steps; raw numbers: $csv)"
printf "%-7s %13s %13s %13s %13s %12s %12s %12s\n" model liggghts-1p liggghts-2p dosator-1t dosator-2t \
  "d1t/l1p" "d2t/d1t" "d2t/l2p"
for m in $models; do
  l1=$(tr ' ' '\n' <<< "${table[$m,liggghts,1]}" | grep . | median)
  l2=$(tr ' ' '\n' <<< "${table[$m,liggghts,2]}" | grep . | median)
  d1=$(tr ' ' '\n' <<< "${table[$m,dosator,1]}" | grep . | median)
  d2=$(tr ' ' '\n' <<< "${table[$m,dosator,2]}" | grep . | median)
  awk -v m="$m" -v l1="$l1" -v l2="$l2" -v d1="$d1" -v d2="$d2" 'BEGIN {
    printf "%-7s %13.4g %13.4g %13.4g %13.4g %12.3f %12.3f %12.3f\n", m, l1, l2, d1, d2, d1 / l1, d2 / d1, d2 / l2 }'
done
