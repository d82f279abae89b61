"""Shared fixtures of the Python tests (driven from ctest: tests/CMakeLists.txt sets RACSIM to
the built executable, RACSIM_SOURCE to the source tree and PYTHONPATH to its python/)."""
import os
import subprocess

import pytest

RACSIM = os.environ.get("RACSIM", "")
SOURCE = os.environ.get("RACSIM_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))


def scenario(name):
    return os.path.join(SOURCE, "scenarios", name)


def racsim(*args):
    """Runs racsim; returns its stdout (a failure fails the test, with racsim's message)."""
    p = subprocess.run([RACSIM, *args], capture_output=True, text=True)
    assert p.returncode in (0, 3), "racsim %s: exit %d\n%s" % (" ".join(args), p.returncode, p.stderr)
    return p.stdout


# One short run of every kind of plant and controller the file layout has: the rigid arm with
# the feedforward's x_bar (and the two-link x), the flexible arm (x_true with Je, Be), the PUMA
# (6 joints, serial parameter labels), the STR (theta, poles) and the MRAC (estimates).
RUNS = {
    "default": [],
    "ch4": [scenario("thesis/ch4_present.yaml"), "--set", "duration=0.2"],
    "ch6": [scenario("thesis/ch6_case_a.yaml"), "--set", "duration=0.2"],
    "puma": [scenario("serial/puma560_slotine_li.yaml"), "--set", "duration=0.05"],
    "str": [scenario("thesis/ch2_str.yaml"), "--set", "duration=1", "--set", "metrics.settle_time=0.5"],
    "mrac": [scenario("thesis/ch2_mrac_auxiliary.yaml"), "--set", "duration=1", "--set", "metrics.settle_time=0.5"],
}


@pytest.fixture(scope="session")
def run_files(tmp_path_factory):
    if not RACSIM:
        pytest.fail("RACSIM (the racsim executable) is not set: run these tests through ctest")
    d = tmp_path_factory.mktemp("runs")
    out = {}
    for name, args in RUNS.items():
        out[name] = str(d / (name + ".h5"))
        racsim("run", *args, "--set", "expect={}", "-q", "-o", out[name])
    return out


def sweep(out, *args, code=0, of="thesis/ch3_slotine_single_zero.yaml"):
    p = subprocess.run([RACSIM, "sweep", scenario(of), *args, "--set", "expect={}",
                        "-j", "2", "-q", "-o", out], capture_output=True, text=True)
    assert p.returncode == code, "racsim sweep: exit %d, not %d\n%s" % (p.returncode, code, p.stderr)
    return out


@pytest.fixture(scope="session")
def sweep_file(tmp_path_factory):
    """A 3 x 2 grid: a gain without a unit, a string key, a key with a unit (a task period)."""
    d = tmp_path_factory.mktemp("sweep")
    return sweep(str(d / "sweep.h5"), "--zip", "controller.adaptation.P=5,10,40", "--zip",
                 "metrics.settle_time=0.1,0.2,0.25", "--grid", "integrator.method=rk4,rk45", "--set", "duration=0.3")


@pytest.fixture(scope="session")
def timed_out_sweep(tmp_path_factory):
    """Two runs far longer than their --timeout: both time out (exit 5), their metrics undefined."""
    d = tmp_path_factory.mktemp("timeout")
    return sweep(str(d / "timeout.h5"), "--grid", "controller.adaptation.P=5,10", "--set", "duration=60",
                 "--timeout", "0.02", code=5)


@pytest.fixture(scope="session")
def ensemble_file(tmp_path_factory):
    """A 2-point grid with 3 noise seeds at each point: /points beside /runs."""
    d = tmp_path_factory.mktemp("ensemble")
    return sweep(str(d / "ensemble.h5"), "--grid", "controller.lambda=10,15", "--seeds", "3",
                 "--set", "duration=0.3", of="thesis/ch5_present_noise.yaml")


def to_group_layout(src, dst):
    """A copy of the ensemble `src` with /points in the layout of racsim up to 0.1.0+8645def (a group per
    quantile, each with its level, holding every metric on point[, joint]): what read_points must
    still read. Built from the file's own datasets, so both layouts hold the same numbers."""
    import shutil

    import h5py
    import numpy as np
    shutil.copy(src, dst)
    with h5py.File(dst, "r+") as f:
        g = f["points"]
        levels = g["quantile"][()]
        names = [x.decode() if isinstance(x, bytes) else x for x in g["quantile_name"][()]]
        stacked = [k for k in g if isinstance(g[k], h5py.Dataset) and g[k].ndim >= 2]
        for q, (level, name) in enumerate(zip(levels, names)):
            qg = g.create_group(name)
            qg.attrs["level"] = level
            for k in stacked:
                qg[k] = g[k][()][:, q, ...]
                for a in ("units", "description"):
                    if a in g[k].attrs:
                        qg[k].attrs[a] = g[k].attrs[a]
        for k in stacked + ["quantile_name"]:
            del g[k]
        # the quantile scale last: nothing is attached to it any more
        del g["quantile"]
        assert not any(np.ndim(g[k]) >= 2 for k in g if isinstance(g[k], h5py.Dataset))
    return dst
