"""The run and sweep files as netCDF-4 readers see them (issue 11, item 1; docs/output.md,
"Dimensions"): opened with xarray's h5netcdf engine and with pandas, `time` the coordinate of
every time series, the sweep's `run` dimension shared by every per-run dataset, and every
units attribute parsed by pint. Each check walks every dataset with h5py, so a series added
later without its dimension or with a prose unit fails here."""
import ctypes
import json
import os

import h5py
import numpy as np
import pandas as pd
import pint
import pytest
import xarray as xr

from conftest import racsim, scenario

# pint's default registry knows every unit racsim writes (rad, N, m, kg, s, "1"); nothing is
# defined here, so a unit it cannot parse is a failure, not a gap in the test.
UREG = pint.UnitRegistry()


class Udunits:
    """UDUNITS-2 (Debian's libudunits2-0, with udunits-bin), the netCDF tools' units library,
    through ctypes. A unit is right when UDUNITS parses it and converts it to pint's SI base
    form with pint's factor: both libraries read the same quantity from the string. (UDUNITS
    reads "(N*m*rad)^0.5/s" as 0.5 Hz without an error: a parse alone proves nothing.)"""

    def __init__(self):
        self.lib = lib = ctypes.CDLL("libudunits2.so.0")
        lib.ut_set_error_message_handler.restype = ctypes.c_void_p
        lib.ut_set_error_message_handler.argtypes = [ctypes.c_void_p]
        lib.ut_set_error_message_handler(ctypes.cast(lib.ut_ignore, ctypes.c_void_p))
        lib.ut_read_xml.restype = ctypes.c_void_p
        lib.ut_read_xml.argtypes = [ctypes.c_char_p]
        lib.ut_parse.restype = ctypes.c_void_p
        lib.ut_parse.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int]
        lib.ut_are_convertible.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
        lib.ut_get_converter.restype = ctypes.c_void_p
        lib.ut_get_converter.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
        lib.cv_convert_double.restype = ctypes.c_double
        lib.cv_convert_double.argtypes = [ctypes.c_void_p, ctypes.c_double]
        self.system = lib.ut_read_xml(None)
        assert self.system, "UDUNITS-2 could not read its unit database"

    def wrong(self, u):
        """Why u is not the quantity pint reads in it (None when it is)."""
        q = UREG.Quantity(1) if u == "1" else (1 * UREG.parse_units(u)).to_base_units()
        base = "{:~C}".format(q.units) or "1"
        a = self.lib.ut_parse(self.system, u.encode(), 0)
        b = self.lib.ut_parse(self.system, base.encode(), 0)
        if not a or not b:
            return "UDUNITS cannot parse %r" % (u if not a else base)
        if not self.lib.ut_are_convertible(a, b):
            return "UDUNITS does not convert it to pint's %s" % base
        f = self.lib.cv_convert_double(self.lib.ut_get_converter(a, b), 1.0)
        if abs(f - q.magnitude) > 1e-12 * abs(q.magnitude):
            return "UDUNITS reads %g %s, pint %g %s" % (f, base, q.magnitude, base)
        return None


UDUNITS = Udunits()


def datasets(f):
    out = []
    f.visititems(lambda n, o: out.append(o) if isinstance(o, h5py.Dataset) else None)
    assert out, "no datasets"
    return out


def groups(f):
    out = ["/"]
    f.visititems(lambda n, o: out.append("/" + n) if isinstance(o, h5py.Group) else None)
    return out


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def unit_attributes(f):
    """Every units attribute of the file: `units`, `<name>_units` and the per-column `column_units`."""
    found = []

    def add(where, obj):
        for k, v in obj.attrs.items():
            if k == "units" or k.endswith("_units"):
                vals = [text(x) for x in np.ravel(v)] if isinstance(v, np.ndarray) else [text(v)]
                found.extend((where + "@" + k, u) for u in vals)

    add("/", f)
    f.visititems(lambda n, o: add("/" + n, o))
    return found


