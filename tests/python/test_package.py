"""The Python package python/racsim (issue 11, item 2): read_run, read_sweep and run, against
the files racsim writes and the numbers h5py reads from them directly."""
import os
import subprocess
import sys

import h5py
import numpy as np
import pandas as pd
import pytest
import xarray as xr

import racsim
from conftest import RACSIM, scenario


def test_read_run_every_series_on_time(run_files):
    for kind, path in run_files.items():
        ds = racsim.read_run(path)
        assert isinstance(ds, xr.Dataset)
        with h5py.File(path, "r") as f:
            series = []
            f.visititems(lambda n, o: series.append(n) if isinstance(o, h5py.Dataset) and
                         not h5py.h5ds.is_scale(o.id) and not n.startswith("metrics/") else None)
            for name in series:
                var = racsim.netcdf_name(name)  # "error/e" is "error__e"
                assert var == name.replace("/", "__") and var in ds, "%s: %s missing" % (kind, name)
                assert ds[var].dims[0] == "time", (kind, name, ds[var].dims)
                np.testing.assert_array_equal(ds[var].values, f[name][()])  # the same bits
                assert ds[var].attrs.get("units") or ds[var].attrs.get("column_units"), (kind, name)
            np.testing.assert_array_equal(ds["time"].values, f["time"][()])
            for a in ("scenario", "racsim_version", "seed", "status", "scenario_name"):
                assert a in ds.attrs, (kind, a)
            assert ds.attrs["seed"] == int(f.attrs["seed"])
            for name in f["metrics"]:  # variables of the run's numbers, on joint or scalars
                var = ds["metrics__" + name]
                np.testing.assert_array_equal(var.values, f["metrics/" + name][()])
                assert var.dims == (("joint",) if f["metrics/" + name].ndim else ()), (kind, name)
            assert ds["metrics__max_abs_e"].attrs["units"] == ("m" if kind in ("str", "mrac") else "rad")


def test_read_run_coordinates_select(run_files):
    ds = racsim.read_run(run_files["default"])
    assert list(ds["joint"].values) == [1, 2]
    e2 = ds["error__e"].sel(joint=2)
    np.testing.assert_array_equal(e2.values, ds["error__e"].values[:, 1])
    x = ds["controller__feedforward__x_bar"]
    assert x.dims == ("time", "controller__feedforward__x_bar_column")
    assert list(x["controller__feedforward__x_bar_column"].values) == x.attrs["columns"]
    assert x.attrs["columns"][0] == "x1" and x.attrs["column_units"][0] == "kg*m^2"
    assert ds["controller__feedforward__x_true"].dims == x.dims  # the same labels share one dimension
    # Selecting by time: the row at t = 1 s (k * step exactly).
    assert float(ds["time"].sel(time=1.0, method="nearest")) == pytest.approx(1.0, abs=1e-12)


def test_read_sweep_parameters_metrics_units(sweep_file):
    df = racsim.read_sweep(sweep_file)
    assert isinstance(df, pd.DataFrame) and df.index.name == "run" and len(df) == 6
    assert list(df.index) == list(range(6))
    with h5py.File(sweep_file, "r") as f:
        np.testing.assert_array_equal(df["controller.adaptation.P"].values, f["runs/values/controller.adaptation.P"][()])
        np.testing.assert_array_equal(df["max_abs_e_2"].values, f["runs/max_abs_e"][:, 1])
        np.testing.assert_array_equal(df["drift"].values, f["runs/drift"][()])
    assert sorted(set(df["controller.adaptation.P"])) == [5, 10, 40]
    assert set(df["integrator.method"]) == {"rk4", "rk45"}
    u = df.attrs["units"]
    assert u["max_abs_e_1"] == "rad" and u["max_abs_u_2"] == "N*m" and u["metrics.settle_time"] == "s"
    assert u["diverged_time"] == "s" and "controller.adaptation.P" not in u and "status" not in u
    assert sorted(df.attrs["paths"]) == ["controller.adaptation.P", "integrator.method", "metrics.settle_time"]
    assert list(df.columns[:3]) == df.attrs["paths"]
    assert "scenario" in df.attrs and df.attrs["kind"] == "racsim sweep"
    # The CSV beside it holds the same table.
    csv = pd.read_csv(sweep_file[:-3] + ".csv", index_col="index", float_precision="round_trip")  # exact digits
    np.testing.assert_array_equal(csv["max_abs_e_1"].values, df["max_abs_e_1"].values)


def test_read_sweep_nan_for_undefined(timed_out_sweep):
    df = racsim.read_sweep(timed_out_sweep)
    assert (df["status"] == "timed_out").all()
    assert df[["max_abs_e_1", "rms_e_2", "peak_xbar_norm", "diverged_time"]].isna().all().all()


