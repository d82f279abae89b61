"""Readers of every file racsim writes (docs/python.md): a run, a sweep summary, a seed
ensemble's /points, a tune, an analysis, and the CSV tables of bound and ablate."""
import collections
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


def _decode(x):
    return x.decode() if isinstance(x, bytes) else x


def _values(d):
    v = d[()]
    if d.dtype.kind == "O" or h5py.check_string_dtype(d.dtype) is not None:
        flat = np.ravel(v)
        # Each distinct string decoded once: a sweep's status and reason have a handful among 10^6
        # rows (docs/scale.md: a tenth of the time of decoding every entry).
        codes, uniques = pd.factorize(flat)
        if (codes < 0).any():  # an entry pandas takes for missing: decode one by one
            v = np.array([_decode(x) for x in flat], dtype=object)
        else:
            v = np.array([_decode(x) for x in uniques], dtype=object)[codes]
        v = v.reshape(d.shape)
    return v


def netcdf_name(path):
    """The name an HDF5 path has in the Datasets the readers return: the groups joined by "__"
    ("error/e" -> "error__e", "/points/q95/max_abs_u" -> "points__q95__max_abs_u"). netCDF names
    cannot hold "/", so these are the names that survive Dataset.to_netcdf; racsim's own names
    never hold "__", so the mapping goes back: name.replace("__", "/")."""
    return path.strip("/").replace("/", "__")


def _dim_name(scale):
    """A dimension's name in the flat Dataset: the root's as they are (time, joint), a group's
    with its group (controller__feedforward__x_bar_column): names differ only across groups."""
    return netcdf_name(scale.name)


def _dims(d, rows):
    """The dimensions of dataset d (from its DIMENSION_LIST). An axis without one (racsim
    0.1.0's files): `time` for the rows of a series, else a name of its own."""
    names = []
    for axis, dim in enumerate(d.dims):
        if len(dim):
            names.append(_dim_name(dim[-1]))
        else:
            names.append("time" if axis == 0 and d.shape[0] == rows else "%s_dim%d" % (netcdf_name(d.name), axis))
    return names


def _kind(f):
    return _text(f.attrs["kind"]) if "kind" in f.attrs else None


def _add(path, data, name, variable, where):
    """data[name] = variable, refusing a second HDF5 object of the same netCDF name."""
    if name in data:
        raise FileError(path, where, "two objects are named %s once '/' is '__'" % name)
    data[name] = variable


def _flat(path, f, rows=None):
    """Every dataset of file f as a variable named by its path (netcdf_name) on the dimensions
    its scales give, every dimension scale as a coordinate, and the root attributes. `rows`: the
    length of /time, the dimension of the rows of a series without scales (racsim 0.1.0)."""
    data, coords, scales = {}, {}, []
    with _reading(path, "/"):
        attrs = _attrs(f)
    sizes = {"time": rows} if rows is not None else {}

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
                _add(path, data, netcdf_name(name), v, "/" + name)

    f.visititems(visit)
    for s in scales:
        with _reading(path, s.name):
            coords[_dim_name(s)] = xr.Variable((_dim_name(s),), _values(s), _attrs(s))
    return data, coords, attrs


def read_run(path):
    """The run file `path` as an xarray.Dataset.

    Every time series is a variable named by its HDF5 path with "__" for "/" ("error__e",
    "input__u"; netcdf_name), on the coordinate `time` and, for a vector, `joint` (1..n) or its
    named columns ("controller__feedforward__x_bar_column"); its attributes are the file's (units or
    column_units, description, columns). The metrics are variables "metrics__<name>" (on
    `joint` when per joint) with their units. The root attributes (scenario, racsim_version,
    seed, status, overrides...) are the Dataset's attributes. ds.to_netcdf(f, engine="h5netcdf")
    writes it back as netCDF-4.
    """
    with _open(path) as f:
        if _kind(f) is not None:
            raise FileError(path, None, "a %s file: read it with %s" % (_kind(f), _READER.get(_kind(f), "its reader")))
        if "racsim_version" not in f.attrs or "time" not in f:
            raise FileError(path, None, "not a racsim run file (no racsim_version attribute or no /time)")
        with _reading(path, "/time"):
            rows = f["time"].shape[0]
        data, coords, attrs = _flat(path, f, rows)
        if "metrics" in f:
            m = f["metrics"].attrs
            for k in m:
                if k.endswith("_units") or k == "units":
                    continue
                with _reading(path, "/metrics attribute " + k):
                    v = np.asarray(m[k])
                    units = _text(m[k + "_units"]) if k + "_units" in m else None
                    # A per-joint metric of several joints is an array (of one joint, a number).
                    _add(path, data, "metrics__" + k, xr.Variable(("joint",) if v.ndim == 1 else (), v,
                                                                 {"units": units} if units else {}), "/metrics")
        with _reading(path, "/"):
            return xr.Dataset(data, coords=coords, attrs=attrs)