def parse_all(f):
    units = unit_attributes(f)
    assert units, "no units attributes at all"
    bad = []
    for where, u in units:
        try:
            UREG.parse_expression(u) if u == "1" else UREG.parse_units(u)
        except Exception as e:  # noqa: BLE001 (pint raises several kinds)
            bad.append("%s = %r (%s)" % (where, u, e))
    assert not bad, "units that pint cannot parse:\n" + "\n".join(bad)
    bad = ["%s = %r: %s" % (where, u, UDUNITS.wrong(u)) for where, u in units if UDUNITS.wrong(u)]
    assert not bad, "units that UDUNITS-2 reads otherwise than pint:\n" + "\n".join(bad)
    return units


def dims_of(d):
    return [dim[-1].name if len(dim) else None for dim in d.dims]


@pytest.mark.parametrize("kind", ["default", "ch4", "ch6", "puma", "str", "mrac"])
def test_run_file_time_is_the_coordinate_of_every_series(run_files, kind):
    with h5py.File(run_files[kind], "r") as f:
        rows = f["time"].shape[0]
        assert h5py.h5ds.is_scale(f["time"].id) and text(f["time"].attrs["NAME"]) == "time"
        for d in datasets(f):
            if h5py.h5ds.is_scale(d.id) or d.name.startswith("/metrics/"):  # a coordinate; a run's numbers
                continue
            dims = dims_of(d)
            assert None not in dims, "%s: an axis without a dimension scale" % d.name
            assert dims[0] == "/time" and d.shape[0] == rows, "%s is not on /time" % d.name
            for axis, scale in enumerate(dims):
                s = f[scale]
                assert s.shape == (d.shape[axis],), "%s axis %d: scale %s of %s" % (d.name, axis, scale, s.shape)
                # netCDF-4: a dimension is visible in its group and below (h5netcdf and netCDF-C resolve it so).
                group = scale.rsplit("/", 1)[0] + "/"
                assert d.name.startswith(group), "%s uses %s, not visible from its group" % (d.name, scale)
            if "columns" in d.attrs:
                names = [text(x) for x in d.attrs["columns"]]
                assert isinstance(d.attrs["columns"], np.ndarray) and len(names) == d.shape[1], d.name
                assert [text(x) for x in f[dims[1]][()]] == names, "%s: coordinate != columns" % d.name
            assert ("units" in d.attrs) != ("column_units" in d.attrs), "%s: units xor column_units" % d.name
            if "column_units" in d.attrs:
                assert len(d.attrs["column_units"]) == d.shape[1], d.name


@pytest.mark.parametrize("kind", ["default", "ch6", "puma", "str", "mrac"])
def test_run_file_metrics_are_variables_on_the_joint_dimension(run_files, kind):
    """CF: every metric a variable of /metrics, a per-joint one on the root's joint (made for a
    one-joint plant too), a whole-run one a scalar; units and long_name on each; no attributes."""
    with h5py.File(run_files[kind], "r") as f:
        g = f["metrics"]
        assert not [k for k in g.attrs], "metrics left as attributes: %s" % list(g.attrs)
        joints = f["joint"].shape[0]
        assert joints == (6 if kind == "puma" else 1 if kind in ("str", "mrac") else 2)
        per_joint = {"max_abs_e", "rms_e", "max_abs_u", "rms_u", "int_e2", "int_u2", "hf_u"}
        whole = {"peak_xbar_norm", "max_integrator_error", "drift", "saturated"}
        assert set(g) == per_joint | whole
        for k in per_joint:
            assert g[k].shape == (joints,) and dims_of(g[k]) == ["/joint"], k
        for k in whole:
            assert g[k].shape == () and g[k].dims == () or len(g[k].dims) == 0, k
        for k in g:
            assert text(g[k].attrs["units"]) and text(g[k].attrs["long_name"]), k
    ds = xr.open_dataset(run_files[kind], engine="h5netcdf", group="metrics")
    assert ds["max_abs_e"].dims == ("joint",) and ds["drift"].dims == ()
    ds.close()


