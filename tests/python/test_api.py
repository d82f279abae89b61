"""The package's API for every file kind and command (issue 21, item 1), one test per reproducer:
read_sweep and plot_sweep.py on `run --seeds`, run(seeds=N), run(json=True), to_netcdf, the
/points and tune readers, sweep/bound/tune/ablate from Python. Every result is compared with what
the CLI writes for the same arguments, read with h5py or the csv module, not with numbers written here."""
import csv
import math
import os
import subprocess
import sys

import h5py
import numpy as np
import pandas as pd
import pytest
import xarray as xr

import racsim
from conftest import RACSIM, SOURCE, racsim as cli, scenario, to_group_layout

NOISY = scenario("thesis/ch5_present_noise.yaml")
SHORT = {"duration": 0.3, "expect": {}}
SETS = ["--set", "duration=0.3", "--set", "expect={}"]


def csv_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(text):
    return float(text) if text != "" else math.nan


@pytest.fixture(scope="session")
def run_seeds_file(tmp_path_factory):
    """What `racsim run S.yaml --seeds 3` writes: an ensemble of one point, no swept key."""
    out = str(tmp_path_factory.mktemp("run_seeds") / "ens.h5")
    cli("run", NOISY, "--seeds", "3", *SETS, "-j", "2", "-q", "-o", out)
    return out


# ---- read_sweep and plot_sweep.py on `racsim run --seeds N` --------------------------------------

def test_read_sweep_of_run_seeds(run_seeds_file):
    with h5py.File(run_seeds_file, "r") as f:
        assert list(f.attrs["paths"]) in ([""], [b""])  # what racsim writes for "no swept key"
        seeds = f["runs/seed"][()]
        e = f["runs/max_abs_e"][()]
    df = racsim.read_sweep(run_seeds_file)
    assert df.attrs["paths"] == [] and len(df) == 3
    np.testing.assert_array_equal(df["seed"].values, seeds)
    np.testing.assert_array_equal(df[["max_abs_e_1", "max_abs_e_2"]].values, e)
    assert list(df["member"]) == [0, 1, 2] and list(df["point"]) == [0, 0, 0]
    rows = csv_rows(run_seeds_file[:-3] + ".csv")
    assert [int(r["seed"]) for r in rows] == list(df["seed"])


def test_plot_sweep_of_run_seeds(run_seeds_file, tmp_path):
    png = tmp_path / "ens.png"
    p = subprocess.run([sys.executable, os.path.join(SOURCE, "scripts", "plot_sweep.py"), run_seeds_file,
                        "-o", str(png)], capture_output=True, text=True, env=dict(os.environ, MPLBACKEND="Agg"))
    assert p.returncode == 0, p.stderr
    assert png.stat().st_size > 1000


# ---- run(seeds=N) --------------------------------------------------------------------------------

def test_run_seeds_returns_the_ensemble(run_seeds_file, tmp_path):
    ens = racsim.run(NOISY, seeds=3, jobs=2, set=SHORT)
    assert isinstance(ens, racsim.Ensemble)
    ref = racsim.read_ensemble(run_seeds_file)  # the CLI's file of the same arguments
    cols = [c for c in ref.runs.columns if c != "wall_time"]
    pd.testing.assert_frame_equal(ens.runs[cols], ref.runs[cols])
    xr.testing.assert_identical(ens.points, ref.points)
    kept = tmp_path / "kept.h5"
    again = racsim.run(NOISY, seeds=3, set=SHORT, output=str(kept))
    assert kept.exists() and (tmp_path / "kept.csv").exists()
    np.testing.assert_array_equal(again.points["max_abs_e"].values, ref.points["max_abs_e"].values)


def test_an_unreadable_output_names_no_removed_file(monkeypatch):
    """A temporary output read as the wrong kind: the error says it was a temporary file, not a path
    that no longer exists."""
    import racsim._run as r
    monkeypatch.setattr(r, "read_run", r.read_sweep)  # read the run file as a sweep: a FileError
    with pytest.raises(racsim.FileError) as e:
        racsim.run(set={"duration": 0.1})
    assert "temporary file, now removed" in str(e.value)
    assert not os.path.exists(str(e.value).split(":")[0])


