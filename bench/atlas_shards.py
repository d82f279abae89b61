#!/usr/bin/python3
"""The shards of a million-run atlas for the scale benchmarks (docs/scale.md).

    /usr/bin/python3 bench/atlas_shards.py RACSIM OUT_DIR [--shards 1000]
    /usr/bin/python3 bench/atlas_shards.py --sweep-args     (the sweep's arguments, one a line)

The sweep: the chapter 4 case for 1 ms (duration=0.001) over a 100 x 100 x 100 grid of
controller.adaptation.P, controller.lambda and controller.feedback.K1 (1..100 each, exact
integers), 10^6 runs, sharded 1/N .. N/N (run i in shard i mod N + 1).

Shard 1 is a real `racsim sweep --shard 1/N` (its runs simulated). Shards 2..N are copies of
it, re-indexed: each row's run index, swept values and seed are the ones racsim gives that run
(the seeds computed here as splitmix64(1 + i) are checked against shard 1's), and the shard
attribute is its own; its metrics and status are shard 1's rows' (not those runs' own results,
which would take 10^6 simulations). The files are therefore valid shards of one sweep, in
racsim's layout, that `racsim merge` accepts, but the merged metrics repeat shard 1's.
Prints the time it took.
"""
import argparse
import os
import shutil
import subprocess
import sys
import time

import h5py
import numpy as np

SCENARIO = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenarios", "thesis", "ch4_present_P50.yaml")
AXES = ["controller.adaptation.P", "controller.lambda", "controller.feedback.K1"]
SIDE = 100  # values per axis: 1..100
GRID = ["--grid", "%s=lin(1,100,100)" % AXES[0], "--grid", "%s=lin(1,100,100)" % AXES[1],
        "--grid", "%s=lin(1,100,100)" % AXES[2]]
SWEEP = ["--set", "duration=0.001"] + GRID


def splitmix64(x):
    """racsim's derived seed of run i with base b: splitmix64(b + i), on uint64 arrays."""
    with np.errstate(over="ignore"):
        z = x + np.uint64(0x9E3779B97F4A7C15)
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        return z ^ (z >> np.uint64(31))


def values_of(index):
    """The swept values of runs `index` (last axis fastest)."""
    return [index // (SIDE * SIDE) % SIDE + 1, index // SIDE % SIDE + 1, index % SIDE + 1]


def main():
    if sys.argv[1:] == ["--sweep-args"]:
        print("\n".join([SCENARIO] + SWEEP))
        return 0
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("racsim")
    ap.add_argument("out")
    ap.add_argument("--shards", type=int, default=1000)
    a = ap.parse_args()
    n = a.shards
    os.makedirs(a.out, exist_ok=True)
    t0 = time.time()
    first = os.path.join(a.out, "shard_%04d.h5" % 1)
    subprocess.run([a.racsim, "sweep", SCENARIO] + SWEEP + ["--shard", "1/%d" % n, "-j", "2", "-q", "-o", first],
                   check=True)
    t1 = time.time()
    with h5py.File(first, "r") as f:
        idx = f["runs/run"][()]
        assert np.array_equal(idx, np.arange(0, SIDE ** 3, n, dtype=np.uint64)), "shard 1's runs"
        assert np.array_equal(f["runs/seed"][()], splitmix64(np.uint64(1) + idx)), "seeds: splitmix64(1 + i)"
        for p, v in zip(AXES, values_of(idx)):
            assert np.array_equal(f["runs/values/" + p][()], v.astype(float)), p
    for k in range(2, n + 1):
        path = os.path.join(a.out, "shard_%04d.h5" % k)
        shutil.copyfile(first, path)
        index = np.arange(k - 1, SIDE ** 3, n, dtype=np.uint64)
        with h5py.File(path, "r+") as f:
            f["runs/run"][...] = index
            f["runs/seed"][...] = splitmix64(np.uint64(1) + index)
            for p, v in zip(AXES, values_of(index)):
                f["runs/values/" + p][...] = v.astype(float)
            f.attrs["shard"] = "%d/%d" % (k, n)  # a variable-length string, as racsim writes it
    print("shard 1 simulated in %.1f s; %d copies re-indexed in %.1f s -> %s" % (t1 - t0, n - 1, time.time() - t1, a.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