@pytest.mark.parametrize("kind", ["default", "ch4", "ch6", "puma", "str", "mrac"])
def test_run_file_opens_in_xarray_h5netcdf_with_time_coordinate(run_files, kind):
    path = run_files[kind]
    with h5py.File(path, "r") as f:
        gs = groups(f)
        series = {d.name for d in datasets(f) if not h5py.h5ds.is_scale(d.id)}
        rows = f["time"].shape[0]
    root = xr.open_dataset(path, engine="h5netcdf")
    assert "time" in root.coords and root.sizes["time"] == rows
    seen = set()
    for g in gs:
        ds = xr.open_dataset(path, engine="h5netcdf", group=g)  # raises on a dataset without dimensions
        for name, v in ds.data_vars.items():
            seen.add(g.rstrip("/") + "/" + name)
            if g == "/metrics":  # a run's numbers: per joint, or one
                assert v.dims in ((), ("joint",)), "%s/%s: dims %s" % (g, name, v.dims)
            else:
                assert v.dims[0] == "time", "%s/%s: dims %s" % (g, name, v.dims)
        # Joined with the root's coordinates (a child group sees its parent's dimensions).
        merged = xr.merge([root.coords.to_dataset(), ds])
        for name, v in ds.data_vars.items():
            if g == "/metrics":
                continue
            np.testing.assert_array_equal(merged[name]["time"].values, root["time"].values)
        ds.close()
    assert seen >= series, "series xarray did not see: %s" % sorted(series - seen)
    root.close()


@pytest.mark.parametrize("kind", ["default", "ch6", "str"])
def test_run_file_units_parse_with_pint(run_files, kind):
    with h5py.File(run_files[kind], "r") as f:
        units = dict(parse_all(f))
        assert units["/error/e@units"] == ("m" if kind == "str" else "rad")
        assert UREG.parse_units(units["/input/u@units"]).dimensionality == UREG.parse_units(
            "N" if kind == "str" else "N*m").dimensionality
        if kind != "str":  # the estimates' columns in their own units, one each
            cu = [text(x) for x in f["controller/feedforward/x_bar"].attrs["column_units"]]
            assert UREG.parse_units(cu[0]).dimensionality == UREG.parse_units("kg*m^2").dimensionality
        assert units["/metrics/max_abs_e@units"] == units["/error/e@units"]
        assert units["/metrics/max_abs_u@units"] == units["/input/u@units"]
        assert units["/metrics/drift@units"] == "1/s"


def test_every_run_file_units_parse(run_files):
    for path in run_files.values():
        with h5py.File(path, "r") as f:
            parse_all(f)


def test_time_series_to_pandas(run_files):
    root = xr.open_dataset(run_files["default"], engine="h5netcdf")
    ds = xr.open_dataset(run_files["default"], engine="h5netcdf", group="error")
    df = xr.merge([root.coords.to_dataset(), ds])["e"].to_pandas()  # time x joint, with the root's coordinates
    np.testing.assert_array_equal(df.index.values, root["time"].values)
    assert isinstance(df, pd.DataFrame) and df.index.name == "time" and df.columns.name == "joint"
    assert list(df.columns) == [1, 2]


def assert_group_on_dimension(f, group, dim, some):
    """Every dataset below /group is on the dimension /group/dim (rows) and, when 2-D, the
    root's joint; `some` is a subgroup that must hold some of them."""
    scale = f[group + "/" + dim]
    assert h5py.h5ds.is_scale(scale.id) and text(scale.attrs["NAME"]) == dim
    on_quantile = ("/%s/quantile" % group, "/%s/quantile_name" % group)  # an ensemble's quantile dimension
    below = [d for d in datasets(f) if d.name.startswith("/%s/" % group) and d.name != scale.name
             and d.name not in on_quantile]
    assert any(d.name.startswith("/%s/%s/" % (group, some)) for d in below)
    for d in below:
        dims = dims_of(d)
        assert dims[0] == scale.name, "%s is not on the %s dimension (%s)" % (d.name, dim, dims)
        if d.ndim == 2 and dims[1] != "/%s/quantile" % group:
            assert dims[1] == "/joint" and d.shape[1] == int(f.attrs["joints"]), d.name
        if d.ndim == 3:
            assert dims[1:] == ["/%s/quantile" % group, "/joint"] and d.shape[2] == int(f.attrs["joints"]), d.name