# ---- no keyword silently ignored ------------------------------------------------------------------

def test_run_json_is_refused():
    with pytest.raises(TypeError, match="'json'.*--json"):
        racsim.run(json=True)
    with pytest.raises(TypeError, match="'json'"):
        racsim.run(json=False)  # refused whatever its value: nothing is ignored


@pytest.mark.parametrize("function, args, keyword", [
    ("run", (), "bogus"),
    ("run", (), "quiet"),
    ("run", (), "grid"),  # a sweep's option
    ("sweep", (NOISY,), "dry_run"),
    ("sweep", (NOISY,), "probability"),  # bound's
    ("bound", (NOISY, "noise.q", 1e-5, 1e-2), "max_evals"),  # tune's
    ("tune", (NOISY, {"controller.lambda": "lin(5,30)"}), "factor"),  # ablate's
    ("ablate", (NOISY,), "seeds"),
])
def test_options_a_function_does_not_take(function, args, keyword):
    with pytest.raises(TypeError) as e:
        getattr(racsim, function)(*args, **{keyword: 1})
    assert repr(keyword) in str(e.value) and "racsim.%s()" % function in str(e.value)


def test_option_values_of_the_wrong_kind():
    with pytest.raises(TypeError, match="no_expect"):
        racsim.run(no_expect="yes")  # a switch: True or False
    with pytest.raises(TypeError, match="seed"):
        racsim.run(seed=[1, 2])
    with pytest.raises(TypeError, match="grid"):
        racsim.sweep(NOISY, grid=["controller.lambda=10,15"])  # a dict
    with pytest.raises(ValueError, match="key path"):
        racsim.sweep(NOISY, grid={"": [1, 2]})


def test_every_option_is_the_commands():
    """Each keyword of OPTIONS is an option `racsim <command> --help` lists (a renamed flag fails here)."""
    for command, table in racsim.OPTIONS.items():
        text = subprocess.run([RACSIM, command, "--help"], capture_output=True, text=True).stdout
        for k in table:
            flag = "--" + k.rstrip("_").replace("_", "-")  # from_: --from
            assert flag + " " in text or flag + "\n" in text, (command, k)


# ---- names that survive to_netcdf -----------------------------------------------------------------

def assert_round_trip(ds, path):
    ds.to_netcdf(path, engine="h5netcdf")
    with xr.open_dataset(path, engine="h5netcdf") as back:
        back.load()
    assert set(back.variables) == set(ds.variables)
    for k in ds.variables:
        np.testing.assert_array_equal(back[k].values, ds[k].values, err_msg=k)
        assert back[k].dims == ds[k].dims, k
        assert back[k].attrs.get("units") == ds[k].attrs.get("units"), k
    assert back.attrs["racsim_version"] == ds.attrs["racsim_version"]


def test_read_run_to_netcdf(run_files, tmp_path):
    for kind, path in run_files.items():
        ds = racsim.read_run(path)
        assert not any("/" in k for k in list(ds.variables) + list(ds.dims)), kind
        assert_round_trip(ds, str(tmp_path / (kind + ".nc")))
        with h5py.File(path, "r") as f:  # the mapping goes back to the file's paths
            for k in ds.data_vars:
                if not k.startswith("metrics__"):
                    assert k.replace("__", "/") in f, (kind, k)


def test_points_and_tune_to_netcdf(ensemble_file, tune_file, tmp_path):
    assert_round_trip(racsim.read_points(ensemble_file), str(tmp_path / "points.nc"))
    assert_round_trip(racsim.read_tune(tune_file).points, str(tmp_path / "tune.nc"))


def test_netcdf_name():
    assert racsim.netcdf_name("error/e") == "error__e"
    assert racsim.netcdf_name("/points/q95/max_abs_u") == "points__q95__max_abs_u"


# ---- the ensemble's /points ------------------------------------------------------------------------

