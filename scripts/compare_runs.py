#!/usr/bin/env python3
"""Compare the datasets of two racsim HDF5 files, or of two folders of them (same names).

    /usr/bin/python3 scripts/compare_runs.py OLD NEW [--skip WORD]

--skip leaves out the datasets whose name contains WORD (e.g. integrator: the step error
estimate is itself a rounding-level quantity).

Prints, per file, the largest absolute difference over every dataset, and the largest relative
to its dataset's largest magnitude, with the dataset where each occurs, then the largest over all files. Attributes are not compared (the
version differs between two builds); the metrics are (datasets of /metrics, or the attributes of
files of racsim up to 0.1.0+8645def).
"""
import os
import sys

import h5py
import numpy as np


def datasets(f):
    out = {}
    f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    if "metrics" in f:  # files of racsim up to 0.1.0+8645def: the metrics as attributes, named as the datasets now
        for k, v in f["metrics"].attrs.items():
            if np.asarray(v).dtype.kind == "f":
                out["metrics/" + k] = np.asarray(v)
    return out


def compare(a_path, b_path, skip=None):
    with h5py.File(a_path, "r") as fa, h5py.File(b_path, "r") as fb:
        a, b = datasets(fa), datasets(fb)
        if set(a) != set(b):
            return None, "different datasets: %s" % sorted(set(a) ^ set(b))
        if fa.attrs.get("status") != fb.attrs.get("status"):
            return None, "different status"
        worst_abs, worst_rel, where_abs, where_rel, identical = 0.0, 0.0, "", "", True
        for k in a:
            if skip and skip in k:
                continue
            if np.asarray(a[k]).dtype.kind not in "fiub" or np.asarray(b[k]).dtype.kind not in "fiub":
                if not np.array_equal(np.asarray(a[k]), np.asarray(b[k])):  # column names, labels: equal or not
                    return None, "%s: the texts differ" % k
                continue
            x, y = np.atleast_1d(np.asarray(a[k], dtype=float)), np.atleast_1d(np.asarray(b[k], dtype=float))
            if x.shape != y.shape:
                return None, "%s: shapes %s and %s" % (k, x.shape, y.shape)
            if not np.array_equal(x, y, equal_nan=True):
                identical = False
            d = np.atleast_1d(np.abs(x - y))
            d[np.isnan(d)] = 0
            if d.size and d.max() > worst_abs:
                worst_abs, where_abs = float(d.max()), k
            finite = np.abs(x[np.isfinite(x)])
            scale = float(finite.max()) if finite.size else 0.0
            r = float(d.max()) / scale if d.size and scale > 0 else 0.0
            if r > worst_rel:
                worst_rel, where_rel = r, k
        return (identical, worst_abs, where_abs, worst_rel, where_rel), ""


def main():
    args = sys.argv[1:]
    skip = None
    if "--skip" in args:
        i = args.index("--skip")
        skip = args[i + 1]
        del args[i:i + 2]
    old, new = args[0], args[1]
    pairs = ([(old, new)] if os.path.isfile(old) else
             [(os.path.join(old, n), os.path.join(new, n)) for n in sorted(os.listdir(old)) if n.endswith(".h5")])
    top_abs, top_rel = (0.0, ""), (0.0, "")
    for a, b in pairs:
        res, why = compare(a, b, skip)
        name = os.path.basename(a)
        if res is None:
            print("%-45s DIFFERENT: %s" % (name, why))
            continue
        identical, da, wa, dr, wr = res
        print("%-45s %s max|d| %.3g (%s)  max rel %.3g (%s)" % (name, "identical" if identical else "differs  ", da, wa, dr, wr))
        if da > top_abs[0]:
            top_abs = (da, name + ":" + wa)
        if dr > top_rel[0]:
            top_rel = (dr, name + ":" + wr)
    print("largest absolute difference %.3g at %s; largest relative %.3g at %s" % (top_abs + top_rel))


if __name__ == "__main__":
    main()
