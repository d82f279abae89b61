#!/usr/bin/env bash
# The million-run atlas, end to end (docs/scale.md):
#   bench/atlas.sh [RACSIM [DIR]]        (default build/racsim, a temporary folder, removed after)
#   ONLY=resume bench/atlas.sh RACSIM DIR   the two resumes alone, on DIR's merged summary (kept
#                                           from a run before; merged first if DIR has none)
# 1000 shards of 1000 one-millisecond runs (bench/atlas_shards.py: shard 1 simulated, the others
# its re-indexed copies), then: racsim merge of the 1000 shards; racsim.read_sweep of the merged
# 10^6 rows; scripts/plot_sweep.py of the 3-key map; a --resume of the sweep from a journal of
# all but 100 of its 10^6 rows, and one of the finished summary (nothing to run). Each with its
# wall and CPU time and peak memory (GNU time).
set -euo pipefail
cd "$(dirname "$0")/.."
racsim=$(realpath "${1:-build/racsim}")
if [ -n "${2:-}" ]; then dir=$2; mkdir -p "$dir"; else dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT; fi
py=/usr/bin/python3
measure() { /usr/bin/time -f "  %e s wall, %U s user, %S s sys, peak RSS %M KB" "$@"; }
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
if [ "${ONLY:-}" != resume ] || [ ! -f "$dir/atlas.csv" ]; then
  [ -f "$dir/shards/shard_1000.h5" ] || $py bench/atlas_shards.py "$racsim" "$dir/shards"
  echo "racsim merge of 1000 shards x 1000 runs:"
  measure "$racsim" merge "$dir"/shards/shard_*.h5 -o "$dir/atlas.h5"
fi
if [ "${ONLY:-}" != resume ]; then
  echo "racsim.read_sweep of the 10^6 rows:"
  measure $py -c "import sys; sys.path.insert(0, 'python'); import racsim; df = racsim.read_sweep('$dir/atlas.h5'); print('  %d rows, %d columns' % df.shape)"
  echo "scripts/plot_sweep.py, 3-key map of 10^6 runs:"
  measure $py scripts/plot_sweep.py "$dir/atlas.h5" -o "$dir/atlas.png"
fi
mapfile -t sweep < <($py bench/atlas_shards.py --sweep-args)
rm -f "$dir/resumed.h5" "$dir/resumed.csv"  # (a DIR kept from an earlier run: the journal alone)
awk 'NR == 1 || (NR - 2) % 10000 != 0' "$dir/atlas.csv" > "$dir/resumed.h5.journal.csv"
echo "racsim sweep --resume from a journal of 999900 of the 10^6 rows (100 runs to do):"
measure "$racsim" sweep "${sweep[@]}" --resume -j 2 -q -o "$dir/resumed.h5"
$py - "$dir/resumed.h5" "$dir/atlas.h5" << 'PY'
import sys
import h5py
import numpy as np
with h5py.File(sys.argv[1]) as a, h5py.File(sys.argv[2]) as b:
    n = a["runs/run"].shape[0]
    kept = np.ones(n, bool)
    kept[::10000] = False  # the rows left out of the journal, run again
    same = np.array_equal(a["runs/max_abs_e"][()][kept], b["runs/max_abs_e"][()][kept])
    print("  resumed summary: %d rows, the journal's %d rows kept as they were: %s" % (n, kept.sum(), same))
PY
cp "$dir/atlas.h5" "$dir/finished.h5"
rm -f "$dir/finished.h5.journal.csv"
echo "racsim sweep --resume of the finished 10^6-row summary (no run to do):"
measure "$racsim" sweep "${sweep[@]}" --resume -j 2 -q -o "$dir/finished.h5"
cmp -s "$dir/finished.csv" "$dir/atlas.csv" && echo "  its CSV: the merged one's bytes" || echo "  its CSV: DIFFERS from the merged one"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
