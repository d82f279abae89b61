"""Readers of racsim's HDF5 files (docs/output.md, docs/sweeps.md)."""
import h5py
import numpy as np
import pandas as pd
import xarray as xr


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
    with h5py.File(path, "r") as f:
        if "kind" in f.attrs and _text(f.attrs["kind"]) == "racsim sweep":
            raise ValueError("%s is a sweep summary: read it with read_sweep" % path)
        attrs = _attrs(f)
        scales = []
        rows = f["time"].shape[0] if "time" in f else -1

        def visit(name, obj):
            if not isinstance(obj, h5py.Dataset):
                return
            if h5py.h5ds.is_scale(obj.id) or (name == "time" and rows >= 0):
                scales.append(obj)
            else:
                data[name] = xr.Variable(_dims(obj, rows), _values(obj), _attrs(obj))

        f.visititems(visit)
        for s in scales:
            coords[_dim_name(s)] = xr.Variable((_dim_name(s),), _values(s), _attrs(s))
        if "metrics" in f:
            m = f["metrics"].attrs
            for k in m:
                if k.endswith("_units") or k == "units":
                    continue
                v = np.asarray(m[k])
                units = _text(m[k + "_units"]) if k + "_units" in m else None
                # A per-joint metric of several joints is an array (of one joint, a number).
                data["metrics/" + k] = xr.Variable(("joint",) if v.ndim == 1 else (), v,
                                                   {"units": units} if units else {})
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
    with h5py.File(path, "r") as f:
        if "kind" not in f.attrs or _text(f.attrs["kind"]) != "racsim sweep":
            raise ValueError("%s is not a racsim sweep summary (a run file? read it with read_run)" % path)
        attrs = _attrs(f)
        paths = attrs.get("paths", [])
        if isinstance(paths, str):  # files before the string array: one line each
            paths = [p for p in paths.split("\n") if p]
        attrs["paths"] = paths
        g = f["runs"]
        index = g["run"][()] if "run" in g else g["index"][()]

        def add(name, d):
            v = _values(d)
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
            add(p, g["values"][p])
        # The CSV's order: the run's outcome, its metrics in their table order, seed, wall time.
        first = ["status", "diverged_time", "reason", "max_abs_e", "rms_e", "max_abs_u", "peak_xbar_norm",
                 "max_integrator_error", "drift", "saturated", "rms_u", "int_e2", "int_u2", "seed", "wall_time"]
        rest = sorted(k for k in g if k not in first and k not in ("run", "index", "values") and
                      isinstance(g[k], h5py.Dataset))
        for k in [k for k in first if k in g] + rest:
            add(k, g[k])
    df = pd.DataFrame(cols, index=pd.Index(index, name="run"))
    df.attrs.update(attrs)
    df.attrs["units"] = units
    return df
