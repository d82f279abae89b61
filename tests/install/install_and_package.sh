#!/usr/bin/env bash
# cmake --install puts the executable, the library, its headers, the CMake package, the
# scenarios and the docs under a prefix; a project of someone else's builds against it
# with find_package(racsim) and simulates the same numbers as `racsim run`; cpack makes the
# two .deb packages (scripts/packaging/packaging.cmake): racsim, whose files, unpacked into a
# temporary root, run the default scenario and hold a man page, a bash completion, the scripts
# and the Python package, and libracsim-dev, whose relocatable CMake package builds the
# consumer from that root; lintian finds no error and no warning in either.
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
         share/doc/racsim/reliability.md share/racsim/scripts/plot_run.py lib/python3/dist-packages/racsim/__init__.py \
         share/racsim/scripts/plot_ablation.py share/racsim/scripts/six_dof_ablation.py \
         share/bash-completion/completions/racsim share/man/man1/racsim.1.gz lib/cmake/racsim/racsimDependencies.cmake; do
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
# The .debs: built by cpack, one per component.
(cd "$build" && cpack -G DEB -B "$tmp/pkg" > /dev/null)
deb=$(ls "$tmp"/pkg/racsim_*.deb)
dev=$(ls "$tmp"/pkg/libracsim-dev_*.deb)
[ "$(ls "$tmp"/pkg/*.deb | wc -l)" -eq 2 ] || { echo "cpack made other packages than racsim and libracsim-dev:"; ls "$tmp/pkg"; exit 1; }
# The version is git's: a commit of this history (the one the build was configured at) by its
# hash, or a tag on it; not one version for every commit.
for d in "$deb" "$dev"; do
  v=$(dpkg-deb -f "$d" Version)
  h=$(echo "$v" | sed -n 's/.*\.g\([0-9a-f]\{7,\}\)\(\.dirty\)\{0,1\}$/\1/p')
  if [ -n "$h" ]; then
    git -C "$src" cat-file -e "$h^{commit}" 2>/dev/null || { echo "$(basename "$d"): version $v names no commit"; exit 1; }
  else
    git -C "$src" rev-parse -q --verify "refs/tags/v$v" > /dev/null || { echo "$(basename "$d"): version $v is neither a commit nor a tag"; exit 1; }
  fi
  dpkg-deb -f "$d" Maintainer | grep -qv localhost || { echo "$(basename "$d"): maintainer at localhost"; exit 1; }
  [ "$(dpkg-deb -f "$d" Description | wc -l)" -ge 4 ] || { echo "$(basename "$d"): no long description"; exit 1; }
done
if (LC_ALL=C ldd "$build/racsim" 2>&1 || true) | grep -q 'not a dynamic executable'; then
  # A static racsim (RACSIM_STATIC: cmake/link_deps.cmake) loads no library: nothing to depend on.
  if dpkg-deb -f "$deb" Depends | grep -q libhdf5; then echo "a static racsim's .deb depends on HDF5"; exit 1; fi
else
  dpkg-deb -f "$deb" Depends | grep -q libhdf5 || { echo "the .deb does not depend on HDF5"; dpkg-deb -I "$deb"; exit 1; }
fi
# The Python package and the python3 scripts need python3 and the modules the package imports.
for p in python3 python3-numpy python3-h5py python3-xarray python3-pandas; do
  dpkg-deb -f "$deb" Depends | tr -d ' ' | tr ',' '\n' | grep -qx "$p" || { echo "racsim does not depend on $p"; exit 1; }
done
# libracsim-dev depends on the -dev packages whose headers and archives find_package(racsim) uses.
for p in libeigen3-dev libyaml-cpp-dev libhdf5-dev libaec-dev zlib1g-dev libtinyxml-dev; do
  dpkg-deb -f "$dev" Depends | tr -d ' ' | tr ',' '\n' | grep -qx "$p" || { echo "libracsim-dev does not depend on $p"; exit 1; }
