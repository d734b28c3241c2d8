#!/usr/bin/env bash
# The main job (README.md): installs what is missing, builds, creates a reduced powder bed, dips the
# dosator once (Table 4 run 8's process: 2500 cph, d 3.4 mm, cl 2.5 mm, h 5 mm, z_e 0.6 mm, Luding model),
# and prints where the trace and its plot are. Reduced scale: the thesis' size distribution scaled by 2
# (3,700 particles instead of ~41,000), so that it runs in a few minutes on 2 cores.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/out/demo}
"$root/ci/install-deps.sh"
"$root/ci/build.sh" "$root/build" >/dev/null
mkdir -p "$out"
dosator="$root/build/engine/dosator"
"$dosator" bed "$root/engine/examples/demo_bed.toml" --out "$out/bed.h5"
"$dosator" dose "$root/engine/examples/demo_dose.toml" --bed "$out/bed.h5" --out "$out/trace.h5"
"$dosator" export "$out/trace.h5" --csv --out "$out/trace.csv" >/dev/null
"$dosator" plot "$out/trace.h5" --out "$out/trace.png" >/dev/null
echo "demo trace: $out/trace.h5 (CSV: $out/trace.csv)"
echo "demo plot:  $out/trace.png"
