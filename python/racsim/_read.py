"""Readers of racsim's HDF5 files (docs/output.md, docs/sweeps.md)."""
import contextlib
import os
import stat

import h5py
import numpy as np
import pandas as pd
import xarray as xr


class FileError(ValueError):
    """A file that is not racsim's, or is damaged: `path` is the file, `dataset` the HDF5 object
    at fault (None for the file as a whole)."""

    def __init__(self, path, dataset, message):
        super().__init__("%s: %s%s" % (path, dataset + ": " if dataset else "", message))
        self.path = path
        self.dataset = dataset


def _open(path):
    """The HDF5 file `path`, read-only; FileError for anything but a regular HDF5 file (a FIFO
    would block h5py forever, a folder or a device is no file of racsim's)."""
    try:
        st = os.stat(path)
    except OSError as e:
        raise FileError(path, None, "cannot open: %s" % e.strerror) from None
    if not stat.S_ISREG(st.st_mode):
        raise FileError(path, None, "not a regular file (racsim's files are regular files)")
    try:
        return h5py.File(path, "r")
    except (OSError, ValueError) as e:
        raise FileError(path, None, "cannot open as HDF5 (%s)" % e) from None


@contextlib.contextmanager
def _reading(path, dataset):
    """Any error reading `dataset` as a FileError naming the file and the dataset."""
    try:
        yield
    except FileError:
        raise
    except Exception as e:  # h5py, numpy, xarray, pandas: a file not laid out as racsim's
        raise FileError(path, dataset, "%s: %s" % (type(e).__name__, e)) from None


def _text(v):
    """An attribute as Python: str for strings, a list of str for string arrays, numbers as they are."""
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.ndarray):
        if v.dtype.kind in "OS":
            return [_text(x) for x in v.tolist()]
        return v.item() if v.size == 1 and v.ndim == 0 else v
    if isinstance(v, np.generic):
        return v.item()
    return v


def _attrs(obj, skip=("CLASS", "NAME", "REFERENCE_LIST", "DIMENSION_LIST", "_Netcdf4Dimid")):
    return {k: _text(v) for k, v in obj.attrs.items() if k not in skip}


def _values(d):
    v = d[()]
    if d.dtype.kind == "O" or h5py.check_string_dtype(d.dtype) is not None:
        v = np.array([x.decode() if isinstance(x, bytes) else x for x in np.ravel(v)], dtype=object).reshape(d.shape)
    return v


def _dim_name(scale):
    """A dimension's name in the flat Dataset: the root's as they are (time, joint), a group's
    with its group (controller/feedforward/x_bar_column): names differ only across groups."""
    return scale.name.lstrip("/")


def _dims(d, rows):
    """The dimensions of dataset d (from its DIMENSION_LIST). An axis without one (racsim
    0.1.0's files): `time` for the rows of a series, else a name of its own."""
    names = []
    for axis, dim in enumerate(d.dims):
        if len(dim):
            names.append(_dim_name(dim[-1]))
        else:
            names.append("time" if axis == 0 and d.shape[0] == rows else "%s_dim%d" % (d.name.lstrip("/"), axis))
    return names


def read_run(path):
    """The run file `path` as an xarray.Dataset.

    Every time series is a variable named by its HDF5 path ("error/e", "input/u"), on the
    coordinate `time` and, for a vector, `joint` (1..n) or its named columns
    ("controller/feedforward/x_bar_column"); its attributes are the file's (units or
    column_units, description, columns). The metrics are variables "metrics/<name>" (on
    `joint` when per joint) with their units. The root attributes (scenario, racsim_version,
    seed, status, overrides...) are the Dataset's attributes.
    """
    data, coords = {}, {}
    with _open(path) as f:
        if "kind" in f.attrs and _text(f.attrs["kind"]) == "racsim sweep":
            raise FileError(path, None, "a sweep summary: read it with read_sweep")
        if "racsim_version" not in f.attrs or "time" not in f:
            raise FileError(path, None, "not a racsim run file (no racsim_version attribute or no /time)")
        with _reading(path, "/"):
            attrs = _attrs(f)
        scales = []
        with _reading(path, "/time"):
            rows = f["time"].shape[0]
        sizes = {"time": rows}

        def visit(name, obj):
            if not isinstance(obj, h5py.Dataset):
                return
            with _reading(path, "/" + name):
                if h5py.h5ds.is_scale(obj.id) or name == "time":
                    scales.append(obj)
                else:
                    v = xr.Variable(_dims(obj, rows), _values(obj), _attrs(obj))
                    for dim, n in zip(v.dims, v.shape):  # a forged file: axes that disagree, named here
                        if sizes.setdefault(dim, n) != n:
                            raise FileError(path, "/" + name, "its axis %s has %d entries, not the %d of the others"
                                            % (dim, n, sizes[dim]))
                    data[name] = v

        f.visititems(visit)
        for s in scales:
            with _reading(path, s.name):
                coords[_dim_name(s)] = xr.Variable((_dim_name(s),), _values(s), _attrs(s))
        if "metrics" in f:
            m = f["metrics"].attrs
            for k in m:
                if k.endswith("_units") or k == "units":
                    continue
                with _reading(path, "/metrics attribute " + k):
                    v = np.asarray(m[k])
                    units = _text(m[k + "_units"]) if k + "_units" in m else None
                    # A per-joint metric of several joints is an array (of one joint, a number).
                    data["metrics/" + k] = xr.Variable(("joint",) if v.ndim == 1 else (), v,
                                                       {"units": units} if units else {})
        with _reading(path, "/"):
            return xr.Dataset(data, coords=coords, attrs=attrs)


