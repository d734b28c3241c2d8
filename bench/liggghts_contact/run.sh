#!/usr/bin/env bash
# One normal impact, run in dosator (`dosator contact`) and in LIGGGHTS-PUBLIC 3.8.0 side by side, for
# the Hertz and Luding cases of docs/conventions.md: restitution e and contact duration t_c of both codes.
#
#   bench/liggghts_contact/run.sh [--work DIR] [--cases REGEX]
#
# Needs the program (build/engine/dosator, or DOSATOR=...), the Debian package liggghts and python3;
# installs nothing. Not part of CI. Each case runs at dt and at dt/2 in both codes (the table reports dt;
# the dt/2 column says how much the result moved). WORK (default out/liggghts-contact) keeps per case the
# dosator case file (dosator-DT.toml), the LIGGGHTS command lines (liggghts-DT.cmd with the defaults,
# liggghts-alt-1e-9.cmd with the other limitForce setting; impact.in and luding.in / hertz.in of this
# folder), logs and traces. The tables (Markdown, see README.md) go to stdout.
# Parameters: a 160 um sphere of density 1539 kg/m^3; Luding k1 = 100, k2max = 800 N/m, phi_f = 0.05
# (thesis Table 3), Hertz E = 25 MPa, nu = 0.3 (Table 2); no gravity, no tangential motion. Particle
# cases: two equal spheres, the partner at rest and free (dosator partner_fixed = false).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
work=$root/out/liggghts-contact
filter=.
dosator=${DOSATOR:-$root/build/engine/dosator}

usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"; }
while [[ $# -gt 0 ]]; do
  case $1 in
    --work) work=$2; shift 2 ;;
    --cases) filter=$2; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) echo "liggghts_contact: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
command -v liggghts > /dev/null || { echo "liggghts_contact: liggghts not found (apt-get install liggghts)" >&2; exit 1; }
command -v python3 > /dev/null || { echo "liggghts_contact: python3 not found" >&2; exit 1; }
[[ -x $dosator ]] || { echo "liggghts_contact: $dosator not found: build the target dosator first" >&2; exit 1; }
mkdir -p "$work"
work=$(cd "$work" && pwd)
: > "$work/cases.txt"

radius=80e-6
density=1539
gap=2e-7 # initial surface gap [m]
k1=100
k2max=800
phi_f=0.05
youngs=25e6
poisson=0.3
dts=(1e-9 5e-10) # dt and dt/2 [s]

# name, model, partner, restitution, kc [N/m], f0 [N], impact speed [m/s], duration [s]
# Speeds: chi = delta_max / delta*_max about 0.5 and 2 (delta*_max = 9.1 um at a wall, 4.6 um between
# two spheres); the measured chi is in the table. Durations cover the slowest separation.
cases=$(
  cat << 'EOF'
hertz-wall-e0.5             hertz  wall     0.5 0  0     0.5 4e-5
hertz-wall-e0.9             hertz  wall     0.9 0  0     0.5 4e-5
hertz-particle-e0.5         hertz  particle 0.5 0  0     0.5 4e-5
hertz-particle-e0.9         hertz  particle 0.9 0  0     0.5 4e-5
luding-wall-e0.5-low        luding wall     0.5 0  0     1.0 2e-4
luding-wall-e0.5-high       luding wall     0.5 0  0     6.0 2e-4
luding-wall-e0.8-low        luding wall     0.8 0  0     1.0 2e-4
luding-wall-e0.8-high       luding wall     0.8 0  0     6.0 2e-4
luding-particle-e0.5-low    luding particle 0.5 0  0     0.7 2e-4
luding-particle-e0.5-high   luding particle 0.5 0  0     4.2 2e-4
luding-particle-e0.8-low    luding particle 0.8 0  0     0.7 2e-4
luding-particle-e0.8-high   luding particle 0.8 0  0     4.2 2e-4
luding-wall-kc10-low        luding wall     0.8 10 0     1.0 2e-4
luding-wall-kc-low          luding wall     0.8 33 0     1.0 2e-4
luding-wall-kc-high         luding wall     0.8 33 0     6.0 2e-4
luding-particle-kc10-low    luding particle 0.8 10 0     0.7 2e-4
luding-particle-kc-low      luding particle 0.8 33 0     0.7 2e-4
luding-particle-kc-high     luding particle 0.8 33 0     4.2 2e-4
luding-wall-f0-low          luding wall     0.8 0  -1e-5 1.0 2e-4
luding-wall-f0-high         luding wall     0.8 0  -1e-5 6.0 2e-4
luding-particle-f0-low      luding particle 0.8 0  -1e-5 0.7 2e-4
luding-particle-f0-high     luding particle 0.8 0  -1e-5 4.2 2e-4
EOF
)

