#!/usr/bin/env bash
# Sets racsim up on a Debian machine: installs the missing Debian packages
# (as root, or through sudo), configures and builds into build/.
#   scripts/bootstrap.sh            # then: build/racsim run
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake git pkg-config
  libeigen3-dev libyaml-cpp-dev libhdf5-dev libaec-dev zlib1g-dev hdf5-tools libboost-program-options-dev
  liburdfdom-headers-dev libtinyxml-dev liborocos-kdl-dev
  libgtest-dev libbenchmark-dev parallel
  slurm-wlm munge openssh-server rsync
  python3 python3-numpy python3-h5py python3-matplotlib python3-yaml
  python3-xarray python3-h5netcdf python3-pint python3-pandas python3-pytest
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
