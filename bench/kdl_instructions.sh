#!/bin/bash
# Instructions per call of racsim's and KDL's forward and inverse dynamics, Jacobian and J'q' of the PUMA 560, counted
# by callgrind (deterministic: the machine's load does not enter), and their ratios. The time
# ratios of the same pairs: build/racsim_bench_kdl --benchmark_repetitions=9 (docs/performance.md).
#   bench/kdl_instructions.sh [build/racsim_bench_kdl]
set -euo pipefail
b=${1:-build/racsim_bench_kdl}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# Two runs: every pair as the CPU runs it (the AVX2 kernels where it has AVX2: valgrind reports
# the host's AVX2), then racsim's forward dynamics with the baseline x86-64 kernels alone.
valgrind --tool=callgrind --callgrind-out-file="$out/cg" "$b" --benchmark_min_time=0.05 \
  --benchmark_filter='-BaselineKernels' >/dev/null 2>&1
callgrind_annotate --inclusive=yes --tree=caller "$out/cg" > "$out/cg.txt" 2>/dev/null
if "$b" --benchmark_list_tests | grep -q BaselineKernels; then
  valgrind --tool=callgrind --callgrind-out-file="$out/cg0" "$b" --benchmark_min_time=0.05 \
    --benchmark_filter='BaselineKernels' >/dev/null 2>&1
  callgrind_annotate --inclusive=yes --tree=caller "$out/cg0" > "$out/cg0.txt" 2>/dev/null
fi
/usr/bin/python3 - "$out/cg.txt" "$out/cg0.txt" <<'PY'
import os, re, sys
lines = open(sys.argv[1]).read().split("\n")
def per_call(name, lines=lines):
    """The function's inclusive Ir over the calls its callers' lines count (callgrind's caller tree)."""
    calls = 0
    for l in lines:
        if not l.strip():
            calls = 0
            continue
        m = re.match(r"\s*([\d,]+) .*?([<*])\s+(.*)", l)
        if not m:
            continue
        if m.group(2) == "<":
            c = re.search(r"\(([\d,]+)x\)", l)
            calls += int(c.group(1).replace(",", "")) if c else 0
        elif name in m.group(3):
            return int(m.group(1).replace(",", "")) / calls
    raise SystemExit("no " + name)
fd, kfd = per_call("SerialArm::derivatives("), per_call("ChainFdSolver_RNE::CartToJnt")
iv, kid = per_call("SerialArm::inverse_dynamics("), per_call("ChainIdSolver_RNE::CartToJnt")
print("forward dynamics: racsim %.0f, KDL %.0f instructions per call: %.3f" % (fd, kfd, fd / kfd))
if os.path.exists(sys.argv[2]):
    fd0 = per_call("SerialArm::derivatives(", open(sys.argv[2]).read().split("\n"))
    print("forward dynamics, baseline x86-64 kernels: racsim %.0f instructions per call: %.3f of KDL's" % (fd0, fd0 / kfd))
print("inverse dynamics: racsim %.0f, KDL %.0f instructions per call: %.3f" % (iv, kid, iv / kid))
jac, kjac = per_call("racsim::model::jacobian("), per_call("ChainJntToJacSolver::JntToJac")
jd, kjd = per_call("racsim::model::jacobian_dot_qdot("), per_call("ChainJntToJacDotSolver::JntToJacDot")
print("Jacobian: racsim %.0f, KDL %.0f instructions per call: %.3f" % (jac, kjac, jac / kjac))
print("J'q': racsim %.0f, KDL %.0f instructions per call: %.3f" % (jd, kjd, jd / kjd))
PY
