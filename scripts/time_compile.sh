#!/usr/bin/env bash
# Where the racsim target's compile time goes: configures a fresh build folder whose compiler
# calls are timed one by one (this script is its own compiler launcher), builds the racsim
# target, and prints the seconds per translation unit, the heaviest first, and the build's
# wall and CPU time (docs/performance.md, "Build time and the first command").
#   scripts/time_compile.sh BUILD_DIR [cmake options...]   # e.g. -DRACSIM_UNITY=OFF
set -euo pipefail
if [ "${1:-}" = --launch ]; then  # as the launcher: time one compiler call
  shift
  log=$RACSIM_TIME_COMPILE_LOG src="" prev=""
  for a in "$@"; do [ "$prev" = -c ] && src=$a; prev=$a; done
  start=$(date +%s%N)
  rc=0; "$@" || rc=$?
  echo "$(( ($(date +%s%N) - start) / 1000000 )) ${src#"$RACSIM_TIME_COMPILE_SRC"/}" >> "$log"
  exit $rc
fi
[ $# -ge 1 ] || { sed -n '2,6p' "$0"; exit 2; }
build=$1; shift
src=$(cd "$(dirname "$0")/.." && pwd)
self=$src/scripts/time_compile.sh
rm -rf "$build"
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release -DRACSIM_BUILD_TESTS=OFF -DRACSIM_BUILD_BENCH=OFF \
  "-DCMAKE_CXX_COMPILER_LAUNCHER=$self;--launch" "$@" > /dev/null
export RACSIM_TIME_COMPILE_LOG=$build/compile_times.txt RACSIM_TIME_COMPILE_SRC=$src
: > "$RACSIM_TIME_COMPILE_LOG"
/usr/bin/time -f "build: %e s wall, %U s user, %S s sys (load before: $(cut -d' ' -f1 /proc/loadavg))" \
  cmake --build "$build" -j2 --target racsim > "$build/build.log"
sort -rn "$RACSIM_TIME_COMPILE_LOG" | awk '{printf "%8.1f s  %s\n", $1 / 1000, $2; s += $1} END {printf "%8.1f s  in %d compiler calls\n", s / 1000, NR}'