def read_analysis(path):
    """The file of racsim analyze -o as an xarray.Dataset: every dataset a variable named by its
    path ("lyapunov__exponents" on `exponent`, "frozen__rho" on `frozen__time`), the state labels
    on `state`; the verdict, lambda_star, rho_max... are the Dataset's attributes (docs/analysis.md)."""
    with _open(path) as f:
        if _kind(f) != "racsim analyze":
            raise FileError(path, None, "not a racsim analyze file (%s)" % _what(f))
        data, coords, attrs = _flat(path, f)
        with _reading(path, "/"):
            return xr.Dataset(data, coords=coords, attrs=attrs)


def _sweep_attrs(path, f):
    """The root attributes of a sweep summary, `paths` as a list of the swept keys: [] for none
    (racsim writes [""] then: `run --seeds` and a sweep of no --grid)."""
    with _reading(path, "/"):
        attrs = _attrs(f)
        paths = attrs.get("paths", [])
        if isinstance(paths, str):  # files before the string array: one line each
            paths = paths.split("\n")
        if isinstance(paths, list):
            paths = [p for p in paths if p != ""] if all(isinstance(p, str) for p in paths) else None
        if not isinstance(paths, list) or not all("/" not in p for p in paths):
            raise FileError(path, "attribute paths of /", "expected a list of scenario key paths")
        attrs["paths"] = paths
    return attrs


# The CSV's order of a run's columns after the swept keys: its outcome, its metrics in their
# table order, seed, wall time; any other dataset (an ensemble's point, member) after them.
_RUN_COLUMNS = ["status", "diverged_time", "reason", "max_abs_e", "rms_e", "max_abs_u", "peak_xbar_norm",
                "max_integrator_error", "drift", "saturated", "rms_u", "int_e2", "int_u2", "hf_u", "seed", "wall_time",
                "lambda_star", "resolution", "rho_max"]


def _runs_frame(path, f, paths):
    """The group /runs of a sweep summary or a tune as a DataFrame, one row per run (index `run`),
    a per-joint column as <name>_1 .. <name>_n; df.attrs["units"]: column -> unit string."""
    cols, units = {}, {}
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
        for col, x in ([("%s_%d" % (name, j + 1), v[:, j]) for j in range(v.shape[1])] if v.ndim == 2 else [(name, v)]):
            cols[col] = x
            if "units" in d.attrs:
                units[col] = _text(d.attrs["units"])

    for p in paths:
        with _reading(path, "/runs/values/" + p):
            d = g["values"][p]
        add(p, d)
    rest = sorted(k for k in g if k not in _RUN_COLUMNS and k not in ("run", "index", "values") and
                  isinstance(g[k], h5py.Dataset))
    for k in [k for k in _RUN_COLUMNS if k in g] + rest:
        add(k, g[k])
    with _reading(path, "/runs"):
        df = pd.DataFrame(cols, index=pd.Index(index, name="run"))
    df.attrs["units"] = units
    return df


