"""The Python readers on files that are not racsim's or are damaged (issue 20): a racsim.FileError
naming the file and the dataset, never an AttributeError or a pandas or xarray error, and never a
hang (a FIFO)."""
import os
import shutil
import threading

import h5py
import numpy as np
import pytest

import racsim
from conftest import to_group_layout


def test_fifo_is_refused_without_blocking(tmp_path):
    fifo = str(tmp_path / "p.h5")
    os.mkfifo(fifo)
    result = {}

    def read():
        try:
            racsim.read_run(fifo)
        except racsim.FileError as e:
            result["error"] = e

    t = threading.Thread(target=read, daemon=True)
    t.start()
    t.join(10)
    assert not t.is_alive(), "read_run blocked on a FIFO"
    assert "not a regular file" in str(result["error"]) and result["error"].path == fifo


@pytest.mark.parametrize("reader", [racsim.read_run, racsim.read_sweep, racsim.read_points, racsim.read_tune])
def test_foreign_hdf5_file(tmp_path, reader):
    path = str(tmp_path / "foreign.h5")
    with h5py.File(path, "w") as f:
        f["x"] = np.arange(3)
    with pytest.raises(racsim.FileError, match="foreign.h5: not a racsim"):
        reader(path)


def test_not_hdf5(tmp_path):
    path = str(tmp_path / "text.h5")
    open(path, "w").write("not HDF5\n")
    with pytest.raises(racsim.FileError, match="cannot open as HDF5"):
        racsim.read_run(path)


def test_run_file_with_a_damaged_series(run_files, tmp_path):
    path = str(tmp_path / "run.h5")
    shutil.copy(run_files["default"], path)
    with h5py.File(path, "r+") as f:  # a series whose rows are not the time's, on the time dimension
        del f["error/e"]
        f["error/e"] = np.zeros((3, 2))
        f["error/e"].dims[0].attach_scale(f["time"])
    with pytest.raises(racsim.FileError) as e:
        racsim.read_run(path)
    assert e.value.dataset == "/error/e" and e.value.path == path


def test_sweep_file_with_a_forged_column(sweep_file, tmp_path):
    path = str(tmp_path / "sweep.h5")
    shutil.copy(sweep_file, path)
    with h5py.File(path, "r+") as f:
        del f["runs/seed"]
        f["runs/seed"] = np.zeros(1)  # one row, where the file has more
    with pytest.raises(racsim.FileError, match="/runs/seed: expected") as e:
        racsim.read_sweep(path)
    assert e.value.dataset == "/runs/seed"


def test_sweep_file_with_a_forged_paths_attribute(sweep_file, tmp_path):
    path = str(tmp_path / "sweep.h5")
    shutil.copy(sweep_file, path)
    with h5py.File(path, "r+") as f:
        f.attrs["paths"] = np.array(["/runs/seed"], dtype=h5py.string_dtype())
    with pytest.raises(racsim.FileError, match="attribute paths of /"):
        racsim.read_sweep(path)


def _drop_level(f):
    del f["points/q95"].attrs["level"]


def _drop_metric(f):
    del f["points/q05/rms_e"]


def _forge_rows(f):
    del f["points/q50/max_abs_u"]
    f["points/q50/max_abs_u"] = np.zeros((7, 2))  # rows that are not the points'


@pytest.mark.parametrize("forge, message, dataset", [
    (_drop_level, "level", "/points/q95"),  # a quantile group without its level
    (_drop_metric, "missing", "/points/q05/rms_e"),  # a metric the other groups have
    (_forge_rows, "one per point", "/points/q50/max_abs_u"),
])
def test_ensemble_with_a_forged_quantile_group(ensemble_file, tmp_path, forge, message, dataset):
    """The layout of racsim up to 0.1.0+8645def: a group per quantile."""
    path = to_group_layout(ensemble_file, str(tmp_path / "ens.h5"))
    with h5py.File(path, "r+") as f:
        forge(f)
    with pytest.raises(racsim.FileError, match=message) as e:
        racsim.read_points(path)
    assert e.value.dataset == dataset


def _forge_quantile_axis(f):
    n = f["points/point"].shape[0]
    del f["points/rms_e"]
    f["points/rms_e"] = np.zeros((n, 4, 2))  # four quantiles where the dimension has five


def _forge_point_rows(f):
    del f["points/max_abs_u"]
    f["points/max_abs_u"] = np.zeros((7, 5, 2))  # rows that are not the points'


def _forge_names(f):
    del f["points/quantile_name"]
    f["points/quantile_name"] = np.array([b"min", b"max"])


def _forge_levels(f):
    g = f["points"]
    for k in list(g):  # the levels as text: every variable on quantile detached first
        if isinstance(g[k], h5py.Dataset) and k != "quantile" and g[k].ndim >= 2:
            g[k].dims[1].detach_scale(g["quantile"])
    if "quantile_name" in g:
        g["quantile_name"].dims[0].detach_scale(g["quantile"])
    del g["quantile"]
    g["quantile"] = np.array([b"a", b"b", b"c", b"d", b"e"])


@pytest.mark.parametrize("forge, message, dataset", [
    (_forge_quantile_axis, "quantiles on axis 1", "/points/rms_e"),
    (_forge_point_rows, "one per point", "/points/max_abs_u"),
    (_forge_names, "expected 5 names", "/points/quantile_name"),
    (_forge_levels, "quantile levels", "/points/quantile"),
])
def test_ensemble_with_forged_quantiles(ensemble_file, tmp_path, forge, message, dataset):
    path = str(tmp_path / "ens.h5")
    shutil.copy(ensemble_file, path)
    with h5py.File(path, "r+") as f:
        forge(f)
    with pytest.raises(racsim.FileError, match=message) as e:
        racsim.read_points(path)
    assert e.value.dataset == dataset


def test_readers_name_the_reader_of_another_kind(sweep_file, ensemble_file):
    with pytest.raises(racsim.FileError, match="without --seeds"):
        racsim.read_points(sweep_file)
    with pytest.raises(racsim.FileError, match="read_sweep"):
        racsim.read_tune(ensemble_file)
    with pytest.raises(racsim.FileError, match="read_sweep"):
        racsim.read_run(ensemble_file)


def test_csv_readers_on_other_tables(sweep_file, tmp_path):
    with pytest.raises(racsim.FileError, match="not a racsim bound table"):
        racsim.read_bound(sweep_file[:-3] + ".csv")  # the sweep's CSV
    with pytest.raises(racsim.FileError, match="not a racsim ablate table"):
        racsim.read_ablation(sweep_file[:-3] + ".csv")
    with pytest.raises(racsim.FileError, match="no such file"):
        racsim.read_bound(str(tmp_path / "missing.csv"))