# The dosator case file (docs/contact-runner.md).
write_toml() { # model partner e kc f0 speed duration dt file
  local model=$1 partner=$2 e=$3 kc=$4 f0=$5 speed=$6 duration=$7 dt=$8
  {
    echo "# Written by bench/liggghts_contact/run.sh"
    echo "model = \"$model\""
    echo "partner = \"$partner\""
    [[ $partner == particle ]] && echo "partner_fixed = false"
    echo "radius = $radius"
    echo "density = $density"
    echo "vz = -$speed"
    echo "gap = $gap"
    echo "gravity = 0.0"
    echo "dt = $dt"
    echo "duration = $duration"
    echo "output_every = 1"
    echo
    if [[ $model == luding ]]; then
      echo "[luding]"
      echo "k1 = $k1"
      echo "k2max = $k2max"
      echo "kc = $kc"
      echo "phi_f = $phi_f"
      echo "f0 = $f0"
      echo "restitution = $e"
      echo "mu_s = 0.8"
      echo "mu_d = 0.3"
      echo "f_k = 0.8"
      echo "f_gamma = 0.2"
    else
      echo "[hertz]"
      echo "youngs_modulus = $youngs"
      echo "poisson_ratio = $poisson"
      echo "restitution = $e"
      echo "friction = 0.5"
      echo "bond_number = 0.0"
    fi
  } > "$9"
}

# The LIGGGHTS command line (impact.in + the materials file of the model); OPTIONS = model settings.
liggghts_cmd() { # model partner e kc f0 speed dt steps trace options
  local model=$1 partner=$2 e=$3 kc=$4 f0=$5 speed=$6 dt=$7 steps=$8 trace=$9 options=${10}
  local wall=0
  [[ $partner == wall ]] && wall=1
  local cmd=(liggghts -echo none -log none -in "$here/impact.in" -var materials "$here/$model.in"
    -var wall "$wall" -var radius "$radius" -var density "$density" -var gap "$gap" -var vz "-$speed"
    -var dt "$dt" -var steps "$steps" -var trace "$trace" -var e "$e")
  [[ -n $options ]] && cmd+=(-var options "$options")
  if [[ $model == luding ]]; then
    cmd+=(-var k1 "$k1" -var k2ratio "$(awk "BEGIN { print $k2max / $k1 }")"
      -var kcratio "$(awk "BEGIN { printf \"%.15g\", $kc / $k1 }")" -var phif "$phi_f" -var f0 "$f0")
  else
    cmd+=(-var youngs "$youngs" -var poisson "$poisson")
  fi
  printf '%q ' "${cmd[@]}"
}

# One LIGGGHTS run into DIR/liggghts[-alt]-DT.{cmd,log,txt}; checks that no sphere left the box.
run_liggghts() { # dir tag name model partner e kc f0 speed dt steps options
  local dir=$1 tag=$2 name=$3 partner=$5 dt=${10} steps=${11}
  local base=$dir/liggghts$tag-$dt
  liggghts_cmd "$4" "$partner" "$6" "$7" "$8" "$9" "$dt" "$steps" "$base.txt" "${12}" > "$base.cmd"
  (cd "$dir" && bash "$base.cmd" > "$base.log" 2>&1) \
    || { echo "liggghts_contact: LIGGGHTS failed on $name (dt $dt): see $base.log" >&2; exit 1; }
  local atoms=2
  [[ $partner == wall ]] && atoms=1
  grep -q "for $steps steps with $atoms atoms" "$base.log" \
    || { echo "liggghts_contact: LIGGGHTS lost a sphere on $name (dt $dt): see $base.log" >&2; exit 1; }
}

echo "Run: $(date -u) | $(lscpu | grep 'Model name' | sed 's/  */ /g') | git $(git -C "$root" rev-parse --short HEAD 2> /dev/null || echo '?')" \
  "| $("$dosator" --version) | $( (liggghts -log none < /dev/null 2>&1 || true) | grep -m1 -o 'LIGGGHTS-PUBLIC [0-9.]*' || echo LIGGGHTS)"
while read -r name model partner e kc f0 speed duration; do
  [[ $name =~ $filter ]] || continue
  dir=$work/$name
  mkdir -p "$dir"
  # The other limitForce setting of LIGGGHTS (its default: Luding clamps, Hertz does not), at dt only.
  alt="limitForce on"
  [[ $model == luding ]] && alt="limitForce off"
  for dt in "${dts[@]}"; do
    steps=$(awk "BEGIN { printf \"%d\", $duration / $dt + 0.5 }")
    write_toml "$model" "$partner" "$e" "$kc" "$f0" "$speed" "$duration" "$dt" "$dir/dosator-$dt.toml"
    "$dosator" contact "$dir/dosator-$dt.toml" --out "$dir/dosator-$dt.csv" --quiet > "$dir/dosator-$dt.log" 2>&1 \
      || { echo "liggghts_contact: dosator failed on $name (dt $dt): see $dir/dosator-$dt.log" >&2; exit 1; }
    run_liggghts "$dir" "" "$name" "$model" "$partner" "$e" "$kc" "$f0" "$speed" "$dt" "$steps" ""
    if [[ $dt == "${dts[0]}" ]]; then
      run_liggghts "$dir" -alt "$name" "$model" "$partner" "$e" "$kc" "$f0" "$speed" "$dt" "$steps" "$alt"
    fi
  done
  echo "$name $model $partner $e $kc $f0 $speed" >> "$work/cases.txt"
done <<< "$cases"
python3 "$here/analyse.py" "$work" --radius "$radius" --k1 "$k1" --k2max "$k2max" --phi-f "$phi_f" --dts "${dts[@]}"