def test_sweep_file_run_dimension_shared_by_every_per_run_dataset(sweep_file):
    with h5py.File(sweep_file, "r") as f:
        n = int(f.attrs["rows"])
        assert n == 6
        assert_group_on_dimension(f, "runs", "run", "values")
        paths = f.attrs["paths"]
        assert isinstance(paths, np.ndarray) and sorted(text(p) for p in paths) == [
            "controller.adaptation.P", "integrator.method", "metrics.settle_time"]
        assert np.isnan(f["runs/diverged_time"].attrs["_FillValue"])
        parse_all(f)
        assert text(f["runs/values/metrics.settle_time"].attrs["units"]) == "s"
        assert "units" not in f["runs/values/controller.adaptation.P"].attrs  # a gain: no unit of its own


def test_sweep_file_in_xarray_and_pandas(sweep_file):
    runs = xr.open_dataset(sweep_file, engine="h5netcdf", group="runs")
    values = xr.open_dataset(sweep_file, engine="h5netcdf", group="runs/values")
    assert "run" in runs.coords and runs.sizes["run"] == 6
    for v in list(runs.data_vars.values()) + list(values.data_vars.values()):
        assert v.dims[0] == "run", v.name
    both = xr.merge([runs, values])  # one table: the values beside the metrics, on the same runs
    df = both.drop_dims("joint").to_dataframe()
    assert df.index.name == "run" and len(df) == 6
    assert set(df["integrator.method"]) == {"rk4", "rk45"}
    assert (df["status"] == "completed").all()


def test_timed_out_runs_have_nan_metrics(timed_out_sweep):
    runs = xr.open_dataset(timed_out_sweep, engine="h5netcdf", group="runs")
    assert list(runs["status"].values) == ["timed_out", "timed_out"]
    for name in ("max_abs_e", "rms_e", "peak_xbar_norm", "drift", "diverged_time"):
        assert np.isnan(runs[name].values).all(), name
    with h5py.File(timed_out_sweep, "r") as f:
        assert np.isnan(f["runs/max_abs_e"].attrs["_FillValue"])
        parse_all(f)


def test_ensemble_points_on_the_point_dimension(ensemble_file):
    with h5py.File(ensemble_file, "r") as f:
        assert int(f.attrs["seeds"]) == 3
        assert list(f["points/point"][()]) == [0, 1]
        assert_group_on_dimension(f, "points", "point", "values")
        g = f["points"]
        assert h5py.h5ds.is_scale(g["quantile"].id) and list(g["quantile"][()]) == [0, 0.05, 0.5, 0.95, 1]
        assert [text(x) for x in g["quantile_name"][()]] == ["min", "q05", "q50", "q95", "max"]
        assert dims_of(g["quantile_name"]) == ["/points/quantile"]
        assert not [k for k in g if isinstance(g[k], h5py.Group) and k != "values"], "quantile groups left"
        assert list(f["runs/point"][()]) == [0, 0, 0, 1, 1, 1]
        assert list(f["runs/member"][()]) == [0, 1, 2, 0, 1, 2]
        parse_all(f)  # every units of /runs and /points
    points = xr.open_dataset(ensemble_file, engine="h5netcdf", group="points")
    assert points.sizes["point"] == 2 and "p_diverged" in points
    assert points["max_abs_u"].dims == ("point", "quantile", "joint")
    assert points["diverged_time"].dims == ("point", "quantile")
    assert float(points["max_abs_u"].sel(quantile=0.95).max()) > 0