def read_sweep(path):
    """The sweep summary `path` (racsim sweep, or racsim run --seeds) as a pandas.DataFrame, one
    row per run, indexed by `run` (the run's index in the grid).

    Columns, as in the CSV beside it: the swept keys by their paths ("controller.adaptation.P"),
    status, diverged_time, reason, the metrics (a per-joint metric as <name>_1 .. <name>_n, as in the CSV),
    seed and wall_time; in a seed ensemble also `point` and `member`. Units: df.attrs["units"] maps a
    column to its unit string (columns without a unit, e.g. status or a gain without one, are absent);
    df.attrs also holds the file's root attributes (scenario, grid, paths: the swept keys, [] for
    none; sweep_id, racsim_version). NaN marks a metric that is undefined (a failed or timed-out run)
    and diverged_time unless diverged. Note that pandas drops df.attrs in many operations: take the
    units first. An ensemble's statistics per point: read_points.
    """
    with _open(path) as f:
        if _kind(f) != "racsim sweep":
            raise FileError(path, None, "not a racsim sweep summary (%s)" % _what(f))
        attrs = _sweep_attrs(path, f)
        df = _runs_frame(path, f, attrs["paths"])
    units = df.attrs["units"]
    df.attrs.update(attrs)
    df.attrs["units"] = units
    return df


def _what(f):
    k = _kind(f)
    if k is None:
        return "a run file? read it with read_run" if "racsim_version" in f.attrs else "no kind attribute"
    return "a %s file: read it with %s" % (k, _READER.get(k, "its reader"))


def _point_vars(path, g, npoint, names, dims_of):
    """Variables of the datasets `names` of group g, each on `point` (its first axis)."""
    out = {}
    for k in names:
        d = g[k]
        with _reading(path, d.name):
            v = _values(d)
            if v.ndim == 0 or v.shape[0] != npoint:
                raise FileError(path, d.name, "expected %d rows (one per point), found shape %s" % (npoint, v.shape))
            out[k] = xr.Variable(dims_of(d, v), v, _attrs(d))
    return out


def _points_coords(path, g):
    """The `point` coordinate of a /points group and the swept values on it (named by their paths)."""
    with _reading(path, g.name + "/point"):
        if not isinstance(g.get("point"), h5py.Dataset):
            raise FileError(path, g.name + "/point", "missing, or not a dataset")
        point = g["point"][()]
        if point.ndim != 1 or point.dtype.kind not in "iu":
            raise FileError(path, g.name + "/point", "expected integers of rank 1, found %s of shape %s"
                            % (point.dtype, point.shape))
    coords = {"point": xr.Variable(("point",), point, _attrs(g["point"]))}
    if isinstance(g.get("values"), h5py.Group):
        coords.update(_point_vars(path, g["values"], len(point), list(g["values"]), lambda d, v: ("point",)))
    return coords


def _quantile_vars(path, g, npoint, coords):
    """The variables of a /points group whose quantiles are the dimension /points/quantile: the
    counts and P(diverged) on point, every metric and diverged_time on (point, quantile[, joint])."""
    with _reading(path, g.name + "/quantile"):
        q = g["quantile"]
        if q.ndim != 1 or q.dtype.kind != "f":
            raise FileError(path, q.name, "expected the quantile levels, doubles of rank 1, found %s of shape %s"
                            % (q.dtype, q.shape))
        coords["quantile"] = xr.Variable(("quantile",), q[()], _attrs(q))
    nq = coords["quantile"].shape[0]
    if isinstance(g.get("quantile_name"), h5py.Dataset):
        with _reading(path, g.name + "/quantile_name"):
            names = np.array([_text(x) for x in g["quantile_name"][()]], dtype=object)
            if names.shape != (nq,):
                raise FileError(path, g.name + "/quantile_name", "expected %d names, found %s" % (nq, names.shape))
            coords["quantile_name"] = xr.Variable(("quantile",), names)
    names = [k for k in g if isinstance(g[k], h5py.Dataset) and k not in ("point", "quantile", "quantile_name")]

    def dims_of(d, v):
        if v.ndim == 1:
            return ("point",)
        if v.shape[1] != nq:
            raise FileError(path, d.name, "expected %d quantiles on axis 1, found shape %s" % (nq, v.shape))
        return ("point", "quantile", "joint")[:v.ndim]
    return _point_vars(path, g, npoint, names, dims_of)