def read_sweep(path):
    """The sweep summary `path` as a pandas.DataFrame, one row per run, indexed by `run` (the
    run's index in the grid).

    Columns, as in the CSV beside it: the swept keys by their paths ("controller.adaptation.P"),
    status, diverged_time, reason, the metrics (a per-joint metric as <name>_1 .. <name>_n, as in the CSV),
    seed and wall_time. Units: df.attrs["units"] maps a column to its unit string (columns
    without a unit, e.g. status or a gain without one, are absent); df.attrs also holds the
    file's root attributes (scenario, grid, paths, sweep_id, racsim_version). NaN marks a
    metric that is undefined (a failed or timed-out run) and diverged_time unless diverged.
    Note that pandas drops df.attrs in many operations: take the units first.
    """
    cols, units = {}, {}
    with _open(path) as f:
        if "kind" not in f.attrs or _text(f.attrs["kind"]) != "racsim sweep":
            raise FileError(path, None, "not a racsim sweep summary (a run file? read it with read_run)")
        with _reading(path, "/"):
            attrs = _attrs(f)
            paths = attrs.get("paths", [])
            if isinstance(paths, str):  # files before the string array: one line each
                paths = [p for p in paths.split("\n") if p]
            if not isinstance(paths, list) or not all(isinstance(p, str) and p and "/" not in p for p in paths):
                raise FileError(path, "attribute paths of /", "expected a list of scenario key paths")
            attrs["paths"] = paths
        if not isinstance(f.get("runs"), h5py.Group):
            raise FileError(path, "/runs", "missing, or not a group")
        g = f["runs"]
        name = "/runs/run" if "run" in g else "/runs/index"
        with _reading(path, name):
            index = f[name][()]
            if index.ndim != 1 or index.dtype.kind not in "iu":
                raise FileError(path, name, "expected integers of rank 1, found %s of shape %s" % (index.dtype, index.shape))

        def add(name, d):
            with _reading(path, d.name):
                v = _values(d)
                if v.ndim not in (1, 2) or v.shape[0] != len(index):
                    raise FileError(path, d.name, "expected %d rows (one per run) of rank 1 or 2, found shape %s"
                                    % (len(index), v.shape))
            if v.ndim == 2:
                for j in range(v.shape[1]):
                    add_col("%s_%d" % (name, j + 1), v[:, j], d)
            else:
                add_col(name, v, d)

        def add_col(name, v, d):
            cols[name] = v
            if "units" in d.attrs:
                units[name] = _text(d.attrs["units"])

        for p in paths:
            with _reading(path, "/runs/values/" + p):
                d = g["values"][p]
            add(p, d)
        # The CSV's order: the run's outcome, its metrics in their table order, seed, wall time.
        first = ["status", "diverged_time", "reason", "max_abs_e", "rms_e", "max_abs_u", "peak_xbar_norm",
                 "max_integrator_error", "drift", "saturated", "rms_u", "int_e2", "int_u2", "seed", "wall_time"]
        rest = sorted(k for k in g if k not in first and k not in ("run", "index", "values") and
                      isinstance(g[k], h5py.Dataset))
        for k in [k for k in first if k in g] + rest:
            add(k, g[k])
    with _reading(path, "/runs"):
        df = pd.DataFrame(cols, index=pd.Index(index, name="run"))
    df.attrs.update(attrs)
    df.attrs["units"] = units
    return df
