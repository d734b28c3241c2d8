#!/usr/bin/env bash
# The main job (README.md): installs what is missing, builds, runs the demo and prints where its
# trace and plot are. Until the dosator process lands (issue 4) the demo is a single Luding contact:
# a 160 um lactose particle hitting the dosator floor at 0.8 m/s with the thesis' Table 3 parameters.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/demo}
"$root/ci/install-deps.sh"
"$root/ci/build.sh" "$root/build" >/dev/null
mkdir -p "$out"
"$root/build/engine/dosator" contact "$root/engine/examples/luding_wall_impact.toml" --out "$out/luding_wall_impact.csv"
/usr/bin/python3 "$root/engine/scripts/plot_contact.py" "$out/luding_wall_impact.csv" --out "$out/luding_wall_impact.png" \
  --title "Luding particle-wall impact, Table 3 parameters"
echo "demo trace: $out/luding_wall_impact.csv"
echo "demo plot:  $out/luding_wall_impact.png"