def test_tune_file_points_on_the_point_dimension(tmp_path):
    out = str(tmp_path / "tune.h5")
    racsim("tune", scenario("design/pd_double_integrator.yaml"), "--param", "controller.lambda=log(0.1,100)",
           "--param", "controller.feedback.K1=log(1,1000)", "--max-evals", "6", "-j", "2", "-q", "-o", out)
    with h5py.File(out, "r") as f:
        below = [d for d in datasets(f) if d.name.startswith("/points/") and d.name not in ("/points/point", "/points/param")]
        assert any(d.name.startswith("/points/values/") for d in below)
        for d in below:
            dims = dims_of(d)
            assert dims[0] == "/points/point", "%s is not on the point dimension (%s)" % (d.name, dims)
        assert dims_of(f["points/unit"])[1] == "/points/param"
        assert [text(k) for k in f["points/param"][()]] == ["controller.lambda", "controller.feedback.K1"]
        parse_all(f)  # every units of /points and /runs
    points = xr.open_dataset(out, engine="h5netcdf", group="points")
    assert points["unit"].dims == ("point", "param") and points.sizes["point"] >= 6


def test_integral_action_is_a_torque_in_both_unit_libraries(tmp_path):
    """The PID's integral is logged as its action K2 f in N*m: f itself is in sqrt(N*m*rad) (K2 in
    sqrt(N*m/rad)), which UDUNITS cannot write; the old string carried a stray 1/s as well."""
    out = str(tmp_path / "pid.h5")
    racsim("run", scenario("thesis/ch5_pd.yaml"), "--set", "expect={}", "--set", "duration=0.2",
           "--set", "controller.scheme=pid", "--set", "controller.integral.K2=5", "-q", "-o", out)
    with h5py.File(out, "r") as f:
        unit = text(f["controller/integral/u"].attrs["units"])
        assert np.abs(f["controller/integral/u"][()]).max() > 0  # the action, logged as it acts
        parse_all(f)
    assert UREG.parse_units(unit).dimensionality == UREG.parse_units("N*m").dimensionality, unit
    assert UDUNITS.wrong("(N*m*rad)^0.5/s")  # the check tells the old string from a torque


def test_analysis_file_units(tmp_path):
    out = str(tmp_path / "a.h5")
    racsim("analyze", scenario("analysis/msd_pd_delay.yaml"), "--set", "duration=1", "-q", "-o", out)
    with h5py.File(out, "r") as f:
        parse_all(f)


def assert_cf(f):
    """CF-1.10 as racsim states it: the root's Conventions, a long_name on every variable that
    has a description, the time coordinate's axis and standard_name."""
    assert text(f.attrs["Conventions"]) == "CF-1.10"
    missing = [d.name for d in datasets(f) if "description" in d.attrs and "long_name" not in d.attrs]
    assert not missing, "variables without long_name: %s" % missing
    if "time" in f:
        assert text(f["time"].attrs["axis"]) == "T" and text(f["time"].attrs["standard_name"]) == "time"
        assert text(f["time"].attrs["units"]) == "s"


def test_every_file_kind_states_cf_conventions(run_files, sweep_file, ensemble_file, tmp_path):
    files = list(run_files.values()) + [sweep_file, ensemble_file]
    files.append(str(tmp_path / "a.h5"))
    racsim("analyze", scenario("analysis/msd_pd_delay.yaml"), "--set", "duration=1", "-q", "-o", files[-1])
    files.append(str(tmp_path / "t.h5"))
    racsim("tune", scenario("design/pd_double_integrator.yaml"), "--param", "controller.feedback.K1=log(1,1000)",
           "--max-evals", "3", "-j", "2", "-q", "-o", files[-1])
    for path in files:
        with h5py.File(path, "r") as f:
            assert_cf(f)
    ds = xr.open_dataset(run_files["default"], engine="h5netcdf", group="error")
    assert ds["e"].attrs["long_name"]  # what xarray shows as the variable's name


def csv_units(csv_path):
    """The units of a CSV summary's columns from its CSVW sidecar (<csv>-metadata.json), by header."""
    with open(csv_path + "-metadata.json") as m:
        meta = json.load(m)
    assert meta["@context"] == "http://www.w3.org/ns/csvw"
    assert meta["url"] == os.path.basename(csv_path)
    cols = meta["tableSchema"]["columns"]
    return cols, {c["titles"]: c.get("schema:unitText") for c in cols}


