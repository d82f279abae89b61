#!/usr/bin/env bash
# racsim's two-link default run against its hand-written floor (bench/floor_two_link.cpp), in one
# run of build/racsim_bench_floor: the metrics checked equal bit for bit, the time ratio (median
# of REPS alternating pairs, thread CPU time), then the instruction ratio from one callgrind run
# of both (the inclusive counts of racsim::sim::simulate and floor2::run). docs/performance.md:
#   scripts/bench_floor.sh [BUILD_DIR] [REPS]        (defaults: build, 21)
set -euo pipefail
build=${1:-build} reps=${2:-21}
bin=$build/racsim_bench_floor
[ -x "$bin" ] || { echo "bench_floor.sh: $bin not found (cmake --build $build --target racsim_bench_floor)" >&2; exit 2; }
"$bin" "$reps"
command -v valgrind >/dev/null || { echo "instructions: valgrind not installed"; exit 0; }
out=$(mktemp)
trap 'rm -f "$out"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$out" "$bin" --once >/dev/null 2>&1
callgrind_annotate --inclusive=yes "$out" 2>/dev/null | python3 -c '
import re, sys
ir = {}
for line in sys.stdin:
    m = re.match(r"\s*([\d,]+)\s.*?(racsim::sim::simulate\(|floor2::run\(\))", line)
    if m and m.group(2) not in ir:
        ir[m.group(2)] = int(m.group(1).replace(",", ""))
r, f = ir.get("racsim::sim::simulate("), ir.get("floor2::run()")
if not r or not f:
    sys.exit("bench_floor.sh: callgrind_annotate gave no counts for simulate / floor2::run")
print("instructions: racsim %.2f M, floor %.2f M, ratio %.3f (callgrind, one run each)" % (r / 1e6, f / 1e6, r / f))
'
