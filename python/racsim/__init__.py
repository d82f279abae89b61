"""racsim from Python: read its HDF5 files into xarray and pandas, and run it.

    import racsim
    ds = racsim.read_run("run.h5")              # xarray.Dataset, every series on `time`
    df = racsim.read_sweep("sweep.h5")          # pandas.DataFrame, one row per run
    ds = racsim.run("scenarios/thesis/ch3_slotine_single_zero.yaml",
                    set={"controller.adaptation.P": 40}, seed=3)

`run` calls the racsim executable (the RACSIM environment variable, else the one
installed beside this package, else `racsim` on PATH, else build/racsim of the
source tree this package sits in): the package stays pure Python, with no
binary interface to match across compilers and Python versions, and a run is the
same run as on the command line (the static executable starts in ~3 ms).

A file that is not racsim's, or is damaged, raises racsim.FileError (a ValueError)
naming the file and the dataset at fault.

File layouts: docs/output.md (a run) and docs/sweeps.md (a sweep summary).
Needs numpy, h5py, xarray and pandas (Debian: python3-h5py python3-xarray
python3-pandas; scripts/bootstrap.sh installs them).
"""
from ._read import FileError, read_run, read_sweep
from ._run import RacsimError, executable, run

__all__ = ["read_run", "read_sweep", "run", "executable", "RacsimError", "FileError"]