def test_read_points(ensemble_file):
    """/points holds the quantiles as a dimension (CF): /points/quantile (the levels) with
    quantile_name beside it, every metric on (point, quantile[, joint])."""
    ds = racsim.read_points(ensemble_file)
    with h5py.File(ensemble_file, "r") as f:
        g = f["points"]
        assert h5py.h5ds.is_scale(g["quantile"].id)
        assert list(ds["quantile"].values) == list(g["quantile"][()]) == [0, 0.05, 0.5, 0.95, 1]
        assert list(ds["quantile_name"].values) == [x.decode() for x in g["quantile_name"][()]]
        metrics = [k for k in g if isinstance(g[k], h5py.Dataset) and g[k].ndim >= 2]
        assert "max_abs_u" in metrics and "diverged_time" in metrics and "drift" in metrics
        for m in metrics:
            assert [d[-1].name for d in g[m].dims][:2] == ["/points/point", "/points/quantile"], m
            np.testing.assert_array_equal(ds[m].values, g[m][()], err_msg=m)
            assert ds[m].attrs["units"] == g[m].attrs["units"]
        assert [d[-1].name for d in g["max_abs_u"].dims] == ["/points/point", "/points/quantile", "/joint"]
        for k in ("completed", "diverged", "failed", "p_diverged", "p_diverged_lo", "p_diverged_hi"):
            np.testing.assert_array_equal(ds[k].values, g[k][()])
        np.testing.assert_array_equal(ds["controller.lambda"].values, g["values/controller.lambda"][()])
    assert ds["max_abs_u"].dims == ("point", "quantile", "joint")
    assert ds["diverged_time"].dims == ("point", "quantile")
    assert ds.attrs["paths"] == ["controller.lambda"]


def test_read_points_of_the_group_layout(ensemble_file, tmp_path):
    """Files of racsim up to 0.1.0+8645def (a group per quantile) read as the same Dataset."""
    old = racsim.read_points(to_group_layout(ensemble_file, str(tmp_path / "old.h5")))
    new = racsim.read_points(ensemble_file)
    assert sorted(old.data_vars) == sorted(new.data_vars)
    for k in new.data_vars:
        assert old[k].dims == new[k].dims, k
        np.testing.assert_array_equal(old[k].values, new[k].values, err_msg=k)
    np.testing.assert_array_equal(old["quantile"].values, new["quantile"].values)
    assert list(old["quantile_name"].values) == list(new["quantile_name"].values)


def test_points_are_the_quantiles_of_the_runs(ensemble_file):
    """The statistics against the member rows: the median and the extremes of each point's
    completed members (numpy's default quantile is the file's Hyndman-Fan type 7)."""
    ens = racsim.read_ensemble(ensemble_file)
    runs = ens.runs[ens.runs.status == "completed"]
    for p in ens.points["point"].values:
        members = runs[runs.point == p]
        for j in (1, 2):
            col = members["rms_e_%d" % j].values
            for q in (0.0, 0.5, 1.0):
                got = ens.points["rms_e"].sel(point=p, quantile=q, joint=j).item()
                assert got == pytest.approx(np.quantile(col, q), rel=1e-12)


def test_read_points_of_a_sweep_without_seeds(sweep_file):
    with pytest.raises(racsim.FileError, match="without --seeds"):
        racsim.read_points(sweep_file)


# ---- tune ------------------------------------------------------------------------------------------

TUNE_ARGS = ["--param", "controller.feedback.K1=log(1,1000)", "--param", "controller.lambda=log(0.1,100)",
             "--max-evals", "12", "--set", "duration=1", "-j", "2"]


@pytest.fixture(scope="session")
def tune_file(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("tune") / "tune.h5")
    cli("tune", scenario("design/pd_double_integrator.yaml"), *TUNE_ARGS, "-q", "-o", out)
    return out