def test_read_sweep_one_joint_as_the_csv(tmp_path):
    """The mass-spring-damper: one joint, the per-joint metrics as <name>_1 (the CSV's names) in m, N."""
    from conftest import sweep
    out = sweep(str(tmp_path / "msd.h5"), "--grid", "controller.str.lambda=0,1e-9", "--set", "duration=2",
                of="thesis/ch2_str.yaml")
    df = racsim.read_sweep(out)
    csv = pd.read_csv(out[:-3] + ".csv", index_col="index", float_precision="round_trip")
    assert list(df.columns) == list(csv.columns)  # the same columns in the same order
    np.testing.assert_array_equal(df["rms_e_1"].values, csv["rms_e_1"].values)
    assert df.attrs["units"]["max_abs_e_1"] == "m" and df.attrs["units"]["max_abs_u_1"] == "N"
    with h5py.File(out, "r") as f:
        assert f["runs/max_abs_e"].shape == (2, 1) and f["runs/max_abs_e"].dims[1][0].name == "/joint"


def test_read_run_of_a_file_without_dimensions(run_files, tmp_path):
    """A file as racsim 0.1.0 wrote it (no dimension scales): still read, its series on time."""
    old = str(tmp_path / "old.h5")
    with h5py.File(run_files["default"], "r") as f, h5py.File(old, "w") as g:
        for k, v in f.attrs.items():
            g.attrs[k] = v
        def copy(n, o):  # the series and time, no coordinates, no dimension attributes
            if isinstance(o, h5py.Dataset) and (not h5py.h5ds.is_scale(o.id) or n == "time") \
                    and not n.startswith("metrics/"):
                g.create_dataset(n, data=o[()])

        f.visititems(copy)
        m = g.create_group("metrics")  # the metrics as attributes, their units beside them (racsim up to 0.1.0+8645def)
        m.attrs["max_abs_e"] = f["metrics/max_abs_e"][()]
        m.attrs["max_abs_e_units"] = f["metrics/max_abs_e"].attrs["units"]
        m.attrs["drift"] = f["metrics/drift"][()]
    assert not h5py.h5ds.is_scale(h5py.File(old, "r")["time"].id)
    ds = racsim.read_run(old)
    ref = racsim.read_run(run_files["default"])
    assert ds["error__e"].dims[0] == "time"
    np.testing.assert_array_equal(ds["error__e"].values, ref["error__e"].values)
    np.testing.assert_array_equal(ds["time"].values, ref["time"].values)
    for k in ("metrics__max_abs_e", "metrics__drift"):
        assert ds[k].dims == ref[k].dims, k
        np.testing.assert_array_equal(ds[k].values, ref[k].values)
    assert ds["metrics__max_abs_e"].attrs["units"] == "rad"


def test_readers_refuse_the_other_kind(run_files, sweep_file):
    with pytest.raises(ValueError, match="sweep"):
        racsim.read_run(sweep_file)
    with pytest.raises(ValueError, match="not a racsim sweep"):
        racsim.read_sweep(run_files["default"])


def test_run_equals_read_run_of_the_cli_file(tmp_path):
    s = scenario("thesis/ch3_slotine_single_zero.yaml")
    ds = racsim.run(s, set={"controller.adaptation.P": 40, "duration": 0.5}, seed=7)
    out = tmp_path / "cli.h5"
    subprocess.run([RACSIM, "run", s, "--set", "controller.adaptation.P=40", "--set", "duration=0.5", "--seed", "7",
                    "-q", "-o", str(out)], check=True)
    ref = racsim.read_run(str(out))
    assert set(ds.variables) == set(ref.variables)
    for name in ref.variables:
        np.testing.assert_array_equal(ds[name].values, ref[name].values)
    assert ds.attrs["seed"] == 7 and ds.attrs["overrides"] == ref.attrs["overrides"]
    assert "controller.adaptation.P=40" in ds.attrs["overrides"]


def test_run_default_dict_and_errors(tmp_path):
    ds = racsim.run(set={"duration": 0.2}, output=str(tmp_path / "keep.h5"))
    assert (tmp_path / "keep.h5").exists() and float(ds["time"][-1]) == pytest.approx(0.2)
    assert ds.attrs["scenario_source"] == "<embedded default>"
    import yaml
    sc = yaml.safe_load(ds.attrs["scenario"])  # the resolved scenario, given back as a dict (stdin)
    again = racsim.run(sc)
    np.testing.assert_array_equal(again["error__e"].values, ds["error__e"].values)
    with pytest.raises(racsim.RacsimError) as e:
        racsim.run(set={"controller.adaptation.PP": 1})
    assert e.value.returncode == 2 and "PP" in str(e.value)


def test_failed_expectation_still_returns_the_run():
    ds = racsim.run(scenario("thesis/ch3_slotine_dual_zero_P5.yaml"),
                    set={"duration": 0.2, "expect.max_abs_e.below": [1e-9, 1e-9]})
    assert ds.attrs["expect_passed"] == 0 and ds.attrs["expect_failed"]


def test_executable_from_environment(monkeypatch):
    monkeypatch.setenv("RACSIM", "/nonexistent/racsim")
    assert racsim.executable() == "/nonexistent/racsim"
    with pytest.raises(FileNotFoundError):
        racsim.run()
