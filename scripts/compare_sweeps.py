#!/usr/bin/env python3
"""Compare two racsim sweep summaries (SWEEP.h5) object by object, bit for bit.

    /usr/bin/python3 scripts/compare_sweeps.py OLD.h5 NEW.h5

Every group and dataset must be in both, with the same dtype, shape, fill value (of numbers) and values (the
bits of the doubles: NaN matches NaN only as the same NaN), and the same attributes, dimension
lists (DIMENSION_LIST, REFERENCE_LIST) read as the names they point to. Left out: the values of
/runs/wall_time (a run's clock time) and the racsim_version attribute (two builds). Exit status
1 when anything differs (each difference printed), 0 otherwise. Used for docs/performance.md,
"The sweep's memory flat": the summaries of the streamed writer against those of 768134e.
"""
import sys

import h5py
import numpy as np


def objects(f):
    out = {}
    f.visititems(lambda name, obj: out.__setitem__(name, obj))
    return out


def attrs(obj):
    d = {}
    for k, v in obj.attrs.items():
        if k == "racsim_version":
            continue
        if k == "DIMENSION_LIST":
            v = [[obj.file[r].name for r in axis] for axis in v]
        elif k == "REFERENCE_LIST":
            v = [(obj.file[r[0]].name, int(r[1])) for r in v]
        elif isinstance(v, np.ndarray):
            v = v.tolist()
        d[k] = v
    return repr(d)  # NaN attributes (_FillValue) compare equal as text


def same_values(a, b):
    if a.dtype.kind == "f" and a.dtype.itemsize == 8:
        return np.array_equal(np.asarray(a).view(np.uint64), np.asarray(b).view(np.uint64))
    return np.array_equal(a, b)


def main(old, new):
    a, b = h5py.File(old, "r"), h5py.File(new, "r")
    bad = []
    if attrs(a) != attrs(b):
        bad.append("root attributes: %s against %s" % (attrs(a), attrs(b)))
    oa, ob = objects(a), objects(b)
    if sorted(oa) != sorted(ob):
        bad.append("objects in one file only: %s" % sorted(set(oa) ^ set(ob)))
    for name in sorted(set(oa) & set(ob)):
        x, y = oa[name], ob[name]
        if attrs(x) != attrs(y):
            bad.append("%s: attributes differ" % name)
        if not isinstance(x, h5py.Dataset):
            continue
        if x.dtype != y.dtype or x.shape != y.shape:
            bad.append("%s: dtype or shape differs" % name)
            continue
        if x.dtype.kind in "fiu" and repr(x.fillvalue) != repr(y.fillvalue):  # (h5py crashes on a string's)
            bad.append("%s: fill value differs" % name)
        if name == "runs/wall_time":
            continue
        if not same_values(x[()], y[()]):
            bad.append("%s: values differ" % name)
    for line in bad:
        print(line)
    print("%s against %s: %d objects, %s" % (old, new, len(oa), "identical" if not bad else "%d differences" % len(bad)))
    return 1 if bad else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
