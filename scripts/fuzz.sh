#!/usr/bin/env bash
# Fuzzes a reader of racsim with libFuzzer (clang, ASan, UBSan) for SECONDS (default 60).
#   scripts/fuzz.sh 1800              # the scenario loader, 30 minutes
#   scripts/fuzz.sh 1800 urdf         # the URDF reader
#   scripts/fuzz.sh 1800 shard        # the reader of sweep summaries and shards (merge, --resume)
# Findings go to tests/fuzz/findings/; commit each to a hostile corpus once fixed. Seeds: the
# scenario loader, every shipped scenario and the first corpus's files; the URDF reader, the
# shipped URDF and the second corpus's URDF files; the shard reader, edits of its own shard.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
target=${2:-scenario}
case "$target" in scenario|urdf|shard) ;; *) echo "fuzz.sh: TARGET is scenario, urdf or shard"; exit 2;; esac
command -v clang++ >/dev/null || { echo "fuzz.sh: needs clang (apt install clang)"; exit 2; }
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DRACSIM_FUZZ=ON -DRACSIM_STATIC=OFF -DRACSIM_BUILD_TESTS=OFF -DRACSIM_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target "${target}_fuzz"
seeds=build-fuzz/seeds-$target corpus=build-fuzz/corpus-$target findings=tests/fuzz/findings
mkdir -p "$seeds" "$corpus" "$findings"
/usr/bin/python3 - "$seeds" "$target" <<'PY'
import base64, glob, json, os, random, sys
out, target = sys.argv[1], sys.argv[2]
if target == "scenario":
    for p in glob.glob("scenarios/*/*.yaml"):
        open(os.path.join(out, os.path.basename(p)), "wb").write(open(p, "rb").read())
    for line in open("tests/hostile/cases.jsonl", encoding="utf-8"):
        c = json.loads(line)
        for name, spec in c["files"].items():
            if name.startswith("@") or "parts" in spec:
                continue
            data = base64.b64decode(spec["b64"]) if "b64" in spec else spec["text"].encode()
            open(f"{out}/{c['id']}", "wb").write(data)
elif target == "urdf":
    for p in glob.glob("scenarios/*/*.urdf"):
        open(os.path.join(out, os.path.basename(p)), "wb").write(open(p, "rb").read())
    for line in open("tests/hostile/cases2.jsonl", encoding="utf-8"):
        c = json.loads(line)
        if "arm.urdf" in c["files"]:
            open(f"{out}/{c['id']}", "wb").write(c["files"]["arm.urdf"]["text"].encode())
else:  # edit programs: random bytes, a few of every length
    rng = random.Random(20)
    for k in range(64):
        open(f"{out}/edit{k}", "wb").write(bytes(rng.randrange(256) for _ in range(1 + k % 40)))
PY
dict=()
[ -f "tests/fuzz/$target.dict" ] && dict=(-dict="tests/fuzz/$target.dict")
max_len=8192
[ "$target" = urdf ] && max_len=16384
# -timeout=30: at nice 19 on a shared machine (load 5 on 2 cores) an input of 0.3 s once waited 14 s for a core.
"build-fuzz/tests/fuzz/${target}_fuzz" "$corpus" "$seeds" "${dict[@]}" -max_total_time="$seconds" -max_len=$max_len \
  -timeout=30 -rss_limit_mb=2048 -artifact_prefix="$findings/$target-" -print_final_stats=1 2>&1 |
  tee "build-fuzz/fuzz-$target.log" | grep -E "^#[0-9]+ +(pulse|DONE|NEW)|ERROR|stat::" | tail -40
