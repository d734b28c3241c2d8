#!/usr/bin/env bash
# Installs the Debian packages dosator needs; does nothing when they are all present.
set -euo pipefail
packages=(build-essential cmake pkg-config
          libeigen3-dev libgsl-dev libsundials-dev libgtest-dev libbenchmark-dev libhdf5-dev
          libtomlplusplus-dev libcli11-dev libxxhash-dev
          hdf5-tools   # h5dump, h5diff: the fault script bed_kill_resume compares beds with them
          python3-numpy python3-h5py python3-matplotlib
          cppcheck clang-tidy ccache
          liggghts)   # the peer label: LIGGGHTS 3.8.0 (and Open MPI) runs our decks (docs/liggghts.md)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "ci/install-deps.sh: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