def _quantile_groups(path, g, npoint, coords):
    """The variables of a /points group of racsim up to 0.1.0+8645def: a group per quantile (min, q05, q50,
    q95, max) with its level, stacked into the quantile dimension."""
    counts = [k for k in g if isinstance(g[k], h5py.Dataset) and k != "point"]
    data = _point_vars(path, g, npoint, counts, lambda d, v: ("point", "joint")[:v.ndim])
    groups = []
    for k in g:
        if isinstance(g[k], h5py.Group) and k != "values":
            with _reading(path, g[k].name):
                if "level" not in g[k].attrs:
                    raise FileError(path, g[k].name, "a quantile group without its level attribute")
                groups.append((float(np.asarray(g[k].attrs["level"])), k))
    groups.sort()
    if len({q for q, _ in groups}) != len(groups):
        raise FileError(path, "/points", "two quantile groups of the same level")
    coords["quantile"] = xr.Variable(("quantile",), np.array([q for q, _ in groups]),
                                     {"long_name": "quantile level over the members"})
    coords["quantile_name"] = xr.Variable(("quantile",), np.array([n for _, n in groups], dtype=object))
    metrics = sorted(set().union(*(set(g[n]) for _, n in groups))) if groups else []
    for m in metrics:
        per_q = []
        for _, n in groups:
            if m not in g[n]:
                raise FileError(path, "%s/%s" % (g[n].name, m), "missing (the other quantile groups have it)")
            per_q.append(_point_vars(path, g[n], npoint, [m], lambda d, v: ("point",) + ("joint",) * (v.ndim - 1))[m])
        with _reading(path, "/points/*/" + m):
            stacked = xr.Variable.concat(per_q, "quantile")
            _add(path, data, m, stacked.transpose("point", "quantile", *stacked.dims[2:]), "/points/*/" + m)
    return data


def read_points(path):
    """The statistics of a seed ensemble (racsim run --seeds N, racsim sweep --seeds N: the group
    /points) as an xarray.Dataset on point x quantile x joint.

    Coordinates: `point` (the grid point), the swept keys on `point` by their paths
    ("controller.lambda"), `quantile` (the levels 0, 0.05, 0.5, 0.95, 1) with `quantile_name`
    beside it (min, q05, q50, q95, max), `joint`. Variables: completed, diverged,
    failed (counts of members), p_diverged with its Wilson 95 % interval p_diverged_lo,
    p_diverged_hi (on point); every metric and diverged_time on (point, quantile[, joint]), with its
    units. ds.attrs: the file's root attributes (paths as in read_sweep).
        ds["max_abs_u"].sel(quantile=0.95, joint=1)
    """
    with _open(path) as f:
        if _kind(f) != "racsim sweep":
            raise FileError(path, None, "not a racsim sweep summary (%s)" % _what(f))
        attrs = _sweep_attrs(path, f)
        if not isinstance(f.get("points"), h5py.Group):
            raise FileError(path, "/points", "missing: a sweep without --seeds has no ensemble statistics "
                            "(read its runs with read_sweep)")
        g = f["points"]
        coords = _points_coords(path, g)
        npoint = coords["point"].shape[0]
        if "joint" in f:
            with _reading(path, "/joint"):
                coords["joint"] = xr.Variable(("joint",), f["joint"][()], _attrs(f["joint"]))
        if isinstance(g.get("quantile"), h5py.Dataset):  # the quantile a dimension (racsim after 0.1.0+8645def)
            data = _quantile_vars(path, g, npoint, coords)
        else:  # one group per quantile, with its level
            data = _quantile_groups(path, g, npoint, coords)
        with _reading(path, "/points"):
            return xr.Dataset(data, coords=coords, attrs=attrs)


Ensemble = collections.namedtuple("Ensemble", "runs points")
Ensemble.__doc__ = """A seed ensemble (racsim run --seeds, racsim sweep --seeds): `runs` the DataFrame
of every member run (read_sweep), `points` the statistics per grid point (read_points)."""


def read_ensemble(path):
    """The seed ensemble `path` as an Ensemble(runs=read_sweep(path), points=read_points(path))."""
    return Ensemble(read_sweep(path), read_points(path))


Tune = collections.namedtuple("Tune", "points runs best attrs")
Tune.__doc__ = """A tune (racsim tune -o TUNE.h5): `points` every evaluated point as an xarray.Dataset on
`point` (generation, feasible, objective, violation, reason, unit on (point, param), the tuned keys
by their paths), `runs` the member runs as a DataFrame (read_sweep's columns), `best` the best
point's attributes as a dict (point, feasible, objective, assignments, scenario, each key's value),
`attrs` the file's root attributes."""


