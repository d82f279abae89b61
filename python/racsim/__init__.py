"""racsim from Python: read every file it writes into xarray and pandas, and run its commands.

    import racsim
    ds = racsim.read_run("run.h5")              # xarray.Dataset, every series on `time`: ds["error__e"]
    df = racsim.read_sweep("sweep.h5")          # pandas.DataFrame, one row per run
    pts = racsim.read_points("ens.h5")          # a seed ensemble's /points: point x quantile x joint
    t = racsim.read_tune("tune.h5")             # Tune(points, runs, best, attrs)
    b = racsim.read_bound("crit.csv")           # pandas.DataFrame, one row per outer grid point
    a = racsim.read_ablation("ablate.csv")      # pandas.DataFrame, one row per variant
    an = racsim.read_analysis("S_analysis.h5")  # xarray.Dataset: the exponents, the frozen-time radius
    ds = racsim.run("scenarios/thesis/ch3_slotine_single_zero.yaml",
                    set={"controller.adaptation.P": 40}, seed=3)
    df = racsim.sweep(S, grid={"controller.adaptation.P": "log(1,40,12)"}, set={"duration": 5})
    ens = racsim.run(S, seeds=100)              # Ensemble(runs, points)

Figures: racsim.display turns the files' UDUNITS strings into display text ("N*m" -> "N·m",
"rad/s^2" -> "rad/s²", "1" -> dimensionless) for every plotting script in scripts/.

Names: an HDF5 path's groups are joined by "__" ("error/e" is "error__e"; netcdf_name), so
every Dataset survives to_netcdf. The commands call the racsim executable (the RACSIM environment
variable, else the one installed beside this package, else `racsim` on PATH, else build/racsim of
the source tree this package sits in): the package stays pure Python, and a run is the same run as
on the command line. A keyword a command does not take is a TypeError naming it.

A file that is not racsim's, or is damaged, raises racsim.FileError (a ValueError)
naming the file and the dataset at fault.

File layouts: docs/output.md (a run), docs/sweeps.md (a sweep summary, /points, bound's CSV),
docs/design.md (tune, ablate); the package: docs/python.md.
Needs numpy, h5py, xarray and pandas (Debian: python3-h5py python3-xarray
python3-pandas; scripts/bootstrap.sh installs them), and PyYAML for a scenario given as a dict.
"""
from ._read import (Ensemble, FileError, Tune, netcdf_name, read_ablation, read_analysis, read_bound, read_ensemble,
                    read_points, read_run, read_sweep, read_tune)
from . import display
from ._run import OPTIONS, RacsimError, RacsimWarning, ablate, analyze, bound, executable, run, sweep, tune

__all__ = ["read_run", "read_sweep", "read_points", "read_ensemble", "read_tune", "read_bound", "read_ablation",
           "read_analysis", "run", "sweep", "bound", "tune", "ablate", "analyze", "executable", "netcdf_name",
           "OPTIONS", "display", "Ensemble", "Tune", "RacsimError", "RacsimWarning", "FileError", "__version__"]


def _compute_version():
    """__version__: the pip install's (fixed then), else the source tree's git describe, else the
    executable's --version (the rules: _version.py)."""
    from . import _version as v
    try:
        from ._build_version import version
        return version
    except ImportError:
        pass
    root = v.source_root()
    if root:
        return v.of_source_tree(root)
    return v.of_executable(executable())


def __getattr__(name):  # PEP 562: __version__ is computed on first use, not at import
    if name == "__version__":
        globals()["__version__"] = _compute_version()
        return globals()["__version__"]
    raise AttributeError("module 'racsim' has no attribute %r" % name)