def test_read_tune(tune_file):
    t = racsim.read_tune(tune_file)
    with h5py.File(tune_file, "r") as f:
        for k in ("generation", "feasible", "objective", "violation", "unit"):
            np.testing.assert_array_equal(t.points[k].values, f["points"][k][()])
        np.testing.assert_array_equal(t.points["controller.lambda"].values, f["points/values/controller.lambda"][()])
        np.testing.assert_array_equal(t.runs["rms_e_1"].values, f["runs/rms_e"][:, 0])
        assert t.best["point"] == f["best"].attrs["point"] and t.attrs["kind"] == "racsim tune"
    assert list(t.points["param"].values) == ["controller.feedback.K1", "controller.lambda"]
    assert t.points["unit"].dims == ("point", "param")
    assert t.runs.attrs["units"]["controller.lambda"] == "1/s"
    feasible = t.points.where(t.points.feasible == 1, drop=True)
    assert int(np.argmin(feasible["objective"].values)) == list(feasible["point"].values).index(t.best["point"])
    assert t.best["objective"] == feasible["objective"].min().item()


def test_tune_from_python(tune_file, tmp_path):
    yaml_out = tmp_path / "tuned.yaml"
    t = racsim.tune(scenario("design/pd_double_integrator.yaml"),
                    {"controller.feedback.K1": "log(1,1000)", "controller.lambda": "log(0.1,100)"},
                    max_evals=12, jobs=2, set={"duration": 1}, write_scenario=str(yaml_out))
    ref = racsim.read_tune(tune_file)
    xr.testing.assert_identical(t.points, ref.points)  # CMA-ES is seeded: the same points
    assert t.best == ref.best
    assert yaml_out.exists() and "controller.feedback.K1" in yaml_out.read_text()


# ---- bound -----------------------------------------------------------------------------------------

BOUND_ARGS = ["--param", "controller.adaptation.P", "--lo", "1", "--hi", "40", "--log", "--rtol", "0.1",
              "--grid", "controller.tasks.feedforward.period=0.002,0.004", "--set", "duration=1",
              "--set", "expect={}", "-j", "2"]
P5 = scenario("thesis/ch3_slotine_dual_zero_P5.yaml")


@pytest.fixture(scope="session")
def bound_file(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("bound") / "bound.csv")
    cli("bound", P5, *BOUND_ARGS, "-q", "-o", out)
    return out


def test_read_bound(bound_file):
    df = racsim.read_bound(bound_file)
    rows = csv_rows(bound_file)
    assert len(df) == len(rows) == 2 and df.index.name == "index"
    assert df.attrs["paths"] == ["controller.tasks.feedforward.period"]
    for (i, r), row in zip(df.iterrows(), rows):
        assert i == int(row["index"])
        for c in ("critical", "bounded", "unbounded", "controller.tasks.feedforward.period"):
            assert (math.isnan(r[c]) and row[c] == "") or r[c] == float(row[c]), c
        assert r["note"] == row["note"] and r["param"] == row["param"]
    assert df.attrs["units"]["controller.tasks.feedforward.period"] == rows[0]["grid_units"] == "s"
    assert "critical" not in df.attrs["units"]  # P is a gain: no unit
    assert df["critical"].isna().sum() == sum(r["critical"] == "" for r in rows)


def test_bound_from_python(bound_file):
    df = racsim.bound(P5, "controller.adaptation.P", 1, 40, log=True, rtol=0.1,
                      grid={"controller.tasks.feedforward.period": [0.002, 0.004]},
                      set={"duration": 1, "expect": {}}, jobs=2)
    pd.testing.assert_frame_equal(df, racsim.read_bound(bound_file))


def test_bound_units_of_a_searched_key_with_one(tmp_path):
    """A searched key with a unit (noise.q, rad): critical, bounded and unbounded carry it."""
    out = tmp_path / "q.csv"
    df = racsim.bound(NOISY, "noise.q", 1e-5, 1e-2, log=True, rtol=0.5, set=SHORT, jobs=2, output=str(out))
    unit = csv_rows(str(out))[0]["param_units"]
    assert unit and all(df.attrs["units"][c] == unit for c in ("critical", "bounded", "unbounded"))


# ---- sweep and ablate from Python -----------------------------------------------------------------