def read_tune(path):
    """The tune file `path` as a Tune(points, runs, best, attrs)."""
    with _open(path) as f:
        if _kind(f) != "racsim tune":
            raise FileError(path, None, "not a racsim tune file (%s)" % _what(f))
        with _reading(path, "/"):
            attrs = _attrs(f)
        if not isinstance(f.get("points"), h5py.Group):
            raise FileError(path, "/points", "missing, or not a group")
        g = f["points"]
        coords = _points_coords(path, g)
        if isinstance(g.get("param"), h5py.Dataset):
            with _reading(path, "/points/param"):
                coords["param"] = xr.Variable(("param",), _values(g["param"]), _attrs(g["param"]))
        keys = [str(k) for k in coords["param"].values] if "param" in coords else []
        names = [k for k in g if isinstance(g[k], h5py.Dataset) and k not in ("point", "param")]
        data = _point_vars(path, g, coords["point"].shape[0], names, lambda d, v: ("point", "param")[:v.ndim])
        with _reading(path, "/points"):
            points = xr.Dataset(data, coords=coords, attrs=attrs)
        runs = _runs_frame(path, f, keys)
        if not isinstance(f.get("best"), h5py.Group):
            raise FileError(path, "/best", "missing, or not a group")
        with _reading(path, "/best"):
            best = _attrs(f["best"])
    return Tune(points, runs, best, attrs)


_TEXT = ("grid_units", "param", "param_units", "note", "table", "variant", "removed", "status", "reason")


def _csv(path, expect, what):
    """The CSV `path` of racsim's: a blank cell is NaN in a column of numbers, "" in one of text."""
    if not os.path.isfile(path):
        raise FileError(path, None, "cannot open: no such file")
    with _reading(path, None):
        df = pd.read_csv(path, float_precision="round_trip", keep_default_na=False, na_values=["", "nan", "NaN"])
        for c in df.columns:
            if df[c].dtype == object or c in _TEXT:
                df[c] = df[c].fillna("").astype(str) if c in _TEXT else df[c].fillna("")
    missing = [c for c in expect if c not in df.columns]
    if missing:
        raise FileError(path, None, "not a racsim %s table (no column %s)" % (what, ", ".join(missing)))
    return df


# The columns of bound's CSV that are values of the searched key (in its unit).
_VALUE_COLUMNS = ("critical", "bounded", "unbounded", "critical_lo", "critical_hi", "predicted", "predicted_stable",
                  "predicted_unstable")


def read_bound(path):
    """The CSV of racsim bound -o as a pandas.DataFrame, one row per outer grid point (index
    `index`): the outer keys by their paths, param, critical, bounded, unbounded (NaN when there is
    no transition in [lo, hi]), rising, runs, failed, note, and what --seeds, --predict add.
    df.attrs["paths"]: the outer keys; df.attrs["units"]: column -> unit (the outer keys' from
    grid_units; critical, bounded, unbounded, critical_lo, critical_hi, predicted, predicted_stable
    and predicted_unstable from param_units; a key without a unit, a gain, is absent).
    """
    df = _csv(path, ["index", "grid_units", "param", "param_units", "critical", "bounded", "unbounded"], "bound")
    df = df.set_index("index")
    cols = list(df.columns)
    paths = cols[:cols.index("grid_units")]
    units = {}
    for _, row in df.iterrows():
        for p, u in zip(paths, row["grid_units"].split(";") if paths else []):
            if u:
                units[p] = u
        pu = set(row["param_units"].split(";"))  # several keys searched: one unit if they share it
        pu = pu.pop() if len(pu) == 1 else ""
        if pu:
            for c in cols:
                if c in _VALUE_COLUMNS:
                    units[c] = pu
    df.attrs["paths"] = paths
    df.attrs["units"] = units
    return df


def read_ablation(path):
    """The CSV of racsim ablate -o as a pandas.DataFrame, one row per variant in the table's order:
    table (full, single, elimination), variant, removed (the blocks, ';' between them), status,
    reason, objective, objective_ratio, the metrics (per joint as <name>_1 .. <name>_n), the
    controller's CPU time per control step (median, min, max; s) and the clock overhead (s)."""
    return _csv(path, ["table", "variant", "removed", "status", "objective"], "ablate")


_READER = {"racsim sweep": "read_sweep (its /points: read_points)", "racsim tune": "read_tune",
           "racsim analyze": "read_analysis"}
