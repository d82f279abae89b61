#!/usr/bin/env bash
# Sets racsim up on a Debian machine: installs the missing Debian packages (as root, or
# through sudo), configures and builds into build/.
#   scripts/bootstrap.sh            # what a run needs; builds build/racsim alone (then: build/racsim run)
#   scripts/bootstrap.sh --python   # and the Python package's and the plotting scripts' modules, h5dump
#   scripts/bootstrap.sh --tests    # and everything the tests need; builds every target
#                                   # (then: ctest --test-dir build --output-on-failure -j2)
set -euo pipefail
cd "$(dirname "$0")/.."

# The compiler, CMake and the libraries racsim is built from (a run needs nothing else).
run_packages=(
  build-essential cmake git pkg-config
  libeigen3-dev libyaml-cpp-dev libhdf5-dev libaec-dev zlib1g-dev libboost-program-options-dev
  liburdfdom-headers-dev libtinyxml-dev nlohmann-json3-dev
)
# The Python package (python/racsim), the plotting scripts, and h5dump to look into a file.
python_packages=(
  hdf5-tools python3 python3-numpy python3-h5py python3-matplotlib python3-yaml
  python3-xarray python3-h5netcdf python3-pint python3-pandas
)
# The tests: GoogleTest, Google Benchmark, KDL (an independent serial arm), pytest, GNU parallel, a single-node Slurm with munge and sshd (the cluster tests), lintian and help2man
# (the .deb packages and their man page), venv, setuptools and wheel (pip install ./python in a
# venv), UDUNITS-2 (every unit string checked against pint).
test_packages=(
  libgtest-dev libbenchmark-dev liborocos-kdl-dev python3-pytest parallel
  slurm-wlm munge openssh-server rsync lintian help2man
  python3-venv python3-setuptools python3-wheel udunits-bin
)

packages=("${run_packages[@]}")
tests=OFF
for arg in "$@"; do
  case $arg in
    --python) packages+=("${python_packages[@]}") ;;
    --tests) packages+=("${python_packages[@]}" "${test_packages[@]}"); tests=ON ;;
    -h|--help) sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bootstrap: unknown option $arg (--python, --tests)" >&2; exit 2 ;;
  esac
done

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

# The tests and the benchmarks only with --tests; the build folder keeps the choice until the next
# bootstrap.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DRACSIM_BUILD_TESTS=$tests -DRACSIM_BUILD_BENCH=$tests >/dev/null
if [ $tests = ON ]; then
  cmake --build build -j"$(nproc)"
else
  cmake --build build -j"$(nproc)" --target racsim
fi