@pytest.mark.parametrize("which", ["sweep_file", "ensemble_file"])
def test_csv_units_in_its_csvw_sidecar(request, which):
    """Every column of the CSV summary described in the sidecar, in the CSV's order; the units
    those of the HDF5 summary's datasets, read alike by pint and UDUNITS-2."""
    h5 = request.getfixturevalue(which)
    csv = h5[:-3] + ".csv"
    cols, units = csv_units(csv)
    header = pd.read_csv(csv, nrows=0).columns.tolist()
    assert [c["titles"] for c in cols] == header
    assert all(c["dc:description"] for c in cols)
    with h5py.File(h5, "r") as f:
        joints = int(f.attrs["joints"])
        for name in ("max_abs_e", "max_abs_u", "int_u2", "hf_u"):
            for j in range(1, joints + 1):
                assert units["%s_%d" % (name, j)] == text(f["runs/" + name].attrs["units"]), name
        for name in ("drift", "saturated", "diverged_time", "wall_time"):
            assert units[name] == text(f["runs/" + name].attrs["units"]), name
        for p in (text(x) for x in np.ravel(f.attrs["paths"])):
            if p:
                want = f["runs/values/" + p].attrs.get("units")
                assert units[p] == (text(want) if want is not None else None), p
    assert units["index"] is None and units["status"] is None and units["seed"] is None
    for name, u in units.items():
        if u is not None:
            UREG.parse_expression(u) if u == "1" else UREG.parse_units(u)
            assert not UDUNITS.wrong(u), "%s: %r" % (name, u)


def test_merge_writes_the_csv_sidecar(tmp_path):
    """The merged summary's CSV has its sidecar too, equal to the unsharded sweep's."""
    args = [scenario("thesis/ch3_slotine_single_zero.yaml"), "--grid", "controller.adaptation.P=5,10,20",
            "--set", "duration=0.1", "--set", "expect={}", "-q"]
    racsim("sweep", *args, "-o", str(tmp_path / "whole.h5"))
    for k in (1, 2):
        racsim("sweep", *args, "--shard", "%d/2" % k, "-o", str(tmp_path / ("s%d.h5" % k)))
    racsim("merge", str(tmp_path / "s1.h5"), str(tmp_path / "s2.h5"), "-o", str(tmp_path / "merged.h5"))
    whole, merged = (csv_units(str(tmp_path / n))[0] for n in ("whole.csv", "merged.csv"))
    assert merged == whole and any(c.get("schema:unitText") == "rad" for c in merged)


TOOL_ARM = """name: tool{n}
duration: 0.05
plant:
  type: serial
  dh: [{dh}]
  links: [{links}]
  tool: {{link: link{n}, xyz: [0.1, 0, 0]}}
trajectory: [{traj}]
controller: {{scheme: pd, lambda: 20, feedback: {{K1: [{k1}]}}}}
expect: {{}}
"""


@pytest.mark.parametrize("n", [1, 3])
def test_tool_frame_series_are_not_on_the_joint_dimension(tmp_path, n):
    """A tool's x, y, z (and R11..R33) have coordinates of their own: on a three-joint arm they
    were put on `joint`, and a one-joint arm's run failed at its end (the metrics' joint count)."""
    yaml = tmp_path / ("tool%d.yaml" % n)
    yaml.write_text(TOOL_ARM.format(n=n, dh=", ".join(["[0, 0.4, 0]"] * n), links=", ".join(["{m: 5}"] * n),
                                    traj=", ".join(["{cos: [{b: 1, omega: 3}]}"] * n), k1=", ".join(["100"] * n)))
    out = str(tmp_path / ("tool%d.h5" % n))
    racsim("run", str(yaml), "-q", "-o", out)
    with h5py.File(out, "r") as f:
        assert f["joint"].shape == (n,)
        assert dims_of(f["plant/tool_p"]) == ["/time", "/plant/tool_p_column"]
        assert [text(x) for x in f["plant/tool_p_column"][()]] == ["x", "y", "z"]
        assert dims_of(f["plant/tool_R"]) == ["/time", "/plant/tool_R_column"]
        assert dims_of(f["metrics/max_abs_e"]) == ["/joint"] and f["metrics/max_abs_e"].shape == (n,)
        if n > 1:
            assert dims_of(f["plant/q"]) == ["/time", "/joint"]