done
# Each package holds its own files, and only those.
dpkg-deb -c "$deb" | awk '{print $6}' | sed 's|^\./|/|' > "$tmp/racsim.files"
dpkg-deb -c "$dev" | awk '{print $6}' | sed 's|^\./|/|' > "$tmp/dev.files"
for f in /usr/bin/racsim /usr/share/man/man1/racsim.1.gz /usr/share/bash-completion/completions/racsim \
         /usr/share/doc/racsim/copyright /usr/share/doc/racsim/changelog.gz /usr/share/doc/racsim/README.md \
         /usr/share/racsim/scripts/plot_run.py /usr/share/racsim/scripts/plot_sweep.py \
         /usr/share/racsim/scripts/plot_ablation.py /usr/share/racsim/scripts/six_dof_ablation.py \
         /usr/share/racsim/scripts/parallel_sweep.sh /usr/share/racsim/scripts/slurm_sweep.sh \
         /usr/lib/python3/dist-packages/racsim/__init__.py /usr/share/racsim/scenarios/serial/puma560.urdf; do
  grep -qx "$f" "$tmp/racsim.files" || { echo "racsim's .deb lacks $f"; exit 1; }
done
for f in /usr/lib/libracsim.a /usr/include/racsim/sim/simulation.h /usr/lib/cmake/racsim/racsimConfig.cmake \
         /usr/lib/cmake/racsim/racsimTargets.cmake /usr/lib/cmake/racsim/racsimDependencies.cmake \
         /usr/share/doc/libracsim-dev/copyright /usr/share/doc/libracsim-dev/changelog.gz; do
  grep -qx "$f" "$tmp/dev.files" || { echo "libracsim-dev's .deb lacks $f"; exit 1; }
done
if grep -E '\.a$|\.h$|/cmake/' "$tmp/racsim.files"; then echo "racsim's .deb holds the library's files (above)"; exit 1; fi
if grep -E '^/usr/bin/|^/usr/share/racsim/' "$tmp/dev.files"; then echo "libracsim-dev holds racsim's files (above)"; exit 1; fi
if grep -E '__pycache__|\.pyc$' "$tmp/racsim.files"; then echo "racsim's .deb holds compiled Python (above)"; exit 1; fi

dpkg -x "$deb" "$tmp/root"
dpkg -x "$dev" "$tmp/root"
# The packaged racsim is stripped, and runs the default scenario.
if LC_ALL=C readelf -S "$tmp/root/usr/bin/racsim" | grep -q '\.symtab'; then echo "the packaged racsim is not stripped"; exit 1; fi
(cd "$tmp" && "$tmp/root/usr/bin/racsim" run --set duration=0.5 -q -o default.h5)
[ -s "$tmp/default.h5" ]
[ -f "$tmp/root/usr/share/racsim/scenarios/thesis/ch3_slotine_single_zero.yaml" ]
# The man page has a section for every command that `racsim --help` lists, and the version.
commands=$("$tmp/root/usr/bin/racsim" --help | sed -n '/^commands:/,/^$/{s/^  \([a-z][a-z]*\) .*/\1/p}')
[ "$(echo "$commands" | wc -w)" -ge 8 ] || { echo "racsim --help lists too few commands: $commands"; exit 1; }
zcat "$tmp/root/usr/share/man/man1/racsim.1.gz" > "$tmp/racsim.1"
for c in $commands; do
  grep -q "^\.SS racsim $c\$" "$tmp/racsim.1" || { echo "the man page has no section for racsim $c"; exit 1; }
done
grep -q "^\.TH RACSIM \"1\" .*$("$tmp/root/usr/bin/racsim" --version | sed 's/racsim //')" "$tmp/racsim.1" ||
  { echo "the man page does not name racsim's version"; head -3 "$tmp/racsim.1"; exit 1; }