def test_sweep_from_python(sweep_file):
    df = racsim.sweep(scenario("thesis/ch3_slotine_single_zero.yaml"),
                      zip={"controller.adaptation.P": [5, 10, 40], "metrics.settle_time": [0.1, 0.2, 0.25]},
                      grid={"integrator.method": ["rk4", "rk45"]}, set={"duration": 0.3, "expect": {}}, jobs=2)
    ref = racsim.read_sweep(sweep_file)  # conftest's sweep: the same arguments on the command line
    cols = [c for c in ref.columns if c != "wall_time"]
    pd.testing.assert_frame_equal(df[cols], ref[cols])
    assert df.attrs["units"] == ref.attrs["units"]


def test_sweep_with_seeds_from_python(ensemble_file):
    ens = racsim.sweep(NOISY, grid={"controller.lambda": [10, 15]}, seeds=3, jobs=2,
                       set={"duration": 0.3, "expect": {}})
    xr.testing.assert_identical(ens.points, racsim.read_points(ensemble_file))


def test_sweep_with_failed_runs_warns(timed_out_sweep):
    with pytest.warns(racsim.RacsimWarning):
        df = racsim.sweep(scenario("thesis/ch3_slotine_single_zero.yaml"), grid={"controller.adaptation.P": [5, 10]},
                          set={"duration": 60, "expect": {}}, timeout=0.02, jobs=2)
    assert (df["status"] == "timed_out").all()


def test_ablate_from_python(tmp_path):
    out = str(tmp_path / "ablate.csv")
    args = [scenario("thesis/ch4_present_P50.yaml"), "--set", "duration=0.5", "--set", "expect={}",
            "--repeats", "0", "-j", "2"]
    cli("ablate", *args, "-q", "-o", out)
    df = racsim.ablate(scenario("thesis/ch4_present_P50.yaml"), set={"duration": 0.5, "expect": {}}, repeats=0, jobs=2)
    rows = csv_rows(out)
    assert list(df["variant"]) == [r["variant"] for r in rows]
    assert list(df["status"]) == [r["status"] for r in rows]
    for c in ("objective", "objective_ratio", "rms_e_1", "max_abs_e_2"):
        np.testing.assert_array_equal(df[c].values, [number(r[c]) for r in rows], err_msg=c)
    assert df.loc[df.variant == "full", "objective_ratio"].item() == 1
    assert (df.loc[df.status != "completed", "objective"].isna()).all()


# ---- analyze ---------------------------------------------------------------------------------------

def test_analysis_from_python(tmp_path):
    out = str(tmp_path / "cli.h5")
    cli("analyze", "--set", "duration=0.3", "--from", "0.1", "--exponents", "4", "-q", "-o", out)
    ds = racsim.analyze(set={"duration": 0.3}, from_=0.1, exponents=4)
    ref = racsim.read_analysis(out)
    xr.testing.assert_identical(ds, ref)
    with h5py.File(out, "r") as f:
        np.testing.assert_array_equal(ds["lyapunov__exponents"].values, f["lyapunov/exponents"][()])
        np.testing.assert_array_equal(ds["frozen__rho"].values, f["frozen/rho"][()])
        np.testing.assert_array_equal(ds["frozen__time"].values, f["frozen/time"][()])
        assert ds.attrs["verdict"] == f.attrs["verdict"] and ds.attrs["window"][0] == f.attrs["window"][0] == 0.1
    assert ds["lyapunov__exponents"].dims == ("exponent",) and ds.sizes["exponent"] == 4
    assert ds["frozen__rho"].dims == ("frozen__time",)
    assert_round_trip(ds, str(tmp_path / "analysis.nc"))


# ---- __version__ -----------------------------------------------------------------------------------

def test_version_is_the_executables():
    """The source tree's package and the build: the same version when the build was configured
    from the tree as it is (CMake fixes it at configure time; RACSIM_DESCRIBE, given by ctest, is
    what git describe said then)."""
    exe = racsim._version.of_executable(RACSIM)
    configured = os.environ.get("RACSIM_DESCRIBE")
    if configured is None:
        pytest.fail("RACSIM_DESCRIBE (git describe at configure time) is not set: run these tests through ctest")
    root = racsim._version.source_root()
    assert root is not None
    assert racsim._version.from_describe(configured, configured, racsim._version.project_version(root)) == exe
    assert racsim.__version__ == racsim._version.of_source_tree(root)
