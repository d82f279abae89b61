#!/usr/bin/env bash
# cmake --install puts the executable, the library, its headers, the CMake package, the
# scenarios and the docs under a prefix; a project of someone else's builds against it
# with find_package(racsim) and simulates the same numbers as `racsim run`; cpack makes a
# .deb whose files, unpacked into a temporary root, run the default scenario.
#   usage: install_and_package.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
cmake --install "$build" --prefix "$prefix" > /dev/null
for f in bin/racsim lib/libracsim.a include/racsim/sim/simulation.h include/racsim/io/scenario_yaml.h \
         lib/cmake/racsim/racsimConfig.cmake lib/cmake/racsim/racsimConfigVersion.cmake \
         lib/cmake/racsim/racsimTargets.cmake share/racsim/scenarios/thesis/ch3_slotine_single_zero.yaml \
         share/racsim/scenarios/serial/puma560.urdf share/doc/racsim/README.md share/doc/racsim/LICENSE \
         share/doc/racsim/reliability.md share/racsim/scripts/plot_run.py lib/python3/dist-packages/racsim/__init__.py; do
  [ -e "$prefix/$f" ] || { echo "not installed: $f"; exit 1; }
done
S=$prefix/share/racsim/scenarios/thesis/ch3_slotine_single_zero.yaml
# The installed executable runs an installed scenario; its max |e| per joint, 17 digits.
"$prefix/bin/racsim" run "$S" --set duration=1 --json -o "$tmp/run.h5" |
  /usr/bin/python3 -c 'import json,sys; [print("%.17g" % x) for x in json.load(sys.stdin)["max_abs_e"]]' > "$tmp/cli.txt"
# The installed Python package, imported from the prefix (not the source tree), runs the installed
# racsim beside it (not $RACSIM, not PATH) on the default scenario: the same max |e| as the CLI's.
(cd "$tmp" && env -u RACSIM PATH=/usr/bin:/bin PYTHONPATH="$prefix/lib/python3/dist-packages" /usr/bin/python3 -c '
import os, sys, racsim
assert racsim.__file__.startswith(sys.argv[1]), racsim.__file__
assert racsim.executable() == os.path.join(sys.argv[1], "bin", "racsim"), racsim.executable()
ds = racsim.run(sys.argv[2], set={"duration": 1})
assert ds["error__e"].dims == ("time", "joint")
d = racsim.run(set={"duration": 0.5})
assert d.attrs["scenario_source"] == "<embedded default>" and d.attrs["status"] == "completed"
[print("%.17g" % x) for x in ds["metrics__max_abs_e"].values]' "$prefix" "$S") > "$tmp/py.txt"
diff "$tmp/cli.txt" "$tmp/py.txt"
# The installed plot script draws through the installed package.
/usr/bin/python3 "$prefix/share/racsim/scripts/plot_run.py" "$tmp/run.h5" -o "$tmp/run.png" > /dev/null
[ -s "$tmp/run.png" ]
# Someone else's project: find_package(racsim), link racsim::racsim, simulate.
cmake -S "$src/tests/install/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$tmp/consumer" -j2 > /dev/null
"$tmp/consumer/consumer" "$S" > "$tmp/lib.txt"
diff "$tmp/cli.txt" "$tmp/lib.txt"
[ "$(wc -l < "$tmp/lib.txt")" -eq 2 ]
# The .deb: built by cpack, unpacked into a temporary root, runs the default scenario there.
(cd "$build" && cpack -G DEB -B "$tmp/pkg" > /dev/null)
deb=$(ls "$tmp"/pkg/racsim_*.deb)
if (LC_ALL=C ldd "$build/racsim" 2>&1 || true) | grep -q 'not a dynamic executable'; then
  # A static racsim (RACSIM_STATIC: cmake/link_deps.cmake) loads no library: nothing to depend on.
  if dpkg-deb -f "$deb" Depends | grep -q libhdf5; then echo "a static racsim's .deb depends on HDF5"; exit 1; fi
else
  dpkg-deb -f "$deb" Depends | grep -q libhdf5 || { echo "the .deb does not depend on HDF5"; dpkg-deb -I "$deb"; exit 1; }
fi
dpkg -x "$deb" "$tmp/root"
(cd "$tmp" && "$tmp/root/usr/bin/racsim" run --set duration=0.5 -q -o default.h5)
[ -s "$tmp/default.h5" ]
[ -f "$tmp/root/usr/share/racsim/scenarios/thesis/ch3_slotine_single_zero.yaml" ]
echo "installed tree and .deb: the consumer's max |e| equals racsim run's, the packaged racsim runs"