# The bash completion, with the packaged racsim on PATH: commands, a command's options, scenarios.
complete_words() {  # the words typed; prints what <TAB> offers after the last one
  PATH="$tmp/root/usr/bin:$PATH" bash -c 'shopt -s extglob; source "$1"; shift; COMP_WORDS=("$@");
    COMP_CWORD=$(($# - 1)); _racsim; printf "%s\n" "${COMPREPLY[@]}"' sh \
    "$tmp/root/usr/share/bash-completion/completions/racsim" "$@"
}
[ "$(complete_words racsim sw)" = sweep ] || { echo "completion of 'racsim sw': $(complete_words racsim sw)"; exit 1; }
[ "$(complete_words racsim "" | wc -l)" -ge 10 ] || { echo "completion of 'racsim ': $(complete_words racsim "")"; exit 1; }
[ "$(complete_words racsim run --se | tr '\n' ' ')" = "--seed --seeds --set " ] ||
  { echo "completion of 'racsim run --se': $(complete_words racsim run --se)"; exit 1; }
complete_words racsim sweep --gr | grep -qx -- --grid || { echo "completion of 'racsim sweep --gr' lacks --grid"; exit 1; }
(cd "$tmp/root/usr/share/racsim/scenarios/thesis" && complete_words racsim run ch3_slotine_single_z) |
  grep -qx ch3_slotine_single_zero.yaml || { echo "completion of a scenario file failed"; exit 1; }
# The installed scripts the README names run from the package (their --help: their imports resolve).
for s in plot_ablation.py six_dof_ablation.py plot_sweep.py; do
  PYTHONPATH="$tmp/root/usr/lib/python3/dist-packages" /usr/bin/python3 "$tmp/root/usr/share/racsim/scripts/$s" --help > /dev/null ||
    { echo "the packaged $s --help failed"; exit 1; }
done
# libracsim-dev's CMake package is relocatable: it names no path of this machine (the build's
# folders, nor the system's archives and headers: those are found where it is used), and the
# consumer builds against the unpacked root, not /usr, and simulates the same numbers.
if grep -nE "$build|$src|/usr/lib/[^ ]*\.(a|so)|/usr/include" "$tmp"/root/usr/lib/cmake/racsim/*.cmake | grep -v ':[0-9]*: *#'; then
  echo "libracsim-dev's CMake package names absolute paths (above)"; exit 1
fi
cmake -S "$src/tests/install/consumer" -B "$tmp/consumer-deb" -DCMAKE_PREFIX_PATH="$tmp/root/usr" -DCMAKE_BUILD_TYPE=Release > /dev/null
grep -q "racsim_DIR:PATH=$tmp/root/usr/lib/cmake/racsim" "$tmp/consumer-deb/CMakeCache.txt" ||
  { echo "the consumer did not use the unpacked package"; grep racsim_DIR "$tmp/consumer-deb/CMakeCache.txt"; exit 1; }
cmake --build "$tmp/consumer-deb" -j2 > /dev/null
"$tmp/consumer-deb/consumer" "$S" > "$tmp/lib-deb.txt"
diff "$tmp/cli.txt" "$tmp/lib-deb.txt"
# lintian: no error and no warning (scripts/bootstrap.sh --tests installs it; its overrides are
# scripts/packaging/racsim.lintian-overrides).
# The sanitizers' build (.ci/run's second pass) is instrumented and linked dynamically: not what
# is shipped, so lintian judges only the release build's packages.
if grep -q '^RACSIM_SANITIZE:BOOL=ON' "$build/CMakeCache.txt"; then
  echo "lintian: not run on the packages of a RACSIM_SANITIZE build"
else
  command -v lintian > /dev/null || { echo "lintian missing (scripts/bootstrap.sh --tests installs it)"; exit 1; }
  lintian --fail-on error,warning "$deb" "$dev" > "$tmp/lintian.txt" 2>&1 ||
    { echo "lintian:"; grep -v 'running with root privileges' "$tmp/lintian.txt"; exit 1; }
fi
echo "installed tree and .debs: the consumer's max |e| equals racsim run's (from the prefix and from the"
echo "unpacked libracsim-dev), the packaged racsim runs, its man page, completion and scripts work, lintian is clean"
